"""Numerical continuation of equilibria and wing-rock limit cycles with AUTO.

AUTO-07p is driven through XPPAUT's embedded copy, as packaged by ``xpplab``
(0.1.2). The model file is never written by hand: :func:`xpp_ode_text`
prints a sympy vector field dx/dt = f(x, alpha0) as an XPPAUT ``.ode`` file,
and :func:`hopf_continuation` continues the equilibrium branch in alpha0,
locates the Hopf bifurcation(s) and follows the periodic orbits born there.
:func:`hopf_curve` continues a Hopf point in two parameters, alpha0 and a
second parameter P of the model (AUTO's two-parameter continuation of a
Hopf point, ISW=2 with ICP = (P, alpha0), XPPAUT's "Two param" from an HB
point, which xpplab exposes as ``Auto.continue_from(hb, "two-parameter",
parameter=..., second=...)``): the onset curve alpha0*(P).

The continuation parameter is alpha0 in radians inside the model; the public
API takes and reports degrees.

Facts about the engine this module relies on (checked empirically):

* XPPAUT silently truncates an input line at about 1024 characters and does
  not accept ``\\`` line continuation, and it rejects ``a + -b``. Long
  expressions are therefore broken into intermediate fixed quantities
  (``w1 = ...``), first by common-subexpression elimination, then by
  splitting sums and products, so that no line exceeds ``max_line``.
  Every generated file is checked against the sympy expressions (right-hand
  side evaluated by XPPAUT at random states) before AUTO runs.
* Numbers are written with ``repr(float)``, the shortest string that reads
  back to the same double.
* For each AUTO point xpplab returns the parameter, period, stability flag,
  Floquet multipliers (for orbits) and per-state max, min and mean over the
  orbit. The max/min are taken over the collocation nodes only and the orbit
  profiles AUTO hands out (``Auto.orbit``) are stored in single precision.
  Amplitudes are therefore computed as half the peak-to-peak of a periodic
  cubic spline through AUTO's own orbit profile (relative accuracy ~1e-7),
  while means are AUTO's exact mean over the period.
* On a two-parameter Hopf curve each point has both parameters and the
  period 2 pi / omega of the critical pair +-i omega. AUTO's parameter
  bounds (parmin, parmax) act on the main parameter only, which is why P
  is the main one there. The first point of each such run is AUTO's
  stored copy of the Hopf point it starts from (about 10 digits).
"""

from __future__ import annotations

import math
import multiprocessing
import tempfile
import warnings
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import sympy as sp
from scipy.interpolate import CubicSpline
from sympy.printing.precedence import PRECEDENCE
from sympy.printing.str import StrPrinter

__all__ = [
    "MAX_LINE",
    "TIMEOUT_S",
    "ORBIT_DSMAX",
    "FOLD_TOLERANCES",
    "FOLD_ORBIT_NMAX",
    "PARAMETER_NAME",
    "ContinuationError",
    "NoHopfError",
    "AutoTimeoutError",
    "ModelFileError",
    "HopfPoint",
    "ContinuationResult",
    "HopfCurve",
    "FoldCurve",
    "branch_columns",
    "parameter_names",
    "xpp_ode_text",
    "hopf_continuation",
    "hopf_curve",
    "fold_curve",
    "truncated",
]

#: Longest line written to an .ode file (XPPAUT truncates at ~1024 silently).
MAX_LINE = 250
#: The defaults of :func:`hopf_continuation` and :func:`hopf_curve`: the time limit of an AUTO run (s) and the
#: largest arclength step along the orbit branch, which the pipeline's ``continuation`` settings in
#: config/config.yaml (timeout_s, orbit_dsmax) refer to and pass.
TIMEOUT_S = 600.0
ORBIT_DSMAX = 0.05
#: AUTO's tolerances on a curve of folds of cycles (:func:`fold_curve`): with the tighter ones of the other runs
#: the step along the curve collapses after a few steps (seen on the Bautin test aircraft), with these it
#: follows the curve; the points stay AUTO's solutions of the fold's extended system.
FOLD_TOLERANCES = {"epsl": 1e-7, "epsu": 1e-7, "epss": 1e-5}
#: The most steps along the orbit branch of :func:`fold_curve` before its first fold.
FOLD_ORBIT_NMAX = 300
#: Names used inside the .ode file: states x1..xn, parameter p0, intermediates w1...
PARAMETER_NAME = "p0"


def parameter_names(n: int) -> list[str]:
    """Names of the parameters inside the .ode file: p0 (the continuation parameter), p1, p2, ..."""
    return [PARAMETER_NAME] + [f"p{i}" for i in range(1, n)]


class ContinuationError(RuntimeError):
    """AUTO could not carry out the requested continuation."""


class NoHopfError(ContinuationError):
    """No Hopf bifurcation on the equilibrium branch in the requested range."""


class AutoTimeoutError(ContinuationError):
    """The AUTO run did not finish within the time limit."""


class ModelFileError(ContinuationError):
    """The generated .ode file does not reproduce the sympy vector field."""


# -- .ode file generation -------------------------------------------------------


