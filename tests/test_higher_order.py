"""Unit tests of wingrock.theory.higher_order on constructed normal forms (no aircraft, no sympy derivation).

A :class:`wingrock.reduction.normal_form.NormalForm` is built directly from its coefficients, so the amplitude
equation, the frequency and the harmonics are known exactly; stand-ins for an aircraft's normal forms give
each alpha0 a chosen amplitude equation. The expected values are closed forms worked out by hand: the
solution of the cubic amplitude equation, the phase of a constant-plus-A^2 frequency, the crossing of a
chosen height of F, the geometric series of the root test.
"""

import math

import numpy as np
import pytest

from wingrock.model import eom
from wingrock.reduction.normal_form import NormalForm, _basis
from wingrock.theory import higher_order

BETA, PHI, THETA = (eom.Y.index(s) for s in (eom.beta, eom.phi, eom.theta))


def _nf(order, mu, omega, radial, angular=None, W=None, scale=1.0, index=0):
    """A NormalForm with dA/dt = mu/2 A + sum radial[k-1] A^(2k+1), dpsi/dt = omega + sum angular[k-1] A^(2k)."""
    angular = np.zeros(len(radial)) if angular is None else angular
    c = tuple(complex(r, w) * scale ** (2 * k) for k, (r, w) in enumerate(zip(radial, angular), 1))
    W = np.zeros((2, _basis(order).size), complex) if W is None else W
    return NormalForm(order, complex(mu / 2, omega), c, scale, index, W)


def _column(order, j, k):
    return _basis(order).mons.index((j, k))


class _Forms:
    """An AircraftNormalForm stand-in: ``make(alpha0)`` gives the normal form at alpha0 (None: a refusal)."""

    def __init__(self, order, make):
        self.order, self._make = order, make

    def normal_form(self, a):
        return self._make(a)


# --- history: the states on the invariant manifold ------------------------------------------------------------


def _three_state_form(order, mu, omega, p1, p4):
    """States (x0, beta, x2) with beta = A cos(psi + 0.3) (q_beta = e^{0.3i} / 2, so A is beta's amplitude), x0 its
    mean m A^2 plus the second and third harmonics, x2 = 1.6 A cos(psi + 1.1)."""
    W = np.zeros((3, _basis(order).size), complex)
    W[1, _column(order, 1, 0)] = 0.5 * np.exp(0.3j)
    W[2, _column(order, 1, 0)] = 0.8 * np.exp(1.1j)
    W[0, _column(order, 1, 1)] = 0.7  # x0 mean 0.7 rho^2
    W[0, _column(order, 2, 0)] = 0.2 - 0.1j  # 2 Re((0.2 - 0.1i) rho^2 e^{2i psi})
    W[0, _column(order, 3, 0)] = 0.05j
    for j, k in ((1, 0), (2, 0), (3, 0)):
        W[:, _column(order, k, j)] = np.conj(W[:, _column(order, j, k)])
    return _nf(order, mu, omega, [p1], [p4], W=W, scale=1.0, index=1)


def _exact_states(t, mu, omega, p1, p4, beta0, betadot0):
    """The closed form of dA/dt = s A + p1 A^3 (s = mu/2): A^2 = s A0^2 E / (s - p1 A0^2 (E - 1)), E = e^{2 s t},
    and psi = psi0 + omega t + p4 int A^2 dt = psi0 + omega t - p4 / (2 p1) ln(1 - p1 A0^2 (E - 1) / s)."""
    s = mu / 2
    A0 = math.hypot(beta0, betadot0 / omega)
    E = np.exp(2 * s * t)
    D = 1 - p1 * A0**2 * (E - 1) / s
    A = np.sqrt(A0**2 * E / D)
    theta = math.atan2(-betadot0 / omega, beta0)  # beta(0) = A0 cos(theta), beta'(0) = -omega A0 sin(theta)
    psi = theta - 0.3 + omega * t - p4 / (2 * p1) * np.log(D)
    rho = A  # scale 1
    x0 = 0.7 * rho**2 + 2 * (((0.2 - 0.1j) * rho**2 * np.exp(2j * psi)).real + (0.05j * rho**3 * np.exp(3j * psi)).real)
    return np.array([x0, A * np.cos(psi + 0.3), 1.6 * A * np.cos(psi + 1.1)])


def test_history_of_the_cubic_amplitude_equation_is_its_closed_form():
    """A supercritical cubic normal form (mu = 0.4, p1 = -2, p4 = 0.5, omega = 2.5) from beta(0) = 0.05,
    beta'(0) = -0.1: every state is the closed-form solution of the amplitude and phase equations carried
    through the harmonics, beta starts at the initial sideslip with its rate at first order."""
    mu, omega, p1, p4 = 0.4, 2.5, -2.0, 0.5
    nf = _three_state_form(3, mu, omega, p1, p4)
    t = np.linspace(0.0, 8.0, 1601)
    out = higher_order.history(nf, 0.05, -0.1, t, 1, rtol=1e-11, atol=1e-13)
    exact = _exact_states(t, mu, omega, p1, p4, 0.05, -0.1)
    assert out.shape == (3, t.size)
    # the phase by the trapezoidal rule: its error p4 h^2 / 12 int |(A^2)''| dt is below 1e-8 here
    assert out == pytest.approx(exact, abs=1e-8)
    assert out[1, 0] == pytest.approx(0.05, abs=1e-15)
    # beta'(0) = -omega(A0) A0 sin(theta) + A'(0) cos(theta): the rate given, shifted by p4 A0^2 and the growth of A
    A0 = math.hypot(0.05, 0.1 / omega)
    rate = -0.1 * (omega + p4 * A0**2) / omega + (mu / 2 * A0 + p1 * A0**3) * 0.05 / A0
    assert (-3 * out[1, 0] + 4 * out[1, 1] - out[1, 2]) / (2 * (t[1] - t[0])) == pytest.approx(rate, rel=2e-4)


