"""benchmarks/time_budget.py on a synthetic folder of Snakemake benchmark files."""

import csv
import subprocess
import sys

import pytest

HEADER = "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"


def _tsv(path, *rows):
    """A benchmark file with rows (s, max_rss, cpu_time)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(HEADER + "".join(f"{s}\t0:00:0{int(s)}\t{rss}\t1\t1\t1\t0\t0\t50\t{cpu}\n" for s, rss, cpu in rows))


@pytest.mark.build
def test_time_budget_per_rule(tmp_path, repo_root):
    bench = tmp_path / "results" / "benchmarks"
    _tsv(bench / "simulate_case" / "R1_29.1.tsv", (2.5, 200.0, 2.0))
    _tsv(bench / "simulate_case" / "R1_31.0.tsv", (3.5, 250.5, 3.25))
    _tsv(bench / "derive_mts.tsv", (1.25, 80.0, "NA"), (1.0, "NA", 0.75))  # two runs, unmeasured cells
    out = tmp_path / "budget"
    proc = subprocess.run(
        [
            sys.executable,
            str(repo_root / "benchmarks" / "time_budget.py"),
            str(tmp_path / "results"),
            "--out",
            str(out),
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    with open(f"{out}.csv", newline="") as fh:
        reader = csv.DictReader(fh)
        rows = {r["rule"]: r for r in reader}
    assert reader.fieldnames == ["rule", "jobs", "wall_s", "cpu_s", "max_rss_mb"]
    assert list(rows) == ["simulate_case", "derive_mts", "total"]  # by CPU time
    got = {rule: [float(r[c]) for c in reader.fieldnames[1:]] for rule, r in rows.items()}
    assert got["simulate_case"] == pytest.approx([2, 6.0, 5.25, 250.5])
    assert got["derive_mts"] == pytest.approx([1, 2.25, 0.75, 80.0])
    assert got["total"] == pytest.approx([3, 8.25, 6.0, 250.5])
    md = (tmp_path / "budget.md").read_text()
    assert proc.stdout == md
    assert md.splitlines()[0] == "| rule | jobs | wall (s) | CPU (s) | max RSS (MB) |"
    assert "| simulate_case | 2 | 6.0 | 5.2 | 250 |" in md and "| total | 3 | 8.2 | 6.0 | 250 |" in md
