"""Every input checked before the workflow runs a single job.

:func:`check_inputs` validates the configuration against the schema, checks that every configured
path exists, parses the aircraft file for every configured reading, checks every configured angle
against the aircraft's validity range and the simulation settings against each other. It raises
:class:`~wingrock.errors.InputError` with one line naming where the value was given (data file and
line, configuration file and line, or ``--config key=value``) and the value. The tables below are
the place to extend: a new angle key, path key or ordered pair needs one line.
"""

from __future__ import annotations

import contextlib
import math
import os
import sys
import tempfile
from collections.abc import Mapping
from pathlib import Path

from wingrock.errors import InputError
from wingrock.inputs import aircraft
from wingrock.inputs.cache import CACHE_ENV, default_cache_dir
from wingrock.inputs.config import SCHEMA, Sources, coerce_numbers, load_schema, lookup, validate

__all__ = [
    "ANGLE_KEYS",
    "ONE_DECIMAL_KEYS",
    "PATH_KEYS",
    "ORDERED_KEYS",
    "CHECKS",
    "MAX_SAMPLES",
    "MIN_WINDOW_SAMPLES",
    "check_inputs",
    "check_cache_dir",
    "check_at_start",
]

#: Angles of attack (deg, a number or a list of numbers) that must lie in the aircraft's validity range.
#: A non-numeric value (``auto``: placed from the computed onset; ``stated``: the data file's [stated]
#: value, else ``auto``) is skipped here and left to the schema (wingrock.inputs.angles places it inside the range).
FIGURE_ANGLE_KEYS = tuple(("figure_angles", k) for k in ("stable_deg", "unstable_deg", "limit_cycle_deg"))
ANGLE_KEYS = (
    ("cases_deg",),
    *FIGURE_ANGLE_KEYS,
    ("continuation", "sweep_deg"),
    ("continuation", "orbit_range_deg"),
    ("alpha0_grid", "start_deg"),
    ("alpha0_grid", "stop_deg"),
    ("study", "limit_cycle_deg"),
    *(("ensemble", k) for k in ("onset_deg", "stable_deg", "wing_rock_deg", "amplitudes_deg")),
)
#: Angles that name result files and summary keys with one decimal, so may not carry more.
ONE_DECIMAL_KEYS = (("cases_deg",), *FIGURE_ANGLE_KEYS, ("continuation", "sweep_deg"))
#: Paths of input files that must exist.
PATH_KEYS = (("aircraft",),)
#: Pairs (lower, upper) whose values must satisfy lower < upper.
ORDERED_KEYS = (
    (("alpha0_grid", "start_deg"), ("alpha0_grid", "stop_deg")),
    (("continuation", "orbit_range_deg", 0), ("continuation", "orbit_range_deg", 1)),
    (("simulation", "window_s"), ("simulation", "t_end_s")),
)
#: Most output samples (t_end_s / dt_s) a simulation may hold in memory (~1 GB of history).
MAX_SAMPLES = 10_000_000
#: Fewest stored samples (window_s / (store_every * dt_s)) the measurement window must hold.
MIN_WINDOW_SAMPLES = 100


def _numbers(config, keys):
    """(key path, value) of each number at ``keys``: the value itself or the items of a list."""
    value = lookup(config, keys)
    items = enumerate(value) if isinstance(value, list) else [(None, value)]
    return [
        ([*keys] if i is None else [*keys, i], v)
        for i, v in items
        if isinstance(v, (int, float)) and not isinstance(v, bool)
    ]


def _blame(sources: Sources, *keys):
    """Of keys checked together, the one given last (the likely edit)."""
    return max(keys, key=sources.precedence)


def _check_paths(config, sources):
    for keys in PATH_KEYS:
        path = lookup(config, keys)
        if isinstance(path, str) and not Path(path).is_file():
            raise sources.error(keys, "no such file", path)


