"""DOP853 in numba: a port of scipy.integrate.DOP853 (scipy/integrate/_ivp/rk.py), the whole step
loop in machine code.

Same tableau and controller constants (scipy's own, imported here and nowhere else), error norm,
step-size controller, initial step and 7th-order dense output, with the stage sums through BLAS
(np.dot) as in scipy: on one machine the steps and sampled histories agree with solve_ivp bitwise.
Python's min/max keep the first argument unless the second compares smaller/larger; _first_min
and _first_max do the same so that a NaN propagates (or not) as in scipy.

:func:`integrate` is compiled once for every right-hand side (a first-class function argument of
signature :data:`wingrock.numerics.codegen.SIGNATURE`) and cached on disk by numba once per machine
(:func:`wingrock.numerics.codegen.cache_per_machine`: a folder of the compile cache named by a hash of this file,
which every clone of the same version shares; a damaged entry there is compiled again).  The port follows the
scipy release :data:`SCIPY_VERSION`; another installed scipy gives a :class:`ScipyVersionWarning` on import.
"""

from __future__ import annotations

import warnings

import numba
import numpy as np
import scipy
from scipy.integrate._ivp import dop853_coefficients as _dop853
from scipy.integrate._ivp.rk import MAX_FACTOR as _MAX_FACTOR
from scipy.integrate._ivp.rk import MIN_FACTOR as _MIN_FACTOR
from scipy.integrate._ivp.rk import SAFETY as _SAFETY

from wingrock.numerics.codegen import SIGNATURE, cache_per_machine

__all__ = [
    "SCIPY_VERSION",
    "ScipyVersionWarning",
    "check_scipy_version",
    "integrate",
    "RUNNING",
    "FINISHED",
    "LEFT_VALIDITY",
    "TOO_SMALL_STEP",
    "MAX_STEPS",
    "NONFINITE",
]

#: The scipy release this is a port of (the pin in environment.txt).
SCIPY_VERSION = "1.17.1"


class ScipyVersionWarning(RuntimeWarning):
    """The installed scipy is not the release the port follows."""


def check_scipy_version(installed: str = scipy.__version__) -> None:
    """Warn unless ``installed`` is :data:`SCIPY_VERSION`."""
    if installed != SCIPY_VERSION:
        warnings.warn(
            f"wingrock.numerics.dop853 is a port of scipy {SCIPY_VERSION}'s DOP853 but scipy {installed} is "
            "installed: the numba integrator may no longer take solve_ivp's steps (run "
            "tests/test_simulate.py) and results may differ from the baselines",
            ScipyVersionWarning,
            stacklevel=2,
        )


check_scipy_version()

_N_STAGES = _dop853.N_STAGES  # 12
_A = np.ascontiguousarray(_dop853.A)  # 16 x 16, rows 13.. are the extra stages
_B = np.ascontiguousarray(_dop853.B)
_C = np.ascontiguousarray(_dop853.C)
_E3 = np.ascontiguousarray(_dop853.E3)
_E5 = np.ascontiguousarray(_dop853.E5)
_D = np.ascontiguousarray(_dop853.D)
_ERROR_EXPONENT = -1.0 / (7 + 1)  # error estimator order 7


cache_per_machine(__file__)  # compiled once per machine; a damaged cache entry is compiled again

# status codes of integrate
RUNNING, FINISHED, LEFT_VALIDITY, TOO_SMALL_STEP, MAX_STEPS, NONFINITE = range(6)


@numba.njit(cache=True)
def _first_min(a, b):
    return b if b < a else a


@numba.njit(cache=True)
def _first_max(a, b):
    return b if b > a else a


@numba.njit(cache=True)
def _rms(x):
    """scipy's common.norm: RMS norm."""
    return np.sqrt(np.dot(x, x)) / x.size**0.5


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
_RHS_ARGS, _RHS_RETURN = numba.core.sigutils.normalize_signature(SIGNATURE)
_RHS_TYPE = numba.types.FunctionType(_RHS_RETURN(*_RHS_ARGS))


@numba.njit(
    (_RHS_TYPE, _VEC, _F64, _VEC, _F64, _F64, _VEC, _F64, _VEC, numba.types.int64[::1], _VEC, _VEC, numba.types.int64),
    cache=True,
)
def integrate(rhs, p, t0, y0, t_end, rtol, atol, max_step, t_grid, vidx, vlo, vhi, max_steps):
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
    status = RUNNING
    if t == t_end:
        status = FINISHED
    while status == RUNNING:
        min_step = 10 * abs(np.nextafter(t, np.inf) - t)
        if h_abs > max_step:
            h_abs = max_step
        elif h_abs < min_step:
            h_abs = min_step
        rejected = False
        while True:
            if h_abs < min_step:
                status = TOO_SMALL_STEP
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
            err5 = np.dot(K[: _N_STAGES + 1].T, _E5) / scale
            err3 = np.dot(K[: _N_STAGES + 1].T, _E3) / scale
            e5 = np.sqrt(np.dot(err5, err5)) ** 2  # np.linalg.norm(err5)**2
            e3 = np.sqrt(np.dot(err3, err3)) ** 2
            if e5 == 0 and e3 == 0:
                error_norm = 0.0
            else:
                error_norm = h_abs * e5 / np.sqrt((e5 + 0.01 * e3) * n)
            if error_norm < 1:
                if error_norm == 0:
                    factor = _MAX_FACTOR
                else:
                    factor = _first_min(_MAX_FACTOR, _SAFETY * error_norm**_ERROR_EXPONENT)
                if rejected:
                    factor = _first_min(1.0, factor)
                h_abs *= factor
                break
            h_abs *= _first_max(_MIN_FACTOR, _SAFETY * error_norm**_ERROR_EXPONENT)
            rejected = True
        if status != RUNNING:
            break
        t_old, y_old = t, y
        t, y, f = t_new, y_new, f_new
        n_steps += 1
        if t - t_end >= 0:
            status = FINISHED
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
            status = LEFT_VALIDITY
        while n_out < t_grid.size and t_grid[n_out] <= t:
            if not have_dense:
                F = _dense(rhs, p, K, t_old, y_old, y, f, h)
                nfev += 3
                have_dense = True
            x_out[n_out] = _interpolate(F, t_old, h, y_old, t_grid[n_out])
            n_out += 1
        if status == RUNNING:
            # the error estimate does not weigh the last stage f(t, y): check it
            if not np.all(np.isfinite(f)):
                status = NONFINITE
            elif n_steps >= max_steps:
                status = MAX_STEPS
    return status, n_out, x_out, t, y, nfev, n_steps
