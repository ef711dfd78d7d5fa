"""Where to look: the angles of attack of the figures, the simulations and the continuation.

Each configured angle is a number (deg), ``stated`` (the value the data file's ``[stated]`` section
gives, else ``auto``) or ``auto``, placed from the computed onset (the Hopf point of the Dutch roll):

* Fig. 5: the stable-side and the unstable-side angle, onset + ``OFFSETS_DEG["stable_deg"]`` (negative)
  and onset + ``OFFSETS_DEG["unstable_deg"]``;
* Figs. 2, 3, 6, 7: the limit-cycle angle, onset + ``OFFSETS_DEG["limit_cycle_deg"]``;
* the continuation sweep: the first half degree at least :data:`SWEEP_FIRST_DEG` past the onset, then
  every whole degree up to :data:`SWEEP_SPAN_DEG` past it, on the side where the branch lies (above the
  onset when p1 < 0, below it when p1 > 0); the orbit range from the onset rounded to 0.1 deg to
  :data:`ORBIT_SPAN_DEG` past it, to the half degree.

These constants are the one place the offsets are stated (config/config.yaml refers to them). For the
paper's aircraft (onset 29.24 deg) they give its own angles, 29.1, 29.4 and 31.0 deg, and the sweep 29.5,
30, ..., 36 deg. Without an onset the figure angles are at :data:`NO_ONSET_FRACTIONS` of the validity
range and nothing is continued. Every angle is rounded to the 0.1 deg grid (angles key the results with
one decimal) and kept inside the validity range.
"""

from __future__ import annotations

import math

__all__ = [
    "angle_key",
    "FIGURE_KEYS",
    "OFFSETS_DEG",
    "NO_ONSET_FRACTIONS",
    "SWEEP_FIRST_DEG",
    "SWEEP_SPAN_DEG",
    "ORBIT_SPAN_DEG",
    "place",
]

#: Configuration keys of the figure angles and the stated fields they default to.
FIGURE_KEYS = {"stable_deg": "stable_deg", "unstable_deg": "wing_rock_deg", "limit_cycle_deg": "limit_cycle_deg"}
#: Offsets from the onset of the automatically placed figure angles (deg).
OFFSETS_DEG = {"stable_deg": -0.15, "unstable_deg": 0.15, "limit_cycle_deg": 1.75}
#: Without an onset: figure angles as fractions of the validity range.
NO_ONSET_FRACTIONS = {"stable_deg": 0.25, "unstable_deg": 0.75, "limit_cycle_deg": 0.5}
#: The automatic continuation sweep: its first angle at least this far past the onset (deg), on the half degree...
SWEEP_FIRST_DEG = 0.2
#: ... then every whole degree up to this far past it (deg).
SWEEP_SPAN_DEG = 7.0
#: The automatic orbit range of the continuation: from the onset this far towards the branch (deg).
ORBIT_SPAN_DEG = 7.25


def _grid(x: float) -> float:
    return round(round(x * 10) / 10, 1)


def _clip(x, lo, hi):
    return min(max(x, math.ceil(lo * 10) / 10), math.floor(hi * 10) / 10)


def _figure_angle(key, value, stated, onset, validity):
    lo, hi = validity
    if value == "stated":
        if FIGURE_KEYS[key] in stated:
            return float(stated[FIGURE_KEYS[key]]), "stated"
        value = "auto"
    if value != "auto":
        return float(value), "config"
    if onset is None:
        return _grid(lo + NO_ONSET_FRACTIONS[key] * (hi - lo)), "auto"
    x = _clip(_grid(onset + OFFSETS_DEG[key]), lo, hi)
    # keep each angle on its own side of the onset after rounding
    if key == "stable_deg" and x >= onset:
        x = _grid(x - 0.1)
    elif key != "stable_deg" and x <= onset:
        x = _grid(x + 0.1)
    return _clip(x, lo, hi), "auto"


def _sweep(onset, upward, validity):
    """First half degree >= onset + SWEEP_FIRST_DEG, then whole degrees up to onset + SWEEP_SPAN_DEG (mirrored
    below)."""
    sign = 1 if upward else -1
    start = sign * math.ceil(2 * sign * (onset + sign * SWEEP_FIRST_DEG)) / 2
    far = onset + sign * SWEEP_SPAN_DEG
    angles = [start]
    x = math.floor(start) + 1 if upward else math.ceil(start) - 1
    while (x <= far) if upward else (x >= far):
        angles.append(float(x))
        x += sign
    lo, hi = validity
    return sorted(_grid(a) for a in angles if lo <= a <= hi)


def _band_end(regime, onset):
    """The second Hopf point of a wing-rock band: the first crossing of Re(Dutch roll) from + to - above the
    onset (regime several_onsets), or None."""
    downs = [
        c["alpha0_deg"]
        for c in regime.get("crossings", {}).get("eigenvalue", [])
        if c["direction"] == "down" and c["alpha0_deg"] > onset
    ]
    return min(downs, default=None)


def _orbit_range(onset, upward, validity, end=None):
    """The continuation's orbit range: from the onset ORBIT_SPAN_DEG towards the side of the branch or, where a
    wing-rock band ends at a second Hopf point ``end`` (deg), up to the last 0.1 deg grid point before it, so that
    the branch is followed from one Hopf point to the other (at the second the cycle shrinks to nothing, and a
    range past it would leave AUTO creeping there until its step limit)."""
    lo, hi = validity
    if upward:
        a, b = math.floor(10 * onset) / 10, round(2 * (onset + ORBIT_SPAN_DEG)) / 2
        if end is not None:
            b = math.floor(10 * end) / 10
    else:
        a, b = round(2 * (onset - ORBIT_SPAN_DEG)) / 2, math.ceil(10 * onset) / 10
    return [max(a, lo), min(b, hi)]


def place(config: dict, stated: dict, regime: dict, validity) -> dict:
    """All angles of one aircraft and reading from the configuration and the regime (:mod:`wingrock.model.regime`).

    ``config`` holds ``figure_angles`` (stable_deg, unstable_deg, limit_cycle_deg), ``cases_deg`` (extra
    simulated angles) and ``continuation`` (``sweep_deg``, ``orbit_range_deg``: lists or ``auto``).
    Returns the figure angles with their source (stated, auto, config), the simulated cases (figure
    angles and extra cases, sorted), the sweep and the orbit range (None without an onset).
    """
    onset = regime["onset_deg"]
    figure, source = {}, {}
    for key in FIGURE_KEYS:
        figure[key], source[key] = _figure_angle(key, config["figure_angles"][key], stated, onset, validity)
    cases = sorted({*figure.values(), *(float(a) for a in config["cases_deg"])})
    cont = config["continuation"]
    upward = regime["supercritical"] is not False
    if onset is None:
        sweep, orbit = [], None
    else:
        sweep = (
            _sweep(onset, upward, validity) if cont["sweep_deg"] == "auto" else [float(a) for a in cont["sweep_deg"]]
        )
        end = _band_end(regime, onset) if upward else None
        orbit = (
            _orbit_range(onset, upward, validity, end)
            if cont["orbit_range_deg"] == "auto"
            else [float(a) for a in cont["orbit_range_deg"]]
        )
    return {**figure, "source": source, "cases_deg": cases, "sweep_deg": sweep, "orbit_range_deg": orbit}


def angle_key(alpha0_deg: float) -> str:
    """Summary key of an angle of attack: one decimal ("29.1", "31.0")."""
    return f"{alpha0_deg:.1f}"
