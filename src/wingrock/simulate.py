"""Time integration of the equations of motion and measurements on the time histories.

Three parts:

* :func:`compile_rhs` turns a sympy first-order vector field dx/dt = f(x; p) into a
  numba-compiled right-hand side ``rhs(t, y, p)`` (:func:`lambdify_rhs` is the plain
  ``sympy.lambdify`` reference used for checks and for :func:`benchmark`).
* :func:`simulate` integrates with DOP853 (a numba port of scipy's, the whole step loop in
  machine code, or ``solve_ivp`` itself), samples the dense output on a uniform grid and stops
  early, with a recorded reason, when the state leaves a validity region or the integrator
  fails.
* Measurements on a sampled signal: :func:`envelope`, :func:`amplitude_envelope`,
  :func:`amplitude_trend`, :func:`limit_cycle`, :func:`steady_amplitude`,
  :func:`steady_mean`, :func:`dominant_frequency`, :func:`rise_time`.
"""
from __future__ import annotations

import hashlib
import importlib.util
import os
import sys
import tempfile
import time
from dataclasses import dataclass
from typing import Callable, Mapping, NamedTuple

import numba
import numpy as np
import sympy as sp
from scipy.integrate import solve_ivp
from scipy.integrate._ivp import dop853_coefficients as _dop853
from scipy.integrate._ivp.rk import MAX_FACTOR as _MAX_FACTOR
from scipy.integrate._ivp.rk import MIN_FACTOR as _MIN_FACTOR
from scipy.integrate._ivp.rk import SAFETY as _SAFETY
from scipy.interpolate import CubicSpline
from scipy.optimize import brentq
from sympy.printing.pycode import PythonCodePrinter

__all__ = [
    "RHS", "compile_rhs", "lambdify_rhs", "Simulation", "simulate", "benchmark",
    "envelope", "amplitude_envelope", "Trend", "amplitude_trend", "limit_cycle",
    "steady_amplitude", "steady_mean", "dominant_frequency", "rise_time",
]

_NUMBA_SIGNATURE = "float64[:](float64, float64[:], float64[:])"


# ---------------------------------------------------------------------------------------
# Right-hand sides
# ---------------------------------------------------------------------------------------

@dataclass(frozen=True)
class RHS:
    """A compiled vector field ``func(t, y, p) -> dy/dt`` with ``p`` a float64 parameter array.

    ``func`` is what :func:`simulate` hands to ``solve_ivp`` (through ``args=(p,)``);
    calling the object itself is the convenient, slower form ``rhs(t, y, p=None)``.
    """

    func: Callable
    states: tuple[str, ...]
    params: tuple[str, ...]
    backend: str
    compile_time: float
    source: str = ""

    def param_array(self, values=None) -> np.ndarray:
        """Parameter values as the array ``func`` expects; ``values`` is a sequence in the
        order of ``params`` or a mapping from parameter name (or symbol) to value."""
        if values is None:
            if self.params:
                raise ValueError(f"parameter values required for {self.params}")
            return np.zeros(0)
        if isinstance(values, Mapping):
            named = {str(k): float(v) for k, v in values.items()}
            missing = [n for n in self.params if n not in named]
            extra = sorted(set(named) - set(self.params))
            if missing or extra:
                raise ValueError(f"parameters missing {missing}, unknown {extra}")
            values = [named[n] for n in self.params]
        p = np.asarray(values, dtype=float).reshape(-1)
        if p.size != len(self.params):
            raise ValueError(f"expected {len(self.params)} parameter values, got {p.size}")
        return p

    def __call__(self, t, y, p=None):
        return self.func(float(t), np.asarray(y, dtype=float), self.param_array(p))


def _symbols(states, exprs, params):
    states = tuple(sp.sympify(s) for s in states)
    params = tuple(sp.sympify(s) for s in params)
    exprs = [sp.sympify(e) for e in exprs]
    if len(exprs) != len(states):
        raise ValueError(f"{len(states)} states but {len(exprs)} expressions")
    unknown = set().union(*(e.free_symbols for e in exprs)) - set(states) - set(params)
    if unknown:
        raise ValueError(f"expressions contain symbols that are neither states nor params: "
                         f"{sorted(map(str, unknown))}")
    return states, exprs, params


_EXACT_INT = 2**53      # integers beyond this print as doubles (numba: int64 literals only)


def _as_doubles(expr):
    """``expr`` with every non-integer Rational and every integer larger than 2**53 in
    magnitude replaced by the nearest double, as a Float: the generated code then holds one
    float literal per coefficient instead of p/q (or a literal too large for int64, e.g.
    241962000000000000000).  Exponents stay exact (x**(1/2) still prints as sqrt)."""
    if expr.is_Rational:
        if expr.is_Integer and abs(expr) <= _EXACT_INT:
            return expr
        return sp.Float(float(expr))
    if expr.is_Pow:
        return sp.Pow(_as_doubles(expr.base), expr.exp)
    if not expr.args or expr.is_Atom:
        return expr
    return expr.func(*(_as_doubles(a) for a in expr.args))


