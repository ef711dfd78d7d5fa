"""Where wing rock starts and stops on the Bautin test aircraft: AUTO's two-parameter continuation of the fold of
cycles against the normal form's fold (wingrock.studies.parameter_studies.fold_check), and two simulations in the
bistable band between the fold and the onset that end on the trim and on the large cycle."""

import math
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from wingrock.inputs import aircraft
from wingrock.model import eom, parametric
from wingrock.numerics import codegen, continuation, responses, threshold
from wingrock.studies import parameter_studies
from wingrock.theory import higher_order

ROOT = Path(__file__).resolve().parents[1]
BAUTIN = ROOT / "tests" / "data" / "bautin_fighter.txt"
#: The map's number of the Bautin aircraft (its largest onset sensitivity).
TOP = "C_l:a0*p[L5]"
#: AUTO's fold curve here: from P = START over RANGE, on the subcritical side of the Bautin point (P = 0.6263),
#: stopping short of it as the pipeline does.
START, RANGE = 0.68, (0.635, 0.72)
#: AUTO's largest step along the curve here (the pipeline's is a twentieth of the range): fewer, longer steps.
DSMAX = 0.02
#: The value of P of the simulations in the band, and where between AUTO's fold and the onset they run.
BAND_VALUE, BAND_FRACTION = 0.70, 0.3


@pytest.fixture(scope="module")
def ac():
    return aircraft.parse(BAUTIN)


@pytest.fixture(scope="module")
def model(ac):
    return parametric.ParametricModel.derive(ac, order=parameter_studies.FOLD_ORDER)


@pytest.fixture(scope="module")
def curve(ac, model):
    P = sp.Symbol("P", real=True)
    return continuation.fold_curve(
        eom.Y, list(eom.full_model(ac, symbols={TOP: P})), eom.a0, P, model.validity, START, RANGE, dsmax=DSMAX
    )


@pytest.fixture(scope="module")
def bautin_value(model):
    values = parameter_studies.map_values(model, TOP, 0.5, 11)
    (b,) = parameter_studies.merge_map(model, TOP, parameter_studies.map_points(model, TOP, values, []))["bautin"]
    assert b["fold_of_cycles"]
    return b["value"]


@pytest.mark.build
def test_autos_fold_curve_lies_below_the_onset_and_closes_on_it_at_the_bautin_point(curve, model, bautin_value):
    assert curve.second.min() < 0.64 and curve.second.max() > 0.71  # both ways from START
    assert np.all(np.diff(curve.second) >= 0)
    onsets = np.array(
        [parameter_studies.first_onset(model, parameter_studies._with(model, TOP, v)) for v in curve.second]
    )
    width = onsets - curve.alpha0_deg
    assert np.all(width > 0)  # the fold lies below the subcritical onset: the bistable band
    # the band closes at the Bautin point faster than linearly in the distance from it (as its square, to
    # leading order): it widens monotonically, and its width over the distance grows along the curve
    d = curve.second - bautin_value
    assert np.all(d > 0) and np.all(np.diff(width) >= 0) and width[-1] > width[0]
    assert width[0] / d[0] < width[-1] / d[-1] / 3


@pytest.mark.build
def test_the_normal_forms_fold_converges_to_autos_towards_the_bautin_point(curve, model, bautin_value):
    check = parameter_studies.fold_check(
        {"value": curve.second, "alpha0_deg": curve.alpha0_deg}, model, TOP, bautin_value, points=8
    )
    rows = check["rows"]
    assert check["order"] == parameter_studies.FOLD_ORDER and len(rows) == 8
    assert [r["distance"] for r in rows] == sorted(r["distance"] for r in rows)
    # the fifth order's error shrinks with the distance, towards zero at the Bautin point
    fifth = np.abs([r["fifth_order_difference_deg"] for r in rows])
    assert np.all(np.diff(fifth) > 0), fifth
    assert fifth[0] < fifth[-1] / 5
    # the map's order is within 5 % of the band's width (onset - fold) at every point, where the fifth order's
    # error exceeds the width near the Bautin point (the seventh-order term decides the fold there)
    width = np.array([r["onset_deg"] - r["auto_deg"] for r in rows])
    assert np.all(np.abs([r["difference_deg"] for r in rows]) < 0.05 * width)
    assert fifth[0] > width[0]