class _XppPrinter(StrPrinter):
    """sympy -> XPPAUT expression syntax: ``^`` for powers, exact doubles."""

    def _print_Float(self, expr):
        return _number(float(expr))

    def _print_Rational(self, expr):
        return _number(float(expr))

    def _print_Integer(self, expr):
        return str(int(expr))

    def _print_Pi(self, expr):
        return _number(math.pi)

    def _print_Exp1(self, expr):
        return _number(math.e)

    def _print_Pow(self, expr, rational=False):
        base, exponent = expr.as_base_exp()
        if exponent == sp.S.Half:
            return f"sqrt({self._print(base)})"
        b = self.parenthesize(base, PRECEDENCE["Pow"], strict=True)
        if exponent.is_Integer and exponent > 0:
            return f"{b}^{int(exponent)}"
        return f"{b}^({self._print(exponent)})"


def _number(value: float) -> str:
    if not math.isfinite(value):
        raise ModelFileError(f"non-finite number {value!r} in the vector field")
    return repr(value)


_printer = _XppPrinter()


def _shorten(expr, budget, define):
    """Return an expression equivalent to ``expr`` whose printed form fits in
    ``budget`` characters, moving pieces into new intermediates via
    ``define(subexpr) -> Symbol``."""
    if len(_printer.doprint(expr)) <= budget:
        return expr
    if not (expr.is_Add or expr.is_Mul):
        # A function or power of a long argument: name the argument(s).
        return expr.func(*[a if a.is_Atom else define(_shorten(a, budget, define)) for a in expr.args])
    args = [_shorten(a, budget, define) for a in expr.args]
    groups, current, used = [], [], 0
    for a in args:
        n = len(_printer.doprint(a)) + 4  # operator, spaces, parentheses
        if current and used + n > budget:
            groups.append(current)
            current, used = [], 0
        current.append(a)
        used += n
    groups.append(current)
    if len(groups) == len(args):  # no two pieces fit together: name each one
        parts = [a if a.is_Atom else define(a) for a in args]
    else:
        parts = [define(expr.func(*g)) if len(g) > 1 else g[0] for g in groups]
    return _shorten(expr.func(*parts), budget, define)


def xpp_ode_text(
    states,
    rhs,
    parameter,
    *,
    parameter_value: float = 0.0,
    initial=None,
    max_line: int = MAX_LINE,
    cse: bool = True,
    extra_parameters: dict | None = None,
) -> str:
    """XPPAUT .ode file for dx/dt = f(x, parameter).

    ``states`` are sympy symbols, ``rhs`` the matching expressions (every
    other parameter already substituted by a number), ``parameter`` the
    continuation parameter symbol. Inside the file the states are called
    x1..xn and the parameter ``p0`` (XPPAUT names are case-insensitive and
    at most 10 characters, so the user's names are not reused). Long
    expressions are split into intermediates ``w1, w2, ...`` so that no
    line is longer than ``max_line`` characters.

    ``extra_parameters`` ({Symbol: value}, in order) are further parameters
    of the file, called ``p1, p2, ...`` (:func:`parameter_names`), with
    those start values.
    """
    states = list(states)
    rhs = [sp.sympify(e) for e in rhs]
    if len(states) != len(rhs):
        raise ValueError(f"{len(states)} states but {len(rhs)} right-hand sides")
    extras = dict(extra_parameters or {})
    pnames = parameter_names(1 + len(extras))
    symbols = [parameter, *extras]
    if len(set(symbols) | set(states)) != len(symbols) + len(states):
        raise ValueError("the states and parameters must be distinct symbols")
    internal = {s: sp.Symbol(f"x{i + 1}") for i, s in enumerate(states)}
    internal.update({s: sp.Symbol(n) for s, n in zip(symbols, pnames)})
    rhs = [e.xreplace(internal) for e in rhs]
    allowed = set(internal.values())
    for s, e in zip(states, rhs):
        extra = e.free_symbols - allowed
        if extra:
            raise ValueError(f"d{s}/dt contains unknown symbols {sorted(map(str, extra))}; substitute them first")

    names = sp.numbered_symbols("w", start=1)
    definitions: list[tuple[sp.Symbol, sp.Expr]] = []

    def define(expr):
        w = next(names)
        definitions.append((w, expr))
        return w

    if cse:
        common, rhs = sp.cse(rhs, symbols=names, order="none")
    else:
        common = []
    for w, e in common:
        definitions.append((w, _shorten(e, max_line - len(str(w)) - 3, define)))
    lines = [f"{w} = {_printer.doprint(e)}" for w, e in definitions]
    derivatives = []
    for i, e in enumerate(rhs):
        lhs = f"x{i + 1}' = "
        start = len(definitions)
        short = _shorten(e, max_line - len(lhs), define)
        lines += [f"{w} = {_printer.doprint(d)}" for w, d in definitions[start:]]
        derivatives.append(lhs + _printer.doprint(short))

    x0 = [0.0] * len(states) if initial is None else [float(v) for v in initial]
    header = [
        "# generated by wingrock.numerics.continuation from sympy expressions; do not edit",
        "# states: " + ", ".join(f"x{i + 1}={s}" for i, s in enumerate(states)),
        f"# parameter: {PARAMETER_NAME}={parameter}",
        *(f"# parameter: {n}={s}" for n, s in zip(pnames[1:], extras)),
        f"par {PARAMETER_NAME}={_number(float(parameter_value))}",
        *(f"par {n}={_number(float(v))}" for n, v in zip(pnames[1:], extras.values())),
    ]
    header += [f"init x{i + 1}={_number(v)}" for i, v in enumerate(x0)]
    text = "\n".join(header + lines + derivatives + ["done", ""])
    too_long = [ln for ln in text.splitlines() if len(ln) > max_line]
    if too_long:
        raise ModelFileError(f"line of {len(too_long[0])} characters in the .ode file: {too_long[0][:80]}...")
    return text


