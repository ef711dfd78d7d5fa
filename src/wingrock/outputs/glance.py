"""The README's results at a glance: the paper's statements beside ours, from a build's ``summary.json``.

    python -m wingrock.outputs.glance results/generic_fighter/summary.json README.md

rewrites the lines between the markers :data:`BEGIN` and :data:`END` of the README from the summary of the
selected reading (``summary.json`` of the default build), so that no number of the table is typed by hand; a
test compares the README's table with the one the default build's summary gives. ``report/replication.md``
holds the same numbers, with every reading and the verdicts.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from wingrock.files import markdown_table, read_json
from wingrock.inputs.angles import angle_key

__all__ = ["BEGIN", "END", "table", "section", "rewrite", "main"]

BEGIN = "<!-- glance:begin -->"
END = "<!-- glance:end -->"
#: The paper's words for the motion at its stated angles (its Figs. 5 and 2-3).
PAPER_WORDS = {"stable_deg": "stable", "wing_rock_deg": "wing rock", "limit_cycle_deg": 'analytic "very well"'}


def _range(interval) -> str:
    return "none" if not interval else f"{interval[0]:.2f} - {interval[1]:.2f} deg"


def _stable(case: dict) -> str:
    sim, ana = case["numerical"], case["analytic_time_history"]
    return (
        f"{'decays' if sim['envelope'] == 'decaying' else sim['envelope']} (envelope rate "
        f"{sim['envelope_growth_rate']:.4f} 1/s; mu/2 = {ana['envelope_growth_rate']:.4f} 1/s)"
    )


def _cycle(case: dict) -> str:
    sim, ana = case["numerical"], case["analytic"]
    if not sim.get("limit_cycle"):
        return f"no limit cycle ({sim.get('status')})"
    return (
        f"limit cycle, beta {sim['beta_amp']:.4f} rad (analytic {ana['beta_amp']:.4f}), theta mean "
        f"{sim['theta_mean']:.4f} rad (analytic {ana['theta_mean']:.4f})"
    )


def _full(case: dict) -> str:
    sim, ana, err = case["numerical"], case["analytic"], case["errors"]
    if not sim.get("limit_cycle") or ana.get("beta_amp") is None:
        return f"no limit cycle ({sim.get('status')})"
    return (
        f"beta {sim['beta_amp']:.3f} rad (analytic {ana['beta_amp']:.3f}, {100 * err['beta_amp']:+.1f}%), roll "
        f"{sim['phi_amp']:.3f} rad, {sim['lateral_freq']:.3f} rad/s (analytic {ana['lateral_freq']:.3f}), theta mean "
        f"{sim['theta_mean']:.4f} rad (analytic {ana['theta_mean']:.4f}) at twice the lateral frequency (ratio "
        f"{sim['freq_ratio']:.4f})"
    )


def _cubic(cubic: dict) -> str:
    lost, drift = cubic.get("loses_stability"), cubic.get("drift")
    if not lost:
        return "its symmetric cycle stays stable along the continued branch"
    out = f"its symmetric cycle loses stability at {lost['alpha0_deg']:.3f} deg ({lost['kind']})"
    if drift and drift.get("simulation"):
        out += (
            f"; the simulation drifts from it at {drift['simulation']['growth_rate']:.5f} 1/s (critical Floquet "
            f"multiplier: {drift['floquet']['growth_rate']:.5f} 1/s)"
        )
        if drift.get("status") == "left_validity":
            out += f" and leaves the validity region at t = {drift['t_stop']:.0f} s"
    return out


def table(summary: dict) -> list[dict]:
    """The rows of the table (quantity, paper, ours) for one reading's summary."""
    angles, stated, cases = summary["angles"], summary.get("stated") or {}, summary["cases"]
    onset, theory, cont = summary["onset_deg"], summary.get("theory") or {}, summary.get("continuation") or {}

    def case(name):
        return cases.get(angle_key(angles[name])) if angles.get(name) is not None else None

    ours_onset = ", ".join(
        f"{onset[key]:.3f} deg ({label})"
        for key, label in (
            ("mts_mu", "root of mu"),
            ("eigenvalue", "Dutch-roll eigenvalue"),
            ("continuation", "Hopf point, AUTO"),
        )
        if onset.get(key) is not None
    )
    rows = [{"quantity": "wing-rock onset", "paper": _deg(stated.get("onset_deg")), "ours": ours_onset or "none"}]
    for name, key, describe in (
        ("stable_deg", "stable_deg", _stable),
        ("unstable_deg", "wing_rock_deg", _cycle),
        ("limit_cycle_deg", "limit_cycle_deg", _full),
    ):
        if case(name) is not None:
            label = f"{angles[name]:g} deg" + (", full model" if name == "limit_cycle_deg" else "")
            rows.append({"quantity": label, "paper": PAPER_WORDS[key], "ours": describe(case(name))})
    if cont.get("cubic"):
        rows.append(
            {"quantity": f"{angles['limit_cycle_deg']:g} deg, cubic Eq. 8", "paper": "", "ours": _cubic(cont["cubic"])}
        )
    if theory:
        best = theory.get("best_order")
        ranges = [(cont.get("analytic_within_tolerance_deg"), "paper's MTS")]
        ranges += [
            (theory.get(o, {}).get("within_5pct_deg"), label)
            for o, label in (("third_order", "exact third order"), ("fifth_order", "fifth order"))
        ]
        if best:
            ranges.append((theory[best].get("within_5pct_deg"), f"{best.replace('_', ' ')}, the default"))
        rows.append(
            {
                "quantity": "analytic amplitude within 5% of the continued branch",
                "paper": "",
                "ours": ", ".join(f"{_range(r)} ({label})" for r, label in ranges),
            }
        )
        p1 = theory.get("p1_hopf") or {}
        rows.append(
            {
                "quantity": "p1 at the Hopf point",
                "paper": "",
                "ours": f"{p1['paper_mts']:.3f} (paper's MTS), {p1['exact']:.7f} (exact third order), "
                f"{p1['lyapunov']:.7f} (first Lyapunov coefficient of the full model)",
            }
        )
    return rows


def _deg(value) -> str:
    return "" if value is None else f"{value:g} deg"


def section(summary: dict) -> str:
    """The README's lines between the markers: a sentence naming the source, and the table."""
    rows = table(summary)
    head = (
        f"Generated by `python -m wingrock.outputs.glance` from the default build's `summary.json` (reading "
        f"{summary['reading']}; `report/replication.md` has every reading, with verdicts):"
    )
    columns = {"quantity": "quantity", "paper": "paper", "ours": f"ours ({summary['reading']})"}
    body = "\n".join(markdown_table([columns[k] for k in columns], [[r[k] for k in columns] for r in rows]))
    return f"{head}\n\n{body}"


def rewrite(text: str, summary: dict) -> str:
    """``text`` (the README) with the lines between :data:`BEGIN` and :data:`END` replaced by :func:`section`."""
    start, end = text.index(BEGIN) + len(BEGIN), text.index(END)
    return f"{text[:start]}\n{section(summary)}\n{text[end:]}"


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("summary", type=Path, help="a build's summary.json")
    parser.add_argument("readme", type=Path, help="the file whose marked section is rewritten")
    args = parser.parse_args(argv)
    summary = read_json(args.summary)
    args.readme.write_text(rewrite(args.readme.read_text(), summary))


if __name__ == "__main__":
    main()
