"""Tests of wingrock.reduction.normal_form against closed forms and an independent simulation."""

import itertools

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp
from scipy.special import ellipk

from wingrock.paper import bifurcation
from wingrock.reduction import normal_form as nf

x, v, y, w, u, ud = sp.symbols("x v y w u udot", real=True)


def oscillator(acc, states=(x, v), **kw):
    return nf.hopf_normal_form(nf.PolynomialField.from_accelerations(list(acc), list(states)), **kw)


def test_quadratic_and_cubic_terms_of_the_oscillator_match_guckenheimer_holmes():
    # u'' + w^2 u = F(u, u') with every quadratic and cubic monomial. Guckenheimer & Holmes (3.4.11)
    # for x' = -w y + f, y' = w x + g with x = u, y = -u'/w (f = 0, g = -F/w): r' = a r^3.
    om = 1.3
    b = np.random.default_rng(1).normal(size=7)
    F = b[0] * x**2 + b[1] * x * v + b[2] * v**2 + b[3] * x**3 + b[4] * x**2 * v + b[5] * x * v**2 + b[6] * v**3
    X, Y = sp.symbols("X Y")
    g = -F.subs({x: X, v: -om * Y}, simultaneous=True) / om
    d = lambda *a: float(sp.diff(g, *a).subs({X: 0, Y: 0}))  # noqa: E731
    a = (d(X, X, Y) + d(Y, Y, Y)) / 16 - d(X, Y) * (d(X, X) + d(Y, Y)) / (16 * om)
    r = oscillator([-(om**2) * x + F], order=3)
    assert r.p1 == pytest.approx(a, rel=1e-12)
    assert r.mu == pytest.approx(0, abs=1e-14) and r.omega == pytest.approx(om, rel=1e-14)
    A, B, C = bifurcation.derivative_tensors([v, -(om**2) * x + F], [x, v])
    assert r.l1 == pytest.approx(bifurcation.first_lyapunov_coefficient(A, B, C).l1, rel=1e-12)


def test_quadratic_cubic_oscillator_frequency_is_nayfeh_effective_nonlinearity():
    # u'' + w^2 u + a2 u^2 + a3 u^3 = 0: w_NL = w + (3 a3/8 - 5 a2^2/(12 w^2)) A^2 / w
    # (Nayfeh, Introduction to Perturbation Techniques, Sec. 4.2; the amplitude of the first harmonic).
    om, a2, a3 = 1.7, 0.8, -0.3
    r = oscillator([-(om**2) * x - a2 * x**2 - a3 * x**3], order=3)
    assert r.p4 == pytest.approx((3 * a3 / 8 - 5 * a2**2 / (12 * om**2)) / om, rel=1e-12)
    assert r.p1 == pytest.approx(0, abs=1e-14)  # conservative: no growth
    # the pitch-like offset of the quadratic term: mean of u = -a2 A^2 / (2 w^2)
    assert r.harmonics(0.01)[0, 0].real == pytest.approx(-a2 * 1e-4 / (2 * om**2), rel=1e-12)


def test_duffing_frequency_converges_at_the_order_of_the_reduction():
    # exact frequency of u'' + u + u^3 = 0 with peak amplitude a: pi sqrt(1 + a^2) / (2 K(m)),
    # m = a^2 / (2 (1 + a^2)); the error of order N is O(a^(N+1)).
    def error(order, A):
        r = oscillator([-x - x**3], order=order)
        a = r.half_peak_to_peak(A)[0]
        return r.frequency(A) - np.pi * np.sqrt(1 + a**2) / (2 * ellipk(a**2 / (2 * (1 + a**2))))

    for order, slope in ((3, 4), (5, 6)):
        ratio = error(order, 0.1) / error(order, 0.05)
        assert np.log2(ratio) == pytest.approx(slope, abs=0.15)


def bautin_with_slow_mode(sigma, c1, c2, kappa, T):
    """z' = lambda z + c1 z|z|^2 + c2 z|z|^4 + z w, w' = -kappa w + |z|^2, in coordinates x = T u.
    On the cycle w = r^2/kappa, so r solves sigma + (Re c1 + 1/kappa) r^2 + Re c2 r^4 = 0 exactly."""
    z, r2 = x + sp.I * y, x**2 + y**2
    dz = sp.expand((sigma + sp.I) * z + c1 * z * r2 + c2 * z * r2**2 + z * w)
    rhs = sp.Matrix([sp.re(dz), sp.im(dz), -kappa * w + r2])
    us = sp.symbols("u1:4", real=True)
    sub = dict(zip((x, y, w), sp.Matrix(T) * sp.Matrix(us)))
    f = sp.Matrix(T).inv() * rhs.xreplace(sub)
    return nf.PolynomialField.from_sympy([sp.expand(e) for e in f], us)