# -- results ------------------------------------------------------------------


@dataclass
class HopfPoint:
    """A Hopf bifurcation located by AUTO on the equilibrium branch."""

    alpha0_deg: float
    alpha0: float  #: radians
    state: np.ndarray  #: the equilibrium at the Hopf point
    stable_before: bool  #: stability of the equilibrium branch just before
    label: int  #: AUTO's label


@dataclass
class ContinuationResult:
    """Equilibrium branch, Hopf points and the periodic-orbit branch.

    Orbit arrays have one entry per orbit computed by AUTO, in branch order
    (the Hopf point itself, of zero amplitude, is not included).
    """

    states: tuple[str, ...]
    hopf: list[HopfPoint]
    equilibrium_alpha0_deg: np.ndarray
    equilibrium_state: np.ndarray  #: (points, states)
    equilibrium_stable: np.ndarray
    alpha0_deg: np.ndarray
    period: np.ndarray
    stable: np.ndarray
    point_type: np.ndarray  #: AUTO's label type: "", "BP", "LP", "PD", "TR", "EP"
    multipliers: np.ndarray  #: (orbits, states) Floquet multipliers
    amplitude: dict[str, np.ndarray]  #: half peak-to-peak over one period
    mean: dict[str, np.ndarray]  #: mean over one period
    minimum: dict[str, np.ndarray] = field(repr=False)
    maximum: dict[str, np.ndarray] = field(repr=False)

    def columns(self, amplitudes=None, means=None) -> dict[str, np.ndarray]:
        """One entry per orbit under :func:`branch_columns` for the states in ``amplitudes`` and ``means``
        (default: all states), for :func:`wingrock.files.write_table`."""
        amplitudes = list(self.states if amplitudes is None else amplitudes)
        means = list(self.states if means is None else means)
        values = [
            self.alpha0_deg,
            self.period,
            *(self.amplitude[s] for s in amplitudes),
            *(self.mean[s] for s in means),
            self.stable.astype(float),
        ]
        return dict(zip(branch_columns(amplitudes, means), values))


@dataclass
class HopfCurve:
    """The Hopf points in the plane of alpha0 and a second parameter (the onset curve alpha0*(P)).

    One entry per point computed by AUTO, sorted by the second parameter: the start ``hopf`` (found in
    alpha0 at ``second_value``) and AUTO's two-parameter continuation from it both ways.
    """

    parameter: str  #: name of the second parameter
    second_value: float  #: where the Hopf point was found in alpha0
    hopf: HopfPoint  #: that Hopf point
    states: tuple[str, ...]
    second: np.ndarray  #: the second parameter
    alpha0_deg: np.ndarray
    alpha0: np.ndarray  #: radians
    period: np.ndarray  #: 2 pi / omega of the critical pair +-i omega
    point_type: np.ndarray  #: AUTO's label type ("" for regular points, "EP")
    state: np.ndarray = field(repr=False)  #: (points, states) the equilibrium at each Hopf point

    @property
    def frequency(self) -> np.ndarray:
        """omega (rad per unit time) of the critical eigenvalues +-i omega."""
        return 2 * np.pi / self.period


@dataclass
class FoldCurve:
    """The folds of cycles in the plane of alpha0 and a second parameter: where the unstable cycle born at a
    subcritical Hopf point meets the large stable one (AUTO's limit points of cycles, LP).

    One entry per point computed by AUTO, sorted by the second parameter: the first fold on the orbit branch of
    the Hopf point ``hopf`` at ``second_value`` (at ``fold_alpha0_deg``) and AUTO's two-parameter continuation
    of it both ways.
    """

    parameter: str  #: name of the second parameter
    second_value: float  #: where the fold was found in alpha0
    hopf: HopfPoint  #: the Hopf point whose orbit branch has the fold there
    fold_alpha0_deg: float  #: the fold at ``second_value``
    states: tuple[str, ...]
    second: np.ndarray  #: the second parameter
    alpha0_deg: np.ndarray
    alpha0: np.ndarray  #: radians
    period: np.ndarray  #: the period of the cycle at the fold
    point_type: np.ndarray  #: AUTO's label type ("" for regular points, "EP")

    @property
    def frequency(self) -> np.ndarray:
        """2 pi / period of the cycle at each fold (rad per unit time)."""
        return 2 * np.pi / self.period


def branch_columns(amplitudes, means) -> list[str]:
    """Column names of a branch table: ``alpha0_deg, period, <s>_amp..., <s>_mean..., stable``."""
    return ["alpha0_deg", "period", *(f"{s}_amp" for s in amplitudes), *(f"{s}_mean" for s in means), "stable"]


# -- AUTO run (in a child process, so that it can be time-limited) ---------------


