"""Sampled equilibrium branches of r' = (s/2) r + b r^3, the data of the bifurcation diagrams (Figs. 2-3).

The same equation is the reduced lateral system (s = mu, b = p1; Eqs. 48-49, Fig. 3) and the slow roll
mode (s = vartheta, b = c2/8; Eq. 37, Fig. 2). Its equilibria and their eigenvalues are derived
symbolically in :func:`wingrock.paper.bifurcation.pitchfork_equilibria`; this module evaluates them on a grid
with numpy only, so that the figure notebooks do not import sympy.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wingrock.paper.analytic import cycle_amplitude

__all__ = ["Branch", "branches"]


@dataclass(frozen=True)
class Branch:
    """Sampled equilibrium branch for a bifurcation diagram (Figs. 2-3)."""

    name: str
    parameter: np.ndarray
    amplitude: np.ndarray
    stable: np.ndarray


def branches(b: float, parameter) -> list[Branch]:
    """Fig. 3 data (b = p1, parameter mu) or Fig. 2 data (b = c2/8, parameter vartheta):
    the trivial branch and the limit-cycle branch sqrt(-s/(2b)) where it exists (Eq. 49), with the
    stability of each sample from the eigenvalues of :func:`wingrock.paper.bifurcation.pitchfork_equilibria`
    (s/2 on r = 0, -s on the cycle)."""
    s = np.asarray(parameter, dtype=float)
    trivial = Branch("trivial", s, np.zeros_like(s), s < 0)
    on = -s / (2 * b) >= 0
    cycle = Branch("limit cycle", s[on], cycle_amplitude(s[on], b), s[on] > 0)
    return [trivial, cycle]