@pytest.mark.build
def test_inside_the_bistable_band_a_small_disturbance_returns_to_the_trim_and_a_large_one_starts_wing_rock(
    ac, model, curve, tmp_path
):
    P = sp.Symbol("P", real=True)
    field = codegen.compile_rhs(
        eom.Y, eom.as_floats(eom.full_model(ac, symbols={TOP: P})), (eom.a0, P), cache_dir=tmp_path
    )
    variant = parameter_studies._with(model, TOP, BAND_VALUE)
    onset = parameter_studies.first_onset(model, variant)
    fold = float(np.interp(BAND_VALUE, curve.second, curve.alpha0_deg))  # AUTO's
    alpha0 = fold + BAND_FRACTION * (onset - fold)
    nf = parametric.reduction(model, alpha0, variant, order=parameter_studies.FOLD_ORDER)
    (unstable, u_stable), (large, l_stable) = higher_order.cycles(nf)
    assert not u_stable and l_stable
    beta_unstable, beta_large = (float(nf.half_peak_to_peak(A)[0]) for A in (unstable, large))
    settings = responses.Settings(t_end=2000.0, rtol=1e-10, atol=1e-12, dt=0.01, window=40.0)
    small = threshold.gust_outcome(field, alpha0, 0.5 * beta_unstable, settings, extra_params=[BAND_VALUE])
    big = threshold.gust_outcome(field, alpha0, 1.2 * beta_large, settings, [BAND_VALUE], cycle_beta=beta_large)
    assert small["outcome"] == "trim", small
    assert big["outcome"] == "wing_rock", big
    assert big["beta_amp"] == pytest.approx(beta_large, rel=0.05)
    assert math.isfinite(big["beta_amp"])


@pytest.mark.build
def test_the_study_report_states_the_band_and_tabulates_the_fold_check(curve, model, bautin_value):
    from wingrock.outputs import report

    values = parameter_studies.map_values(model, TOP, 0.5, 11)
    points = parameter_studies.map_points(model, TOP, values, [])
    points["kind"] = parameter_studies.criticality(points)
    table = {"value": curve.second, "alpha0_deg": curve.alpha0_deg}
    m = {
        "bistable": parameter_studies.bistable_band(points, table, TOP),
        "fold_check": parameter_studies.fold_check(table, model, TOP, bautin_value, points=4),
    }
    lines = report._fold_lines(m)
    assert lines[0] == f"- {m['bistable']['statement']}" and "coexist" in lines[0]
    assert sum(line.startswith("| 0.") for line in lines) == 4  # one row per checked point of AUTO's
    assert m["bistable"]["source"] in ("AUTO", "normal form") and m["bistable"]["max_width_deg"] > 0


def test_autos_fold_curve_starts_in_the_middle_of_the_subcritical_stretch_next_to_the_bautin_point():
    v = np.linspace(0.0, 1.0, 11)
    kind = np.array(["none", "supercritical", "supercritical", "subcritical", "subcritical", "subcritical",
                     "subcritical", "subcritical", "subcritical", "subcritical", "none"])  # fmt: skip
    fold_deg = np.where(kind == "subcritical", 25.0, np.nan)
    points = {"value": v, "kind": kind, "fold_deg": fold_deg}
    summary = {"bautin": [{"value": 0.25, "fold_of_cycles": True}]}
    start, (lo, hi) = parameter_studies.fold_start(summary, points)
    # the stretch runs from the Bautin point (0.25) to 0.9; its middle 0.575 is nearest the map's 0.6
    assert start == pytest.approx(0.6)
    assert lo == pytest.approx(0.25 + parameter_studies.FOLD_BAUTIN_MARGIN * 0.65) and hi == pytest.approx(0.9)
    # the same map mirrored: the subcritical side lies below the Bautin point
    mirrored = {"value": 1 - v[::-1], "kind": kind[::-1], "fold_deg": fold_deg[::-1]}
    start, (lo, hi) = parameter_studies.fold_start({"bautin": [{"value": 0.75, "fold_of_cycles": True}]}, mirrored)
    assert start == pytest.approx(0.4)
    assert lo == pytest.approx(0.1) and hi == pytest.approx(0.75 - parameter_studies.FOLD_BAUTIN_MARGIN * 0.65)
    assert parameter_studies.fold_start({"bautin": [{"value": 0.25, "fold_of_cycles": False}]}, points) is None
    assert parameter_studies.fold_start(summary, dict(points, fold_deg=np.full(11, np.nan))) is None