def _open_checked(ode_path: str, job: dict):
    """Load the model, check it against sympy's values (``job["checks"]``: (parameters, x, f)) and set the
    start parameters; AUTO's scratch files go next to the model file, not to the caller's cwd."""
    import xpplab

    model = xpplab.Model(ode_path)
    try:
        model._engine.call("xppe_auto_set_workdir", str(Path(ode_path).parent).encode())
        for values, x, expected in job["checks"]:
            model.set(**values)
            got = model.rhs(x)
            scale = 1e-10 * (1.0 + np.abs(expected).max())
            if not np.allclose(got, expected, rtol=1e-10, atol=scale):
                where = ", ".join(f"{k}={v!r}" for k, v in values.items())
                raise ModelFileError(
                    f"XPPAUT evaluates the generated model differently from sympy "
                    f"at {where}, x={list(x)}: {got} vs {expected}"
                )
        model.set(**job["start"])
    except BaseException:
        model.close()
        raise
    return model


def _steady_and_hopf(model, job: dict):
    """Continue the equilibria in p0 from the start; the steady points as plain data and the Hopf
    point number ``job["hopf"]`` (in increasing p0) as xpplab's Point."""
    steady = model.auto.equilibria(PARAMETER_NAME, **job["steady"])
    if len(steady) == 0:
        raise ContinuationError("AUTO computed no equilibrium points (is the start state an equilibrium?)")
    out = [(p.value, [p.u0[v] for v in model.variables], p.stable, p.type, p.label) for p in steady]
    hopfs = sorted(steady.special("HB"), key=lambda p: p.value)
    if not hopfs:
        lo, hi = job["steady"]["parmin"], job["steady"]["parmax"]
        raise NoHopfError(
            f"no Hopf bifurcation on the equilibrium branch for "
            f"alpha0 in [{math.degrees(lo):.6g}, "
            f"{math.degrees(hi):.6g}] deg"
        )
    if job["hopf"] >= len(hopfs):
        raise NoHopfError(f"Hopf point #{job['hopf']} requested but only {len(hopfs)} found")
    return out, hopfs[job["hopf"]]


def _auto_job(ode_path: str, job: dict) -> dict:
    """Load the model, check it, run AUTO; plain data out."""
    model = _open_checked(ode_path, job)
    try:
        auto = model.auto
        steady, hb = _steady_and_hopf(model, job)
        out = {"steady": steady}
        olo, ohi = job["orbit_range"]
        periodic = {"parmin": min(olo, hb.value), "parmax": max(ohi, hb.value), **job["periodic"]}
        orbits = auto.continue_from(hb, "periodic", **periodic)
        out["hopf_label"] = hb.label
        out["orbits"] = []
        for p in orbits.points[1:]:  # the first point is the Hopf point itself
            if not p.label:
                raise ContinuationError(
                    "an orbit without a label: AUTO's orbit profile is not available (npr must be 1)"
                )
            profile = auto.orbit(p)
            out["orbits"].append(
                {
                    "value": p.value,
                    "period": p.period,
                    "stable": p.stable,
                    "type": p.type,
                    "multipliers": np.asarray(p.multipliers),
                    "mean": [p.umean[v] for v in model.variables],
                    "profile": np.column_stack([profile.t] + [profile[v] for v in model.variables]),
                }
            )
        return out
    finally:
        model.close()


def _both_ways(model, start, job: dict, what: str) -> list[list[dict]]:
    """AUTO's two-parameter continuation in (p1, p0) from the labelled point ``start``, both ways, as plain
    data (one list of points per direction)."""
    second = parameter_names(2)[1]
    runs = []
    for ds in (job["ds"], -job["ds"]):
        # p1 is AUTO's main parameter (ICP(1)): parmin/parmax bound it; p0 is the second (ICP(2)).
        curve = model.auto.continue_from(
            start, "two-parameter", parameter=second, second=PARAMETER_NAME, **{**job["curve"], "ds": ds}
        )
        if not all(p.two_parameter for p in curve):
            raise ContinuationError(f"AUTO did not run a two-parameter continuation from the {what}")
        runs.append(
            [
                {
                    "second": p.parameters[second],
                    "alpha0": p.parameters[PARAMETER_NAME],
                    "period": p.period,
                    "type": p.type,
                    "label": p.label,
                    "state": [p.u0[v] for v in model.variables],
                }
                for p in curve
            ]
        )
    return runs


def _curve_job(ode_path: str, job: dict) -> dict:
    """Load the model, check it, find the Hopf point in p0, continue it in (p1, p0) both ways."""
    model = _open_checked(ode_path, job)
    try:
        steady, hb = _steady_and_hopf(model, job)
        return {"steady": steady, "hopf_label": hb.label, "runs": _both_ways(model, hb, job, "Hopf point")}
    finally:
        model.close()


def _fold_job(ode_path: str, job: dict) -> dict:
    """Load the model, check it, find the Hopf point in p0, follow its orbits to their first fold (LP) and
    continue that fold in (p1, p0) both ways."""
    model = _open_checked(ode_path, job)
    try:
        steady, hb = _steady_and_hopf(model, job)
        orbits = model.auto.continue_from(hb, "periodic", **job["periodic"])
        folds = [p for p in orbits.points[1:] if p.type == "LP"]
        if not folds:
            far = max(orbits.points, key=lambda p: abs(p.value - hb.value)).value
            raise ContinuationError(
                f"no fold of cycles on the orbit branch of the Hopf point at {math.degrees(hb.value):.6g} deg "
                f"(followed to {math.degrees(far):.6g} deg)"
            )
        return {
            "steady": steady,
            "hopf_label": hb.label,
            "fold": {"alpha0": folds[0].value, "period": folds[0].period},
            "runs": _both_ways(model, folds[0], job, "fold of cycles"),
        }
    finally:
        model.close()


