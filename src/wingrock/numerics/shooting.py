"""Periodic orbits by shooting: the symmetric cycle at an angle and the asymmetric cycles of a pitchfork.

AUTO, as xpplab runs it, locates a real multiplier through +1 on a branch of periodic orbits (the branch
takes a short step onto it) but gives that orbit no label, so there is no BP to switch from
(``Auto.continue_from(point, "switch")``). The asymmetric cycles born at a symmetry-breaking pitchfork are
followed here instead, by single shooting with the asymmetry prescribed: for each value c of the mean of the
roll over the period, the orbit (x0, T, alpha0) solves

    x(T; x0, alpha0) = x0,   x0[phase] = 0,   (1/T) int_0^T x[mean](t) dt = c,

seven equations in the five free entries of x0, T and alpha0 (least squares; the six periodicity equations
carry one that the flow makes redundant). The symmetric cycle has c = 0 and every c != 0 excludes it, so the
solver cannot fall back onto it; alpha0(c) shows which side of the pitchfork the asymmetric cycles lie on
(below it: a subcritical pitchfork, the cycles unstable), and the multipliers of each, from a central-difference
monodromy matrix, their stability.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import least_squares

__all__ = [
    "RTOL",
    "ATOL",
    "STEP",
    "SETTLE_S",
    "ASYMMETRY_FRACTIONS",
    "ASYMMETRIC_COLUMNS",
    "Orbit",
    "asymmetric_columns",
    "flow",
    "monodromy",
    "settle",
    "symmetric_orbit",
    "asymmetric_orbits",
]

#: Tolerances of every integration over one period (tight: the residuals are differences of such integrations).
RTOL, ATOL = 1e-11, 1e-13
#: Relative step of the central differences of the monodromy matrix.
STEP = 1e-7
#: Time (s) integrated onto the stable cycle before the crossing, for the first guess of the symmetric orbit.
SETTLE_S = 100.0
#: The asymmetric cycles computed: their mean roll as fractions of the roll amplitude at the pitchfork.
ASYMMETRY_FRACTIONS = (0.02, 0.05, 0.1, 0.2)
#: Columns of cubic_asymmetric.csv (:func:`asymmetric_columns`).
ASYMMETRIC_COLUMNS = ("phi_mean", "alpha0_deg", "period", "multiplier_max", "stable")


@dataclass(frozen=True)
class Orbit:
    """A periodic orbit: start state on the section x[phase] = 0, period, alpha0 (deg), the mean of the
    prescribed state over the period and the Floquet multipliers."""

    state: np.ndarray
    period: float
    alpha0_deg: float
    mean: float
    multipliers: np.ndarray


def flow(func, x0, T, alpha0, mean: int):
    """The state after time ``T`` from ``x0`` of dx/dt = func(t, x, [alpha0]) (alpha0 in rad), and the mean of
    state ``mean`` over [0, T]."""
    p = np.array([alpha0])
    n = len(x0)

    def rhs(t, z):
        return np.concatenate([func(t, z[:n], p), z[mean : mean + 1]])

    sol = solve_ivp(rhs, (0.0, T), np.concatenate([x0, [0.0]]), method="DOP853", rtol=RTOL, atol=ATOL)
    return sol.y[:n, -1], sol.y[n, -1] / T


def monodromy(func, x0, T, alpha0, mean: int) -> np.ndarray:
    """The monodromy matrix d x(T) / d x0 by central differences of :func:`flow` (relative step :data:`STEP`)."""
    n = len(x0)
    out = np.empty((n, n))
    for j in range(n):
        h = STEP * max(1.0, abs(x0[j]))
        e = np.zeros(n)
        e[j] = h
        out[:, j] = (flow(func, x0 + e, T, alpha0, mean)[0] - flow(func, x0 - e, T, alpha0, mean)[0]) / (2 * h)
    return out


def settle(func, x0, alpha0_deg: float, t_end: float, phase: int):
    """Integrate from ``x0`` for ``t_end`` and return the state at the last crossing of x[phase] = 0 downwards
    (located by the integrator's event finder) and the time between the last two: a start state and period of the
    attracting cycle at ``alpha0_deg``."""
    p = np.array([math.radians(alpha0_deg)])

    def section(t, x):
        return x[phase]

    section.direction = -1
    sol = solve_ivp(
        lambda t, x: func(t, x, p), (0.0, t_end), x0, method="DOP853", rtol=1e-10, atol=1e-12, events=section
    )
    times, states = sol.t_events[0], sol.y_events[0]
    if len(times) < 2:
        raise ValueError(f"no oscillation at {alpha0_deg} deg to settle on")
    return states[-1], float(times[-1] - times[-2])


def _state(v, phase):
    return np.insert(v, phase, 0.0)


def symmetric_orbit(func, x0, T, alpha0_deg: float, phase: int, mean: int, odd) -> Orbit:
    """The symmetric periodic orbit through the section x[phase] = 0 near (``x0``, ``T``) at ``alpha0_deg``, with
    its multipliers: half a period maps the start onto its mirror image, x(T/2) = R x0 with R = -1 on the ``odd``
    states and +1 on the others (Newton by least squares). The half-period condition excludes the asymmetric
    cycles, which at a pitchfork are as close as the symmetric one. Raises ValueError if it finds the
    equilibrium instead (which satisfies the same equations)."""
    a = math.radians(alpha0_deg)
    mirror = np.ones(len(x0))
    mirror[list(odd)] = -1.0
    free = np.delete(np.asarray(x0, float), phase)

    def residual(v):
        x = _state(v[:-1], phase)
        return flow(func, x, v[-1] / 2, a, mean)[0] - mirror * x

    v = least_squares(residual, np.append(free, T), xtol=1e-14, ftol=1e-14, gtol=1e-14).x
    x = _state(v[:-1], phase)
    if np.abs(x).max() < 1e-6 * np.abs(x0).max():
        raise ValueError(f"the symmetric orbit at {alpha0_deg} deg collapsed onto the equilibrium (a poor guess)")
    c = flow(func, x, v[-1], a, mean)[1]
    return Orbit(x, float(v[-1]), float(alpha0_deg), float(c), np.linalg.eigvals(monodromy(func, x, v[-1], a, mean)))


def asymmetric_orbits(func, symmetric: Orbit, asymmetries, phase: int, mean: int) -> list[Orbit]:
    """The asymmetric cycles of the pitchfork at ``symmetric`` (the symmetric orbit there), one per prescribed mean
    of state ``mean`` in ``asymmetries`` (increasing from 0), each solved from the one before; the first from
    ``symmetric`` with state ``mean`` offset by the first asymmetry."""
    out = []
    x = symmetric.state.copy()
    x[mean] += asymmetries[0]
    guess = np.concatenate([np.delete(x, phase), [symmetric.period, math.radians(symmetric.alpha0_deg)]])
    for c in asymmetries:

        def residual(v, c=c):
            x = _state(v[:-2], phase)
            y, m = flow(func, x, v[-2], v[-1], mean)
            return np.append(y - x, m - c)

        v = least_squares(residual, guess, xtol=1e-14, ftol=1e-14, gtol=1e-14).x
        x, T, alpha = _state(v[:-2], phase), float(v[-2]), float(v[-1])
        mult = np.linalg.eigvals(monodromy(func, x, T, alpha, mean))
        out.append(Orbit(x, T, math.degrees(alpha), float(flow(func, x, T, alpha, mean)[1]), mult))
        guess = v
    return out


def asymmetric_columns(orbits) -> dict[str, list]:
    """The table :data:`ASYMMETRIC_COLUMNS` of ``orbits``: the mean roll (rad), alpha0 (deg), the period (s), the
    largest modulus of the multipliers but the trivial one (the one closest to 1) and whether it is below 1."""
    rows = {c: [] for c in ASYMMETRIC_COLUMNS}
    for o in orbits:
        rest = np.delete(o.multipliers, np.argmin(np.abs(o.multipliers - 1)))
        largest = float(np.abs(rest).max())
        for key, value in zip(ASYMMETRIC_COLUMNS, (o.mean, o.alpha0_deg, o.period, largest, float(largest < 1))):
            rows[key].append(value)
    return rows
