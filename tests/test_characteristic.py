"""Tests of wingrock.model.characteristic: the coefficients of the lateral characteristic polynomial against sympy
and numpy, Orlando's formula, and the polynomial route's signs and onsets against the Dutch-roll eigenvalues on
every test aircraft and on random classes of the ensemble of readings."""

import itertools
from pathlib import Path

import numpy as np
import pytest

from wingrock.inputs import aircraft
from wingrock.model import characteristic, parametric, regime
from wingrock.model.regime import N_SCAN
from wingrock.model.states import LATERAL_Y_INDEX
from wingrock.numerics import quartic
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
    # Re lambda_DR at the two angles: the root of the characteristic polynomial of the same lateral blocks (their
    # terms summed in another order) polished to the rounding of its coefficients, so equal to the rounding of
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
    # first guesses: one inside its bracket (taken), one outside and one missing (the regula-falsi point instead)
    start = np.array([1.5, 5.0, np.nan])
    got, _ = characteristic.newton(f, lo, hi, f(lo, slice(None))[0], f(hi, slice(None))[0], 1e-12, start=start)
    np.testing.assert_allclose(got, roots, rtol=0, atol=1e-12)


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
    decides = quartic.dutch_roll_sign

    def every_other_point(a):
        sign = decides(a)
        sign[..., 1::2] = np.where(np.isnan(sign[..., 1::2]), np.nan, 0.0)
        return sign

    with monkeypatch.context() as mp:
        mp.setattr(quartic, "dutch_roll_sign", every_other_point)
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
    decides = quartic.dutch_roll_sign
    half = rng.random(size=(2, 300)) < 0.5
    monkeypatch.setattr(quartic, "dutch_roll_sign", lambda c: np.where(half, 0.0, decides(c)))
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


def test_the_compiled_signs_are_the_numpy_routes():
    """quartic.dutch_roll_sign against characteristic.dutch_roll_sign (the same formulas in numpy) on random
    blocks of every kind (one or two complex pairs, none, of sizes from 0.05 to 3) and on blocks with a pair
    exactly on the imaginary axis, where neither may decide: the same sign, the same nan and the same 0 at every
    point, in the shape of the coefficients' leading axes."""
    rng = np.random.default_rng(7)
    A = rng.normal(size=(2, 20_000, 4, 4)) * rng.uniform(0.05, 3, size=(2, 20_000, 1, 1))
    w, s = rng.uniform(0.5, 5, size=(2, 200)), rng.uniform(0.1, 3, size=(2, 200))
    A[:, :200] = 0.0
    A[:, :200, 0, 1], A[:, :200, 1, 0] = w, -w  # +-i w
    A[:, :200, 2, 2], A[:, :200, 3, 3], A[:, :200, 2, 3] = -s, -2 * s, s
    Q = np.linalg.qr(rng.normal(size=(2, 200, 4, 4)))[0]
    A[:, :200] = Q @ A[:, :200] @ np.swapaxes(Q, -1, -2)  # the same eigenvalues, every entry rounded
    a = characteristic.coefficients(A)
    got, want = quartic.dutch_roll_sign(a), characteristic.dutch_roll_sign(a)
    assert got.shape == (2, 20_000)
    np.testing.assert_array_equal(got, want)
    assert np.all(got[:, :200] == 0)
    outcomes = {v: int(np.sum(got == v)) for v in (-1.0, 1.0)} | {"nan": int(np.isnan(got).sum())}
    assert min(outcomes.values()) > 1000, outcomes


def _term_sums(A):
    """The sum of the absolute values of the terms of each a_k of (H1) of blocks A (..., 4, 4), the scale of its
    rounding: the principal permanents of order k of |A|, summed."""
    B = np.abs(A)
    out = np.zeros(A.shape[:-2] + (4,))
    for k in range(1, 5):
        for rows in itertools.combinations(range(4), k):
            for columns in itertools.permutations(rows):
                out[..., k - 1] += np.prod([B[..., i, j] for i, j in zip(rows, columns)], axis=0)
    return out