class _Printer(PythonCodePrinter):
    """Python printer for numba: ``math.`` functions, floats printed round-trip exactly,
    numbers that are not small integers as double literals (see :func:`_as_doubles`)."""

    def __init__(self):
        super().__init__({"fully_qualified_modules": True})

    def _print_Float(self, expr):
        return repr(float(expr))

    def _print_Rational(self, expr):
        return self._print_Integer(expr) if expr.is_Integer else repr(float(expr))

    def _print_Integer(self, expr):
        return str(expr.p) if abs(expr.p) <= _EXACT_INT else repr(float(expr))


def _rhs_source(states, exprs, params) -> str:
    """Source of a module defining ``rhs(t, y, p)``, common subexpressions hoisted."""
    ys = sp.symbols(f"_y0:{len(states)}")
    ps = sp.symbols(f"_p0:{len(params)}")
    subs = dict(zip(states + params, ys + ps))
    exprs = [_as_doubles(e.xreplace(subs)) for e in exprs]
    temps, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("_c"), optimizations="basic")
    printer = _Printer()
    lines = [
        "# generated by wingrock.simulate.compile_rhs; states "
        + ", ".join(map(str, states)) + "; params " + ", ".join(map(str, params)),
        "import math",
        "import numba",
        "import numpy as np",
        "",
        "",
        f"@numba.njit({_NUMBA_SIGNATURE!r}, cache=CACHE)",
        "def rhs(t, y, p):",
    ]
    lines += [f"    {y} = y[{i}]" for i, y in enumerate(ys)]
    lines += [f"    {q} = p[{i}]" for i, q in enumerate(ps)]
    lines += [f"    {c} = {printer.doprint(v)}" for c, v in temps]
    lines.append(f"    out = np.empty({len(ys)})")
    lines += [f"    out[{i}] = {printer.doprint(e)}" for i, e in enumerate(reduced)]
    lines.append("    return out")
    return "\n".join(lines) + "\n"


def compile_rhs(states, exprs, params=(), cache_dir=None) -> RHS:
    """Compile the vector field ``d states/dt = exprs`` with numba.

    Parameters
    ----------
    states : sequence of sympy symbols, the state vector x (its order is the order of y).
    exprs : sequence of sympy expressions f(x; p), one per state (polynomials, sin, cos,
        tan and anything else sympy prints as Python ``math``).
    params : sequence of sympy symbols left symbolic and supplied at integration time.
    cache_dir : directory for the generated module and numba's on-disk cache, or None for
        an in-memory compile.  The module file is named by the SHA-256 of its source,
        so changed expressions (or state/param order) can never pick up a stale cache.

    The generated source (with common subexpressions eliminated) is in ``RHS.source``;
    ``RHS.compile_time`` includes code generation.  For a 6-state, 150-term cubic field this
    is ~1.3 s, ~0.2 s on a cache hit.
    """
    start = time.perf_counter()
    states, exprs, params = _symbols(states, exprs, params)
    source = _rhs_source(states, exprs, params)
    if cache_dir is None:
        namespace = {"CACHE": False}
        exec(compile(source, "<wingrock.simulate.compile_rhs>", "exec"), namespace)
        func = namespace["rhs"]
    else:
        digest = hashlib.sha256(source.encode()).hexdigest()[:20]
        os.makedirs(cache_dir, exist_ok=True)
        path = os.path.join(cache_dir, f"rhs_{digest}.py")
        if not os.path.exists(path):
            # Write-then-rename: concurrent workers never import a half-written file and
            # an existing file keeps its mtime, which numba's cache index is keyed on.
            fd, tmp = tempfile.mkstemp(dir=cache_dir, suffix=".tmp")
            with os.fdopen(fd, "w") as fh:
                fh.write(source.replace("cache=CACHE", "cache=True"))
            os.replace(tmp, path)
        name = f"wingrock_rhs_{digest}"
        module = sys.modules.get(name)
        if module is None:
            spec = importlib.util.spec_from_file_location(name, path)
            module = importlib.util.module_from_spec(spec)
            # numba's cached code re-imports its module by name when it is loaded
            sys.modules[name] = module
            spec.loader.exec_module(module)
        func = module.rhs
    return RHS(func, tuple(map(str, states)), tuple(map(str, params)), "numba",
               time.perf_counter() - start, source)


def lambdify_rhs(states, exprs, params=()) -> RHS:
    """The same vector field through plain ``sympy.lambdify(modules='numpy')``: the slow
    reference implementation, independent of :func:`compile_rhs`'s code generation."""
    states, exprs, params = _symbols(states, exprs, params)
    start = time.perf_counter()
    f = sp.lambdify([states, params], exprs, modules="numpy")

    def func(t, y, p):
        return np.array(f(y, p), dtype=float)

    return RHS(func, tuple(map(str, states)), tuple(map(str, params)), "lambdify",
               time.perf_counter() - start)


