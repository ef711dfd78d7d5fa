"""AUTO continuation (wingrock.numerics.continuation) against closed forms and simulation."""

import csv
import math
import os

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline
from scipy.optimize import brentq

from wingrock.files import write_table
from wingrock.inputs import aircraft
from wingrock.model import eom
from wingrock.model.linear import dutch_roll
from wingrock.model.states import LATERAL_Y_INDEX
from wingrock.numerics import continuation as C

C0 = 0.5  # radians: Hopf point of the test systems (28.6479 deg)
ALPHA_RANGE = (20.0, 40.0)
ORBIT_RANGE = (20.0, 36.0)


def hopf_normal_form(sign=-1):
    """x' = mu x - y + sign x r^2, y' = x + mu y + sign y r^2, mu = alpha0 - C0."""
    x, y, a = sp.symbols("x y alpha0")
    mu = a - C0
    r2 = x**2 + y**2
    return [x, y], [mu * x - y + sign * x * r2, x + mu * y + sign * y * r2], a


@pytest.fixture(scope="module")
def supercritical():
    return C.hopf_continuation(*hopf_normal_form(-1), ALPHA_RANGE, ORBIT_RANGE)


@pytest.fixture(scope="module")
def subcritical():
    return C.hopf_continuation(*hopf_normal_form(+1), ALPHA_RANGE, ORBIT_RANGE)


def mu_of(result):
    return np.radians(result.alpha0_deg) - C0


# -- .ode generation ----------------------------------------------------------------


def test_ode_text_long_expression_matches_sympy(tmp_path):
    """A 6-state field with hundreds of 17-digit terms is split into short
    lines and XPPAUT evaluates it exactly as sympy does."""
    import xpplab

    xs = sp.symbols("b p t bd pd td")
    a = sp.Symbol("alpha0")
    rng = np.random.default_rng(1)
    monomials = sorted(sp.itermonomials(xs, 3, 1), key=sp.default_sort_key)
    rhs = [
        sum(float(c) * m for c, m in zip(rng.normal(size=len(monomials)), monomials)) * (1 + sp.sin(a) * sp.cos(a))
        + sp.tan(a) * xs[i]
        for i in range(6)
    ]
    text = C.xpp_ode_text(xs, rhs, a, parameter_value=0.4)
    assert len(monomials) == 83
    assert max(len(line) for line in text.splitlines()) <= C.MAX_LINE
    path = tmp_path / "long.ode"
    path.write_text(text)
    f = sp.lambdify([xs, a], rhs, "numpy")
    with xpplab.Model(path) as m:
        for value in (0.4, 0.6):
            m.set(p0=value)
            for _ in range(3):
                x = rng.uniform(-1, 1, 6)
                ref = np.array(f(x, value))
                assert np.allclose(m.rhs(x), ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())


def test_ode_text_numbers_round_trip(tmp_path):
    """Floats reach XPPAUT as the same doubles (repr precision)."""
    import xpplab

    x, a = sp.symbols("x alpha0")
    c = 0.1 + 0.2  # 0.30000000000000004
    path = tmp_path / "num.ode"
    path.write_text(C.xpp_ode_text([x], [sp.Float(c, 17) + 0 * x], a))
    with xpplab.Model(path) as m:
        assert m.rhs([0.0])[0] == c


def test_ode_text_rejects_free_symbols():
    x, a, k = sp.symbols("x alpha0 k")
    with pytest.raises(ValueError, match="k"):
        C.xpp_ode_text([x], [k * x], a)


# -- (a) Hopf normal form: closed forms -----------------------------------------------


@pytest.mark.build
def test_normal_form_hopf_location(supercritical):
    assert len(supercritical.hopf) == 1
    h = supercritical.hopf[0]
    assert h.alpha0 == pytest.approx(C0, abs=1e-7)
    assert h.alpha0_deg == pytest.approx(math.degrees(C0), abs=1e-5)
    assert h.stable_before