def _parse_readings(config, sources) -> aircraft.Aircraft:
    """Parse the aircraft file for every configured reading; return the first (``reading``)."""
    path = config["aircraft"]
    declared = aircraft.parse(path).readings
    wanted = [(["reading"], config["reading"]), *((["readings", i], r) for i, r in enumerate(config["readings"]))]
    for keys, reading in wanted:
        if reading not in declared:
            raise sources.error(
                keys, f"reading {reading!r} is not declared in {path} [readings]", f"declared: {', '.join(declared)}"
            )
    parsed = {r: aircraft.parse(path, r) for _, r in wanted}
    return parsed[config["reading"]]


def _check_angles(config, sources, ac):
    lo, hi = ac.validity["alpha0_min"], ac.validity["alpha0_max"]
    for keys in ANGLE_KEYS:
        for where, a in _numbers(config, keys):
            if not lo <= a <= hi:
                raise sources.error(
                    where, f"{a} deg lies outside the validity range [{lo:g}, {hi:g}] deg declared in {ac.source}"
                )
    for keys in ONE_DECIMAL_KEYS:
        for where, a in _numbers(config, keys):
            if abs(a - round(a, 1)) > 1e-9:
                raise sources.error(
                    where, f"{a} has more than one decimal; angles are keyed and simulated with one decimal"
                )


def _label(keys):
    """The last key of a path, with a list index as in orbit_range_deg[0]."""
    return f"{keys[-2]}[{keys[-1]}]" if isinstance(keys[-1], int) else keys[-1]


def _check_order(config, sources, ac):
    for lower, upper in ORDERED_KEYS:
        a, b = lookup(config, lower), lookup(config, upper)
        if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not a < b:
            keys = _blame(sources, lower, upper)
            raise sources.error(keys, f"{_label(lower)} must be less than {_label(upper)}", f"{a} >= {b}")


def _check_simulation(config, sources, ac):
    sim = config["simulation"]
    samples = sim["t_end_s"] / sim["dt_s"]
    if samples > MAX_SAMPLES:
        keys = _blame(sources, ["simulation", "t_end_s"], ["simulation", "dt_s"])
        raise sources.error(
            keys,
            f"t_end_s / dt_s must be at most {MAX_SAMPLES:g} output samples",
            f"{sim['t_end_s']} / {sim['dt_s']} = {samples:.4g}",
        )
    stored = sim["window_s"] / (sim["store_every"] * sim["dt_s"])
    if stored < MIN_WINDOW_SAMPLES:
        keys = _blame(sources, *(["simulation", k] for k in ("window_s", "store_every", "dt_s")))
        raise sources.error(
            keys,
            f"window_s / (store_every * dt_s) must be at least {MIN_WINDOW_SAMPLES} stored samples",
            f"{sim['window_s']} / ({sim['store_every']} * {sim['dt_s']}) = {math.floor(stored)}",
        )


def _unknown_number(name, ac):
    close = aircraft.suggest_number(name, ac.numbers())
    return (
        f"{name!r} is not a number of {ac.source}, reading {ac.reading} (a scalar such as Ixx or V, or a term "
        "named <moment>:<monomial>[<id>]" + (f"; did you mean {close}?" if close else "") + ")"
    )


def _check_study(config, sources, ac):
    """The samples of the uncertainty study (a power of two: the first 2^m points of a Sobol' sequence are
    balanced, Saltelli's design takes them), the map's number and its range, and every declared uncertainty
    (data file and configuration): a known number, a positive amount, and values that stay in the number's
    plausible range (a normal's nominal +- UNCERTAINTY_SIGMAS standard deviations, a uniform's whole
    interval)."""
    study = config["study"]
    samples = study["uncertainty"]["samples"]
    if samples & (samples - 1):
        raise sources.error(
            ["study", "uncertainty", "samples"],
            "must be a power of two (Saltelli's design takes the first 2^m points of a Sobol' sequence, the "
            f"balanced ones), such as {1 << (samples.bit_length() - 1)} or {1 << samples.bit_length()}",
            samples,
        )
    numbers = ac.numbers()
    name = study["map"]["parameter"]
    if name != "auto":
        if name not in numbers:
            raise sources.error(["study", "map", "parameter"], _unknown_number(name, ac), name)
        half = study["map"]["half_width"] * (abs(numbers[name]) or 1.0)
        problem = _outside_plausible(name, numbers[name], half)
        if problem:
            raise sources.error(
                ["study", "map", "half_width"], f"the map over {name} {problem}", study["map"]["half_width"]
            )
    overrides = study["uncertainty"]["parameters"]
    for key, text in overrides.items():
        where = ["study", "uncertainty", "parameters", key]
        if key not in numbers:
            raise sources.error(where, _unknown_number(key, ac), key)
        try:
            aircraft.parse_uncertainty(text)
        except ValueError as err:
            raise sources.error(where, f"uncertainty of {key}: {err}", text) from None
    for key, u in ac.uncertainties(overrides).items():
        normal = u["distribution"] == "normal"
        spread = u["amount"] * (abs(numbers[key]) if u["kind"] == "relative" else 1.0)
        problem = _outside_plausible(key, numbers[key], spread * (aircraft.UNCERTAINTY_SIGMAS if normal else 1.0))
        if problem:
            what = (
                f"the uncertainty of {key} ({f'{aircraft.UNCERTAINTY_SIGMAS:g} standard deviations' if normal else 'its interval'}) "
                + problem
            )
            if key in overrides:
                raise sources.error(["study", "uncertainty", "parameters", key], what, overrides[key])
            raise aircraft.AircraftDataError(ac.source, ac.uncertainty[key]["line"], what, key)