# ---------------------------------------------------------------------------------------
# Integration
# ---------------------------------------------------------------------------------------

@dataclass
class Simulation:
    """Result of :func:`simulate`.

    ``t`` is the uniform output grid (up to the stop time), ``x`` the states on it with shape
    (n_states, n_t) as in ``solve_ivp``; ``sim['phi']`` is the row of the named state.
    ``status`` is 'ok', 'left_validity' or 'integrator_failed'; ``t_stop``/``x_stop`` are
    the time and state where integration ended: the located validity crossing, t_end, or on
    a failure the last time reached (the numba integrator: the last accepted step; scipy:
    the last grid point, the failure lying within dt after it); ``message`` says why.
    ``nfev`` counts right-hand-side evaluations, ``n_steps`` accepted steps (numba only).
    """

    t: np.ndarray
    x: np.ndarray
    status: str
    message: str
    t_stop: float
    x_stop: np.ndarray
    names: tuple[str, ...] = ()
    nfev: int = 0
    wall_time: float = 0.0
    integrator: str = ""
    n_steps: int = 0

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.x[self.names.index(name)]
        except ValueError:
            raise KeyError(f"no state {name!r}; states are {self.names}") from None

    @property
    def ok(self) -> bool:
        return self.status == "ok"


def _validity_bounds(validity, names):
    """State indices and bounds lo < x_i < hi of a mapping {state name: bound}: a number b
    means |x| < b, a pair (lo, hi) means lo < x < hi (None for an open side)."""
    idx, lo, hi = [], [], []
    for name, bound in validity.items():
        if name not in names:
            raise KeyError(f"validity bound on unknown state {name!r}; states are {names}")
        a, b = (-bound, bound) if np.isscalar(bound) else bound
        idx.append(names.index(name))
        lo.append(-np.inf if a is None else a)
        hi.append(np.inf if b is None else b)
    idx, lo, hi = np.array(idx, dtype=np.int64), np.array(lo, float), np.array(hi, float)
    label = ", ".join(f"{lo[k]:g} < {names[i]} < {hi[k]:g}" for k, i in enumerate(idx))
    return idx, lo, hi, label


def _validity_event(validity, names):
    """Terminal event g(t, y, *args) > 0 inside the validity region for ``solve_ivp``.

    ``validity`` is a callable g(t, y) (positive inside) or a mapping of bounds
    (:func:`_validity_bounds`), combined into one event: the smallest margin to any bound.
    """
    if callable(validity):
        def event(t, y, *args):
            return validity(t, y)
        label = getattr(validity, "__name__", "validity function")
    else:
        idx, lo, hi, label = _validity_bounds(validity, names)

        def event(t, y, *args):
            v = y[idx]
            return min(np.min(hi - v), np.min(v - lo))
    event.terminal = True
    event.direction = -1
    return event, label


# --- DOP853 in numba: a port of scipy.integrate.DOP853 (scipy/integrate/_ivp/rk.py) ------
# Same tableau and controller constants (scipy's own), error norm, step-size controller,
# initial step and 7th-order dense output, with the stage sums through BLAS (np.dot) as in
# scipy: on one machine the steps and sampled histories agree with solve_ivp bitwise.
# Python's min/max keep the first argument unless the second compares smaller/larger;
# _first_min and _first_max do the same so that a NaN propagates (or not) as in scipy.

_N_STAGES = _dop853.N_STAGES                      # 12
_A = np.ascontiguousarray(_dop853.A)              # 16 x 16, rows 13.. are the extra stages
_B = np.ascontiguousarray(_dop853.B)
_C = np.ascontiguousarray(_dop853.C)
_E3 = np.ascontiguousarray(_dop853.E3)
_E5 = np.ascontiguousarray(_dop853.E5)
_D = np.ascontiguousarray(_dop853.D)
_ERROR_EXPONENT = -1.0 / (7 + 1)                  # error estimator order 7

# integrator status codes
_RUNNING, _FINISHED, _LEFT_VALIDITY, _TOO_SMALL_STEP, _MAX_STEPS, _NONFINITE = range(6)


@numba.njit(cache=True)
def _first_min(a, b):
    return b if b < a else a


@numba.njit(cache=True)
def _first_max(a, b):
    return b if b > a else a


@numba.njit(cache=True)
def _rms(x):
    """scipy's common.norm: RMS norm."""
    return np.sqrt(np.dot(x, x)) / x.size ** 0.5


@numba.njit(cache=True)
def _combine(K, coef, s, h, y):
    """y + (K[:s].T @ coef[:s]) h, through BLAS like scipy's rk_step (same rounding)."""
    return y + np.dot(K[:s].T, coef[:s]) * h


