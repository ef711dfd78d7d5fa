"""Beyond the paper (issue 11): exact third-order and higher-order wing-rock theory for an aircraft.

The full model (eom.full_model: Euler's equations, exact kinematics, states eom.Y) is Taylor-expanded
at the trim to the order of the theory (series.taylor, exact in alpha0, once per aircraft) and
reduced by :func:`wingrock.normal_form.hopf_normal_form` at each alpha0 on the Dutch-roll pair.
Order 3 is the exact third order (at the Hopf point its p1 is the first Lyapunov coefficient's, and
mu = 2 Re lambda_DR everywhere); order 5 adds p5, p6 and the A^4 parts of the harmonics. The
amplitude A of the normal form is the beta amplitude to first order; the reported beta_amp and
phi_amp are the half peak-to-peak of the reconstructed orbit, as the continuation measures them.
"""

from __future__ import annotations

import math

import numpy as np
import sympy as sp

from . import eom, error_budget, normal_form, regime, series
from .aircraft import Aircraft
from .linear import dutch_roll
from .predict import Predictor

__all__ = ["ORDERS", "TOLERANCES", "AircraftNormalForm", "history", "normal_forms",
           "order_amplitudes", "theory_summary"]

#: Orders of the theory summarised by :func:`theory_summary` (the paper's MTS is "paper").
ORDERS = {"third_order": 3, "fifth_order": 5}
#: Relative amplitude tolerances of the accuracy ranges: key -> tolerance.
TOLERANCES = {"within_1pct_deg": 0.01, "within_5pct_deg": 0.05}
_LATERAL_Y = [0, 1, 3, 5]   # beta, phi, p, r
_NO_CYCLE = {"limit_cycle": False, "beta_amp": None, "phi_amp": None, "theta_mean": None, "lateral_freq": None}


class AircraftNormalForm:
    """Normal form of the full model of ``ac`` to ``order`` at any alpha0 (deg)."""

    def __init__(self, ac: Aircraft, order: int = normal_form.ORDER):
        self.order = order
        terms = {}
        for i, e in enumerate(eom.full_model(ac)):
            for mon, c in sp.Poly(sp.Add(*series.taylor(e, eom.Y, order)), *eom.Y, expand=False).terms():  # expanded
                terms.setdefault(mon, [0] * len(eom.Y))[i] = c
        mons = sorted(terms)
        self._exponents = np.array(mons, dtype=int)
        self._coefficients = sp.lambdify(eom.a0, sp.Matrix([terms[m] for m in mons]), "numpy", docstring_limit=0)

    def field(self, alpha0_deg: float) -> normal_form.PolynomialField:
        """The Taylor polynomial of the full model at alpha0."""
        return normal_form.PolynomialField(self._exponents,
                                           np.array(self._coefficients(math.radians(alpha0_deg)), dtype=float))

    def normal_form(self, alpha0_deg: float) -> normal_form.NormalForm | None:
        """Reduction on the Dutch-roll pair (A = beta amplitude), None where the engine refuses."""
        field = self.field(alpha0_deg)
        J = field.jacobian()
        try:
            omega_dr = dutch_roll(np.linalg.eigvals(J[np.ix_(_LATERAL_Y, _LATERAL_Y)])).imag
            return normal_form.hopf_normal_form(field, order=self.order, index=eom.Y.index(eom.beta),
                                                omega_guess=omega_dr)
        except (normal_form.ReductionError, ValueError):
            return None

    def steady(self, alpha0_deg: float) -> dict:
        """The keys of the pipeline's ``analytic`` case entry (limit_cycle, beta_amp, phi_amp,
        theta_mean, lateral_freq in rad, rad, rad, rad/s), None values where no stable cycle."""
        nf = self.normal_form(alpha0_deg)
        A = None if nf is None else nf.steady_amplitude()
        if A is None:
            return dict(_NO_CYCLE)
        amp = nf.half_peak_to_peak(A)
        return {"limit_cycle": True, "beta_amp": float(amp[eom.Y.index(eom.beta)]),
                "phi_amp": float(amp[eom.Y.index(eom.phi)]),
                "theta_mean": float(nf.harmonics(A)[eom.Y.index(eom.theta), 0].real),
                "lateral_freq": float(nf.frequency(A))}

    def beta_amplitude(self, alpha0_deg) -> np.ndarray:
        """Predicted beta amplitude over an array of alpha0 (nan where no stable cycle)."""
        out = [self.steady(a)["beta_amp"] for a in np.atleast_1d(alpha0_deg)]
        return np.array([np.nan if b is None else b for b in out])