def _outside_plausible(name, value, spread) -> str | None:
    """Why value +- spread leaves the plausible range of number ``name``, or None."""
    lo, hi = aircraft.plausible_range(name)
    if lo < value - spread and value + spread < hi:
        return None
    return f"reaches [{value - spread:g}, {value + spread:g}], outside the plausible range {lo:g} < {name} < {hi:g}"


#: The checks that need the parsed aircraft, in order; add a function (config, sources, aircraft) here.
CHECKS = (_check_angles, _check_order, _check_simulation, _check_study)


def check_inputs(config: Mapping, sources: Sources, schema_path=SCHEMA) -> None:
    """Check every input of the workflow; raise :class:`InputError` (one line) on the first bad one."""
    validate(config, load_schema(schema_path), sources)
    _check_paths(config, sources)
    ac = _parse_readings(config, sources)
    for check in CHECKS:
        check(config, sources, ac)


def _file_in_the_way(path: Path) -> Path | None:
    """The file (not a folder) at ``path`` or at one of its parents, if any: what keeps ``path`` from being a
    folder."""
    for candidate in (path, *path.parents):
        with contextlib.suppress(OSError):  # a parent this user cannot search: not a file found
            if candidate.exists() and not candidate.is_dir():
                return candidate
    return None


def check_cache_dir(path=None) -> Path:
    """The compile cache folder (``path``, default :func:`wingrock.inputs.cache.default_cache_dir`),
    created if missing; raise :class:`InputError` if it cannot be a folder this user writes to, before a job
    needs it: one line naming ``$WINGROCK_CACHE_DIR`` (or the default's origin), the fix (remove the file in
    the way, or set ``$WINGROCK_CACHE_DIR`` to another folder) and the folder with the system's reason."""
    path = Path(path) if path is not None else default_cache_dir()
    where = (
        f"environment variable {CACHE_ENV}"
        if os.environ.get(CACHE_ENV)
        else "the compile cache ($XDG_CACHE_HOME or ~/.cache)"
    )
    try:
        path.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=path):
            pass
    except OSError as err:
        blocker = _file_in_the_way(path)
        fix = f"remove the file {blocker} or set" if blocker is not None else "make it writable or set"
        raise InputError(
            where,
            f"the compile cache must be a folder this user can write to; {fix} {CACHE_ENV} to another folder",
            f"{path}: {err.strerror or err}",
        ) from None
    return path


def check_at_start(workflow, schema_path=SCHEMA) -> None:
    """For the Snakefile: coerce numeric strings from the command line in ``workflow.config`` (in place),
    then :func:`check_inputs` and :func:`check_cache_dir`; a bad input prints its one line to stderr and
    exits 1, before any job."""
    config = workflow.config
    try:
        config.update(coerce_numbers(config, load_schema(schema_path)))
        check_inputs(config, Sources.from_workflow(workflow), schema_path)
        check_cache_dir()
    except InputError as err:
        print(err, file=sys.stderr)
        sys.exit(1)
