"""The MTS parameters at any alpha0, evaluated without sympy (Eqs. 8, 20-60).

:class:`Parameters` evaluates the Eq. 8 coefficients as functions of alpha0 and the MTS formulas in them
from their Python source: the functions ``sympy.lambdify(..., "math")`` generates, run in the namespace
lambdify gives them, so that they compute bit for bit what the lambdified functions compute.
:class:`wingrock.paper.predict.Predictor` generates the sources from the symbolic model and evaluates through
this class; rule ``generate_code`` stores them (``Parameters.sources``) so that a simulation job gets the
same numbers without importing sympy.
"""

from __future__ import annotations

import builtins
import math

from wingrock.model.regime import ROOTS, frequency

__all__ = ["NAMESPACE", "Parameters"]

#: The globals of a function lambdify generates for module "math" (its translations included).
NAMESPACE = {
    **{n: getattr(math, n) for n in dir(math) if not n.startswith("_")},
    "E": math.e,
    "Abs": abs,
    "ceiling": math.ceil,
    "ln": math.log,
    "builtins": builtins,
    "range": range,
}


def _function(source: str):
    """The one function that ``source`` defines, with :data:`NAMESPACE` as its globals."""
    namespace = dict(NAMESPACE)
    exec(compile(source, "<wingrock.paper.parameters>", "exec"), namespace)
    (func,) = (v for k, v in namespace.items() if k not in NAMESPACE and callable(v))
    return func


class Parameters:
    """MTS parameters from ``sources``: {"coefficients": {name: source of f(alpha0 in rad)} (for
    :data:`ROOTS`, of their square), "formulas": {name: source of f(*args)}, "args": [coefficient
    names]}."""

    def __init__(self, sources: dict):
        self.sources = sources
        self._coefficients = {n: _function(s) for n, s in sources["coefficients"].items()}
        self._formulas = {n: _function(s) for n, s in sources["formulas"].items()}
        self._args = list(sources["args"])

    def coefficients(self, alpha0_deg: float) -> dict[str, float]:
        """Eq. 8 coefficients under their paper names at alpha0."""
        a = math.radians(alpha0_deg)
        out = {n: f(a) for n, f in self._coefficients.items()}
        return out | {n: frequency(out[n]) for n in ROOTS}

    def parameters(self, alpha0_deg: float) -> dict[str, float]:
        """mu, p1..p5, nu, q1..q5, omega1, Omega, omega2, u1, vartheta, c2, m0..m2 and kappa1."""
        c = self.coefficients(alpha0_deg)
        args = [c[a] for a in self._args]
        out = {n: float(f(*args)) for n, f in self._formulas.items()}
        out.update(omega1=c["omega1"], Omega=c["Omega"], kappa1=c["kappa1"])
        return out

    def parameters_or_none(self, alpha0_deg: float) -> dict[str, float] | None:
        """:meth:`parameters`, or None where they do not exist (omega1^2 or Omega^2 <= 0: no oscillation)."""
        try:
            par = self.parameters(alpha0_deg)
        except (ValueError, ZeroDivisionError):
            return None
        return par if par["omega1"] > 0 and par["Omega"] > 0 else None
