"""Tests of wingrock.model.characteristic: the coefficients of the lateral characteristic polynomial against sympy
and numpy, Orlando's formula, and the polynomial route's signs and onsets against the Dutch-roll eigenvalues on
every test aircraft and on random classes of the ensemble of readings."""

from pathlib import Path

import numpy as np
import pytest

from wingrock.inputs import aircraft
from wingrock.model import characteristic, parametric
from wingrock.model.states import LATERAL_Y_INDEX
from wingrock.paper import regime
from wingrock.paper.regime import N_SCAN
from wingrock.studies import ensemble

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "data" / "generic_fighter.txt"
AIRCRAFT = [(PAPER, "R1"), (PAPER, "R2")] + [(p, None) for p in sorted((ROOT / "tests" / "data").glob("*.txt"))]


def test_the_coefficients_are_sympys_characteristic_polynomial():
    import sympy as sp

    M = sp.Matrix(4, 4, sp.symbols("m0:16"))
    lam = sp.Symbol("s")
    exact = sp.Poly(M.charpoly(lam).as_expr(), lam).all_coeffs()[1:]
    got = characteristic.coefficients(np.array(M.tolist(), dtype=object))
    assert all(sp.expand(g - e) == 0 for g, e in zip(got, exact))


def test_the_coefficients_and_orlandos_formula_at_random_points():
    A = np.random.default_rng(0).normal(size=(500, 4, 4))
    a = characteristic.coefficients(A)
    assert np.allclose(a[:, 0], -np.trace(A, axis1=1, axis2=2), rtol=1e-13, atol=1e-13)
    assert np.allclose(a[:, 3], np.linalg.det(A), rtol=1e-12, atol=1e-12)
    assert np.allclose(a, [np.poly(m)[1:] for m in A], rtol=1e-11, atol=1e-11)
    lam = np.linalg.eigvals(A)
    pairs = np.prod([lam[:, i] + lam[:, j] for i in range(4) for j in range(i + 1, 4)], axis=0)
    assert np.allclose(characteristic.hurwitz(a)[0], pairs.real, rtol=1e-9, atol=1e-9)


def _routes(model, P, grid):
    """(eigenvalue signs, polynomial signs, eigenvalue crossings, polynomial onset) of one variant on ``grid``."""
    a = np.radians(grid)
    J = model.jacobian(a, P)
    real = model.dutch_roll_real(a, P, J)
    eig = np.where(np.isfinite(real), np.where(real >= 0, 1.0, -1.0), np.nan)
    A = J[:, LATERAL_Y_INDEX][:, :, LATERAL_Y_INDEX]
    sign, coef, decided = ensemble._dutch_roll_signs(model, a, A[None], J[None, :, 4, 2], P)
    return eig, sign[0], coef[0], decided[0]


@pytest.mark.parametrize("path, reading", AIRCRAFT, ids=lambda x: getattr(x, "stem", x))
def test_every_test_aircraft_has_the_eigenvalue_routes_onsets_and_classification(path, reading):
    model = parametric.ParametricModel.derive(aircraft.parse(path, reading), order=1)
    P = model.nominal
    grid = np.linspace(*model.validity, N_SCAN)
    eig, sign, coef, decided = _routes(model, P, grid)
    np.testing.assert_array_equal(sign, eig)  # the same signs, the same points without a Dutch roll
    scan = parametric.onsets(model, P)
    ups = np.flatnonzero((sign[:-1] < 0) & (sign[1:] >= 0))
    downs = np.flatnonzero((sign[:-1] >= 0) & (sign[1:] < 0))
    assert [c["direction"] for c in scan.crossings].count("up") == len(ups)
    assert len(scan.crossings) == len(ups) + len(downs)
    if len(ups):
        i = ups[:1]
        with pytest.MonkeyPatch.context() as mp:  # decided by the polynomial: the eigenvalues are not asked
            mp.setattr(characteristic, "illinois", _refused)
            got = ensemble._refine_hurwitz(
                model, P[None], grid[i], grid[i + 1], coef[i], coef[i + 1], decided[i] & decided[i + 1]
            )
        first = regime.first_up(scan.crossings)
        assert got[0] == pytest.approx(first, abs=1e-9)


def _refused(*args, **kwargs):
    raise AssertionError("the eigenvalues' bisection was asked where the polynomial decides")


