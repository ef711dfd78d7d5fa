"""Faults a user meets with a built clone: moving or copying it, and killing a build mid-way.

Each test works on a project folder of its own: a copy of the repository's Snakefile, workflow, config, data
and the package's sources (``src/``, imported from there through ``PYTHONPATH``, as an editable install in the
folder would), built for a small target: the parsed data file, the equations of motion, their coefficient
table and the generated code of one reading. Every rule lists the package's sources it imports as inputs
(``wingrock.pipeline.source_files``), so these targets cover the paths that a move could change.
"""

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from builds import REPO_ROOT, snapshot

pytestmark = pytest.mark.build  # each test runs Snakemake on a project folder of its own

TARGETS = ["results/generic_fighter/eom/R1/coefficients.csv", "results/generic_fighter/eom/R1/code.json"]
CONFIG = {"readings": ["R1"], "reading": "R1"}
#: What may differ between two builds of the same inputs: the logs and the benchmark files hold times.
TIMED = ("logs", "benchmarks")


def make_project(folder: Path) -> Path:
    """A copy of the repository's pipeline and package sources in ``folder`` (no results, no venv)."""
    folder.mkdir(parents=True)
    for name in ("Snakefile", "workflow", "config", "data", "src"):
        source = REPO_ROOT / name
        if source.is_dir():
            shutil.copytree(source, folder / name, ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"))
        else:
            shutil.copy2(source, folder / name)
    (folder / "overrides.yaml").write_text(yaml.safe_dump(CONFIG))
    return folder


def snakemake(folder: Path, *args: str, **popen):
    """Snakemake in ``folder`` on the small targets, importing the package from ``folder/src``."""
    env = {**os.environ, "PYTHONPATH": str(folder / "src")}
    cmd = [sys.executable, "-m", "snakemake", "-c2", *TARGETS, "--configfile", "overrides.yaml", *args]
    if popen:
        return subprocess.Popen(cmd, cwd=folder, env=env, **popen)
    return subprocess.run(cmd, cwd=folder, env=env, capture_output=True, text=True)


def results(folder: Path) -> dict:
    """{path: bytes} of the results, without the timed files."""
    return {p: b for p, b in snapshot(folder / "results").items() if p.parts[1] not in TIMED}


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """A project folder built for the small targets."""
    folder = make_project(tmp_path_factory.mktemp("built") / "project")
    run = snakemake(folder)
    assert run.returncode == 0, run.stderr[-3000:]
    return folder


def test_a_moved_build_has_nothing_to_do(built, tmp_path):
    """``cp -a`` keeps the files' times, as ``mv`` does; a different depth changes every absolute path."""
    moved = tmp_path / "elsewhere" / "deeper" / "project"
    moved.parent.mkdir(parents=True)
    subprocess.run(["cp", "-a", str(built), str(moved)], check=True)
    run = snakemake(moved, "-n")
    assert run.returncode == 0, run.stderr[-3000:]
    assert "Nothing to be done" in run.stdout + run.stderr, run.stdout[-3000:]


def test_a_killed_build_resumes_to_the_same_bytes(built, tmp_path):
    """kill -9 of Snakemake and its jobs mid-way: the plain rerun stops with Snakemake's advice about the lock;
    after ``--unlock`` and ``--rerun-incomplete`` the results are byte-identical to the uninterrupted build's."""
    folder = make_project(tmp_path / "project")
    proc = snakemake(folder, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    started = folder / "results" / "generic_fighter" / "eom" / "R1" / "equations.json"
    incomplete = folder / ".snakemake" / "incomplete"
    deadline = time.monotonic() + 300
    # kill once the first job has finished and another is running (Snakemake marks its outputs incomplete)
    while not (
        (folder / "results" / "generic_fighter" / "aircraft").exists()
        and incomplete.is_dir()
        and any(incomplete.iterdir())
    ):
        assert proc.poll() is None and time.monotonic() < deadline, "the build ended before it could be killed"
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    assert not (started.exists() and (folder / TARGETS[1]).exists()), "killed too late: the build had finished"

    rerun = snakemake(folder)
    assert rerun.returncode != 0 and "--unlock" in rerun.stdout + rerun.stderr, rerun.stderr[-3000:]
    assert snakemake(folder, "--unlock").returncode == 0
    resumed = snakemake(folder, "--rerun-incomplete")
    assert resumed.returncode == 0, resumed.stderr[-3000:]
    assert results(folder) == results(built)
