"""Linear stability of the trim: eigenvalues, the Dutch-roll pair and the onset angle.

The onset of wing rock is the alpha0 at which the Dutch-roll pair of the linearisation crosses the
imaginary axis (a Hopf bifurcation); it is located by root finding on the real part, not read off
a grid.
"""

from __future__ import annotations

import math

import numpy as np
import sympy as sp

from wingrock.model import eom
from wingrock.model.regime import N_SCAN, first_up
from wingrock.model.states import LATERAL_X_INDEX

__all__ = ["crossings", "first_crossing", "dutch_roll", "Linearisation"]


def jacobian_function(cubic: eom.CubicModel):
    """alpha0 (rad) -> 6x6 Jacobian of Eq. 8 at the trim x = 0 (:meth:`wingrock.model.eom.CubicModel.jacobian`)."""
    return sp.lambdify(eom.a0, cubic.jacobian(), "numpy", docstring_limit=0)  # no printed docstring


def crossings(f, lo: float, hi: float, n_scan: int = N_SCAN) -> list[dict]:
    """Every sign change of f on [lo, hi]: a scan of ``n_scan`` points brackets it, brentq refines it
    to 1e-10. ``f`` may return nan where it is undefined (no bracket is taken across a nan).
    Returns [{"alpha0_deg": x, "direction": "up" | "down"}] in increasing x ("up": - to non-negative)."""
    from scipy.optimize import (
        brentq,  # here: steps that use this module without root finding skip importing scipy.optimize
    )

    grid = np.linspace(lo, hi, n_scan)
    values = [f(x) for x in grid]
    out = []
    for a, b, fa, fb in zip(grid, grid[1:], values, values[1:]):
        if not (math.isfinite(fa) and math.isfinite(fb)):
            continue
        if fa < 0 <= fb or fa >= 0 > fb:
            out.append({"alpha0_deg": float(brentq(f, a, b, xtol=1e-10)), "direction": "up" if fa < 0 else "down"})
    return out


def first_crossing(f, lo: float, hi: float, what: str, n_scan: int = N_SCAN) -> float:
    """First x in [lo, hi] where f changes sign from negative to non-negative (:func:`crossings`).
    Raises ValueError naming ``what`` if none."""
    x = first_up(crossings(f, lo, hi, n_scan))
    if x is None:
        raise ValueError(f"{what} does not change sign from - to + in [{lo:g}, {hi:g}] deg")
    return x


def dutch_roll(lateral_eigenvalues: np.ndarray) -> complex:
    """The Dutch-roll eigenvalue (positive imaginary part): the fastest oscillatory lateral root."""
    osc = [lam for lam in lateral_eigenvalues if lam.imag > 1e-9]
    if not osc:
        raise ValueError(f"no oscillatory lateral eigenvalue among {lateral_eigenvalues}")
    return max(osc, key=lambda lam: lam.imag)


class Linearisation:
    """Eigen-analysis of Eq. 8 at any alpha0 (degrees)."""

    def __init__(self, cubic: eom.CubicModel):
        self._J = jacobian_function(cubic)
        lin = cubic.linear()
        self._named = {n: sp.lambdify(eom.a0, e, docstring_limit=0) for n, e in lin.items()}

    def matrix(self, alpha0_deg: float) -> np.ndarray:
        return np.asarray(self._J(math.radians(alpha0_deg)), dtype=float)

    def eigenvalues(self, alpha0_deg: float) -> np.ndarray:
        lam = np.linalg.eigvals(self.matrix(alpha0_deg))
        return lam[np.lexsort((lam.imag, lam.real))]

    def dutch_roll(self, alpha0_deg: float) -> complex:
        J = self.matrix(alpha0_deg)  # its lateral block (beta, phi, beta', phi'), decoupled at linear order
        return dutch_roll(np.linalg.eigvals(J[np.ix_(LATERAL_X_INDEX, LATERAL_X_INDEX)]))

    def coefficient(self, name: str, alpha0_deg: float) -> float:
        return float(self._named[name](math.radians(alpha0_deg)))

    def omega1(self, alpha0_deg: float) -> float:
        """Eq. 8: omega1 = sqrt(coefficient of -beta in the beta equation) (rad/s)."""
        return math.sqrt(self.coefficient("omega1^2", alpha0_deg))

    def Omega(self, alpha0_deg: float) -> float:
        """Eq. 8: Omega = sqrt(coefficient of -theta in the theta equation) (rad/s)."""
        return math.sqrt(self.coefficient("Omega^2", alpha0_deg))

    def onset(self, lo_deg: float, hi_deg: float) -> float:
        """alpha0 (deg) where Re(Dutch roll) changes sign from negative to positive in [lo, hi] (Hopf)."""
        return first_crossing(lambda a: self.dutch_roll(a).real, lo_deg, hi_deg, "Re(Dutch roll)")
