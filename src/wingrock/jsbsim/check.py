"""The JSBSim configuration checked at start: the aircraft is found and its XML imports, so that a bad or
unsupported file stops before any job with one line naming the file, the line and the element."""

from __future__ import annotations

import math
import sys

from wingrock.errors import InputError
from wingrock.jsbsim import catalog, xml_model

__all__ = ["check_jsbsim_config", "sweep_angles", "check_jsbsim_at_start"]


def check_jsbsim_config(cfg: dict) -> str:
    """Check the ``jsbsim`` configuration; returns the results folder name (the aircraft file's stem)."""
    path = catalog.locate(str(cfg["aircraft"]))
    xml_model.read_aero(path)
    a = cfg["alpha0_deg"]
    if not a["start"] < a["stop"]:
        raise InputError(f"--config jsbsim.alpha0_deg={a}", "start must lie below stop")
    hi, lo = cfg["speed_scan_fps"]
    if not hi > lo:
        raise InputError(
            f"--config jsbsim.speed_scan_fps={cfg['speed_scan_fps']}",
            "the scan runs from a higher speed down to a lower one",
        )
    sim = cfg["simulation"]
    if not sim["window_s"] < sim["t_end_s"]:
        raise InputError(
            f"--config jsbsim.simulation.window_s={sim['window_s']}",
            f"the measured window must be shorter than the simulation (t_end_s = {sim['t_end_s']})",
        )
    for angle in cfg["simulate_deg"]:
        if round(angle, 1) != angle:
            raise InputError(
                f"--config jsbsim.simulate_deg={cfg['simulate_deg']}",
                "angles have one decimal (they name the simulation files)",
                angle,
            )
        if not a["start"] <= angle <= a["stop"]:
            raise InputError(
                f"--config jsbsim.simulate_deg={cfg['simulate_deg']}",
                f"an angle lies outside jsbsim.alpha0_deg ({a['start']} to {a['stop']} deg)",
                angle,
            )
    for angle in sweep_angles(cfg):
        if not (a["start"] <= angle <= a["stop"] and round(angle, 1) == angle):
            raise InputError(
                f"--config jsbsim.sweep_angles_deg={cfg['sweep_angles_deg']}",
                "the sweep's angles have one decimal "
                f"and lie inside jsbsim.alpha0_deg ({a['start']} to {a['stop']} deg)",
                angle,
            )
    return path.stem


def check_jsbsim_at_start(cfg: dict) -> str:
    """For the Snakefile: :func:`check_jsbsim_config`; a bad input prints its one line to stderr and exits 1,
    before any job (as :func:`wingrock.inputs.checks.check_at_start`)."""
    try:
        return check_jsbsim_config(cfg)
    except InputError as err:
        print(err, file=sys.stderr)
        sys.exit(1)


def sweep_angles(cfg: dict) -> list[float]:
    """The angles of ``jsbsim.sweep_angles_deg`` (deg, one decimal); ``auto``: every angle of ``jsbsim.alpha0_deg``."""
    s = cfg["alpha0_deg"] if cfg["sweep_angles_deg"] == "auto" else cfg["sweep_angles_deg"]
    if not s["start"] <= s["stop"]:
        raise InputError(f"--config jsbsim.sweep_angles_deg={s}", "start must not lie above stop")
    n = int(math.floor((s["stop"] - s["start"]) / s["step"] + 1e-9)) + 1
    return [round(s["start"] + k * s["step"], 1) for k in range(n)]