@pytest.mark.build
def test_normal_form_amplitude_and_period(supercritical):
    r = supercritical
    mu = mu_of(r)
    assert mu.min() > 0 and r.alpha0_deg.max() >= ORBIT_RANGE[1]
    assert len(r.alpha0_deg) > 20
    for s in ("x", "y"):
        np.testing.assert_allclose(r.amplitude[s], np.sqrt(mu), rtol=1e-5)
        np.testing.assert_allclose(r.mean[s], 0.0, atol=1e-10)
    np.testing.assert_allclose(r.period, 2 * np.pi, rtol=1e-9)


# -- (b) stability from the Floquet multipliers ------------------------------------


def nontrivial_multiplier(result):
    """The multiplier farthest from the trivial one (1)."""
    m = result.multipliers
    return m[np.arange(len(m)), np.abs(m - 1).argmax(axis=1)]


@pytest.mark.build
def test_supercritical_orbits_stable(supercritical):
    r = supercritical
    assert r.stable.all()
    # Radial Floquet exponent of the normal form: -2 mu per unit time.
    far = mu_of(r) > 0.01
    np.testing.assert_allclose(nontrivial_multiplier(r)[far].real, np.exp(-4 * np.pi * mu_of(r)[far]), rtol=1e-3)


@pytest.mark.build
def test_subcritical_orbits_unstable(subcritical):
    r = subcritical
    mu = mu_of(r)
    assert r.hopf[0].alpha0 == pytest.approx(C0, abs=1e-7)
    assert mu.max() < 0 and r.alpha0_deg.min() <= ORBIT_RANGE[0]
    assert not r.stable.any()
    np.testing.assert_allclose(r.amplitude["x"], np.sqrt(-mu), rtol=1e-5)
    far = mu < -0.01
    np.testing.assert_allclose(nontrivial_multiplier(r)[far].real, np.exp(-4 * np.pi * mu[far]), rtol=1e-3)


# -- (c) six states, trigonometric coefficients, rotated ------------------------------


def six_state_system():
    """Hopf normal form (x, y) driving damped linear modes, then mixed by a
    constant matrix T: u = T v. Hopf at sin(alpha0) = sin(C0), period
    2 pi / omega, mean(v) = (0, 0, mu/2, 0, 0, 0)."""
    v = sp.symbols("x y z1 z2 z3 z4")
    x, y, z1, z2, z3, z4 = v
    a = sp.Symbol("alpha0")
    mu = sp.sin(a) - math.sin(C0)
    omega = 1 + sp.tan(a) / 5
    r2 = x**2 + y**2
    fv = sp.Matrix(
        [
            mu * x - omega * y - x * r2,
            omega * x + mu * y - y * r2,
            -z1 + x**2,
            z3,
            -4 * z2 - z3 / 2 + x**3,
            -2 * z4 + sp.cos(a) * x * y,
        ]
    )
    rng = np.random.default_rng(7)
    T = np.eye(6) + 0.3 * rng.uniform(-1, 1, (6, 6))
    u = sp.symbols("u1:7")
    back = dict(zip(v, sp.Matrix(np.linalg.inv(T)) * sp.Matrix(u)))
    fu = (sp.Matrix(T) * fv.xreplace(back)).expand()
    return list(u), list(fu), a, T, sp.lambdify([u, a], list(fu), "numpy"), mu, omega


@pytest.fixture(scope="module")
def six():
    u, fu, a, T, f, mu, omega = six_state_system()
    result = C.hopf_continuation(u, fu, a, ALPHA_RANGE, ORBIT_RANGE)
    return result, T, f, sp.lambdify(a, mu), sp.lambdify(a, omega)


@pytest.mark.build
def test_six_state_hopf_and_closed_forms(six):
    """Its setup (the `six` fixture) is an AUTO continuation of six coupled states from the Hopf
    point to 36 deg in the aircraft's steps (orbit_dsmax = 0.05, config.yaml): the size of the aircraft's
    problem, with closed forms."""
    r, T, _, mu, omega = six
    assert len(r.hopf) == 1
    assert r.hopf[0].alpha0 == pytest.approx(C0, abs=1e-6)
    a = np.radians(r.alpha0_deg)
    assert r.stable.all() and r.alpha0_deg.max() >= ORBIT_RANGE[1]
    np.testing.assert_allclose(r.period, 2 * np.pi / omega(a), rtol=1e-8)
    means = np.array([r.mean[s] for s in r.states])
    np.testing.assert_allclose(means, np.outer(T[:, 2], mu(a) / 2), rtol=0, atol=1e-8)


