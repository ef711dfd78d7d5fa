"""Unit tests of the bookkeeping of wingrock.studies.parameter_studies on constructed inputs: the stability map,
the sensitivity table's ranking and the uncertainty study's tables and counts.

The map's functions only combine what the parametric model gives them (the onsets of a variant, its normal form at
an angle, the normal form's fold of cycles): here a stand-in model with two numbers, x and y, gives them in closed
form, so that every expected value is worked out by hand. The stand-in: the Dutch roll is undamped from
alpha0* = 30 + x deg on (no onset for x >= 4, and no crossing at all for x >= 6, besides a down crossing at 25 deg
for x < 6), p1 = x - 1 (a Bautin point at x = 1), p5 = y - 4, l2 = 10 x + y, mu = (alpha0 - alpha0*) / 10, the
reduction refuses exactly at the onset of x = 1.5, and the fold of cycles of an order-n variant below the onset
alpha0* towards the limit a_lim is alpha0* - 4 p1 - n / 100 - (a_lim - 20) / 1000 (none for p1 > 2). The
functions that only rearrange tables (fold_start, bistable_band, the design's columns, the samples, the causes and
counts of uncertainty.json) get small tables built by hand; the estimators themselves are checked against closed
forms and SALib in tests/test_study.py."""

import json
import math

import numpy as np
import pytest

from wingrock.model import parametric
from wingrock.studies import parameter_studies as ps
from wingrock.theory import higher_order

VALIDITY = (20.0, 40.0)


class FakeModel:
    """The parts of a ParametricModel the map reads: names, nominal values, their index, validity and order."""

    def __init__(self, nominal=(1.0, 2.0), names=("x", "y"), order=9):
        self.names = list(names)
        self.nominal = np.array(nominal, dtype=float)
        self.index = {n: i for i, n in enumerate(self.names)}
        self.validity = VALIDITY
        self.order = order


def onset_of(x):
    return 30.0 + x if x < 4.0 else None


class FakeNormalForm:
    def __init__(self, alpha0_deg, P, order):
        x, y = P[0], P[1]
        self.order = order
        self.p1, self.p5, self.l2 = x - 1.0, y - 4.0, 10.0 * x + y
        self.mu = 0.1 * (alpha0_deg - (30.0 + x))

    def steady_amplitude(self):
        if not (self.mu > 0 and self.p1 < 0):
            return None
        return math.sqrt(self.mu / (-2.0 * self.p1))

    def half_peak_to_peak(self, A):
        return np.array([A + 0.001 * self.order, 2.0 * A])


def fake_onsets(model, P=None, n_scan=0):
    P = model.nominal if P is None else np.asarray(P, dtype=float)
    x = P[0]
    crossings = [] if x >= 6.0 else [{"alpha0_deg": 25.0, "direction": "down"}]
    if onset_of(x) is not None:
        crossings.append({"alpha0_deg": onset_of(x), "direction": "up"})
    return parametric.Onsets(np.array(VALIDITY), np.array([-1.0, -1.0]), crossings)


def fake_try_reduction(model, alpha0_deg, P=None, order=parametric.ORDER, tangent=None):
    if order > model.order:
        raise ValueError("order exceeds the model's")
    P = model.nominal if P is None else np.asarray(P, dtype=float)
    if P[0] == 1.5 and alpha0_deg == onset_of(1.5):
        return None, "refused"
    return FakeNormalForm(alpha0_deg, P, order), None


def fake_fold(variant, hopf_deg, limit_deg, steps=60):
    if variant.order < 5:
        return None
    nf = variant.normal_form(hopf_deg - 0.5)
    if nf is None or nf.p1 <= 0 or nf.p1 > 2:
        return None
    return hopf_deg - 4.0 * nf.p1 - 0.01 * nf.order - 0.001 * (limit_deg - 20.0)


def fold_of(x, order=9):
    """The stand-in's fold of cycles below the onset of x, towards the validity range's start (20 deg)."""
    return 30.0 + x - 4.0 * (x - 1.0) - 0.01 * order


@pytest.fixture
def fake(monkeypatch):
    monkeypatch.setattr(parametric, "onsets", fake_onsets)
    monkeypatch.setattr(parametric, "try_reduction", fake_try_reduction)
    monkeypatch.setattr(higher_order, "fold", fake_fold)
    return FakeModel()


def same(a, b):
    """Equal floats, nan equal to nan."""
    return (math.isnan(a) and math.isnan(b)) or a == pytest.approx(b, rel=1e-12, abs=1e-12)


# -- the map's points and summary -----------------------------------------------------------------------------


def test_map_points_give_each_values_onset_coefficients_fold_and_amplitudes(fake):
    """Per value of x: the onset 30 + x, p1, p5 and l2 of the fifth order there, the ninth-order fold below a
    subcritical onset (none above the supercritical one, where the reduction refuses, where the fold has none or
    without an onset), and the fifth order's beta amplitude sqrt(mu / (-2 p1)) where the cycle is stable (none
    where p1 > 0 or mu < 0, or where the reduction refuses: x = 1.5 at 31.5 deg)."""
    values, alpha0 = [0.0, 1.5, 2.0, 3.5, 5.0], [29.0, 31.0, 31.5, 32.5]
    got = ps.map_points(fake, "x", values, alpha0)
    nan = math.nan
    expected = {
        "onset_deg": [30.0, 31.5, 32.0, 33.5, nan],
        "p1": [-1.0, nan, 1.0, 2.5, nan],
        "p5": [-2.0, nan, -2.0, -2.0, nan],
        "l2": [2.0, nan, 22.0, 37.0, nan],
        "fold_deg": [nan, nan, fold_of(2.0), nan, nan],
    }
    assert fold_of(2.0) == pytest.approx(27.91)
    assert list(got["value"]) == values
    for key, column in expected.items():
        assert all(same(a, b) for a, b in zip(got[key], column, strict=True)), key
    amp = np.full((5, 4), nan)
    amp[0, 1:] = math.sqrt(0.05) + 0.005, math.sqrt(0.075) + 0.005, math.sqrt(0.125) + 0.005
    assert got["beta_amp"].shape == (5, 4)
    assert np.allclose(got["beta_amp"], amp, rtol=1e-12, atol=0, equal_nan=True)


