"""The project's own nonlinear simulations of a JSBSim aircraft in the paper's frame: the table model (the
imported functions and tables, interpolated as JSBSim does) and the smooth model (the polynomial fit of
:mod:`wingrock.jsbsim.fit`), in the states y = (beta, phi, theta, p, q, r) of
:func:`wingrock.model.eom.full_model`:

    beta'  = p sin(alpha0) - r cos(alpha0) + (g / V) phi cos(alpha0)       (Eq. 7)
    phi'   = p + (q sin(phi) + r cos(phi)) tan(theta)
    theta' = q cos(phi) - r sin(phi)
    J w'   = (L, M - M_trim, N) - w x J w

with alpha = alpha0 + theta, alpha' = q, the moments about the aerodynamic reference point at the reference
trim's speed, density and Mach number and the trim's controls (the equations of the project's full model,
so that the smooth model's right-hand side is the one :func:`wingrock.model.eom.full_model` derives from the
fitted data file; a test checks the two against each other).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from wingrock.jsbsim.xml_model import AeroModel

__all__ = ["RTOL", "ATOL", "DT_S", "PaperFrame", "simulate"]

#: Tolerances of the integration (DOP853) and the spacing of the stored samples (s).
RTOL, ATOL, DT_S = 1e-9, 1e-11, 0.02
_MOMENTS = (("ROLL", "L", "b"), ("PITCH", "M", "cbar"), ("YAW", "N", "b"))


class PaperFrame:
    """The right-hand side of the paper's frame at one trim, with the moments from the tables (``fitted``
    None) or from a local fit (:func:`wingrock.jsbsim.fit.fit_moments` output)."""

    def __init__(self, aero: AeroModel, trim: dict, reference: dict, fitted: dict | None = None):
        self.aero, self.trim, self.fitted = aero, trim, fitted
        self.a0 = trim["alpha_rad"]
        self.V = reference["V_fps"]
        self.qbar = 0.5 * reference["rho_slug_ft3"] * self.V**2
        self.gV = reference["g_eff_fps2"] / self.V
        self.held = dict(trim["held"])
        if "velocities/mach" in self.held:
            self.held["velocities/mach"] = reference["held"].get("velocities/mach", self.held["velocities/mach"])
        J13 = reference["Ixz"]
        self.J = np.array([[reference["Ixx"], 0.0, J13], [0.0, reference["Iyy"], 0.0], [J13, 0.0, reference["Izz"]]])
        self.Jinv = np.linalg.inv(self.J)
        self.scale = {n: self.qbar * aero.metrics["S"] * aero.metrics[length] for _, n, length in _MOMENTS}
        base = self._state(0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        self.m_trim = self._table_moments(base)[1] if fitted is None else 0.0

    def _state(self, beta, theta, p, q, r, betadot):
        return {
            "alpha": self.a0 + theta,
            "beta": beta,
            "p": p,
            "q": q,
            "r": r,
            "V": self.V,
            "qbar": self.qbar,
            "alphadot": q,
            "betadot": betadot,
        }

    def _table_moments(self, state):
        sums = self.aero.axis_sums(state, self.held)
        return np.array([sums.get(ax, sums.get(alt, 0.0)) for ax, alt, _ in _MOMENTS])

    def _fitted_moments(self, state):
        b2V, c2V = self.aero.metrics["b"] / (2 * self.V), self.aero.metrics["cbar"] / (2 * self.V)
        rates = {
            "p": state["p"] * b2V,
            "r": state["r"] * b2V,
            "q": state["q"] * c2V,
            "betadot": state["betadot"] * b2V,
            "alphadot": state["alphadot"] * c2V,
        }
        da, beta = state["alpha"] - self.a0, state["beta"]
        out = []
        for moment, (_, name, _) in zip(("C_l", "C_m", "C_n"), _MOMENTS):
            total = 0.0
            for part, fit in self.fitted[moment].items():
                value = sum(c * da**n * beta**k for c, _m, n, k in fit["terms"])
                total += value if part == "static" else value * rates[part]
            out.append(total * self.scale[name])
        return np.array(out)

    def __call__(self, t, y):
        beta, phi, theta, p, q, r = y
        betadot = p * math.sin(self.a0) - r * math.cos(self.a0) + self.gV * phi * math.cos(self.a0)
        state = self._state(beta, theta, p, q, r, betadot)
        moments = self._table_moments(state) if self.fitted is None else self._fitted_moments(state)
        moments[1] -= self.m_trim
        w = np.array([p, q, r])
        wdot = self.Jinv @ (moments - np.cross(w, self.J @ w))
        return [
            betadot,
            p + (q * math.sin(phi) + r * math.cos(phi)) * math.tan(theta),
            q * math.cos(phi) - r * math.sin(phi),
            *wdot,
        ]


def simulate(frame: PaperFrame, beta0_rad: float, t_end: float) -> dict:
    """The paper's frame from y = (beta0, 0, ..., 0) for ``t_end`` seconds (DOP853); stops where |phi| or
    |theta| passes 90 deg (the frame's Euler angles end there)."""

    def leaves(t, y):
        return math.pi / 2 - max(abs(y[1]), abs(y[2]))

    leaves.terminal = True
    t_eval = np.arange(0.0, t_end + DT_S / 2, DT_S)
    sol = solve_ivp(
        frame,
        (0.0, t_end),
        [beta0_rad, 0, 0, 0, 0, 0],
        method="DOP853",
        t_eval=t_eval,
        rtol=RTOL,
        atol=ATOL,
        events=leaves,
    )
    names = ("beta", "phi", "theta", "p", "q", "r")
    out = {"t": sol.t, **{n: sol.y[i] for i, n in enumerate(names)}}
    out["left_at_s"] = float(sol.t_events[0][0]) if sol.t_events[0].size else None
    return out
