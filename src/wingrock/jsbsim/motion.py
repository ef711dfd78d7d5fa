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

from wingrock.jsbsim.lateral import paper_held
from wingrock.jsbsim.xml_model import AeroModel, motion_state

__all__ = [
    "RTOL",
    "ATOL",
    "DT_S",
    "PaperFrame",
    "simulate",
    "ExtendedFrame",
    "simulate_extended",
    "EXTENDED_RTOL",
    "EXTENDED_ATOL",
]

#: Tolerances of the integration (DOP853) and the spacing of the stored samples (s).
RTOL, ATOL, DT_S = 1e-9, 1e-11, 0.02
#: Tolerances of the extended frame's integration: its tables are evaluated in Python at every step, and
#: JSBSim, which it stands beside, integrates at a fixed 120 Hz.
EXTENDED_RTOL, EXTENDED_ATOL = 1e-7, 1e-9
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
        self.held = paper_held(trim, reference)
        J13 = reference["Ixz"]
        self.J = np.array([[reference["Ixx"], 0.0, J13], [0.0, reference["Iyy"], 0.0], [J13, 0.0, reference["Izz"]]])
        self.Jinv = np.linalg.inv(self.J)
        self.scale = {n: self.qbar * aero.metrics["S"] * aero.metrics[length] for _, n, length in _MOMENTS}
        base = self._state(0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        self.m_trim = self._table_moments(base)[1] if fitted is None else 0.0

    def _state(self, beta, theta, p, q, r, betadot):
        return motion_state(self.a0 + theta, self.V, self.qbar, beta, p, q, r, alphadot=q, betadot=betadot)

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
    out["left_because"] = "|phi| or |theta| reaches 90 deg" if out["left_at_s"] is not None else None
    return out


class ExtendedFrame:
    """The extended frame's nonlinear motion at one trim, at the trim's constant speed V: the states
    y = (beta, alpha, phi, theta, p, q, r) (alpha the angle of attack, theta the Euler pitch angle from the
    horizon), the wind-axis equations of the angles with gravity, the aerodynamic force and moment of the
    tables (about the c.g.), and the other forces and moments (thrust) held at their trim values. Its
    linearisation about the trim is :func:`wingrock.jsbsim.lateral.frame_matrix` with every term, JSBSim's
    own; what it leaves out of JSBSim's motion is the speed and the altitude, which JSBSim lets change."""

    def __init__(self, aero: AeroModel, trim: dict):
        self.aero, self.trim = aero, trim
        self.V = trim["V_fps"]
        self.qbar = 0.5 * trim["rho_slug_ft3"] * self.V**2
        self.m, self.g = trim["mass_slug"], trim["g_eff_fps2"]
        self.held = dict(trim["held"])
        J13 = trim["Ixz"]
        self.J = np.array([[trim["Ixx"], 0.0, J13], [0.0, trim["Iyy"], 0.0], [J13, 0.0, trim["Izz"]]])
        self.Jinv = np.linalg.inv(self.J)
        self.cg = np.array([trim["cg_x_in"], trim["cg_y_in"], trim["cg_z_in"]]) / 12.0
        total_f = np.array([trim[f"fb{c}_total_lbf"] for c in "xyz"])
        aero_f = np.array([trim[f"fb{c}_lbf"] for c in "xyz"])
        total_m = np.array([trim[f"{c}_total_lbfft"] for c in "lmn"])
        aero_m = np.array([trim[f"{c}_aero_lbfft"] for c in "lmn"])
        self.f_other, self.m_other = total_f - aero_f, total_m - aero_m
        self.y0 = np.array([0.0, trim["alpha_rad"], 0.0, trim["theta_rad"], 0.0, 0.0, 0.0])
        self.reads_rates_of_angles = bool({"aero/betadot-rad_sec", "aero/alphadot-rad_sec"} & aero.reads())

    def __call__(self, t, y, betadot=0.0, alphadot=0.0):
        beta, alpha, phi, theta, p, q, r = y
        state = motion_state(alpha, self.V, self.qbar, beta, p, q, r, alphadot=alphadot, betadot=betadot)
        f_aero, m_aero = self.aero.body_loads(state, self.held, self.cg)
        F = np.asarray(f_aero, float) + self.f_other
        M = np.asarray(m_aero, float) + self.m_other
        ca, sa, cb, sb = math.cos(alpha), math.sin(alpha), math.cos(beta), math.sin(beta)
        g = self.g
        # gravity in body axes
        gb = g * np.array([-math.sin(theta), math.cos(theta) * math.sin(phi), math.cos(theta) * math.cos(phi)])
        fs = F / self.m + gb  # specific force with gravity, body axes
        # wind-axis components: side (y_w) and normal (the lift direction's negative, z of the stability axes)
        side = -fs[0] * ca * sb + fs[1] * cb - fs[2] * sa * sb
        normal = -fs[0] * sa + fs[2] * ca
        bdot = side / self.V + p * sa - r * ca
        adot = normal / (self.V * cb) + q - math.tan(beta) * (p * ca + r * sa)
        w = np.array([p, q, r])
        wdot = self.Jinv @ (M - np.cross(w, self.J @ w))
        return np.array(
            [
                bdot,
                adot,
                p + (q * math.sin(phi) + r * math.cos(phi)) * math.tan(theta),
                q * math.cos(phi) - r * math.sin(phi),
                *wdot,
            ]
        )

    def rhs(self, t, y):
        """The right-hand side with beta-dot and alpha-dot in the aerodynamics solved for: two fixed-point
        passes (the tables' rate terms in them are small against 1)."""
        out = self(t, y)
        for _ in range(2 if self.reads_rates_of_angles else 0):
            out = self(t, y, betadot=out[0], alphadot=out[1])
        return out


def simulate_extended(frame: ExtendedFrame, beta0_rad: float, t_end: float) -> dict:
    """The extended frame from its trim with the sideslip ``beta0_rad`` for ``t_end`` seconds (DOP853); stops
    where |phi| or the pitch angle passes 90 deg, or alpha leaves 0-90 deg."""

    def leaves(t, y):
        return min(math.pi / 2 - abs(y[2]), math.pi / 2 - abs(y[3]), y[1], math.pi / 2 - y[1])

    leaves.terminal = True
    y0 = frame.y0.copy()
    y0[0] = beta0_rad
    t_eval = np.arange(0.0, t_end + DT_S / 2, DT_S)
    sol = solve_ivp(
        frame.rhs,
        (0.0, t_end),
        y0,
        method="DOP853",
        t_eval=t_eval,
        rtol=EXTENDED_RTOL,
        atol=EXTENDED_ATOL,
        events=leaves,
    )
    names = ("beta", "alpha", "phi", "theta", "p", "q", "r")
    out = {"t": sol.t, **{n: sol.y[i] for i, n in enumerate(names)}}
    out["left_at_s"] = float(sol.t_events[0][0]) if sol.t_events[0].size else None
    out["left_because"] = None
    if out["left_at_s"] is not None:
        end = sol.y_events[0][0]
        out["left_because"] = (
            f"alpha reaches {math.degrees(end[1]):.0f} deg"
            if min(end[1], math.pi / 2 - end[1]) < 1e-6
            else "|phi| reaches 90 deg"
            if abs(abs(end[2]) - math.pi / 2) < 1e-6
            else f"the pitch angle reaches {math.degrees(end[3]):.0f} deg"
        )
    out["theta"] = out["theta"] - frame.trim["theta_rad"]  # the pitch deviation from the trim, as the paper's
    return out
