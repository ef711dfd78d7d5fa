"""Bifurcations of a continued limit cycle from its Floquet multipliers (numpy only).

Along a branch of periodic orbits one multiplier is always 1 (the direction of the flow). A bifurcation of
the cycle is where one of the others crosses the unit circle:

* a real multiplier through +1: a fold of cycles, where the branch turns back in alpha0 (AUTO labels it LP),
  or, on an orbit that is symmetric under (beta, phi, p, r) -> -(beta, phi, p, r) with a half-period shift
  (both models of the aircraft are, with theta and q even), a symmetry-breaking pitchfork of cycles, where a
  pair of asymmetric cycles branches off while alpha0 keeps its direction (AUTO may label it BP);
* a real multiplier through -1: a period doubling;
* a complex pair through the unit circle: a torus (Neimark-Sacker) bifurcation.

:func:`classify` finds them in the multipliers of consecutive orbits, :func:`stability_statement` says what
the multipliers show along the whole branch, :func:`critical_rate` is the growth rate ln|mu|/T of the
critical multiplier at an angle, and :func:`drift_growth_rate` measures the same rate in a simulation: the
exponential growth of the slow part of the roll away from a symmetric cycle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

__all__ = [
    "MODULUS_TOL",
    "ANGLE_TOL",
    "SYMMETRY_TOL",
    "REPEAT_TOL_DEG",
    "DRIFT_LINEAR_FRACTION",
    "KINDS",
    "Bifurcation",
    "tracks",
    "classify",
    "symmetric_orbits",
    "stability_statement",
    "critical_rate",
    "drift_growth_rate",
    "multiplier_columns",
]

#: Dead band of |mu| - 1: a multiplier crosses the unit circle only between orbits where it lies outside this
#: band on both sides. AUTO's multipliers of these orbits are accurate to about 1e-7, and the multiplier born at
#: a Hopf point starts at 1: without the band its first orbits would flicker across the circle.
MODULUS_TOL = 1e-5
#: A crossing multiplier whose argument lies within this many radians of 0 (of pi) crosses at +1 (at -1);
#: further from the real axis it is a complex pair (torus).
ANGLE_TOL = 1e-3
#: An orbit is symmetric when the mean over the period of every odd state is within this fraction of that
#: state's amplitude (the means of the symmetric orbit vanish; those of an asymmetric one do not).
SYMMETRY_TOL = 1e-6
#: :func:`drift_growth_rate` fits the exponential growth while the drift is below this fraction of the roll
#: amplitude (past it the drift is no longer small and its growth no longer linear).
DRIFT_LINEAR_FRACTION = 0.1
#: Two crossings of one kind closer than this in alpha0 (deg) and in the multiplier are the same one, met twice
#: (AUTO places a fold it meets again on a retraced branch some 1e-5 deg from the first).
REPEAT_TOL_DEG = 1e-4
#: The kinds of cycle bifurcation :func:`classify` reports.
KINDS = ("fold", "pitchfork", "branch_point", "period_doubling", "torus")


@dataclass(frozen=True)
class Bifurcation:
    """A nontrivial multiplier crossing the unit circle between orbits ``orbit`` and ``orbit + 1``.

    ``kind`` is one of :data:`KINDS`, ``alpha0_deg`` and ``multiplier`` are interpolated linearly to where
    |mu| = 1, ``stable_before`` says whether the orbits before the crossing (in branch order) were stable.
    """

    kind: str
    alpha0_deg: float
    multiplier: complex
    orbit: int
    stable_before: bool

    def to_dict(self) -> dict:
        """JSON-ready: kind, alpha0_deg, multiplier as [re, im], its argument (deg), the orbit index."""
        return {
            "kind": self.kind,
            "alpha0_deg": float(self.alpha0_deg),
            "multiplier": [float(self.multiplier.real), float(self.multiplier.imag)],
            "argument_deg": float(math.degrees(np.angle(self.multiplier))),
            "orbit": int(self.orbit),
            "stable_before": bool(self.stable_before),
        }


def tracks(multipliers) -> tuple[np.ndarray, int]:
    """The multipliers of consecutive orbits ordered so that each column follows one multiplier, and the column of
    the trivial multiplier.

    Columns are matched from orbit to orbit (:func:`scipy.optimize.linear_sum_assignment`) to the linear
    extrapolation of the two orbits before, so that a multiplier passing through 1 beside the trivial one, or
    two real ones meeting to form a complex pair, keep their columns. The trivial multiplier is the column whose
    largest distance from 1 over the whole branch is smallest: a multiplier that is merely closest to 1 at one
    orbit may be the one crossing there, or the one born at the Hopf point, which starts at 1.
    """
    m = np.asarray(multipliers, dtype=complex)
    if m.ndim != 2 or len(m) == 0:
        raise ValueError("multipliers must be a non-empty (orbits, states) array")
    out = np.empty_like(m)
    out[0] = m[0]
    for k in range(1, len(m)):
        predicted = 2 * out[k - 1] - out[k - 2] if k >= 2 else out[k - 1]
        _, cols = linear_sum_assignment(np.abs(predicted[:, None] - m[k][None, :]))
        out[k] = m[k][cols]
    trivial = int(np.argmin(np.abs(out - 1).max(axis=0)))
    return out, trivial


def _crossing(g, k):
    """Fraction s in [0, 1] of the step from orbit k to k+1 where g (= |mu| - 1) vanishes."""
    d = g[k + 1] - g[k]
    return 0.0 if d == 0 else float(np.clip(-g[k] / d, 0.0, 1.0))


def _turns(alpha, k) -> bool:
    """Whether alpha0 reverses direction at the step k -> k+1 (compared with the steps before and after)."""
    steps = np.diff(alpha)
    around = steps[max(k - 1, 0) : k + 2]
    around = around[around != 0]
    return bool(len(around) > 1 and (np.sign(around) != np.sign(around[0])).any())


def classify(
    alpha0_deg,
    multipliers,
    *,
    point_type=None,
    symmetric=None,
    modulus_tol: float = MODULUS_TOL,
    angle_tol: float = ANGLE_TOL,
) -> list[Bifurcation]:
    """Every crossing of the unit circle by a nontrivial multiplier along a branch, in branch order.

    ``alpha0_deg`` (orbits,) and ``multipliers`` (orbits, states) are the branch in AUTO's order. The trivial
    multiplier is dropped (:func:`tracks`). A column crosses between the last orbit before and the first after
    where | |mu| - 1 | > ``modulus_tol`` with opposite signs; the crossing is placed by linear interpolation of
    |mu| - 1 on the step between consecutive orbits where it changes sign, and alpha0 and mu are interpolated to
    that point. Its argument gives the kind: within ``angle_tol`` of 0 a real multiplier through +1, within
    ``angle_tol`` of pi one through -1 (period doubling), otherwise a complex pair (torus; the pair is reported
    once, by its member with a positive imaginary part).

    Through +1 the kind is ``"fold"`` if alpha0 turns back there or AUTO labels an orbit of that step or its
    neighbours LP (``point_type``, AUTO's labels per orbit), ``"pitchfork"`` if alpha0 keeps its direction and
    the orbits there are symmetric (``symmetric``, booleans per orbit, :func:`symmetric_orbits`), and
    ``"branch_point"`` otherwise (e.g. without ``symmetric``). A crossing found twice (by two columns in one step,
    or on orbits AUTO follows twice) is reported once.
    """
    alpha = np.asarray(alpha0_deg, dtype=float)
    ordered, trivial = tracks(multipliers)
    if len(alpha) != len(ordered):
        raise ValueError(f"{len(alpha)} angles but {len(ordered)} orbits of multipliers")
    types = np.asarray(point_type if point_type is not None else [""] * len(alpha), dtype=str)
    sym = None if symmetric is None else np.asarray(symmetric, dtype=bool)
    others = [j for j in range(ordered.shape[1]) if j != trivial]
    outside = np.abs(np.delete(ordered, trivial, axis=1)).max(axis=1) > 1 + modulus_tol
    found = []
    for j in others:
        g = np.abs(ordered[:, j]) - 1
        definite = np.flatnonzero(np.abs(g) > modulus_tol)
        for a, b in zip(definite[:-1], definite[1:]):
            if np.sign(g[a]) == np.sign(g[b]):
                continue
            k = a + int(np.flatnonzero(np.sign(g[a : b + 1]) != np.sign(g[a]))[0]) - 1
            s = _crossing(g, k)
            mu = ordered[k, j] + s * (ordered[k + 1, j] - ordered[k, j])
            angle = abs(float(np.angle(mu)))
            if angle_tol < angle < math.pi - angle_tol and mu.imag < 0:
                continue  # the conjugate of a pair reported by its other member
            if angle <= angle_tol:
                window = slice(max(k - 1, 0), k + 3)
                if _turns(alpha, k) or "LP" in types[window]:
                    kind = "fold"
                elif sym is not None and sym[window].all():
                    kind = "pitchfork"
                else:
                    kind = "branch_point"
            elif angle >= math.pi - angle_tol:
                kind = "period_doubling"
            else:
                kind = "torus"
            found.append(
                Bifurcation(kind, float(alpha[k] + s * (alpha[k + 1] - alpha[k])), complex(mu), int(k), not outside[a])
            )
    return _distinct(sorted(found, key=lambda f: (f.orbit, f.alpha0_deg)))


def _distinct(found):
    """``found`` without repeats: one crossing of a kind per step (at a fold the trivial multiplier and the
    crossing one form a Jordan block, and AUTO's pair 1 +- d may both leave the dead band), and one crossing per
    kind and place where AUTO follows the same orbits twice (it can retrace a branch past a fold)."""
    out = []
    for b in found:
        if any(
            b.kind == o.kind
            and (
                abs(b.orbit - o.orbit) <= 1
                or (
                    abs(b.alpha0_deg - o.alpha0_deg) < REPEAT_TOL_DEG
                    and abs(b.multiplier - o.multiplier) < REPEAT_TOL_DEG
                )
            )
            for o in out
        ):
            continue
        out.append(b)
    return out


def symmetric_orbits(means: dict, amplitudes: dict, odd=("beta", "phi"), tol: float = SYMMETRY_TOL) -> np.ndarray:
    """Per orbit, whether the mean over the period of every ``odd`` state is within ``tol`` of its amplitude:
    the necessary condition of the symmetry (beta, phi, ...) -> -(beta, phi, ...) with a half-period shift that
    AUTO's means let one check (``means``, ``amplitudes``: {state: array per orbit})."""
    checks = [np.abs(np.asarray(means[s])) <= tol * np.abs(np.asarray(amplitudes[s])) for s in odd]
    return np.logical_and.reduce(checks)


def stability_statement(alpha0_deg, multipliers, bifurcations) -> str:
    """One sentence on what the nontrivial multipliers show along the whole branch (in AUTO's order, from the Hopf
    point): either that none crosses the unit circle (the cycle keeps its stability) or the crossings, and the
    largest modulus and where. Without a ``|``, since the report puts it into a Markdown table."""
    alpha = np.asarray(alpha0_deg, dtype=float)
    ordered, trivial = tracks(multipliers)
    modulus = np.abs(np.delete(ordered, trivial, axis=1)).max(axis=1)
    lo, hi = float(alpha.min()), float(alpha.max())
    k = int(np.argmax(modulus))
    largest = f"the largest modulus of a nontrivial multiplier is {modulus[k]:.6f} (at {alpha[k]:.3f} deg"
    largest += ", the Hopf end, where the multiplier born there is 1)" if k == 0 else ")"
    if not bifurcations:
        where = "inside" if modulus[k] <= 1 + MODULUS_TOL else "outside"
        verdict = "the cycle is stable" if where == "inside" else "the cycle is unstable"
        return (
            f"every nontrivial Floquet multiplier stays {where} the unit circle over [{lo:.3f}, {hi:.3f}] deg: "
            f"{verdict} along the whole branch; {largest}"
        )
    listed = ", ".join(f"{b.kind} at {b.alpha0_deg:.3f} deg" for b in bifurcations)
    return (
        f"the nontrivial Floquet multipliers cross the unit circle over [{lo:.3f}, {hi:.3f}] deg: {listed}; {largest}"
    )


def critical_rate(alpha0_deg, multipliers, period, at_deg: float) -> dict:
    """The nontrivial multiplier of largest modulus at ``at_deg`` (interpolated linearly in alpha0 between the two
    orbits around it, on the first step of the branch that spans it) and its growth rate ln|mu|/T (1/s): the rate
    at which a small disturbance along it grows (> 0) or decays per unit time. None outside the branch."""
    alpha = np.asarray(alpha0_deg, dtype=float)
    ordered, trivial = tracks(multipliers)
    rest = np.delete(ordered, trivial, axis=1)
    period = np.asarray(period, dtype=float)
    for k in range(len(alpha) - 1):
        a, b = alpha[k], alpha[k + 1]
        if min(a, b) <= at_deg <= max(a, b) and a != b:
            s = (at_deg - a) / (b - a)
            mu = rest[k] + s * (rest[k + 1] - rest[k])
            j = int(np.argmax(np.abs(mu)))
            T = float(period[k] + s * (period[k + 1] - period[k]))
            rate = math.log(abs(mu[j])) / T
            return {
                "alpha0_deg": float(at_deg),
                "multiplier": [float(mu[j].real), float(mu[j].imag)],
                "period": T,
                "growth_rate": rate,
            }
    return None


def drift_growth_rate(t, drift, period: float, start: float, amplitude: float) -> dict:
    """The growth rate (1/s) of the asymmetry of a simulated motion: a least-squares line through ln|C(t)|, where
    C = ``drift`` is the roll averaged over one ``period`` (e.g. :func:`wingrock.numerics.responses.slow_part`,
    the mean that vanishes on the symmetric cycle; nan where it is not defined), from ``start`` (s, past the
    transient onto the cycle) until |C| first exceeds :data:`DRIFT_LINEAR_FRACTION` of the roll ``amplitude``
    (while the drift is small and grows at the rate of the linearisation about the cycle). None when less than
    two periods are left to fit."""
    t, drift = np.asarray(t, dtype=float), np.asarray(drift, dtype=float)
    large = np.flatnonzero(np.abs(np.nan_to_num(drift)) > DRIFT_LINEAR_FRACTION * abs(amplitude))
    end = t[large[0]] if len(large) else t[-1]
    fit = (t >= start) & (t <= end) & np.isfinite(drift) & (drift != 0)
    if not fit.any() or t[fit][-1] - t[fit][0] < 2 * period:
        return None
    slope, _ = np.polyfit(t[fit], np.log(np.abs(drift[fit])), 1)
    return {"growth_rate": float(slope), "t_start": float(t[fit][0]), "t_end": float(t[fit][-1])}


def multiplier_columns(alpha0_deg, multipliers) -> dict[str, np.ndarray]:
    """The table of floquet.csv: ``alpha0_deg`` and, for each orbit's multipliers sorted by decreasing modulus
    (one is the trivial multiplier 1), ``multiplier<i>_re`` and ``multiplier<i>_im``."""
    mult = np.array([sorted(m, key=abs, reverse=True) for m in np.asarray(multipliers, dtype=complex)])
    columns = {"alpha0_deg": np.asarray(alpha0_deg, dtype=float)}
    for i in range(mult.shape[1]):
        columns[f"multiplier{i + 1}_re"], columns[f"multiplier{i + 1}_im"] = mult[:, i].real, mult[:, i].imag
    return columns