def test_the_onset_without_folds_has_no_fold_of_cycles(fake):
    """_hopf(..., folds=False), the Bautin refinement's evaluation, leaves the fold nan; with folds it has the
    fold of the model's order towards the validity range's start."""
    P = np.array([2.0, 2.0])
    assert math.isnan(ps._hopf(fake, P, folds=False)["fold_deg"])
    assert ps._hopf(fake, P)["fold_deg"] == pytest.approx(fold_of(2.0), abs=1e-12)


def test_a_variant_reduces_its_own_numbers_at_its_own_order(fake):
    """_Variant's normal form is that of its numbers and order (p1 = x - 1, the order kept), None where the
    reduction refuses."""
    nf = ps._Variant(fake, np.array([3.0, 2.0]), 7).normal_form(31.0)
    assert (nf.p1, nf.order) == (2.0, 7)
    assert ps._Variant(fake, np.array([3.0, 2.0]), 12).order == 9
    assert ps._Variant(fake, np.array([1.5, 2.0])).normal_form(31.5) is None


def test_criticality_reads_the_sign_of_p1_where_there_is_an_onset():
    """p1 < 0 supercritical, p1 > 0 subcritical, exactly 0 degenerate; no onset or no p1 (the reduction refused): none."""
    points = {"onset_deg": [30.0, 31.0, 32.0, 33.0, math.nan], "p1": [-1.0, math.nan, 1.0, 0.0, 2.0]}
    assert list(ps.criticality(points)) == ["supercritical", "none", "subcritical", "degenerate", "none"]


def _points(v, p1):
    onset = [30.0 + x if math.isfinite(p) else math.nan for x, p in zip(v, p1)]
    return {"value": np.array(v), "p1": np.array(p1), "onset_deg": np.array(onset)}


def test_merge_map_finds_the_bautin_point_and_the_stretches(fake):
    """p1 = x - 1 changes sign between 0.5 and 1.25: the Bautin point is x = 1, at alpha0 = 31 deg, with
    p5 = -2 < 0 (a fold of cycles) and l2 = 12; the stretches follow criticality."""
    v = [0.0, 0.5, 1.25, 2.0, 3.0, 4.0, 5.0]
    points = _points(v, [-1.0, -0.5, 0.25, 1.0, 2.0, math.nan, math.nan])
    got = ps.merge_map(fake, "x", points)
    assert got["parameter"] == "x" and got["nominal"] == 1.0 and got["range"] == [0.0, 5.0]
    assert got["stretches"] == [
        {"kind": "supercritical", "from": 0.0, "to": 0.5},
        {"kind": "subcritical", "from": 1.25, "to": 3.0},
        {"kind": "none", "from": 4.0, "to": 5.0},
    ]
    (b,) = got["bautin"]
    assert b["value"] == pytest.approx(1.0, abs=1e-10)
    assert b["alpha0_deg"] == pytest.approx(31.0, abs=1e-10)
    assert (b["p5"], b["l2"], b["fold_of_cycles"]) == (-2.0, pytest.approx(12.0, abs=1e-9), True)
    assert b["statement"].startswith("Bautin point at x = 1, alpha0 = 31.0000 deg: p1 = 0 and p5 = -2 < 0")
    assert "a fold of cycles is born on the subcritical side" in b["statement"]
    assert "stable large cycle beside the stable trim, hysteresis" in b["statement"]


def test_a_bautin_point_with_positive_p5_has_no_fold_and_the_given_kinds_are_used(fake):
    """With y = 4.5 (p5 = +0.5) the Bautin point between the last two values has no fold of cycles; the stretches
    are those of the ``kind`` given, not recomputed."""
    model = FakeModel(nominal=(1.0, 4.5))
    points = _points([0.0, 0.5, 1.25], [-1.0, -0.5, 0.25])
    got = ps.merge_map(model, "x", points, kind=np.array(["none", "none", "none"]))
    (b,) = got["bautin"]
    assert b["value"] == pytest.approx(1.0, abs=1e-10) and b["p5"] == 0.5 and not b["fold_of_cycles"]
    assert "p5 = +0.5 > 0: no fold of stable cycles is born" in b["statement"]
    assert "the cycles past it are unstable to fifth order" in b["statement"]
    assert got["stretches"] == [{"kind": "none", "from": 0.0, "to": 1.25}]


def test_auto_check_compares_each_autopoint_inside_the_range_with_the_nearest_root(fake):
    """AUTO's points at x = 0 (30.004 deg: 0.004 from the onset 30) and x = 1 (31: on it) are compared, those on
    the validity range's ends (20, 40 deg) are not; the worst difference is within the tolerance."""
    curve = {"value": [1.0, 0.0, 2.0, 3.0], "alpha0_deg": [31.0, 30.004, 20.0, 40.0]}
    got = ps.auto_check(curve, fake, "x")
    assert got["points"] == 2 and got["outside_validity"] == 2
    assert got["max_abs_difference_deg"] == pytest.approx(0.004, abs=1e-9)
    assert got["within"] is True and got["tolerance_deg"] == ps.AUTO_TOLERANCE_DEG
    assert got["range"] == [0.0, 3.0]


def test_auto_check_without_a_root_or_without_points_inside(fake):
    """An AUTO point where the model has no root at all is infinitely far (not within, no finite worst); AUTO's
    points all outside the range, or none at all, give no verdict."""
    got = ps.auto_check({"value": [7.0], "alpha0_deg": [30.0]}, fake, "x")
    assert got["points"] == 1 and got["max_abs_difference_deg"] is None and got["within"] is False
    outside = ps.auto_check({"value": [1.0, 2.0], "alpha0_deg": [10.0, 45.0]}, fake, "x")
    assert outside["points"] == 0 and outside["outside_validity"] == 2
    assert outside["max_abs_difference_deg"] is None and outside["within"] is None
    assert ps.auto_check({"value": [], "alpha0_deg": []}, fake, "x") == {
        "points": 0,
        "max_abs_difference_deg": None,
        "tolerance_deg": ps.AUTO_TOLERANCE_DEG,
        "within": None,
    }


# -- the map's axis --------------------------------------------------------------------------------------------