def test_history_holds_the_integrator_tolerances():
    """A strongly growing amplitude (mu = 3, p1 = -1, from A0 = 0.01 to the cycle sqrt(1.5)): at the tight
    tolerances given the closed form is met to 1e-9, which scipy's default tolerances (rtol 1e-3,
    atol 1e-6) do not reach."""
    mu, omega, p1, p4 = 3.0, 1.7, -1.0, 0.0
    nf = _three_state_form(3, mu, omega, p1, p4)
    t = np.linspace(0.0, 6.0, 301)
    out = higher_order.history(nf, 0.01, 0.0, t, 1, rtol=1e-12, atol=1e-14)
    assert out == pytest.approx(_exact_states(t, mu, omega, p1, p4, 0.01, 0.0), abs=1e-9)


def test_history_is_nan_after_the_truncated_equation_blows_up():
    """A subcritical cubic (mu = 0.2, p1 = 1, no cycle) from A0 = 0.5 blows up at
    t* = ln(1 + s / (p1 A0^2)) / (2 s) = ln(1.4) / 0.2 = 1.682 s: the states are the closed form before it
    and nan after it."""
    mu, omega, p1, p4 = 0.2, 3.0, 1.0, 0.0
    nf = _three_state_form(3, mu, omega, p1, p4)
    t = np.linspace(0.0, 3.0, 301)
    with np.errstate(all="ignore"):
        out = higher_order.history(nf, 0.0, -1.5, t, 1, rtol=1e-10, atol=1e-12)  # A0 = 1.5 / 3 = 0.5
    blowup = math.log(1.4) / 0.2
    before, after = t < blowup - 0.05, t > blowup
    assert np.isnan(out[:, after]).all()
    exact = _exact_states(t[before], mu, omega, p1, p4, 0.0, -1.5)
    assert out[:, before] == pytest.approx(exact, rel=1e-6, abs=1e-9)


def test_history_of_a_quintic_equation_meets_its_cycle():
    """The fifth order (p1 = 1 > 0, p5 = -2, mu = -0.2): from A0 = 0.7 the amplitude decays onto the stable cycle
    at the larger root u2 of -0.1 + u - 2 u^2 = 0, u = (1 +- sqrt(0.2)) / 4, where the phase advances at
    omega + p4 A^2 + p6 A^4."""
    order, mu, omega = 5, -0.2, 2.0
    u2 = (1 + math.sqrt(0.2)) / 4
    W = np.zeros((2, _basis(order).size), complex)
    W[0, _column(order, 1, 0)] = W[0, _column(order, 0, 1)] = 0.5  # beta = A cos(psi)
    W[1, _column(order, 1, 0)], W[1, _column(order, 0, 1)] = 0.5j, -0.5j  # x1 = -A sin(psi)
    nf = _nf(order, mu, omega, [1.0, -2.0], [0.3, -0.4], W=W)
    t = np.linspace(0.0, 40.0, 2001)
    out = higher_order.history(nf, 0.7, 0.0, t, 0, rtol=1e-10, atol=1e-12)
    amp = np.hypot(out[0], out[1])
    assert amp[0] == pytest.approx(0.7, rel=1e-12)
    assert amp[-1] == pytest.approx(math.sqrt(u2), rel=1e-6)
    late = t > 35
    psi = np.unwrap(np.arctan2(-out[1, late], out[0, late]))
    rate = np.polyfit(t[late], psi, 1)[0]
    assert rate == pytest.approx(omega + 0.3 * u2 - 0.4 * u2**2, rel=1e-6)


# --- radius_along ---------------------------------------------------------------------------------------------


def test_radius_along_is_the_root_test_radius_and_nan_where_none():
    """At each alpha0 the root-test radius of the stand-in's geometric series p_k = -R^(-2k) is R = alpha0 / 100;
    nan where the reduction refuses and where the series decays (no finite radius); a scalar angle gives one
    value."""

    def make(a):
        if a == 25.0:
            return None
        if a == 27.0:
            return _nf(15, 0.1, 2.0, [-(2.0**-k) for k in range(1, 8)])  # decaying
        R = a / 100
        return _nf(15, 0.1, 2.0, [-(R ** (-2 * k)) for k in range(1, 8)])

    forms = _Forms(15, make)
    out = higher_order.radius_along(forms, np.array([30, 25, 40, 27]))
    assert out.dtype == float and out.shape == (4,)
    assert out[[0, 2]] == pytest.approx([0.30, 0.40], rel=1e-9)
    assert np.isnan(out[[1, 3]]).all()
    assert higher_order.radius_along(forms, 35.0) == pytest.approx([0.35], rel=1e-9)


# --- _cycle_entry through steady ----------------------------------------------------------------------------


def test_cycle_entry_reads_the_amplitudes_mean_and_frequency_of_the_cycle():
    """On the cycle of amplitude A = 0.2 of a normal form whose beta = A cos(psi), phi = 1.6 A cos(psi + 1.1) and
    theta has the mean 0.7 (A / s)^2 (s = 1): the half peak-to-peak amplitudes A and 1.6 A, the mean 0.028 and the
    frequency omega + p4 A^2."""
    order = 3
    W = np.zeros((len(eom.Y), _basis(order).size), complex)
    W[BETA, _column(order, 1, 0)] = 0.5
    W[PHI, _column(order, 1, 0)] = 0.8 * np.exp(1.1j)
    W[THETA, _column(order, 1, 1)] = 0.7
    for j, k in ((1, 0),):
        W[:, _column(order, k, j)] = np.conj(W[:, _column(order, j, k)])
    nf = _nf(order, 0.08, 2.5, [-1.0], [0.5], W=W)
    entry = higher_order._cycle_entry(nf, 0.2)
    assert entry == {
        "limit_cycle": True,
        "beta_amp": pytest.approx(0.2, rel=1e-9),
        "phi_amp": pytest.approx(0.32, rel=1e-6),
        "theta_mean": pytest.approx(0.028, rel=1e-12),
        "lateral_freq": pytest.approx(2.52, rel=1e-12),
    }


