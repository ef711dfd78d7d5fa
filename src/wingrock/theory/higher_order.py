"""Beyond the paper: exact third-order and higher-order wing-rock theory for an aircraft.

The full model (:func:`wingrock.model.eom.full_model`: Euler's equations, exact kinematics, states
:data:`wingrock.model.eom.Y`) is Taylor-expanded at the trim to the highest order of the theory, exact in
alpha0, once per aircraft (:class:`wingrock.model.parametric.ParametricModel`), and reduced by :func:`wingrock.reduction.normal_form.hopf_normal_form`
at each alpha0 on the Dutch-roll pair, the expansion truncated to each order. Order 3 is the exact third
order (at the Hopf point its p1 is the first Lyapunov coefficient's, and mu = 2 Re lambda_DR everywhere);
order 5 adds p5, p6 and the A^4 parts of the harmonics, and so on. The amplitude A of the normal form is the
beta amplitude to first order; the reported beta_amp and phi_amp are the half peak-to-peak of the
reconstructed orbit, as the continuation measures them.

The amplitude series. The cycles are the roots u = A^2 of F(u) = mu/2 + p1 u + p5 u^2 + p7 u^3 + ...; the
series in u has a finite radius of convergence u_c, estimated from the coefficients by the root test
(:func:`convergence_radius`). Where the branch's A^2 exceeds u_c no truncation converges; below it the
truncations converge, slowly near it. :data:`BEST` is the order used by default for the predictions at the
simulated angles: the highest order, the one accurate over the whole branch of the paper's aircraft. A Pade
approximant of F in u (:data:`RESUMMATION`) is tabulated beside the truncations.

A subcritical Hopf point (p1 > 0) has from the fifth order on a fold of cycles where the unstable small
cycle meets the large stable one (:func:`fold`); :func:`cycles` gives both.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

from wingrock.inputs.aircraft import Aircraft
from wingrock.model import eom, parametric, regime
from wingrock.model.linear import dutch_roll
from wingrock.model.states import LATERAL_Y_INDEX
from wingrock.paper import error_budget
from wingrock.paper.predict import Predictor
from wingrock.reduction import normal_form

# the orders, the best one, the resummation and the accuracy tolerances (defined where the outputs can read them
# without importing this module)
from wingrock.reduction.orders import BEST, ORDERS, RESUMMATION, TOLERANCES, pade_degrees

__all__ = [
    "ORDERS",
    "BEST",
    "RESUMMATION",
    "TOLERANCES",
    "CONVERGENCE_FIRST_TERM",
    "AircraftNormalForm",
    "history",
    "normal_forms",
    "convergence_radius",
    "cycles",
    "pade_cycles",
    "fold",
    "order_amplitudes",
    "branch_legs",
    "radius_along",
    "convergence",
    "theory_summary",
]

#: The root test uses the coefficients of u^k from this k on (orders 2k + 1 >= 7): the first ones carry
#: the aircraft's low-order physics rather than the growth of the series (p5 nearly vanishes on the paper's
#: aircraft).
CONVERGENCE_FIRST_TERM = 3
_NO_CYCLE = {"limit_cycle": False, "beta_amp": None, "phi_amp": None, "theta_mean": None, "lateral_freq": None}


class AircraftNormalForm:
    """Normal form of the full model of ``ac`` to ``order`` at any alpha0 (deg).

    ``model``: a :class:`wingrock.model.parametric.ParametricModel` of ``ac`` of at least ``order``, truncated to
    ``order`` (one expansion shared between orders, array arithmetic per alpha0). Without it the full model is
    Taylor-expanded here with sympy (:func:`wingrock.model.series.taylor`, exact in alpha0), an independent route to the same
    polynomial."""

    def __init__(self, ac: Aircraft, order: int = normal_form.ORDER, model: parametric.ParametricModel | None = None):
        self.order = order
        #: Why :meth:`normal_form` last returned None (the engine's own words), None after a reduction.
        self.refusal: str | None = None
        self.model = model
        if model is not None:
            if model.order < order:
                raise ValueError(f"the model's order {model.order} is below {order}")
            self._keep = np.flatnonzero(model.exponents.sum(axis=1) <= order)
            return
        import sympy as sp

        from wingrock.model import series

        terms = {}
        for i, e in enumerate(eom.full_model(ac)):
            for mon, c in sp.Poly(sp.Add(*series.taylor(e, eom.Y, order)), *eom.Y, expand=False).terms():  # expanded
                terms.setdefault(mon, [0] * len(eom.Y))[i] = c
        mons = sorted(terms)
        self._exponents = np.array(mons, dtype=int)
        self._coefficients = sp.lambdify(eom.a0, sp.Matrix([terms[m] for m in mons]), "numpy", docstring_limit=0)

    def field(self, alpha0_deg: float) -> normal_form.PolynomialField:
        """The Taylor polynomial of the full model at alpha0 (to :attr:`order`)."""
        if self.model is not None:
            return normal_form.PolynomialField(
                self.model.exponents[self._keep],
                self.model.coefficients(math.radians(alpha0_deg), monomials=self._keep),
            )
        return normal_form.PolynomialField(
            self._exponents, np.array(self._coefficients(math.radians(alpha0_deg)), dtype=float)
        )

    def normal_form(self, alpha0_deg: float) -> normal_form.NormalForm | None:
        """Reduction on the Dutch-roll pair (A = beta amplitude), None where the engine refuses (the reason in
        :attr:`refusal`)."""
        field = self.field(alpha0_deg)
        J = field.jacobian()
        self.refusal = None
        try:
            omega_dr = dutch_roll(np.linalg.eigvals(J[np.ix_(LATERAL_Y_INDEX, LATERAL_Y_INDEX)])).imag
            return normal_form.hopf_normal_form(
                field, order=self.order, index=eom.Y.index(eom.beta), omega_guess=omega_dr
            )
        except (normal_form.ReductionError, ValueError, np.linalg.LinAlgError) as err:
            self.refusal = str(err)
            return None

    def steady(self, alpha0_deg: float) -> dict:
        """The keys of the pipeline's ``analytic`` case entry (limit_cycle, beta_amp, phi_amp,
        theta_mean, lateral_freq in rad, rad, rad, rad/s), None values where no stable cycle is born at
        the onset (:meth:`wingrock.reduction.normal_form.NormalForm.steady_amplitude`)."""
        nf = self.normal_form(alpha0_deg)
        A = None if nf is None else nf.steady_amplitude()
        return dict(_NO_CYCLE) if A is None else _cycle_entry(nf, A)

    def beta_amplitude(self, alpha0_deg, legs=None, finder=None) -> np.ndarray:
        """Predicted beta amplitude over an array of alpha0: the cycle number ``legs`` (0: the one born at
        the Hopf point, 1: the one past a fold; default 0) of ``finder`` (default :func:`cycles`; or
        :func:`pade_cycles`), nan where there is none."""
        finder = finder or cycles
        a = np.atleast_1d(np.asarray(alpha0_deg, dtype=float))
        legs = np.zeros(a.size, dtype=int) if legs is None else np.asarray(legs, dtype=int)
        out = np.full(a.size, np.nan)
        for i, (x, leg) in enumerate(zip(a, legs)):
            nf = self.normal_form(x)
            found = [] if nf is None else finder(nf)
            if leg < len(found):
                out[i] = nf.half_peak_to_peak(found[leg][0])[eom.Y.index(eom.beta)]
        return out


def _cycle_entry(nf: normal_form.NormalForm, A: float) -> dict:
    amp = nf.half_peak_to_peak(A)
    return {
        "limit_cycle": True,
        "beta_amp": float(amp[eom.Y.index(eom.beta)]),
        "phi_amp": float(amp[eom.Y.index(eom.phi)]),
        "theta_mean": float(nf.harmonics(A)[eom.Y.index(eom.theta), 0].real),
        "lateral_freq": float(nf.frequency(A)),
    }


def _amplitude_polynomial(nf: normal_form.NormalForm) -> np.polynomial.Polynomial:
    """F(u) = mu/2 + p1 u + p5 u^2 + ... (dA/dt = A F(A^2))."""
    return np.polynomial.Polynomial([nf.mu / 2, *nf.radial])


def _first_roots(Fprime, roots) -> list[tuple[float, bool]]:
    """The cycle born at the Hopf point and the one past its fold: the first two positive real ``roots``
    u of F (those within 1e-9 |u| of the real axis) as (A, stable), stable where F'(u) < 0."""
    u = sorted(r.real for r in roots if abs(r.imag) <= 1e-9 * abs(r) and r.real > 0)
    return [(math.sqrt(x), bool(Fprime(x) < 0)) for x in u[:2]]