def test_map_values_span_the_nominal_relatively_or_absolutely_inside_the_plausible_range():
    """+-50 % of -0.4 is [-0.6, -0.2]; a zero coefficient spans +-0.5 absolutely; V = 900 +- 50 % stops 1e-6 of
    the plausible range (1, 1000) short of 1000, rho = 0.05 -+ 90 % stops as far above 0.01."""
    model = FakeModel(nominal=(-0.4, 0.0, 900.0, 0.05), names=("C_l:a", "C_n:b", "V", "rho"))
    assert np.allclose(ps.map_values(model, "C_l:a", 0.5, 5), [-0.6, -0.5, -0.4, -0.3, -0.2], rtol=1e-12)
    assert np.allclose(ps.map_values(model, "C_n:b", 0.5, 3), [-0.5, 0.0, 0.5], rtol=1e-12, atol=1e-15)
    V = ps.map_values(model, "V", 0.5, 3)
    assert V[0] == pytest.approx(450.0, rel=1e-14) and V[-1] == pytest.approx(1000.0 - 999e-6, rel=1e-14)
    rho = ps.map_values(model, "rho", 0.9, 2)
    assert rho[0] == pytest.approx(0.01 + 1.99e-6, rel=1e-12) and rho[1] == pytest.approx(0.095, rel=1e-12)


def test_map_axis_takes_the_configured_number_or_the_top_ranked_one():
    """``auto`` takes sensitivity.json's first number, a name itself; the values are map_values' (+-50 % of -0.4, +-10
    % of 900)."""
    model = FakeModel(nominal=(-0.4, 900.0), names=("C_l:a", "V"))
    sensitivity = {"ranked": [{"name": "C_l:a"}, {"name": "V"}]}
    name, values = ps.map_axis(model, {"parameter": "auto", "half_width": 0.5, "points": 3}, sensitivity)
    assert name == "C_l:a" and np.allclose(values, [-0.6, -0.4, -0.2], rtol=1e-12)
    name, values = ps.map_axis(model, {"parameter": "V", "half_width": 0.1, "points": 2}, sensitivity)
    assert name == "V" and np.allclose(values, [810.0, 990.0], rtol=1e-12)
    assert ps.map_parameter("V", sensitivity) == "V" and ps.map_parameter("auto", sensitivity) == "C_l:a"


def test_the_limit_cycle_angle_is_the_configured_one_or_the_analysis(tmp_path):
    """A configured angle as a float; ``auto`` the analysis summary's limit-cycle angle."""
    path = tmp_path / "summary.json"
    path.write_text(json.dumps({"angles": {"limit_cycle_deg": 29.5}}))
    assert ps.limit_cycle_angle(31, path) == 31.0 and isinstance(ps.limit_cycle_angle(31, path), float)
    assert ps.limit_cycle_angle("auto", path) == 29.5


# -- the fold of cycles ------------------------------------------------------------------------------------------


def test_fold_check_pairs_each_chosen_auto_point_with_the_folds_of_both_orders(fake):
    """Twelve of AUTO's thirty points, evenly spread (indices 0, 3, 5, ..., 29), each with the onset 30 + x, the
    ninth-order fold (the map's) and the fifth-order one of the stand-in at that x, their differences from AUTO's
    fold, the distance from the Bautin point, nearest first; where the reduction refuses at the onset (x = 1.5)
    both folds are missing and the worst difference is over the others."""
    value = 2.55 - 0.05 * np.arange(30)
    value[21] = 1.5
    alpha0 = 27.0 + 0.01 * np.arange(30)
    got = ps.fold_check({"value": value, "alpha0_deg": alpha0}, fake, "x", 1.0)
    chosen = [0, 3, 5, 8, 11, 13, 16, 18, 21, 24, 26, 29]
    assert got["points"] == 12 and got["order"] == 9
    rows = got["rows"]
    assert [r["value"] for r in rows] == [value[k] for k in sorted(chosen, key=lambda k: abs(value[k] - 1.0))]
    for r in rows:
        x = r["value"]
        k = chosen[[value[c] for c in chosen].index(x)]
        assert r["distance"] == pytest.approx(abs(x - 1.0), abs=1e-14)
        assert r["onset_deg"] == pytest.approx(30.0 + x, abs=1e-12) and r["auto_deg"] == alpha0[k]
        if x == 1.5:
            assert all(math.isnan(r[c]) for c in ("normal_form_deg", "difference_deg", "fifth_order_deg"))
            assert math.isnan(r["fifth_order_difference_deg"])
            continue
        assert r["normal_form_deg"] == pytest.approx(fold_of(x, 9), abs=1e-12)
        assert r["difference_deg"] == pytest.approx(fold_of(x, 9) - alpha0[k], abs=1e-12)
        assert r["fifth_order_deg"] == pytest.approx(fold_of(x, 5), abs=1e-12)
        assert r["fifth_order_difference_deg"] == pytest.approx(fold_of(x, 5) - alpha0[k], abs=1e-12)
    worst = max(abs(fold_of(value[k]) - alpha0[k]) for k in chosen if k != 21)
    assert got["max_abs_difference_deg"] == pytest.approx(worst, abs=1e-12)


def test_fold_check_without_an_auto_curve_or_a_bautin_point_checks_nothing(fake):
    """No AUTO points, or no Bautin point to measure from: no rows, the order the model's (7 < FOLD_ORDER)."""
    empty = {"points": 0, "order": 7, "rows": [], "max_abs_difference_deg": None}
    model = FakeModel(order=7)
    assert ps.fold_check({"value": [], "alpha0_deg": []}, model, "x", 1.0) == empty
    assert ps.fold_check({"value": [2.0, 2.1], "alpha0_deg": [27.0, 27.0]}, model, "x", None) == empty


def test_fold_check_where_the_normal_form_has_no_fold_has_no_worst_difference(fake):
    """At x = 1.5 the reduction refuses at the onset: one row, no difference, no worst one."""
    got = ps.fold_check({"value": [1.5], "alpha0_deg": [27.0]}, fake, "x", 1.0)
    assert got["points"] == 1 and math.isnan(got["rows"][0]["difference_deg"])
    assert got["max_abs_difference_deg"] is None


def _fold_points(kind, folded):
    return {"value": np.arange(len(kind), dtype=float), "kind": np.array(kind), "fold_deg": np.array(folded)}


SUP, SUB, NONE, NAN = "supercritical", "subcritical", "none", math.nan


def test_fold_start_on_the_subcritical_side_above_the_bautin_point():
    """A Bautin point at 2.5 with the subcritical stretch 3..7 above it (to the map's end): AUTO starts at the
    value with a fold nearest the middle (2.5 + 7) / 2 = 4.75, i.e. 4, over [2.5 + 0.03 * 4.5, 7]."""
    points = _fold_points([SUP, SUP, SUP, SUB, SUB, SUB, SUB, SUB], [NAN, NAN, NAN, 1.0, 1.0, NAN, 1.0, NAN])
    start, (lo, hi) = ps.fold_start({"bautin": [{"value": 2.5, "fold_of_cycles": True}]}, points)
    assert start == 4.0 and lo == pytest.approx(2.635, abs=1e-12) and hi == 7.0


