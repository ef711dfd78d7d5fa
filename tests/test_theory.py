"""Tests of wingrock.theory.higher_order and wingrock.paper.error_budget on the aircraft data (readings R1, R2)."""

import math

import numpy as np
import pytest

from wingrock.inputs import aircraft
from wingrock.model import eom
from wingrock.paper import bifurcation, error_budget
from wingrock.theory import higher_order

DATA = "data/generic_fighter.txt"


@pytest.fixture(scope="module", params=["R1", "R2"])
def reading(request, appendix):
    """(aircraft, Eq. 8, its Predictor, the eigenvalue onset in the validity range) of the reading
    (shared: conftest.appendix)."""
    m = appendix(request.param)
    return m.ac, m.cubic, m.predictor, m.hopf


def test_exact_third_order_is_the_first_lyapunov_coefficient_and_mu_the_eigenvalue(reading):
    ac, cubic, P, hopf = reading
    model = higher_order.AircraftNormalForm(ac, order=3)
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
    gap = {
        s: budget["paper"] / error_budget.p1_of(error_budget.scale_linear_terms(ing, s)) - 1 for s in (1 / 16, 1 / 64)
    }
    assert abs(gap[1 / 16]) < 2e-3
    assert gap[1 / 64] / gap[1 / 16] == pytest.approx(1 / 4, abs=0.03)
    assert error_budget.p1_of(error_budget.scale_linear_terms(ing, 1.0)) == pytest.approx(budget["exact"], rel=1e-9)


def test_derivative_tensors_read_off_the_terms_are_sympys_derivatives_bit_for_bit(reading):
    ac, cubic, P, hopf = reading
    for a in (np.radians(hopf), 0.55):
        fast = cubic.tensors(a)
        slow = bifurcation.derivative_tensors(list(cubic.first_order().subs(eom.a0, a)), eom.X)
        assert all(x.shape == y.shape and (x == y).all() for x, y in zip(fast, slow))


def test_series_converges_to_the_continued_branch_at_31_deg():
    """Slow: the ninth-order Taylor expansion and reduction of the full model."""
    ac = aircraft.parse(DATA, "R1")
    beta_31 = 0.2879  # continued branch and long simulation of the full model
    errors = {
        order: higher_order.AircraftNormalForm(ac, order).steady(31.0)["beta_amp"] / beta_31 - 1 for order in (3, 5, 9)
    }
    assert abs(errors[9]) < 5e-3 < abs(errors[3]) < abs(errors[5])


def test_summary_keys_and_graceful_without_hopf_point(reading):
    """The default path of theory_summary: it derives its predictor, the Taylor expansion to the highest order,
    the normal forms of each order and the error budget itself, and reduces the model at three branch points.
    The order ranges are checked against a reference the fifth order misses by known amounts (0, 2 and 4 % at
    the three points), and the fifth order's amplitude next to the Hopf point against the Hopf normal form's
    sqrt(-mu/(2 p1)) with mu = 2 Re(lambda_DR) and p1 the first Lyapunov coefficient of the full model."""
    ac, cubic, P, hopf = reading
    a = np.array([hopf + 0.01, hopf + 0.3, hopf + 0.8])
    fifth = higher_order.AircraftNormalForm(ac, 5)
    amp = fifth.beta_amplitude(a)
    ref = amp * np.array([1.0, 1 / 1.02, 1 / 1.04])  # |amp / ref - 1| = 0, 0.02, 0.04
    out = higher_order.theory_summary(ac, cubic, a, ref, hopf)
    # 0.01 deg past the Hopf point A is about 0.025 rad: the terms beyond the cubic change it by O(A^2) relative
    mu = 2 * P.linear.dutch_roll(a[0]).real
    assert amp[0] == pytest.approx(math.sqrt(-mu / (2 * out["p1_hopf"]["lyapunov"])), rel=5e-3)
    assert set(out) == {
        "p1_hopf",
        "error_budget",
        "paper",
        *higher_order.ORDERS,
        *higher_order.RESUMMATION,
        "best_order",
        "convergence",
        "fold",
    }
    assert set(out["p1_hopf"]) == {"paper_mts", "exact", "lyapunov"}
    assert set(out["error_budget"]) == set(error_budget.PIECES)
    assert [out["fifth_order"][k] for k in ("within_1pct_deg", "within_3pct_deg", "within_5pct_deg")] == [
        [a[0], a[0]],
        [a[0], a[1]],
        [a[0], a[2]],
    ]
    assert set(out["fifth_order"]) == set(higher_order.TOLERANCES)
    assert out["best_order"] == higher_order.BEST and out["fold"] is None  # supercritical: no fold of cycles
    assert set(out["convergence"]) == {
        "order",
        "method",
        "limit_deg",
        "max_amplitude_over_radius",
        "radius_min",
        "radius_max",
    }
    assert out["convergence"]["order"] == max(higher_order.ORDERS.values()) and out["convergence"]["limit_deg"] is None
    # without a Hopf point: only the p1 and error-budget entries depend on it (the order ranges were checked
    # above), so the amplitudes at the branch points are not computed again
    none = higher_order.theory_summary(ac, cubic, a, ref, None, amplitudes={}, predictor=P)
    assert none["p1_hopf"] == {"paper_mts": None, "exact": None, "lyapunov": None} and none["error_budget"] is None
    below = fifth.steady(hopf - 2.0)
    assert below == {"limit_cycle": False, "beta_amp": None, "phi_amp": None, "theta_mean": None, "lateral_freq": None}


