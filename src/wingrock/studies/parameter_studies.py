"""Parameter studies on the parametric model: sensitivities, the stability map and uncertainty.

Everything here evaluates :class:`wingrock.model.parametric.ParametricModel` (derived once per aircraft form) for
many vectors of the data file's numbers, with no sympy:

* :func:`sensitivity_rows`: the exact derivative of the onset, of p1 at the onset and of the fifth-order
  beta amplitude at the limit-cycle angle with respect to every number, and the change per 10 % change of
  the number, ranked by the onset's.
* :func:`map_points` and :func:`merge_map`: the one- and two-parameter picture of the bifurcation-analysis
  practice (Goman, Zagainov & Khramtsovsky, Prog. Aerosp. Sci. 33, 1997): the onset curve alpha0*(P) over a
  range of one number P, p1 along it (supercritical where p1 < 0, subcritical where p1 > 0), the Bautin
  (generalised Hopf) points where p1 = 0 with the quintic coefficient p5 there, and the fifth-order beta
  amplitude over (P, alpha0). At a Bautin point with p5 < 0 a fold of cycles (a saddle-node of limit
  cycles) is born on the subcritical side: there the stable large cycle coexists with the stable trim, the
  hysteresis of a dangerous onset (Kuznetsov, Elements of Applied Bifurcation Theory, Sec. 8.3). The
  normal form's fold of cycles (:func:`wingrock.theory.higher_order.fold` of each variant) bounds that
  bistable band below the onset curve; :func:`fold_start` places AUTO's two-parameter continuation of it and
  :func:`fold_check` and :func:`bistable_band` compare the two and describe the band.
* :func:`design`, :func:`evaluate_rows` and :func:`analyse_samples`: uncertainty propagation of declared
  uncertainties by a scrambled Sobol' sequence in Saltelli's design (A, B and the D matrices A_B^(i)), with
  quantiles, regime probabilities, first-order and total Sobol' indices (Saltelli et al., Comput. Phys.
  Commun. 181, 2010, Eq. (b) of Table 2 for S_i and Jansen's estimator for S_Ti, the formulas of
  ``SALib.analyze.sobol``) and their standard errors. The indices are taken over every block of the design:
  the onset's are those of the onset censored to the validity range (:func:`censored_onset`), which every
  variant has, so that no sample is selected away; an output some variant lacks gets no indices at all.
"""

from __future__ import annotations

import math

import numpy as np

from wingrock.model import parametric
from wingrock.model.parametric import ParametricModel
from wingrock.model.regime import REGIMES

__all__ = [
    "RELATIVE_CHANGE",
    "QUANTILES",
    "BOOTSTRAP",
    "REGIMES",
    "AUTO_TOLERANCE_DEG",
    "MAP_COLUMNS",
    "FOLD_BAUTIN_MARGIN",
    "FOLD_ORDER",
    "SENSITIVITY_COLUMNS",
    "RESULT_COLUMNS",
    "SOBOL_OUTPUTS",
    "MIN_BLOCKS",
    "Uncertainty",
    "limit_cycle_angle",
    "first_onset",
    "censored_onset",
    "sensitivity_rows",
    "map_parameter",
    "map_values",
    "map_axis",
    "map_points",
    "criticality",
    "merge_map",
    "auto_check",
    "fold_start",
    "fold_check",
    "bistable_band",
    "design",
    "design_columns",
    "design_parameters",
    "evaluate_rows",
    "result_table",
    "join_samples",
    "sample_rows",
    "sobol_indices",
    "analyse_samples",
]

#: The order of the map's fold of cycles: near a Bautin point p5 is small and the seventh-order term decides the
#: fold's place (the fifth order's error exceeds the bistable band's width there); derive_model expands to it.
FOLD_ORDER = 9
#: AUTO's fold curve stops this fraction of the subcritical stretch's width short of the Bautin point, where the
#: fold's cycle shrinks to zero and the fold's extended system becomes singular (:func:`fold_start`).
FOLD_BAUTIN_MARGIN = 0.03
#: The per-value columns of the map (map.csv, besides ``value`` and ``kind``).
MAP_COLUMNS = ("onset_deg", "p1", "p5", "l2", "fold_deg")
#: The change of a number for the "per 10 %" columns of the sensitivity table.
RELATIVE_CHANGE = 0.1
#: Quantiles of the uncertainty study.
QUANTILES = (0.05, 0.5, 0.95)
#: Bootstrap resamples of the standard errors (fixed seed: the study's seed).
BOOTSTRAP = 200
#: The largest difference (deg) between the map's onset curve and AUTO's continuation of the Hopf point.
AUTO_TOLERANCE_DEG = 0.01
#: Columns of sensitivity.csv.
SENSITIVITY_COLUMNS = (
    "rank",
    "name",
    "value",
    "d_onset_deg",
    "onset_deg_per_10pct",
    "d_p1",
    "p1_per_10pct",
    "d_beta_amp",
    "beta_amp_per_10pct",
    "d_margin",
    "margin_per_10pct",
)
#: The results of each variant (samples.csv after row, block, matrix and the uncertain numbers).
RESULT_COLUMNS = (
    "regime",
    "onset_deg",
    "onset_censored_deg",
    "p1",
    "beta_amp",
    "phi_amp",
    "theta_mean",
    "lateral_freq",
    "cause",
)
#: The outputs of uncertainty.json's Sobol' indices (columns of samples.csv): the censored onset, defined for
#: every variant, and the fifth-order beta amplitude at the limit-cycle angle (0 where the trim is stable).
SOBOL_OUTPUTS = ("onset_censored_deg", "beta_amp")
#: Fewest blocks of Saltelli's design the Sobol' indices are estimated from.
MIN_BLOCKS = 8


