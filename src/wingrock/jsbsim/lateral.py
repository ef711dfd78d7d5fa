"""The linear lateral motion of a trimmed JSBSim aircraft in the project's two frames, and the onset budget.

Both frames take the aerodynamics from the imported functions and tables
(:mod:`wingrock.jsbsim.xml_model`), their slopes at the trim by central differences, and the mass and
inertia JSBSim computes at run time. In (beta, p, r, phi), with J the lateral inertia matrix
[[Ixx, Ixz], [Ixz, Izz]] (JSBSim's sign of Ixz):

    beta' = Y / (m V) + p sin(alpha0) - r cos(alpha0) + (g / V) cos(theta0) phi

where g is the specific force that holds the trimmed aircraft up (the trim's total non-gravitational force
over its mass: gravity less the centrifugal acceleration of JSBSim's rotating Earth).
    J (p', r') = (L, N)
    phi' = p + r tan(theta0)   (Eq. 7's frame: phi' = p)

The **paper's frame** (Eq. 7) has no side force (Y = 0), one flight condition (the speed, density and
Mach number of a reference trim, theta0 = alpha0 as in level flight), the moments about the
aerodynamic reference point and phi' = p. The **extended frame** adds, each switched on by its name in
:data:`TERMS`:

* ``side_force``: the aerodynamic side force of the tables (CY in beta, p, r and beta-dot);
* ``axial_force``: the body-axis y component of the wind-axis drag at sideslip, -D0 beta, which in level
  flight equals the lateral component of the trim's thrust in wind axes (-T cos(alpha0) beta);
* ``flight_condition``: each trim's own V, density, Mach number and theta0 (its flight-path angle);
* ``moment_transfer``: the moments about the centre of gravity, r x F from the aerodynamic reference point;
* ``euler_kinematics``: the bank angle of the Euler angles, phi' = p + r tan(theta0), on which gravity's
  lateral component depends; Eq. 7's frame rotates about the trim's body axes, phi' = p (the project's
  :func:`wingrock.model.eom.full_model` to first order).

With all five the frame is JSBSim's own six-degree-of-freedom motion linearised about the trim
(symmetric trims decouple the lateral from the longitudinal motion), so its Dutch-roll eigenvalue is
JSBSim's. The onset budget splits the shift of the onset between the frames into Shapley shares of the
five terms, which add up to the total.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from wingrock.jsbsim.xml_model import AeroModel, motion_state

__all__ = ["TERMS", "STEP", "paper_held", "frame_matrix", "dutch_roll", "crossings", "shapley", "lateral_derivatives"]

TERMS = ("side_force", "axial_force", "flight_condition", "moment_transfer", "euler_kinematics")
#: Central-difference step of the slopes (rad, rad/s): inside one cell of any table, where the interpolated
#: tables are linear, so the difference is exact up to rounding.
STEP = 1e-6
_VARIABLES = ("beta", "p", "r", "betadot")


def _state(trim: dict, cond: dict) -> dict:
    V = cond["V_fps"]
    return motion_state(trim["alpha_rad"], V, 0.5 * cond["rho_slug_ft3"] * V**2)


def paper_held(trim: dict, reference: dict) -> dict:
    """The values the paper's frame holds at ``trim``: the trim's own (its controls), but the Mach number of
    the reference trim, whose flight condition the frame flies."""
    held = dict(trim["held"])
    if "velocities/mach" in held:
        held["velocities/mach"] = reference["held"].get("velocities/mach", held["velocities/mach"])
    return held


def lateral_derivatives(aero: AeroModel, trim: dict, cond: dict, held: dict) -> dict:
    """Slopes at the trim of the side force of the SIDE (or Y) axis, of the drag, and of the body-axis
    moments about the reference point and of the body-axis force, in beta, p, r, beta-dot."""
    base = _state(trim, cond)
    out = {}
    for var in _VARIABLES:
        plus, minus = dict(base), dict(base)
        plus[var] += STEP
        minus[var] -= STEP
        sp, sm = aero.axis_sums(plus, held), aero.axis_sums(minus, held)
        fp, mp = aero.body_loads(plus, held)
        fm, mm = aero.body_loads(minus, held)
        side = "SIDE" if "SIDE" in aero.forces else "Y"
        out[var] = {
            "side": (sp.get(side, 0.0) - sm.get(side, 0.0)) / (2 * STEP),
            "force": (fp - fm) / (2 * STEP),
            "moment": (mp - mm) / (2 * STEP),
        }
    sums = aero.axis_sums(base, held)
    out["drag"] = float(sums.get("DRAG", 0.0)) if aero.force_axes == "wind" else 0.0
    return out


def frame_matrix(aero: AeroModel, trim: dict, reference: dict, terms=TERMS) -> np.ndarray:
    """The lateral system matrix in (beta, p, r, phi) at ``trim`` (a trim record: :data:`TRIM_PROPERTIES`
    values plus ``held``) with the extended frame's ``terms`` switched on; ``reference`` is the trim whose
    flight condition the frame uses without ``flight_condition``."""
    terms = set(terms)
    unknown = terms - set(TERMS)
    if unknown:
        raise ValueError(f"unknown frame terms {sorted(unknown)} (known: {', '.join(TERMS)})")
    own = "flight_condition" in terms
    cond = trim if own else {**reference, "alpha_rad": trim["alpha_rad"]}
    held = dict(trim["held"]) if own else paper_held(trim, reference)
    d = lateral_derivatives(aero, trim, cond, held)
    V, m, g = cond["V_fps"], trim["mass_slug"], trim["g_eff_fps2"]
    a0 = trim["alpha_rad"]
    theta0 = trim["theta_rad"] if own else a0
    cg = np.array([trim["cg_x_in"], trim["cg_y_in"], trim["cg_z_in"]]) / 12.0
    r = np.array([-(aero.aero_rp[0] - cg[0]), aero.aero_rp[1] - cg[1], -(aero.aero_rp[2] - cg[2])])
    y, L, N = {}, {}, {}
    for var in _VARIABLES:
        fy = 0.0
        if "side_force" in terms:
            fy += d[var]["side"] if aero.force_axes == "wind" else d[var]["force"][1]
        if "axial_force" in terms and var == "beta":
            fy += -d["drag"]
        moment = d[var]["moment"]
        if "moment_transfer" in terms:
            moment = moment + np.cross(r, d[var]["force"])
        y[var], L[var], N[var] = fy / (m * V), moment[0], moment[2]
    J = np.array([[trim["Ixx"], trim["Ixz"]], [trim["Ixz"], trim["Izz"]]])
    Jinv = np.linalg.inv(J)
    # rows: beta', p', r', phi'; columns: beta, p, r, phi; E holds the beta' dependence on the left side
    A = np.zeros((4, 4))
    E = np.eye(4)
    A[0] = [y["beta"], y["p"] + math.sin(a0), y["r"] - math.cos(a0), g / V * math.cos(theta0)]
    E[0, 0] -= y["betadot"]
    moments = np.array([[L[v] for v in _VARIABLES], [N[v] for v in _VARIABLES]])
    rot = Jinv @ moments  # rows p', r'; columns beta, p, r, betadot
    A[1, :3], A[2, :3] = rot[0, :3], rot[1, :3]
    E[1, 0] -= rot[0, 3]
    E[2, 0] -= rot[1, 3]
    A[3] = [0.0, 1.0, math.tan(theta0) if "euler_kinematics" in terms else 0.0, 0.0]
    return np.linalg.solve(E, A)


def dutch_roll(A: np.ndarray) -> complex | None:
    """The Dutch-roll eigenvalue (upper half plane): of the complex pairs, the one of largest frequency;
    None when the lateral motion has no oscillatory mode."""
    ev = np.linalg.eigvals(A)
    osc = [e for e in ev if e.imag > 1e-9]
    return max(osc, key=lambda e: e.imag) if osc else None


def crossings(alpha_deg, re) -> list[tuple[float, str]]:
    """Sign changes of ``re`` over ``alpha_deg`` by linear interpolation: (alpha0, 'loss'|'recovery')."""
    out = []
    for a0, a1, r0, r1 in zip(alpha_deg[:-1], alpha_deg[1:], re[:-1], re[1:]):
        if np.isfinite(r0) and np.isfinite(r1) and (r0 < 0) != (r1 < 0):
            out.append((a0 + (a1 - a0) * r0 / (r0 - r1), "loss" if r1 > r0 else "recovery"))
    return out


def shapley(value, players=TERMS) -> dict:
    """Shapley shares of ``value(frozenset) - value(empty)`` among ``players``; they add up to the total."""
    n = len(players)
    cache = {}

    def v(s):
        if s not in cache:
            cache[s] = value(s)
        return cache[s]

    shares = {}
    for p in players:
        others = [q for q in players if q != p]
        total = 0.0
        for k in range(n):
            w = math.factorial(k) * math.factorial(n - k - 1) / math.factorial(n)
            for s in itertools.combinations(others, k):
                total += w * (v(frozenset(s) | {p}) - v(frozenset(s)))
        shares[p] = total
    return shares
