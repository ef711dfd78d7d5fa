"""Shared fixtures: the repository root, the git-ignored output folder and pipeline builds.

The default aircraft is built once per session (`pipeline`): the figure tests compare it with the baselines,
and the other end-to-end tests (test aircraft, bad inputs) run in the same working directory, so that they
also check that the default aircraft's results survive them.
"""

import importlib.util
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

REPO_ROOT = Path(__file__).resolve().parents[1]
OUTPUT_DIR = REPO_ROOT / "tests" / "_output"
# Read-only inputs a pipeline run needs, linked into each Snakemake working directory.
PIPELINE_INPUTS = ("Snakefile", "workflow", "config", "data", "tests")
#: Everything a reader compares for the default aircraft: figures, their data, executed notebooks, the summary
#: and the report.
DEFAULT = "results/generic_fighter"
FIGURES = ("fig2", "fig3", "fig4", "fig5", "fig6", "fig7", "fig_bifurcation")
BUILD_TARGETS = [*(f"{DEFAULT}/{d}/{n}.{e}" for n in FIGURES for d, e in
                   (("figures", "png"), ("figures", "pdf"), ("figures", "csv"), ("notebooks", "ipynb"))),
                 f"{DEFAULT}/summary.json", f"{DEFAULT}/report/replication.md"]


def run_snakemake(workdir, targets, config_overrides=None, extra_args=(), check=True):
    """Run the repository's pipeline with ``sys.executable -m snakemake -c2`` in ``workdir``.

    ``workdir`` (created if needed) links Snakefile, workflow/, config/ and data/ from the repository,
    so every relative path of the rules works and results/ is written inside it. ``config_overrides``
    (a nested dict) is written to a YAML file passed with ``--configfile``; Snakemake merges it over
    config/config.yaml. Returns the finished process; a failed run fails the calling test with the
    end of Snakemake's output (unless ``check`` is false).
    """
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    for name in PIPELINE_INPUTS:
        if not (workdir / name).exists():
            (workdir / name).symlink_to(REPO_ROOT / name)
    cmd = [sys.executable, "-m", "snakemake", "-c2", "--directory", str(workdir)]
    if config_overrides:
        overrides = workdir / "config_overrides.yaml"
        overrides.write_text(yaml.safe_dump(config_overrides))
        cmd += ["--configfile", str(overrides)]
    cmd += [*extra_args, *targets]
    proc = subprocess.run(cmd, cwd=workdir, capture_output=True, text=True)
    if check and proc.returncode != 0:
        pytest.fail(f"snakemake failed ({proc.returncode}): {' '.join(cmd)}\n"
                    f"{proc.stdout[-3000:]}\n{proc.stderr[-5000:]}")
    return proc


@pytest.fixture(scope="session")
def repo_root():
    return REPO_ROOT


@pytest.fixture(scope="session")
def output_dir():
    """tests/_output/ (git-ignored): pipeline builds, regenerated figures, diff images."""
    OUTPUT_DIR.mkdir(parents=True, exist_ok=True)
    return OUTPUT_DIR


@pytest.fixture(scope="session")
def fresh_dir(output_dir):
    """A factory of empty folders tests/_output/<name>/ (removed first if present)."""
    def make(name):
        path = output_dir / name
        shutil.rmtree(path, ignore_errors=True)
        path.mkdir(parents=True)
        return path
    return make


@pytest.fixture(scope="session")
def pipeline(fresh_dir):
    """The working directory of one full build of the default aircraft (every figure, summary, report)."""
    workdir = fresh_dir("pipeline")
    run_snakemake(workdir, BUILD_TARGETS)
    return workdir


def snapshot(directory):
    """{relative path: bytes} of every file under ``directory`` (to show that a run left them alone)."""
    directory = Path(directory)
    return {p.relative_to(directory): p.read_bytes() for p in sorted(directory.rglob("*")) if p.is_file()}


@pytest.fixture(scope="session")
def bench_rhs():
    """benchmarks/bench_rhs.py as a module (its seeded cubic test field)."""
    spec = importlib.util.spec_from_file_location("bench_rhs", REPO_ROOT / "benchmarks" / "bench_rhs.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