def cycles(nf: normal_form.NormalForm) -> list[tuple[float, bool]]:
    """The cycles of the truncated amplitude equation on the branch of the Hopf point, as (A, stable):
    above a supercritical onset (mu > 0, p1 < 0) the stable cycle; below a subcritical one (mu < 0, p1 > 0)
    the unstable cycle and, where the truncation has it, the stable cycle past the fold of cycles; above a
    subcritical onset the large stable cycle. Empty elsewhere."""
    if nf.p1 < 0 and nf.mu <= 0:
        return []
    F = _amplitude_polynomial(nf)
    found = _first_roots(F.deriv(), F.roots())
    if nf.p1 < 0:
        return found[:1] if found and found[0][1] else []
    if nf.mu > 0:  # subcritical, above the onset: only a large stable cycle can exist (F(0) > 0)
        return [c for c in found if c[1]][:1]
    return found if found and not found[0][1] else []


def pade_cycles(nf: normal_form.NormalForm) -> list[tuple[float, bool]]:
    """:func:`cycles` of the Pade approximant [L/M] of F in u (:func:`wingrock.reduction.orders.pade_degrees`
    of the reduction's order): the roots of its numerator before the first positive pole."""
    from scipy.interpolate import pade

    c = np.array([nf.mu / 2, *nf.radial])  # the K + 1 = L + M + 1 coefficients the approximant matches
    M = pade_degrees(nf.order)[1]
    try:
        with np.errstate(all="ignore"):
            p, q = pade(c, M)  # numerator degree len(c) - 1 - M = L
    except (np.linalg.LinAlgError, ValueError):
        return []
    num, den = np.polynomial.Polynomial(p.coeffs[::-1]), np.polynomial.Polynomial(q.coeffs[::-1])
    poles = [r.real for r in den.roots() if abs(r.imag) <= 1e-9 * abs(r) and r.real > 0]
    barrier = min(poles, default=math.inf)
    # at a root of the numerator F' = num' / den
    found = [
        (A, stable) for A, stable in _first_roots(lambda u: num.deriv()(u) / den(u), num.roots()) if A * A < barrier
    ]
    if nf.p1 < 0:
        return found[:1] if found and found[0][1] and nf.mu > 0 else []
    if nf.mu > 0:
        return [c for c in found if c[1]][:1]
    return found if found and not found[0][1] else []


