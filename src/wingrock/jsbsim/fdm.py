"""JSBSim itself, the independent judge: its trims, its linearisation and its time simulations of the
open-loop variant (:mod:`wingrock.jsbsim.openloop`).

The trims are JSBSim's own (``FGTrim``, longitudinal mode: angle of attack, throttle and pitch trim) for
1-g level flight at one altitude, gear up: the speed V that gives the trimmed angle of attack alpha0 is found by a
root finder over V, so that V falls as alpha0 grows. A trim that fails is reported with JSBSim's own
words. Fuel is frozen, so that every trim and run has the mass of the loaded aircraft and a trim does not
depend on what the executive flew before. The linearisation is ``FGLinearization`` (finite differences of JSBSim's equations at the trim);
the simulations start from the trim with a small sideslip and fly with the controls fixed.
"""

from __future__ import annotations

import contextlib
import ctypes
import math
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

import numpy as np
from scipy.optimize import brentq

from wingrock.errors import InputError
from wingrock.jsbsim import catalog
from wingrock.jsbsim.openloop import HOLD_PREFIX

__all__ = [
    "TRIM_PROPERTIES",
    "LATERAL_STATES",
    "TrimFailed",
    "Session",
    "Trim",
    "ZEROED_COMMANDS",
    "SCAN_MISSES",
    "Scan",
    "trim_speed_scan",
    "captured",
    "mode_name",
    "NEUTRAL_STATES",
    "LONGITUDINAL_STATES",
    "closed_loop_holds",
    "HOLD_ITERATIONS",
    "TRIM_ALPHA_WINDOWS_DEG",
    "trim_at",
]

#: What a trim records, by name in the outputs: the JSBSim property.
TRIM_PROPERTIES = {
    "V_fps": "velocities/vt-fps",
    "alpha_rad": "aero/alpha-rad",
    "beta_rad": "aero/beta-rad",
    "theta_rad": "attitude/theta-rad",
    "gamma_rad": "flight-path/gamma-rad",
    "rho_slug_ft3": "atmosphere/rho-slugs_ft3",
    "qbar_psf": "aero/qbar-psf",
    "mach": "velocities/mach",
    "h_ft": "position/h-sl-ft",
    "g_fps2": "accelerations/gravity-ft_sec2",
    "mass_slug": "inertia/mass-slugs",
    "Ixx": "inertia/ixx-slugs_ft2",
    "Iyy": "inertia/iyy-slugs_ft2",
    "Izz": "inertia/izz-slugs_ft2",
    "Ixz": "inertia/ixz-slugs_ft2",
    "cg_x_in": "inertia/cg-x-in",
    "cg_y_in": "inertia/cg-y-in",
    "cg_z_in": "inertia/cg-z-in",
    "elevator_cmd": "fcs/elevator-cmd-norm",
    "pitch_trim_cmd": "fcs/pitch-trim-cmd-norm",
    "throttle_cmd": "fcs/throttle-cmd-norm",
    "thrust_lbf": "propulsion/engine/thrust-lbs",
    "fbx_lbf": "forces/fbx-aero-lbs",
    "fby_lbf": "forces/fby-aero-lbs",
    "fbz_lbf": "forces/fbz-aero-lbs",
    "fbx_total_lbf": "forces/fbx-total-lbs",
    "fby_total_lbf": "forces/fby-total-lbs",
    "fbz_total_lbf": "forces/fbz-total-lbs",
    "l_aero_lbfft": "moments/l-aero-lbsft",
    "m_aero_lbfft": "moments/m-aero-lbsft",
    "n_aero_lbfft": "moments/n-aero-lbsft",
    "l_total_lbfft": "moments/l-total-lbsft",
    "m_total_lbfft": "moments/m-total-lbsft",
    "n_total_lbfft": "moments/n-total-lbsft",
    "udot": "accelerations/udot-ft_sec2",
    "wdot": "accelerations/wdot-ft_sec2",
    "qdot": "accelerations/qdot-rad_sec2",
}
#: Half-widths (deg) of the angle-of-attack range FGTrim searches around the guess, tried in turn: its
#: bracketing search needs one root of wdot in the range, which a narrow range around a good guess gives.
TRIM_ALPHA_WINDOWS_DEG = (4.0, 8.0, 2.0, 15.0)
#: Failed trims in a row that end the speed scan once it has found a trim (before, it goes on: too high a
#: first speed for the aircraft).
SCAN_MISSES = 3
#: Rounds of trimming and re-reading the held FCS outputs at most (the outputs are switches and schedules
#: of the trimmed state, so one or two rounds settle them).
HOLD_ITERATIONS = 5
#: The pilot's commands set to zero before every trim (FGTrim moves the pitch trim and the throttle).
ZEROED_COMMANDS = ("fcs/elevator-cmd-norm", "fcs/aileron-cmd-norm", "fcs/rudder-cmd-norm")
#: The lateral states of JSBSim's linearisation, in the order of the project's frames (beta, p, r, phi).
LATERAL_STATES = ("Beta", "P", "R", "Phi")


