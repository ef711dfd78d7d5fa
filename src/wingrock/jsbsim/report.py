"""The summary and report of a JSBSim aircraft: what the import held and dropped, the trims, the onset in
JSBSim and in both frames with the budget, and JSBSim's open-loop simulations."""

from __future__ import annotations

import math

from wingrock.files import markdown_table
from wingrock.jsbsim import catalog

__all__ = ["summary", "report"]


def _fmt(x, digits=4):
    return "-" if x is None or (isinstance(x, float) and not math.isfinite(x)) else f"{x:.{digits}f}"


def summary(model: dict, trims: dict, onsets: dict, sims: list[dict], models: list[dict], sweep: list[dict]) -> dict:
    """summary.json of a JSBSim aircraft."""
    first = {k: (v[0]["refined_deg"] if v else None) for k, v in onsets["onsets"].items()}
    return {
        "aircraft": model["aero"]["name"],
        "source": catalog.display(model["source"]),
        "held_at_trim": model["aero"]["held"],
        "open_loop": {
            **{k: model["open_loop"][k] for k in ("driven", "held", "throttle_gain")},
            "removed": [catalog.display(r) for r in model["open_loop"]["removed"]],
        },
        "trims": {
            "count": len(trims["trims"]),
            "alpha0_deg": [t["alpha0_deg"] for t in trims["trims"]],
            "V_fps": [t["V_fps"] for t in trims["trims"]],
            "failures": trims["failures"],
        },
        "onset_deg": first,
        "crossings": onsets["onsets"],
        "budget": onsets["budget"],
        "reference_deg": onsets["reference_deg"],
        "max_eigenvalue_gap_1_s": onsets["max_eigenvalue_gap"],
        "statement": onsets["statement"],
        "sensitivity": onsets["sensitivity"],
        "simulations": {f"{s['alpha0_deg']:.1f}": s for s in sims},
        "paper_frame_models": {f"{m['alpha0_deg']:.1f}": m for m in models},
        "sweep": [
            {k: r.get(k) for k in ("alpha0_deg", "outcome", "beta_amplitude_rad", "phi_amplitude_rad", "statement")}
            for r in sorted(sweep, key=lambda r: r["alpha0_deg"])
        ],
    }