# --- fold -----------------------------------------------------------------------------------------------------


def _bautin(a, half_mu, p1=1.0, p5=-2.0):
    """Fifth order with F(u) = mu/2 + p1 u + p5 u^2: max F over u > 0 is mu/2 + p1^2 / (4 |p5|) (1/8 by default)."""
    return _nf(5, 2 * half_mu(a), 3.0, [p1, p5])


def test_fold_within_the_first_step_is_bracketed_from_the_hopf_point():
    """mu/2 = (alpha0 - 30) / 5 below the Hopf point 30: the fold mu/2 = -1/8 at 29.375 lies within the first of
    four steps towards 20 (27.5), where max F is already negative; the bracket starts at the Hopf point, where
    max F = 1/8 > 0."""
    forms = _Forms(5, lambda a: _bautin(a, lambda a: (a - 30.0) / 5))
    assert higher_order.fold(forms, 30.0, 20.0, steps=4) == pytest.approx(30.0 - 5 / 8, abs=1e-7)
    assert higher_order.fold(forms, 30.0, 20.0) == pytest.approx(30.0 - 5 / 8, abs=1e-7)
    assert higher_order.fold(forms, 30.0, 20.0, steps=1) == pytest.approx(30.0 - 5 / 8, abs=1e-7)


def test_fold_scans_the_angles_of_its_steps():
    """max F = (alpha0 - 27.45)(alpha0 - 27.52) is negative only in (27.45, 27.52): of the angles 30 - 2.5 k
    (four steps to 20) only 27.5 falls in it, so the fold is its upper end 27.52; a scan at other angles would
    miss it."""
    forms = _Forms(5, lambda a: _bautin(a, lambda a: (a - 27.45) * (a - 27.52) - 1 / 8))
    assert higher_order.fold(forms, 30.0, 20.0, steps=4) == pytest.approx(27.52, abs=1e-7)
    assert higher_order.fold(forms, 30.0, 20.0, steps=5) is None  # angles 28, 26, ...: the dip is missed


def test_fold_is_none_past_a_bautin_point_within_the_first_step():
    """p1 = (30 - alpha0) / 2 vanishes at the Hopf point (a Bautin point there): max F at the first angle is
    already negative but F has no positive maximum at the Hopf point to bracket from, so there is no fold."""
    forms = _Forms(5, lambda a: _bautin(a, lambda a: (a - 30.0) / 5, p1=(30.0 - a) / 2))
    assert higher_order.fold(forms, 30.0, 20.0, steps=4) is None


def test_fold_stops_at_a_refusal_and_for_a_non_subcritical_onset():
    """mu/2 = (alpha0 - 30) / 10 puts the fold (mu/2 = -1/8) at 28.75: the reduction refusing below 29 ends the
    scan before it without a fold, refusing only below 28.5 leaves it found; p1 = 0 exactly (not subcritical,
    though F = mu/2 + u^2 - u^3 has the maximum mu/2 + 4/27) has none, nor has a third order."""
    half_mu = lambda a: (a - 30.0) / 10  # noqa: E731  fold at mu/2 = -1/8: 28.75
    refuse_29 = _Forms(5, lambda a: None if a < 29.0 else _bautin(a, half_mu))
    refuse_28 = _Forms(5, lambda a: None if a < 28.5 else _bautin(a, half_mu))
    assert higher_order.fold(refuse_29, 30.0, 20.0) is None
    assert higher_order.fold(refuse_28, 30.0, 20.0) == pytest.approx(28.75, abs=1e-7)
    degenerate = _Forms(7, lambda a: _nf(7, 2 * half_mu(a), 3.0, [0.0, 1.0, -1.0]))
    assert higher_order.fold(degenerate, 30.0, 20.0) is None
    third = _Forms(3, lambda a: _bautin(a, half_mu))
    assert higher_order.fold(third, 30.0, 20.0) is None


def test_fold_takes_the_first_positive_maximum_of_f():
    """F = mu/2 + u - u^3 / 3 (F' = 1 - u^2, critical points u = -1 and 1): the maximum on u > 0 is at u = 1,
    mu/2 + 2/3, so the fold is at mu/2 = -2/3 (alpha0 = 30 - 10/3 for mu/2 = (alpha0 - 30) / 5); the
    critical point at u = -1 is not a cycle's."""
    forms = _Forms(7, lambda a: _nf(7, 2 * (a - 30.0) / 5, 3.0, [1.0, 0.0, -1 / 3]))
    assert higher_order.fold(forms, 30.0, 20.0) == pytest.approx(30.0 - 10 / 3, abs=1e-7)


def test_fold_ignores_complex_critical_points_of_f():
    """F' = 1e6 ((u - 1e-3)^2 + 1e-14) > 0 (critical points 1e-3 +- 1e-7 i, nearly real): F increases on u > 0,
    the small unstable cycle never meets a stable one, and there is no fold."""
    forms = _Forms(7, lambda a: _nf(7, 2 * (a - 30.0) / 5, 3.0, [1.0 + 1e-8, -1000.0, 1e6 / 3]))
    assert higher_order.fold(forms, 30.0, 20.0) is None


# --- branch_legs ------------------------------------------------------------------------------------------------


def test_branch_legs_are_integers():
    """The legs are written as the branch table's integer ``leg`` column: counts, of an integer dtype."""
    legs = higher_order.branch_legs([29.2, 28.0, 26.0, 26.0, 27.0])
    assert legs.dtype.kind == "i" and legs.tolist() == [0, 0, 0, 0, 1]


# --- AircraftNormalForm on a stand-in Taylor expansion ----------------------------------------------------------


def _plus(f, v):
    """alpha0 -> f(alpha0) + v (f None: v)."""
    return lambda a: (0.0 if f is None else f(a)) + v