def test_fold_start_on_the_subcritical_side_below_the_bautin_point():
    """A Bautin point at 3.5 with the subcritical stretch 3..0 below it (to the map's start), folds at 0 and 3:
    the middle (3.5 + 0) / 2 = 1.75 is nearest 3; the range is [0, 3.5 - 0.03 * 3.5]."""
    points = _fold_points([SUB, SUB, SUB, SUB, SUP, SUP, SUP, SUP], [1.0, NAN, NAN, 1.0, NAN, NAN, NAN, NAN])
    start, (lo, hi) = ps.fold_start({"bautin": [{"value": 3.5, "fold_of_cycles": True}]}, points)
    assert start == 3.0 and lo == 0.0 and hi == pytest.approx(3.395, abs=1e-12)


def test_fold_start_skips_bautin_points_without_a_fold_and_stretches_without_normal_form_folds():
    """The first Bautin point has no fold of cycles, the second's stretch (1, 0) has no normal-form fold: AUTO
    starts from the third's stretch 5..7 (middle 5.75: 6), and without any usable point there is no start."""
    points = _fold_points(
        [SUB, SUB, SUP, SUP, SUP, SUB, SUB, SUB, SUP, SUB], [NAN, NAN, NAN, NAN, NAN, 1.0, 1.0, 1.0, NAN, 1.0]
    )
    bautin = [
        {"value": 8.5, "fold_of_cycles": False},
        {"value": 1.5, "fold_of_cycles": True},
        {"value": 4.5, "fold_of_cycles": True},
    ]
    start, (lo, hi) = ps.fold_start({"bautin": bautin}, points)
    assert start == 6.0 and lo == pytest.approx(4.575, abs=1e-12) and hi == 7.0
    assert ps.fold_start({"bautin": bautin[:2]}, points) is None
    assert ps.fold_start({"bautin": []}, points) is None


def test_fold_start_past_the_last_value_takes_the_stretch_ending_there():
    """A Bautin point beyond the map's last value (2.5): the subcritical stretch 2..1 below it, middle 1.75 nearest 2."""
    points = _fold_points([SUP, SUB, SUB], [NAN, 1.0, 1.0])
    start, (lo, hi) = ps.fold_start({"bautin": [{"value": 2.5, "fold_of_cycles": True}]}, points)
    assert start == 2.0 and lo == 1.0 and hi == pytest.approx(2.455, abs=1e-12)


def _band(v, onset, nf_fold, curve_value, curve_alpha0):
    points = {"value": v, "onset_deg": onset, "fold_deg": nf_fold}
    return ps.bistable_band(points, {"value": curve_value, "alpha0_deg": curve_alpha0}, "x")


def test_the_bistable_band_takes_autos_fold_where_it_covers_the_value():
    """AUTO's fold (given unsorted, interpolated in x) covers 2.5..4.5, its ends included; outside it the normal
    form's fold counts. Widest: 31 - 28 = 3 deg at x = 2.5 by AUTO; with AUTO's fold 29.5 at 4.5 instead, the
    widest is 33 - 29.5 = 3.5 deg there."""
    v, onset, nf = [1.5, 2.5, 3.5, 4.5, 5.5], [30.0, 31.0, 32.0, 33.0, 34.0], [29.5, 29.0, 30.0, 31.5, NAN]
    got = _band(v, onset, nf, [4.5, 2.5, 3.5], [31.0, 28.0, 30.0])
    assert got["range"] == [1.5, 4.5] and got["max_width_deg"] == pytest.approx(3.0, abs=1e-12)
    assert (got["at_value"], got["onset_deg"], got["fold_deg"], got["source"]) == (2.5, 31.0, 28.0, "AUTO")
    s = got["statement"]
    assert s.startswith("For x from 1.5 to 4.5 the onset is subcritical with a fold of cycles below it")
    assert "the stable trim and a large stable wing-rock cycle coexist" in s
    assert "up to 3 deg wide, at x = 2.5: fold 28.000 deg, onset 31.000 deg" in s
    assert "stops only at the fold as it falls" in s and "larger than the unstable cycle starts it" in s
    got = _band(v, onset, nf, [4.5, 2.5, 3.5], [29.5, 28.0, 30.0])
    assert got["max_width_deg"] == pytest.approx(3.5, abs=1e-12)
    assert (got["at_value"], got["fold_deg"], got["source"]) == (4.5, 29.5, "AUTO")


def test_the_bistable_band_with_a_short_auto_curve_or_none():
    """Two AUTO points cover their interval (widths 3 and 3: the first counts); a single point covers nothing
    (the normal form's widths 2 and 1.5); without a fold anywhere there is no band."""
    v, onset, nf = [1.0, 2.0, 3.0], [30.0, 31.0, 32.0], [28.0, 29.5, NAN]
    got = _band(v, onset, nf, [1.0, 2.0], [27.0, 28.0])
    assert (got["at_value"], got["max_width_deg"], got["source"]) == (1.0, 3.0, "AUTO")
    got = _band(v, onset, nf, [2.0], [20.0])
    assert (got["at_value"], got["max_width_deg"], got["source"]) == (1.0, 2.0, "normal form")
    assert got["range"] == [1.0, 2.0]
    assert _band(v, onset, [NAN, NAN, NAN], [], []) is None


# -- the sensitivity table -------------------------------------------------------------------------------------


def fake_sensitivities(model, P=None, *, limit_cycle_deg=None):
    """Derivatives of five numbers a..e: an onset where a > 0, an amplitude where the limit-cycle angle is given."""
    P = model.nominal if P is None else np.asarray(P, dtype=float)
    onset = P[0] > 0
    return {
        "onset_deg": np.array([0.1, NAN, 0.0, -1.0, 0.05]) if onset else None,
        "p1": np.array([1.0, 2.0, 3.0, 4.0, 5.0]) if onset else None,
        "beta_amp": None if limit_cycle_deg is None else np.array([-0.5, 0.5, 1.0, 2.0, 4.0]),
        "margin": None if onset else np.array([0.3, 0.1, 0.0, 0.2, 0.05]),
        "values": {"a": float(P[0]), "limit_cycle_deg": limit_cycle_deg},
    }


