"""Responses at one nominal angle of attack: simulations of both models and the analytic solution.

The paper (Sec. IV) validates the theory at alpha0 = 29.1, 29.4 and 31 deg from
(beta, phi, theta) = (0.058, 0.1, 0.03) rad (the [stated] section of its data file). Here the full nonlinear model (states beta, phi,
theta, p, q, r) starts with zero body rates and psi = 0; the cubic model (states beta, phi, theta
and their rates) starts from the same attitude and the rates that zero body rates imply
(phi' = theta' = 0, beta' = (g/V) phi cos alpha0 by Eq. 7).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from wingrock.numerics import signals, simulate
from wingrock.numerics.compiled import Models, initial_states, output_grid
from wingrock.paper import analytic

__all__ = [
    "VALIDITY",
    "Settings",
    "measure",
    "fly",
    "simulate_models",
    "analytic_response",
    "slow_part",
    "third_mode",
    "errors",
]

#: Validity of the small-attitude models: a bank or pitch beyond 90 deg is outside them.
VALIDITY = {"phi": math.pi / 2, "theta": math.pi / 2}


@dataclass(frozen=True)
class Settings:
    """Integration and measurement settings (config key ``simulation``)."""

    t_end: float
    rtol: float
    atol: float
    dt: float
    window: float

    @classmethod
    def from_config(cls, cfg: dict) -> Settings:
        return cls(cfg["t_end_s"], cfg["rtol"], cfg["atol"], cfg["dt_s"], cfg["window_s"])


#: Envelope words of the summary for the kinds of :func:`wingrock.numerics.signals.amplitude_trend`.
ENVELOPES = {"growing": "grows"}


def measure(t, beta, phi, theta, window: float) -> dict:
    """Steady amplitudes (half peak-to-peak over the final window), pitch mean, frequencies,
    the limit-cycle decision from the simulated envelope and the rise time of the roll (to
    :data:`wingrock.numerics.signals.RISE_FRACTION` of its steady amplitude)."""
    trend = signals.amplitude_trend(t, phi, window)
    out = {
        "limit_cycle": trend.kind == "steady",
        "envelope": ENVELOPES.get(trend.kind, trend.kind),
        "envelope_growth_rate": trend.growth_rate,
        "beta_amp": signals.steady_amplitude(t, beta, window),
        "phi_amp": signals.steady_amplitude(t, phi, window),
        "theta_amp": signals.steady_amplitude(t, theta, window),
        "theta_mean": signals.steady_mean(t, theta, window),
    }
    try:
        out["lateral_freq"] = signals.dominant_frequency(t, beta, window)
        out["theta_freq"] = signals.dominant_frequency(t, theta, window)
        out["freq_ratio"] = out["theta_freq"] / out["lateral_freq"]
    except ValueError:  # no oscillation left to measure
        out["lateral_freq"] = out["theta_freq"] = out["freq_ratio"] = None
    out["rise_time"] = signals.rise_time(t, phi, window=window) if out["limit_cycle"] else None
    return out


def fly(field, z0, alpha0_deg: float, s: Settings, extra_params=()) -> tuple[simulate.Simulation, dict]:
    """One simulation of ``field`` from ``z0`` at alpha0 (deg; ``extra_params``: the field's parameters after
    it), stopped where it leaves :data:`VALIDITY`: (Simulation, {status, message, t_stop and, where it ran to
    the end, the measurements of :func:`measure`, else limit_cycle False}). Wall times go to the log only: the
    summary must be byte-identical between builds."""
    sim = simulate.simulate(
        field,
        z0,
        s.t_end,
        params=[math.radians(alpha0_deg), *extra_params],
        rtol=s.rtol,
        atol=s.atol,
        dt=s.dt,
        validity=VALIDITY,
    )
    result = {"status": sim.status, "message": sim.message, "t_stop": sim.t_stop}
    if sim.ok:
        result.update(measure(sim.t, sim["beta"], sim["phi"], sim["theta"], s.window))
    else:
        result["limit_cycle"] = False
    return sim, result


def simulate_models(models: Models, alpha0_deg: float, attitude: dict, s: Settings) -> dict:
    """Integrate both models; returns {model: (Simulation, measurements)}."""
    y0, x0 = initial_states(models.gV, alpha0_deg, attitude)
    out = {}
    for name, field, z0 in (("numerical", models.full, y0), ("numerical_cubic", models.cubic, x0)):
        sim, result = fly(field, z0, alpha0_deg, s)
        out[name] = (sim, {**result, "initial_state": dict(zip(field.states, z0))})
    return out


def analytic_response(par: dict, models: Models, alpha0_deg: float, attitude: dict, s: Settings):
    """Eqs. 15-19, 32, 36, 49-60 from the cubic model's initial state, and its measurements."""
    _, x0 = initial_states(models.gV, alpha0_deg, attitude)
    t = output_grid(s.t_end, s.dt)  # the simulations' grid, so histories line up
    resp = analytic.response(par, x0, t)
    bad = ~(np.isfinite(resp.beta) & np.isfinite(resp.phi) & np.isfinite(resp.theta))
    if bad.any():  # the amplitude equation blows up in finite time (p1 > 0, mu > 0)
        return resp, {"limit_cycle": False, "envelope": "diverges", "t_diverge": float(t[np.argmax(bad)])}
    return resp, measure(t, resp.beta, resp.phi, resp.theta, s.window)


def slow_part(t, signal, period: float) -> np.ndarray:
    """Centred running mean of ``signal`` over one ``period`` (nan within half a period of the ends):
    the simulated counterpart of the slow third mode C(t) when applied to the roll angle."""
    n = int(round(period / (t[1] - t[0])))
    out = np.full(len(signal), np.nan)
    if n < len(signal):
        kernel = np.ones(n) / n
        out[n // 2 : n // 2 + len(signal) - n + 1] = np.convolve(signal, kernel, mode="valid")
    return out


def third_mode(t, C_numerical, C_analytic, t_max: float = 10.0) -> dict:
    """The initial asymmetry of the roll (Sec. IV, Fig. 7): the largest |C| within t_max seconds, and
    when, for the simulated slow part of the roll and for the analytic third mode."""
    out = {}
    for tag, C in (("numerical", C_numerical), ("analytic", C_analytic)):
        keep = (t <= t_max) & np.isfinite(C)
        if not keep.any():  # e.g. the simulation left the validity region within half a period
            out[tag] = None
            continue
        i = int(np.argmax(np.abs(C[keep])))
        out[tag] = {"extreme": float(C[keep][i]), "t": float(t[keep][i])}
    return out


def errors(predicted: dict, measured: dict) -> dict:
    """Relative errors (predicted - measured)/|measured| and the absolute error of the pitch offset (rad).

    On a limit cycle: amplitudes, lateral frequency, rise time and pitch offset. On a decaying response
    the residual amplitudes say nothing; there the lateral frequency and the envelope's decay rate
    are compared.
    """
    out = {}
    keys = (
        ("beta_amp", "phi_amp", "lateral_freq", "rise_time", "theta_mean")
        if measured["limit_cycle"]
        else ("lateral_freq", "envelope_growth_rate")
    )
    for key in keys:
        p, m = predicted.get(key), measured.get(key)
        if p is None or m is None or not (math.isfinite(p) and math.isfinite(m)) or m == 0:
            out[key] = None
        elif key == "theta_mean":
            out["theta_mean_abs"] = p - m
            out[key] = (p - m) / abs(m)
        else:
            out[key] = (p - m) / abs(m)
    return out
