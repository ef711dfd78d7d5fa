"""Tests of wingrock.theory and wingrock.error_budget on the aircraft data (readings R1, R2)."""

import numpy as np
import pytest

from wingrock import aircraft, bifurcation, eom, error_budget, theory

DATA = "data/generic_fighter.txt"


@pytest.fixture(scope="module", params=["R1", "R2"])
def reading(request, appendix):
    """(aircraft, Eq. 8, its Predictor, the eigenvalue onset in the validity range) of the reading
    (shared: conftest.appendix)."""
    m = appendix(request.param)
    return m.ac, m.cubic, m.predictor, m.hopf


def test_exact_third_order_is_the_first_lyapunov_coefficient_and_mu_the_eigenvalue(reading):
    ac, cubic, P, hopf = reading
    model = theory.AircraftNormalForm(ac, order=3)
    assert model.normal_form(hopf).p1 == pytest.approx(P.p1_lyapunov(hopf), rel=1e-6)
    for a in (27.0, 31.0, 34.0):
        assert model.normal_form(a).mu == pytest.approx(2 * P.linear.dutch_roll(a).real, abs=1e-9)


def test_error_budget_end_points_pieces_and_vanishing_eps_terms(reading):
    ac, cubic, P, hopf = reading
    ing = error_budget.ingredients(cubic, hopf)
    budget = error_budget.error_budget(ing)
    # the projection formula with the paper's ingredients is the MTS engine's p1 (independent code),
    # with the exact ones the first Lyapunov coefficient of the full model
    assert budget["paper"] == pytest.approx(P.parameters(hopf)["p1"], rel=1e-9)
    assert budget["exact"] == pytest.approx(P.p1_lyapunov(hopf), rel=1e-6)
    assert sum(budget["pieces_percent"].values()) == pytest.approx(budget["total_percent"], abs=1e-9)
    # scaling the O(eps) linear terms of Eq. 10 by s (at the Hopf point) closes the gap like O(s)
    gap = {s: budget["paper"] / error_budget.p1_of(error_budget.scale_linear_terms(ing, s)) - 1
           for s in (1 / 16, 1 / 64)}
    assert abs(gap[1 / 16]) < 2e-3
    assert gap[1 / 64] / gap[1 / 16] == pytest.approx(1 / 4, abs=0.03)
    assert error_budget.p1_of(error_budget.scale_linear_terms(ing, 1.0)) == pytest.approx(budget["exact"], rel=1e-9)


def test_derivative_tensors_read_off_the_terms_are_sympys_derivatives_bit_for_bit(reading):
    ac, cubic, P, hopf = reading
    for a in (np.radians(hopf), 0.55):
        fast = error_budget.derivative_tensors(cubic, a)
        slow = bifurcation.derivative_tensors(list(cubic.first_order().subs(eom.a0, a)), eom.X)
        assert all(x.shape == y.shape and (x == y).all() for x, y in zip(fast, slow))


def test_series_converges_to_the_continued_branch_at_31_deg():
    """About 8 s: the ninth-order Taylor expansion and reduction of the full model."""
    ac = aircraft.parse(DATA, "R1")
    beta_31 = 0.2879    # continued branch and long simulation of the full model (issue 11)
    errors = {order: theory.AircraftNormalForm(ac, order).steady(31.0)["beta_amp"] / beta_31 - 1
              for order in (3, 5, 9)}
    assert abs(errors[9]) < 5e-3 < abs(errors[3]) < abs(errors[5])


def test_summary_keys_and_graceful_without_hopf_point(reading):
    """About 4 s a reading: the summary derives its predictor, the normal forms of each order and the error
    budget itself (the default path of theory_summary), and reduces the model at three branch points."""
    ac, cubic, P, hopf = reading
    a = np.array([hopf + 0.01, hopf + 0.3, hopf + 0.8])
    fifth = theory.AircraftNormalForm(ac, 5)
    ref = fifth.beta_amplitude(a)   # the fifth order is then exact
    out = theory.theory_summary(ac, cubic, a, ref, hopf)
    assert set(out) == {"p1_hopf", "error_budget", "paper", "third_order", "fifth_order"}
    assert set(out["p1_hopf"]) == {"paper_mts", "exact", "lyapunov"}
    assert set(out["error_budget"]) == set(error_budget.PIECES)
    assert out["fifth_order"]["within_1pct_deg"] == [a[0], a[-1]]
    # without a Hopf point: only the p1 and error-budget entries depend on it (the order ranges were checked
    # above), so the amplitudes at the branch points are not computed again
    none = theory.theory_summary(ac, cubic, a, ref, None, amplitudes={}, predictor=P)
    assert none["p1_hopf"] == {"paper_mts": None, "exact": None, "lyapunov": None} and none["error_budget"] is None
    below = fifth.steady(hopf - 2.0)
    assert below == {"limit_cycle": False, "beta_amp": None, "phi_amp": None, "theta_mean": None,
                     "lateral_freq": None}