def limit_cycle_angle(configured, analysis_json) -> float:
    """The angle of the amplitude results: the configured one, or (``auto``) the figures' limit-cycle angle of
    the reading, read from ``analysis_json`` (analysis/<reading>/summary.json)."""
    if configured != "auto":
        return float(configured)
    from wingrock.files import read_json

    return float(read_json(analysis_json)["angles"]["limit_cycle_deg"])


def first_onset(model: ParametricModel, P=None) -> float | None:
    """The first - to + crossing of Re(lambda_DR) in the validity range (deg), or None."""
    from wingrock.model.regime import first_up

    return first_up(parametric.onsets(model, P).crossings)


def censored_onset(scan: parametric.Onsets, validity) -> float:
    """The onset censored to the validity range ``validity`` = (alpha0_min, alpha0_max) (deg), which every
    variant has: the onset (first - to + crossing of Re lambda_DR on the linear ``scan``,
    :func:`wingrock.model.parametric.onsets`) where there is one; without one, alpha0_min where the Dutch roll
    is undamped (Re lambda_DR >= 0) at alpha0_min (left-censored: wing rock from the range's lower end on, any
    onset lies at or below it), else alpha0_max (right-censored: no onset below alpha0_max; the Dutch roll is
    damped throughout, or not oscillatory at alpha0_min). Its variance decomposition is defined on every
    sample, so the Sobol' indices need no selection of the variants that have an onset."""
    from wingrock.model.regime import first_up

    onset = first_up(scan.crossings)
    if onset is not None:
        return float(onset)
    lo, hi = validity
    return float(lo) if scan.dutch_roll_real[0] >= 0 else float(hi)


# -- sensitivities -----------------------------------------------------------------------------------------


def sensitivity_rows(model: ParametricModel, *, limit_cycle_deg: float | None, P=None) -> tuple[list[dict], dict]:
    """One row per number of the data file, ranked by the absolute onset change per 10 % (without an onset:
    by the change of the largest Re lambda_DR, the "margin" of :func:`wingrock.model.parametric.sensitivities`), and
    the values the derivatives belong to. Columns :data:`SENSITIVITY_COLUMNS` (nan where a quantity does not
    exist)."""
    P = model.nominal if P is None else np.asarray(P, dtype=float)
    s = parametric.sensitivities(model, P, limit_cycle_deg=limit_cycle_deg)
    nan = np.full(len(model.names), np.nan)
    keys = ("onset_deg", "p1", "beta_amp", "margin")
    cols = {key: nan if s[key] is None else np.asarray(s[key], dtype=float) for key in keys}
    ranking = cols["onset_deg"] if s["onset_deg"] is not None else cols["margin"]
    order = np.argsort(-np.nan_to_num(np.abs(ranking * P), nan=-1.0), kind="stable")
    rows = []
    for rank, j in enumerate(order, 1):
        row = {"rank": rank, "name": model.names[j], "value": float(P[j])}
        for key in keys:
            row[f"d_{key}"] = float(cols[key][j])
            row[f"{key}_per_10pct"] = float(cols[key][j] * RELATIVE_CHANGE * P[j])
        rows.append(row)
    return rows, s["values"]


# -- the stability map -----------------------------------------------------------------------------------


def map_parameter(configured: str, sensitivity: dict) -> str:
    """The map's number: the configured name, or (``auto``) the first of sensitivity.json's ranking (the
    largest onset change per 10 %, or without an onset the largest change of the Dutch roll's margin)."""
    return sensitivity["ranked"][0]["name"] if configured == "auto" else configured