def convergence_radius(radial, first: int = CONVERGENCE_FIRST_TERM) -> float | None:
    """Radius of convergence in A of the amplitude series sum_k radial[k-1] u^k (u = A^2), by the root test
    over the coefficients computed: log|p_k| = a + k log(1/u_c) fitted by least squares over k >= ``first``
    (the Cauchy-Hadamard limit of |p_k|^(-1/k), with the constant a that a single coefficient would leave in
    it); A_c = sqrt(u_c). None with fewer than two coefficients or where they do not grow (no finite radius
    seen)."""
    p = np.asarray(radial, dtype=float)
    k = np.arange(1, p.size + 1)
    keep = (k >= first) & (p != 0)
    if keep.sum() < 2:
        return None
    slope = np.polyfit(k[keep], np.log(np.abs(p[keep])), 1)[0]
    return None if slope <= 0 else float(math.exp(-slope / 2))


def fold(model: AircraftNormalForm, hopf_deg: float, limit_deg: float, steps: int = 60) -> float | None:
    """The fold of cycles of a subcritical onset for one order: the alpha0 between the Hopf point and
    ``limit_deg`` (the end of the validity range on the branch's side) where the unstable cycle of
    :func:`cycles` meets the stable one, i.e. where max F over (0, u*] (u* the first maximum of F) crosses
    zero; None for a supercritical onset, below the fifth order, or without a crossing."""
    if model.order < 5:
        return None

    def height(a):
        nf = model.normal_form(a)
        if nf is None or nf.p1 <= 0:
            return math.nan
        F = _amplitude_polynomial(nf)
        crit = sorted(r.real for r in F.deriv().roots() if abs(r.imag) <= 1e-9 * abs(r) and r.real > 0)
        return math.nan if not crit else float(F(crit[0]))

    grid = np.linspace(hopf_deg, limit_deg, steps + 1)[1:]
    before = hopf_deg
    for a in grid:
        h = height(a)
        if not math.isfinite(h):
            return None
        if h < 0:
            # past the fold within the first step (near a Bautin point): the bracket starts at the Hopf point,
            # where F = p1 u + p5 u^2 + ... has its positive maximum
            if before == hopf_deg and not height(hopf_deg) > 0:
                return None
            return brentq(height, before, a, xtol=1e-8)
        before = a
    return None


