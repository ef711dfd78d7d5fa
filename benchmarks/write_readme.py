"""Write the "Latest measured" section of benchmarks/README.md from the benchmark files of a results folder.

    python benchmarks/write_readme.py [results] [--readme benchmarks/README.md] [--print]

Reads, where they exist (a missing file is skipped and named in the section):

* ``<results>/bench_rhs.json``, ``bench_normal_form.json``, ``bench_study.json``, ``bench_ensemble.json``,
  ``bench_imports.json``: the output files of the scripts of this folder, as the commands in the README write
  them;
* ``<results>/*/benchmarks/simulation/*.json``: the pipeline's ``benchmark_simulation`` rule
  (``snakemake -c2 benchmarks``);
* every Snakemake ``benchmark:`` file, ``<results>/**/benchmarks/**/*.tsv``, summed per aircraft folder and
  rule as ``time_budget.py`` does (jobs, wall and CPU seconds, largest RSS).

and replaces the text between the two marker lines of the README (``<!-- measured:begin -->`` and
``<!-- measured:end -->``) with tables of those numbers, each with its source file and the file's
modification time (UTC). ``--print`` writes the section to stdout instead. Standard library only.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
from datetime import UTC, datetime
from pathlib import Path

BEGIN, END = "<!-- measured:begin -->", "<!-- measured:end -->"
README = Path(__file__).resolve().parent / "README.md"


def _stamp(path: Path) -> str:
    return datetime.fromtimestamp(path.stat().st_mtime, UTC).strftime("%Y-%m-%d %H:%M UTC")


def _source(path: Path, root: Path) -> str:
    return f"`{path.relative_to(root.parent) if root.parent in path.parents else path}`, {_stamp(path)}"


def _g(x, digits=3) -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "n/a"
    if isinstance(x, (int, float)) and abs(x) >= 10**digits:
        return f"{x:.0f}"
    return f"{x:.{digits}g}"


def _table(header, rows) -> list[str]:
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return out


def _load(path: Path):
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None


def simulation_section(path: Path, d: dict, root: Path) -> list[str]:
    wall, nfev = d.get("wall_s", {}), d.get("nfev", {})
    names = {
        "compiled": "numba rhs in the numba DOP853",
        "lambdify": "plain lambdify rhs in `solve_ivp`",
        "numba_rhs_scipy": "numba rhs in `solve_ivp`",
    }
    lines = [
        (
            f"Simulation benchmark ({_source(path, root)}): {_g(d.get('t_end'))} s, DOP853, rtol "
            f"{_g(d.get('rtol'))}, atol {_g(d.get('atol'))}."
        ),
        "",
    ]
    lines += _table(
        ["variant", "wall time (s)", "evaluations"],
        [[names.get(k, k), _g(v), nfev.get(k, "")] for k, v in wall.items()],
    )
    lines += [
        "",
        (
            f"Speed-up {_g(d.get('speedup'))}x; largest difference of the two histories "
            f"{_g(d.get('max_abs_diff'), 2)}; right-hand side compiled in {_g(d.get('rhs_compile_time_s'), 2)} s."
        ),
    ]
    return lines


def rhs_section(path: Path, d: dict, root: Path) -> list[str]:
    lines = [f"`bench_rhs.py` ({_source(path, root)}), {d.get('system', '')}:", ""]
    lines += simulation_section(path, d, root)[2:]
    return lines


def normal_form_section(path: Path, d: dict, root: Path) -> list[str]:
    lines = [
        (
            f"`bench_normal_form.py` ({_source(path, root)}), {d.get('system', '')}, CPU time per reduction "
            f"(best of {d.get('repeat')}), against the engine of `{d.get('reference')}`:"
        ),
        "",
    ]
    lines += _table(
        ["order", "monomials", "reference (ms)", "now (ms)", "ratio", "tangent (ms)", "largest relative difference"],
        [
            [
                r["order"],
                r["monomials"],
                _g(r["reference_ms"]),
                _g(r["now_ms"]),
                _g(r["ratio"]),
                _g(r["tangent_ms"]),
                _g(r["max_relative_difference"], 2),
            ]
            for r in d.get("rows", [])
        ],
    )
    return lines


def study_section(path: Path, d: dict, root: Path) -> list[str]:
    per, ref, ratio = (
        d.get("per_variant_ms", {}),
        d.get("reference_per_variant_ms", {}),
        d.get("ratio_to_reference", {}),
    )
    against = f", against `{d['reference']}` in the same run" if d.get("reference") else ""
    lines = [
        (
            f"`bench_study.py` ({_source(path, root)}), {d.get('aircraft')}, {d.get('variants')} variants "
            f"({d.get('rederived_variants')} re-derived), CPU time per variant{against}:"
        ),
        "",
    ]
    lines += _table(
        ["route", "reference (ms)", "now (ms)", "ratio"],
        [
            [k.replace("_", " "), _g(ref.get(k)) if k in ref else "", _g(v), _g(ratio[k]) if k in ratio else ""]
            for k, v in per.items()
        ],
    )
    diff = ", ".join(f"{k} {_g(v, 2)}" for k, v in d.get("max_relative_difference", {}).items())
    lines += [
        "",
        (
            f"One-time derivation of the parametric model {_g(d.get('derive_parametric_s'), 2)} s; speed-up "
            f"with the fifth order over re-deriving {_g(d.get('speedup_with_fifth_order'))}x; largest relative "
            f"differences to re-deriving: {diff}."
        ),
    ]
    return lines


def ensemble_section(path: Path, d: dict, root: Path) -> list[str]:
    lines = [
        (
            f"`bench_ensemble.py` ({_source(path, root)}), {d.get('aircraft')}, {d.get('members')} members in "
            f"{d.get('linear_classes')} linear classes:"
        ),
        "",
    ]
    lines += _table(
        ["step", "rate"],
        [
            ["derive the union's model", f"{_g(d.get('derive_s'))} s"],
            [
                "linear filter",
                (f"{_g(d.get('linear_classes_per_s'))} classes/s = {_g(d.get('linear_members_per_s'))} members/s"),
            ],
            [
                "linear filter, eigenvalue route (same classes)",
                f"{_g(d.get('linear_eigenvalues_s'))} s against {_g(d.get('linear_s'))} s: "
                f"{_g(d.get('linear_ratio'))}x",
            ],
            [
                "numba kernels, " + ("compiled" if d.get("kernels_compiled") else "loaded from the cache"),
                f"{_g(d.get('kernels_s'))} s: {_g(d.get('linear_ratio_with_kernels'))}x with the linear filter",
            ],
            ["full evaluation", f"{_g(d.get('full_members_per_s'))} members/s"],
            ["whole ensemble, one core (estimate)", f"{_g(d.get('whole_ensemble_one_core_s'))} s"],
        ],
    )
    return lines


def imports_section(path: Path, d: dict, root: Path) -> list[str]:
    total = d.get("total", {})
    lines = [
        (
            f"`bench_imports.py` ({_source(path, root)}): the `wingrock` imports of each workflow script, in seconds "
            f"(best of several fresh interpreters, start-up {_g(d.get('startup_s'))} s excluded), against "
            f"`{d.get('reference')}`:"
        ),
        "",
    ]
    rows = [[r["script"], _g(r["reference_s"]), _g(r["this_tree_s"])] for r in d.get("rows", [])]
    rows.append(["total", _g(total.get("reference_s"), 4), _g(total.get("this_tree_s"), 4)])
    lines += _table(["script", "reference (s)", "this tree (s)"], rows)
    return lines


def _number(text: str) -> float:
    text = (text or "").strip()
    return float("nan") if text in ("", "NA", "-") else float(text)


def time_budget(folder: Path) -> list[list]:
    """Per rule of one ``benchmarks/`` folder: [rule, jobs, wall s, CPU s, largest RSS MB], by CPU time."""
    rules: dict[str, list[float]] = {}
    for path in sorted(folder.rglob("*.tsv")):
        parts = path.relative_to(folder).parts
        rule = parts[0] if len(parts) > 1 else path.stem
        acc = rules.setdefault(rule, [0, 0.0, 0.0, float("nan")])
        acc[0] += 1
        with path.open(newline="", encoding="utf-8") as fh:
            for row in csv.DictReader(fh, delimiter="\t"):
                for k, col in ((1, "s"), (2, "cpu_time")):
                    x = _number(row.get(col))
                    acc[k] += 0.0 if math.isnan(x) else x
                rss = _number(row.get("max_rss"))
                if not math.isnan(rss):
                    acc[3] = rss if math.isnan(acc[3]) else max(acc[3], rss)
    rows = sorted(([r, *v] for r, v in rules.items()), key=lambda r: -r[3])
    if rows:
        rows.append(
            [
                "total",
                sum(r[1] for r in rows),
                sum(r[2] for r in rows),
                sum(r[3] for r in rows),
                max((r[4] for r in rows if not math.isnan(r[4])), default=float("nan")),
            ]
        )
    return rows


def section(results: Path) -> str:
    results = results.resolve()
    lines = [
        BEGIN,
        "",
        (
            f"Generated by `benchmarks/write_readme.py {results.name}` on "
            f"{datetime.now(UTC).strftime('%Y-%m-%d')}; rerun it after new measurements. Each table "
            "names its file and the file's time. The numbers depend on the machine and on its load at the "
            "time; compare only numbers measured back to back."
        ),
        "",
    ]
    missing = []
    scripts = (
        ("bench_rhs.json", rhs_section),
        ("bench_normal_form.json", normal_form_section),
        ("bench_study.json", study_section),
        ("bench_ensemble.json", ensemble_section),
        ("bench_imports.json", imports_section),
    )
    for name, fn in scripts:
        d = _load(results / name)
        if d is None:
            missing.append(f"`{results.name}/{name}`")
            continue
        lines += ["#### " + name.removesuffix(".json"), "", *fn(results / name, d, results), ""]
    sims = sorted(results.glob("*/benchmarks/simulation/*.json"))
    for path in sims:
        d = _load(path)
        if d is not None:
            lines += ["#### benchmark_simulation", "", *simulation_section(path, d, results), ""]
    if not sims:
        missing.append(f"`{results.name}/*/benchmarks/simulation/*.json`")
    for folder in sorted(p for p in results.glob("*/benchmarks") if p.is_dir()):
        rows = time_budget(folder)
        if not rows:
            continue
        newest = max(folder.rglob("*.tsv"), key=lambda p: p.stat().st_mtime)
        lines += [
            f"#### Time budget, `{folder.parent.name}`",
            "",
            (
                f"From the Snakemake `benchmark:` files in `{results.name}/{folder.parent.name}/benchmarks/` "
                f"(the latest run of each job; the newest file {_stamp(newest)}). The wall column adds up the "
                "jobs' own times, which overlap when jobs run side by side."
            ),
            "",
        ]
        lines += _table(
            ["rule", "jobs", "wall (s)", "CPU (s)", "max RSS (MB)"],
            [[r, j, f"{w:.1f}", f"{c:.1f}", "n/a" if math.isnan(m) else f"{m:.0f}"] for r, j, w, c, m in rows],
        )
        lines.append("")
    if missing:
        lines += ["Not measured in this folder: " + ", ".join(missing) + ".", ""]
    lines.append(END)
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", nargs="?", default="results")
    ap.add_argument("--readme", default=str(README))
    ap.add_argument("--print", action="store_true", help="write the section to stdout, not into the README")
    args = ap.parse_args(argv)
    results = Path(args.results)
    if not results.is_dir():
        raise SystemExit(f"{results}: no such folder (build first, or name the results folder)")
    text = section(results)
    if args.print:
        print(text)
        return 0
    readme = Path(args.readme)
    old = readme.read_text(encoding="utf-8")
    if old.count(BEGIN) != 1 or old.count(END) != 1 or old.index(BEGIN) > old.index(END):
        raise SystemExit(f"{readme}: needs exactly one {BEGIN} line followed by one {END} line")
    head, rest = old.split(BEGIN)
    tail = rest.split(END, 1)[1]
    readme.write_text(head + text + tail, encoding="utf-8")
    print(f"{readme}: measured section rewritten from {results}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