@numba.njit(cache=True)
def _margin(y, vidx, vlo, vhi):
    """Smallest distance to a validity bound, > 0 inside (the scipy path's event)."""
    g = np.inf
    for k in range(vidx.size):
        v = y[vidx[k]]
        g = min(g, vhi[k] - v, v - vlo[k])
    return g


@numba.njit(cache=True)
def _dense(rhs, p, K, t_old, y_old, y, f, h):
    """Coefficients F (7 x n) of scipy's Dop853DenseOutput: 3 extra stages into K[13:16]."""
    for s in range(_N_STAGES + 1, 16):
        K[s] = rhs(t_old + _C[s] * h, _combine(K, _A[s], s, h, y_old), p)
    F = np.empty((7, y.size))
    delta = y - y_old
    F[0] = delta
    F[1] = h * K[0] - delta
    F[2] = 2 * delta - h * (f + K[0])
    F[3:] = h * np.dot(_D, K)
    return F


@numba.njit(cache=True)
def _interpolate(F, t_old, h, y_old, t):
    x = (t - t_old) / h
    y = np.zeros(y_old.size)
    for k in range(7):
        y += F[6 - k]
        if k % 2 == 0:
            y *= x
        else:
            y *= 1 - x
    return y + y_old


@numba.njit(cache=True)
def _initial_step(rhs, p, t0, y0, t_bound, max_step, f0, rtol, atol):
    """scipy's common.select_initial_step for error estimator order 7 (one evaluation)."""
    interval_length = abs(t_bound - t0)
    if interval_length == 0.0:
        return 0.0
    scale = atol + np.abs(y0) * rtol
    d0 = _rms(y0 / scale)
    d1 = _rms(f0 / scale)
    if d0 < 1e-5 or d1 < 1e-5:
        h0 = 1e-6
    else:
        h0 = 0.01 * d0 / d1
    h0 = _first_min(h0, interval_length)
    f1 = rhs(t0 + h0, y0 + h0 * f0, p)
    d2 = _rms((f1 - f0) / scale) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = _first_max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / _first_max(d1, d2)) ** (1 / 8)
    return _first_min(_first_min(_first_min(100 * h0, h1), interval_length), max_step)


_F64 = numba.types.float64
_VEC = _F64[::1]
# The rhs is a first-class function (any compile_rhs dispatcher converts to it): one
# compiled integrator, cached on disk, serves every right-hand side.
_RHS_ARGS, _RHS_RETURN = numba.core.sigutils.normalize_signature(_NUMBA_SIGNATURE)
_RHS_TYPE = numba.types.FunctionType(_RHS_RETURN(*_RHS_ARGS))


@numba.njit((_RHS_TYPE, _VEC, _F64, _VEC, _F64, _F64, _VEC, _F64, _VEC,
             numba.types.int64[::1], _VEC, _VEC, numba.types.int64), cache=True)