@pytest.fixture
def five(monkeypatch):
    monkeypatch.setattr(parametric, "sensitivities", fake_sensitivities)
    return FakeModel(nominal=(1.0, 2.0, -1.0, 0.5, 3.0), names=("a", "b", "c", "d", "e"))


def test_sensitivity_rows_rank_by_the_onset_change_per_10_percent(five):
    """|d onset / d P * P| = 0.1, nan, 0, 0.5, 0.15: the order d, e, a, c, with b (no derivative) last; each
    change per 10 % is the derivative times 0.1 P."""
    rows, values = ps.sensitivity_rows(five, limit_cycle_deg=31.0)
    assert values == {"a": 1.0, "limit_cycle_deg": 31.0}
    assert [r["name"] for r in rows] == ["d", "e", "a", "c", "b"] and [r["rank"] for r in rows] == [1, 2, 3, 4, 5]
    d = rows[0]
    assert (d["value"], d["d_onset_deg"], d["d_p1"], d["d_beta_amp"]) == (0.5, -1.0, 4.0, 2.0)
    assert d["onset_deg_per_10pct"] == pytest.approx(-0.05, abs=1e-15)
    assert d["p1_per_10pct"] == pytest.approx(0.2, abs=1e-15)
    assert d["beta_amp_per_10pct"] == pytest.approx(0.1, abs=1e-15)
    assert math.isnan(d["d_margin"]) and math.isnan(d["margin_per_10pct"])
    assert set(d) == set(ps.SENSITIVITY_COLUMNS)


def test_sensitivity_rows_without_an_onset_rank_by_the_margin(five):
    """With a = -1 (no onset) and no limit-cycle angle the ranking is by |d margin / d P * P| = 0.3, 0.2, 0, 0.1,
    0.15 (a, b, e, d, c) and the onset, p1 and amplitude columns are nan."""
    rows, values = ps.sensitivity_rows(five, limit_cycle_deg=None, P=[-1.0, 2.0, -1.0, 0.5, 3.0])
    assert values == {"a": -1.0, "limit_cycle_deg": None}
    assert [r["name"] for r in rows] == ["a", "b", "e", "d", "c"]
    assert rows[0]["value"] == -1.0 and rows[0]["margin_per_10pct"] == pytest.approx(-0.03, abs=1e-15)
    assert all(math.isnan(r[c]) for r in rows for c in ("d_onset_deg", "d_p1", "d_beta_amp", "beta_amp_per_10pct"))


def test_sensitivity_rows_keep_the_data_files_order_among_equal_changes(monkeypatch):
    """Numbers that do not move the onset (a derivative of exactly zero, common for nonlinear terms) keep the
    data file's order behind the one that does."""
    n = 40
    d_onset = np.zeros(n)
    d_onset[[7, 23]] = [1.0, -2.0]
    monkeypatch.setattr(
        parametric,
        "sensitivities",
        lambda model, P, limit_cycle_deg: (
            {"onset_deg": d_onset, "p1": None, "beta_amp": None, "margin": None} | {"values": {}}
        ),
    )
    model = FakeModel(nominal=np.ones(n), names=[f"n{i}" for i in range(n)])
    rows, _ = ps.sensitivity_rows(model, limit_cycle_deg=None)
    assert [r["name"] for r in rows] == ["n23", "n7", *(f"n{i}" for i in range(n) if i not in (7, 23))]


# -- the uncertainty study's tables ------------------------------------------------------------------------------


def test_design_columns_and_parameters_are_inverse():
    """design.csv holds row, block, matrix and the uncertain number y of each row; the full vectors read back from
    it have y from the table and x nominal."""
    model = FakeModel()
    P = np.array([[1.0, 2.5], [1.0, 1.5], [1.0, 3.0]])
    d = {"names": ["y"], "P": P, "block": np.array([0, 0, 1]), "matrix": np.array(["A", "B", "A"])}
    table = ps.design_columns(model, d)
    assert list(table) == ["row", "block", "matrix", "y"]
    assert list(table["row"]) == [0, 1, 2] and list(table["block"]) == [0, 0, 1]
    assert list(table["matrix"]) == ["A", "B", "A"] and list(table["y"]) == [2.5, 1.5, 3.0]
    assert np.array_equal(ps.design_parameters(model, table), P)


def _results(rows, regime="subcritical"):
    return {
        "row": np.array(rows),
        **{k: np.array([float(r) for r in rows]) for k in ps.RESULT_COLUMNS if k not in ("regime", "cause")},
        "regime": np.array([regime] * len(rows)),
        "cause": np.array(["-"] * len(rows)),
    }


def test_join_samples_puts_the_chunks_results_beside_the_design():
    """samples.csv: the design's columns (row and block as integers) and the chunks' results in row order; chunks out
    of order, or none for a design with rows, are refused with that reason."""
    design = {
        "row": np.array([0.0, 1.0, 2.0]),
        "block": np.array([0.0, 0.0, 1.0]),
        "matrix": np.array(["A", "B", "A"]),
        "y": np.array([2.5, 1.5, 3.0]),
    }
    got = ps.join_samples(design, [_results([0, 1]), _results([2], "supercritical")], ["y"])
    assert list(got) == ["row", "block", "matrix", "y", *ps.RESULT_COLUMNS]
    assert got["row"].dtype.kind == "i" and got["block"].dtype.kind == "i" and list(got["block"]) == [0, 0, 1]
    assert list(got["matrix"]) == ["A", "B", "A"] and list(got["y"]) == [2.5, 1.5, 3.0]
    assert list(got["onset_deg"]) == [0.0, 1.0, 2.0]
    assert list(got["regime"]) == ["subcritical", "subcritical", "supercritical"]
    message = "^the evaluated chunks do not cover the design's rows in order$"
    with pytest.raises(ValueError, match=message):
        ps.join_samples(design, [_results([2]), _results([0, 1])], ["y"])
    with pytest.raises(ValueError, match=message):
        ps.join_samples(design, [], ["y"])


def test_join_samples_of_an_empty_design_without_chunks_is_empty():
    """Without uncertain numbers the design has no rows and there is nothing to evaluate: samples.csv is empty."""
    design = {"row": np.empty(0), "block": np.empty(0), "matrix": np.empty(0, str)}
    got = ps.join_samples(design, [], [])
    assert list(got) == ["row", "block", "matrix", *ps.RESULT_COLUMNS]
    assert all(len(c) == 0 for c in got.values())