def history(
    nf: normal_form.NormalForm, beta0: float, betadot0: float, t, index: int, *, rtol: float, atol: float
) -> np.ndarray:
    """States (n, len(t)) on the invariant manifold of the Dutch-roll pair from the initial sideslip and its
    rate: the amplitude equation (Eq. 4 of :mod:`wingrock.reduction.normal_form`, to ``nf.order``) integrated for A(t),
    its phase psi(t) = psi0 + int omega(A) dt, and every state from the harmonics of W at A(t). The other
    modes' transients (pitch A2, the slow roll mode C) decay and are left out. ``index``: the state beta; ``rtol``,
    ``atol``: DOP853's tolerances (the pipeline passes the simulations', config key ``simulation``)."""
    from scipy.integrate import cumulative_trapezoid, solve_ivp

    t = np.asarray(t, dtype=float)
    A0 = math.hypot(beta0, betadot0 / nf.omega)  # the linear amplitude of beta, as the paper's A1(0)
    radial = nf.radial

    def rate(_, A):
        return [nf.mu / 2 * A[0] + sum(c * A[0] ** (2 * k + 1) for k, c in enumerate(radial, 1))]

    sol = solve_ivp(rate, (t[0], t[-1]), [A0], method="DOP853", t_eval=t, rtol=rtol, atol=atol)
    A = np.full(t.size, np.nan)
    A[: sol.t.size] = sol.y[0]  # nan after a blow-up of the truncated equation
    omega = np.array([nf.frequency(a) for a in A])
    psi = cumulative_trapezoid(omega, t, initial=0)
    # beta = 2 |X_b1| cos(psi + arg X_b1) + ... ; choose psi(0) so that beta(0), beta'(0) are met at first order
    psi += math.atan2(-betadot0 / nf.omega, beta0) - np.angle(nf.harmonics(A0)[index, 1])
    out = np.full((nf.W.shape[0], t.size), np.nan)
    for i in np.flatnonzero(np.isfinite(A)):
        X = nf.harmonics(A[i])
        out[:, i] = X[:, 0].real + 2 * (X[:, 1:] @ np.exp(1j * psi[i] * np.arange(1, nf.order + 1))).real
    return out