def history(nf: normal_form.NormalForm, beta0: float, betadot0: float, t, index: int) -> np.ndarray:
    """States (n, len(t)) on the invariant manifold of the Dutch-roll pair from the initial sideslip and its
    rate: the amplitude equation (Eq. 4 of :mod:`wingrock.normal_form`, to ``nf.order``) integrated for A(t),
    its phase psi(t) = psi0 + int omega(A) dt, and every state from the harmonics of W at A(t). The other
    modes' transients (pitch A2, the slow roll mode C) decay and are left out. ``index``: the state beta."""
    from scipy.integrate import solve_ivp

    t = np.asarray(t, dtype=float)
    A0 = math.hypot(beta0, betadot0 / nf.omega)  # the linear amplitude of beta, as the paper's A1(0)
    radial = nf.radial

    def rate(_, A):
        return [nf.mu / 2 * A[0] + sum(c * A[0] ** (2 * k + 1) for k, c in enumerate(radial, 1))]

    sol = solve_ivp(rate, (t[0], t[-1]), [A0], method="DOP853", t_eval=t, rtol=1e-10, atol=1e-12)
    A = np.full(t.size, np.nan)
    A[: sol.t.size] = sol.y[0]  # nan after a blow-up of the truncated equation
    omega = np.array([nf.frequency(a) for a in A])
    psi = np.concatenate([[0.0], np.cumsum(0.5 * (omega[1:] + omega[:-1]) * np.diff(t))])
    # beta = 2 |X_b1| cos(psi + arg X_b1) + ... ; choose psi(0) so that beta(0), beta'(0) are met at first order
    psi += math.atan2(-betadot0 / nf.omega, beta0) - np.angle(nf.harmonics(A0)[index, 1])
    out = np.full((nf.W.shape[0], t.size), np.nan)
    for i in np.flatnonzero(np.isfinite(A)):
        X = nf.harmonics(A[i])
        out[:, i] = X[:, 0].real + 2 * (X[:, 1:] @ np.exp(1j * psi[i] * np.arange(1, nf.order + 1))).real
    return out


def normal_forms(ac: Aircraft) -> dict[str, AircraftNormalForm]:
    """{order key: :class:`AircraftNormalForm`} for each of :data:`ORDERS` (a Taylor expansion each)."""
    return {key: AircraftNormalForm(ac, order) for key, order in ORDERS.items()}


def order_amplitudes(ac: Aircraft, cubic: eom.CubicModel, alpha_deg, predictor: Predictor | None = None,
                     models: dict | None = None) -> dict[str, np.ndarray]:
    """Predicted beta amplitude over ``alpha_deg`` of the paper's MTS ("paper") and of each of :data:`ORDERS`
    (nan where a theory predicts no stable cycle). ``predictor`` and ``models`` (:func:`normal_forms`) are
    built when not given."""
    a = np.asarray(alpha_deg, dtype=float)
    predictor = predictor or Predictor(ac, cubic)
    models = models or normal_forms(ac)
    out = {"paper": np.array([np.nan if not s.limit_cycle else s.beta_amp for s in map(predictor.steady, a)])}
    for key in ORDERS:
        out[key] = models[key].beta_amplitude(a) if len(a) else np.array([])
    return out


def theory_summary(ac: Aircraft, cubic: eom.CubicModel, branch_alpha_deg, branch_beta_amp,
                   hopf_deg: float | None, amplitudes: dict | None = None, predictor: Predictor | None = None,
                   models: dict | None = None) -> dict:
    """``theory`` of summary.json: p1 at the Hopf point (paper's MTS, exact third order, first
    Lyapunov coefficient), the paper's error budget (percent of |p1_exact|, see
    :mod:`wingrock.error_budget`) and, for the paper and each of :data:`ORDERS`, the alpha0 ranges
    over the branch points where the beta amplitude is within each of :data:`TOLERANCES` of the
    continued branch (``amplitudes``: :func:`order_amplitudes` at the branch points; it, ``predictor`` and
    ``models`` are computed when not given). None values where there is no Hopf point or no stable cycle."""
    predictor = predictor or Predictor(ac, cubic)
    models = models or normal_forms(ac)
    a = np.asarray(branch_alpha_deg, dtype=float)
    reference = np.asarray(branch_beta_amp, dtype=float)
    amplitudes = order_amplitudes(ac, cubic, a, predictor, models) if amplitudes is None else amplitudes
    exact, budget, lyapunov = None, None, None
    if hopf_deg is not None:
        nf = models["third_order"].normal_form(hopf_deg)
        exact = None if nf is None else nf.p1
        lyapunov = predictor.p1_lyapunov(hopf_deg)
        budget = error_budget.error_budget(error_budget.ingredients(cubic, hopf_deg))["pieces_percent"]
    out = {"p1_hopf": {"paper_mts": None if hopf_deg is None else predictor.parameters(hopf_deg)["p1"],
                       "exact": exact, "lyapunov": lyapunov},
           "error_budget": budget}
    with np.errstate(invalid="ignore"):
        for key, amp in amplitudes.items():
            error = np.abs(amp / reference - 1)
            out[key] = {name: regime.longest_run(a, error <= tol) for name, tol in TOLERANCES.items()}
    return out