T = [[1, 0.4, 0.2], [-0.3, 1.1, 0.1], [0.5, 0.2, 1]]


def test_bautin_normal_form_with_a_forced_slow_mode_has_its_closed_form_cycle():
    c1, c2, kappa = -0.9 + 0.2j, 0.05 - 0.1j, 2.0
    Ti = np.linalg.inv(np.array(T, float))
    field0 = bautin_with_slow_mode(0, c1, c2, kappa, T)
    assert nf.hopf_normal_form(field0).p1 == pytest.approx((c1.real + 1 / kappa) / (Ti[0, :2] @ Ti[0, :2]), rel=1e-12)
    errors = {3: [], 5: []}
    for sigma in (0.01, 0.02, 0.04):
        ur = np.roots([c2.real, c1.real + 1 / kappa, sigma])
        rr = np.sqrt(min(q.real for q in ur if q.real > 0))
        psi = np.linspace(0, 2 * np.pi, 20001)
        u1 = Ti[0] @ np.vstack([rr * np.cos(psi), rr * np.sin(psi), np.full_like(psi, rr**2 / kappa)])
        field = bautin_with_slow_mode(sigma, c1, c2, kappa, T)
        for order in errors:
            r = nf.hopf_normal_form(field, order=order)
            A = r.steady_amplitude()
            errors[order].append(r.half_peak_to_peak(A)[0] / ((u1.max() - u1.min()) / 2) - 1)
            # the frequency is exact on the invariant circle
            assert r.frequency(A) == pytest.approx(1 + c1.imag * rr**2 + c2.imag * rr**4, abs=4 * rr**6)
    # relative amplitude error O(sigma) at third order and O(sigma^2) at fifth order
    assert np.log2(errors[3][2] / errors[3][1]) == pytest.approx(1, abs=0.1)
    assert np.log2(errors[5][2] / errors[5][1]) == pytest.approx(2, abs=0.1)
    assert abs(errors[5][0]) < 1e-4 < abs(errors[3][0])


def test_fifth_order_quintic_damping_has_the_averaged_coefficient():
    # u'' + u = u' (a u^2 + b u^4) with a = 0: the first nonlinear term is quintic and p5 = b/16
    # (<sin^4 cos^2> = 1/16); with a != 0, p1 = a/8.
    assert oscillator([-x + 0.7 * v * x**4]).p5 == pytest.approx(0.7 / 16, rel=1e-12)
    assert oscillator([-x - 0.4 * v * x**2]).p1 == pytest.approx(-0.4 / 8, rel=1e-12)


def test_rayleigh_oscillator_amplitude_against_long_simulation():
    # x'' + x = 2 sigma x' + 0.5 x^2 + 0.3 x x' - x'^3: quadratic terms in the oscillator's own
    # equation, amplitude from a simulation started on the predicted cycle.
    sigma = 0.02
    acc = -x + 2 * sigma * v + 0.5 * x**2 + 0.3 * x * v - v**3
    rhs = sp.lambdify([x, v], [v, acc])
    r3, r5 = oscillator([acc], order=3), oscillator([acc], order=5)
    A = r5.steady_amplitude()
    t_end = 30 / sigma
    sol = solve_ivp(
        lambda t, s: rhs(*s), (0, t_end), r5.orbit(A)[:, 0], method="DOP853", rtol=1e-11, atol=1e-13, dense_output=True
    )
    xs = sol.sol(np.linspace(t_end - 20, t_end, 100001))[0]
    amp = (xs.max() - xs.min()) / 2
    e3 = r3.half_peak_to_peak(r3.steady_amplitude())[0] / amp - 1
    e5 = r5.half_peak_to_peak(A)[0] / amp - 1
    assert abs(e5) < 1e-3 and abs(e5) < abs(e3) / 5


def test_damped_second_mode_near_two_to_one():
    # u'' + u = eps u v, v'' + 2 zeta W v' + W^2 v = u^2 with W = 2.1: averaging with the exact damped
    # response v = A^2/(2 W^2) + Re(A^2/(2 D) e^{2 i psi}), D = W^2 - 4 + 4 i zeta W, gives
    # p1 = eps Im(1/D)/8 and p4 = -eps (1/(2 W^2) + Re(1/D)/4)/2.
    eps, zeta, W = 0.5, 0.05, 2.1
    r = oscillator([-x + eps * x * y, -(W**2) * y - 2 * zeta * W * w + x**2], states=(x, y, v, w), order=3)
    D = W**2 - 4 + 4j * zeta * W
    assert r.p1 == pytest.approx(eps * (1 / D).imag / 8, rel=1e-10)
    assert r.p4 == pytest.approx(-eps * (1 / (2 * W**2) + (1 / D).real / 4) / 2, rel=1e-10)


