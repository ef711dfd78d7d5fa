"""A JSBSim aircraft from its XML to its onsets: the import, the open-loop variant, JSBSim's trims and
linearisation over alpha0, the Dutch-roll eigenvalue in JSBSim and in the project's two frames, the Hopf
points refined by trimming at the crossings, the onset budget, and JSBSim's open-loop simulations."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

from wingrock.jsbsim import catalog, fdm, lateral, openloop, xml_model
from wingrock.numerics import signals

__all__ = [
    "HOPF_XTOL_DEG",
    "import_aircraft",
    "Study",
    "measure_history",
    "RECORD",
    "record_for",
    "statement",
    "OUTCOMES",
    "outcome",
    "measure_frame",
    "frame_models",
    "onset_sensitivities",
    "SCALE_STEP",
    "ALPHA_STEP_DEG",
    "SUSTAINED_CHANGE",
    "SETTLED_RAD",
]

#: Tolerance of the refined Hopf points (deg of alpha0).
HOPF_XTOL_DEG = 1e-4
#: Change of the beta amplitude between the last two windows up to which a cycle counts as sustained (the
#: cycles of a real aircraft in full six-degree-of-freedom motion are irregular from cycle to cycle).
SUSTAINED_CHANGE = 0.1
#: Beta amplitude (rad) below which the motion has settled.
SETTLED_RAD = 1e-3
#: What JSBSim's simulations record of the motion: column -> property (:func:`record_for` adds the surfaces).
RECORD = {
    "beta": "aero/beta-rad",
    "phi": "attitude/phi-rad",
    "theta": "attitude/theta-rad",
    "alpha": "aero/alpha-rad",
    "p": "velocities/p-rad_sec",
    "q": "velocities/q-rad_sec",
    "r": "velocities/r-rad_sec",
    "V": "velocities/vt-fps",
}


def record_for(open_loop: dict) -> dict:
    """:data:`RECORD` and every surface of the open-loop variant (driven or held), under its property's name."""
    surfaces = [*open_loop["driven"], *open_loop["held"]]
    return {**RECORD, **{p.split("/")[-1]: p for p in surfaces}}


def import_aircraft(spec: str, out_dir: str | Path) -> dict:
    """Import the JSBSim aircraft ``spec`` (name or path): the aerodynamics (checked, with the inventory of
    what the frames hold) and the open-loop variant written into ``out_dir``."""
    src = catalog.locate(spec)
    aero = xml_model.read_aero(src)
    ol = openloop.write_open_loop(src, Path(out_dir) / f"{src.stem}_openloop", aero)
    return {"aircraft": spec, "source": str(src), "aero": aero.to_dict(), "open_loop": dict(ol)}


class Study:
    """JSBSim's trims of one aircraft at one altitude, with the project's frames beside them."""

    def __init__(self, source: str, open_loop: dict, altitude_ft: float, v_max_fps: float, v_min_fps: float):
        """``source``: the aircraft's name in the package or its file (:func:`wingrock.jsbsim.catalog.locate`)."""
        source = catalog.locate(str(source))
        self.aero = xml_model.read_aero(source)
        self.source = Path(source)
        self.open_loop = open_loop
        self.altitude_ft = altitude_ft
        variant = Path(open_loop["xml"])
        self.session = fdm.Session(variant.parent.parent, open_loop["name"])
        self.reference = fdm.Session(self.source.parent.parent, self.source.stem)
        self.scan = fdm.trim_speed_scan(
            self.session, self.reference, open_loop["held"], altitude_ft, v_max_fps, v_min_fps
        )
        self._trims: dict = {}

    def trim(self, alpha0_deg: float) -> dict:
        """The trim record at alpha0 (cached): TRIM_PROPERTIES values, ``held``, ``holds``, ``lateral`` A."""
        key = round(float(alpha0_deg), 9)
        if key not in self._trims:
            t = fdm.trim_at(
                self.session,
                self.reference,
                self.open_loop["held"],
                list(self.aero.held),
                alpha0_deg,
                self.altitude_ft,
                self.scan,
            )
            self._trims[key] = {
                "alpha0_deg": float(alpha0_deg),
                **t.values,
                "held": t.held,
                "holds": t.holds,
                "jsbsim_lateral": t.lateral().tolist(),
                "jsbsim_eigenvalues": sorted(np.linalg.eigvals(t.A).tolist(), key=lambda z: (-z.real, z.imag)),
                "jsbsim_modes": t.modes(),
            }
        return self._trims[key]

    def dutch_roll(self, alpha0_deg: float, frame: str | frozenset, reference: dict) -> complex | None:
        """Dutch-roll eigenvalue at alpha0 in ``frame``: ``"jsbsim"`` or a set of :data:`lateral.TERMS`."""
        t = self.trim(alpha0_deg)
        if frame == "jsbsim":
            return lateral.dutch_roll(np.array(t["jsbsim_lateral"]))
        return lateral.dutch_roll(lateral.frame_matrix(self.aero, t, reference, frame))

    def refine(self, a_lo: float, a_hi: float, frame, reference: dict) -> float:
        """The Hopf point between two angles of the grid, by Brent's method on Re(lambda_DR), trimming at
        every angle it tries."""

        def re(a):
            lam = self.dutch_roll(a, frame, reference)
            return math.nan if lam is None else lam.real

        return brentq(re, a_lo, a_hi, xtol=HOPF_XTOL_DEG)


