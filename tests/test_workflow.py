"""The Snakemake workflow: the DAG builds, and bad configuration values are named with their line."""

import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from wingrock.checks import check_inputs
from wingrock.config import ConfigError, Sources

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "config" / "config.yaml"
SCHEMA = ROOT / "config" / "schema.yaml"


def test_dag_builds():
    out = subprocess.run([sys.executable, "-m", "snakemake", "-n", "-c2", "--forceall", "--quiet", "rules"],
                         cwd=ROOT, capture_output=True, text=True)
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


@pytest.mark.parametrize("old, new, needle, message", [
    ("kinematics: exact", "kinematics: exakt", "kinematics:", "'exakt' is not one of"),
    ("  points: 201", "  points: 1", "points:", "1 is less than the minimum of 2"),
    ("cases_deg: []", "cases_deg: [29.1, 95.0]", "cases_deg:", "95.0 is greater than or equal"),
    ("reading: R1", "reading: R1\ncolour: blue", "colour:", "unknown config key 'colour'"),
    ("cases_deg: []", "cases_deg: [29.1, 29.15]", "cases_deg:", "29.15 has more than one decimal"),
    ("  limit_cycle_deg: stated", "  limit_cycle_deg: later", "limit_cycle_deg:", "config key 'figure_angles.limit_cycle_deg'"),
    ("  sweep_deg: auto", "  sweep_deg: [30.0, 45.0]", "sweep_deg:", "45.0 deg lies outside the validity range"),
])
def test_bad_config_value_names_file_line_and_key(tmp_path, old, new, needle, message):
    text = CONFIG.read_text().replace(old, new)
    path = _write(tmp_path, text)
    with pytest.raises(ConfigError) as err:
        check_inputs(yaml.safe_load(text), Sources((str(path),)), SCHEMA)
    assert str(err.value).startswith(f"{path}:{_line(text, needle)}:"), str(err.value)
    assert message in str(err.value)


def test_snakemake_stops_on_a_bad_config_with_the_message(tmp_path):
    text = CONFIG.read_text().replace("kinematics: exact", "kinematics: exakt")
    path = _write(tmp_path, text)
    out = subprocess.run([sys.executable, "-m", "snakemake", "-n", "-c1", "--configfile", str(path)],
                         cwd=ROOT, capture_output=True, text=True)
    assert out.returncode != 0
    assert "config key 'kinematics'" in out.stderr + out.stdout


def test_a_bad_data_file_stops_the_run_at_start_and_names_the_line(tmp_path):
    good = (ROOT / "data" / "generic_fighter.txt").read_text(encoding="utf-8")
    bad = tmp_path / "bad_fighter.txt"
    bad.write_text(good.replace("0.4            beta^3", "0.4            beta^2"), encoding="utf-8")
    line = next(i for i, t in enumerate(bad.read_text().splitlines(), 1) if "beta^2    " in t and "0.4" in t)
    for name in ("workflow", "config", "Snakefile"):
        (tmp_path / name).symlink_to(ROOT / name)
    cmd = [sys.executable, "-m", "snakemake", "-c1", "results/bad_fighter/aircraft/R1.json", "--config", f"aircraft={bad}"]
    out = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True)
    assert out.returncode != 0
    assert f"{bad}:{line}: symmetry violation" in out.stderr
    assert not (tmp_path / "results").exists()  # checked before any job ran
