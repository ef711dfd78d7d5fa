"""Checks at workflow start: the bad-input corpus, source attribution, command-line numbers, run_step."""

import errno
import logging
import os
import tempfile
from pathlib import Path
from types import SimpleNamespace

import pytest
import yaml
from bad_inputs import CASES, ROOT, prepare
from snakemake.cli import parse_config
from snakemake.utils import update_config

from wingrock import pipeline
from wingrock.errors import InputError
from wingrock.inputs.checks import check_at_start, check_cache_dir, check_inputs
from wingrock.inputs.config import Sources, coerce_numbers, load_schema
from wingrock.numerics import codegen

SCHEMA = load_schema(ROOT / "config" / "schema.yaml")


def snakemake_config(args):
    """(config, Sources) as Snakemake 9 builds them from config/config.yaml and ``args``, coerced as at start."""
    files, items = ["config/config.yaml"], []
    for flag, value in zip(args, args[1:]):
        if flag == "--configfile":
            files.append(value)
    if "--config" in args:
        items = args[args.index("--config") + 1 :]
    config = {}
    for f in files:
        update_config(config, yaml.safe_load((ROOT / f).read_text(encoding="utf-8")))
    command_line = parse_config(items)
    update_config(config, command_line)
    return coerce_numbers(config, SCHEMA), Sources(tuple(files), command_line)


@pytest.fixture(autouse=True)
def at_repo_root(monkeypatch):
    monkeypatch.chdir(ROOT)  # the workflow's relative paths (config/, data/) as Snakemake sees them


def test_shipped_inputs_pass():
    check_inputs(*snakemake_config([]))


def test_readme_custom_aircraft_command_passes():
    args = ["--config", "aircraft=data/generic_fighter.txt", "readings=[R1]", "cases_deg=[29.1,29.4,31.0]"]
    config, sources = snakemake_config(args)
    assert config["cases_deg"] == [29.1, 29.4, 31.0] and config["readings"] == ["R1"]
    check_inputs(config, sources)


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_bad_input_gives_its_one_line(case, tmp_path):
    args, message = prepare(case, tmp_path)
    with pytest.raises(InputError) as err:
        check_inputs(*snakemake_config(args))
    assert str(err.value) == message
    assert "\n" not in str(err.value)


def test_corpus_covers_data_file_config_and_command_line():
    assert len(CASES) >= 25 and len({c.id for c in CASES}) == len(CASES)
    assert sum(c.data is not None for c in CASES) >= 10
    assert sum(c.configfile is not None and not c.config for c in CASES) >= 10
    assert sum(bool(c.config) and c.data is None for c in CASES) >= 5


def test_source_is_the_last_file_that_sets_the_key(tmp_path):
    first, second = tmp_path / "a.yaml", tmp_path / "b.yaml"
    first.write_text("simulation:\n  dt_s: 0.01\n  t_end_s: 300.0\n")
    second.write_text("# override\n\nsimulation:\n  t_end_s: 100.0\n")
    sources = Sources(("config/config.yaml", str(first), str(second)), {})
    assert sources.locate(["simulation", "t_end_s"]) == f"{second}:4"
    assert sources.locate(["simulation", "dt_s"]) == f"{first}:2"
    assert sources.locate(["kinematics"]).startswith("config/config.yaml:")
    with_cli = Sources(sources.files, {"simulation": {"t_end_s": "50"}})
    assert with_cli.locate(["simulation", "t_end_s"]) == "--config simulation={t_end_s: 50}"
    assert with_cli.locate(["simulation", "dt_s"]) == f"{first}:2"


def test_misspelt_key_with_a_mapping_value_is_reported_on_its_own_line(tmp_path):
    path = tmp_path / "c.yaml"
    path.write_text("kinematics: exact\nalpha0_grd:\n  start_deg: 20.0\n")
    assert Sources((str(path),)).locate(["alpha0_grd"]) == f"{path}:2"


def test_numeric_strings_become_numbers_only_where_the_schema_expects_numbers():
    config = {
        "cases_deg": ["29.1", "31"],
        "reading": "12",
        "alpha0_grid": {"points": "201", "start_deg": "2e1"},
        "continuation": {"sweep_deg": ["auto", "nan", "1,5"]},
    }
    out = coerce_numbers(config, SCHEMA)
    assert out == {
        "cases_deg": [29.1, 31],
        "reading": "12",
        "alpha0_grid": {"points": 201, "start_deg": 20.0},
        "continuation": {"sweep_deg": ["auto", "nan", "1,5"]},
    }
    assert isinstance(out["alpha0_grid"]["points"], int)


def test_what_snakemake_passes_for_readings_and_reading():
    assert parse_config(["readings=[R1]", "reading=R2", "cases_deg=[29.1,29.4]", "t_end_s=300"]) == {
        "readings": ["R1"],
        "reading": "R2",
        "cases_deg": ["29.1", "29.4"],
        "t_end_s": 300,
    }


def _fake_step(tmp_path, rule="simulate_case"):
    code = str(pipeline.PACKAGE_DIR / "numerics" / "simulate.py")
    return SimpleNamespace(rule=rule, input=["results/aircraft/R1.json", code], log=[str(tmp_path / "step.log")])