def test_ten_thousand_random_classes_have_the_eigenvalue_routes_onsets_and_classification():
    cands = aircraft.candidates(PAPER)
    ens = ensemble.Ensemble(cands, parametric.ParametricModel.derive(cands.union, order=1))
    crit = ensemble.criteria({}, aircraft.parse(PAPER).stated)
    classes = np.sort(np.random.default_rng(28).choice(ens.n_classes, size=10_000, replace=False))
    new = ensemble.scan_classes(ens, classes, crit)
    old = ensemble.scan_classes(ens, classes, crit, route="eigenvalues")
    for key in ("crossings", "linear_consistent"):
        np.testing.assert_array_equal(new[key], old[key])
    # Re lambda_DR at the two angles: the same lateral blocks summed in another order, so equal to the rounding of
    # eigenvalues of size about 5 rad/s, on either side of zero alike
    for key in ("re_stable", "re_wing_rock"):
        np.testing.assert_allclose(new[key], old[key], rtol=0, atol=1e-12)
        np.testing.assert_array_equal(np.sign(new[key]), np.sign(old[key]))
    np.testing.assert_array_equal(np.isnan(new["onset_deg"]), np.isnan(old["onset_deg"]))
    assert np.isfinite(new["onset_deg"]).sum() > 1000 and (old["crossings"] > 1).sum() > 10
    # where the eigenvalue route's regula falsi stops short (the Dutch roll jumping between two complex pairs),
    # brentq's root of one variant at a time decides
    differ = np.flatnonzero(np.abs(new["onset_deg"] - old["onset_deg"]) > 1e-9)
    assert len(differ) < 20
    for k in differ:
        P = ens.parameters(ens.class_choices(classes[[k]]))[0]
        first = regime.first_up(parametric.onsets(ens.model, P).crossings)
        assert new["onset_deg"][k] == pytest.approx(first, abs=1e-9)


def test_a_route_that_is_neither_is_refused():
    cands = aircraft.candidates(PAPER)
    ens = ensemble.Ensemble(cands)
    with pytest.raises(ValueError, match="route must be 'polynomial' or 'eigenvalues', not 'roots'"):
        ensemble.scan_classes(ens, [0], {}, route="roots")


def test_the_sign_of_delta_3_alone_is_the_eigenvalues_where_it_decides():
    A = np.random.default_rng(1).normal(size=(20_000, 4, 4))
    a = characteristic.coefficients(A)
    sign = characteristic.one_pair_sign(a)
    lam = np.linalg.eigvals(A[sign != 0])
    assert (sign != 0).sum() > 500 and (sign == 1).any() and (sign == -1).any()
    assert np.all((np.abs(lam.imag) > 1e-9).sum(axis=1) == 2)  # exactly one complex pair
    pair = np.take_along_axis(lam, np.argmax(lam.imag, axis=1)[:, None], axis=1)[:, 0]
    np.testing.assert_array_equal(sign[sign != 0], np.where(pair.real >= 0, 1.0, -1.0))


def test_newton_kept_in_the_bracket_finds_the_roots():
    lo, hi = np.array([0.0, 1.0, -2.0]), np.array([2.0, 3.0, 0.5])
    roots = np.array([np.sqrt(2), 1.0 + 1e-13, -1.9])

    def f(x, rows):
        r = roots[rows]
        return (x - r) ** 3 + (x - r), 3 * (x - r) ** 2 + 1, x[:, None]

    got, last = characteristic.newton(f, lo, hi, f(lo, slice(None))[0], f(hi, slice(None))[0], 1e-12)
    np.testing.assert_allclose(got, roots, rtol=0, atol=1e-12)
    np.testing.assert_allclose(last[:, 0], roots, rtol=0, atol=1e-9)


@pytest.fixture(scope="module")
def paper_ensemble():
    """The paper's ensemble of readings at order 1, its criteria and 600 random classes with their scan by the
    eigenvalue route and each onset by brentq one variant at a time (the check every polynomial-route result below
    is set against)."""
    cands = aircraft.candidates(PAPER)
    ens = ensemble.Ensemble(cands, parametric.ParametricModel.derive(cands.union, order=1))
    crit = ensemble.criteria({}, aircraft.parse(PAPER).stated)
    classes = np.sort(np.random.default_rng(5).choice(ens.n_classes, size=600, replace=False))
    old = ensemble.scan_classes(ens, classes, crit, route="eigenvalues")
    # where the eigenvalue route's regula falsi stops short (the Dutch roll jumping between two complex pairs),
    # brentq's root of the one variant
    for k in np.flatnonzero(np.isfinite(old["onset_deg"])):
        P = ens.parameters(ens.class_choices(classes[[k]]))[0]
        old["onset_deg"][k] = regime.first_up(parametric.onsets(ens.model, P).crossings)
    return ens, crit, classes, old


