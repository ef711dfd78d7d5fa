"""Shared fixtures: the repository root, the git-ignored output folder and a Snakemake runner."""

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

REPO_ROOT = Path(__file__).resolve().parents[1]
OUTPUT_DIR = REPO_ROOT / "tests" / "_output"
# Read-only inputs a pipeline run needs, linked into each Snakemake working directory.
PIPELINE_INPUTS = ("workflow", "config", "data")


@pytest.fixture(scope="session")
def repo_root():
    return REPO_ROOT


@pytest.fixture(scope="session")
def output_dir():
    """tests/_output/ (git-ignored): regenerated figures, diff images, pipeline runs."""
    OUTPUT_DIR.mkdir(parents=True, exist_ok=True)
    return OUTPUT_DIR


@pytest.fixture
def run_snakemake(request, output_dir):
    """Build pipeline targets with a reduced configuration, outside the real results/.

    ``run_snakemake(targets, config_overrides=None, snakefile=None, extra_args=())``
    runs ``sys.executable -m snakemake -c2`` with the repository Snakefile (or
    ``snakefile``) in a fresh working directory tests/_output/snakemake/<test>/
    that links workflow/, config/ and data/ from the repository, so every
    relative path of the rules works and results/ is written there.
    ``config_overrides`` is a (nested) dict written to a YAML file and passed
    with ``--configfile``; Snakemake merges it recursively over
    config/config.yaml. Returns the working directory; a failed run fails the
    test with the end of Snakemake's output.
    """

    def run(targets, config_overrides=None, snakefile=None, extra_args=()):
        workdir = output_dir / "snakemake" / re.sub(r"[^\w.-]+", "_", request.node.name)
        shutil.rmtree(workdir, ignore_errors=True)
        workdir.mkdir(parents=True)
        for name in PIPELINE_INPUTS:
            if (REPO_ROOT / name).exists():
                (workdir / name).symlink_to(REPO_ROOT / name)
        cmd = [sys.executable, "-m", "snakemake", "-c2",
               "--snakefile", str(snakefile or REPO_ROOT / "Snakefile"),
               "--directory", str(workdir)]
        if config_overrides:
            overrides = workdir / "config_overrides.yaml"
            overrides.write_text(yaml.safe_dump(config_overrides))
            cmd += ["--configfile", str(overrides)]
        cmd += [*extra_args, *targets]
        proc = subprocess.run(cmd, cwd=workdir, capture_output=True, text=True)
        if proc.returncode != 0:
            pytest.fail(f"snakemake failed ({proc.returncode}): {' '.join(cmd)}\n"
                        f"{proc.stdout[-3000:]}\n{proc.stderr[-5000:]}")
        return workdir

    return run