def map_values(model: ParametricModel, name: str, half_width: float, points: int) -> np.ndarray:
    """The values of number ``name`` on the map: its nominal value +- ``half_width`` relative (absolute for a
    number that is zero), ``points`` of them, evenly spaced, inside the number's plausible range
    (:func:`wingrock.inputs.aircraft.plausible_range`; the start-up checks refuse a configured range that leaves it,
    an ``auto`` number's range is cut to it)."""
    from wingrock.inputs.aircraft import plausible_range

    nominal = model.nominal[model.index[name]]
    span = half_width * (abs(nominal) if nominal != 0 else 1.0)
    lo, hi = plausible_range(name)
    margin = 1e-6 * (hi - lo) if math.isfinite(hi - lo) else 0.0
    return np.linspace(max(nominal - span, lo + margin), min(nominal + span, hi - margin), points)


def map_axis(model: ParametricModel, config: dict, sensitivity: dict) -> tuple[str, np.ndarray]:
    """The map's number and its values from the configuration's ``study.map`` (``config``) and
    sensitivity.json: :func:`map_parameter` and :func:`map_values`."""
    name = map_parameter(config["parameter"], sensitivity)
    return name, map_values(model, name, config["half_width"], config["points"])


def _with(model: ParametricModel, name: str, value: float) -> np.ndarray:
    P = model.nominal.copy()
    P[model.index[name]] = value
    return P


class _Variant:
    """One variant's reduction to ``order`` (at most the model's), as :func:`wingrock.theory.higher_order.fold`
    reads it."""

    def __init__(self, model: ParametricModel, P, order: int = FOLD_ORDER):
        self.model, self.P, self.order = model, P, min(order, model.order)

    def normal_form(self, alpha0_deg: float):
        return parametric.try_reduction(self.model, alpha0_deg, self.P, self.order)[0]


def _hopf(model: ParametricModel, P, folds: bool = True) -> dict:
    """The first onset of a variant with p1 (order 3) and p5, l2 (order 5) there, and below a subcritical onset
    the normal form's fold of cycles at :data:`FOLD_ORDER` (at most the model's; :func:`wingrock.theory.higher_order.fold`
    between the onset and the validity range's start); nan where none."""
    from wingrock.theory.higher_order import fold

    onset = first_onset(model, P)
    out = {"onset_deg": math.nan, "p1": math.nan, "p5": math.nan, "l2": math.nan, "fold_deg": math.nan}
    if onset is None:
        return out
    out["onset_deg"] = onset
    nf, _ = parametric.try_reduction(model, onset, P, 5)
    if nf is not None:
        out.update(p1=nf.p1, p5=nf.p5, l2=nf.l2)
        if folds and nf.p1 > 0:
            folded = fold(_Variant(model, P), onset, model.validity[0])
            out["fold_deg"] = math.nan if folded is None else folded
    return out


def map_points(model: ParametricModel, name: str, values, alpha0_deg) -> dict:
    """For each value of number ``name``: the onset, p1, p5 and l2 there, the normal form's fold of cycles below
    a subcritical onset (``fold_deg``), and the fifth-order beta amplitude at each alpha0 of ``alpha0_deg``
    (nan: no stable cycle of the fifth order). Arrays keyed by column."""
    values = np.asarray(values, dtype=float)
    alpha0_deg = np.asarray(alpha0_deg, dtype=float)
    curve = {k: [] for k in MAP_COLUMNS}
    amp = np.full((len(values), len(alpha0_deg)), np.nan)
    for i, v in enumerate(values):
        P = _with(model, name, v)
        for k, x in _hopf(model, P).items():
            curve[k].append(x)
        for j, a in enumerate(alpha0_deg):
            nf, _ = parametric.try_reduction(model, a, P, 5)
            A = None if nf is None else nf.steady_amplitude()
            if A is not None:
                amp[i, j] = nf.half_peak_to_peak(A)[0]
    return {"value": values, **{k: np.array(v) for k, v in curve.items()}, "beta_amp": amp}


def criticality(points: dict) -> np.ndarray:
    """Per value of P: ``supercritical`` (p1 < 0 at the onset), ``subcritical`` (p1 > 0), ``none`` (no
    onset, or the reduction refused)."""
    p1 = np.asarray(points["p1"], dtype=float)
    return np.where(
        ~np.isfinite(points["onset_deg"]) | ~np.isfinite(p1),
        "none",
        np.where(p1 < 0, "supercritical", np.where(p1 > 0, "subcritical", "degenerate")),
    )