def _same_scan(new, old):
    for key in ("crossings", "linear_consistent"):
        np.testing.assert_array_equal(new[key], old[key])
    for key in ("re_stable", "re_wing_rock"):
        np.testing.assert_allclose(new[key], old[key], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(np.isnan(new["onset_deg"]), np.isnan(old["onset_deg"]))
    ok = np.isfinite(old["onset_deg"])
    np.testing.assert_allclose(new["onset_deg"][ok], old["onset_deg"][ok], rtol=0, atol=1e-9)


def test_one_class_per_batch_is_the_scan_of_all_in_one(paper_ensemble):
    """Batches that hold no onset (the first two classes have none) and batches that do, in any order."""
    ens, crit, classes, old = paper_ensemble
    none, some = np.flatnonzero(np.isnan(old["onset_deg"])), np.flatnonzero(np.isfinite(old["onset_deg"]))
    assert len(none) > 2 and len(some) > 50
    pick = np.concatenate([none[:2], some[:3], none[2:3], some[3:5]])
    sub = {k: v[pick] for k, v in old.items()}
    _same_scan(ensemble.scan_classes(ens, classes[pick], crit, batch=1), sub)
    _same_scan(ensemble.scan_classes(ens, classes[pick], crit, route="eigenvalues", batch=3), sub)


def test_each_branch_of_the_onsets_refinement_alone_gives_the_eigenvalue_routes_onsets(paper_ensemble, monkeypatch):
    """Newton's method on Delta_3 where the polynomial decides both ends of the bracket, the eigenvalues'
    bisection at the other rows: the polynomial made to decide at every other scan point only sends every
    onset to the bisection (each bracket has one undecided end), and a crossing refused as not the Dutch roll's
    sends it there too; the onsets stay the eigenvalue route's."""
    ens, crit, classes, old = paper_ensemble
    asked = []
    illinois = characteristic.illinois

    def spy(f, lo, *args, **kwargs):
        asked.append(len(lo))
        return illinois(f, lo, *args, **kwargs)

    monkeypatch.setattr(characteristic, "illinois", spy)
    n_onsets = int(np.isfinite(old["onset_deg"]).sum())
    decides = characteristic.dutch_roll_sign

    def every_other_point(a):
        sign = decides(a)
        sign[..., 1::2] = np.where(np.isnan(sign[..., 1::2]), np.nan, 0.0)
        return sign

    with monkeypatch.context() as mp:
        mp.setattr(characteristic, "dutch_roll_sign", every_other_point)
        _same_scan(ensemble.scan_classes(ens, classes, crit), old)
    assert sum(asked) == n_onsets
    asked.clear()
    with monkeypatch.context() as mp:
        mp.setattr(characteristic, "crossing_is_dutch_roll", lambda a: np.zeros(len(a), dtype=bool))
        _same_scan(ensemble.scan_classes(ens, classes, crit), old)
    assert sum(asked) == n_onsets
    asked.clear()
    _same_scan(ensemble.scan_classes(ens, classes, crit), old)
    assert sum(asked) < n_onsets / 20  # as where the Dutch roll jumps between two complex pairs


def test_the_signs_are_the_eigenvalues_on_random_jacobians_where_the_polynomial_decides_and_where_not(monkeypatch):
    """Random Jacobians (omega1^2 and Omega^2 of either sign and of any size, one or two complex pairs), the
    signs of Re lambda_DR by the polynomial, and by the eigenvalues where it is made not to decide at half the
    points, against the eigenvalues of the full Jacobians (nan where the theory has no Dutch roll)."""
    model = parametric.ParametricModel.derive(aircraft.parse(PAPER), order=1)
    rng = np.random.default_rng(11)
    a = np.radians(rng.uniform(10, 40, size=300))
    J = rng.normal(size=(2, 300, 6, 6)) * rng.uniform(0.05, 3, size=(2, 300, 1, 1))
    real = model.dutch_roll_real(a, model.nominal, J)
    eig = np.where(np.isfinite(real), np.where(real >= 0, 1.0, -1.0), np.nan)
    w2, W2 = model.frequencies_squared(a, model.nominal, J)
    assert ((w2 > 0) & (w2 < 1)).sum() > 20 and ((W2 > 0) & (W2 < 1)).sum() > 20 and (w2 < 0).sum() > 20
    assert (eig == 1).sum() > 20 and (eig == -1).sum() > 20 and np.isnan(eig).sum() > 100
    A = J[..., LATERAL_Y_INDEX, :][..., LATERAL_Y_INDEX]
    sign, coef, decided = ensemble._dutch_roll_signs(model, a, A, J[..., 4, 2])
    np.testing.assert_array_equal(sign, eig)
    np.testing.assert_allclose(coef, characteristic.coefficients(A), rtol=0, atol=0)
    # g / V of Eq. 8 from the numbers given: a V of a tenth moves omega1^2 (and the points with a Dutch roll)
    P = model.nominal.copy()
    P[model.index["V"]] /= 10
    real = model.dutch_roll_real(a, P, J)
    slow = np.where(np.isfinite(real), np.where(real >= 0, 1.0, -1.0), np.nan)
    assert (np.isnan(slow) != np.isnan(eig)).sum() > 5
    np.testing.assert_array_equal(ensemble._dutch_roll_signs(model, a, A, J[..., 4, 2], P)[0], slow)
    decides = characteristic.dutch_roll_sign
    half = rng.random(size=(2, 300)) < 0.5
    monkeypatch.setattr(characteristic, "dutch_roll_sign", lambda c: np.where(half, 0.0, decides(c)))
    sign, _, decided = ensemble._dutch_roll_signs(model, a, A, J[..., 4, 2])
    np.testing.assert_array_equal(decided, ~half | ~((w2 > 0) & (W2 > 0)))  # no Dutch roll: nothing to decide
    np.testing.assert_array_equal(sign, eig)


def test_the_slope_of_delta_3_is_its_central_difference():
    model = parametric.ParametricModel.derive(aircraft.parse(PAPER), order=1)
    P = np.repeat(model.nominal[None], 5, axis=0)
    x = np.linspace(18.0, 32.0, 5)
    d3, slope, coef = ensemble._delta_3(model, P, x)
    A = model.jacobian(np.radians(x), P)[..., LATERAL_Y_INDEX, :][..., LATERAL_Y_INDEX]
    np.testing.assert_allclose(coef, characteristic.coefficients(A), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(d3, characteristic.hurwitz(characteristic.coefficients(A))[0], rtol=1e-12)
    h = 1e-4
    central = (ensemble._delta_3(model, P, x + h)[0] - ensemble._delta_3(model, P, x - h)[0]) / (2 * h)
    np.testing.assert_allclose(slope, central, rtol=1e-6)
    assert np.all(np.abs(slope) > 1e-3 * np.abs(d3).max() / 14)  # a slope that matters


def test_one_set_in_python_numbers_is_the_array_route():
    """coefficients of one matrix, hurwitz and crossing_is_dutch_roll of one set of coefficients (Python numbers)
    are those of the same inputs in a stack (array operations): the same operations in the same order, so the same
    doubles for real input; for complex steps equal to rounding (numpy multiplies complex numbers its own way)."""
    rng = np.random.default_rng(5)
    A = rng.normal(size=(200, 4, 4)) + 1j * 1e-30 * rng.normal(size=(200, 4, 4))
    a = characteristic.coefficients(A.real)
    np.testing.assert_array_equal(np.array([characteristic.coefficients(m) for m in A.real]), a)
    np.testing.assert_array_equal(np.array([characteristic.hurwitz(x) for x in a]).T, characteristic.hurwitz(a))
    step = characteristic.coefficients(A)
    one = np.array([characteristic.coefficients(m) for m in A])
    np.testing.assert_array_equal(one.real, step.real)
    np.testing.assert_allclose(
        one.imag * 1e30, step.imag * 1e30, rtol=1e-12, atol=1e-12 * np.abs(step.imag).max() * 1e30
    )
    a = characteristic.coefficients(A.real)
    stacked = characteristic.crossing_is_dutch_roll(a)
    assert stacked.any() and not stacked.all()
    np.testing.assert_array_equal([characteristic.crossing_is_dutch_roll(x) for x in a], stacked)


def test_newton_one_bracket_at_a_time_is_the_vectorised_steps(monkeypatch):
    """Up to _ONE_BY_ONE brackets newton runs each in Python numbers: the same roots and extras as the array steps,
    for brackets that converge by Newton steps, that bisect (a step leaving the bracket) and that start at a root."""
    roots = np.array([0.3, 1.7, -2.2])
    lo, hi = np.array([0.0, 1.0, -2.2]), np.array([1.0, 3.0, -1.0])

    def f(x, rows):
        r = roots[rows]
        value = np.tanh(4 * (x - r)) * (1 + x * x)  # steep: Newton from the regula-falsi point overshoots
        slope = 4 / np.cosh(4 * (x - r)) ** 2 * (1 + x * x) + np.tanh(4 * (x - r)) * 2 * x
        return value, slope, np.stack([value, x], axis=-1)

    f_lo, f_hi = f(lo, np.arange(3))[0], f(hi, np.arange(3))[0]
    one = characteristic.newton(f, lo, hi, f_lo, f_hi, 1e-12)
    monkeypatch.setattr(characteristic, "_ONE_BY_ONE", 0)
    together = characteristic.newton(f, lo, hi, f_lo, f_hi, 1e-12)
    np.testing.assert_array_equal(one[0], together[0])
    np.testing.assert_array_equal(one[1], together[1])
    np.testing.assert_allclose(one[0], roots, atol=1e-12)
