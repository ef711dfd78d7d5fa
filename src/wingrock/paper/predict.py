"""Analytical predictions for one aircraft, and their independent numerical checks.

This is the entry point for a dynamicist with their own aircraft file: :class:`Predictor` gives the
MTS parameters (mu, p1, ..., c2) at any alpha0, the onset angle (root of mu), the steady wing-rock
amplitude and frequency (Eq. 49-50), and two checks that share no algebra with the MTS engine: mu
against twice the real part of the Dutch-roll eigenvalue, and p1 against the first Lyapunov
coefficient of the full nonlinear model at the Hopf point (Kuznetsov's normal-form formula).
"""

from __future__ import annotations

import inspect
import math
from functools import cached_property

import sympy as sp

from wingrock.inputs.aircraft import Aircraft
from wingrock.model import eom
from wingrock.model.linear import Linearisation, first_crossing
from wingrock.model.regime import ROOTS
from wingrock.paper import analytic, bifurcation, mts
from wingrock.paper.parameters import Parameters

__all__ = ["COLUMNS", "sources", "Predictor"]

#: Columns of results/<aircraft>/analysis/<reading>/parameters.csv after alpha0_deg.
COLUMNS = (
    "mu",
    "p1",
    "p2",
    "p3",
    "p4",
    "p5",
    "nu",
    "q1",
    "q2",
    "q3",
    "q4",
    "q5",
    "omega1",
    "Omega",
    "omega2",
    "u1",
    "vartheta",
    "c2",
    "m0",
    "m1",
    "m2",
)


def _lambdified(args, expr) -> str:
    """Source of ``sympy.lambdify(args, expr, "math")``."""
    return inspect.getsource(sp.lambdify(args, expr, "math"))


def sources(cubic: eom.CubicModel, amp: mts.AmplitudeEquations) -> dict:
    """Python sources of the Eq. 8 coefficients in alpha0 (for omega1, Omega: of their squares) and of the
    MTS formulas of :data:`COLUMNS` in them, as :class:`wingrock.paper.parameters.Parameters` takes them."""
    named = cubic.named()
    coefficients = {n: e for n, e in named.items() if "^2" not in n} | {n: named[f"{n}^2"] for n in ROOTS}
    formulas = {n: amp.explicit(getattr(amp, n)) for n in COLUMNS if n not in ROOTS}
    names = sorted({s.name for e in formulas.values() for s in e.free_symbols})
    args = [sp.Symbol(a) for a in names]
    return {
        "coefficients": {n: _lambdified(eom.a0, e) for n, e in coefficients.items()},
        "args": names,
        "formulas": {
            n: _lambdified(args, e.xreplace({s: sp.Symbol(s.name) for s in e.free_symbols}))
            for n, e in formulas.items()
        },
    }


class Predictor(Parameters):
    """MTS predictions of Eqs. 20-60 evaluated with an aircraft's Eq. 8 coefficients."""

    def __init__(
        self,
        ac: Aircraft,
        cubic: eom.CubicModel,
        amp: mts.AmplitudeEquations | None = None,
        generated: dict | None = None,
    ):
        """``amp`` defaults to Eq. 10's amplitude equations; ``generated`` is what :func:`sources` gave for
        ``cubic`` and ``amp`` before (the rule generate_code stores it), used instead of generating it again."""
        self.aircraft, self.cubic = ac, cubic
        super().__init__(generated if generated is not None else sources(cubic, amp or mts.eq10_amplitude_equations()))

    @cached_property
    def linear(self) -> Linearisation:
        """The linearisation of the cubic model (built on first use: its Jacobian is costly)."""
        return Linearisation(self.cubic)

    def onset_mu(self, lo_deg: float | None = None, hi_deg: float | None = None) -> float:
        """alpha0 (deg) where mu changes sign from negative to positive (Sec. IV: the onset)."""
        lo = self.aircraft.validity["alpha0_min"] if lo_deg is None else lo_deg
        hi = self.aircraft.validity["alpha0_max"] if hi_deg is None else hi_deg
        return first_crossing(lambda a: self.parameters(a)["mu"], lo, hi, "mu")

    def steady(self, alpha0_deg: float) -> analytic.Steady:
        """Eq. 49-50 at alpha0."""
        return analytic.steady_state(self.parameters(alpha0_deg))

    def p1_lyapunov(self, alpha0_deg: float) -> float:
        """p1 from Kuznetsov's first Lyapunov coefficient of the full model at alpha0.

        Put in the paper's normalisation (r' = mu/2 r + p1 r^3 for the beta amplitude) by
        :func:`wingrock.paper.bifurcation.p1_from_l1`. Meaningful at the Hopf point.
        """
        full = eom.full_model(self.aircraft).subs(eom.a0, math.radians(alpha0_deg))
        A, B, C = bifurcation.derivative_tensors(list(full), eom.Y)
        hopf = bifurcation.first_lyapunov_coefficient(A, B, C, omega_guess=self.linear.omega1(alpha0_deg))
        return bifurcation.p1_from_l1(hopf, index=eom.Y.index(eom.beta))
