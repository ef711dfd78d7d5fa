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

#: Points of the scan that brackets sign changes before they are refined (by brentq in
#: wingrock.model.linear.crossings; the parameter studies' onsets as roots of the Hurwitz determinant Delta_3, by
#: brentq where the characteristic polynomial does not decide).
N_SCAN = 81

__all__ = ["ROOTS", "frequency", "REGIMES", "N_SCAN", "first_up", "runs", "longest_run", "classify"]

#: Coefficients whose sources give their square: omega1, Omega are its root (nan where it is negative).
ROOTS = ("omega1", "Omega")


def frequency(square: float) -> float:
    """A frequency from its square (omega1, Omega): the root, nan where the square is negative (no oscillation)."""
    return math.sqrt(square) if square >= 0 else math.nan


#: Regimes written to summary.json under "regime".
REGIMES = ("supercritical", "subcritical", "no_onset", "several_onsets", "no_dutch_roll", "undecided")


def first_up(found: list[dict]) -> float | None:
    """The first crossing from - to + of :func:`wingrock.model.linear.crossings` (the onset), or None."""
    return next((c["alpha0_deg"] for c in found if c["direction"] == "up"), None)


def runs(flags) -> list[tuple[int, int]]:
    """(start, stop) index ranges of the consecutive items where ``flags`` holds."""
    out, start = [], None
    for i, flag in enumerate([*flags, False]):
        if flag and start is None:
            start = i
        elif not flag and start is not None:
            out.append((start, i))
            start = None
    return out


def longest_run(grid, flags) -> list[float] | None:
    """[first, last] grid value of the longest run of :func:`runs` (the first of equal ones), or None."""
    best = max(runs(flags), key=lambda r: r[1] - r[0], default=None)
    return None if best is None else [float(grid[best[0]]), float(grid[best[1] - 1])]


def _ranges(grid, flags):
    """[[first, last], ...] of the grid points of each run of :func:`runs`."""
    return [[float(grid[a]), float(grid[b - 1])] for a, b in runs(flags)]


def classify(grid, dutch_roll_real, eigenvalue_crossings, mu_crossings, p1_at_onset, validity) -> dict:
    """The regime and its statements.

    ``grid`` (deg) and ``dutch_roll_real`` (Re of the Dutch-roll eigenvalue there, nan where the lateral
    mode is not oscillatory) come from the linear scan; the crossings are :func:`wingrock.model.linear.crossings` of
    Re(Dutch roll) and of mu; ``p1_at_onset`` is the MTS p1 at the eigenvalue onset (None without one, or
    where the reduction refused there). The first matching regime of: no_dutch_roll, several_onsets, no_onset,
    undecided (an onset whose p1 is None or exactly 0: the third order does not decide its criticality),
    subcritical, supercritical.
    """
    lo, hi = validity
    onset = first_up(eigenvalue_crossings)
    real = np.asarray(dutch_roll_real, dtype=float)
    missing = _ranges(grid, ~np.isfinite(real))
    statements = []
    if missing:
        where = ", ".join(f"{a:.1f}-{b:.1f} deg" if b > a else f"{a:.1f} deg" for a, b in missing)
        regime = "no_dutch_roll"
        statements.append(
            f"The lateral mode is not oscillatory at {where} (no oscillatory lateral eigenvalue, or "
            "omega1^2 <= 0 in Eq. 8): there is no Dutch roll there, and the theory, which is built on "
            "the Dutch-roll oscillation, does not apply."
        )
    elif len(mu_crossings) > 1:
        regime = "several_onsets"
        listed = "; ".join(
            f"{c['alpha0_deg']:.3f} deg ({'- to +' if c['direction'] == 'up' else '+ to -'})" for c in mu_crossings
        )
        statements.append(
            f"mu changes sign {len(mu_crossings)} times in [{lo:g}, {hi:g}] deg: {listed}. "
            "Wing rock sets in and dies out again; each crossing is a Hopf point of its own."
        )
    elif onset is None or first_up(mu_crossings) is None:
        regime = "no_onset"
        finite = real[np.isfinite(real)]
        if finite.size and np.all(finite < 0):
            state = "stable throughout: the Dutch roll is damped at every angle"
        elif finite.size and np.all(finite > 0):
            state = "unstable throughout: the Dutch roll grows at every angle"
        elif onset is None:
            state = "stable at the highest angles: the Dutch roll changes stability only from unstable to stable with increasing alpha0"
        else:
            state = f"damped below {onset:.3f} deg and growing above it, by the Dutch-roll eigenvalue"
        which = (
            "neither mu nor the real part of the Dutch-roll eigenvalue changes sign from - to +"
            if onset is None
            else f"the real part of the Dutch-roll eigenvalue changes sign from - to + at {onset:.3f} deg, but "
            "mu, the theory's damping, does not, so the theory has no onset"
        )
        statements.append(
            f"No wing-rock onset in the validity range [{lo:g}, {hi:g}] deg: {which}; the trim is {state}."
        )
    elif p1_at_onset is None or p1_at_onset == 0:
        regime = "undecided"
        why = (
            "the reduction refused there, so p1 is not known"
            if p1_at_onset is None
            else "p1 = 0 exactly (a degenerate Hopf point, where the fifth order decides)"
        )
        statements.append(
            f"Hopf bifurcation at {onset:.3f} deg whose criticality the third-order theory does not decide: {why}; "
            "neither a stable limit cycle nor its absence is predicted."
        )
    elif p1_at_onset > 0:
        regime = "subcritical"
        statements.append(
            f"Subcritical Hopf bifurcation at {onset:.3f} deg (p1 = {p1_at_onset:+.4g} > 0): no stable "
            "small limit cycle is born. Above the onset the motion grows out of the small-amplitude "
            "theory; below it an unstable limit cycle bounds the disturbances that decay: "
            "no stable wing rock is predicted."
        )
    else:
        regime = "supercritical"
        statements.append(
            f"Supercritical Hopf bifurcation at {onset:.3f} deg (p1 = {p1_at_onset:+.4g} < 0): a stable "
            "wing-rock limit cycle is born at the onset and grows with alpha0."
        )
    onset = None if regime == "no_onset" else onset
    return {
        "regime": regime,
        "statements": statements,
        "onset_deg": onset,
        "supercritical": None if onset is None or p1_at_onset is None or p1_at_onset == 0 else bool(p1_at_onset < 0),
        "crossings": {"eigenvalue": eigenvalue_crossings, "mu": mu_crossings},
        "no_dutch_roll_deg": missing,
    }