@pytest.mark.parametrize("W", [1.02, 2.03, 2.97])
def test_refuses_internal_resonance(W):
    with pytest.raises(nf.ReductionError, match="internal resonance"):
        oscillator([-x + x * y, -(W**2) * y - 0.001 * w + x**2], states=(x, y, v, w))


def test_refusals():
    with pytest.raises(nf.ReductionError, match="Taylor-expand"):
        oscillator([-sp.sin(x) + v**3])
    with pytest.raises(nf.ReductionError, match="substitute numbers"):
        oscillator([-x + sp.Symbol("mu") * v])
    with pytest.raises(nf.ReductionError, match="no oscillatory"):
        oscillator([x - v])
    with pytest.raises(nf.ReductionError, match="not stable"):
        oscillator([-x + x * y, -4.7 * y + 0.1 * w], states=(x, y, v, w))
    with pytest.raises(nf.ReductionError, match="not an equilibrium"):
        oscillator([1 - x])


# --- exact derivatives (hopf_normal_form_tangent) against central finite differences ----------------
# Central differences with the step H along directions of the size of the coefficients err by about
# H^2 |f'''| / 6 ~ 1e-10 (truncation) plus eps |f| / H ~ 1e-11 (rounding) times the conditioning of
# the reduction; a relative tolerance of FD_RTOL = 1e-6 leaves that margin and still catches any
# missing term of the tangent (those are O(1) relative).
H, FD_RTOL = 1e-5, 1e-6


def random_field(seed=3, sigma=0.02):
    """4 states: an oscillator (omega 1, growth sigma) coupled to a damped mode (omega 1.7, zeta 0.1),
    random terms of degrees 2..5 in every equation, and x^2 v damping in v' for a stable cycle."""
    rng = np.random.default_rng(seed)
    exps = sorted(e for d in range(1, 6) for e in itertools.product(range(d + 1), repeat=4) if sum(e) == d)
    E = np.array(exps)
    C = np.where(E.sum(axis=1)[:, None] >= 2, 0.2 * rng.normal(size=(len(E), 4)), 0.0)
    A = np.array([[0, 1, 0, 0], [-1, 2 * sigma, 0.2, 0.1], [0, 0, 0, 1], [0.3, -0.1, -(1.7**2), -2 * 0.1 * 1.7]])
    for r, e in enumerate(exps):
        if sum(e) == 1:
            C[r] = A[:, e.index(1)]
    C[exps.index((2, 1, 0, 0)), 1] -= 1.0
    return nf.PolynomialField(E, C)


def tangent_errors(field, dC, **kw):
    """Relative differences (largest over the directions) between the tangent and central differences
    of every output; also returns the normal form and its tangent."""
    base, tan = nf.hopf_normal_form_tangent(field, dC, **kw)
    A = base.steady_amplitude()
    dA = tan.dsteady_amplitude(base)
    # the discrete maximum over the phase samples is piecewise smooth (a neighbouring sample can take
    # over within +-H): difference the piece of the base point, at the samples of its extremes
    x = base.orbit(A)
    states, top, bottom = np.arange(len(x)), x.argmax(axis=1), x.argmin(axis=1)

    def extremes(orbit):
        return (orbit[states, top] - orbit[states, bottom]) / 2

    assert extremes(x) == pytest.approx(base.half_peak_to_peak(A), rel=1e-15)
    exact = {
        "eigenvalue": tan.deigenvalue,
        "c": tan.dc,
        "scale": tan.dscale,
        "W": tan.dW,
        "radial": tan.dradial,
        "angular": tan.dangular,
        "steady_amplitude": dA,
        "harmonics": tan.dharmonics(base, A, 0.0),
        "half_peak_to_peak": tan.dhalf_peak_to_peak(base, A, dA),
    }
    outputs = {
        "eigenvalue": lambda r: r.eigenvalue,
        "c": lambda r: np.array(r.c),
        "scale": lambda r: r.scale,
        "W": lambda r: r.W,
        "radial": lambda r: r.radial,
        "angular": lambda r: r.angular,
        "steady_amplitude": lambda r: r.steady_amplitude(),
        "harmonics": lambda r: r.harmonics(A),
        "half_peak_to_peak": lambda r: extremes(r.orbit(r.steady_amplitude())),
    }
    errors = dict.fromkeys(outputs, 0.0)
    for t in range(len(dC)):
        plus, minus = (
            nf.hopf_normal_form(nf.PolynomialField(field.exponents, field.coefficients + s * H * dC[t]), **kw)
            for s in (1, -1)
        )
        for key, out in outputs.items():
            fd = (np.asarray(out(plus)) - np.asarray(out(minus))) / (2 * H)
            errors[key] = max(errors[key], np.max(np.abs(exact[key][t] - fd)) / np.max(np.abs(fd)))
    return errors, base, tan