def test_sample_rows_and_result_table_turn_missing_values_into_none_and_nan():
    """samples.csv's empty (nan) cells become None and numbers plain floats, text stays text; result_table turns None
    back into nan."""
    samples = {
        "row": np.array([0, 1]),
        "matrix": np.array(["A", "B"]),
        **{k: np.array([1.5, np.nan]) for k in ps.RESULT_COLUMNS},
        "regime": np.array(["subcritical", "no_onset"]),
        "cause": np.array(["-", "no_onset"]),
    }
    rows = ps.sample_rows(samples)
    assert rows[0] == {"matrix": "A", "regime": "subcritical", "cause": "-"} | {
        k: 1.5 for k in ps.RESULT_COLUMNS if k not in ("regime", "cause")
    }
    assert rows[1]["matrix"] == "B" and rows[1]["cause"] == "no_onset" and rows[1]["onset_deg"] is None
    assert all(type(v) is float for k, v in rows[0].items() if k not in ("matrix", "regime", "cause"))
    table = ps.result_table([{**r, "p1": None if r["p1"] is None else -r["p1"]} for r in rows])
    assert list(table) == list(ps.RESULT_COLUMNS)
    assert table["p1"][0] == -1.5 and math.isnan(table["p1"][1]) and table["regime"] == ["subcritical", "no_onset"]


# -- the uncertainty study ---------------------------------------------------------------------------------------


def test_sigma_is_relative_to_the_nominal_or_absolute():
    """10 % of |-0.4| is 0.04; an absolute 0.5 is 0.5."""
    u = ps.Uncertainty(
        {
            "x": {"kind": "relative", "amount": 0.1, "distribution": "normal"},
            "y": {"kind": "absolute", "amount": 0.5, "distribution": "uniform"},
        }
    )
    assert np.allclose(ps.Uncertainty(u).sigma(FakeModel(nominal=(-0.4, 2.0))), [0.04, 0.5], rtol=1e-15)


def test_the_design_of_two_uncertain_numbers_is_in_saltellis_block_order():
    """Eight blocks of A, AB1 (x from B), AB2 (y from B), B, the other number nominal: A and B are the seed's
    scrambled Sobol' points of dimension 4 (A the first two coordinates, B the last two), uniform x = 1 + 0.1 (2 u - 1)
    and normal y = 2 + 0.5 Phi^-1(u), so that a seed reproduces the design; without uncertain numbers it is
    empty, and a count of samples that is no power of two is refused."""
    from scipy.stats import norm, qmc

    model = FakeModel(nominal=(1.0, 2.0, 5.0), names=("x", "y", "z"))
    u = ps.Uncertainty(
        {
            "x": {"kind": "relative", "amount": 0.1, "distribution": "uniform"},
            "y": {"kind": "absolute", "amount": 0.5, "distribution": "normal"},
        }
    )
    d = ps.design(model, u, 8, seed=2)
    assert d["names"] == ["x", "y"] and d["P"].shape == (32, 3)
    assert list(d["matrix"]) == ["A", "AB1", "AB2", "B"] * 8 and list(d["block"]) == list(np.repeat(np.arange(8), 4))
    P = d["P"].reshape(8, 4, 3)
    A, AB1, AB2, B = (P[:, i] for i in range(4))
    sobol = qmc.Sobol(d=4, scramble=True, seed=2).random(8)
    assert np.allclose(A[:, 0], 1.0 + 0.1 * (2 * sobol[:, 0] - 1), rtol=1e-14, atol=0)
    assert np.allclose(A[:, 1], 2.0 + 0.5 * norm.ppf(sobol[:, 1]), rtol=1e-14, atol=0)
    assert np.allclose(B[:, 0], 1.0 + 0.1 * (2 * sobol[:, 2] - 1), rtol=1e-14, atol=0)
    assert np.allclose(B[:, 1], 2.0 + 0.5 * norm.ppf(sobol[:, 3]), rtol=1e-14, atol=0)
    assert np.array_equal(AB1, np.column_stack([B[:, 0], A[:, 1], A[:, 2]]))
    assert np.array_equal(AB2, np.column_stack([A[:, 0], B[:, 1], A[:, 2]]))
    assert np.all(P[..., 2] == 5.0)
    empty = ps.design(model, ps.Uncertainty(), 4, seed=2)
    assert empty["names"] == [] and empty["P"].shape == (0, 3)
    assert empty["block"].shape == (0,) and empty["block"].dtype.kind == "i" and empty["matrix"].shape == (0,)
    for samples in (0, 12):
        with pytest.raises(
            ValueError, match=f"^the samples of Saltelli's design must be a power of two, not {samples}$"
        ):
            ps.design(model, u, samples, seed=2)


def _variant_rows():
    """Six variants x = 0..5 of the stand-in, each with the cause of its missing results: 0 complete, 1 no onset
    (undamped from 20 deg on) and no cycle, 2 refused at the onset, 3 refused at the limit-cycle angle, 4 no
    stable cycle, 5 no onset (damped throughout)."""
    return np.array([[float(x), 2.0] for x in range(6)])


def scan_of(x, model):
    crossings = [] if x in (1.0, 5.0) else [{"alpha0_deg": 30.0 + x, "direction": "up"}]
    return parametric.Onsets(np.array(model.validity), np.array([0.5 if x == 1.0 else -0.5, -0.5]), crossings)


def fake_evaluate(model, row, *, limit_cycle_deg, scan):
    from wingrock.model.regime import first_up

    x = row[0]
    onset = first_up(scan.crossings)
    assert onset == (None if x in (1.0, 5.0) else 30.0 + x)
    p1 = {0.0: -1.0, 3.0: 0.5, 4.0: 0.5}.get(x)
    refused = {2.0: "at the onset", 3.0: "at the limit-cycle angle"}.get(x)
    beta = 0.1 if x == 0.0 else None
    regime = "no_onset" if onset is None else ("supercritical" if x == 0.0 else "subcritical")
    return parametric.Variant(regime, onset, p1, None, beta, beta, model.validity[0] / 100, limit_cycle_deg, refused)


@pytest.fixture
def evaluated(monkeypatch):
    def onsets(model, P=None, n_scan=0):
        P = np.asarray(P, dtype=float)
        return [scan_of(row[0], model) for row in P] if P.ndim == 2 else scan_of(P[0], model)

    monkeypatch.setattr(parametric, "onsets", onsets)
    monkeypatch.setattr(parametric, "evaluate", fake_evaluate)
    return FakeModel()