def report(summary: dict) -> str:
    """report/jsbsim.md."""
    s = summary
    lines = [f"# {s['aircraft']}: wing-rock onset in JSBSim and in the project's frames", ""]
    lines += [
        f"Source: `{s['source']}`; open-loop variant: the flight control system removed "
        f"({'; '.join(s['open_loop']['removed']) or 'none'}), the primary surfaces driven by the trim's "
        f"commands only ({', '.join(s['open_loop']['driven'])}), held at trim: "
        f"{', '.join(s['open_loop']['held']) or 'none'}.",
        "",
    ]
    lines += ["## What the frames hold at each trim", ""]
    lines += markdown_table(["property", "held because"], [[f"`{k}`", v] for k, v in s["held_at_trim"].items()])
    t = s["trims"]
    if not t["count"]:
        lines += ["", "## Trims (JSBSim's FGTrim, 1-g level flight)", "", f"{s['statement']}.", ""]
        return "\n".join(lines)
    lines += [
        "",
        f"## Trims (JSBSim's FGTrim, 1-g level flight, reference trim for the paper's frame at "
        f"{s['reference_deg']:.2f} deg)",
        "",
        f"{t['count']} trims from {t['alpha0_deg'][0]:.2f} to {t['alpha0_deg'][-1]:.2f} deg, V from "
        f"{t['V_fps'][0]:.1f} to {t['V_fps'][-1]:.1f} ft/s.",
    ]
    for f in t["failures"]:
        lines.append(f"- no trim at {f['alpha0_deg']:.2f} deg: {f['reason']}")
    lines += ["", "## Dutch-roll crossings (refined by trimming at the crossing)", ""]
    rows = []
    for frame, found in s["crossings"].items():
        for o in found or [{"refined_deg": None, "kind": "no crossing"}]:
            rows.append([frame, _fmt(o["refined_deg"]), o["kind"]])
    lines += markdown_table(["frame", "alpha0 (deg)", "Re lambda_DR"], rows)
    if s["max_eigenvalue_gap_1_s"] is not None:
        lines += [
            "",
            f"Largest gap between the extended frame's and JSBSim's Dutch-roll eigenvalue over the trims: "
            f"{s['max_eigenvalue_gap_1_s']:.2e} 1/s.",
            "",
        ]
    else:
        lines += ["", "No trim has a Dutch roll (an oscillatory lateral mode).", ""]
    b = s["budget"]
    lines += ["## Onset budget (first loss of Dutch-roll stability, on the trim grid)", ""]
    if b["defined"]:
        lines += [
            f"The paper's frame has its onset at {_fmt(b['paper_deg'], 3)} deg, the extended frame at "
            f"{_fmt(b['extended_deg'], 3)} deg: a shift of {_fmt(b['shift_deg'], 3)} deg, shared (Shapley "
            "shares, which add up to the shift) as",
            "",
        ]
        lines += markdown_table(["term", "share (deg)"], [[k, _fmt(v, 3)] for k, v in b["shares_deg"].items()])
    else:
        lines.append(
            "The budget is not defined: one of the frames has no onset in the range "
            f"(paper's frame {_fmt(b['paper_deg'], 3)}, extended {_fmt(b['extended_deg'], 3)} deg)."
        )
    lines += ["", "## JSBSim's open-loop simulations", ""]
    rows = []
    for key, r in s["simulations"].items():
        if not r.get("trimmed", True):
            rows.append([key, "-", "-", "-", "-", "-", r["statement"]])
            continue
        rows.append(
            [
                key,
                _fmt(r["beta_amplitude_rad"]),
                _fmt(r["phi_amplitude_rad"]),
                _fmt(r["frequency_rad_s"]),
                _fmt(r["theta_mean_offset_rad"]),
                f"{r['surfaces_moved_rad']:.1e}",
                r["statement"],
            ]
        )
    lines += markdown_table(
        [
            "alpha0 (deg)",
            "beta (rad)",
            "phi (rad)",
            "omega (rad/s)",
            "theta mean - trim (rad)",
            "surfaces moved (rad)",
            "what JSBSim shows",
        ],
        rows,
    )
    lines += [
        "",
        "Amplitudes are half the peak-to-peak excursion over the last measured window. The F-16's large cycles "
        "are irregular from cycle to cycle, and a long run depends on the trim to its last digits: the "
        "measurements are those of this run.",
        "",
    ]
    lines += _sensitivity_section(s)
    lines += _sweep_section(s)
    lines += _models_section(s)
    return "\n".join(lines)


def _sensitivity_section(s: dict) -> list[str]:
    """Which table drives the onset (fig_jsbsim_sensitivity)."""
    sens = s["sensitivity"]
    if not sens:
        return []
    rows = [
        [f"`{r['function']}`", r["axis"], f"{r['dalpha_dlns_deg']:+.3f}", f"{r['shift_10pct_deg']:+.3f}"]
        for r in sens["rows"]
        if abs(r["dalpha_dlns_deg"]) > 1e-9
    ]
    lines = [
        "## Which table drives the onset (fig_jsbsim_sensitivity)",
        "",
        f"The extended frame's Hopf point at {sens['hopf_deg']:.4f} deg moves, per relative change of each "
        "function of the side force and the rolling and yawing moments (the functions that vanish there are "
        "left out), by:",
        "",
    ]
    lines += markdown_table(["function", "axis", "d alpha_H / d ln s (deg)", "for +10 % (deg)"], rows)
    lines.append("")
    return lines


