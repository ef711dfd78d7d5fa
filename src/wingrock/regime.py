"""The regime of one aircraft (and reading) over its validity range, in numbers and in plain words.

Sec. III.B of the paper: wing rock sets in where mu changes sign from - to + (a Hopf bifurcation of
the trim); a stable limit cycle is born when p1 < 0 at that point (supercritical), none when p1 > 0
(subcritical: the small cycle is unstable and lies on the stable side). The paper's aircraft is
supercritical; another aircraft may be subcritical, have no onset in its validity range, cross more
than once, or lose the oscillatory Dutch roll at some angles. :func:`classify` decides which, from
scans of the Dutch-roll eigenvalue and of mu, and says it in a sentence for the summary and report.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

__all__ = ["REGIMES", "N_SCAN", "crossings", "classify"]

#: Regimes written to summary.json under "regime".
REGIMES = ("supercritical", "subcritical", "no_onset", "several_onsets", "no_dutch_roll")
#: Points of the scan that brackets the sign changes of Re(Dutch roll) and mu before brentq refines them.
N_SCAN = 81


def crossings(f, lo: float, hi: float, n_scan: int = N_SCAN) -> list[dict]:
    """Every sign change of f on [lo, hi]: a scan of ``n_scan`` points brackets it, brentq refines it
    to 1e-10. ``f`` may return nan where it is undefined (no bracket is taken across a nan).
    Returns [{"alpha0_deg": x, "direction": "up" | "down"}] in increasing x ("up": - to +)."""
    grid = np.linspace(lo, hi, n_scan)
    values = [f(x) for x in grid]
    out = []
    for a, b, fa, fb in zip(grid, grid[1:], values, values[1:]):
        if not (math.isfinite(fa) and math.isfinite(fb)):
            continue
        if fa < 0 <= fb or fa >= 0 > fb:
            out.append({"alpha0_deg": float(brentq(f, a, b, xtol=1e-10)), "direction": "up" if fa < 0 else "down"})
    return out


def _first_up(cross):
    return next((c["alpha0_deg"] for c in cross if c["direction"] == "up"), None)


def _runs(grid, flags):
    """[[first, last], ...] of the consecutive grid points where ``flags`` holds."""
    runs, start = [], None
    for i, flag in enumerate(list(flags) + [False]):
        if flag and start is None:
            start = i
        elif not flag and start is not None:
            runs.append([float(grid[start]), float(grid[i - 1])])
            start = None
    return runs


def classify(grid, dutch_roll_real, eigenvalue_crossings, mu_crossings, p1_at_onset, validity) -> dict:
    """The regime and its statements.

    ``grid`` (deg) and ``dutch_roll_real`` (Re of the Dutch-roll eigenvalue there, nan where the lateral
    mode is not oscillatory) come from the linear scan; the crossings are :func:`crossings` of
    Re(Dutch roll) and of mu; ``p1_at_onset`` is the MTS p1 at the eigenvalue onset (None without one).
    The first matching regime of: no_dutch_roll, several_onsets, no_onset, subcritical, supercritical.
    """
    lo, hi = validity
    onset = _first_up(eigenvalue_crossings)
    real = np.asarray(dutch_roll_real, dtype=float)
    missing = _runs(grid, ~np.isfinite(real))
    statements = []
    if missing:
        where = ", ".join(f"{a:.1f}-{b:.1f} deg" if b > a else f"{a:.1f} deg" for a, b in missing)
        regime = "no_dutch_roll"
        statements.append(f"The lateral mode is not oscillatory at {where} (no oscillatory lateral eigenvalue, or "
                          "omega1^2 <= 0 in Eq. 8): there is no Dutch roll there, and the theory, which is built on "
                          "the Dutch-roll oscillation, does not apply.")
    elif len(mu_crossings) > 1:
        regime = "several_onsets"
        listed = "; ".join(f"{c['alpha0_deg']:.3f} deg ({'- to +' if c['direction'] == 'up' else '+ to -'})"
                           for c in mu_crossings)
        statements.append(f"mu changes sign {len(mu_crossings)} times in [{lo:g}, {hi:g}] deg: {listed}. "
                          "Wing rock sets in and dies out again; each crossing is a Hopf point of its own.")
    elif onset is None or not any(c["direction"] == "up" for c in mu_crossings):
        regime = "no_onset"
        finite = real[np.isfinite(real)]
        if finite.size and np.all(finite < 0):
            state = "stable throughout: the Dutch roll is damped at every angle"
        elif finite.size and np.all(finite > 0):
            state = "unstable throughout: the Dutch roll grows at every angle"
        else:
            state = "the Dutch roll changes stability only from unstable to stable with increasing alpha0"
        statements.append(f"No wing-rock onset in the validity range [{lo:g}, {hi:g}] deg: neither mu nor the "
                          f"real part of the Dutch-roll eigenvalue changes sign from - to +; the trim is {state}.")
    elif p1_at_onset > 0:
        regime = "subcritical"
        statements.append(f"Subcritical Hopf bifurcation at {onset:.3f} deg (p1 = {p1_at_onset:+.4g} > 0): no stable "
                          "small limit cycle is born. Above the onset the motion grows out of the small-amplitude "
                          "theory; below it an unstable limit cycle bounds the disturbances that decay: "
                          "no stable wing rock is predicted.")
    else:
        regime = "supercritical"
        statements.append(f"Supercritical Hopf bifurcation at {onset:.3f} deg (p1 = {p1_at_onset:+.4g} < 0): a stable "
                          "wing-rock limit cycle is born at the onset and grows with alpha0.")
    onset = None if regime == "no_onset" else onset
    return {"regime": regime, "statements": statements, "onset_deg": onset,
            "supercritical": None if onset is None or p1_at_onset is None else bool(p1_at_onset < 0),
            "crossings": {"eigenvalue": eigenvalue_crossings, "mu": mu_crossings},
            "no_dutch_roll_deg": missing}