def normal_forms(ac: Aircraft, model: parametric.ParametricModel | None = None) -> dict[str, AircraftNormalForm]:
    """{order key: :class:`AircraftNormalForm`} for each of :data:`ORDERS`, all truncations of one Taylor
    expansion (``model``, derived to the highest order when not given)."""
    model = model or parametric.ParametricModel.derive(ac, max(ORDERS.values()))
    return {key: AircraftNormalForm(ac, order, model) for key, order in ORDERS.items()}


def branch_legs(branch_alpha_deg) -> np.ndarray:
    """For each point of a branch (in the order continued from the Hopf point) the number of turns in alpha0
    (folds of cycles) before it: 0 from the Hopf point to the first fold, 1 from there to the next. The theory
    predicts legs 0 and 1 (:func:`cycles`)."""
    a = np.asarray(branch_alpha_deg, dtype=float)
    step = np.sign(np.diff(a))
    legs = np.zeros(a.size, dtype=int)
    last, count = 0.0, 0
    for i, s in enumerate(step):
        if s != 0:
            count += int(last != 0 and s != last)
            last = s
        legs[i + 1] = count
    return legs


def order_amplitudes(alpha_deg, predictor: Predictor, models: dict, legs=None) -> dict[str, np.ndarray]:
    """Predicted beta amplitude over ``alpha_deg`` of the paper's MTS ("paper", ``predictor``), of each of
    :data:`ORDERS` and of :data:`RESUMMATION` (``models``: :func:`normal_forms`; nan where a theory predicts no
    cycle there). ``legs`` (:func:`branch_legs`, default all 0) selects the cycle born at the Hopf point or the one
    past the fold."""
    a = np.asarray(alpha_deg, dtype=float)
    legs = np.zeros(a.size, dtype=int) if legs is None else np.asarray(legs, dtype=int)
    out = {
        "paper": np.array(
            [np.nan if not s.limit_cycle or leg else s.beta_amp for s, leg in zip(map(predictor.steady, a), legs)]
        )
    }
    for key in ORDERS:
        out[key] = models[key].beta_amplitude(a, legs) if len(a) else np.array([])
    for key, order in RESUMMATION.items():
        model = next(m for m in models.values() if m.order == order)
        out[key] = model.beta_amplitude(a, legs, finder=pade_cycles) if len(a) else np.array([])
    return out


def radius_along(model: AircraftNormalForm, alpha_deg) -> np.ndarray:
    """:func:`convergence_radius` (in A) of ``model``'s amplitude series at each alpha0 (nan where none)."""
    out = []
    for x in np.atleast_1d(alpha_deg):
        nf = model.normal_form(float(x))
        r = None if nf is None else convergence_radius(nf.radial)
        out.append(np.nan if r is None else r)
    return np.array(out)


def convergence(model: AircraftNormalForm, branch_alpha_deg, legs=None) -> dict:
    """``theory.convergence`` of summary.json: the root-test radius A_c of ``model``'s amplitude series and
    the amplitude A of its cycle at each branch point, and the first alpha0 along the branch (from the Hopf
    point) where A >= A_c, beyond which no truncation converges (None: A < A_c on the whole branch)."""
    a = np.asarray(branch_alpha_deg, dtype=float)
    legs = np.zeros(a.size, dtype=int) if legs is None else np.asarray(legs, dtype=int)
    radius, amplitude = np.full(a.size, np.nan), np.full(a.size, np.nan)
    for i, (x, leg) in enumerate(zip(a, legs)):
        nf = model.normal_form(x)
        if nf is None:
            continue
        r = convergence_radius(nf.radial)
        radius[i] = np.nan if r is None else r
        found = cycles(nf)
        amplitude[i] = found[leg][0] if leg < len(found) else np.nan
    beyond = np.flatnonzero(amplitude >= radius)
    ratio = amplitude / radius
    finite = np.isfinite(ratio)
    return {
        "order": model.order,
        "method": f"root test, least squares over u^k, k >= {CONVERGENCE_FIRST_TERM}",
        "radius_beta_amp": radius,
        "amplitude": amplitude,
        "limit_deg": float(a[beyond[0]]) if len(beyond) else None,
        "max_amplitude_over_radius": float(ratio[finite].max()) if finite.any() else None,
        "radius_min": float(np.nanmin(radius)) if np.isfinite(radius).any() else None,
        "radius_max": float(np.nanmax(radius)) if np.isfinite(radius).any() else None,
    }


