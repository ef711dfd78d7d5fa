"""MTS predictions for the appendix aircraft against independent numerical methods."""

import math
import pytest
import sympy as sp

from wingrock import eom, mts


@pytest.fixture(scope="module", params=["R1", "R2"])
def predictor(request, appendix):
    """predict.Predictor(ac, eom.derive_cubic(ac)) of the reading (shared: conftest.appendix)."""
    return appendix(request.param).predictor


def test_mu_is_twice_the_dutch_roll_real_part(predictor):
    """mu = eta1 - kappa1 eta2/omega1^2 is the O(eps) approximation of 2 Re(lambda_DR)."""
    for a in (25.0, 29.1, 29.4, 31.0, 35.0):
        mu, two_re = predictor.parameters(a)["mu"], 2 * predictor.linear.dutch_roll(a).real
        # the neglected O(eps^2) terms are of the size of (damping/omega1)^2 times the damping
        assert abs(mu - two_re) < 0.01 + 0.05 * abs(two_re), (a, mu, two_re)
    assert abs(predictor.onset_mu() - predictor.linear.onset(20, 40)) < 0.02


def test_p1_agrees_with_the_first_lyapunov_coefficient(predictor):
    hopf = predictor.linear.onset(20, 40)
    p1, p1_l = predictor.parameters(hopf)["p1"], predictor.p1_lyapunov(hopf)
    assert p1 < 0 and p1_l < 0  # supercritical: a stable limit cycle is born
    assert abs(p1 - p1_l) < 0.06 * abs(p1_l), (p1, p1_l)


def test_symbolic_formulas_equal_the_engine_on_the_numeric_model(predictor):
    """Two paths: formulas in paper names evaluated numerically, and the engine run on numbers."""
    a = 31.0
    rhs = [e.subs(eom.a0, math.radians(a)) for e in predictor.cubic.rhs()]
    amp = mts.multiple_time_scales(rhs, eom.X)
    par = predictor.parameters(a)
    for name in ("mu", "p1", "p2", "p3", "p4", "p5", "q1", "q2", "q3", "q5", "m0", "m1", "m2",
                 "omega2", "u1", "vartheta", "c2"):
        value = float(sp.N(amp.explicit(getattr(amp, name))))
        assert value == pytest.approx(par[name], rel=1e-9, abs=1e-12), name


def test_steady_state_is_eq49(predictor):
    par = predictor.parameters(31.0)
    s = predictor.steady(31.0)
    assert s.limit_cycle
    assert s.beta_amp == pytest.approx(math.sqrt(-par["mu"] / (2 * par["p1"])), rel=1e-14)
    assert s.phi_amp == pytest.approx(abs(par["kappa1"]) / par["omega1"] ** 2 * s.beta_amp, rel=1e-14)
    assert not predictor.steady(29.1).limit_cycle  # mu < 0 below the onset
