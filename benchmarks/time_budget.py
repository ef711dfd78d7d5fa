"""Time budget of a build per rule, from Snakemake's ``benchmark:`` files.

    python benchmarks/time_budget.py results [--out results/time_budget]

Reads every ``benchmarks/**/*.tsv`` below ``<results>``; the rule is the file's first folder below
``benchmarks/`` (``simulate_case/R1_31.0.tsv``) or, for a file directly there, its name
(``derive_mts.tsv``). Writes ``<out>.md`` and ``<out>.csv`` (and prints the Markdown): per rule
the number of benchmark files (jobs), the total wall and CPU seconds over their rows (columns
``s`` and ``cpu_time``) and the largest ``max_rss`` (MB), rules by CPU time, then a total row.
Cells Snakemake could not measure (``NA``) are left out of the sums. Rules without a
``benchmark:`` directive are not counted.
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
from pathlib import Path

from wingrock.files import markdown_table, write_table

COLUMNS = ("rule", "jobs", "wall_s", "cpu_s", "max_rss_mb")
#: The columns of Snakemake's benchmark files that are read.
MEASURED = ("s", "cpu_time", "max_rss")
TOTAL = "total"


def _number(text: str) -> float:
    return float("nan") if text.strip() in ("", "NA") else float(text)


def read_benchmarks(results: Path) -> dict[str, list[list[dict[str, float]]]]:
    """{rule: per benchmark file (job), its rows as {column of MEASURED: value}}, from every ``benchmarks/``
    folder below ``results`` (results/<aircraft>/benchmarks/, results/shared/benchmarks/, ...)."""
    runs: dict[str, list[list[dict[str, float]]]] = {}
    roots = sorted(p for p in Path(results).rglob("benchmarks") if p.is_dir())
    for root, path in ((r, p) for r in roots for p in sorted(r.rglob("*.tsv"))):
        parts = path.relative_to(root).parts
        rule = parts[0] if len(parts) > 1 else path.stem
        with open(path, encoding="utf-8", newline="") as fh:
            rows = [{k: _number(row[k]) for k in MEASURED} for row in csv.DictReader(fh, delimiter="\t")]
        runs.setdefault(rule, []).append(rows)
    return runs


def _nansum(values) -> float:
    return sum(v for v in values if not math.isnan(v))


def _nanmax(values) -> float:
    finite = [v for v in values if not math.isnan(v)]
    return max(finite) if finite else float("nan")


def budget(results: Path) -> dict[str, list]:
    """The table as {column: values}, rules by total CPU time (largest first), then the total."""
    rows = []
    for rule, files in read_benchmarks(results).items():
        runs = [row for job in files for row in job]
        rows.append(
            (
                rule,
                len(files),
                _nansum(r["s"] for r in runs),
                _nansum(r["cpu_time"] for r in runs),
                _nanmax(r["max_rss"] for r in runs),
            )
        )
    rows.sort(key=lambda r: (-r[3], r[0]))
    rows.append(
        (
            TOTAL,
            sum(r[1] for r in rows),
            sum(r[2] for r in rows),
            sum(r[3] for r in rows),
            _nanmax([r[4] for r in rows]),
        )
    )
    return {name: [r[i] for r in rows] for i, name in enumerate(COLUMNS)}


def markdown(table: dict[str, list]) -> str:
    rows = [
        (rule, jobs, f"{wall:.1f}", f"{cpu:.1f}", "n/a" if math.isnan(rss) else f"{rss:.0f}")
        for rule, jobs, wall, cpu, rss in zip(*(table[c] for c in COLUMNS))
    ]
    header = ("rule", "jobs", "wall (s)", "CPU (s)", "max RSS (MB)")
    return "\n".join(markdown_table(header, rows)) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", type=Path, help="the results folder holding benchmarks/")
    ap.add_argument("--out", type=Path, help="output stem (default: <results>/time_budget)")
    args = ap.parse_args(argv)
    out = args.out or args.results / "time_budget"
    table = budget(args.results)
    text = markdown(table)
    Path(f"{out}.md").write_text(text, encoding="utf-8")
    write_table(f"{out}.csv", table)
    print(text, end="")


if __name__ == "__main__":
    sys.exit(main())