class TrimFailed(RuntimeError):
    """FGTrim found no trim; the message is JSBSim's reason."""


@contextlib.contextmanager
def captured():
    """Collect what JSBSim's C++ code prints (file descriptors 1 and 2) into a list of lines."""
    lines: list[str] = []
    libc = ctypes.CDLL(None)
    with tempfile.TemporaryFile(mode="w+b") as tmp:
        libc.fflush(None)
        saved = [os.dup(1), os.dup(2)]
        os.dup2(tmp.fileno(), 1)
        os.dup2(tmp.fileno(), 2)
        try:
            yield lines
        finally:
            libc.fflush(None)
            for fd, old in zip((1, 2), saved):
                os.dup2(old, fd)
                os.close(old)
            tmp.seek(0)
            lines.extend(tmp.read().decode("utf-8", "replace").splitlines())


def _reason(lines: list[str]) -> str:
    for marker in ("Sorry", "doesn't appear", "Trim Failed", "failed", "Failed"):
        for ln in lines:
            if marker in ln:
                return ln.strip()
    return "FGTrim did not converge"


@dataclass
class Trim:
    """One trimmed state: ``values`` (:data:`TRIM_PROPERTIES`), the ``held`` values of every property the
    aerodynamics read that the frames hold, the ``holds`` set in the open-loop FCS, and JSBSim's
    linearisation (``A``, ``states``)."""

    alpha0_deg: float
    values: dict
    held: dict
    holds: dict
    A: np.ndarray
    states: tuple

    def lateral(self) -> np.ndarray:
        """JSBSim's lateral system matrix in (beta, p, r, phi)."""
        i = [self.states.index(s) for s in LATERAL_STATES]
        return self.A[np.ix_(i, i)]

    def modes(self) -> list[dict]:
        """Every eigenvalue of JSBSim's linearisation (upper half plane and real axis) with the name of its
        mode, from where its eigenvector lies (:func:`mode_name`)."""
        lam, vec = np.linalg.eig(self.A)
        out = []
        for k in np.argsort(-lam.real):
            if lam[k].imag < -1e-9:
                continue
            out.append(
                {
                    "eigenvalue": [float(lam[k].real), float(lam[k].imag)],
                    "mode": mode_name(lam[k], vec[:, k], self.states, self.values["V_fps"]),
                }
            )
        return out


#: States of JSBSim's linearisation that carry no dynamics of their own (position, heading).
NEUTRAL_STATES = ("Psi", "Latitude", "Longitude", "Alt")
#: Longitudinal states (the speed made non-dimensional by V); the others that are not neutral are lateral.
LONGITUDINAL_STATES = ("Vt", "Alpha", "Theta", "Q")


def mode_name(lam: complex, vector, states, V_fps: float) -> str:
    """The name of a mode of JSBSim's linearisation: longitudinal or lateral by the larger share of its
    eigenvector (the speed divided by V, position and heading left out), oscillation or divergence by its
    eigenvalue, and among the lateral oscillations the one of largest frequency is the Dutch roll's kind."""
    weights = {s: abs(v) / (V_fps if s == "Vt" else 1.0) for s, v in zip(states, vector) if s not in NEUTRAL_STATES}
    longitudinal = sum(w**2 for s, w in weights.items() if s in LONGITUDINAL_STATES)
    lateral = sum(w**2 for s, w in weights.items() if s not in LONGITUDINAL_STATES)
    if not longitudinal + lateral:
        return "neutral (position or heading)"
    axis = "longitudinal" if longitudinal > lateral else "lateral"
    if abs(lam.imag) > 1e-9:
        return "Dutch roll" if axis == "lateral" else "longitudinal oscillation"
    if abs(lam.real) < 1e-9:
        return f"{axis} neutral mode"
    return f"{axis} {'divergence' if lam.real > 0 else 'subsidence'}"