def _child(conn, target, ode_path, job):
    try:
        conn.send(("ok", target(ode_path, job)))
    except BaseException as exc:  # report every failure to the parent
        conn.send(("error", type(exc).__name__, str(exc)))
    finally:
        conn.close()


#: AUTO's convergence tolerances of every run.
_TIGHT = {"epsl": 1e-9, "epsu": 1e-9, "epss": 1e-8}


def _steady_settings(lo: float, hi: float, nmax: int, extra: dict) -> dict:
    """AUTO's settings of the equilibrium branch in alpha0 over (lo, hi) rad, ``extra`` on top."""
    width = hi - lo
    return {
        **_TIGHT,
        "ds": width / 500,
        "dsmin": 1e-9,
        "dsmax": width / 50,
        "parmin": lo,
        "parmax": hi,
        "nmax": nmax,
        "npr": nmax,
        **extra,
    }


def _run_auto_in(workdir, text: str, job: dict, timeout: float | None, target=_auto_job) -> dict:
    """Write the .ode ``text`` to ``workdir`` (default: a temporary directory, removed afterwards) and run
    :func:`_run_auto` on it."""
    with tempfile.TemporaryDirectory(prefix="wingrock-auto-") as tmp:
        directory = Path(workdir) if workdir is not None else Path(tmp)
        directory.mkdir(parents=True, exist_ok=True)
        ode_path = directory / "wingrock.ode"
        ode_path.write_text(text)
        return _run_auto(str(ode_path), job, timeout, target)


def _run_auto(ode_path: str, job: dict, timeout: float | None, target=_auto_job) -> dict:
    if timeout is None:
        return target(ode_path, job)
    method = "fork" if "fork" in multiprocessing.get_all_start_methods() else "spawn"
    ctx = multiprocessing.get_context(method)
    parent, child = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_child, args=(child, target, ode_path, job), daemon=True)
    proc.start()
    child.close()
    try:
        if not parent.poll(timeout):
            raise AutoTimeoutError(f"AUTO did not finish within {timeout} s")
        try:
            msg = parent.recv()
        except EOFError:
            raise ContinuationError(f"the AUTO process died (exit code {proc.exitcode}) without a result") from None
    finally:
        if proc.is_alive():
            proc.terminate()
        proc.join()
        parent.close()
    if msg[0] == "ok":
        return msg[1]
    kind, text = msg[1], msg[2]
    cls = {c.__name__: c for c in (NoHopfError, ModelFileError, ContinuationError)}
    raise cls.get(kind, ContinuationError)(f"{kind} in AUTO run: {text}")


# -- orbit measures --------------------------------------------------------------


def _spline_extrema(profile: np.ndarray):
    """Max and min of each state over one period, from a periodic cubic
    spline through AUTO's orbit profile (columns t, x1..xn): one spline for
    all states (cheaper than a spline of its own per state, same numbers),
    evaluated at the nodes and at the roots of its derivative."""
    t = profile[:, 0] / profile[-1, 0]
    keep = np.concatenate([[True], np.diff(t) > 0])
    t, x = t[keep], profile[keep, 1:].copy()
    x[-1] = x[0]  # close the orbit exactly (single-precision storage)
    s = CubicSpline(t, x, bc_type="periodic")
    v = [s(np.concatenate([t, roots]))[:, j] for j, roots in enumerate(s.derivative().roots(extrapolate=False))]
    return np.array([vj.min() for vj in v]), np.array([vj.max() for vj in v])


# -- public entry point --------------------------------------------------------------