def _sweep_section(s: dict) -> list[str]:
    """Where JSBSim's aircraft rocks along alpha0 (fig_jsbsim_bifurcation)."""
    lines = ["## Where JSBSim's aircraft rocks (fig_jsbsim_bifurcation)", ""]
    rows = [
        [
            f"{r['alpha0_deg']:.1f}",
            r.get("outcome") or "-",
            _fmt(r["beta_amplitude_rad"], 3),
            _fmt(r["phi_amplitude_rad"], 3),
        ]
        for r in s["sweep"]
    ]
    lines += markdown_table(["alpha0 (deg)", "JSBSim's motion", "beta amplitude (rad)", "phi amplitude (rad)"], rows)
    lines.append("")
    return lines


def _cell(r: dict) -> str:
    if r.get("beta_amplitude_rad") is None or "sustained" in r["statement"]:
        return r["statement"]
    return f"{r['statement']}; beta {r['beta_amplitude_rad']:.3f}, phi {r['phi_amplitude_rad']:.3f} rad"


def _models_section(s: dict) -> list[str]:
    """JSBSim beside the project's frames at each simulated angle, and the gaps with their causes."""
    lines = ["## JSBSim beside the project's models", ""]
    rows = []
    for key, m in s["paper_frame_models"].items():
        jsb = s["simulations"].get(key, {})
        if not m.get("trimmed", False):
            rows.append([key, jsb.get("statement", "-"), "-", m["statement"], "-", "-"])
            continue
        sims = m["simulations"]
        rows.append(
            [
                key,
                jsb["statement"],
                _cell(sims["extended"]),
                _cell(sims["table"]),
                _cell(sims["fit"]),
                m["theory"]["statement"],
            ]
        )
    lines += markdown_table(
        [
            "alpha0 (deg)",
            "JSBSim (open loop, every degree of freedom)",
            "extended frame, tables (constant V)",
            "paper's frame, tables",
            "paper's frame, polynomial fit",
            "theory at the default order (paper's frame, fit)",
        ],
        rows,
    )
    lines += ["", "Where each gap comes from:", ""]
    b = s["budget"]
    if b["defined"]:
        lines.append(
            f"- **frame**: the paper's frame loses Dutch-roll stability at {_fmt(b['paper_deg'], 3)} deg, "
            f"JSBSim (and the extended frame) at {_fmt(b['extended_deg'], 3)} deg (the budget above); above "
            "the paper's onset that frame has neither the side force's damping nor the speed, altitude and "
            "mean angle of attack that JSBSim's aircraft trades during the motion. The extended frame has "
            "JSBSim's linear motion and its own angle of attack but keeps the trim's speed: the gap from its "
            "simulation to JSBSim's is the speed and the altitude."
        )
    for key, m in s["paper_frame_models"].items():
        if not m.get("trimmed", False):
            continue
        table, fit = m["dutch_roll"]["table"], m["dutch_roll"]["fit"]
        worst = {
            name: max(p["max"] for part, p in parts.items() if part == "static")
            for name, parts in m["fit"]["residuals"].items()
        }
        box = m["fit"]["box"]
        lines.append(
            f"- **fit** at {key} deg: the fit keeps the tables' slopes at the trim (Dutch roll "
            f"{table[0]:.5f}{table[1]:+.5f}j 1/s from the tables, {fit[0]:.5f}{fit[1]:+.5f}j 1/s from the fit); its "
            f"largest residual over the box (|alpha - alpha0| <= {box['alpha_rad']:g} rad, |beta| <= "
            f"{box['beta_rad']:g} rad) is {worst['C_l']:.4f} in C_l, {worst['C_m']:.4f} in C_m and {worst['C_n']:.4f} "
            f"in C_n, and "
            + (
                f"it stands for the tables (residual below 5 % of their range) up to |beta| = "
                f"{m['fit']['stands_to_beta_rad']:.2f} rad."
                if m["fit"]["stands_to_beta_rad"] > 0
                else "nowhere in the box does it stay within 5 % of the tables' range: no polynomial of these "
                "degrees follows the tables' kinks."
            )
        )
        lines.append(
            f"- **order** at {key} deg: the theory at order {m['theory']['order']} of the fit "
            f"(mu = {_fmt(m['theory']['mu'])}, p1 = {_fmt(m['theory']['p1'])}) beside the fit's simulation."
        )
    lines.append("")
    return lines