def _dop853_integrate(rhs, p, t0, y0, t_end, rtol, atol, max_step, t_grid, vidx, vlo, vhi,
                      max_steps):
    """Integrate forward from (t0, y0) to t_end, the dense output sampled at t_grid.

    Returns (status, n_out, x_out, t_stop, y_stop, nfev, n_steps).  ``nfev`` counts as
    solve_ivp does: the dense-output stages only on steps that sample the grid or locate
    a validity crossing.
    """
    n = y0.size
    x_out = np.empty((t_grid.size, n))
    K = np.empty((16, n))
    y = y0.copy()
    t = t0
    f = rhs(t, y, p)
    nfev = 1
    h_abs = _initial_step(rhs, p, t, y, t_end, max_step, f, rtol, atol)
    nfev += 1
    n_out = 0
    n_steps = 0
    status = _RUNNING
    if t == t_end:
        status = _FINISHED
    while status == _RUNNING:
        min_step = 10 * abs(np.nextafter(t, np.inf) - t)
        if h_abs > max_step:
            h_abs = max_step
        elif h_abs < min_step:
            h_abs = min_step
        rejected = False
        while True:
            if h_abs < min_step:
                status = _TOO_SMALL_STEP
                break
            t_new = t + h_abs
            if t_new - t_end > 0:
                t_new = t_end
            h = t_new - t
            h_abs = abs(h)
            K[0] = f
            for s in range(1, _N_STAGES):
                K[s] = rhs(t + _C[s] * h, _combine(K, _A[s], s, h, y), p)
            y_new = y + h * np.dot(K[:_N_STAGES].T, _B)
            f_new = rhs(t + h, y_new, p)
            K[_N_STAGES] = f_new
            nfev += _N_STAGES
            scale = atol + np.maximum(np.abs(y), np.abs(y_new)) * rtol
            err5 = np.dot(K[:_N_STAGES + 1].T, _E5) / scale
            err3 = np.dot(K[:_N_STAGES + 1].T, _E3) / scale
            e5 = np.sqrt(np.dot(err5, err5)) ** 2      # np.linalg.norm(err5)**2
            e3 = np.sqrt(np.dot(err3, err3)) ** 2
            if e5 == 0 and e3 == 0:
                error_norm = 0.0
            else:
                error_norm = h_abs * e5 / np.sqrt((e5 + 0.01 * e3) * n)
            if error_norm < 1:
                if error_norm == 0:
                    factor = _MAX_FACTOR
                else:
                    factor = _first_min(_MAX_FACTOR, _SAFETY * error_norm ** _ERROR_EXPONENT)
                if rejected:
                    factor = _first_min(1.0, factor)
                h_abs *= factor
                break
            h_abs *= _first_max(_MIN_FACTOR, _SAFETY * error_norm ** _ERROR_EXPONENT)
            rejected = True
        if status != _RUNNING:
            break
        t_old, y_old = t, y
        t, y, f = t_new, y_new, f_new
        n_steps += 1
        if t - t_end >= 0:
            status = _FINISHED
        have_dense = False
        F = np.empty((0, 0))
        if vidx.size and not _margin(y, vidx, vlo, vhi) > 0:
            # bisect the interpolant for the crossing, to the resolution of doubles
            F = _dense(rhs, p, K, t_old, y_old, y, f, h)
            nfev += 3
            have_dense = True
            a, b = t_old, t
            for _ in range(200):
                m = 0.5 * (a + b)
                if m <= a or m >= b:
                    break
                if _margin(_interpolate(F, t_old, h, y_old, m), vidx, vlo, vhi) > 0:
                    a = m
                else:
                    b = m
            t = b
            y = _interpolate(F, t_old, h, y_old, b)
            status = _LEFT_VALIDITY
        while n_out < t_grid.size and t_grid[n_out] <= t:
            if not have_dense:
                F = _dense(rhs, p, K, t_old, y_old, y, f, h)
                nfev += 3
                have_dense = True
            x_out[n_out] = _interpolate(F, t_old, h, y_old, t_grid[n_out])
            n_out += 1
        if status == _RUNNING:
            # the error estimate does not weigh the last stage f(t, y): check it
            if not np.all(np.isfinite(f)):
                status = _NONFINITE
            elif n_steps >= max_steps:
                status = _MAX_STEPS
    return status, n_out, x_out, t, y, nfev, n_steps


def _simulate_numba(rhs, p, x0, t0, t_end, t_eval, rtol, atol, max_step, bounds, max_steps):
    """Run :func:`_dop853_integrate`; returns the fields of a :class:`Simulation`."""
    vidx, vlo, vhi = bounds if bounds is not None else (
        np.zeros(0, np.int64), np.zeros(0), np.zeros(0))
    atol = np.broadcast_to(np.asarray(atol, float), x0.shape).copy()
    start = time.perf_counter()
    status, n_out, x_out, t_stop, x_stop, nfev, n_steps = _dop853_integrate(
        rhs.func, np.ascontiguousarray(p, float), float(t0), x0.copy(), float(t_end),
        float(rtol), atol, float(max_step), t_eval, vidx, vlo, vhi, int(max_steps))
    wall = time.perf_counter() - start
    if status == _FINISHED:
        status, message = "ok", "reached t_end"
    elif status == _LEFT_VALIDITY:
        status, message = "left_validity", ""
    else:
        message = {_TOO_SMALL_STEP: "required step size is less than 10 spacings of doubles",
                   _MAX_STEPS: f"maximum number of steps ({max_steps}) reached",
                   _NONFINITE: "non-finite derivative"}[status]
        status, message = "integrator_failed", f"integrator failed at t = {t_stop:.6g}: {message}"
    return (status, message, t_eval[:n_out], x_out[:n_out].T, float(t_stop), x_stop, nfev,
            n_steps, wall)


def _simulate_scipy(fun, args, x0, t0, t_end, t_eval, rtol, atol, method, max_step, event):
    start = time.perf_counter()
    sol = solve_ivp(fun, (t0, t_end), x0, method=method, t_eval=t_eval, rtol=rtol, atol=atol,
                    max_step=max_step, events=None if event is None else [event], args=args)
    wall = time.perf_counter() - start
    if sol.status == 1:
        status, message = "left_validity", ""
        t_stop, x_stop = float(sol.t_events[0][0]), sol.y_events[0][0]
    elif sol.status == 0:
        status, message = "ok", "reached t_end"
        t_stop, x_stop = float(sol.t[-1]), sol.y[:, -1]
    else:
        # solve_ivp does not report where it gave up; the last grid time reached is within
        # dt before the failure.
        status = "integrator_failed"
        t_stop = float(sol.t[-1]) if sol.t.size else t0
        x_stop = sol.y[:, -1] if sol.y.size else x0
        message = f"integrator failed near t = {t_stop:.6g}: {sol.message}"
    return status, message, sol.t, sol.y, t_stop, np.asarray(x_stop), int(sol.nfev), 0, wall