def auto_check(curve: dict, model: ParametricModel, name: str) -> dict:
    """The onset curve against AUTO's: at each AUTO point (P, alpha0*) the parametric model's onset at that P
    (root of Re lambda_DR nearest to AUTO's), the largest difference and whether it is within
    :data:`AUTO_TOLERANCE_DEG`. ``curve``: hopf_curve.csv (empty: no check)."""
    if len(curve["value"]) == 0:
        return {"points": 0, "max_abs_difference_deg": None, "tolerance_deg": AUTO_TOLERANCE_DEG, "within": None}
    lo, hi = model.validity
    inside = [(v, a) for v, a in zip(curve["value"], curve["alpha0_deg"]) if lo < a < hi]
    diffs = []
    for value, a in inside:
        found = [c["alpha0_deg"] for c in parametric.onsets(model, _with(model, name, value)).crossings]
        diffs.append(min((abs(x - a) for x in found), default=math.inf))
    worst = float(np.max(diffs)) if diffs else math.nan
    return {
        "points": len(diffs),
        "outside_validity": len(curve["value"]) - len(diffs),
        "max_abs_difference_deg": worst if math.isfinite(worst) else None,
        "tolerance_deg": AUTO_TOLERANCE_DEG,
        "within": bool(worst <= AUTO_TOLERANCE_DEG) if diffs else None,
        "range": [float(np.min(curve["value"])), float(np.max(curve["value"]))],
    }


def merge_map(model: ParametricModel, name: str, points: dict, kind=None) -> dict:
    """The map's summary: the onset curve's stretches (supercritical, subcritical, none: ``kind``, the
    :func:`criticality` of ``points``, computed when not given) and every Bautin point (p1 = 0 on the curve,
    refined by brentq in the number) with alpha0, p5, l2 and what its sign means."""
    from scipy.optimize import brentq

    v, p1 = points["value"], points["p1"]

    def p1_at(x):
        return _hopf(model, _with(model, name, x), folds=False)["p1"]

    bautin = []
    for a, b, fa, fb in zip(v, v[1:], p1, p1[1:]):
        if np.isfinite(fa) and np.isfinite(fb) and fa * fb < 0:
            x = brentq(p1_at, a, b, xtol=1e-12 * max(1.0, abs(a)), rtol=1e-12)
            h = _hopf(model, _with(model, name, x), folds=False)
            fold = h["p5"] < 0
            bautin.append(
                {
                    "value": float(x),
                    "alpha0_deg": float(h["onset_deg"]),
                    "p5": float(h["p5"]),
                    "l2": float(h["l2"]),
                    "fold_of_cycles": bool(fold),
                    "statement": (
                        f"Bautin point at {name} = {x:.6g}, alpha0 = {h['onset_deg']:.4f} deg: "
                        f"p1 = 0 and p5 = {h['p5']:+.4g}"
                        + (
                            " < 0: a fold of cycles is born on the subcritical side (a stable large "
                            "cycle beside the stable trim, hysteresis)."
                            if fold
                            else " > 0: no fold of stable cycles is born; the cycles past it are "
                            "unstable to fifth order."
                        )
                    ),
                }
            )
    kind = criticality(points) if kind is None else kind
    stretches = []
    for i, k in enumerate(kind):
        if stretches and stretches[-1]["kind"] == k:
            stretches[-1]["to"] = float(v[i])
        else:
            stretches.append({"kind": str(k), "from": float(v[i]), "to": float(v[i])})
    return {
        "parameter": name,
        "nominal": float(model.nominal[model.index[name]]),
        "range": [float(v[0]), float(v[-1])],
        "stretches": stretches,
        "bautin": bautin,
    }


def fold_start(summary: dict, points: dict) -> tuple[float, tuple[float, float]] | None:
    """Where AUTO starts the fold of cycles of the map's first Bautin point with p5 < 0 (``summary``:
    :func:`merge_map`; ``points``: :func:`map_points` with ``kind``): the map's value of P nearest the middle of
    the subcritical stretch next to the Bautin point that has a normal-form fold, and that stretch's range
    (from :data:`FOLD_BAUTIN_MARGIN` of its width past the Bautin point to its far end); None without such a
    point."""
    v, kind, folded = (np.asarray(points[k]) for k in ("value", "kind", "fold_deg"))
    for b in summary["bautin"]:
        if not b["fold_of_cycles"]:
            continue
        i = int(np.searchsorted(v, b["value"]))  # v[i - 1] < value < v[i]
        step = 1 if i < len(v) and kind[i] == "subcritical" else -1
        j = i if step == 1 else i - 1
        stretch = []
        while 0 <= j < len(v) and kind[j] == "subcritical":
            stretch.append(j)
            j += step
        usable = [k for k in stretch if np.isfinite(folded[k])]
        if not usable:
            continue
        far = float(v[stretch[-1]])
        middle = 0.5 * (b["value"] + far)
        start = min(usable, key=lambda k: abs(v[k] - middle))
        # AUTO's steps shrink without end where the fold's cycle shrinks onto the Bautin point: stop short of it
        near = b["value"] + FOLD_BAUTIN_MARGIN * (far - b["value"])
        return float(v[start]), (min(near, far), max(near, far))
    return None