@pytest.mark.parametrize(
    "exc, text",
    [
        (OverflowError("math range error"), "OverflowError: math range error"),
        (KeyError("beta"), "KeyError: 'beta'"),
        (InputError("data/x.txt:3", "bad", "1e30"), "data/x.txt:3: bad (1e30)"),
        (ZeroDivisionError(), "ZeroDivisionError"),
        (RuntimeError("two\n  lines"), "RuntimeError: two lines"),
    ],
)
def test_run_step_turns_any_exception_into_one_line(tmp_path, capsys, exc, text):
    def main(sm):
        raise exc

    step = _fake_step(tmp_path)
    with pytest.raises(SystemExit) as stop:
        pipeline.run_step(main, step)
    logging.shutdown()
    assert stop.value.code == 1
    line = f"rule simulate_case (inputs: results/aircraft/R1.json): {text}"
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].endswith(line), err
    log = (tmp_path / "step.log").read_text()
    assert line in log and "Traceback (most recent call last)" in log


def test_the_shipped_configuration_restates_the_library_defaults():
    """config/config.yaml names the library defaults its simulation, continuation and ensemble values restate."""
    from wingrock.numerics import continuation, signals, simulate
    from wingrock.studies import ensemble

    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text(encoding="utf-8"))
    sim, cont = config["simulation"], config["continuation"]
    assert (sim["rtol"], sim["atol"], sim["dt_s"], sim["window_s"]) == (
        simulate.RTOL,
        simulate.ATOL,
        simulate.DT_S,
        signals.WINDOW_S,
    )
    assert (cont["orbit_dsmax"], cont["timeout_s"]) == (continuation.ORBIT_DSMAX, continuation.TIMEOUT_S)
    assert {k: config["ensemble"][k] for k in ensemble.CRITERIA} == ensemble.CRITERIA


def test_the_schema_bounds_are_the_data_files_plausible_ranges():
    """config/schema.yaml bounds the initial attitude and the angles as wingrock.inputs.aircraft.RANGES does."""
    from wingrock.inputs.aircraft import RANGES

    attitude = SCHEMA["properties"]["simulation"]["properties"]["initial_attitude"]["oneOf"][1]["properties"]
    for name, bounds in attitude.items():
        assert (bounds["minimum"], bounds["maximum"]) == RANGES[f"initial_{name}"]
    angle = SCHEMA["properties"]["cases_deg"]["items"]
    assert (angle["exclusiveMinimum"], angle["exclusiveMaximum"]) == RANGES["alpha0_min"] == RANGES["limit_cycle_deg"]


def _workflow(items=(), configfiles=()):
    """The attributes of Snakemake 9's ``workflow`` that :func:`check_at_start` reads, for config/config.yaml,
    the files ``configfiles`` and the ``--config`` items ``items``: the merged configuration with the command
    line's values as Snakemake passes them (strings inside lists), the Snakefile's and the command line's files."""
    config = {}
    for f in ("config/config.yaml", *configfiles):
        update_config(config, yaml.safe_load((ROOT / f).read_text(encoding="utf-8")))
    command_line = parse_config(list(items))
    update_config(config, command_line)
    settings = SimpleNamespace(configfiles=list(configfiles), config=command_line)
    return SimpleNamespace(config=config, configfiles=[*configfiles, "config/config.yaml"], config_settings=settings)


def test_check_at_start_types_command_line_numbers_in_place_and_creates_the_cache(tmp_path, monkeypatch):
    """Good inputs pass; the list items Snakemake passes as strings become numbers in ``workflow.config`` itself
    (the dict the rules read), and the compile cache folder exists afterwards."""
    monkeypatch.setenv(codegen.CACHE_ENV, str(tmp_path / "cache" / "rhs"))
    workflow = _workflow(["readings=[R1]", "cases_deg=[29.1,29.4]"])
    config = workflow.config
    assert config["cases_deg"] == ["29.1", "29.4"]
    check_at_start(workflow)
    assert workflow.config is config and config["cases_deg"] == [29.1, 29.4] and config["readings"] == ["R1"]
    assert (tmp_path / "cache" / "rhs").is_dir()


@pytest.mark.parametrize("bad", ["input", "cache"])
def test_check_at_start_prints_the_one_line_and_exits_1(tmp_path, monkeypatch, capsys, bad):
    """A bad input (an angle given on the command line outside the validity range) or a compile cache folder that
    is a file: exactly its one line on stderr, nothing on stdout, exit status 1."""
    blocker = tmp_path / "a_file"
    blocker.write_text("not a folder")
    monkeypatch.setenv(codegen.CACHE_ENV, str(blocker if bad == "cache" else tmp_path / "cache"))
    items = ["cases_deg=[29.1,45]"] if bad == "input" else []
    expected = {
        "input": "--config cases_deg=[29.1,45]: config key 'cases_deg.1': 45 deg lies outside the validity range "
        "[20, 40] deg declared in data/generic_fighter.txt",
        "cache": f"environment variable {codegen.CACHE_ENV}: the compile cache must be a folder this user can write "
        f"to; remove the file {blocker} or set {codegen.CACHE_ENV} to another folder ({blocker}: File exists)",
    }[bad]
    with pytest.raises(SystemExit) as stop:
        check_at_start(_workflow(items))
    assert stop.value.code == 1
    assert capsys.readouterr() == ("", expected + "\n")


