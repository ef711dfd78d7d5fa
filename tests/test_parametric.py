"""Tests of wingrock.model.parametric: the model derived once for an aircraft's form against the pipeline's own sympy
derivations at the nominal numbers, and its exact derivatives against finite differences of recomputations."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from wingrock.inputs import aircraft
from wingrock.model import eom, parametric, regime
from wingrock.theory import higher_order

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "data" / "generic_fighter.txt"
LIMIT_CYCLE_DEG = 31.0


@pytest.fixture(scope="module")
def paper():
    ac = aircraft.parse(PAPER)
    return ac, parametric.ParametricModel.derive(ac)


@pytest.fixture(scope="module")
def references(paper, appendix):
    """The pipeline's numbers by its own routes: Eq. 8 by Lagrange's equations for the eigenvalue onset (the
    session's shared derivation), the full model's sympy Taylor expansion for the third and fifth orders."""
    ac, _ = paper
    return {
        "onset": appendix("R1").hopf,
        "cubic": appendix("R1").cubic,
        "third": higher_order.AircraftNormalForm(ac, 3),
        "fifth": higher_order.AircraftNormalForm(ac, 5),
    }


def test_the_polynomial_is_the_sympy_taylor_expansion_of_the_full_model(paper, references):
    _, model = paper
    for alpha0 in (21.0, 29.0, 38.5):
        ours, theirs = model.field(alpha0), references["fifth"].field(alpha0)
        a = {tuple(e): c for e, c in zip(ours.exponents, ours.coefficients)}
        b = {tuple(e): c for e, c in zip(theirs.exponents, theirs.coefficients)}
        scale = max(np.abs(c).max() for c in b.values())
        for mon in set(a) | set(b):
            assert np.abs(a.get(mon, 0) - b.get(mon, 0)).max() <= 1e-13 * scale, mon


def test_nominal_numbers_are_the_pipelines_to_1e9(paper, references):
    _, model = paper
    v = parametric.evaluate(model, limit_cycle_deg=LIMIT_CYCLE_DEG)
    assert v.regime == "supercritical"
    assert v.onset_deg == pytest.approx(references["onset"], rel=1e-9)
    assert v.p1 == pytest.approx(references["third"].normal_form(references["onset"]).p1, rel=1e-9)
    steady = references["fifth"].steady(LIMIT_CYCLE_DEG)
    for key in ("beta_amp", "phi_amp", "theta_mean", "lateral_freq"):
        assert getattr(v, key) == pytest.approx(steady[key], rel=1e-9), key
    # mu = 2 Re(lambda_DR), the exact theory's, at angles either side of the onset; it grows through the onset
    for alpha0 in (27.0, 31.0, 35.0):
        assert 2 * model.dutch_roll(math.radians(alpha0)).real == pytest.approx(
            references["third"].normal_form(alpha0).mu, rel=1e-9
        )
        assert parametric.reduction(model, alpha0, order=3).mu == pytest.approx(
            references["third"].normal_form(alpha0).mu, rel=1e-9
        )
    nf = references["third"].normal_form(references["onset"] + 0.5)
    assert v.mu_per_deg == pytest.approx(nf.mu / 0.5, rel=0.05)


@pytest.mark.parametrize(
    "name, expected",
    [
        ("supercritical_fighter", "supercritical"),
        ("subcritical_fighter", "subcritical"),
        ("stable_fighter", "no_onset"),
        ("no_dutch_roll_fighter", "no_dutch_roll"),
    ],
)
def test_the_regime_of_each_test_aircraft_is_the_pipelines(name, expected):
    model = parametric.ParametricModel.derive(aircraft.parse(ROOT / "tests" / "data" / f"{name}.txt"), order=3)
    assert parametric.evaluate(model, fifth=False).regime == expected


def test_the_model_survives_its_json_without_sympy(paper):
    _, model = paper
    again = parametric.ParametricModel(json.loads(json.dumps(model.to_dict())))
    P = model.nominal * (1 + 0.01 * np.random.default_rng(3).standard_normal(len(model.nominal)))
    assert np.array_equal(again.coefficients(0.51, P), model.coefficients(0.51, P))


def test_many_variants_at_once_equal_one_at_a_time(paper):
    _, model = paper
    rng = np.random.default_rng(4)
    P = model.nominal * (1 + 0.05 * rng.standard_normal((7, len(model.nominal))))
    a = np.radians(rng.uniform(20, 40, 7))
    batch = model.coefficients(a, P)
    for i in range(7):
        np.testing.assert_allclose(batch[i], model.coefficients(a[i], P[i]), rtol=1e-14, atol=1e-12)


def test_complex_step_coefficient_derivatives_equal_central_differences(paper):
    _, model = paper
    a = math.radians(30.0)
    dC = model.coefficient_derivatives(a)
    for j in (model.index["Ixz"], model.index["V"], model.index["b"], model.index["C_l:a0*p[L5]"], len(model.names)):
        step = 1e-6 * (max(abs(model.nominal[j]), 1.0) if j < len(model.names) else 1.0)
        if j < len(model.names):
            up, down = model.nominal.copy(), model.nominal.copy()
            up[j] += step
            down[j] -= step
            fd = (model.coefficients(a, up) - model.coefficients(a, down)) / (2 * step)
        else:
            fd = (model.coefficients(a + step) - model.coefficients(a - step)) / (2 * step)
        np.testing.assert_allclose(dC[j], fd, rtol=1e-6, atol=1e-7 * np.abs(fd).max())


def _onset(model, P):
    return regime.first_up(parametric.onsets(model, P).crossings)


def _p1(model, P):
    onset = _onset(model, P)
    return parametric.reduction(model, onset, P, order=3).p1


def _beta_amp(model, P):
    return parametric.evaluate(model, P, limit_cycle_deg=LIMIT_CYCLE_DEG).beta_amp


def _central(f, model, j, h=1e-5):
    """Central difference of f in number j with a relative step h (absolute for a zero number)."""
    step = h * max(abs(model.nominal[j]), 1e-3)
    up, down = model.nominal.copy(), model.nominal.copy()
    up[j] += step
    down[j] -= step
    return (f(model, up) - f(model, down)) / (2 * step)


@pytest.fixture(scope="module")
def exact(paper):
    _, model = paper
    return parametric.sensitivities(model, limit_cycle_deg=LIMIT_CYCLE_DEG)


def test_onset_sensitivities_equal_finite_differences_to_1e4(paper, exact):
    # every number whose 10 % change moves the onset by more than 1e-6 deg; the onset is root-found to 1e-12 deg
    _, model = paper
    d = exact["onset_deg"]
    assert exact["values"]["onset_deg"] == pytest.approx(_onset(model, model.nominal), rel=1e-12)
    checked = 0
    for j in np.flatnonzero(np.abs(d * model.nominal) * 0.1 > 1e-6):
        assert d[j] == pytest.approx(_central(_onset, model, j), rel=1e-4), model.names[j]
        checked += 1
    assert checked >= 20
    # numbers that only enter the nonlinear terms do not move the onset at all
    assert d[model.index["C_l:beta^3"]] == 0 and d[model.index["C_m:alpha^2"]] == 0


def _checked_numbers(model, d, top=6):
    ranked = [int(j) for j in np.argsort(-np.abs(d * model.nominal)) if np.isfinite(d[j])]
    return sorted(set(ranked[:top]) | {model.index[n] for n in ("Ixx", "Ixz", "V", "C_l:beta^2*p", "C_m:alpha")})


def test_p1_sensitivities_through_the_moving_onset_equal_finite_differences_to_1e4(paper, exact):
    _, model = paper
    d = exact["p1"]
    for j in _checked_numbers(model, d):
        assert d[j] == pytest.approx(_central(_p1, model, j), rel=1e-4, abs=1e-9 * abs(exact["values"]["p1"])), (
            model.names[j]
        )


def test_amplitude_sensitivities_equal_finite_differences_to_1e4(paper, exact):
    _, model = paper
    d = exact["beta_amp"]
    assert exact["values"]["beta_amp"] == pytest.approx(_beta_amp(model, model.nominal), rel=1e-12)
    for j in _checked_numbers(model, d):
        assert d[j] == pytest.approx(_central(_beta_amp, model, j), rel=1e-4, abs=1e-9), model.names[j]


def test_the_eq8_frequencies_are_the_lagrange_derivations(paper, references):
    ac, model = paper
    named = eom.named_functions(references["cubic"])
    for alpha0 in (22.0, 33.0):
        w2, W2 = model.frequencies_squared(math.radians(alpha0))
        assert math.sqrt(w2) == pytest.approx(named["omega1"](math.radians(alpha0)), rel=1e-12)
        assert math.sqrt(W2) == pytest.approx(named["Omega"](math.radians(alpha0)), rel=1e-12)


def test_without_an_onset_the_margin_derivative_equals_finite_differences():
    # the stable test aircraft: no onset, so the sensitivities are those of the largest Re(lambda_DR)
    model = parametric.ParametricModel.derive(aircraft.parse(ROOT / "tests" / "data" / "stable_fighter.txt"), order=3)
    s = parametric.sensitivities(model)
    assert s["onset_deg"] is None and s["values"]["margin"] < 0

    def margin(m, P):
        grid = np.linspace(*m.validity, 2001)
        return float(np.nanmax(m.dutch_roll(np.radians(grid), P).real))

    for name in ("C_l:p[L4]", "C_l:a0*p[L5]", "V"):
        j = model.index[name]
        assert s["margin"][j] == pytest.approx(_central(margin, model, j, h=1e-4), rel=2e-3), name


def test_the_scans_of_many_variants_at_once_are_those_one_at_a_time(paper):
    _, model = paper
    P = model.nominal * (1 + 0.05 * np.random.default_rng(8).standard_normal((6, len(model.nominal))))
    for row, scan in zip(P, parametric.onsets(model, P)):
        one = parametric.onsets(model, row)
        np.testing.assert_allclose(scan.dutch_roll_real, one.dutch_roll_real, rtol=1e-12, atol=1e-15)
        assert scan.crossings == one.crossings


def test_the_kinematic_rows_are_the_sympy_taylor_expansion_to_high_order():
    import sympy as sp

    from wingrock.model import series

    order = 9
    mons = parametric._monomials(order)
    where = {m: i for i, m in enumerate(mons)}
    y = sp.symbols("beta phi theta p q r", real=True)
    _, phi, theta, p, q, r = y
    for row, expr in enumerate(
        (p + (q * sp.sin(phi) + r * sp.cos(phi)) * sp.tan(theta), q * sp.cos(phi) - r * sp.sin(phi))
    ):
        expected = np.zeros(len(mons))
        for mon, c in sp.Poly(sp.Add(*series.taylor(expr, y, order)), *y).terms():
            expected[where[mon]] = float(c)
        np.testing.assert_allclose(parametric._kinematics(order, where)[:, row], expected, rtol=1e-15, atol=0)


def test_a_margin_inside_the_range_is_the_largest_re_lambda_and_moves_with_the_numbers():
    """The paper's aircraft with C_l:a0^2*p[L5] at 30 %: no onset, and the Dutch roll comes nearest to
    instability inside the validity range (near 31.6 deg), not at an end. The margin is the largest Re lambda_DR
    of a fine scan, at its angle, and its derivative that of the scan's maximum by finite differences."""
    model = parametric.ParametricModel.derive(aircraft.parse(PAPER), order=3)
    P = model.nominal.copy()
    P[model.index["C_l:a0^2*p[L5]"]] *= 0.3
    s = parametric.sensitivities(model, P)
    lo, hi = model.validity
    grid = np.linspace(lo, hi, 20001)
    real = model.dutch_roll(np.radians(grid), P).real
    assert s["onset_deg"] is None and np.nanmax(real) < 0
    assert lo + 1 < s["values"]["margin_deg"] < hi - 1
    assert s["values"]["margin_deg"] == pytest.approx(grid[np.nanargmax(real)], abs=2e-3)
    assert s["values"]["margin"] == pytest.approx(np.nanmax(real), abs=1e-9)

    def margin(m, Q):
        return float(np.nanmax(m.dutch_roll(np.radians(grid), Q).real))

    shifted = type("M", (), {"dutch_roll": model.dutch_roll, "nominal": P})()
    for name in ("C_l:p[L4]", "V"):
        j = model.index[name]
        assert s["margin"][j] == pytest.approx(_central(margin, shifted, j, h=1e-4), rel=2e-3), name


def test_a_variant_whose_reduction_refuses_at_the_onset_is_undecided(paper, monkeypatch):
    _, model = paper
    """The reduction refusing at the onset leaves p1 unknown: the regime is undecided (not supercritical, as a p1
    of 0 taken in its place would say), the onset and its slope stay, and ``refused`` names the angle and reason."""
    nominal = parametric.evaluate(model, fifth=False)
    monkeypatch.setattr(parametric, "try_reduction", lambda *args, **kwargs: (None, "the centre manifold is singular"))
    got = parametric.evaluate(model, fifth=False)
    assert nominal.regime == "supercritical" and nominal.p1 < 0
    assert (got.regime, got.p1, got.onset_deg, got.mu_per_deg) == (
        "undecided",
        None,
        nominal.onset_deg,
        nominal.mu_per_deg,
    )
    assert got.refused == f"at the onset {nominal.onset_deg:.4f} deg: the centre manifold is singular"


# -- the one-parameter family of one variant and the onsets by Delta_3 ------------------------------------------

#: The data files whose perturbed variants the onsets are checked on, with the reading (None: the file's only one).
VARIANT_AIRCRAFT = [(PAPER, "R1"), (PAPER, "R2")] + [(p, None) for p in sorted((ROOT / "tests" / "data").glob("*.txt"))]


def _perturbed(model, n, seed, spread):
    """``n`` variants of ``model``'s numbers, each number times 1 + spread * a standard normal."""
    rng = np.random.default_rng(seed)
    return model.nominal * (1 + spread * rng.standard_normal((n, len(model.nominal))))


def test_the_family_is_the_coefficients_to_rounding(paper):
    """Family (the numbers' part made once, the inverse inertia in closed form) against coefficients() (every entry
    broadcast, np.linalg.solve of the inertia) on random numbers and angles: one angle and several, all monomials,
    the linear ones (the Jacobian) and those of the third order, and complex steps in alpha0 and in the numbers."""
    _, model = paper
    rng = np.random.default_rng(11)
    third = model._orders[3]
    for row in _perturbed(model, 20, 11, 0.05):
        family = parametric.Family(model, row)
        angles = np.radians(rng.uniform(*model.validity, 4))
        for a in (angles[0], angles):
            ref = model.coefficients(a, row)
            scale = np.abs(ref).max()
            np.testing.assert_allclose(family.coefficients(a), ref, rtol=1e-13, atol=1e-15 * scale)
            np.testing.assert_allclose(
                family.coefficients(a, third), ref[..., third, :], rtol=1e-13, atol=1e-15 * scale
            )
            np.testing.assert_allclose(family.jacobian(a), model.jacobian(a, row), rtol=1e-13, atol=1e-15 * scale)
    da, Pc = model.directions(model.nominal)
    h = np.append(model.steps(model.nominal), parametric.COMPLEX_STEP)
    for k in range(0, len(Pc), 5):
        for a in (angles[1] + da[k], angles + da[k]):
            ref, got = model.coefficients(a, Pc[k]), parametric.Family(model, Pc[k]).coefficients(a)
            assert np.iscomplexobj(got)
            np.testing.assert_allclose(got.real, ref.real, rtol=1e-13, atol=1e-15 * np.abs(ref.real).max())
            derivative = ref.imag / h[k]
            np.testing.assert_allclose(got.imag / h[k], derivative, rtol=1e-12, atol=1e-14 * np.abs(derivative).max())


def test_a_variants_family_is_made_once_and_the_last_few_are_kept(paper):
    _, model = paper
    P = _perturbed(model, parametric._FAMILIES_KEPT + 1, 12, 0.01)
    first = model.family(P[0])
    assert model.family(P[0].copy()) is first  # the numbers, not the array, name it
    assert model.family(P[0].astype(complex)) is not first
    for row in P[1:]:
        model.family(row)
    assert model.family(P[0]) is not first  # the oldest went


def _eigenvalue_route(model, P):
    """The scan and crossings of the eigenvalues alone, as before the Newton refinement: Re lambda_DR of
    ParametricModel.dutch_roll_real (coefficients(), np.linalg.eigvals) on the scan, brentq on Re lambda_DR in each
    bracket to 1e-12 deg."""
    from scipy.optimize import brentq

    grid = np.linspace(*model.validity, regime.N_SCAN)
    values = model.dutch_roll_real(np.radians(grid), P)

    def real(a_deg):
        return float(model.dutch_roll(math.radians(a_deg), P).real)

    found = []
    for lo, hi, fa, fb in zip(grid, grid[1:], values, values[1:]):
        if np.isfinite(fa) and np.isfinite(fb) and (fa < 0 <= fb or fa >= 0 > fb):
            root = brentq(real, lo, hi, xtol=1e-12, rtol=4 * np.finfo(float).eps)
            found.append({"alpha0_deg": root, "direction": "up" if fa < 0 else "down"})
    return grid, values, found


@pytest.mark.parametrize("path, reading", VARIANT_AIRCRAFT, ids=lambda x: getattr(x, "stem", x))
def test_the_onsets_are_brentqs_on_the_eigenvalues_and_the_regimes_the_same(path, reading, monkeypatch):
    """On 40 perturbed variants of each aircraft (1 % and 4 %): the same crossings in the same directions as brentq on
    the eigenvalue route, to 1e-9 deg, the same points without a Dutch roll and Re lambda_DR on the scan to rounding;
    the regime and the refusal of evaluate() those of the eigenvalue route's scan and onset; d mu / d alpha0 at the
    onset the central difference of 2 Re lambda_DR. Most crossings are decided by the polynomial (no brentq)."""
    import scipy.optimize

    model = parametric.ParametricModel.derive(aircraft.parse(path, reading), order=3)
    brentq, by_brentq = scipy.optimize.brentq, []

    def counted(f, lo, hi, **kw):
        by_brentq.append((lo, hi))
        return brentq(f, lo, hi, **kw)

    crossings = 0
    for spread, seed in ((0.01, 21), (0.04, 22)):
        for P in _perturbed(model, 20, seed, spread):
            with monkeypatch.context() as m:
                m.setattr(scipy.optimize, "brentq", counted)
                scan = parametric.onsets(model, P)
            grid, values, found = _eigenvalue_route(model, P)
            np.testing.assert_array_equal(scan.grid_deg, grid)
            np.testing.assert_array_equal(np.isnan(scan.dutch_roll_real), np.isnan(values))
            np.testing.assert_allclose(scan.dutch_roll_real, values, rtol=1e-8, atol=1e-13)
            assert [c["direction"] for c in scan.crossings] == [c["direction"] for c in found]
            for ours, theirs in zip(scan.crossings, found):
                assert ours["alpha0_deg"] == pytest.approx(theirs["alpha0_deg"], abs=1e-9)
            crossings += len(found)
            v = parametric.evaluate(model, P, fifth=False, scan=scan)
            onset = regime.first_up(found)
            nf, why = (None, None) if onset is None else parametric.try_reduction(model, onset, P, 3)
            expected = regime.classify(grid, values, found, found, None if nf is None else nf.p1, model.validity)
            assert v.regime == expected["regime"]
            assert v.refused == (None if why is None else f"at the onset {onset:.4f} deg: {why}")
            if v.onset_deg is not None:
                h = 1e-5
                up, down = (model.dutch_roll(math.radians(onset + s), P).real for s in (h, -h))
                assert v.mu_per_deg == pytest.approx(2 * (up - down) / (2 * h), rel=1e-5, abs=1e-9)
    assert len(by_brentq) <= max(1, 0.1 * crossings)  # the polynomial decided at least nine crossings in ten


def test_where_the_polynomial_does_not_decide_the_eigenvalues_refine_the_onsets(paper, monkeypatch):
    """With no root of Delta_3 taken for the Dutch roll's (H4), every bracket is refined by brentq on the eigenvalues:
    the same crossings, and d mu / d alpha0 from the polynomial at the onset with the eigenvalues' Dutch roll."""
    from wingrock.model import characteristic

    _, model = paper
    P = _perturbed(model, 6, 15, 0.03)
    monkeypatch.setattr(characteristic, "crossing_is_dutch_roll", lambda a: False)
    for row in P:
        scan = parametric.onsets(model, row)
        _, _, found = _eigenvalue_route(model, row)
        assert scan.mu_per_deg == [None] * len(found) and len(found) >= 1
        for ours, theirs in zip(scan.crossings, found, strict=True):
            assert ours == {
                "alpha0_deg": pytest.approx(theirs["alpha0_deg"], abs=1e-9),
                "direction": theirs["direction"],
            }
        v = parametric.evaluate(model, row, fifth=False, scan=scan)
        h, onset = 1e-5, regime.first_up(found)
        up, down = (model.dutch_roll(math.radians(onset + s), row).real for s in (h, -h))
        assert v.mu_per_deg == pytest.approx(2 * (up - down) / (2 * h), rel=1e-5)


def test_many_variants_scanned_at_once_are_scanned_one_at_a_time(paper):
    _, model = paper
    P = _perturbed(model, 4, 13, 0.03)
    for row, scan in zip(P, parametric.onsets(model, P)):
        one = parametric.onsets(model, row)
        assert scan.crossings == one.crossings and scan.mu_per_deg == one.mu_per_deg
        np.testing.assert_array_equal(scan.dutch_roll_real, one.dutch_roll_real)


def test_the_dutch_roll_of_one_matrix_is_that_of_a_stack(paper):
    _, model = paper
    a = np.radians(np.linspace(*model.validity, 9))
    J = model.jacobian(a, _perturbed(model, 1, 14, 0.02)[0])
    J[0, 3, :] = 0.0  # a lateral block without an oscillatory pair
    J[0, 5, :] = 0.0
    stacked = model.dutch_roll(None, J=J)
    for k in range(len(a)):
        one = model.dutch_roll(None, J=J[k])
        assert (np.isnan(one) and np.isnan(stacked[k])) or one == pytest.approx(stacked[k], rel=1e-13)
    assert np.isnan(stacked[0])