class _Expansion:
    """A ParametricModel stand-in of order 5 in the states (beta, phi, theta, p, q, r): with z = beta + i r the
    Dutch roll is z' = (s + 2i) z + (-1 + 0.5i) z |z|^2 + c5 z |z|^4 exactly (s = (alpha0 - 30) / 100, alpha0 in
    deg), theta' = -2 theta + 0.6 (beta^2 + r^2), the other states decay (rates 1, 3, 4; phi's becomes +0.5,
    unstable, from alpha0 = 50 on)."""

    order = 5

    def __init__(self, c5=-0.8):
        b, r = 0, 5
        terms = {}  # monomial -> {state: coefficient(alpha0_deg)}

        def add(state, coefficient, **powers):
            e = [0] * 6
            for name, n in powers.items():
                e[{"b": b, "r": r, "phi": 1, "theta": 2, "p": 3, "q": 4}[name]] = n
            terms.setdefault(tuple(e), {})[state] = coefficient

        s = lambda a: (a - 30.0) / 100  # noqa: E731
        add(b, s, b=1), add(b, lambda a: -2.0, r=1), add(r, lambda a: 2.0, b=1), add(r, s, r=1)
        # (a + i w)(x + i y)(x^2 + y^2) with a = -1, w = 0.5, and c5 (x + i y)(x^2 + y^2)^2
        for cx, cy, pw in ((-1.0, 0.5, 1), (c5, 0.0, 2)):
            for i in range(pw + 1):  # (x^2 + y^2)^pw = sum binom x^(2i) y^(2 pw - 2i)
                n = math.comb(pw, i)
                for state, c_x, c_y in ((b, cx, -cy), (r, cy, cx)):
                    for ex, ey, c in ((2 * i + 1, 2 * pw - 2 * i, c_x), (2 * i, 2 * pw - 2 * i + 1, c_y)):
                        e = [0] * 6
                        e[b], e[r] = ex, ey
                        row = terms.setdefault(tuple(e), {})
                        row[state] = _plus(row.get(state), n * c)
        add(1, lambda a: -1.0 if a < 50 else 0.5, phi=1)
        add(2, lambda a: -2.0, theta=1)
        add(2, lambda a: 0.6, b=2)
        add(2, lambda a: 0.6, r=2)
        add(3, lambda a: -3.0, p=1)
        add(4, lambda a: -4.0, q=1)
        mons = sorted(terms)
        self.exponents = np.array(mons, dtype=int)
        self._rows = [terms[m] for m in mons]

    def coefficients(self, alpha0_rad, monomials=None):
        a = math.degrees(alpha0_rad)
        C = np.array([[row.get(i, lambda a: 0.0)(a) for i in range(6)] for row in self._rows])
        return C if monomials is None else C[monomials]


def test_aircraft_normal_form_of_an_exact_hopf_normal_form():
    """The Dutch roll of the stand-in is already in normal form: at alpha0 = 34 (s = 0.04) the third order's
    cycle is A^2 = s / 1 = 0.04, the fifth order's the root of s - u + c5 u^2 = 0; beta's amplitude is A, phi's 0,
    theta's mean the manifold's 0.6 A^2 / (2 + 2 s) (its divisor at the third order, 2 Re lambda + 2), the
    frequency 2 + 0.5 A^2. Below the onset (alpha0 = 26) no stable cycle is born."""
    expansion = _Expansion()
    third = higher_order.AircraftNormalForm(None, 3, expansion)
    fifth = higher_order.AircraftNormalForm(None, 5, expansion)
    assert third.field(34.0).exponents.sum(axis=1).max() == 3 and fifth.field(34.0).exponents.sum(axis=1).max() == 5
    nf = third.normal_form(34.0)
    assert nf.mu == pytest.approx(0.08, abs=1e-12) and nf.omega == pytest.approx(2.0, rel=1e-12)
    assert nf.radial == pytest.approx([-1.0], rel=1e-9) and nf.angular == pytest.approx([0.5], rel=1e-9)
    assert fifth.normal_form(34.0).radial == pytest.approx([-1.0, -0.8], rel=1e-9)
    A = 0.2
    assert third.steady(34.0) == {
        "limit_cycle": True,
        "beta_amp": pytest.approx(A, rel=1e-6),
        "phi_amp": pytest.approx(0.0, abs=1e-12),
        "theta_mean": pytest.approx(0.6 * A**2 / (2 + 2 * 0.04), rel=1e-9),
        "lateral_freq": pytest.approx(2.0 + 0.5 * A**2, rel=1e-9),
    }
    u5 = (math.sqrt(1 + 4 * 0.8 * 0.04) - 1) / (2 * 0.8)  # 0.04 - u - 0.8 u^2 = 0
    assert fifth.steady(34.0)["beta_amp"] == pytest.approx(math.sqrt(u5), rel=1e-6)
    assert third.steady(26.0) == {
        "limit_cycle": False,
        "beta_amp": None,
        "phi_amp": None,
        "theta_mean": None,
        "lateral_freq": None,
    }
    with pytest.raises(ValueError, match="order 5 is below 7"):
        higher_order.AircraftNormalForm(None, 7, expansion)


def test_aircraft_normal_form_refuses_with_the_engines_reason():
    """From alpha0 = 50 on the stand-in's phi mode is unstable: the reduction refuses, normal_form is None with
    the engine's reason, steady reports no cycle, beta_amplitude nan; a reduction after it clears the reason."""
    model = higher_order.AircraftNormalForm(None, 3, _Expansion())
    assert model.normal_form(55.0) is None and "stable" in model.refusal
    assert model.steady(55.0)["limit_cycle"] is False
    assert model.normal_form(34.0) is not None and model.refusal is None