class Session:
    """One JSBSim executive on an aircraft (``name`` in the aircraft folder ``aircraft_dir``)."""

    def __init__(self, aircraft_dir: str | os.PathLike, name: str, dt: float = 1.0 / 120.0):
        import jsbsim

        with captured() as self.log:
            self.fdm = jsbsim.FGFDMExec(str(catalog.package_root()))
            self.fdm.set_debug_level(0)
            self.fdm.set_aircraft_path(str(Path(aircraft_dir).resolve()))  # JSBSim resolves paths from its root
            if not self.fdm.load_model(name):
                raise InputError(f"{aircraft_dir}/{name}", "JSBSim could not load the aircraft")
            self.fdm.set_dt(dt)
            # the trims and the runs keep the mass of the trim: no fuel burns
            self.fdm["propulsion/fuel_freeze"] = 1
        self.name, self.dt, self.aircraft_dir = name, dt, aircraft_dir

    def __getitem__(self, prop):
        return self.fdm[prop]

    def set_condition(self, V_fps: float, h_ft: float, alpha_deg: float, beta_deg: float = 0.0):
        f = self.fdm
        f["ic/h-sl-ft"] = h_ft
        f["ic/vt-fps"] = V_fps
        f["ic/gamma-deg"] = 0.0
        f["ic/alpha-deg"] = alpha_deg
        f["ic/beta-deg"] = beta_deg
        f["ic/phi-deg"] = 0.0
        f["ic/p-rad_sec"] = f["ic/q-rad_sec"] = f["ic/r-rad_sec"] = 0.0
        f["propulsion/set-running"] = -1
        f["gear/gear-cmd-norm"] = 0.0
        f["gear/gear-pos-norm"] = 0.0
        with captured():
            f.run_ic()

    def trim(self, V_fps: float, h_ft: float, alpha_guess_deg: float, holds: dict) -> None:
        """FGTrim (longitudinal) at speed V and altitude h; raises :class:`TrimFailed` with JSBSim's reason.

        FGTrim starts every control at the middle of its range and brackets the angle of attack within the
        aerodynamics' alpha limits, so the limits are set around the guess (:data:`TRIM_ALPHA_WINDOWS_DEG`,
        each half-width tried in turn); the pilot's commands start at zero, so that a trim does not depend on
        what the session flew before."""
        for prop, value in holds.items():
            self.fdm[prop] = value
        reason = ""
        for half_width in TRIM_ALPHA_WINDOWS_DEG:
            for prop in ZEROED_COMMANDS:
                self.fdm[prop] = 0.0
            self.set_condition(V_fps, h_ft, alpha_guess_deg)
            self.fdm["aero/alpha-min-rad"] = math.radians(alpha_guess_deg - half_width)
            self.fdm["aero/alpha-max-rad"] = math.radians(alpha_guess_deg + half_width)
            with captured() as lines:
                try:
                    self.fdm.do_trim(0)
                    ok = True
                except Exception:  # noqa: BLE001 - JSBSim raises its TrimFailureError, reason printed
                    ok = False
            if ok:
                return
            reason = reason or _reason(lines)  # the lines are read when the capture ends
        raise TrimFailed(reason)

    def linearise(self):
        import jsbsim

        with captured():
            lin = jsbsim.FGLinearization(self.fdm)
        return np.array(lin.system_matrix), tuple(lin.x_names)

    def disturb(self, beta_deg: float) -> None:
        """Restart from the trim just found with the sideslip ``beta_deg`` (controls as trimmed)."""
        self.fdm["ic/beta-deg"] = beta_deg
        with captured():
            self.fdm.run_ic()

    def run(self, t_end: float, record: dict, every: int = 1) -> dict:
        """Fly for ``t_end`` seconds from the current state; ``record`` {column: property}."""
        f = self.fdm
        dt = self.dt
        f.resume_integration()  # the trim and the linearisation leave the integration suspended (dt = 0)
        f.set_dt(dt)
        steps = int(round(t_end / dt))
        out = {k: np.empty(steps // every + 1) for k in ("t", *record)}
        j = 0
        with captured():
            for i in range(steps + 1):
                if i % every == 0:
                    out["t"][j] = f.get_sim_time()
                    for k, p in record.items():
                        out[k][j] = f[p]
                    j += 1
                if i < steps:
                    f.run()
        return {k: v[:j] for k, v in out.items()}


def closed_loop_holds(reference: Session, held: list[str], V_fps: float, h_ft: float, alpha_deg: float) -> dict:
    """The values the original flight control system gives the held outputs at a state, just after its IC,
    in a fresh executive of the original aircraft (the FCS's filters and rate limits keep a state from one
    IC to the next, so that a reused one would make the trims depend on what was trimmed before)."""
    fresh = Session(reference.aircraft_dir, reference.name, reference.dt)
    fresh.set_condition(V_fps, h_ft, alpha_deg)
    return {HOLD_PREFIX + p.split("/")[-1]: float(fresh[p]) for p in held}


class Scan(NamedTuple):
    """The speed scan of :func:`trim_speed_scan`: speeds (ft/s, falling), trimmed alpha (deg), and why the
    scan stopped."""

    speeds: list
    alphas: list
    reason: str


def trim_speed_scan(
    session: Session,
    reference: Session | None,
    held: list[str],
    h_ft: float,
    v_max_fps: float,
    v_min_fps: float,
    factor: float = 0.96,
) -> Scan:
    """Trimmed alpha (deg) over a falling geometric series of speeds, each guessed from the last, until
    :data:`SCAN_MISSES` trims in a row fail after the first success, or V < v_min: the brackets of
    :func:`trim_at`."""
    speeds, alphas = [], []
    reason = f"the speed scan reached its lowest speed, {v_min_fps:g} ft/s"
    V, misses = v_max_fps, 0
    while V >= v_min_fps:
        guess = alphas[-1] if alphas else 2.0
        holds = closed_loop_holds(reference, held, V, h_ft, guess) if reference and held else {}
        try:
            session.trim(V, h_ft, guess, holds)
        except TrimFailed as err:
            misses += 1
            reason = f"JSBSim could not trim at {V:.1f} ft/s: {err}"
            if speeds and misses >= SCAN_MISSES:
                break
            V *= factor
            continue
        misses = 0
        speeds.append(V)
        alphas.append(math.degrees(session["aero/alpha-rad"]))
        V *= factor
    return Scan(speeds, alphas, reason)


def trim_at(
    session: Session,
    reference: Session | None,
    held_props: list[str],
    held_reads: list[str],
    alpha0_deg: float,
    h_ft: float,
    scan,
) -> Trim:
    """JSBSim's 1-g level trim at angle of attack ``alpha0_deg``: the speed by Brent's method between the
    scan's brackets, the held FCS outputs iterated to the original FCS's values at the trimmed state."""
    speeds, alphas, reason = scan.speeds, scan.alphas, scan.reason
    k = next((i for i in range(1, len(alphas)) if (alphas[i - 1] - alpha0_deg) * (alphas[i] - alpha0_deg) <= 0), None)
    if k is None:
        span = f"{min(alphas):.2f} to {max(alphas):.2f} deg" if alphas else "no trim at all"
        raise TrimFailed(f"no 1-g level trim at alpha0 = {alpha0_deg:g} deg (trimmed alpha spans {span}; {reason})")

    def miss(V, holds):
        guess = float(np.interp(V, speeds[::-1], alphas[::-1]))
        session.trim(V, h_ft, guess, holds)
        return math.degrees(session["aero/alpha-rad"]) - alpha0_deg

    holds: dict = {}
    for _ in range(HOLD_ITERATIONS):
        try:
            V = brentq(miss, speeds[k], speeds[k - 1], args=(holds,), xtol=1e-6, rtol=1e-10)
        except ValueError:
            raise TrimFailed(
                f"no 1-g level trim at alpha0 = {alpha0_deg:g} deg found between {speeds[k]:.1f} and "
                f"{speeds[k - 1]:.1f} ft/s: JSBSim's trimmed alpha does not cross it there (another branch of trims)"
            ) from None
        new = closed_loop_holds(reference, held_props, V, h_ft, alpha0_deg) if reference and held_props else {}
        if all(abs(new[p] - holds.get(p, math.inf)) < 1e-12 for p in new):
            break
        holds = new
    miss(V, holds)
    values = {k: float(session[p]) for k, p in TRIM_PROPERTIES.items()}
    total = np.hypot.reduce([values[f"fb{c}_total_lbf"] for c in "xyz"])
    values["g_eff_fps2"] = float(total / values["mass_slug"])
    held = {p: float(session[p]) for p in held_reads}
    A, states = session.linearise()
    return Trim(alpha0_deg, values, held, holds, A, states)