def fold_check(curve: dict, model: ParametricModel, name: str, bautin_value: float | None, points: int = 12) -> dict:
    """The normal form's fold of cycles against AUTO's (``curve``: fold_curve.csv, empty: no check): at up to
    ``points`` of AUTO's points, evenly spread over the curve, the normal form's fold for that value of P at
    :data:`FOLD_ORDER` (``normal_form_deg``, the map's) and at the fifth order (``fifth_order_deg``), with the
    distance from the Bautin point; rows sorted by that distance (nearest first)."""
    from wingrock.theory.higher_order import fold

    value, alpha0 = (np.asarray(curve[k], dtype=float) for k in ("value", "alpha0_deg"))
    order = min(FOLD_ORDER, model.order)
    if len(value) == 0 or bautin_value is None:
        return {"points": 0, "order": order, "rows": [], "max_abs_difference_deg": None}
    rows = []
    for k in np.unique(np.linspace(0, len(value) - 1, points).round().astype(int)):
        P = _with(model, name, value[k])
        h = _hopf(model, P)
        fifth = fold(_Variant(model, P, 5), h["onset_deg"], model.validity[0]) if math.isfinite(h["p1"]) else None
        rows.append(
            {
                "value": float(value[k]),
                "distance": float(abs(value[k] - bautin_value)),
                "onset_deg": h["onset_deg"],
                "auto_deg": float(alpha0[k]),
                "normal_form_deg": h["fold_deg"],
                "difference_deg": h["fold_deg"] - float(alpha0[k]),
                "fifth_order_deg": math.nan if fifth is None else fifth,
                "fifth_order_difference_deg": math.nan if fifth is None else fifth - float(alpha0[k]),
            }
        )
    rows.sort(key=lambda r: r["distance"])
    diffs = [abs(r["difference_deg"]) for r in rows if math.isfinite(r["difference_deg"])]
    return {
        "points": len(rows),
        "order": order,
        "rows": rows,
        "max_abs_difference_deg": max(diffs) if diffs else None,
    }


def bistable_band(points: dict, curve: dict, name: str) -> dict | None:
    """The band of alpha0 below a subcritical onset where the stable trim and the large stable cycle coexist,
    between the onset curve and the fold of cycles: AUTO's fold (``curve``: fold_curve.csv, interpolated in P)
    where it covers the value of P, else the normal form's (``points``: the map's ``fold_deg``). None where
    the map has no fold."""
    v, onset, nf_fold = (np.asarray(points[k], dtype=float) for k in ("value", "onset_deg", "fold_deg"))
    av, aa = (np.asarray(curve[k], dtype=float) for k in ("value", "alpha0_deg"))
    order = np.argsort(av)
    av, aa = av[order], aa[order]
    if len(av) > 1:
        covered, auto = (v >= av[0]) & (v <= av[-1]), np.interp(v, av, aa)
    else:
        covered, auto = np.zeros(v.shape, bool), np.full(v.shape, np.nan)
    fold = np.where(covered, auto, nf_fold)
    width = onset - fold
    ok = np.isfinite(width)
    if not ok.any():
        return None
    k = int(np.nanargmax(np.where(ok, width, np.nan)))
    lo, hi = float(v[ok].min()), float(v[ok].max())
    return {
        "range": [lo, hi],
        "max_width_deg": float(width[k]),
        "at_value": float(v[k]),
        "onset_deg": float(onset[k]),
        "fold_deg": float(fold[k]),
        "source": "AUTO" if covered[k] else "normal form",
        "statement": (
            f"For {name} from {lo:.4g} to {hi:.4g} the onset is subcritical with a fold of cycles below it: "
            f"between the fold and the onset the stable trim and a large stable wing-rock cycle coexist (a band "
            f"up to {width[k]:.3g} deg wide, at {name} = {v[k]:.4g}: fold {fold[k]:.3f} deg, onset "
            f"{onset[k]:.3f} deg). Wing rock starts at the onset as alpha0 rises and stops only at the fold as "
            "it falls; inside the band a disturbance larger than the unstable cycle starts it."
        ),
    }


# -- uncertainty ---------------------------------------------------------------------------------------------