def _cycle(t, h: dict, window_s: float, theta0: float) -> dict:
    """The cycle measurements every simulation gets (:mod:`wingrock.numerics.signals`): beta and phi amplitude
    (half peak to peak over the last ``window_s``), the frequency (rad/s), the mean pitch offset from
    ``theta0``, the beta amplitude's trend."""
    trend = signals.amplitude_trend(t, h["beta"], window_s)
    try:
        freq = float(signals.dominant_frequency(t, h["beta"], window_s))
    except ValueError:
        freq = math.nan
    return {
        "beta_amplitude_rad": float(signals.steady_amplitude(t, h["beta"], window_s)),
        "phi_amplitude_rad": float(signals.steady_amplitude(t, h["phi"], window_s)),
        "frequency_rad_s": freq,
        "theta_mean_offset_rad": float(signals.steady_mean(t, h["theta"], window_s) - theta0),
        "beta_trend": trend.kind,
        "beta_growth_rate_1_s": trend.growth_rate,
    }


def measure_history(h: dict, window_s: float, theta0: float) -> dict:
    """The measurements of one JSBSim simulation, as the project measures its own signals (:func:`_cycle`);
    whether the motion departed (|phi| > 90 deg or alpha outside 0-90 deg), where it ended, and how far the
    surfaces (every column of ``h`` that is not of :data:`RECORD`) moved."""
    t = h["t"]
    departed = bool(np.any(np.abs(h["phi"]) > math.pi / 2) or np.any(h["alpha"] < 0) or np.any(h["alpha"] > 1.5))
    return {
        **_cycle(t, h, window_s, theta0),
        "departed": departed,
        "alpha_mean_end_deg": float(np.degrees(np.mean(h["alpha"][t >= t[-1] - window_s]))),
        "V_mean_end_fps": float(np.mean(h["V"][t >= t[-1] - window_s])),
        "window_s": float(window_s),
        "surfaces_moved_rad": float(max((np.ptp(h[k]) for k in h if k not in ("t", *RECORD)), default=0.0)),
    }


#: What a JSBSim simulation shows (:func:`outcome`), one word each.
OUTCOMES = ("sustained", "grows", "decays", "settles", "departs")


def outcome(result: dict) -> str:
    """The word of :data:`OUTCOMES` for a JSBSim simulation's measurements: a departure, a motion that settles
    (beta amplitude below :data:`SETTLED_RAD`), sustained wing rock (the beta amplitude changes by less than
    :data:`SUSTAINED_CHANGE` between the last two windows), or one that still grows or decays."""
    if result["departed"]:
        return "departs"
    if result["beta_amplitude_rad"] < SETTLED_RAD:
        return "settles"
    change = result["beta_growth_rate_1_s"] * result["window_s"]
    if abs(change) <= SUSTAINED_CHANGE:
        return "sustained"
    return "grows" if change > 0 else "decays"