def test_tangent_of_a_random_system_with_a_damped_mode_matches_finite_differences():
    field = random_field()
    linear = field.exponents.sum(axis=1) >= 1
    # every coefficient of degree >= 1 moves, by amounts of the size of the nonlinear ones
    dC = 0.2 * np.random.default_rng(4).normal(size=(4, *field.coefficients.shape)) * linear[:, None]
    errors, base, tan = tangent_errors(field, dC, order=5)
    assert base.mu > 0 and base.p1 < 0 and base.steady_amplitude() is not None
    assert max(errors.values()) < FD_RTOL, errors
    # the tangent is taken at the very normal form hopf_normal_form returns
    plain = nf.hopf_normal_form(field, order=5)
    assert plain.c == base.c and np.array_equal(plain.W, base.W)
    # and keeps its normalisation: |q| = 1, q_index real, so Re(q^H dq) = 0 and Im dq_index = 0
    q, dq = base.W[:, 1], tan.dW[:, :, 1]
    assert np.abs((dq @ np.conj(q)).real).max() < 1e-13 and np.abs(dq[:, 0].imag).max() < 1e-13
    assert tan.dp1 == pytest.approx(tan.dradial[:, 0]) and tan.dmu == pytest.approx(2 * tan.deigenvalue.real)


@pytest.fixture(scope="module")
def aircraft_order5():
    from wingrock.inputs import aircraft
    from wingrock.model import eom
    from wingrock.theory import higher_order

    model = higher_order.AircraftNormalForm(aircraft.parse("data/generic_fighter.txt"), order=5)
    nf31 = model.normal_form(31.0)
    return model, {"order": 5, "index": eom.Y.index(eom.beta), "omega_guess": nf31.omega}


def test_tangent_of_the_aircraft_field_matches_finite_differences(aircraft_order5):
    model, kw = aircraft_order5
    field = model.field(31.0)
    C = field.coefficients
    rng = np.random.default_rng(5)
    # relative random perturbations of the coefficient matrix, and the direction of alpha0 (per degree)
    dalpha = (model.field(31.001).coefficients - model.field(30.999).coefficients) / 0.002
    dC = np.concatenate([C[None] * rng.normal(size=(3, *C.shape)), dalpha[None]])
    errors, base, _ = tangent_errors(field, dC, **kw)
    assert base.steady_amplitude() is not None
    assert max(errors.values()) < FD_RTOL, errors


def test_tangent_refusals():
    field = random_field()
    with pytest.raises(ValueError, match="shape"):
        nf.hopf_normal_form_tangent(field, field.coefficients)
    dC = np.zeros((1, *field.coefficients.shape))
    base, tan = nf.hopf_normal_form_tangent(field, dC)
    assert not np.any(tan.dW) and not np.any(tan.deigenvalue)
    with pytest.raises(ValueError, match="not the normal form"):
        tan.dsteady_amplitude(nf.hopf_normal_form(field, order=3))
    constant = nf.PolynomialField(
        np.vstack([np.zeros((1, 4), int), field.exponents]), np.vstack([np.zeros((1, 4)), field.coefficients])
    )
    dC = np.zeros((1, *constant.coefficients.shape))
    dC[0, 0, 1] = 1.0
    with pytest.raises(nf.ReductionError, match="constant terms"):
        nf.hopf_normal_form_tangent(constant, dC)


def test_the_critical_pair_is_scipys_eigenproblem():
    """One dgeev call for the pair: lambda, its right and left eigenvectors (A q = lambda q, p^H A = lambda p^H) and
    the other eigenvalues, as scipy.linalg.eig gives them, on random matrices and each choice of the pair."""
    import scipy.linalg

    rng = np.random.default_rng(6)
    for _ in range(50):
        A = rng.normal(size=(6, 6))
        lam_all, vl, vr = scipy.linalg.eig(A, left=True, right=True)
        upper = np.flatnonzero(lam_all.imag > 1e-9 * max(1.0, np.abs(lam_all).max()))
        if not len(upper):
            continue
        for guess in (None, *lam_all[upper].imag):
            lam, q, p, others = nf._critical_pair(A, guess)
            expected = (
                upper[np.argmax(lam_all[upper].real)]
                if guess is None
                else upper[np.argmin(np.abs(lam_all[upper] - 1j * guess))]
            )
            assert lam == pytest.approx(lam_all[expected], rel=1e-12)
            np.testing.assert_allclose(A @ q, lam * q, atol=1e-12 * np.abs(A).max() * np.abs(q).max())
            np.testing.assert_allclose(p.conj() @ A, lam * p.conj(), atol=1e-12 * np.abs(A).max() * np.abs(p).max())
            rest = np.delete(lam_all, [expected, np.argmin(np.abs(lam_all - np.conj(lam_all[expected])))])
            np.testing.assert_allclose(np.sort_complex(others), np.sort_complex(rest), rtol=1e-10, atol=1e-12)