def _symmetric_field(R: float, terms: int, sigma: float = 0.1, omega: float = 2.0):
    """x' = sigma x - omega y - x r^2 sum_k (r^2/R^2)^k, y' likewise (r^2 = x^2 + y^2, k < terms): already in
    normal form, with dA/dt = sigma A - A^3 sum_k (A^2/R^2)^k for the amplitude A of x, whose series in u = A^2
    has the radius R^2."""
    import sympy as sp

    from wingrock.reduction.normal_form import PolynomialField

    x, y = sp.symbols("x y")
    r2 = x**2 + y**2
    series = sum((r2 / R**2) ** k for k in range(terms))
    return PolynomialField.from_sympy(
        [sigma * x - omega * y - x * r2 * series, omega * x + sigma * y - y * r2 * series], [x, y]
    )


def test_convergence_radius_is_the_closed_forms():
    from wingrock.reduction import normal_form

    R = 0.45
    nf = normal_form.hopf_normal_form(_symmetric_field(R, 7), order=15, index=0)
    assert nf.radial == pytest.approx([-(R ** (-2 * k)) for k in range(7)], rel=1e-9)
    assert higher_order.convergence_radius(nf.radial) == pytest.approx(R, rel=1e-9)
    # a geometric series with a prefactor: the fitted slope gives the radius, not the first root of a single term
    assert higher_order.convergence_radius(5.0 * 0.2 ** -np.arange(1, 8)) == pytest.approx(math.sqrt(0.2), rel=1e-9)
    assert higher_order.convergence_radius([-2.0, 0.3]) is None  # too few coefficients
    assert higher_order.convergence_radius([-2.0, 1.0, 0.5, 0.25]) is None  # decaying: no finite radius seen


def test_cycles_and_fold_of_a_bautin_normal_form():
    """dA/dt = A (mu/2 + p1 A^2 + p5 A^4) with p1 > 0 > p5: the unstable cycle u = A^2 below the onset meets the
    stable one at the fold mu/2 = p1^2 / (4 p5)."""
    from wingrock.reduction.normal_form import NormalForm

    def nf(mu, p1=1.0, p5=-2.0):
        return NormalForm(5, complex(mu / 2, 3.0), (complex(p1), complex(p5)), 1.0, 0, np.zeros((2, 21), complex))

    found = higher_order.cycles(nf(-0.2))
    u = np.roots([-2.0, 1.0, -0.1])[::-1]  # -2 u^2 + u - 0.1 = 0, ascending
    assert [c[1] for c in found] == [False, True]
    assert [c[0] ** 2 for c in found] == pytest.approx(sorted(u), rel=1e-9)
    assert higher_order.cycles(nf(-0.3)) == []  # below the fold: mu/2 < -p1^2 / (8) = -0.125
    assert higher_order.cycles(nf(0.1, p1=-1.0, p5=0.0))[0][1] and higher_order.cycles(nf(-0.1, p1=-1.0)) == []

    class Model:  # an AircraftNormalForm stand-in whose mu/2 = (alpha0 - 30) / 10
        order = 5

        def normal_form(self, a):
            return nf((a - 30.0) / 5.0)

    assert higher_order.fold(Model(), 30.0, 20.0) == pytest.approx(30.0 - 10 * 0.125, abs=1e-6)