def test_check_at_start_checks_against_the_schema_it_is_given(tmp_path, monkeypatch, capsys):
    """With a schema whose t_end_s maximum (500) is below the shipped configuration's 600 s, the shipped inputs
    are refused at config/config.yaml's line of t_end_s: the given schema, not the shipped one, is checked."""
    monkeypatch.setenv(codegen.CACHE_ENV, str(tmp_path / "cache"))
    shipped = (ROOT / "config" / "schema.yaml").read_text(encoding="utf-8")
    old = "t_end_s: {type: number, minimum: 50, maximum: 100000}"
    assert shipped.count(old) == 1
    schema = tmp_path / "schema.yaml"
    schema.write_text(shipped.replace(old, old.replace("100000", "500")), encoding="utf-8")
    line = next(i for i, text in enumerate(Path("config/config.yaml").read_text().splitlines(), 1) if "t_end_s" in text)
    with pytest.raises(SystemExit) as stop:
        check_at_start(_workflow(), schema_path=schema)
    assert stop.value.code == 1
    err = capsys.readouterr().err
    assert (
        err == f"config/config.yaml:{line}: config key 'simulation.t_end_s': 600.0 is greater than the maximum of 500\n"
    )


def test_a_cache_folder_given_as_argument_is_the_one_checked_and_may_exist(tmp_path, monkeypatch):
    """An explicit folder wins over $WINGROCK_CACHE_DIR; it is created, and a second check of the now existing
    folder passes too (the cache is reused, not refused)."""
    monkeypatch.setenv(codegen.CACHE_ENV, str(tmp_path / "from_env"))
    given = tmp_path / "given" / "rhs"
    assert check_cache_dir(given) == given and given.is_dir()
    assert check_cache_dir(str(given)) == given
    assert not (tmp_path / "from_env").exists()


def test_a_cache_folder_this_user_cannot_write_to_is_refused(tmp_path, monkeypatch):
    """An existing folder where no file can be created: the fix offered is to make it writable (no file is in the
    way). The refusal is simulated at the file creation (root may write into any folder): a temporary file in
    that folder fails with EACCES, anywhere else it is created."""
    locked = tmp_path / "locked"
    locked.mkdir()
    monkeypatch.setenv(codegen.CACHE_ENV, str(locked))
    real = tempfile.TemporaryFile

    def temporary_file(*args, dir=None, **kwargs):
        if dir is not None and Path(dir) == locked:
            raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), str(locked))
        return real(*args, dir=dir, **kwargs)

    monkeypatch.setattr(tempfile, "TemporaryFile", temporary_file)
    with pytest.raises(InputError) as refused:
        check_cache_dir()
    assert str(refused.value) == (
        f"environment variable {codegen.CACHE_ENV}: the compile cache must be a folder this user can write to; "
        f"make it writable or set {codegen.CACHE_ENV} to another folder ({locked}: Permission denied)"
    )


def test_a_cache_folder_whose_name_is_too_long_is_refused_with_the_systems_reason(tmp_path, monkeypatch):
    """A folder name longer than the file system allows (255 bytes): asking whether it is a file in the way fails
    too (ENAMETOOLONG), which means no file is in the way; the line gives the system's reason."""
    path = tmp_path / ("x" * 300) / "rhs"
    monkeypatch.setenv(codegen.CACHE_ENV, str(path))
    with pytest.raises(InputError) as refused:
        check_cache_dir()
    assert str(refused.value) == (
        f"environment variable {codegen.CACHE_ENV}: the compile cache must be a folder this user can write to; "
        f"make it writable or set {codegen.CACHE_ENV} to another folder ({path}: File name too long)"
    )


@pytest.mark.parametrize(
    "items",
    [
        ["simulation={t_end_s: 100000}"],  # 100000 / 0.01: exactly MAX_SAMPLES output samples
        ["simulation={window_s: 40.0, store_every: 40}"],  # 40 / (40 * 0.01): exactly MIN_WINDOW_SAMPLES stored
        ["study={uncertainty: {parameters: {V: 60 uniform, rho: 1.2 % normal}}}"],  # [40, 160]; 1.225 +- 0.0588
        ["readings=[R1]", "cases_deg=[20.0,40.0]"],  # the ends of the data file's validity range [20, 40] deg
    ],
    ids=["most_output_samples", "fewest_stored_samples", "uncertainties_inside", "validity_range_ends"],
)
def test_inputs_at_the_limits_pass(items):
    """The simulation's sample limits and the validity range are inclusive; uncertainties that stay inside the
    plausible range pass (V's uniform interval [40, 160] would leave it if it were taken as a normal's 4 standard
    deviations, or doubled)."""
    check_inputs(*snakemake_config(["--config", *items]))