def statement(result: dict, trim: dict) -> str:
    """What JSBSim's simulation shows (:func:`outcome`), in one sentence, with where the motion ended and the
    unstable modes of JSBSim's linearisation at the trim."""
    unstable = [m for m in trim["jsbsim_modes"] if m["eigenvalue"][0] > 1e-6]
    modes = ", ".join(f"{m['mode']} {m['eigenvalue'][0]:.4f}{m['eigenvalue'][1]:+.4f}j 1/s" for m in unstable) or "none"
    where = f"alpha {result['alpha_mean_end_deg']:.2f} deg and V {result['V_mean_end_fps']:.1f} ft/s at the end"
    if abs(result["alpha_mean_end_deg"] - trim["alpha0_deg"]) > 0.5:
        where += " (the longitudinal motion left the trim)"
    kind = outcome(result)
    if kind == "departs":
        return f"departs (|phi| > 90 deg or alpha outside 0-90 deg); unstable modes at the trim: {modes}"
    if kind == "settles":
        return f"no sustained oscillation: the motion settles, {where}; unstable modes at the trim: {modes}"
    amp = (
        f"beta {result['beta_amplitude_rad']:.3f} rad, phi {result['phi_amplitude_rad']:.3f} rad at "
        f"{result['frequency_rad_s']:.3f} rad/s, {where}"
    )
    if kind == "sustained":
        return f"sustained wing rock: {amp}"
    change = result["beta_growth_rate_1_s"] * result["window_s"]
    return f"the oscillation still {kind} ({change:+.0%} in the last window): {amp}"


def measure_frame(h: dict, window_s: float) -> dict:
    """The measurements of one of the project's simulations (:mod:`wingrock.jsbsim.motion`), as for
    JSBSim's, with a one-sentence statement; a run that left the frame's range says when."""
    if h["left_at_s"] is not None or h["t"][-1] < 2 * window_s:
        when = h["left_at_s"] if h["left_at_s"] is not None else h["t"][-1]
        why = h.get("left_because") or "|phi| or |theta| reaches 90 deg"
        return {"left_at_s": when, "statement": f"leaves the frame's range at t = {when:.1f} s ({why})"}
    out = {"left_at_s": None, **_cycle(h["t"], h, window_s, 0.0)}
    kind = outcome({**out, "departed": False, "window_s": window_s})
    if kind == "settles":
        out["statement"] = "the oscillation decays"
    elif kind == "sustained":
        out["statement"] = (
            f"sustained cycle: beta {out['beta_amplitude_rad']:.3f} rad, phi "
            f"{out['phi_amplitude_rad']:.3f} rad at {out['frequency_rad_s']:.3f} rad/s"
        )
    else:
        change = out["beta_growth_rate_1_s"] * window_s
        out["statement"] = f"the oscillation still {kind} ({change:+.0%} in the last window)"
    return out


