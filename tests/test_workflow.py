"""The Snakemake workflow: the DAG builds, and bad configuration values are named with their line.

That a bad input stops a real ``snakemake`` process before any job, with the same line, is checked end to end
in tests/test_bad_inputs_e2e.py."""

import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from wingrock.inputs.checks import check_inputs
from wingrock.inputs.config import ConfigError, Sources

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "config" / "config.yaml"
SCHEMA = ROOT / "config" / "schema.yaml"


@pytest.mark.build
def test_dag_builds():
    out = subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "-c2", "--forceall", "--quiet", "rules"],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert out.returncode == 0, out.stderr[-2000:]
    for rule in ("parse_appendix", "derive_eom", "analyse_linear", "write_summary"):
        assert rule in out.stdout + out.stderr


def test_shipped_config_is_valid():
    check_inputs(yaml.safe_load(CONFIG.read_text()), Sources((str(CONFIG),)), SCHEMA)


def _write(tmp_path, text):
    path = tmp_path / "config.yaml"
    path.write_text(text)
    return path


def _line(text, needle):
    return next(i for i, line in enumerate(text.splitlines(), 1) if needle in line)


@pytest.mark.parametrize(
    "old, new, needle, message",
    [
        ("kinematics: exact", "kinematics: exakt", "kinematics:", "'exakt' is not one of"),
        ("  points: 201", "  points: 1", "points:", "1 is less than the minimum of 2"),
        ("cases_deg: []", "cases_deg: [29.1, 95.0]", "cases_deg:", "95.0 is greater than or equal"),
        ("reading: R1", "reading: R1\ncolour: blue", "colour:", "unknown config key 'colour'"),
        ("cases_deg: []", "cases_deg: [29.1, 29.15]", "cases_deg:", "29.15 has more than one decimal"),
        (
            "  limit_cycle_deg: stated",
            "  limit_cycle_deg: later",
            "limit_cycle_deg:",
            "config key 'figure_angles.limit_cycle_deg'",
        ),
        ("  sweep_deg: auto", "  sweep_deg: [30.0, 45.0]", "sweep_deg:", "45.0 deg lies outside the validity range"),
    ],
)
def test_bad_config_value_names_file_line_and_key(tmp_path, old, new, needle, message):
    text = CONFIG.read_text().replace(old, new)
    path = _write(tmp_path, text)
    with pytest.raises(ConfigError) as err:
        check_inputs(yaml.safe_load(text), Sources((str(path),)), SCHEMA)
    assert str(err.value).startswith(f"{path}:{_line(text, needle)}:"), str(err.value)
    assert message in str(err.value)