def test_beta_amplitude_over_angles_legs_and_finders():
    """beta_amplitude at alpha0 = 34, 26 (below the onset), 55 (refused), 38: the third order's sqrt(s) where a
    cycle exists, nan elsewhere and for leg 1 (a supercritical onset has no cycle past a fold); the Pade finder of
    the fifth order gives the root of its [1/1] approximant of s - u - 0.8 u^2."""
    expansion = _Expansion()
    third = higher_order.AircraftNormalForm(None, 3, expansion)
    out = third.beta_amplitude([34.0, 26.0, 55.0, 38.0])
    assert out[[0, 3]] == pytest.approx([0.2, math.sqrt(0.08)], rel=1e-6)
    assert np.isnan(out[[1, 2]]).all()
    assert third.beta_amplitude(34.0) == pytest.approx([0.2], rel=1e-6)
    legs = third.beta_amplitude([34.0, 38.0], legs=[1, 0])
    assert np.isnan(legs[0]) and legs[1] == pytest.approx(math.sqrt(0.08), rel=1e-6)
    fifth = higher_order.AircraftNormalForm(None, 5, expansion)
    # [1/1] Pade of F = s - u - 0.8 u^2: (s - (1 + 0.8 s) u) / (1 - 0.8 u), root u = s / (1 + 0.8 s)
    s = 0.04
    pade = fifth.beta_amplitude([34.0], finder=higher_order.pade_cycles)
    assert pade == pytest.approx([math.sqrt(s / (1 + 0.8 * s))], rel=1e-6)


# --- convergence ----------------------------------------------------------------------------------------------


def _series_form(a):
    """mu/2 = (alpha0 - 20) / 100, p1 = -1 and p_k = -1e-12 R^(-2k) from k = 3 on (R = alpha0 / 100): the root test's
    radius is R, the cycle A = sqrt(mu/2) to 1e-10; refused at 24, a decaying series (no radius) at 26."""
    if a == 24.0:
        return None
    R = a / 100
    tail = [-1e-12 * (0.5 if a == 26.0 else R**-2) ** k for k in range(3, 8)]
    return _nf(15, 2 * (a - 20.0) / 100, 2.0, [-1.0, 0.0, *tail])


def test_convergence_finds_the_first_branch_point_beyond_the_radius():
    """Along 21, 23, 24, 25, 26, 27, 29, 28 the cycle A = sqrt((alpha0 - 20) / 100) first reaches R = alpha0 / 100
    at 29 (A / R = 0.3 / 0.29), before 28 (0.2828 / 0.28); leg 1 of the last point has no cycle."""
    forms = _Forms(15, _series_form)
    a = [21.0, 23.0, 24.0, 25.0, 26.0, 27.0, 29.0, 28.0]
    out = higher_order.convergence(forms, a)
    R = np.array([0.21, 0.23, np.nan, 0.25, np.nan, 0.27, 0.29, 0.28])
    A = np.sqrt((np.array(a) - 20) / 100)
    A[2] = np.nan
    assert out["order"] == 15 and out["method"] == "root test, least squares over u^k, k >= 3"
    assert out["radius_beta_amp"] == pytest.approx(R, rel=1e-9, nan_ok=True)
    assert out["amplitude"] == pytest.approx(A, rel=1e-9, nan_ok=True)
    assert out["limit_deg"] == 29.0 and isinstance(out["limit_deg"], float)
    assert out["max_amplitude_over_radius"] == pytest.approx(0.3 / 0.29, rel=1e-9)
    assert out["radius_min"] == pytest.approx(0.21, rel=1e-9) and out["radius_max"] == pytest.approx(0.29, rel=1e-9)
    legs = higher_order.convergence(forms, a, legs=[0, 0, 0, 0, 0, 0, 1, 0])
    assert np.isnan(legs["amplitude"][6]) and legs["limit_deg"] == 28.0
    below = higher_order.convergence(forms, [21.0, 23.0])
    assert below["limit_deg"] is None
    assert below["max_amplitude_over_radius"] == pytest.approx(math.sqrt(0.03) / 0.23, rel=1e-9)
    none = higher_order.convergence(forms, [24.0, 26.0])
    assert none["limit_deg"] is None and none["max_amplitude_over_radius"] is None
    assert none["radius_min"] is None and none["radius_max"] is None


# --- order_amplitudes and theory_summary: which model, finder, leg and tolerance goes where -------------------


def _beta_form(order, half_mu, radial):
    """A NormalForm with beta = A cos(psi) (its half peak-to-peak is A) and F(u) = half_mu + sum radial[k-1] u^k."""
    W = np.zeros((len(eom.Y), _basis(order).size), complex)
    W[BETA, _column(order, 1, 0)] = W[BETA, _column(order, 0, 1)] = 0.5
    return _nf(order, 2 * half_mu, 3.0, radial, W=W, index=BETA)


class _Stand(higher_order.AircraftNormalForm):
    """An aircraft's normal forms of one order (its amplitude, steady state and fold machinery) on chosen normal
    forms: ``make(alpha0)`` (None: a refusal)."""

    def __init__(self, order, make):
        self.order, self.refusal, self._make = order, None, make

    def normal_form(self, a):
        return self._make(a)


class _Paper:
    """The paper's MTS stand-in: a cycle of beta amplitude (alpha0 - 30) / 100 above 30 deg, p1 = 0.7 at any
    Hopf point and first Lyapunov coefficient 0.9; asked for a Hopf point of None, it fails the test."""

    def steady(self, a):
        from types import SimpleNamespace

        return SimpleNamespace(limit_cycle=a > 30, beta_amp=(a - 30) / 100)

    def parameters(self, hopf):
        assert hopf is not None
        return {"p1": 0.7}

    def p1_lyapunov(self, hopf):
        assert hopf is not None
        return 0.9


_TAIL = [0.3, -0.2, 0.05, 0.01, -0.003, 0.001]  # the fifteenth order's u^2 .. u^7 (none at the lower orders)


def _supercritical(order):
    """F = s - (order / 3) u for order < 15 (A = sqrt(3 s / order)), s - u / 2 + :data:`_TAIL` at 15 (cycles of
    u up to 0.8, where its Pade approximant and its polynomial differ); s = (alpha0 - 30) / 10."""
    if order == 15:
        return _Stand(order, lambda a: _beta_form(order, (a - 30) / 10, [-0.5, *_TAIL]))
    K = (order - 1) // 2
    return _Stand(order, lambda a: _beta_form(order, (a - 30) / 10, [-order / 3] + [0.0] * (K - 1)))