def frame_models(study: Study, alpha0_deg: float, reference_deg: float, sim: dict, data_file) -> tuple[dict, dict]:
    """The project's frames at one angle: the local fit (written to ``data_file``) with its residuals, the
    theory at the default order of the fitted data file, the project's simulations of the paper's frame with
    the tables and with the fit, and of the extended frame with the tables. Returns (results, histories)."""
    from wingrock.inputs import aircraft
    from wingrock.jsbsim import fit, motion
    from wingrock.model import parametric
    from wingrock.reduction import orders
    from wingrock.theory import higher_order

    trim, reference = study.trim(alpha0_deg), study.trim(reference_deg)
    fitted = fit.fit_moments(study.aero, trim, reference)
    fit.write_data_file(data_file, fitted, study.aero, reference, alpha0_deg, str(study.source))
    ac = aircraft.parse(data_file)
    order = orders.ORDERS[orders.BEST]
    model = parametric.ParametricModel.derive(ac, order)
    nf_model = higher_order.AircraftNormalForm(ac, order, model)
    nf = nf_model.normal_form(alpha0_deg)
    steady = nf_model.steady(alpha0_deg)
    table_dr = lateral.dutch_roll(lateral.frame_matrix(study.aero, trim, reference, ()))
    fit_dr = complex(model.dutch_roll(math.radians(alpha0_deg)))
    theory = {
        "order": order,
        "mu": None if nf is None else float(nf.mu),
        "p1": None if nf is None else float(nf.p1),
        **steady,
        "statement": (
            f"the reduction refuses: {nf_model.refusal}"
            if nf is None
            else f"limit cycle: beta {steady['beta_amp']:.3f} rad, phi {steady['phi_amp']:.3f} rad at "
            f"{steady['lateral_freq']:.3f} rad/s"
            if steady["limit_cycle"]
            else f"no stable cycle at order {order} (p1 = {nf.p1:+.3f}{': subcritical' if nf.p1 > 0 else ''})"
        ),
    }
    histories, sims = {}, {}
    for name, frame in (
        ("table", motion.PaperFrame(study.aero, trim, reference)),
        ("fit", motion.PaperFrame(study.aero, trim, reference, fitted)),
    ):
        h = motion.simulate(frame, math.radians(sim["beta0_deg"]), sim["t_end_s"])
        histories[name] = h
        sims[name] = measure_frame(h, sim["window_s"])
    h = motion.simulate_extended(motion.ExtendedFrame(study.aero, trim), math.radians(sim["beta0_deg"]), sim["t_end_s"])
    histories["extended"] = h
    sims["extended"] = measure_frame(h, sim["window_s"])
    residuals = {
        m: {part: {k: v for k, v in f.items() if k != "terms"} for part, f in parts.items()}
        for m, parts in fitted.items()
    }
    results = {
        "alpha0_deg": alpha0_deg,
        "reference_deg": reference["alpha0_deg"],
        "dutch_roll": {"table": [table_dr.real, table_dr.imag], "fit": [fit_dr.real, fit_dr.imag]},
        "fit": {
            "box": dict(fit.BOX),
            "alpha_degree": fit.ALPHA_DEGREE,
            "total_degree": fit.TOTAL_DEGREE,
            "residuals": residuals,
            "stands_to_beta_rad": min(
                f["stands_to_beta_rad"] for parts in fitted.values() for part, f in parts.items() if part == "static"
            ),
        },
        "theory": theory,
        "simulations": sims,
    }
    return results, histories


#: Relative change of a function's scale in the central differences of :func:`onset_sensitivities`, and the
#: half-width (deg) of the trims around the Hopf point that give d Re(lambda_DR) / d alpha0.
SCALE_STEP, ALPHA_STEP_DEG = 1e-4, 0.02


def onset_sensitivities(study: Study, hopf_deg: float) -> list[dict]:
    """Which table drives the onset: for every function of the side force and the rolling and yawing moments,
    the shift of the extended frame's Hopf point per relative change of that function,

        d alpha_H / d ln s = - (d Re lambda_DR / d ln s) / (d Re lambda_DR / d alpha0),

    at the trim of the Hopf point (these functions vanish at a symmetric trim, so the trims do not change).
    Sorted by the size of the shift; ``shift_10pct_deg`` is the shift for a 10 % larger function."""
    terms = frozenset(lateral.TERMS)
    trim = study.trim(hopf_deg)
    lo, hi = study.trim(hopf_deg - ALPHA_STEP_DEG), study.trim(hopf_deg + ALPHA_STEP_DEG)
    slope = (
        lateral.dutch_roll(lateral.frame_matrix(study.aero, hi, hi, terms)).real
        - lateral.dutch_roll(lateral.frame_matrix(study.aero, lo, lo, terms)).real
    ) / (2 * ALPHA_STEP_DEG)
    out = []
    for axis in ("SIDE", "Y", "ROLL", "L", "YAW", "N"):
        for name in {**study.aero.forces, **study.aero.moments}.get(axis, []):
            re = [
                lateral.dutch_roll(lateral.frame_matrix(study.aero.scaled({name: 1 + s}), trim, trim, terms)).real
                for s in (SCALE_STEP, -SCALE_STEP)
            ]
            d_re = (re[0] - re[1]) / (2 * SCALE_STEP)
            per_log = -d_re / slope
            out.append(
                {
                    "function": name,
                    "axis": axis,
                    "dre_dlns_1_s": d_re,
                    "dalpha_dlns_deg": per_log,
                    "shift_10pct_deg": 0.1 * per_log,
                }
            )
    return sorted(out, key=lambda r: -abs(r["dalpha_dlns_deg"]))