def output_grid(t_end, dt, t0=0.0) -> np.ndarray:
    """The uniform output grid t0 + k dt, k = 0, 1, ..., never past t_end."""
    n = int(np.floor((t_end - t0) / dt + 1e-9)) + 1
    return np.minimum(t0 + dt * np.arange(n), t_end)   # guard round-off past t_end


def simulate(rhs, x0, t_end, *, params=None, rtol=1e-10, atol=1e-12, method="DOP853",
             max_step=np.inf, dt=0.01, t0=0.0, validity=None, names=None, integrator=None,
             max_steps=1_000_000) -> Simulation:
    """Integrate dx/dt = rhs from x(t0) = x0 to t_end and sample the dense output every dt.

    Parameters
    ----------
    rhs : an :class:`RHS` (from :func:`compile_rhs`/:func:`lambdify_rhs`, parameters via
        ``params``) or any callable f(t, y) accepted by ``solve_ivp``.
    x0 : initial state.
    t_end, t0, dt : time span (t_end > t0) and output grid t0 + k dt (k = 0, 1, ..., t <= t_end).
    params : parameter values for an RHS with symbolic parameters (sequence or mapping).
    rtol, atol, method, max_step : as in ``solve_ivp`` (rtol is raised to 100 eps as scipy
        does).
    validity : None, a mapping {state name: bound} (see :func:`_validity_bounds`), e.g.
        {'phi': np.pi/2}, or (scipy integrator only) a callable g(t, y) that is positive
        inside the validity region.  Leaving the region stops the integration with status
        'left_validity' at the crossing time, located on the dense output.
    names : state names when rhs is a plain callable (an RHS carries its own).
    integrator : 'numba' (the compiled DOP853 port, whole step loop in machine code; needs a
        numba RHS and method 'DOP853') or 'scipy' (``solve_ivp``).  Default: 'numba' when
        possible, else 'scipy'.
    max_steps : accepted-step limit of the numba integrator (a failure when reached).

    A failing integrator (step size underflow on finite-time blow-up, the step limit)
    gives status 'integrator_failed' with a message, and so does a non-finite derivative
    at x0; an x0 outside the validity region gives 'left_validity' at t0.  No exception is
    raised for any of these stops.
    """
    x0 = np.asarray(x0, dtype=float)
    if isinstance(rhs, RHS):
        fun, args, names = rhs.func, (rhs.param_array(params),), rhs.states
    else:
        if params is not None:
            raise ValueError("params given but rhs is a plain callable")
        fun, args, names = rhs, None, tuple(names) if names is not None else ()
    names = tuple(names)
    if names and len(names) != x0.size:
        raise ValueError(f"x0 has {x0.size} entries for states {names}")
    numba_ok = (isinstance(rhs, RHS) and rhs.backend == "numba" and method == "DOP853"
                and not callable(validity))
    if integrator is None:
        integrator = "numba" if numba_ok else "scipy"
    elif integrator == "numba" and not numba_ok:
        raise ValueError("integrator='numba' needs a compile_rhs RHS, method 'DOP853' and "
                         "validity bounds given as a mapping")
    elif integrator not in ("numba", "scipy"):
        raise ValueError(f"unknown integrator {integrator!r}")

    t_eval = output_grid(t_end, dt, t0)

    def stopped(status, message):
        return Simulation(t_eval[:1], x0[:, None], status, message, float(t0), x0, names,
                          integrator=integrator)

    event, bounds = None, None
    if validity is not None:
        event, label = _validity_event(validity, names)
        if not callable(validity):
            bounds = _validity_bounds(validity, names)[:3]
        if not event(t0, x0) > 0:
            return stopped("left_validity", f"x0 is outside the validity region ({label})")
    f0 = fun(t0, x0, *(args or ()))
    if not np.all(np.isfinite(f0)):
        # solve_ivp would loop forever on a NaN initial step size
        return stopped("integrator_failed", f"non-finite derivative at x0: {f0}")

    if integrator == "numba":
        rtol = max(rtol, 100 * np.finfo(float).eps)
        out = _simulate_numba(rhs, args[0], x0, t0, t_end, t_eval, rtol, atol, max_step,
                              bounds, max_steps)
    else:
        out = _simulate_scipy(fun, args, x0, t0, t_end, t_eval, rtol, atol, method, max_step,
                              event)
    status, message, t, x, t_stop, x_stop, nfev, n_steps, wall = out
    if status == "left_validity":
        message = f"left validity region ({label}) at t = {t_stop:.6g}"
    return Simulation(t, x, status, message, t_stop, np.asarray(x_stop), names, nfev, wall,
                      integrator, n_steps)