def _smallest_positive_root(coefficients):
    roots = np.polynomial.Polynomial(coefficients).roots()
    return min(r.real for r in roots if abs(r.imag) < 1e-12 and r.real > 0)


def test_order_amplitudes_take_each_orders_cycle_the_paders_and_the_papers_with_their_legs():
    """At 31..34 deg (s = 0.1 .. 0.4) each order's A = sqrt(3 s / order) (the fifteenth's the first root of its
    polynomial F), the Pade entry the fifteenth order's Pade cycle (not its polynomial one), the paper's its
    (alpha0 - 30) / 100; leg 1 (past a fold of a supercritical onset) and 29 deg (no cycle) are nan for all."""
    models = {key: _supercritical(n) for key, n in higher_order.ORDERS.items()}
    a = [31.0, 32.0, 33.0, 34.0, 29.0]
    legs = [0, 0, 1, 0, 0]
    out = higher_order.order_amplitudes(a, _Paper(), models, legs)
    assert set(out) == {"paper", *higher_order.ORDERS, *higher_order.RESUMMATION}
    s = (np.array(a) - 30) / 10
    keep = np.array([True, True, False, True, False])
    np.testing.assert_allclose(out["paper"], np.where(keep, (np.array(a) - 30) / 100, np.nan), rtol=1e-12)
    for key, n in higher_order.ORDERS.items():
        if n == 15:
            want = [math.sqrt(_smallest_positive_root([x, -0.5, *_TAIL])) if x > 0 else np.nan for x in s]
        else:
            want = np.sqrt(np.clip(3 * s / n, 0, None))
        np.testing.assert_allclose(out[key], np.where(keep, want, np.nan), rtol=1e-6, err_msg=key)
    pade = models["fifteenth_order"].beta_amplitude(a, legs, finder=higher_order.pade_cycles)
    np.testing.assert_allclose(out["pade"], pade, rtol=1e-12)
    assert np.max(np.abs(out["pade"][keep] / out["fifteenth_order"][keep] - 1)) > 1e-3  # the finder shows
    empty = higher_order.order_amplitudes([], _Paper(), models)
    assert all(v.shape == (0,) and v.dtype == float for v in empty.values())


def _subcritical(order, p1=0.5):
    """F = s + p1 u - (order - 3) u^2 with s = (alpha0 - 30) / 5 (p1 > 0: subcritical below 30 deg): max F over
    u > 0 is s + p1^2 / (4 (order - 3)), so the fold of cycles is at 30 - 5 p1^2 / (4 (order - 3)) from the fifth
    order on; the third order (F = s + p1 u) has none."""
    K = (order - 1) // 2
    radial = [p1] if order == 3 else [p1, -(order - 3.0)] + [0.0] * (K - 2)
    return _Stand(order, lambda a: _beta_form(order, (a - 30) / 5, radial))


@pytest.fixture
def no_budget(monkeypatch):
    """The error budget (which needs the aircraft's Eq. 8) replaced by a record of the Hopf point it was asked at."""
    from wingrock.paper import error_budget

    monkeypatch.setattr(error_budget, "ingredients", lambda cubic, hopf: hopf)
    monkeypatch.setattr(error_budget, "error_budget", lambda hopf: {"pieces_percent": {"asked_at": hopf}})


def test_theory_summary_of_a_subcritical_onset_with_its_folds_ranges_and_p1(no_budget):
    """Branch points 30 (the Hopf point: amplitude 0, so 0/0 and x/0 there, silently out of every range), 29.9 ..
    29.6 with given amplitudes off the branch by 0, 2, 4 and 10 % (the ranges [29.9, 29.9], [29.8, 29.9],
    [29.7, 29.9]; the amplitudes given are used, not the stand-ins' own); each order's fold against the
    continuation's 29.5; p1 of the paper, of the third order (0.5) and Lyapunov's."""
    import warnings

    models = {key: _subcritical(n) for key, n in higher_order.ORDERS.items()}
    a = np.array([30.0, 29.9, 29.8, 29.7, 29.6])
    ref = np.array([0.0, 0.1, 0.2, 0.3, 0.4])
    off = ref * np.array([1.0, 1.0, 1.02, 1.04, 1.1])
    amplitudes = {key: off.copy() for key in ("paper", *higher_order.ORDERS, *higher_order.RESUMMATION)}
    amplitudes["paper"][0] = 1e-3  # x / 0 at the Hopf point
    amplitudes["pade"] = np.full(a.size, np.nan)  # no cycle
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        out = higher_order.theory_summary(
            None, None, a, ref, 30.0, amplitudes, _Paper(), models, fold_limit_deg=20.0, continuation_fold_deg=29.5
        )
    ranges = {"within_1pct_deg": [29.9, 29.9], "within_3pct_deg": [29.8, 29.9], "within_5pct_deg": [29.7, 29.9]}
    for key in ("paper", *higher_order.ORDERS):
        assert out[key] == ranges, key
    assert out["pade"] == dict.fromkeys(higher_order.TOLERANCES)
    assert out["p1_hopf"] == {"paper_mts": 0.7, "exact": pytest.approx(0.5, rel=1e-12), "lyapunov": 0.9}
    assert out["error_budget"] == {"asked_at": 30.0} and out["best_order"] == higher_order.BEST
    fold = {key: None if n == 3 else 30 - 5 * 0.25 / (4 * (n - 3)) for key, n in higher_order.ORDERS.items()}
    assert out["fold"]["continuation_deg"] == 29.5
    assert out["fold"]["predicted_deg"] == {
        k: None if v is None else pytest.approx(v, abs=1e-7) for k, v in fold.items()
    }
    assert out["fold"]["difference_deg"] == {
        k: None if v is None else pytest.approx(v - 29.5, abs=1e-7) for k, v in fold.items()
    }
    without = higher_order.theory_summary(
        None, None, a, ref, 30.0, amplitudes, _Paper(), models, fold_limit_deg=20.0, continuation_fold_deg=None
    )
    assert without["fold"]["difference_deg"] == dict.fromkeys(higher_order.ORDERS)
    assert without["fold"]["predicted_deg"] == out["fold"]["predicted_deg"]
    assert higher_order.theory_summary(None, None, a, ref, 30.0, amplitudes, _Paper(), models)["fold"] is None
    assert out["convergence"]["order"] == 15 and out["convergence"]["limit_deg"] is None  # no u^3 on: no radius