def theory_summary(
    ac: Aircraft,
    cubic: eom.CubicModel,
    branch_alpha_deg,
    branch_beta_amp,
    hopf_deg: float | None,
    amplitudes: dict | None = None,
    predictor: Predictor | None = None,
    models: dict | None = None,
    legs=None,
    fold_limit_deg: float | None = None,
    continuation_fold_deg: float | None = None,
) -> dict:
    """``theory`` of summary.json: p1 at the Hopf point (paper's MTS, exact third order, first
    Lyapunov coefficient), the paper's error budget (percent of |p1_exact|, see
    :mod:`wingrock.paper.error_budget`), for the paper, each of :data:`ORDERS` and :data:`RESUMMATION` the alpha0
    ranges over the branch points where the beta amplitude is within each of :data:`TOLERANCES` of the
    continued branch (``amplitudes``: :func:`order_amplitudes` at the branch points, for ``legs``; it,
    ``predictor`` and ``models`` are computed when not given), ``best_order`` (:data:`BEST`), ``convergence``
    (:func:`convergence` of the highest order without the per-point arrays) and ``fold`` (for a subcritical
    onset: each order's fold of cycles between the Hopf point and ``fold_limit_deg`` beside the continuation's
    ``continuation_fold_deg``; None otherwise). None values where there is no Hopf point or no cycle."""
    predictor = predictor or Predictor(ac, cubic)
    models = models or normal_forms(ac)
    a = np.asarray(branch_alpha_deg, dtype=float)
    reference = np.asarray(branch_beta_amp, dtype=float)
    amplitudes = order_amplitudes(a, predictor, models, legs) if amplitudes is None else amplitudes
    exact, budget, lyapunov, fold_entry = None, None, None, None
    if hopf_deg is not None:
        nf = models["third_order"].normal_form(hopf_deg)
        exact = None if nf is None else nf.p1
        lyapunov = predictor.p1_lyapunov(hopf_deg)
        budget = error_budget.error_budget(error_budget.ingredients(cubic, hopf_deg))["pieces_percent"]
        if exact is not None and exact > 0 and fold_limit_deg is not None:
            predicted = {key: fold(m, hopf_deg, fold_limit_deg) for key, m in models.items()}
            fold_entry = {
                "predicted_deg": predicted,
                "continuation_deg": continuation_fold_deg,
                "difference_deg": {
                    k: None if v is None or continuation_fold_deg is None else v - continuation_fold_deg
                    for k, v in predicted.items()
                },
            }
    out = {
        "p1_hopf": {
            "paper_mts": None if hopf_deg is None else predictor.parameters(hopf_deg)["p1"],
            "exact": exact,
            "lyapunov": lyapunov,
        },
        "error_budget": budget,
        "best_order": BEST,
    }
    with np.errstate(invalid="ignore", divide="ignore"):
        for key, amp in amplitudes.items():
            error = np.abs(amp / reference - 1)
            out[key] = {name: _sorted(regime.longest_run(a, error <= tol)) for name, tol in TOLERANCES.items()}
    top = max(models.values(), key=lambda m: m.order)
    conv = convergence(top, a, legs) if len(a) else None
    out["convergence"] = (
        None if conv is None else {k: v for k, v in conv.items() if k not in ("radius_beta_amp", "amplitude")}
    )
    out["fold"] = fold_entry
    return out


def _sorted(pair):
    return None if pair is None else sorted(pair)