def test_the_compiled_coefficients_are_those_of_the_blocks_they_sum():
    """quartic.class_coefficients on random tables: each point's entries are the base plus the class's table
    rows at the varying positions, its coefficients characteristic.coefficients of that block (the same
    formulas: equal to the rounding of the sum of the absolute values of the terms) and its flag Eq. 8's
    omega1^2 > 0 and Omega^2 > 0 (parametric.eq8_frequencies_squared)."""
    rng = np.random.default_rng(8)
    n_angles, n_classes = 7, 500
    varying = np.array([1, 4, 8, 9, 10, 11, 12, 14, 15, 16])  # a column, whole rows and dq'/dtheta
    base = rng.normal(size=(n_angles, 17))  # the lateral block row-major, then dq'/dtheta
    tables = rng.normal(size=(9, n_angles, len(varying)))
    rows = np.stack([rng.integers(0, 4, n_classes), rng.integers(4, 6, n_classes), rng.integers(6, 9, n_classes)], -1)
    alpha = np.radians(np.linspace(15, 40, n_angles))
    model = parametric.ParametricModel.derive(aircraft.parse(PAPER), order=1)
    gV = model.nominal[model.index["g"]] / model.nominal[model.index["V"]]
    weights = np.stack([gV * np.cos(alpha), np.sin(alpha), np.cos(alpha)], axis=-1)
    coef, flags = np.empty((n_classes, n_angles, 4)), np.empty((n_classes, n_angles), dtype=bool)
    quartic.class_coefficients(base, tables.reshape(9, -1), rows, varying, 16, weights, coef, flags)
    entries = np.repeat(base[None], n_classes, axis=0)
    entries[..., varying] += tables[rows].sum(axis=1)
    A = entries[..., :16].reshape(n_classes, n_angles, 4, 4)
    np.testing.assert_array_less(np.abs(coef - characteristic.coefficients(A)), 1e-14 * _term_sums(A))
    w2, W2 = parametric.eq8_frequencies_squared(alpha, model.nominal, model.index, A[..., 0], entries[..., 16])
    np.testing.assert_array_equal(flags, (w2 > 0) & (W2 > 0))
    assert 0.1 < flags.mean() < 0.9


def test_the_coefficients_of_classes_are_those_of_their_jacobians(paper_ensemble):
    """_Linear.coefficients (the entries summed from the per-id tables) against characteristic.coefficients of
    the blocks of _Linear.lateral (the same sums: to the rounding of the sum of the absolute values of the terms
    of each coefficient) and of the eigenvalue route's blocks (_Linear.jacobian: the linear terms summed at
    once, in another order, so entries apart by their own rounding; ten times that); the flags of Eq. 8 are the
    eigenvalue route's wherever omega1^2 and Omega^2 clear zero by more than rounding."""
    ens, crit, classes, _ = paper_ensemble
    m = ens.model
    angles = np.radians(np.linspace(*m.validity, N_SCAN))
    lin = ensemble._Linear(ens, angles)
    picks = lin.rows(classes)
    coef, dutch_roll = lin.coefficients(picks)
    A, _ = lin.lateral(picks[:, None], np.arange(N_SCAN))
    np.testing.assert_array_less(np.abs(coef - characteristic.coefficients(A)), 1e-14 * _term_sums(A))
    J = lin.jacobian(ens.parameters(ens.class_choices(classes))[:, lin.terms])
    A_eig = J[..., LATERAL_Y_INDEX, :][..., LATERAL_Y_INDEX]
    # entries of up to 1e3 summed from dozens of terms: apart by a few rounding errors of the largest
    np.testing.assert_allclose(A, A_eig, rtol=0, atol=1e-15 * np.abs(A_eig).max())
    np.testing.assert_array_less(np.abs(coef - characteristic.coefficients(A_eig)), 1e-13 * _term_sums(A_eig))
    w2, W2 = m.frequencies_squared(angles, m.nominal, J)
    clear = (np.abs(w2) > 1e-12) & (np.abs(W2) > 1e-12)
    np.testing.assert_array_equal(dutch_roll[clear], ((w2 > 0) & (W2 > 0))[clear])
    assert clear.mean() > 0.99


