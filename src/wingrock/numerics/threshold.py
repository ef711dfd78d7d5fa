"""Where wing rock starts below a subcritical onset: the disturbance that triggers it.

Below a subcritical Hopf point (p1 > 0) the trim is stable, and the unstable cycle born at the onset bounds the
trim's basin: a disturbance that leaves the motion inside the cycle decays back to the trim, one that puts it
outside grows away from it, into a large stable cycle where the branch folds back into one (wing rock that then
stops only at the fold as alpha0 falls), or out of the small-attitude models' range (a departure) where there
is none. The unstable cycle's beta amplitude along alpha0, from the Hopf point down to the fold of cycles, is
therefore the smallest disturbance that starts wing rock (Kuznetsov, Elements of Applied Bifurcation Theory,
Sec. 3.5; the dangerous boundary of the stability region in Bautin's sense).

* :func:`unstable_cycle`: that threshold from AUTO's branch (the leg from the Hopf point to the first fold),
  with the stable cycle beyond it where the branch has one at the same angle.
* :func:`check_angles`: the angles at which simulations check it (:data:`CHECK_FRACTIONS` of the way from the
  fold to the Hopf point).
* :func:`gust_outcome` and :func:`gust_threshold`: a pure sideslip disturbance beta0 from the trim (zero rates
  and bank, as a side gust leaves it) simulated with the full model; the outcome, and by bisection the smallest
  beta0 that does not return to the trim. A disturbance in beta alone is not a state of the cycle (the cycle's
  bank and rates are not zero where its sideslip peaks), so that threshold differs from the cycle's amplitude by
  a factor of order one, which the summary reports.
* :func:`threshold_summary`: the ``threshold`` part of summary.json.
"""

from __future__ import annotations

import math

import numpy as np

from wingrock.numerics import responses
from wingrock.theory.higher_order import branch_legs

__all__ = [
    "CHECK_FRACTIONS",
    "CHECK_MARGIN",
    "GUST_RTOL",
    "TRIM_FRACTION",
    "CYCLE_RTOL",
    "OUTCOMES",
    "unstable_cycle",
    "check_angles",
    "gust_outcome",
    "gust_threshold",
    "threshold_summary",
]

#: The check angles, as fractions of the way from the fold of cycles to the Hopf point.
CHECK_FRACTIONS = (1 / 3, 2 / 3)
#: The checking simulations start from beta0 = (1 -+ CHECK_MARGIN) times the unstable cycle's beta amplitude: the
#: margin covers the factor between a pure sideslip disturbance and a state of the cycle (see the module
#: docstring), so that the check fails where AUTO's threshold is wrong by more than that.
CHECK_MARGIN = 0.25
#: Relative width of the bisection bracket of :func:`gust_threshold`.
GUST_RTOL = 1e-3
#: A motion returns to the trim when its envelope decays over the final window and its beta amplitude there is
#: below this fraction of the disturbance: inside the unstable cycle the envelope decays all the way (slowly
#: near the onset, where the trim is barely stable).
TRIM_FRACTION = 0.5
#: A steady cycle is the stable cycle past the fold when its beta amplitude is within this fraction of that
#: cycle's (AUTO's where the branch has one there).
CYCLE_RTOL = 0.05
#: The outcomes of a disturbance (:func:`gust_outcome`).
OUTCOMES = ("trim", "wing_rock", "departure", "undecided")