def hopf_continuation(
    states,
    rhs,
    parameter,
    alpha_range_deg,
    orbit_range_deg=None,
    *,
    names=None,
    equilibrium=None,
    hopf: int = 0,
    ntst: int = 20,
    nmax: int = 2000,
    orbit_dsmax: float = ORBIT_DSMAX,
    settings: dict | None = None,
    workdir=None,
    timeout: float | None = TIMEOUT_S,
    max_line: int = MAX_LINE,
) -> ContinuationResult:
    """Continue equilibria and the Hopf periodic-orbit branch in alpha0.

    ``states, rhs, parameter`` define dx/dt = f(x, alpha0) as for
    :func:`xpp_ode_text`, with ``parameter`` in radians. The equilibrium
    branch starts at ``alpha_range_deg[0]`` from ``equilibrium`` (default:
    the origin) and is followed up to ``alpha_range_deg[1]``. The periodic
    orbits born at Hopf point number ``hopf`` (in order of increasing
    alpha0) are followed within ``orbit_range_deg`` (default: the same
    range), extended to include the Hopf point.

    ``names`` label the states in the result (default: the symbol names).
    ``settings`` are extra AUTO settings applied to both runs (``epss``,
    ``dsmax``, ...); ``ntst`` mesh intervals, ``nmax`` steps and
    ``orbit_dsmax`` (AUTO's largest arclength step, in the L2 norm of the
    orbit and the parameter in radians) control the orbit branch; a large
    step can jump to another branch near a bifurcation of the orbits. The .ode file and AUTO's files go to
    ``workdir`` (default: a temporary directory, removed afterwards). The
    run happens in a child process killed after ``timeout`` seconds (None:
    run in this process, without a limit).

    Raises :class:`NoHopfError` if the branch has no Hopf point,
    :class:`AutoTimeoutError`, :class:`ModelFileError` or
    :class:`ContinuationError` when AUTO fails.
    """
    states = list(states)
    names = tuple(str(s) for s in (states if names is None else names))
    lo, hi = (math.radians(float(a)) for a in alpha_range_deg)
    olo, ohi = (math.radians(float(a)) for a in (orbit_range_deg or alpha_range_deg))
    if not (lo < hi and olo < ohi):
        raise ValueError("parameter ranges must be increasing (lo, hi) pairs")
    x0 = np.zeros(len(states)) if equilibrium is None else np.asarray(equilibrium, float)
    text = xpp_ode_text(states, rhs, parameter, parameter_value=lo, initial=x0, max_line=max_line)

    # Reference values of f for the check of the generated file (fixed seed).
    f = sp.lambdify([states, parameter], list(rhs), "numpy", docstring_limit=0)
    rng = np.random.default_rng(0)
    checks = []
    for value in (lo, 0.5 * (lo + hi), hi):
        x = x0 + rng.uniform(-0.5, 0.5, len(states))
        checks.append(({PARAMETER_NAME: value}, x, np.asarray(f(x, value), float)))

    extra = dict(settings or {})
    job = {
        "start": {PARAMETER_NAME: lo},
        "checks": checks,
        "hopf": hopf,
        "orbit_range": (olo, ohi),
        "steady": _steady_settings(lo, hi, nmax, extra),
        "periodic": {
            **_TIGHT,
            "ntst": ntst,
            "ncol": 4,
            "ds": 1e-3,
            "dsmin": 1e-9,
            "dsmax": orbit_dsmax,
            "nmax": nmax,
            "npr": 1,
            **extra,
        },
    }

    return _assemble(_run_auto_in(workdir, text, job, timeout), names, (olo, ohi))


def _hopf_points(steady) -> list[HopfPoint]:
    hopf_pts = []
    for i, (value, u, stable, kind, label) in enumerate(steady):
        if kind == "HB":
            before = steady[i - 1][2] if i > 0 else stable
            hopf_pts.append(HopfPoint(math.degrees(value), value, np.array(u), before, label))
    return sorted(hopf_pts, key=lambda h: h.alpha0)


def _assemble(raw, names, orbit_range) -> ContinuationResult:
    steady = raw["steady"]
    hopf_pts = _hopf_points(steady)
    a_h = next(h.alpha0 for h in hopf_pts if h.label == raw["hopf_label"])
    orbits = raw["orbits"]
    failed = [o for o in orbits if o["type"] == "MX"]
    if failed:
        warnings.warn(
            f"AUTO failed to converge (MX) at alpha0 = "
            f"{math.degrees(failed[0]['value']):.6g} deg; orbits from "
            "there on are dropped",
            RuntimeWarning,
            stacklevel=3,
        )
        orbits = orbits[: orbits.index(failed[0])]
    if len(orbits) < 2:
        raise ContinuationError(
            "AUTO computed fewer than two periodic orbits "
            "from the Hopf point; try a smaller orbit_dsmax "
            "or a larger ntst"
        )
    values = np.array([o["value"] for o in orbits])
    upward = values.mean() >= a_h  # supercritical-like branch towards larger alpha0
    far = values.max() if upward else values.min()
    target = orbit_range[1] if upward else orbit_range[0]
    if abs(far - a_h) < abs(target - a_h):
        warnings.warn(
            f"the periodic branch stops at alpha0 = {math.degrees(far):.6g} "
            f"deg, short of {math.degrees(target):.6g} deg (increase nmax "
            "or orbit_dsmax)",
            RuntimeWarning,
            stacklevel=3,
        )
    lo, hi = (np.array(a) for a in zip(*(_spline_extrema(o["profile"]) for o in orbits)))
    mean = np.array([o["mean"] for o in orbits])
    return ContinuationResult(
        states=names,
        hopf=hopf_pts,
        equilibrium_alpha0_deg=np.degrees([s[0] for s in steady]),
        equilibrium_state=np.array([s[1] for s in steady]),
        equilibrium_stable=np.array([s[2] for s in steady], bool),
        alpha0_deg=np.degrees(values),
        period=np.array([o["period"] for o in orbits]),
        stable=np.array([o["stable"] for o in orbits], bool),
        point_type=np.array([o["type"] for o in orbits]),
        multipliers=np.array([o["multipliers"] for o in orbits]),
        amplitude={n: 0.5 * (hi[:, j] - lo[:, j]) for j, n in enumerate(names)},
        mean={n: mean[:, j] for j, n in enumerate(names)},
        minimum={n: lo[:, j] for j, n in enumerate(names)},
        maximum={n: hi[:, j] for j, n in enumerate(names)},
    )