def test_the_compiled_dutch_roll_real_part_is_the_eigenvalues():
    """quartic.dutch_roll_real against the Dutch-roll eigenvalue (the oscillatory one of largest imaginary part)
    of random blocks: where it decides, nan exactly where the block has no complex pair and otherwise the real
    part to 1e-12 of the eigenvalue's modulus (the root polished to the rounding of the coefficients), with the
    sign quartic.dutch_roll_sign gives; a pair on the imaginary axis is left to the eigenvalues."""
    rng = np.random.default_rng(9)
    A = rng.normal(size=(40_000, 4, 4)) * rng.uniform(0.05, 3, size=(40_000, 1, 1))
    A[:100] = np.diag([0.0, 0.0, -1.0, -3.0])
    A[:100, 0, 1], A[:100, 1, 0] = 2.0, -2.0  # +-2i
    a = characteristic.coefficients(A)
    real, decided = quartic.dutch_roll_real(a)
    lam = np.linalg.eigvals(A)
    imag = np.where(lam.imag > 1e-9, lam.imag, -np.inf)
    pair = np.take_along_axis(lam, np.argmax(imag, axis=1)[:, None], axis=1)[:, 0]
    pair[~np.isfinite(imag.max(axis=1))] = np.nan
    assert not decided[:100].any() and decided[100:].mean() > 0.999
    real, pair = real[decided], pair[decided]
    np.testing.assert_array_equal(np.isnan(real), np.isnan(pair))
    assert 1000 < np.isnan(real).sum() < len(real) - 1000
    np.testing.assert_array_less(np.abs(real - pair.real)[np.isfinite(real)], 1e-12 * np.abs(pair)[np.isfinite(real)])
    sign = quartic.dutch_roll_sign(a)[decided]
    np.testing.assert_array_equal(sign, np.where(np.isnan(real), np.nan, np.where(real >= 0, 1.0, -1.0)))


def test_the_interpolated_starts_are_near_the_onsets(paper_ensemble):
    """_interpolated_roots: the root of the cubic through Delta_3 at four scan points around each onset's bracket
    lies in the bracket and within 1e-3 deg (a 250th of the scan step) of the onset at nineteen brackets in
    twenty, at a tenth of the distance of the regula-falsi point for most; where Delta_3 is a cubic in alpha0, its
    root, in the first and last brackets of the scan (their four points the scan's first or last) as in between."""
    ens, crit, classes, old = paper_ensemble
    grid = np.linspace(*ens.model.validity, N_SCAN)
    lin = ensemble._Linear(ens, np.radians(grid))
    rows = np.flatnonzero(np.isfinite(old["onset_deg"]))
    coef, _ = lin.coefficients(lin.rows(classes[rows]))
    first = np.searchsorted(grid, old["onset_deg"][rows]) - 1
    start = ensemble._interpolated_roots(grid, coef, first)
    inside = np.isfinite(start)
    assert np.all((start[inside] > grid[first[inside]]) & (start[inside] < grid[first[inside] + 1]))
    assert np.mean(np.abs(start - old["onset_deg"][rows]) < 1e-3) > 0.95
    d3 = characteristic.hurwitz(coef)[0][np.arange(len(rows))[:, None], first[:, None] + [0, 1]]
    falsi = grid[first + 1] - d3[:, 1] * (grid[first + 1] - grid[first]) / (d3[:, 1] - d3[:, 0])
    closer = np.abs(start - old["onset_deg"][rows]) < 0.1 * np.abs(falsi - old["onset_deg"][rows])
    assert closer.mean() > 0.8
    # Delta_3 = -a4 where a1 = 1 and a3 = 0: a cubic with one real root r
    roots = np.array([grid[0] + 0.1, grid[40] + 0.2, grid[-1] - 0.05])
    cubic = (grid[None, :] - roots[:, None]) * ((grid[None, :] - 30) ** 2 + 1)
    coef = np.zeros((3, N_SCAN, 4))
    coef[..., 0], coef[..., 3] = 1.0, -cubic
    got = ensemble._interpolated_roots(grid, coef, np.array([0, 40, N_SCAN - 2]))
    np.testing.assert_allclose(got, roots, rtol=0, atol=1e-12)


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