def unstable_cycle(branch: dict, regime: str, hopf_deg: float | None) -> dict | None:
    """The threshold along alpha0 from AUTO's branch (``branch``: branch.csv, in the order continued from the
    Hopf point ``hopf_deg``): the unstable orbits of the leg from the Hopf point to the first fold (leg 0 of
    :func:`wingrock.theory.higher_order.branch_legs`), sorted by alpha0, with the beta amplitude of the stable
    orbit past the fold at the same angle (nan where the branch has none there), the fold and the Hopf point.
    None unless the regime is subcritical and that leg is unstable."""
    a = np.asarray(branch["alpha0_deg"], dtype=float)
    if regime != "subcritical" or a.size < 2 or hopf_deg is None:
        return None
    legs = branch_legs(a)
    beta, stable = np.asarray(branch["beta_amp"], dtype=float), np.asarray(branch["stable"], dtype=float) > 0.5
    first = legs == 0
    if stable[first].any():
        return None
    order = np.argsort(a[first])
    alpha, threshold = a[first][order], beta[first][order]
    beyond = np.full(alpha.size, np.nan)
    past = (legs == 1) & stable
    if past.sum() >= 2:
        pa, pb = a[past], beta[past]
        o = np.argsort(pa)
        inside = (alpha >= pa.min()) & (alpha <= pa.max())
        beyond[inside] = np.interp(alpha[inside], pa[o], pb[o])
    folded = (legs > 0).any()
    return {
        "alpha0_deg": alpha,
        "beta_amp": threshold,
        "stable_cycle_beta_amp": beyond,
        "hopf_deg": float(hopf_deg),
        "fold_deg": float(alpha[0]) if folded else None,
    }


def check_angles(cycle: dict) -> list[float]:
    """The angles of :data:`CHECK_FRACTIONS` between the fold (or the branch's far end without one) and the
    Hopf point."""
    start = _band_start(cycle)
    return [start + f * (cycle["hopf_deg"] - start) for f in CHECK_FRACTIONS]


def _band_start(cycle: dict) -> float:
    """The band's end away from the Hopf point: the fold, or the branch's far end without one."""
    return cycle["fold_deg"] if cycle["fold_deg"] is not None else float(cycle["alpha0_deg"][0])


def gust_outcome(
    field, alpha0_deg: float, beta0: float, settings: responses.Settings, extra_params=(), cycle_beta=None
) -> dict:
    """The full model (``field``: its compiled right-hand side) from the trim disturbed by a sideslip ``beta0``
    (rad, zero bank, pitch and rates) at alpha0 (deg), flown for ``settings.t_end``: ``trim`` (a decaying
    envelope, the final beta amplitude below :data:`TRIM_FRACTION` of beta0), ``wing_rock`` (a steady limit
    cycle: within :data:`CYCLE_RTOL` of ``cycle_beta``, the stable cycle's beta amplitude, where it is given,
    else larger than beta0, grown away from the trim), ``departure`` (the motion leaves the models' range,
    :data:`wingrock.numerics.responses.VALIDITY`) or ``undecided`` (also a decay too slow to tell from a
    steady cycle within the run, as next to the onset, where the trim is barely stable); with the final beta
    amplitude and the time it stopped. ``extra_params``: the field's parameters after alpha0 (rad)."""
    sim, measured = responses.fly(field, [beta0, 0.0, 0.0, 0.0, 0.0, 0.0], alpha0_deg, settings, extra_params)
    out = {"beta0": float(beta0), "status": sim.status, "t_stop": float(sim.t_stop), "beta_amp": None}
    if not sim.ok:
        return {**out, "outcome": "departure" if sim.status == "left_validity" else "undecided"}
    amp = float(measured["beta_amp"])
    if measured["envelope"] in ("decaying", "no_oscillation") and amp < TRIM_FRACTION * abs(beta0):
        kind = "trim"
    elif measured["limit_cycle"] and (
        amp > abs(beta0) if cycle_beta is None else abs(amp / cycle_beta - 1) <= CYCLE_RTOL
    ):
        kind = "wing_rock"
    else:
        kind = "undecided"
    return {**out, "beta_amp": amp, "outcome": kind}


def gust_threshold(
    field, alpha0_deg: float, lo: float, hi: float, settings: responses.Settings, cycle_beta=None
) -> dict | None:
    """The smallest sideslip disturbance that does not return to the trim, by bisection between ``lo`` (which
    must return to it) and ``hi`` (which must not) to a relative width :data:`GUST_RTOL`: {"beta0": the
    bracket's middle, "below": the outcome at its lower end, "above": at its upper end}. None where the ends do
    not bracket it, or where the upper end's outcome is ``undecided`` (``cycle_beta`` as for
    :func:`gust_outcome`)."""

    def outcome(beta0):
        return gust_outcome(field, alpha0_deg, beta0, settings, cycle_beta=cycle_beta)

    below, above = outcome(lo), outcome(hi)
    if below["outcome"] != "trim" or above["outcome"] in ("trim", "undecided"):
        return None
    while above["beta0"] - below["beta0"] > GUST_RTOL * above["beta0"]:
        middle = outcome(0.5 * (below["beta0"] + above["beta0"]))
        if middle["outcome"] == "trim":
            below = middle
        else:
            above = middle
    return {"beta0": 0.5 * (below["beta0"] + above["beta0"]), "below": below, "above": above}