def truncated(result: ContinuationResult, n: int) -> ContinuationResult:
    """``result`` with only its first ``n`` orbits (the equilibria and Hopf points unchanged)."""
    keep = slice(0, n)
    return replace(
        result,
        **{k: getattr(result, k)[keep] for k in ("alpha0_deg", "period", "stable", "point_type", "multipliers")},
        **{k: {s: v[keep] for s, v in getattr(result, k).items()} for k in ("amplitude", "mean", "minimum", "maximum")},
    )


def hopf_curve(
    states,
    rhs,
    parameter,
    second,
    alpha_range_deg,
    second_value: float,
    second_range,
    *,
    names=None,
    equilibrium=None,
    hopf: int = 0,
    nmax: int = 500,
    ds: float | None = None,
    dsmax: float | None = None,
    settings: dict | None = None,
    workdir=None,
    timeout: float | None = TIMEOUT_S,
    max_line: int = MAX_LINE,
) -> HopfCurve:
    """Two-parameter continuation of a Hopf point: the curve alpha0*(P) in (second parameter, alpha0).

    ``states, rhs, parameter`` are as for :func:`hopf_continuation` (alpha0 in radians), and ``rhs``
    also depends on the symbol ``second`` (P). With P = ``second_value`` the equilibrium branch is
    continued in alpha0 over ``alpha_range_deg`` from ``equilibrium`` (default: the origin) and Hopf
    point number ``hopf`` (in increasing alpha0) is located, as in :func:`hopf_continuation`. AUTO then
    continues that Hopf point in (P, alpha0) both ways from ``second_value`` until P leaves
    ``second_range`` = (lo, hi) (points beyond it are dropped) or ``nmax`` steps. alpha0 itself is not
    bounded along the curve. ``ds`` and ``dsmax`` are AUTO's first and largest arclength steps along the
    curve (default: 1/200 and 1/20 of the width of ``second_range``); ``settings`` are extra AUTO
    settings for every run. ``workdir``, ``timeout`` and ``max_line`` are as for
    :func:`hopf_continuation`.

    Raises :class:`NoHopfError` if the branch at ``second_value`` has no Hopf point,
    :class:`AutoTimeoutError`, :class:`ModelFileError` or :class:`ContinuationError` when AUTO fails;
    warns (RuntimeWarning) where a direction stops short of ``second_range`` or fails to converge.
    """
    text, job, names, sv, srange = _curve_setup(
        states, rhs, parameter, second, alpha_range_deg, second_value, second_range,
        names=names, equilibrium=equilibrium, hopf=hopf, nmax=nmax, ds=ds, dsmax=dsmax, settings=settings,
        max_line=max_line,
    )  # fmt: skip
    raw = _run_auto_in(workdir, text, job, timeout, target=_curve_job)
    return HopfCurve(**_assemble_curve(raw, names, str(second), sv, srange, "Hopf"))


def fold_curve(
    states,
    rhs,
    parameter,
    second,
    alpha_range_deg,
    second_value: float,
    second_range,
    *,
    names=None,
    equilibrium=None,
    hopf: int = 0,
    nmax: int = 200,
    ds: float | None = None,
    dsmax: float | None = None,
    ntst: int = 20,
    orbit_nmax: int = FOLD_ORBIT_NMAX,
    orbit_dsmax: float = ORBIT_DSMAX,
    settings: dict | None = None,
    workdir=None,
    timeout: float | None = TIMEOUT_S,
    max_line: int = MAX_LINE,
) -> FoldCurve:
    """Two-parameter continuation of a fold of cycles: the curve alpha0_fold(P) in (second parameter, alpha0).

    With P = ``second_value`` the Hopf point is found as in :func:`hopf_curve` and its orbits are followed in
    alpha0 (``ntst`` mesh intervals, at most ``orbit_nmax`` steps of at most ``orbit_dsmax``) to their first
    limit point (LP), the fold where the unstable cycle of a subcritical Hopf point turns into the large stable
    one. AUTO then continues that limit point of cycles in (P, alpha0) both ways until P leaves
    ``second_range`` or ``nmax`` steps (the period is free along the curve), with the tolerances
    :data:`FOLD_TOLERANCES`. The other arguments are those of :func:`hopf_curve`; towards a Bautin point the
    curve ends where the fold's cycle shrinks onto the Hopf curve, and AUTO's last points there may stop
    short of it.

    Raises :class:`NoHopfError`, :class:`ContinuationError` (also where the orbit branch has no fold within
    its steps), :class:`AutoTimeoutError` or :class:`ModelFileError`; warns as :func:`hopf_curve`.
    """
    text, job, names, sv, srange = _curve_setup(
        states, rhs, parameter, second, alpha_range_deg, second_value, second_range,
        names=names, equilibrium=equilibrium, hopf=hopf, nmax=nmax, ds=ds, dsmax=dsmax,
        settings=settings, max_line=max_line,
    )  # fmt: skip
    job["curve"].update({**FOLD_TOLERANCES, **(settings or {})})
    lo, hi = job["steady"]["parmin"], job["steady"]["parmax"]
    job["periodic"] = {
        **_TIGHT,
        "ntst": ntst,
        "ncol": 4,
        "ds": 1e-3,
        "dsmin": 1e-9,
        "dsmax": orbit_dsmax,
        "nmax": orbit_nmax,
        "npr": orbit_nmax,
        "parmin": lo,
        "parmax": hi,
        **(settings or {}),
    }
    raw = _run_auto_in(workdir, text, job, timeout, target=_fold_job)
    out = _assemble_curve(raw, names, str(second), sv, srange, "fold")
    del out["state"]
    return FoldCurve(**out, fold_alpha0_deg=math.degrees(raw["fold"]["alpha0"]))