@pytest.mark.build
def test_six_state_amplitudes_match_simulation(six):
    r, T, f, mu, omega = six
    for target in (31.0, 35.0):
        k = np.abs(r.alpha0_deg - target).argmin()
        a = math.radians(r.alpha0_deg[k])
        u0 = T @ np.array([math.sqrt(mu(a)), 0, 0, 0, 0, 0])
        period = 2 * np.pi / omega(a)
        sol = solve_ivp(
            lambda t, u, a=a: f(u, a), (0, 100), u0, method="DOP853", rtol=1e-9, atol=1e-12, dense_output=True
        )
        t = np.linspace(100 - 3 * period, 100, 6000)
        sim = sol.sol(t)
        for j, s in enumerate(r.states):
            assert r.amplitude[s][k] == pytest.approx(np.ptp(sim[j]) / 2, rel=1e-2)
            assert r.mean[s][k] == pytest.approx(sim[j].mean(), abs=1e-3 * np.ptp(sim[j]))


# -- interface: CSV, files, errors, determinism ---------------------------------------


def test_extrema_of_one_spline_for_all_states_are_those_of_one_spline_each():
    """The orbit measures take one periodic spline through every state; per state it is bit for bit the spline
    of that state alone (here a three-state orbit with harmonics, unevenly sampled, in single precision)."""
    from scipy.interpolate import CubicSpline

    t = np.sort(np.random.default_rng(1).uniform(0, 7.3, 60))
    t = np.concatenate([[0.0], t, [7.3]])
    w = 2 * np.pi * t / 7.3
    x = np.column_stack([np.sin(w) + 0.3 * np.cos(3 * w), 0.1 + np.cos(w) ** 3, np.sin(2 * w) * np.cos(w)])
    profile = np.column_stack([t, x]).astype(np.float32).astype(float)  # as AUTO stores it
    lo, hi = C._spline_extrema(profile)
    tn = profile[:, 0] / profile[-1, 0]
    for j in range(3):
        xj = profile[:, j + 1].copy()
        xj[-1] = xj[0]
        s = CubicSpline(tn, xj, bc_type="periodic")
        v = s(np.concatenate([tn, s.derivative().roots(extrapolate=False)]))
        assert (lo[j], hi[j]) == (v.min(), v.max())


@pytest.mark.build
def test_csv_columns_and_precision(supercritical, tmp_path):
    r = supercritical
    path = tmp_path / "orbits.csv"
    write_table(path, r.columns(amplitudes=["x", "y"], means=["x"]), exact=True)
    with path.open() as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["alpha0_deg", "period", "x_amp", "y_amp", "x_mean", "stable"]
    assert len(rows) == len(r.alpha0_deg) + 1
    back = np.array([[float(v) for v in row] for row in rows[1:]])
    assert np.array_equal(back[:, 0], r.alpha0_deg)
    assert np.array_equal(back[:, 2], r.amplitude["x"])
    assert np.array_equal(back[:, 5].astype(bool), r.stable)


@pytest.mark.build
def test_files_go_to_workdir_and_runs_are_deterministic(tmp_path, monkeypatch, supercritical):
    cwd = tmp_path / "caller"
    work = tmp_path / "work"
    cwd.mkdir()
    monkeypatch.chdir(cwd)
    r = C.hopf_continuation(*hopf_normal_form(-1), ALPHA_RANGE, ORBIT_RANGE, workdir=work)
    assert os.listdir(cwd) == []
    assert "wingrock.ode" in os.listdir(work) and len(os.listdir(work)) > 1
    assert np.array_equal(r.alpha0_deg, supercritical.alpha0_deg)
    assert np.array_equal(r.amplitude["x"], supercritical.amplitude["x"])


@pytest.mark.build
def test_no_hopf_in_range_raises():
    with pytest.raises(C.NoHopfError, match="no Hopf"):
        C.hopf_continuation(*hopf_normal_form(-1), (20.0, 25.0))


@pytest.mark.build
def test_timeout_raises():
    with pytest.raises(C.AutoTimeoutError, match="did not finish"):
        C.hopf_continuation(*hopf_normal_form(-1), ALPHA_RANGE, timeout=1e-4)