def test_evaluate_rows_name_the_cause_of_each_missing_result(evaluated):
    """Each variant's results with the causes of what is missing joined by +, the onset censored to the validity range
    (the onset, 20 deg where undamped from there on, else 40 deg) and the limit-cycle angle passed on; no rows,
    no results."""
    rows = ps.evaluate_rows(evaluated, _variant_rows(), limit_cycle_deg=31.0)
    assert [r["cause"] for r in rows] == [
        "-",
        "no_onset+no_cycle",
        "refused_at_onset",
        "refused_at_limit_cycle",
        "no_cycle",
        "no_onset+no_cycle",
    ]
    assert [r["onset_censored_deg"] for r in rows] == [30.0, 20.0, 32.0, 33.0, 34.0, 40.0]
    assert [r["onset_deg"] for r in rows] == [30.0, None, 32.0, 33.0, 34.0, None]
    assert [r["regime"] for r in rows] == ["supercritical", "no_onset", *["subcritical"] * 3, "no_onset"]
    assert rows[0] == {
        "regime": "supercritical",
        "onset_deg": 30.0,
        "onset_censored_deg": 30.0,
        "p1": -1.0,
        "beta_amp": 0.1,
        "phi_amp": 0.1,
        "theta_mean": 0.2,
        "lateral_freq": 31.0,
        "cause": "-",
    }
    assert ps.evaluate_rows(evaluated, np.empty((0, 2)), limit_cycle_deg=None) == []


def test_evaluate_rows_report_progress_every_tenth(evaluated):
    """Every tenth of the rows, counted from 1, in whole steps: 30 rows at every third, 25 at every second
    (25 // 10 = 2); 3 rows at every one."""
    calls = []
    for n, step in ((30, 3), (25, 2)):
        calls.clear()
        ps.evaluate_rows(evaluated, np.zeros((n, 2)), limit_cycle_deg=None, progress=lambda *a: calls.append(a))
        assert calls == [("variant %d of %d", i + 1, n) for i in range(0, n, step)]
    calls.clear()
    ps.evaluate_rows(evaluated, np.zeros((3, 2)), limit_cycle_deg=None, progress=lambda *a: calls.append(a))
    assert [c[1] for c in calls] == [1, 2, 3]


def test_sobol_indices_need_eight_blocks_and_a_variance_beyond_rounding():
    """Seven blocks are too few (every key None), eight enough; an output whose A and B evaluations are constant
    up to 1e-12 of their size (exactly zero included) has no indices, a small one varying around zero has them;
    the bootstrap's errors are the seed's."""
    rng = np.random.default_rng(4)
    y = rng.normal(size=(8, 4))
    few = ps.sobol_indices(y[:7], 2, seed=1)
    none = dict.fromkeys(("S1", "ST", "S1_se", "ST_se", "S1_sum", "S1_sum_se"))
    assert few == none | {"blocks": 7, "missing": 0}
    enough = ps.sobol_indices(y, 2, seed=1)
    assert len(enough["S1"]) == 2 and len(enough["ST_se"]) == 2 and enough["blocks"] == 8
    assert ps.sobol_indices(30.0 + 1e-13 * y, 2, seed=1)["S1"] is None  # a constant 30 up to its rounding
    assert ps.sobol_indices(1e-13 * y, 2, seed=1)["S1"] is not None  # small, but varying around zero
    assert ps.sobol_indices(np.zeros((8, 4)), 2, seed=1)["S1"] is None  # no amplitude anywhere: a stable trim
    flat = y.copy()
    flat[:, [0, -1]] = 30.0  # A and B do not vary (V = 0), only the mixed matrices do
    assert ps.sobol_indices(flat, 2, seed=1)["S1"] is None
    again = ps.sobol_indices(y, 2, seed=1)
    assert again["S1_se"] == enough["S1_se"] and again["ST_se"] == enough["ST_se"]  # the seed's bootstrap


def _study_rows():
    """Eight blocks (A, AB1, B) of one number: the A rows have onsets 30..35 deg (blocks 0..5, amplitudes 0 to
    0.05) and none in blocks 6 (censored at 20 deg, two causes) and 7 (at 40 deg); B of block 0 has none either
    (at 40 deg); the other rows' regime and cause must not count."""
    rows = []
    for b in range(8):
        onset = 30.0 + b if b < 6 else None
        regime = "subcritical" if b < 3 else ("supercritical" if b < 6 else "no_onset")
        cause = {2: "refused_at_limit_cycle", 6: "no_onset+no_cycle", 7: "no_onset"}.get(b, "-")
        censored = {6: 20.0, 7: 40.0}.get(b, onset)
        amp = 0.01 * b if b < 6 else None
        rows.append(
            {"matrix": "A", "onset_deg": onset, "onset_censored_deg": censored, "beta_amp": amp}
            | {"regime": regime, "cause": cause}
        )
        for m in ("AB1", "B"):
            none = m == "B" and b == 0
            rows.append(
                {"matrix": m, "onset_deg": None if none else 35.0 + b, "onset_censored_deg": 40.0 if none else 35.0 + b}
                | {"beta_amp": 0.5 + b, "regime": "supercritical", "cause": "no_cycle"}
            )
    return rows