class Uncertainty(dict):
    """{number name: {"kind": "relative" | "absolute", "amount": float, "distribution": "normal" | "uniform"}}.
    Normal: standard deviation = amount (times |nominal| if relative); uniform: half-width = amount."""

    def sigma(self, model: ParametricModel) -> np.ndarray:
        return np.array(
            [
                u["amount"] * (abs(model.nominal[model.index[n]]) if u["kind"] == "relative" else 1.0)
                for n, u in self.items()
            ]
        )


def design(model: ParametricModel, uncertainty: Uncertainty, samples: int, seed: int) -> dict:
    """Saltelli's design: a scrambled Sobol' sequence of dimension 2 D (``seed``) gives A and B (``samples``
    rows each, D uncertain numbers), and A_B^(i) is A with column i from B. Rows are returned block by block
    (A_j, A_B^(1)_j, ..., A_B^(D)_j, B_j), as SALib orders them (``calc_second_order=False``): {"P": (rows,
    numbers) full parameter vectors, "block": (rows,), "matrix": (rows,) "A", "AB1", ..., "B"}. ``samples``
    must be a power of two: the first 2^m points of a Sobol' sequence are balanced, other counts are not
    (ValueError)."""
    from scipy.stats import norm, qmc

    m = int(round(math.log2(samples))) if samples > 0 else 0
    if 2**m != samples:
        raise ValueError(f"the samples of Saltelli's design must be a power of two, not {samples}")
    names = list(uncertainty)
    D = len(names)
    if D == 0:
        return {
            "names": [],
            "P": np.empty((0, len(model.names))),
            "block": np.empty(0, int),
            "matrix": np.empty(0, str),
        }
    u = qmc.Sobol(d=2 * D, scramble=True, seed=seed).random_base2(m)
    u = np.clip(u, 1e-12, 1 - 1e-12)
    nominal = np.array([model.nominal[model.index[n]] for n in names])
    sigma = uncertainty.sigma(model)
    normal = np.array([uncertainty[n]["distribution"] == "normal" for n in names])
    x = np.where(
        normal,
        nominal + sigma * norm.ppf(u.reshape(samples, 2, D)),
        nominal + sigma * (2 * u.reshape(samples, 2, D) - 1),
    )
    A, B = x[:, 0], x[:, 1]
    blocks = [A[:, None, :]]
    for i in range(D):
        AB = A.copy()
        AB[:, i] = B[:, i]
        blocks.append(AB[:, None, :])
    blocks.append(B[:, None, :])
    X = np.concatenate(blocks, axis=1).reshape(-1, D)
    P = np.repeat(model.nominal[None, :], len(X), axis=0)
    P[:, [model.index[n] for n in names]] = X
    labels = ["A", *[f"AB{i + 1}" for i in range(D)], "B"]
    return {"names": names, "P": P, "block": np.repeat(np.arange(samples), D + 2), "matrix": np.array(labels * samples)}


def design_columns(model: ParametricModel, d: dict) -> dict:
    """design.csv: row, block, matrix and the value of each uncertain number (the others are nominal)."""
    return {
        "row": np.arange(len(d["P"])),
        "block": d["block"],
        "matrix": d["matrix"],
        **{n: d["P"][:, model.index[n]] for n in d["names"]},
    }


def design_parameters(model: ParametricModel, design: dict) -> np.ndarray:
    """Full parameter vectors of the rows of design.csv (read by :func:`wingrock.files.read_table`)."""
    P = np.repeat(model.nominal[None, :], len(design["row"]), axis=0)
    for name in design:
        if name in model.index:
            P[:, model.index[name]] = design[name]
    return P


def result_table(rows: list[dict]) -> dict:
    """The columns of :data:`RESULT_COLUMNS` of :func:`evaluate_rows`' rows (None as nan)."""
    return {k: [math.nan if r[k] is None else r[k] for r in rows] for k in RESULT_COLUMNS}


def join_samples(design: dict, chunks: list[dict], names: list[str]) -> dict:
    """samples.csv: the design's columns and each variant's results (the chunks, in row order)."""
    results = {k: np.concatenate([c[k] for c in chunks]) if chunks else np.empty(0) for k in ("row", *RESULT_COLUMNS)}
    if not np.array_equal(results["row"], design["row"]):
        raise ValueError("the evaluated chunks do not cover the design's rows in order")
    return {
        "row": design["row"].astype(int),
        "block": design["block"].astype(int),
        "matrix": design["matrix"],
        **{n: design[n] for n in names},
        **{k: results[k] for k in RESULT_COLUMNS},
    }


def sample_rows(samples: dict) -> list[dict]:
    """The rows of samples.csv as dicts with None for empty cells (the form :func:`analyse_samples` takes)."""

    def cell(v):
        if isinstance(v, (float, np.floating)):
            return None if not math.isfinite(v) else float(v)
        return str(v)

    keys = ("matrix", *RESULT_COLUMNS)
    return [{k: cell(samples[k][i]) for k in keys} for i in range(len(samples["row"]))]