# -- two-parameter continuation of the Hopf point (hopf_curve) -------------------------


def hopf_normal_form_2(sign=-1):
    """x' = mu x - w y + sign x r^2, y' = w x + mu y + sign y r^2 with mu = alpha0 - C0 - P/2, w = 1 + P:
    Hopf curve alpha0* = C0 + P/2, period 2 pi / (1 + P)."""
    x, y, a, k = sp.symbols("x y alpha0 k")
    mu, w = a - C0 - k / 2, 1 + k
    r2 = x**2 + y**2
    return [x, y], [mu * x - w * y + sign * x * r2, w * x + mu * y + sign * y * r2], a, k


def test_ode_text_extra_parameters(tmp_path):
    """Extra parameters become p1, p2, ... with their values; one parameter writes the same file as before."""
    import xpplab

    x, y, a, k = sp.symbols("x y alpha0 k")
    text = C.xpp_ode_text([x, y], [a * x - k * y, k**2 * x], a, parameter_value=0.5, extra_parameters={k: 0.25})
    assert "par p0=0.5\npar p1=0.25\n" in text and "# parameter: p1=k" in text
    assert C.xpp_ode_text([x], [a * x], a) == C.xpp_ode_text([x], [a * x], a, extra_parameters={})
    path = tmp_path / "two.ode"
    path.write_text(text)
    with xpplab.Model(path) as m:
        assert list(m.rhs([1.0, 2.0])) == [0.5 - 0.5, 0.0625]
        m.set(p0=2.0, p1=-3.0)
        assert list(m.rhs([1.0, 2.0])) == [2.0 + 6.0, 9.0]
    with pytest.raises(ValueError, match="distinct"):
        C.xpp_ode_text([x], [a * x], a, extra_parameters={x: 1.0})


@pytest.mark.build
def test_hopf_curve_normal_form_closed_form():
    states, rhs, a, k = hopf_normal_form_2()
    c = C.hopf_curve(states, rhs, a, k, ALPHA_RANGE, 0.1, (-0.2, 0.3))
    assert c.parameter == "k" and c.second_value == 0.1
    assert c.hopf.alpha0 == pytest.approx(C0 + 0.05, abs=1e-7)
    assert np.all(np.diff(c.second) > 0) and len(c.second) > 10
    assert c.second[0] < -0.2 + 0.05 and c.second[-1] > 0.3 - 0.05  # both ways, up to dsmax from the ends
    assert -0.2 <= c.second.min() and c.second.max() <= 0.3
    np.testing.assert_allclose(c.alpha0, C0 + c.second / 2, atol=1e-8)
    np.testing.assert_allclose(c.alpha0_deg, np.degrees(c.alpha0))
    np.testing.assert_allclose(c.period, 2 * np.pi / (1 + c.second), rtol=1e-8)
    np.testing.assert_allclose(c.frequency, 1 + c.second, rtol=1e-8)
    np.testing.assert_allclose(c.state, 0.0, atol=1e-12)


@pytest.mark.build
def test_hopf_curve_errors():
    states, rhs, a, k = hopf_normal_form_2()
    with pytest.raises(ValueError, match="outside second_range"):
        C.hopf_curve(states, rhs, a, k, ALPHA_RANGE, 0.5, (-0.2, 0.3))
    with pytest.raises(C.NoHopfError, match="no Hopf"):
        C.hopf_curve(states, rhs, a, k, (20.0, 25.0), 0.1, (-0.2, 0.3))
    with pytest.warns(RuntimeWarning, match="stops at k = "):
        C.hopf_curve(states, rhs, a, k, ALPHA_RANGE, 0.1, (-0.2, 0.3), nmax=3)
    with pytest.raises(C.AutoTimeoutError, match="did not finish"):
        C.hopf_curve(states, rhs, a, k, ALPHA_RANGE, 0.1, (-0.2, 0.3), timeout=1e-4)


# -- the paper's aircraft: onset curve alpha0*(C_l:p[L4]) against the linearisation ----------