def test_branch_legs_count_the_turns():
    assert higher_order.branch_legs([29.2, 28.0, 26.0, 25.4, 26.0, 28.0, 29.3, 28.0]).tolist() == [
        0,
        0,
        0,
        0,
        1,
        1,
        1,
        2,
    ]
    assert higher_order.branch_legs([29.2, 30.0, 31.0]).tolist() == [0, 0, 0]


def test_the_root_test_starts_past_the_low_order_physics():
    """A series whose first two coefficients carry no growth (p1 = -2 and a nearly vanishing p5, as on the
    paper's aircraft) and grow geometrically from u^3 on, p_k = 5 / 0.3^k: the radius in u is 0.3 exactly when
    the fit starts at CONVERGENCE_FIRST_TERM = 3, and is not when the first terms enter it."""
    radial = [-2.0, 1e-3, *(5.0 * 0.3**-k for k in range(3, 9))]
    assert higher_order.CONVERGENCE_FIRST_TERM == 3
    assert higher_order.convergence_radius(radial) == pytest.approx(math.sqrt(0.3), rel=1e-9)
    assert higher_order.convergence_radius(radial, first=1) != pytest.approx(math.sqrt(0.3), rel=1e-2)


def test_the_pade_resummation_of_an_exactly_rational_amplitude_equation_has_its_cycles():
    """F(u) = N(u) / D(u) with N of degree 4 and D of degree 3 (positive on u > 0): the Pade approximant
    [4/3] of the fifteenth order's eight coefficients (orders.pade_degrees(15)) is F itself, so its cycles are
    the roots of N below the onset, u1 = 0.04 (unstable) and u2 = 0.09 (stable), where the truncated series
    misses the stable one."""
    from wingrock.reduction import normal_form
    from wingrock.reduction.orders import pade_degrees

    assert pade_degrees(15) == (4, 3) and pade_degrees(5) == (1, 1) and pade_degrees(3) == (1, 0)
    mu, u1, u2 = -0.02, 0.04, 0.09
    N = np.polynomial.Polynomial.fromroots([u1, u2, -1.0, -2.0])
    N = N * (mu / 2 / N(0))
    D = np.polynomial.Polynomial.fromroots([-0.5, -1.5, -3.0])
    D = D / D(0)
    # Taylor coefficients of N / D to u^7: D c = N term by term
    n, d = np.pad(N.coef, (0, 8)), np.pad(D.coef, (0, 8))
    c = np.zeros(8)
    for k in range(8):
        c[k] = n[k] - sum(d[j] * c[k - j] for j in range(1, k + 1))
    assert c[1] > 0  # p1 > 0: a subcritical onset
    nf = normal_form.NormalForm(15, complex(mu / 2, 3.0), tuple(complex(x) for x in c[1:]), 1.0, 0, np.zeros((2, 1)))
    (A1, s1), (A2, s2) = higher_order.pade_cycles(nf)
    # exact to rounding ([3/4] instead of [4/3] would be 2e-9 off)
    assert (A1, A2) == pytest.approx((math.sqrt(u1), math.sqrt(u2)), rel=1e-12) and not s1 and s2
    truncated = higher_order.cycles(nf)  # the series to u^7 misses the stable cycle by some 1e-5
    assert len(truncated) == 2 and abs(truncated[1][0] / math.sqrt(u2) - 1) > 1e-6
