"""The JSBSim path's cost, both sides in one run: (1) the import and the trims of one aircraft (the import of
its XML and the open-loop variant, the speed scan, JSBSim's trim and linearisation at every angle of the
configured grid) against the one-minute target; (2) what the JSBSim rules add to every Snakemake call of the
default target: a dry run (``snakemake -n``) with the repository's Snakefile against the same Snakefile
without the ``include:`` of workflow/rules/jsbsim.smk, alternating, best of ``--repeat``.

    .venv/bin/python benchmarks/bench_jsbsim.py results/bench_jsbsim.json
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from wingrock.jsbsim import analysis, fdm  # noqa: E402


def import_and_trims(cfg: dict) -> dict:
    start_wall, start_cpu = time.perf_counter(), time.process_time()
    with tempfile.TemporaryDirectory() as tmp:
        imported = analysis.import_aircraft(cfg["aircraft"], tmp)
        study = analysis.Study(imported["source"], imported["open_loop"], cfg["altitude_ft"], *cfg["speed_scan_fps"])
        a = cfg["alpha0_deg"]
        grid = np.arange(a["start"], a["stop"] + a["step"] / 2, a["step"])
        trimmed = 0
        for alpha0 in grid:
            try:
                study.trim(float(alpha0))
                trimmed += 1
            except fdm.TrimFailed:
                pass
    return {
        "aircraft": cfg["aircraft"],
        "angles": int(len(grid)),
        "trimmed": trimmed,
        "wall_s": time.perf_counter() - start_wall,
        "cpu_s": time.process_time() - start_cpu,
        "target_s": 60.0,
    }


def dry_runs(repeat: int) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        for name in ("workflow", "config", "data", "src"):
            os.symlink(ROOT / name, work / name)
        text = (ROOT / "Snakefile").read_text()
        (work / "Snakefile").write_text(text)
        (work / "Snakefile.without").write_text(
            text.replace('include: "workflow/rules/jsbsim.smk"\n', "").replace(
                'rule jsbsim:\n    """', 'rule jsbsim_unused:\n    """'
            )
        )
        without = (work / "Snakefile.without").read_text()
        # the target rule of the JSBSim path names its outputs; without the include it has none to build
        start = without.index("rule jsbsim_unused:")
        end = without.index("rule benchmarks:")
        (work / "Snakefile.without").write_text(without[:start] + without[end:])
        times = {"with_jsbsim": [], "without_jsbsim": []}
        for _ in range(repeat):
            for key, snakefile in (("with_jsbsim", "Snakefile"), ("without_jsbsim", "Snakefile.without")):
                t0 = time.perf_counter()
                subprocess.run(
                    [sys.executable, "-m", "snakemake", "-n", "-q", "--snakefile", snakefile, "-c1"],
                    cwd=work,
                    check=True,
                    capture_output=True,
                )
                times[key].append(time.perf_counter() - t0)
        shutil.rmtree(work / ".snakemake", ignore_errors=True)
    best = {k: min(v) for k, v in times.items()}
    return {**{f"{k}_s": v for k, v in best.items()}, "ratio": best["with_jsbsim"] / best["without_jsbsim"]}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("json", help="where to write the results")
    parser.add_argument("--repeat", type=int, default=5, help="dry runs of each Snakefile (best of)")
    args = parser.parse_args()
    cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["jsbsim"]
    out = {"import_and_trims": import_and_trims(cfg), "dry_run": dry_runs(args.repeat)}
    print(json.dumps(out, indent=1))
    Path(args.json).parent.mkdir(parents=True, exist_ok=True)
    Path(args.json).write_text(json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    main()