def test_analyse_samples_counts_the_base_samples_and_censors_every_evaluation():
    """Quantiles, regime probabilities (binomial standard error) and causes over the eight A rows only; the censored
    onsets counted over all 24 evaluations; indices of the censored onset, none of the amplitude that two
    variants lack; the method as stated; the same seed, the same bootstrap errors."""
    u = ps.Uncertainty({"x": {"kind": "absolute", "amount": 1.0, "distribution": "uniform"}})
    out = ps.analyse_samples(["x"], u, _study_rows(), 8, 3, 31.0, (20, 40))
    assert (out["samples"], out["evaluations"], out["seed"], out["limit_cycle_deg"]) == (8, 24, 3, 31.0)
    assert out["uncertain"] == [{"name": "x", "kind": "absolute", "amount": 1.0, "distribution": "uniform"}]
    assert out["method"] == (
        "Saltelli design on a scrambled Sobol' sequence (scipy.stats.qmc.Sobol); S1 by Saltelli 2010, ST by Jansen "
        "(the formulas of SALib.analyze.sobol) over every block; bootstrap standard errors"
    )
    assert ps.analyse_samples(["x"], u, _study_rows(), 8, 3, 31.0, (20, 40)) == out  # the seed's bootstraps
    q = out["quantiles"]["onset_deg"]  # 30..35: linear interpolation at p (n - 1) = 0.25, 2.5, 4.75
    assert (q["q05"], q["q50"], q["q95"], q["mean"], q["count"]) == pytest.approx((30.25, 32.5, 34.75, 32.5, 6))
    assert all(q[k] > 0 for k in ("q05_se", "q50_se", "q95_se"))
    amp = out["quantiles"]["beta_amp"]
    assert (amp["q50"], amp["count"]) == (pytest.approx(0.025), 6)
    prob = out["regime_probability"]
    assert list(prob) == list(ps.REGIMES)
    assert [prob[k]["p"] for k in ps.REGIMES] == [3 / 8, 3 / 8, 2 / 8, 0.0, 0.0, 0.0]
    assert prob["no_onset"]["se"] == pytest.approx(math.sqrt(0.25 * 0.75 / 8), rel=1e-12)
    assert out["causes"] == {"refused_at_limit_cycle": 1, "no_onset": 2, "no_cycle": 1}
    assert out["censored_onset"] == {"validity_deg": [20.0, 40.0], "at_alpha0_min": 1, "at_alpha0_max": 2}
    onset, amp = out["sobol"]["onset_censored_deg"], out["sobol"]["beta_amp"]
    assert (onset["blocks"], onset["missing"]) == (8, 0) and len(onset["S1"]) == 1
    assert (amp["blocks"], amp["missing"], amp["S1"]) == (8, 2, None)


def test_analyse_samples_with_one_onset_has_no_quantiles():
    """A single base sample with an onset gives no quantiles (nor bootstrap errors) of the onset."""
    rows = _study_rows()
    for r in rows:
        if r["matrix"] == "A" and r["onset_deg"] != 30.0:
            r["onset_deg"] = None
    u = ps.Uncertainty({"x": {"kind": "absolute", "amount": 1.0, "distribution": "uniform"}})
    assert ps.analyse_samples(["x"], u, rows, 8, 3, None, (20, 40))["quantiles"]["onset_deg"] is None


def test_without_uncertain_numbers_there_is_nothing_to_propagate():
    """No uncertain number: no samples, no probabilities, no indices, and a statement saying where uncertainties are
    declared."""
    out = ps.analyse_samples([], ps.Uncertainty(), [], 8, 3, 31.0, (20, 40))
    assert out == {
        "samples": 0,
        "evaluations": 0,
        "seed": 3,
        "uncertain": [],
        "limit_cycle_deg": 31.0,
        "statement": out["statement"],
        "quantiles": {"onset_deg": None, "beta_amp": None},
        "regime_probability": {},
        "causes": {},
        "censored_onset": {"validity_deg": [20.0, 40.0], "at_alpha0_min": 0, "at_alpha0_max": 0},
        "sobol": {"onset_censored_deg": None, "beta_amp": None},
    }
    assert out["statement"].startswith("No uncertainty is declared")
    assert "[uncertainty] section" in out["statement"] and "study.uncertainty.parameters" in out["statement"]
    assert out["statement"].endswith("there is nothing to propagate.")


def test_the_standard_errors_are_those_of_a_bootstrap_of_whole_blocks():
    """Five bootstrap resamples of the eight blocks (rows drawn by the seed's generator, integers in [0, 8)): the
    standard errors are the sample standard deviations (ddof = 1) of the indices over the resamples, each
    resample's indices by Saltelli's S_i = mean(f_B (f_ABi - f_A)) / V and Jansen's S_Ti = mean((f_A - f_ABi)^2) / (2 V)
    on its outputs centred on their mean, V the variance of A and B together."""

    def indices(y):
        y = y - y.mean()
        fA, fB, fAB = y[:, 0], y[:, -1], y[:, 1:-1]
        V = np.var(np.concatenate([fA, fB]))
        return (fB[:, None] * (fAB - fA[:, None])).mean(axis=0) / V, ((fA[:, None] - fAB) ** 2).mean(axis=0) / (2 * V)

    y = np.random.default_rng(8).normal(size=(8, 4))
    got = ps.sobol_indices(y, 2, seed=6, resamples=5)
    rng = np.random.default_rng(6)
    boot = [indices(y[rng.integers(0, 8, 8)]) for _ in range(5)]
    S1, ST = np.array([b[0] for b in boot]), np.array([b[1] for b in boot])
    assert np.allclose(got["S1"], indices(y)[0], rtol=1e-12) and np.allclose(got["ST"], indices(y)[1], rtol=1e-12)
    assert np.allclose(got["S1_se"], S1.std(axis=0, ddof=1), rtol=1e-12)
    assert np.allclose(got["ST_se"], ST.std(axis=0, ddof=1), rtol=1e-12)
    assert got["S1_sum"] == pytest.approx(indices(y)[0].sum(), rel=1e-12)
    assert got["S1_sum_se"] == pytest.approx(S1.sum(axis=1).std(ddof=1), rel=1e-12)
    assert len(got["S1_se"]) == len(got["ST_se"]) == 2


def test_the_quantiles_errors_are_those_of_a_bootstrap_of_the_samples():
    """The quantiles of 0, 1, ..., 5 and nan (dropped): linear interpolation at p (n - 1) = 0.25, 2.5, 4.75, and
    their standard errors the sample standard deviations (ddof = 1) over five resamples of the six values drawn by
    the seed's generator; two values are enough for quantiles, one is not."""
    x = np.array([3.0, np.nan, 0.0, 5.0, 1.0, 4.0, 2.0])
    got = ps._quantiles(x, 9, resamples=5)
    assert (got["q05"], got["q50"], got["q95"], got["mean"], got["count"]) == pytest.approx((0.25, 2.5, 4.75, 2.5, 6))
    kept = x[np.isfinite(x)]
    rng = np.random.default_rng(9)
    boot = np.array([np.quantile(kept[rng.integers(0, 6, 6)], ps.QUANTILES) for _ in range(5)])
    se = boot.std(axis=0, ddof=1)
    assert [got["q05_se"], got["q50_se"], got["q95_se"]] == pytest.approx(list(se), rel=1e-12)
    two = ps._quantiles(np.array([1.0, 3.0]), 9)
    assert (two["q50"], two["count"]) == (2.0, 2)
    assert ps._quantiles(np.array([1.0, np.nan]), 9) is None