def benchmark(states, exprs, x0, t_end, *, params=(), param_values=None, rtol=1e-10,
              atol=1e-12, dt=0.01, cache_dir=None, repeat=1) -> dict:
    """Wall times of one DOP853 integration of the same field three ways, side by side:

    * 'compiled': numba rhs (:func:`compile_rhs`) in the numba DOP853 integrator,
    * 'lambdify': plain ``sympy.lambdify`` rhs in ``solve_ivp`` (the reference),
    * 'numba_rhs_scipy': the numba rhs in ``solve_ivp`` (how much the step loop costs).

    Same x0, [0, t_end], tolerances and output grid for all; the numba integrator is
    compiled (or loaded from cache) by a short warm-up run first and the best of ``repeat``
    runs of the fast variants is taken.  ``max_abs_diff`` compares the sampled histories of
    'compiled' and 'lambdify' (a consistency check: same algorithm, same tolerance).
    """
    compiled = compile_rhs(states, exprs, params, cache_dir=cache_dir)
    plain = lambdify_rhs(states, exprs, params)
    kw = dict(params=param_values, rtol=rtol, atol=atol, dt=dt)
    start = time.perf_counter()
    simulate(compiled, x0, min(t_end, 1.0), **kw)
    warmup = time.perf_counter() - start

    def best(rhs, integrator, n):
        runs = [simulate(rhs, x0, t_end, integrator=integrator, **kw) for _ in range(n)]
        return min(runs, key=lambda r: r.wall_time)

    runs = {"compiled": best(compiled, "numba", repeat),
            "lambdify": best(plain, "scipy", 1),
            "numba_rhs_scipy": best(compiled, "scipy", repeat)}
    a, b = runs["compiled"], runs["lambdify"]
    m = min(a.t.size, b.t.size)
    return {
        "n_states": len(compiled.states),
        "t_end": float(t_end), "method": "DOP853", "rtol": rtol, "atol": atol, "dt": dt,
        "rhs_compile_time_s": compiled.compile_time,
        "integrator_warmup_s": warmup,
        "wall_s": {k: r.wall_time for k, r in runs.items()},
        "nfev": {k: r.nfev for k, r in runs.items()},
        "status": {k: r.status for k, r in runs.items()},
        "n_steps": a.n_steps,
        "speedup": b.wall_time / a.wall_time,
        "speedup_numba_rhs_scipy": b.wall_time / runs["numba_rhs_scipy"].wall_time,
        "max_abs_diff": float(np.max(np.abs(a.x[:, :m] - b.x[:, :m]))),
        "numba_version": numba.__version__,
    }


# ---------------------------------------------------------------------------------------
# Measurements on a uniformly sampled signal y(t) (peaks refined by a parabola)
# ---------------------------------------------------------------------------------------

def _window(t, y, window):
    t, y = np.asarray(t, float), np.asarray(y, float)
    if window is None:
        return t, y
    keep = t >= t[-1] - window
    return t[keep], y[keep]


def envelope(t, y, kind="max"):
    """Peaks of y: local maxima ('max'), local minima ('min') or maxima of |y| ('abs').

    Returns (t_peaks, y_peaks); each interior extremum is refined by the parabola through
    the sample and its two neighbours (exact to O(dt^3) for a smooth signal).
    """
    t, y = np.asarray(t, float), np.asarray(y, float)
    s = {"max": y, "min": -y, "abs": np.abs(y)}[kind]
    i = np.flatnonzero((s[1:-1] > s[:-2]) & (s[1:-1] >= s[2:])) + 1
    s0, s1, s2 = s[i - 1], s[i], s[i + 1]
    curv = s0 - 2 * s1 + s2
    with np.errstate(divide="ignore", invalid="ignore"):
        u = np.where(curv < 0, 0.5 * (s0 - s2) / curv, 0.0)   # offset in samples, |u| <= 1/2
    h = np.where(u < 0, t[i] - t[i - 1], t[i + 1] - t[i])
    tp = t[i] + u * h
    peak = s1 - 0.25 * (s0 - s2) * u
    return tp, (-peak if kind == "min" else peak)


def amplitude_envelope(t, y):
    """Half peak-to-peak amplitude per cycle: at each maximum, (max - min)/2 with the minimum
    envelope interpolated to that time by a cubic spline (insensitive to a mean offset;
    linear interpolation would bias a curved envelope by ~A'' T^2/8)."""
    tmax, vmax = envelope(t, y, "max")
    tmin, vmin = envelope(t, y, "min")
    if tmin.size < 2 or tmax.size < 1:
        return np.empty(0), np.empty(0)
    keep = (tmax >= tmin[0]) & (tmax <= tmin[-1])
    tmax, vmax = tmax[keep], vmax[keep]
    return tmax, 0.5 * (vmax - CubicSpline(tmin, vmin)(tmax))


def _half_range(t, y, t_from, t_to):
    """Half the peak-to-peak excursion of y over t_from <= t <= t_to, using the refined peaks."""
    keep = (t >= t_from) & (t <= t_to)
    t, y = t[keep], y[keep]
    hi = np.concatenate(([y.max()], envelope(t, y, "max")[1])).max()
    lo = np.concatenate(([y.min()], envelope(t, y, "min")[1])).min()
    return 0.5 * float(hi - lo)