def _angle(x: float, width: float) -> str:
    """alpha0 (deg) to enough digits to tell angles apart within a band ``width`` deg wide."""
    digits = 3 if width <= 0 else max(3, 2 - math.floor(math.log10(width)))
    return f"{x:.{digits}f}"


def threshold_summary(cycle: dict | None, theory: dict, checks: list[dict], t_end: float | None = None) -> dict:
    """``threshold`` of summary.json: where the trim's basin is bounded by an unstable cycle (``cycle``:
    :func:`unstable_cycle`), its range, the thresholds at the check angles (AUTO's cycle amplitude, each theory's
    of ``theory`` {name: amplitude at those angles}, and the simulations ``checks``: for each angle the outcomes
    at (1 -+ :data:`CHECK_MARGIN`) times AUTO's threshold and the bisected gust threshold, flown for ``t_end``
    s), whether those simulations fall on either side of it (``checked``), and a statement."""
    if cycle is None:
        return {
            "exists": False,
            "range_deg": None,
            "fold_deg": None,
            "hopf_deg": None,
            "checked": None,
            "at": [],
            "statement": "No disturbance threshold: below the onset no unstable cycle bounds the trim's basin "
            "(the onset is not subcritical), so the theory and AUTO find nothing but the trim to return to.",
        }
    beyond = cycle["stable_cycle_beta_amp"]
    at = []
    for k, check in enumerate(checks):
        a = check["alpha0_deg"]
        entry = {
            "alpha0_deg": a,
            "auto_beta_amp": float(np.interp(a, cycle["alpha0_deg"], cycle["beta_amp"])),
            **{f"{name}_beta_amp": (None if not np.isfinite(v[k]) else float(v[k])) for name, v in theory.items()},
            **check,
        }
        at.append(entry)
    lo = _band_start(cycle)
    width = cycle["hopf_deg"] - lo
    wing_rock = np.isfinite(beyond).any()
    words = ", ".join(
        f"{e['auto_beta_amp']:.3f} rad at {_angle(e['alpha0_deg'], width)} deg"
        + ("" if e.get("gust") is None else f" (a pure sideslip gust of {e['gust']['beta0']:.3f} rad)")
        for e in at
    )
    checked = bool(at) and all(
        e["below"]["outcome"] == "trim" and e["above"]["outcome"] not in ("trim", "undecided") for e in at
    )
    undecided = [e for e in at if "undecided" in (e["below"]["outcome"], e["above"]["outcome"])]
    verdict = (
        ""
        if not undecided
        else " The simulations of " + ("" if t_end is None else f"{t_end:g} s ")
        + "at " + ", ".join(f"{_angle(e['alpha0_deg'], width)} deg" for e in undecided)
        + f" do not settle: within a band {width:.3g} deg wide the trim is barely stable, and the decay is too "
        "slow to tell from a cycle."
    )  # fmt: skip
    return {
        "exists": True,
        "range_deg": [lo, cycle["hopf_deg"]],
        "fold_deg": cycle["fold_deg"],
        "hopf_deg": cycle["hopf_deg"],
        "stable_cycle_beyond": bool(wing_rock),
        "checked": checked,
        "at": at,
        "statement": (
            f"Below the subcritical onset ({_angle(cycle['hopf_deg'], width)} deg) down to "
            + (
                f"the fold of cycles ({_angle(lo, width)} deg)"
                if cycle["fold_deg"] is not None
                else f"{_angle(lo, width)} deg"
            )
            + " the trim is stable but an unstable cycle bounds its basin: a disturbance beyond it does not "
            + "return to the trim, "
            + (
                "it grows into the large wing-rock cycle past the fold"
                if wing_rock
                else "it departs (no stable cycle beyond it on the branch)"
            )
            + f". Its beta amplitude, the smallest disturbance that does not return to the trim: {words}."
            + verdict
        ),  # fmt: skip
    }