ROLL_DAMPING = "C_l:p[L4]"  # the -0.22 p term of C_l (reading R1)
LATERAL = LATERAL_Y_INDEX  # beta, phi, p, r in eom.Y


@pytest.fixture(scope="module")
def fighter():
    ac = aircraft.parse(os.path.join(os.path.dirname(__file__), "..", "data", "generic_fighter.txt"))  # R1
    P = sp.Symbol("P")
    f = eom.full_model(ac, {ROLL_DAMPING: P})
    curve = C.hopf_curve(
        eom.Y, eom.as_floats(f), eom.a0, P, (20.0, 40.0), -0.22, (-0.30, -0.14), names=[str(s) for s in eom.Y]
    )
    J = sp.lambdify([eom.a0, P], f.jacobian(eom.Y).xreplace({s: 0 for s in eom.Y}), "numpy", docstring_limit=0)
    return ac, f, P, curve, J


def dutch_roll_real_root(J, P, guess_deg, half_width=0.5):
    """alpha0 (deg) where Re(Dutch roll) of the linearisation at y = 0 is zero, near guess_deg; and the
    Dutch-roll frequency there."""

    def lam(a_deg):
        Jn = np.asarray(J(math.radians(a_deg), P), float)
        return dutch_roll(np.linalg.eigvals(Jn[np.ix_(LATERAL, LATERAL)]))

    root = brentq(lambda a: lam(a).real, guess_deg - half_width, guess_deg + half_width, xtol=1e-12)
    return root, lam(root).imag


@pytest.mark.build
def test_full_model_symbols_substitute_back(fighter):
    """With the number put back, the model with a symbol is the model of the data file, exactly."""
    ac, f, P, _, _ = fighter
    assert f.free_symbols - set(eom.Y) == {eom.a0, P}
    assert f.xreplace({P: sp.Rational("-0.22")}) == eom.full_model(ac)
    with pytest.raises(KeyError, match="C_l:nope"):
        eom.full_model(ac, {"C_l:nope": P})


@pytest.mark.build
def test_fighter_hopf_curve_against_linearisation(fighter):
    """At every AUTO point (P, alpha0*), Re(Dutch roll) of the linearisation vanishes at alpha0* (brentq
    root within 1e-6 deg; 2e-8 deg when written) and Im(Dutch roll) = 2 pi / period."""
    _, _, _, c, J = fighter
    assert len(c.second) > 20 and np.all(np.diff(c.second) > 0)
    assert c.second[0] < -0.29 and c.second[-1] > -0.15
    roots, omegas = np.array([dutch_roll_real_root(J, s, a) for s, a in zip(c.second, c.alpha0_deg)]).T
    assert np.abs(roots - c.alpha0_deg).max() < 1e-6
    np.testing.assert_allclose(omegas, c.frequency, rtol=1e-6)
    # more roll damping (P more negative) delays the onset
    assert np.all(np.diff(c.alpha0_deg) < 0)


@pytest.mark.build
def test_fighter_hopf_curve_through_nominal_hopf_point(fighter):
    """The curve passes through the one-parameter Hopf point at the nominal P = -0.22: AUTO's start point is
    the onset of the data file's model, and the two-parameter points on both sides interpolate to it."""
    ac, _, _, c, _ = fighter
    assert c.second_value == -0.22 and c.hopf.stable_before
    k = np.flatnonzero(c.second == -0.22)
    # AUTO restarts from its stored copy of the Hopf point (about 10 digits)
    assert len(k) == 1 and c.alpha0_deg[k[0]] == pytest.approx(c.hopf.alpha0_deg, abs=1e-7)
    J0 = sp.lambdify(
        eom.a0, eom.full_model(ac).jacobian(eom.Y).xreplace({s: 0 for s in eom.Y}), "numpy", docstring_limit=0
    )  # the model without symbols
    onset = dutch_roll_real_root(lambda a, _: J0(a), None, c.hopf.alpha0_deg)[0]
    assert c.hopf.alpha0_deg == pytest.approx(onset, abs=1e-6)
    others = np.arange(len(c.second)) != k[0]
    spline = CubicSpline(c.second[others], c.alpha0_deg[others])
    assert float(spline(-0.22)) == pytest.approx(c.hopf.alpha0_deg, abs=1e-6)
