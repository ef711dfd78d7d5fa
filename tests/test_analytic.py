"""The analytic solution of Sec. III.C against direct integration of its own amplitude equations."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from wingrock.paper import analytic

PAR = dict(
    omega1=10.0,
    Omega=4.5,
    kappa1=-200.0,
    mu=0.4,
    p1=-2.0,
    p2=-3.7,
    p3=-0.013,
    p4=0.34,
    p5=0.1,
    nu=-1.78,
    q3=0.05,
    q4=0.0,
    q5=0.02,
    m0=-0.2,
    m1=0.018,
    m2=-0.0016,
    omega2=0.43,
    u1=0.0035,
    vartheta=-0.85,
    c2=-0.17,
)


def test_eq56_solves_the_amplitude_equation():
    t = np.linspace(0, 60, 60001)
    A1_0, A2_0 = 0.06, 0.03
    A1 = analytic.amplitude_A1(t, A1_0, PAR, A2_0)
    rhs = lambda s, a: (PAR["mu"] / 2 + PAR["p2"] * (A2_0 * math.exp(PAR["nu"] * s / 2)) ** 2) * a + PAR["p1"] * a**3  # noqa: E731 - Eq. 54 with Eq. 53
    ref = solve_ivp(rhs, (0, 60), [A1_0], t_eval=t, rtol=1e-12, atol=1e-14).y[0]
    np.testing.assert_allclose(A1, ref, rtol=1e-6)
    # Eq. 60; the trapezoidal quadrature inside Eq. 56 is good to O((mu dt)^2) ~ 1e-7
    assert A1[-1] == pytest.approx(math.sqrt(-PAR["mu"] / (2 * PAR["p1"])), rel=1e-7)


def test_eq56_blows_up_for_a_subcritical_cycle():
    t = np.linspace(0, 30, 3001)
    A1 = analytic.amplitude_A1(t, 0.2, {**PAR, "p1": +2.0}, 0.0)
    assert np.isnan(A1[-1]) and np.isfinite(A1[0])


@pytest.mark.parametrize("u1", [0.05, -0.05])
def test_cn_solution_solves_the_slow_mode_equation(u1):
    """Eq. 32 with vartheta = c2 = 0 is the exact solution of C'' + omega2^2 C + u1 C^3 = 0 (Eq. 27)."""
    par = {**PAR, "u1": u1, "vartheta": 0.0, "c2": 0.0}
    t = np.linspace(0, 60, 6001)
    C0, Cd0 = 0.5, 0.1
    C, C_small, A3 = analytic.third_mode(t, C0, Cd0, par)
    w2 = par["omega2"]
    ref = solve_ivp(
        lambda s, y: [y[1], -(w2**2) * y[0] - u1 * y[0] ** 3], (0, 60), [C0, Cd0], t_eval=t, rtol=1e-12, atol=1e-14
    ).y[0]
    np.testing.assert_allclose(C, ref, atol=1e-6)
    # the small-modulus form Eq. 36 drifts in phase at O(k^2) but keeps the amplitude
    assert np.max(np.abs(C_small)) == pytest.approx(np.max(np.abs(ref)), rel=1e-3)


def test_unbounded_slow_mode_is_refused():
    with pytest.raises(ValueError, match="no bounded oscillation"):
        analytic.third_mode(np.linspace(0, 1, 11), 3.0, 0.0, {**PAR, "u1": -0.05})


def test_response_reproduces_the_initial_attitude():
    x0 = (0.058, 0.1, 0.03, 0.0084, 0.0, 0.0)
    r = analytic.response(PAR, x0, np.linspace(0, 10, 1001))
    assert (r.beta[0], r.phi[0], r.theta[0]) == pytest.approx(x0[:3], abs=1e-12)


def test_steady_state_needs_mu_positive_and_p1_negative():
    assert analytic.steady_state(PAR).limit_cycle
    assert not analytic.steady_state({**PAR, "mu": -0.1}).limit_cycle
    assert not analytic.steady_state({**PAR, "p1": 2.0}).limit_cycle
    s = analytic.steady_state(PAR)
    assert s.lateral_freq == pytest.approx(PAR["omega1"] + PAR["p3"] + PAR["p4"] * s.beta_amp**2)


@pytest.mark.parametrize("vartheta, c2", [(-0.85, -0.17), (0.05, -0.17), (-0.05, 0.17)])
def test_eq52_solves_eq51_without_overflow(vartheta, c2):
    t = np.linspace(0, 2000, 20001)
    par = {"vartheta": vartheta, "c2": c2}
    with np.errstate(over="raise", invalid="raise", divide="raise"):
        A3 = analytic.amplitude_A3(t, 0.1, par)
    short = t <= 50
    ref = solve_ivp(
        lambda s, a: vartheta / 2 * a + c2 / 8 * a**3, (0, 50), [0.1], t_eval=t[short], rtol=1e-12, atol=1e-15
    ).y[0]
    np.testing.assert_allclose(A3[short], ref, rtol=1e-9, atol=1e-15)
    if vartheta > 0 > c2:  # supercritical slow mode: the stable equilibrium of Fig. 2
        assert A3[-1] == pytest.approx(math.sqrt(-4 * vartheta / c2), rel=1e-12)


def test_the_cycle_amplitude_is_eq_49_where_it_is_real():
    assert analytic.cycle_amplitude(0.02, -0.01) == 1.0  # sqrt(0.02 / 0.02)
    assert analytic.cycle_amplitude(-0.08, 0.01) == 2.0  # the unstable cycle below a subcritical onset
    assert analytic.cycle_amplitude(0.0, -1.0) == 0.0
    assert math.isnan(analytic.cycle_amplitude(0.02, 0.01)) and math.isnan(analytic.cycle_amplitude(0.02, 0.0))
    out = analytic.cycle_amplitude(np.array([0.18, -0.02, 0.5]), np.array([-0.01, -0.01, 0.0]))
    np.testing.assert_array_equal(out[:1], [3.0])
    assert np.isnan(out[1:]).all()