def _curve_setup(
    states, rhs, parameter, second, alpha_range_deg, second_value, second_range, *, names, equilibrium, hopf,
    nmax, ds, dsmax, settings, max_line,
):  # fmt: skip
    """The .ode text and AUTO's job of a two-parameter run (:func:`hopf_curve`, :func:`fold_curve`), the state
    names, the start value and the range of the second parameter."""
    states = list(states)
    names = tuple(str(s) for s in (states if names is None else names))
    lo, hi = (math.radians(float(a)) for a in alpha_range_deg)
    slo, shi = (float(v) for v in second_range)
    sv = float(second_value)
    if not (lo < hi and slo < shi):
        raise ValueError("parameter ranges must be increasing (lo, hi) pairs")
    if not slo <= sv <= shi:
        raise ValueError(f"second_value {sv!r} lies outside second_range [{slo!r}, {shi!r}]")
    x0 = np.zeros(len(states)) if equilibrium is None else np.asarray(equilibrium, float)
    text = xpp_ode_text(
        states, rhs, parameter, parameter_value=lo, initial=x0, max_line=max_line, extra_parameters={second: sv}
    )
    p0, p1 = parameter_names(2)

    # Reference values of f for the check of the generated file (fixed seed), at both parameters.
    f = sp.lambdify([states, parameter, second], list(rhs), "numpy", docstring_limit=0)
    rng = np.random.default_rng(0)
    checks = []
    for a, b in ((lo, slo), (lo, shi), (0.5 * (lo + hi), sv), (hi, slo), (hi, shi)):
        x = x0 + rng.uniform(-0.5, 0.5, len(states))
        checks.append(({p0: a, p1: b}, x, np.asarray(f(x, a, b), float)))

    extra = dict(settings or {})
    swidth = shi - slo
    job = {
        "start": {p0: lo, p1: sv},
        "checks": checks,
        "hopf": hopf,
        "steady": _steady_settings(lo, hi, 2000, extra),
        "ds": float(ds) if ds is not None else swidth / 200,
        "curve": {
            **_TIGHT,
            "dsmin": 1e-9,
            "dsmax": float(dsmax) if dsmax is not None else swidth / 20,
            "parmin": slo,
            "parmax": shi,
            "nmax": nmax,
            "npr": nmax,
            **extra,
        },
    }
    if not job["ds"] > 0:
        raise ValueError("ds must be positive (both directions are run)")
    return text, job, names, sv, (slo, shi)


def _assemble_curve(raw, names, parameter, second_value, second_range, what: str) -> dict:
    """The fields of a :class:`HopfCurve` from the two runs of a two-parameter continuation (``what``: the
    curve's name in the warnings)."""
    start = next(h for h in _hopf_points(raw["steady"]) if h.label == raw["hopf_label"])
    slo, shi = second_range
    points = []
    for k, run in enumerate(raw["runs"]):
        failed = [p for p in run if p["type"] == "MX"]
        if failed:
            warnings.warn(
                f"AUTO failed to converge (MX) on the {what} curve at {parameter} = "
                f"{failed[0]['second']:.6g}; points from there on are dropped",
                RuntimeWarning,
                stacklevel=3,
            )
            run = run[: run.index(failed[0])]
        values = [p["second"] for p in run]
        if run and slo < min(values) and max(values) < shi:
            end = run[-1]
            warnings.warn(
                f"the {what} curve stops at {parameter} = {end['second']:.6g}, alpha0 = "
                f"{math.degrees(end['alpha0']):.6g} deg, inside [{slo:.6g}, {shi:.6g}] "
                "(increase nmax or dsmax)",
                RuntimeWarning,
                stacklevel=3,
            )
        # the first point of each run is the start (the Hopf point): keep it once
        points += [p for p in run[(1 if k else 0) :] if slo <= p["second"] <= shi]
    if len(points) < 2:
        raise ContinuationError(
            f"AUTO computed fewer than two points of the {what} curve in [{slo:.6g}, {shi:.6g}]; "
            "try a smaller ds or dsmax"
        )
    points.sort(key=lambda p: p["second"])
    # AUTO repeats the start point (and may stay on it for a few steps): keep one point per value
    width = max(shi - slo, abs(second_value))
    kept = points[:1]
    for p in points[1:]:
        if p["second"] - kept[-1]["second"] > 1e-9 * width:
            kept.append(p)
    points = kept
    alpha0 = np.array([p["alpha0"] for p in points])
    return dict(
        parameter=parameter,
        second_value=second_value,
        hopf=start,
        states=names,
        second=np.array([p["second"] for p in points]),
        alpha0_deg=np.degrees(alpha0),
        alpha0=alpha0,
        period=np.array([p["period"] for p in points]),
        point_type=np.array([p["type"] for p in points]),
        state=np.array([p["state"] for p in points]),
    )