def evaluate_rows(model: ParametricModel, P, *, limit_cycle_deg: float | None, progress=None) -> list[dict]:
    """:func:`wingrock.model.parametric.evaluate` of each row of ``P``, its :func:`censored_onset` (the model's
    validity range), and the cause of a missing onset or cycle:
    ``no_onset``, ``refused_at_onset`` or ``refused_at_limit_cycle`` (the reduction engine refused), ``no_cycle``
    (mu > 0 at the limit-cycle angle but no stable cycle of the fifth order: a subcritical onset, or past the
    fold of the truncated equation), joined by ``+``, or ``-``. Where the trim is stable at the limit-cycle angle (mu < 0) the amplitudes are
    zero: disturbances decay. ``progress(fmt, *args)`` is told every tenth of the rows."""
    out = []
    P = np.atleast_2d(P)
    step = max(1, len(P) // 10)
    scans = parametric.onsets(model, P) if len(P) else []  # the linear scans of all rows at once
    for i, (row, scan) in enumerate(zip(P, scans)):
        if progress and i % step == 0:
            progress("variant %d of %d", i + 1, len(P))
        v = parametric.evaluate(model, row, limit_cycle_deg=limit_cycle_deg, scan=scan)
        causes = [
            c
            for c, missing in (
                ("no_onset", v.onset_deg is None),
                ("refused_at_onset", v.onset_deg is not None and v.p1 is None),
                ("refused_at_limit_cycle", v.refused is not None and v.p1 is not None),
                ("no_cycle", v.refused is None and v.beta_amp is None),
            )
            if missing
        ]
        cause = "+".join(causes)
        out.append(
            {
                "regime": v.regime,
                "onset_deg": v.onset_deg,
                "onset_censored_deg": censored_onset(scan, model.validity),
                "p1": v.p1,
                "beta_amp": v.beta_amp,
                "phi_amp": v.phi_amp,
                "theta_mean": v.theta_mean,
                "lateral_freq": v.lateral_freq,
                "cause": cause or "-",
            }
        )
    return out


def _sobol_indices(y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """First-order and total indices from Saltelli blocks y (blocks, D + 2): A, A_B^(1..D), B.

    The formulas of ``SALib.analyze.sobol``: the outputs centred on the mean of every evaluation (the
    estimators are invariant to a shift in expectation, their variance is not: an onset of 29 +- 3 deg would
    otherwise carry the 29^2 in every product), V the variance of A and B together (1 / (2 N)), S_i =
    mean(f_B (f_ABi - f_A)) / V (Saltelli 2010) and S_Ti = mean((f_A - f_ABi)^2) / (2 V) (Jansen)."""
    y = y - y.mean()
    fA, fB, fAB = y[:, 0], y[:, -1], y[:, 1:-1]
    var = np.var(np.concatenate([fA, fB]))
    S1 = np.mean(fB[:, None] * (fAB - fA[:, None]), axis=0) / var
    ST = 0.5 * np.mean((fA[:, None] - fAB) ** 2, axis=0) / var
    return S1, ST


def sobol_indices(y: np.ndarray, D: int, seed: int, resamples: int = BOOTSTRAP) -> dict:
    """S1, ST, the sum of the S1 and their bootstrap standard errors (``resamples`` resamples of whole blocks,
    ``seed``) over every block of y (blocks, D + 2, Saltelli's order :func:`design`).

    Every block is used: an output that some evaluation lacks (nan) gets no indices (None, with the count of
    evaluations without a value under ``missing``), for the estimate over the complete blocks alone would be
    that of a selection of the samples, biased (first-order indices that add up to more than one). So does an
    output with fewer than :data:`MIN_BLOCKS` blocks or without variance. An output with a value everywhere,
    such as :func:`censored_onset`, always has its indices."""
    y = np.asarray(y, dtype=float).reshape(-1, D + 2)
    missing = int((~np.isfinite(y)).sum())
    out = {"S1": None, "ST": None, "S1_se": None, "ST_se": None, "S1_sum": None, "S1_sum_se": None}
    out |= {"blocks": int(len(y)), "missing": missing}
    # an output without variance (beyond the rounding of a constant) has no indices
    AB = np.concatenate([y[:, 0], y[:, -1]])
    if missing or len(y) < MIN_BLOCKS or np.ptp(AB) <= 1e-12 * np.abs(AB).max(initial=0.0):
        return out
    S1, ST = _sobol_indices(y)
    rng = np.random.default_rng(seed)
    boot = [_sobol_indices(y[rng.integers(0, len(y), len(y))]) for _ in range(resamples)]
    S1_boot = np.array([b[0] for b in boot])
    return out | {
        "S1": S1.tolist(),
        "ST": ST.tolist(),
        "S1_se": S1_boot.std(axis=0, ddof=1).tolist(),
        "ST_se": np.std([b[1] for b in boot], axis=0, ddof=1).tolist(),
        "S1_sum": float(S1.sum()),
        "S1_sum_se": float(S1_boot.sum(axis=1).std(ddof=1)),
    }


def _quantiles(x: np.ndarray, seed: int, resamples: int = BOOTSTRAP) -> dict | None:
    x = x[np.isfinite(x)]
    if len(x) < 2:
        return None
    rng = np.random.default_rng(seed)
    q = np.quantile(x, QUANTILES)
    boot = np.array([np.quantile(x[rng.integers(0, len(x), len(x))], QUANTILES) for _ in range(resamples)])
    se = boot.std(axis=0, ddof=1)
    return (
        {f"q{round(100 * p):02d}": float(v) for p, v in zip(QUANTILES, q)}
        | {f"q{round(100 * p):02d}_se": float(s) for p, s in zip(QUANTILES, se)}
        | {"mean": float(x.mean()), "count": int(len(x))}
    )


def analyse_samples(
    names,
    uncertainty: Uncertainty,
    rows: list[dict],
    samples: int,
    seed: int,
    limit_cycle_deg: float | None,
    validity,
) -> dict:
    """uncertainty.json: quantiles (with bootstrap standard errors) of the onset (over the samples of A that
    have one, counted) and of the beta amplitude at the limit-cycle angle over the A sample, the probability
    of each regime (binomial standard error), the count of each cause of a missing result over the A sample
    (:func:`evaluate_rows`; a sample may have two), how many evaluations have their onset censored at either
    end of the validity range ``validity`` = (alpha0_min, alpha0_max) (:func:`censored_onset`), and the Sobol'
    indices (:func:`sobol_indices`, every block) of each of :data:`SOBOL_OUTPUTS`: the censored onset, and the
    amplitude where every variant has one."""
    D = len(names)
    lo, hi = (float(v) for v in validity)
    if D == 0:
        return {
            "samples": 0,
            "evaluations": 0,
            "seed": seed,
            "uncertain": [],
            "limit_cycle_deg": limit_cycle_deg,
            "statement": "No uncertainty is declared (the data file's [uncertainty] section or the "
            "configuration's study.uncertainty.parameters): there is nothing to propagate.",
            "quantiles": {"onset_deg": None, "beta_amp": None},
            "regime_probability": {},
            "causes": {},
            "censored_onset": {"validity_deg": [lo, hi], "at_alpha0_min": 0, "at_alpha0_max": 0},
            "sobol": dict.fromkeys(SOBOL_OUTPUTS),
        }
    matrix = np.array([r["matrix"] for r in rows])
    A = [r for r, m in zip(rows, matrix) if m == "A"]
    n = len(A)

    def column(key):
        return np.array([np.nan if r[key] is None else r[key] for r in rows], dtype=float)

    values = {key: column(key) for key in ("onset_deg", *SOBOL_OUTPUTS)}
    onset, censored, amp = values["onset_deg"], values["onset_censored_deg"], values["beta_amp"]
    regimes = {k: sum(r["regime"] == k for r in A) for k in REGIMES}
    causes = {}
    for r in A:
        for c in r["cause"].split("+"):
            if c != "-":
                causes[c] = causes.get(c, 0) + 1
    probability = {k: {"p": c / n, "se": math.sqrt(c / n * (1 - c / n) / n)} for k, c in regimes.items()}
    without = ~np.isfinite(onset)
    return {
        "samples": samples,
        "evaluations": len(rows),
        "seed": seed,
        "method": "Saltelli design on a scrambled Sobol' sequence (scipy.stats.qmc.Sobol); S1 by Saltelli 2010, "
        "ST by Jansen (the formulas of SALib.analyze.sobol) over every block; bootstrap standard errors",
        "uncertain": [{"name": nm, **uncertainty[nm]} for nm in names],
        "limit_cycle_deg": limit_cycle_deg,
        "quantiles": {
            "onset_deg": _quantiles(onset[matrix == "A"], seed),
            "beta_amp": _quantiles(amp[matrix == "A"], seed),
        },
        "regime_probability": probability,
        "causes": causes,
        "censored_onset": {
            "validity_deg": [lo, hi],
            "at_alpha0_min": int((without & (censored == lo)).sum()),
            "at_alpha0_max": int((without & (censored == hi)).sum()),
        },
        "sobol": {key: sobol_indices(values[key], D, seed) for key in SOBOL_OUTPUTS},
    }
