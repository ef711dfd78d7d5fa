"""A corpus of bad inputs and the exact one-line message each must give.

Each case is one bad input as a user would make it: an edit of the shipped data file (written to a
new file and passed with ``--config aircraft=<file>``), a ``--configfile`` override, or ``--config
key=value`` items. :func:`prepare` writes a case's files and returns the Snakemake arguments and
the expected message, so the library test (tests/test_checks.py) and an end-to-end Snakemake run
use the same table. In messages ``{data}`` and ``{configfile}`` stand for the written files.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "data" / "generic_fighter.txt"
TEXT = DATA.read_text(encoding="utf-8")
SHIPPED = "data/generic_fighter.txt"  # as the default configuration names it
VALIDITY = f"lies outside the validity range [20, 40] deg declared in {SHIPPED}"
TERM_SYNTAX = "a term needs 'coefficient monomial id readings [\"raw\"]'"


@dataclass(frozen=True)
class BadInput:
    id: str
    message: str  # the exact line, with {data} / {configfile} for the files prepare() writes
    data: Callable[[str], str] | None = None  # edit of the shipped data file
    configfile: str | None = None  # YAML text of a --configfile override
    config: tuple[str, ...] = ()  # --config key=value items
    parsed: bool = True  # a data-file edit the parser refuses (False: the checks of the configured study do)


def _line(old: str) -> int:
    """Line of the shipped data file where ``old`` (unique in the file) starts."""
    assert TEXT.count(old) == 1, old
    return TEXT[: TEXT.index(old) + len(old) - len(old.lstrip("\n"))].count("\n") + 1


def _replace(old: str, new: str) -> Callable[[str], str]:
    _line(old)
    return lambda text: text.replace(old, new)


def _cut_after(old: str) -> Callable[[str], str]:
    """The file cut just after ``old`` (the last term of C_n ... a whole line)."""
    _line(old)
    return lambda text: text[: text.index(old) + len(old)]


def _data(id, old, new, what, line=None, parsed=True):
    return BadInput(id, f"{{data}}:{line or _line(old)}: {what}", data=_replace(old, new), parsed=parsed)


_C_n_LINE = '0.1            p                  -    *         "+ 0.1p"\n'
_LAST_LINE_NO = _line(_C_n_LINE)

CASES = [
    # --- the data file -----------------------------------------------------------------------------------
    _data(
        "unknown_symbol",
        "0.4            beta^3",
        "0.4            gamma^3",
        "unknown symbol 'gamma' in monomial (known: a0, alpha, alphadot, beta, betadot, p, q, r) ('gamma^3')",
    ),
    _data(
        "non_numeric_coefficient",
        "0.4            beta^3",
        "0.4x           beta^3",
        "coefficient is not a number ('0.4x')",
    ),
    _data(
        "symmetry_violation",
        "0.4            beta^3",
        "0.4            beta^2",
        "symmetry violation: C_l must be odd in (beta, betadot, p, r), but the term has lateral degree 2 (0.4 beta^2)",
    ),
    _data(
        "negative_inertia",
        "Iyy = 162700 kg m^2",
        "Iyy = -162700 kg m^2",
        "Iyy must lie in the plausible range 0.1 < Iyy < 1e+09 kg m^2 (-162700)",
    ),
    _data(
        "inertia_not_positive_definite",
        "Ixz = 6780 kg m^2",
        "Ixz = 90000 kg m^2",
        "Ixx*Izz = 6.69963e+09 <= Ixz^2: the inertia tensor is not positive definite (Ixz = 90000)",
    ),
    BadInput(
        "missing_field", "{data}: missing field 'rho' in section [flight]", data=_replace("rho = 1.225 kg/m^3\n", "")
    ),
    _data(
        "cut_term_line",
        '-0.3           r                  -    *         "— 0.3r"',
        "-0.3           r",
        f"{TERM_SYNTAX} ('-0.3           r')",
    ),
    _data("unit_typo", "V = 100 m/s", "V = 100 km/h", "V has the wrong unit (expected 'm/s') ('km/h')"),
    _data("non_numeric_scalar", "\nb = 12 m\n", "\nb = twelve m\n", "b is not a number ('twelve')"),
    _data(
        "unknown_section",
        "\n[C_n]\n",
        "\n[C_x]\n",
        "unknown section (known: aircraft, readings, inertia, geometry, flight, validity, stated, C_l, C_m, C_n, "
        "uncertainty, candidates) ([C_x])",
    ),
    _data(
        "unknown_uncertain_number",
        "C_l:p[L3] = 10 % normal",
        "C_l:q[L3] = 10 % normal",
        "uncertainty of an unknown number (a scalar such as Ixx, or a term named <moment>:<monomial>[<id>]; did "
        "you mean C_l:p[L3]?) (C_l:q[L3])",
    ),
    _data(
        "negative_uncertainty",
        "C_l:p[L4] = 10 % normal",
        "C_l:p[L4] = -10 % normal",
        "uncertainty of C_l:p[L4]: the amount must be a positive finite number, not -10 (-10 % normal)",
    ),
    _data(
        "zero_uncertainty",
        "C_l:p[L4] = 10 % normal",
        "C_l:p[L4] = 0 % normal",
        "uncertainty of C_l:p[L4]: the amount must be a positive finite number, not 0 (0 % normal)",
    ),
    _data(
        "unknown_distribution",
        "C_l:p[L4] = 10 % normal",
        "C_l:p[L4] = 10 % lognormal",
        "uncertainty of C_l:p[L4]: the distribution must be normal or uniform, not 'lognormal' (10 % lognormal)",
    ),
    _data(
        "nan_coefficient",
        "0.4            beta^3",
        "nan            beta^3",
        "coefficient is not a finite number ('nan')",
    ),
    _data(
        "inf_coefficient",
        "0.4            beta^3",
        "-inf           beta^3",
        "coefficient is not a finite number ('-inf')",
    ),
    _data(
        "absurd_coefficient",
        "0.4            beta^3",
        "4e30           beta^3",
        "|coefficient| must be below 1000 (4e30)",
    ),
    _data("absurd_speed", "V = 100 m/s", "V = 1e6 m/s", "V must lie in the plausible range 1 < V < 1000 m/s (1e+06)"),
    _data(
        "absurd_density",
        "rho = 1.225 kg/m^3",
        "rho = 1225 kg/m^3",
        "rho must lie in the plausible range 0.01 < rho < 2 kg/m^3 (1225)",
    ),
    _data(
        "undeclared_reading_tag",
        "0.05           r                  -    *",
        "0.05           r                  -    R3",
        "neither a reading of [readings] (R1, R2) nor a candidate of [candidates] ('R3')",
    ),
    # --- the [candidates] section: the ensemble of readings --------------------------------------------------
    _data(
        "candidate_of_an_unknown_term_id",
        "N10     N10b     -3.19 (beta^2 p + a0^2 r): the o an alpha0",
        "N10     N10b     -3.19 (beta^2 p + a0^2 r): the o an alpha0\nN11     N11a     a term that is not there",
        "unknown term id: no term of [C_l], [C_m], [C_n] carries it (N11)",
        line=_line("N10     N10b     -3.19 (beta^2 p + a0^2 r): the o an alpha0") + 1,
    ),
    _data(
        "candidate_breaks_parity",
        "0.236          alpha*beta         L9   L9b",
        "0.236          alpha*beta^2       L9   L9b",
        "symmetry violation: C_l must be odd in (beta, betadot, p, r), but the term has lateral degree 2 "
        "(0.236 alpha*beta^2)",
    ),
    _data(
        "reading_picks_undeclared_candidate",
        "R1 = L1a L2a L3a L4a L5p++- ",
        "R1 = L1a L2a L3a L4a L5p++x ",
        "R1 picks a candidate that is not declared in [candidates] ('L5p++x')",
    ),
    _data(
        "reading_picks_two_candidates_of_one_id",
        "R2 = L1b L2b ",
        "R2 = L1b L1c L2b ",
        "R2 picks two candidates of L1 (L1b, L1c)",
    ),
    _data(
        "term_tagged_with_a_candidate_of_another_id",
        "-0.011         beta               L6   L6a",
        "-0.011         beta               L6   L2a",
        "candidate L2a is declared for L2 (line {}), not for this term's id L6 ('L2a')".format(
            _line("L2      L2a      -0.08 beta")
        ),
    ),
    _data(
        "candidate_label_declared_twice",
        "L2      L2b      -0.08 betadot",
        "L2      L2a      -0.08 betadot",
        "candidate L2a declared twice (first on line {}) ('L2a')".format(_line("L2      L2a      -0.08 beta")),
    ),
    _data(
        "validity_reversed",
        "alpha0_min = 20 deg",
        "alpha0_min = 45 deg",
        "alpha0_max must exceed alpha0_min ([45, 40] deg)",
        line=_line("alpha0_max = 40 deg"),
    ),
    _data(
        "validity_outside_0_90",
        "alpha0_max = 40 deg",
        "alpha0_max = 95 deg",
        "alpha0_max must lie in the plausible range 0 < alpha0_max < 90 deg (95)",
    ),
    _data(
        "stated_angle_outside_validity",
        "onset_deg = 29.23 deg",
        "onset_deg = 45.0 deg",
        "onset_deg lies outside the validity range [20, 40] deg (45)",
    ),
    _data(
        "stated_initial_attitude_incomplete",
        "initial_phi = 0.1 rad\n",
        "",
        "the stated initial attitude needs initial_beta, initial_phi, initial_theta together (missing initial_phi)",
        line=_line("initial_beta = 0.058 rad"),
    ),
    _data(
        "field_given_twice",
        "Izz = 183000 kg m^2",
        "Izz = 183000 kg m^2\nIzz = 18300 kg m^2",
        "'Izz' given twice (first on line {}) ('Izz = 18300 kg m^2')".format(_line("Izz = 183000 kg m^2")),
        line=_line("Izz = 183000 kg m^2") + 1,
    ),
    _data(
        "text_after_end",
        "\n[end]\n",
        "\n[end]\nV = 100 m/s\n",
        f"text after the closing [end] line (line {_line(chr(10) + '[end]' + chr(10))}) ('V = 100 m/s')",
        line=_line("\n[end]\n") + 1,
    ),
    BadInput("empty_file", "{data}: the file is empty", data=lambda text: ""),
    BadInput(
        "truncated_after_a_term_line",
        f"{{data}}:{_LAST_LINE_NO}: the file ends without the closing [end] line (cut or truncated?) "
        f"('{_C_n_LINE.strip()}')",
        data=_cut_after(_C_n_LINE),
    ),
    BadInput(
        "truncated_before_raw_column",
        f"{{data}}:{_LAST_LINE_NO}: the file ends without the closing [end] line (cut or truncated?) "
        "('0.1            p                  -    *')",
        data=_cut_after(_C_n_LINE.split('"')[0]),
    ),
    # --- a --configfile override ---------------------------------------------------------------------------
    BadInput(
        "config_bad_enum",
        "{configfile}:1: config key 'kinematics': 'exakt' is not one of ['exact', 'eq2']",
        configfile="kinematics: exakt\n",
    ),
    BadInput(
        "config_out_of_range",
        "{configfile}:2: config key 'alpha0_grid.points': 1 is less than the minimum of 2",
        configfile="alpha0_grid:\n  points: 1\n",
    ),
    BadInput(
        "config_misspelt_key",
        "{configfile}:2: unknown config key 'reding' (did you mean 'reading'?)",
        configfile="kinematics: exact\nreding: R2\n",
    ),
    BadInput(
        "config_misspelt_section",
        "{configfile}:1: unknown config key 'continuaton' (did you mean 'continuation'?)",
        configfile="continuaton:\n  timeout_s: 60\n",
    ),
    BadInput(
        "config_misspelt_nested_key",
        "{configfile}:3: unknown config key 'simulation.windo_s' (did you mean 'window_s'?)",
        configfile="simulation:\n  t_end_s: 300.0\n  windo_s: 30.0\n",
    ),
    BadInput(
        "config_wrong_type",
        "{configfile}:1: config key 'cases_deg': 29.1 is not of type 'array'",
        configfile="cases_deg: 29.1\n",
    ),
    BadInput(
        "config_more_than_one_decimal",
        "{configfile}:1: config key 'cases_deg.1': 29.15 has more than one "
        "decimal; angles are keyed and simulated with one decimal",
        configfile="cases_deg: [29.1, 29.15]\n",
    ),
    BadInput(
        "config_case_outside_validity",
        f"{{configfile}}:3: config key 'cases_deg.1': 45.0 deg {VALIDITY}",
        configfile="cases_deg:\n  - 29.1\n  - 45.0\n",
    ),
    BadInput(
        "config_sweep_outside_validity",
        f"{{configfile}}:2: config key 'continuation.sweep_deg.0': 19.5 deg {VALIDITY}",
        configfile="continuation:\n  sweep_deg: [19.5, 30.0]\n",
    ),
    BadInput(
        "config_window_not_shorter_than_run",
        "{configfile}:3: config key 'simulation.window_s': window_s must be less than t_end_s (60.0 >= 50.0)",
        configfile="simulation:\n  t_end_s: 50.0\n  window_s: 60.0\n",
    ),
    BadInput(
        "config_window_as_long_as_run",
        "{configfile}:2: config key 'simulation.window_s': window_s must be less than t_end_s (600.0 >= 600.0)",
        configfile="simulation:\n  window_s: 600.0\n",
    ),
    BadInput(
        "cli_run_shortened_below_window",
        "--config simulation={t_end_s: 90}: config key 'simulation.t_end_s': "
        "window_s must be less than t_end_s (100.0 >= 90)",
        configfile="simulation:\n  window_s: 100.0\n",
        config=("simulation={t_end_s: 90}",),
    ),
    BadInput(
        "config_orbit_range_reversed",
        "{configfile}:2: config key 'continuation.orbit_range_deg.0': "
        "orbit_range_deg[0] must be less than orbit_range_deg[1] (33.0 >= 31.0)",
        configfile="continuation:\n  orbit_range_deg: [33.0, 31.0]\n",
    ),
    BadInput(
        "config_too_many_samples",
        "{configfile}:2: config key 'simulation.dt_s': t_end_s / dt_s must be at most "
        "1e+07 output samples (600.0 / 1e-05 = 6e+07)",
        configfile="simulation:\n  dt_s: 1.0e-5\n",
    ),
    BadInput(
        "config_window_too_few_samples",
        "{configfile}:2: config key 'simulation.store_every': window_s / "
        "(store_every * dt_s) must be at least 100 stored samples (40.0 / (1000 * 0.01) = 4)",
        configfile="simulation:\n  store_every: 1000\n",
    ),
    BadInput(
        "config_unknown_reading",
        f"{{configfile}}:1: config key 'readings.1': reading 'R9' is not declared in "
        f"{SHIPPED} [readings] (declared: R1, R2)",
        configfile="readings: [R1, R9]\n",
    ),
    BadInput(
        "config_missing_aircraft_file",
        "{configfile}:1: config key 'aircraft': no such file (data/nosuch.txt)",
        configfile="aircraft: data/nosuch.txt\n",
    ),
    BadInput(
        "config_study_unknown_number",
        "{configfile}:3: config key 'study.map.parameter': 'C_l:p' is not a "
        f"number of {SHIPPED}, reading R1 (a scalar such as Ixx or V, or a term named "
        "<moment>:<monomial>[<id>]; did you mean C_l:p[L3]?) (C_l:p)",
        configfile="study:\n  map:\n    parameter: C_l:p\n",
    ),
    BadInput(
        "config_study_map_leaves_plausible_range",
        "{configfile}:4: config key 'study.map.half_width': the map "
        "over rho reaches [-0.6125, 3.0625], outside the plausible range 0.01 < rho < 2 (1.5)",
        configfile="study:\n  map:\n    parameter: rho\n    half_width: 1.5\n",
    ),
    BadInput(
        "config_study_negative_uncertainty",
        "{configfile}:4: config key 'study.uncertainty.parameters.V': "
        "uncertainty of V: the amount must be a positive finite number, not -5 (-5 normal)",
        configfile="study:\n  uncertainty:\n    parameters:\n      V: -5 normal\n",
    ),
    BadInput(
        "config_study_uncertainty_leaves_plausible_range",
        "{configfile}:4: config key "
        "'study.uncertainty.parameters.Ixz': the uncertainty of Ixz (4 standard deviations) reaches "
        "[-1.29999e+09, 1.30001e+09], outside the plausible range -1e+09 < Ixz < 1e+09 (3.25e8 normal)",
        configfile="study:\n  uncertainty:\n    parameters:\n      Ixz: 3.25e8 normal\n",
    ),
    BadInput(
        "config_study_uncertainty_leaves_plausible_range_below_only",
        "{configfile}:4: config key "
        "'study.uncertainty.parameters.V': the uncertainty of V (4 standard deviations) reaches "
        "[0, 200], outside the plausible range 1 < V < 1000 (25 normal)",
        configfile="study:\n  uncertainty:\n    parameters:\n      V: 25 normal\n",
    ),
    BadInput(
        "config_study_samples_not_a_power_of_two",
        "{configfile}:3: config key 'study.uncertainty.samples': must be a power of two (Saltelli's design takes "
        "the first 2^m points of a Sobol' sequence, the balanced ones), such as 512 or 1024 (1000)",
        configfile="study:\n  uncertainty:\n    samples: 1000\n",
    ),
    BadInput(
        "config_study_angle_outside_validity",
        f"{{configfile}}:2: config key 'study.limit_cycle_deg': 41.0 deg {VALIDITY}",
        configfile="study:\n  limit_cycle_deg: 41.0\n",
    ),
    BadInput(
        "config_ensemble_angle_outside_validity",
        f"{{configfile}}:2: config key 'ensemble.wing_rock_deg': 45.0 deg {VALIDITY}",
        configfile="ensemble:\n  wing_rock_deg: 45.0\n",
    ),
    # --- --config key=value on the command line --------------------------------------------------------------
    BadInput(
        "cli_unknown_reading",
        f"--config reading=R9: config key 'reading': reading 'R9' is not declared in "
        f"{SHIPPED} [readings] (declared: R1, R2)",
        config=("reading=R9",),
    ),
    BadInput(
        "cli_missing_aircraft_file",
        "--config aircraft=data/nosuch.txt: config key 'aircraft': no such file (data/nosuch.txt)",
        config=("aircraft=data/nosuch.txt",),
    ),
    BadInput(
        "cli_case_outside_validity",
        f"--config cases_deg=[29.1,45]: config key 'cases_deg.1': 45 deg {VALIDITY}",
        config=("readings=[R1]", "cases_deg=[29.1,45]"),
    ),
    BadInput(
        "cli_non_numeric_case",
        "--config cases_deg=[29.1,abc]: config key 'cases_deg.1': 'abc' is not of type 'number'",
        config=("cases_deg=[29.1,abc]",),
    ),
    BadInput(
        "cli_nan_case",
        "--config cases_deg=[nan]: config key 'cases_deg.0': 'nan' is not of type 'number'",
        config=("cases_deg=[nan]",),
    ),
    BadInput(
        "cli_bad_enum",
        "--config kinematics=exakt: config key 'kinematics': 'exakt' is not one of ['exact', 'eq2']",
        config=("kinematics=exakt",),
    ),
    BadInput(
        "cli_misspelt_key",
        "--config readngs=[R1]: unknown config key 'readngs' (did you mean 'readings'?)",
        config=("readngs=[R1]",),
    ),
    BadInput(
        "cli_out_of_range_in_mapping",
        "--config simulation={t_end_s: 30}: config key 'simulation.t_end_s': 30 is less than the minimum of 50",
        config=("simulation={t_end_s: 30}",),
    ),
    BadInput(
        "cli_study_unknown_uncertain_number",
        "--config study={uncertainty: {parameters: {Vel: 10 % normal}}}: "
        "config key 'study.uncertainty.parameters.Vel': 'Vel' is not a number of "
        f"{SHIPPED}, reading R1 (a scalar such as Ixx or V, or a term named <moment>:<monomial>[<id>]; "
        "did you mean V?) (Vel)",
        config=("study={uncertainty: {parameters: {Vel: 10 % normal}}}",),
    ),
    BadInput(
        "cli_study_samples_not_a_power_of_two",
        "--config study={uncertainty: {samples: 100}}: config key 'study.uncertainty.samples': must be a power of "
        "two (Saltelli's design takes the first 2^m points of a Sobol' sequence, the balanced ones), such as 64 or "
        "128 (100)",
        config=("study={uncertainty: {samples: 100}}",),
    ),
    BadInput(
        "cli_readings_not_a_list",
        "--config readings=R1: config key 'readings': 'R1' is not of type 'array'",
        config=("readings=R1",),
    ),
    # --- declared uncertainties against the plausible range (an open interval, so its bounds are outside) ------
    _data(
        "uncertainty_in_data_file_leaves_plausible_range",
        "C_l:p[L4] = 10 % normal",
        "C_l:p[L4] = 300 normal",
        "the uncertainty of C_l:p[L4] (4 standard deviations) reaches [-1200.22, 1199.78], outside the plausible "
        "range -1000 < C_l:p[L4] < 1000 (C_l:p[L4])",
        parsed=False,
    ),
    BadInput(
        "config_study_uncertainty_leaves_plausible_range_above_only",
        "{configfile}:4: config key 'study.uncertainty.parameters.rho': the uncertainty of rho (4 standard "
        "deviations) reaches [0.325, 2.125], outside the plausible range 0.01 < rho < 2 (0.225 normal)",
        configfile="study:\n  uncertainty:\n    parameters:\n      rho: 0.225 normal\n",
    ),
    BadInput(
        "config_study_relative_uniform_uncertainty_leaves_plausible_range",
        "{configfile}:4: config key 'study.uncertainty.parameters.V': the uncertainty of V (its interval) reaches "
        "[-50, 250], outside the plausible range 1 < V < 1000 (150 % uniform)",
        configfile="study:\n  uncertainty:\n    parameters:\n      V: 150 % uniform\n",
    ),
    BadInput(
        "config_study_uncertainty_reaches_the_lower_bound",
        "{configfile}:4: config key 'study.uncertainty.parameters.V': the uncertainty of V (its interval) reaches "
        "[1, 199], outside the plausible range 1 < V < 1000 (99 uniform)",
        configfile="study:\n  uncertainty:\n    parameters:\n      V: 99 uniform\n",
    ),
    BadInput(
        "config_study_uncertainty_reaches_the_upper_bound",
        "{configfile}:4: config key 'study.uncertainty.parameters.rho': the uncertainty of rho (its interval) "
        "reaches [0.45, 2], outside the plausible range 0.01 < rho < 2 (0.775 uniform)",
        configfile="study:\n  uncertainty:\n    parameters:\n      rho: 0.775 uniform\n",
    ),
    BadInput(
        "config_study_unknown_number_nothing_close",
        "{configfile}:3: config key 'study.map.parameter': 'qqqq' is not a number of "
        f"{SHIPPED}, reading R1 (a scalar such as Ixx or V, or a term named <moment>:<monomial>[<id>]) (qqqq)",
        configfile="study:\n  map:\n    parameter: qqqq\n",
    ),
    BadInput(
        "config_study_number_of_another_reading",
        "{configfile}:4: config key 'study.map.parameter': 'C_l:p[L4]' is not a number of "
        f"{SHIPPED}, reading R2 (a scalar such as Ixx or V, or a term named <moment>:<monomial>[<id>]; did you mean "
        "C_l:p[L3]?) (C_l:p[L4])",
        configfile="reading: R2\nstudy:\n  map:\n    parameter: C_l:p[L4]\n",  # R1's term; R2 reads L4 as betadot
    ),
    # --- the value given last among those checked together is the one blamed -------------------------------
    BadInput(
        "cli_run_lengthened_to_too_many_samples",
        "--config simulation={t_end_s: 20000}: config key 'simulation.t_end_s': t_end_s / dt_s must be at most "
        "1e+07 output samples (20000 / 0.001 = 2e+07)",
        configfile="simulation:\n  dt_s: 0.001\n",
        config=("simulation={t_end_s: 20000}",),
    ),
    BadInput(
        "cli_time_step_too_long_for_the_window",
        "--config simulation={dt_s: 0.1}: config key 'simulation.dt_s': window_s / (store_every * dt_s) must be at "
        "least 100 stored samples (10.0 / (2 * 0.1) = 50)",
        configfile="simulation:\n  window_s: 10.0\n",
        config=("simulation={dt_s: 0.1}",),
    ),
]


def prepare(case: BadInput, directory: str | os.PathLike) -> tuple[list[str], str]:
    """Write the case's files into ``directory``; return (Snakemake arguments, expected message).

    The arguments are ``--configfile <file>`` and/or ``--config key=value ...``; the data file is
    passed by its absolute path, the override file is named as :func:`wingrock.inputs.config.shown_path`
    shows it from the working directory.
    """
    from wingrock.inputs.config import shown_path

    directory = Path(directory)
    args, items, message = [], list(case.config), case.message
    if case.data:
        data = directory / f"{case.id}.txt"
        data.write_text(case.data(TEXT), encoding="utf-8")
        items.append(f"aircraft={data}")
        message = message.replace("{data}", str(data))
    if case.configfile is not None:
        override = directory / f"{case.id}.yaml"
        override.write_text(case.configfile, encoding="utf-8")
        args += ["--configfile", str(override)]
        message = message.replace("{configfile}", shown_path(override))
    if items:
        args += ["--config", *items]
    return args, message