def steady_amplitude(t, y, window=40.0) -> float:
    """Half the peak-to-peak excursion over the final ``window`` seconds (refined peaks)."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    return _half_range(t, y, t[-1] - window, t[-1])


class Trend(NamedTuple):
    """Outcome of :func:`amplitude_trend`."""

    kind: str            # 'growing' | 'decaying' | 'steady' | 'no_oscillation'
    growth_rate: float   # sigma in A ~ exp(sigma t), 1/s, from the two windows
    amplitude: float     # half peak-to-peak over the last window


def amplitude_trend(t, y, window=40.0, tol=0.01, floor=1e-8) -> Trend:
    """Decide from the simulated response whether the oscillation grows, decays or is steady.

    Criterion: A2 = half peak-to-peak over the last ``window`` seconds, A1 = the same over the
    window before; r = ln(A2/A1).  |r| <= tol is 'steady', r > tol 'growing', r < -tol
    'decaying'.  The default tol = 0.01 is a 1 % change per 40 s, |sigma| < 2.5e-4 1/s: a
    slower drift than that is called steady.  Taking extremes over whole windows (many
    cycles) rather than per-cycle peaks makes the decision insensitive to the waveform
    (harmonics, several maxima per cycle).  A2 < ``floor`` is 'no_oscillation'.
    """
    t, y = np.asarray(t, float), np.asarray(y, float)
    if t[-1] - t[0] < 2 * window:
        raise ValueError(f"record of {t[-1] - t[0]:g} s is shorter than two {window:g} s windows")
    a2 = _half_range(t, y, t[-1] - window, t[-1])
    a1 = _half_range(t, y, t[-1] - 2 * window, t[-1] - window)
    if a2 < floor:
        return Trend("no_oscillation", float("nan"), a2)
    r = np.log(a2 / a1)
    kind = "steady" if abs(r) <= tol else ("growing" if r > 0 else "decaying")
    return Trend(kind, float(r / window), a2)


def limit_cycle(t, y, window=40.0, tol=0.01, floor=1e-8) -> bool:
    """True if the signal settles on a sustained oscillation (:func:`amplitude_trend` is
    'steady' with an amplitude above ``floor``)."""
    return amplitude_trend(t, y, window, tol, floor).kind == "steady"


def _crossings(t, y, level):
    """Upward crossing times of ``level``, linearly interpolated between samples."""
    d = y - level
    i = np.flatnonzero((d[:-1] < 0) & (d[1:] >= 0))
    return t[i] - d[i] * (t[i + 1] - t[i]) / (d[i + 1] - d[i])


def steady_mean(t, y, window=40.0) -> float:
    """Time average over the final ``window`` seconds, taken over a whole number of cycles
    (between the first and last upward crossing of the mid-range level) so that a partial
    cycle does not bias it; the plain mean if fewer than two crossings."""
    t, y = _window(t, y, window)
    tc = _crossings(t, y, 0.5 * (y.max() + y.min()))
    if tc.size < 2:
        return float(np.mean(y))
    grid = np.concatenate(([tc[0]], t[(t > tc[0]) & (t < tc[-1])], [tc[-1]]))
    return float(np.trapezoid(np.interp(grid, t, y), grid) / (tc[-1] - tc[0]))


def dominant_frequency(t, y, window=40.0) -> float:
    """Angular frequency (rad/s) from upward crossings of the mid-range level in the final
    ``window`` seconds (None: whole record): 2 pi (n - 1) / (t_n - t_1).

    For a periodic signal the interpolation error of each crossing repeats from cycle to
    cycle and cancels in t_n - t_1; a waveform that crosses its mid-range more than twice
    per cycle (strong harmonics) is not supported.
    """
    t, y = _window(t, y, window)
    tc = _crossings(t, y, 0.5 * (y.max() + y.min()))
    if tc.size < 2:
        raise ValueError("fewer than two level crossings: no oscillation to measure")
    return 2 * np.pi * (tc.size - 1) / (tc[-1] - tc[0])


def rise_time(t, y, fraction=0.95, window=40.0) -> float:
    """First time the amplitude reaches ``fraction`` of :func:`steady_amplitude` (final
    ``window`` s).  The per-cycle amplitudes (:func:`amplitude_envelope`) are joined by a
    cubic spline, since linear interpolation between cycles of a concave envelope is late
    by a fair fraction of a period.  NaN if the amplitude never gets there; the first cycle's
    time if it starts above the target (e.g. a response decaying onto its limit cycle).
    """
    target = fraction * steady_amplitude(t, y, window)
    ta, a = amplitude_envelope(t, y)
    above = np.flatnonzero(a >= target)
    if above.size == 0:
        return float("nan")
    k = above[0]
    if k == 0:
        return float(ta[0])
    spline = CubicSpline(ta, a)
    return float(brentq(lambda s: spline(s) - target, ta[k - 1], ta[k]))