def test_theory_summary_has_no_fold_unless_p1_is_positive_and_nothing_of_the_hopf_point_without_one(no_budget):
    """p1 = 0 exactly at the Hopf point (a Bautin point: not subcritical) and p1 < 0 give no fold entry; without a
    Hopf point p1, the budget and the fold are None and the paper's p1 is not asked for."""
    a, ref = np.array([30.1, 30.2]), np.array([0.1, 0.2])
    amplitudes = {"paper": ref}
    for p1 in (0.0, -0.5):
        models = {key: _subcritical(n, p1=p1) for key, n in higher_order.ORDERS.items()}
        out = higher_order.theory_summary(None, None, a, ref, 30.0, amplitudes, _Paper(), models, fold_limit_deg=20.0)
        assert out["fold"] is None and out["p1_hopf"]["exact"] == pytest.approx(p1, abs=1e-15)
    refused = {**models, "third_order": _Stand(3, lambda a: None)}  # the third order refuses at the Hopf point
    out = higher_order.theory_summary(None, None, a, ref, 30.0, amplitudes, _Paper(), refused, fold_limit_deg=20.0)
    assert out["p1_hopf"]["exact"] is None and out["fold"] is None
    none = higher_order.theory_summary(None, None, a, ref, None, amplitudes, _Paper(), models, fold_limit_deg=20.0)
    assert none["p1_hopf"] == {"paper_mts": None, "exact": None, "lyapunov": None}
    assert none["error_budget"] is None and none["fold"] is None
    assert none["paper"] == {k: [30.1, 30.2] for k in higher_order.TOLERANCES}


# --- the cycles of the amplitude equation, its Pade approximant and the root test --------------------------------


def test_first_roots_are_the_first_two_positive_real_roots_with_their_stability():
    """Of 0 (no cycle), a negative root, a complex pair 1e-9 off the real axis at 0.01 (10 |u| * 1e-8 off: not a
    cycle) and 0.16, 0.04, 0.09 in any order, the first two positive real ones, 0.04 (F' < 0: stable) and 0.09."""
    roots = np.array([0.0, -0.3, 0.01 + 1e-9j, 0.01 - 1e-9j, 0.16, 0.09, 0.04])
    assert higher_order._first_roots(lambda u: u - 0.05, roots) == [(0.2, True), (0.3, False)]


_S2 = math.sqrt(0.2)


@pytest.mark.parametrize(
    ("s", "p1", "p5", "expected"),
    [
        (-0.1, -1.0, 0.0, []),  # below a supercritical onset: no cycle
        (0.1, -1.0, 0.0, [(math.sqrt(0.1), True)]),  # above it: the stable cycle u = s
        (0.2, -1.0, 1.0, [(math.sqrt((1 - _S2) / 2), True)]),  # two roots: only the one born at the Hopf point
        (0.3, -1.0, 1.0, []),  # s - u + u^2 > 0: the truncation has no cycle
        (0.1, 1.0, -2.0, [(math.sqrt((1 + math.sqrt(1.8)) / 4), True)]),  # above a subcritical onset: the large one
        (-0.1, 1.0, -2.0, [(math.sqrt((1 - _S2) / 4), False), (math.sqrt((1 + _S2) / 4), True)]),  # below: both
        (-0.1, 1.0, 1.0, [(math.sqrt((math.sqrt(1.4) - 1) / 2), False)]),  # below, no fold in the truncation
        (-0.1, 0.0, 1.0, [(0.1**0.25, False)]),  # p1 = 0 exactly: the fifth order decides (unstable, u^2 = 0.1)
    ],
)
def test_cycles_of_the_fifth_order_amplitude_equation(s, p1, p5, expected):
    """F(u) = s + p1 u + p5 u^2 (s = mu/2), the roots by the quadratic formula."""
    got = higher_order.cycles(_nf(5, 2 * s, 3.0, [p1, p5]))
    assert [stable for _, stable in got] == [stable for _, stable in expected]
    assert [A for A, _ in got] == pytest.approx([A for A, _ in expected], rel=1e-12)


def _pade_2_1(c):
    """The [2/1] approximant of c0 + c1 u + c2 u^2 + c3 u^3 by hand: (a0 + a1 u + a2 u^2) / (1 + b u) with
    b = -c3 / c2, a0 = c0, a1 = c1 + b c0, a2 = c2 + b c1; its positive numerator roots below the pole -1/b (if
    positive), each with the sign of F' there."""
    b = -c[3] / c[2]
    a0, a1, a2 = c[0], c[1] + b * c[0], c[2] + b * c[1]
    pole = -1 / b if b < 0 else math.inf
    disc = a1**2 - 4 * a2 * a0
    roots = [] if disc < 0 else sorted((-a1 + sign * math.sqrt(disc)) / (2 * a2) for sign in (1, -1))
    return [(math.sqrt(u), (a1 + 2 * a2 * u) / (1 + b * u) < 0) for u in roots if 0 < u < pole]


def _with_pole():
    """c of (-0.01 + a1 u + a2 u^2) / (1 - u / 0.06) with numerator roots 0.04 and 0.09, the pole between them."""
    b, a0 = -1 / 0.06, -0.01
    a1, a2 = -a0 * (1 / 0.04 + 1 / 0.09), a0 / (0.04 * 0.09)
    c1 = a1 - b * a0
    c2 = a2 - b * c1
    return [a0, c1, c2, -b * c2]


@pytest.mark.parametrize(
    ("c", "roots", "cycles"),
    [
        ([-0.1, -1.0, 2.0, 1.0], 1, 0),  # p1 < 0, mu < 0: no cycle, though the approximant has an (unstable) root
        ([0.1, -1.0, 2.0, 0.5], 2, 1),  # p1 < 0, mu > 0, two roots: the stable one born at the Hopf point
        ([0.1, 1.0, -2.0, -1.0], 1, 1),  # p1 > 0, mu > 0: the large stable cycle
        ([-0.1, 0.05, -0.975, -0.4875], 0, 0),  # p1 > 0, mu < 0: (-0.1 + 0.1 u - u^2) / (1 - u / 2) has no root
        ([-0.1, 0.0, 1.0, 0.5], 1, 1),  # p1 = 0 exactly, mu < 0: the unstable cycle
        (_with_pole(), 1, 1),  # roots 0.04 and 0.09 with the pole 0.06 between: only the first is a cycle
    ],
)
def test_pade_cycles_of_the_seventh_order_are_those_of_its_2_1_approximant_by_hand(c, roots, cycles):
    """The first ``cycles`` of the ``roots`` below the pole of the approximant worked by hand."""
    candidates = _pade_2_1(c)
    assert len(candidates) == roots
    expected = candidates[:cycles]
    got = higher_order.pade_cycles(_nf(7, 2 * c[0], 3.0, c[1:]))
    assert [stable for _, stable in got] == [stable for _, stable in expected]
    assert [A for A, _ in got] == pytest.approx([A for A, _ in expected], rel=1e-10)


def test_a_pole_off_the_real_axis_is_no_barrier():
    """F = N / D exactly (N of degree 4 with roots 0.04, 0.09, -1, -2; D of degree 3 with roots 0.06 +- 0.05 i and
    -3, so D > 0 on u > 0): the fifteenth order's Pade approximant [4/3] is F, whose complex poles near the cycles
    stop nothing: the unstable cycle 0.04 and the stable 0.09 below a subcritical onset."""
    mu = -0.02
    N = np.polynomial.Polynomial.fromroots([0.04, 0.09, -1.0, -2.0])
    N = N * (mu / 2 / N(0))
    D = np.polynomial.Polynomial.fromroots([0.06 + 0.05j, 0.06 - 0.05j, -3.0])
    D = np.polynomial.Polynomial(D.coef.real / D(0).real)
    series = np.zeros(8)  # N / D to u^7: D c = N term by term
    n, d = np.pad(N.coef, (0, 8)), np.pad(D.coef, (0, 8))
    for k in range(8):
        series[k] = n[k] - sum(d[j] * series[k - j] for j in range(1, k + 1))
    assert series[1] > 0
    got = higher_order.pade_cycles(_nf(15, 2 * series[0], 3.0, series[1:]))
    assert [s for _, s in got] == [False, True]
    assert [A for A, _ in got] == pytest.approx([0.2, 0.3], rel=1e-9)


@pytest.mark.parametrize(
    ("radial", "first", "expected"),
    [
        ([-2.0, 1e-3, 5 / 0.3**3, 5 / 0.3**4], 3, math.sqrt(0.3)),  # two coefficients from u^3 on suffice
        ([-2.0, 1e-3, 5 / 0.3**3, 5 / 0.3**4], 4, None),  # one does not
        ([-2.0, 1e-3, 5 / 0.3**3, 0.0, 5 / 0.3**5, 5 / 0.3**6], 3, math.sqrt(0.3)),  # a zero coefficient is left out
        ([-2.0, 1e-3, 1.0, -1.0, 1.0, -1.0], 3, None),  # |p_k| constant: no growth, no finite radius seen
        ([-2.0, 1e-3, 8.0, -16.0, 32.0], 3, math.sqrt(0.5)),  # growth by 2 per term: u_c = 1/2, slope log 2 < 1
    ],
)
def test_convergence_radius_of_constructed_series(radial, first, expected):
    got = higher_order.convergence_radius(radial, first=first)
    assert got == (None if expected is None else pytest.approx(expected, rel=1e-9))


def test_theory_summary_passes_the_legs_to_the_amplitudes_and_the_convergence(no_budget):
    """With the amplitudes computed (none given): leg 1 at 34 deg has no cycle of a supercritical onset, so the
    fifth order's ranges against its own amplitudes end at 33; the convergence of the fifteenth order (the root
    test's series of :func:`_series_form`) reaches its radius at 29 deg on leg 0 and at 28 when 29 is on leg 1;
    an empty branch has no convergence entry."""
    models = {key: _supercritical(n) for key, n in higher_order.ORDERS.items()}
    a = np.array([31.0, 32.0, 33.0, 34.0])
    ref = models["fifth_order"].beta_amplitude(a)
    out = higher_order.theory_summary(None, None, a, ref, None, None, _Paper(), models, [0, 0, 0, 1])
    assert out["fifth_order"] == dict.fromkeys(higher_order.TOLERANCES, [31.0, 33.0])
    assert higher_order.theory_summary(None, None, a, ref, None, None, _Paper(), models)[
        "fifth_order"
    ] == dict.fromkeys(higher_order.TOLERANCES, [31.0, 34.0])
    series = {"fifteenth_order": _Stand(15, _series_form)}
    b = [21.0, 23.0, 24.0, 25.0, 26.0, 27.0, 29.0, 28.0]
    given = {"paper": np.full(len(b), np.nan)}
    legs = [0, 0, 0, 0, 0, 0, 1, 0]
    assert (
        higher_order.theory_summary(None, None, b, b, None, given, _Paper(), series)["convergence"]["limit_deg"] == 29.0
    )
    on_leg_1 = higher_order.theory_summary(None, None, b, b, None, given, _Paper(), series, legs)
    assert on_leg_1["convergence"]["limit_deg"] == 28.0
    assert higher_order.theory_summary(None, None, [], [], None, {}, _Paper(), series)["convergence"] is None
