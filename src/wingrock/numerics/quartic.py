"""The characteristic-polynomial route of :mod:`wingrock.model.characteristic` in numba, one point at a time.

:func:`class_coefficients` gives the coefficients a1..a4 (H1) of the lateral blocks of many linear classes of an
ensemble on a scan of angles, each block summed from per-choice tables of its entries and never stored, and
whether Eq. 8 has a Dutch roll there; :func:`dutch_roll_sign` gives the sign of Re lambda_DR from coefficients
and :func:`dutch_roll_real` its value, the root of the Dutch-roll factor polished by Newton's method.
The formulas, and the order of their operations, are those of the numpy functions of
:mod:`wingrock.model.characteristic` (:func:`~wingrock.model.characteristic.coefficients`,
:func:`~wingrock.model.characteristic.dutch_roll_sign`), which stay the reference the tests hold these to: a
point's work is a few hundred operations, which numpy spreads over dozens of temporary arrays of the batch's
size, here done in registers in one pass. Division follows numpy's rules (inf and nan, no exception), as the
numpy route does under ``np.errstate``.

The functions are compiled once per machine (:func:`wingrock.numerics.codegen.cache_per_machine`): the first call
of each on a machine compiles it, the processes after that load it from the cache.
"""

from __future__ import annotations

import numba
import numpy as np

from wingrock.model.characteristic import CERTAIN_RTOL
from wingrock.numerics.codegen import cache_per_machine

__all__ = ["class_coefficients", "dutch_roll_sign", "dutch_roll_real", "compile_all"]

#: Positions of the beta column's rows phi, p, r (d phi'/d beta, d p'/d beta, d r'/d beta) in a lateral block
#: row-major (states beta, phi, p, r).
_BETA_COLUMN = (4, 8, 12)

cache_per_machine(__file__)
_JIT = {"cache": True, "error_model": "numpy", "nogil": True}


#: The principal minors of order 3 (rows and columns) and the terms of Laplace's expansion of the determinant
#: along rows 0 and 1 (the columns of the minor of rows 0, 1, of its complement in rows 2, 3, and the sign), in
#: the order of :func:`wingrock.model.characteristic.coefficients`. The loops over them pass the indices as
#: integers, not as literals, for which numba would compile a helper once per combination.
_TRIPLES = ((0, 1, 2), (0, 1, 3), (0, 2, 3), (1, 2, 3))
_LAPLACE = (
    (0, 1, 2, 3, 1.0),
    (0, 2, 1, 3, -1.0),
    (0, 3, 1, 2, 1.0),
    (1, 2, 0, 3, 1.0),
    (1, 3, 0, 2, -1.0),
    (2, 3, 0, 1, 1.0),
)


@numba.njit(**_JIT)
def _minor3(m, i, j, k):
    """The principal minor of rows and columns i, j, k of the row-major 4x4 ``m``, as in
    :func:`wingrock.model.characteristic.coefficients`."""
    return (
        m[4 * i + i] * (m[4 * j + j] * m[4 * k + k] - m[4 * j + k] * m[4 * k + j])
        - m[4 * i + j] * (m[4 * j + i] * m[4 * k + k] - m[4 * j + k] * m[4 * k + i])
        + m[4 * i + k] * (m[4 * j + i] * m[4 * k + j] - m[4 * j + j] * m[4 * k + i])
    )


@numba.njit(**_JIT)
def _pair(m, r, c, d):
    """The 2x2 minor of rows r, r + 1 and columns c, d of the row-major 4x4 ``m``."""
    return m[4 * r + c] * m[4 * r + 4 + d] - m[4 * r + d] * m[4 * r + 4 + c]


@numba.njit(**_JIT)
def _coefficients(m, out):
    """a1..a4 of (H1) of the row-major 4x4 ``m`` into ``out`` (4,), the sums in the order of
    :func:`wingrock.model.characteristic.coefficients` (a sign of a term is exact, so the same roundings)."""
    out[0] = -(m[0] + m[5] + m[10] + m[15])
    a2 = 0.0
    for i in range(4):
        for j in range(i + 1, 4):
            a2 = a2 + (m[5 * i] * m[5 * j] - m[4 * i + j] * m[4 * j + i])
    out[1] = a2
    a3 = 0.0
    for i, j, k in _TRIPLES:
        a3 = a3 - _minor3(m, i, j, k)
    out[2] = a3
    a4 = 0.0
    for c, d, e, f, sign in _LAPLACE:
        a4 = a4 + sign * (_pair(m, 0, c, d) * _pair(m, 2, e, f))
    out[3] = a4


@numba.njit(**_JIT)
def class_coefficients(base, tables, rows, varying, pitch, beta_weights, coef, dutch_roll):
    """The coefficients a1..a4 of the lateral block of each class at each angle, into ``coef`` (classes, angles,
    4), and whether Eq. 8 has omega1^2 > 0 and Omega^2 > 0 there, into ``dutch_roll`` (classes, angles).

    A class's entries at an angle are ``base`` (angles, entries) plus, at the positions ``varying`` (the entries
    that depend on the choices), the rows ``rows[class]`` of ``tables`` (table rows, angles * len(varying)), one
    row per choice of the class; the first 16 entries are the lateral block row-major (states beta, phi, p, r),
    entry ``pitch`` is dq'/dtheta (minus Omega^2). ``beta_weights`` (angles, 3) are g/V cos alpha0, sin alpha0
    and cos alpha0, the weights of the beta column in omega1^2 as
    :func:`wingrock.model.parametric.eq8_frequencies_squared` sums it.

    The table rows are added in order, from zero; the partial sums of a class are kept, so that the next class
    adds only its rows from the first that differs (classes in the order of their indices share their first
    choices)."""
    n_angles, n_varying = base.shape[0], varying.shape[0]
    width = n_angles * n_varying
    n_choices = rows.shape[1]
    partial = np.zeros((n_choices + 1, width))  # partial[t]: the sum of the class's first t rows
    added = partial[n_choices]
    n_entries = base.shape[1]
    entries = np.empty(n_entries)
    phi, p, r = _BETA_COLUMN
    for i in range(rows.shape[0]):
        first = 0
        if i > 0:
            while first < n_choices and rows[i, first] == rows[i - 1, first]:
                first += 1
        for t in range(first, n_choices):
            row, before, after = tables[rows[i, t]], partial[t], partial[t + 1]
            for k in range(width):
                after[k] = before[k] + row[k]
        for a in range(n_angles):
            for k in range(n_entries):
                entries[k] = base[a, k]
            for v in range(n_varying):
                entries[varying[v]] += added[a * n_varying + v]
            _coefficients(entries, coef[i, a])
            w = beta_weights[a]
            w2 = -(w[0] * entries[phi] + w[1] * entries[p] - w[2] * entries[r])
            dutch_roll[i, a] = (w2 > 0) & (-entries[pitch] > 0)


@numba.njit(**_JIT)
def _hurwitz(a1, a2, a3, a4):
    """(Delta_3, the sum of the absolute values of its terms), as :func:`wingrock.model.characteristic.hurwitz`."""
    t0, t1, t2 = a1 * a2 * a3, a1 * a1 * a4, a3 * a3
    return t0 - t1 - t2, abs(t0) + abs(t1) + t2


@numba.njit(**_JIT)
def _one_pair_sign(a1, a2, a3, a4, rtol):
    """:func:`wingrock.model.characteristic.one_pair_sign` of one point."""
    d3, d3_scale = _hurwitz(a1, a2, a3, a4)
    c, c_scale = a2 * a2 + a1 * a3 - 4 * a4, a2 * a2 + abs(a1 * a3) + 4 * abs(a4)
    p, p_scale = c - 4 * a2 * a2 / 3, c_scale + 4 * a2 * a2 / 3
    q = -16 * a2**3 / 27 + 2 * a2 * c / 3 - d3
    q_scale = 16 * abs(a2) ** 3 / 27 + 2 * abs(a2) * c_scale / 3 + d3_scale
    D = (q / 2) ** 2 + (p / 3) ** 3
    decides = (
        (a1 > 0)
        & (a2 > 0)
        & (a3 > 0)
        & (a4 > 0)
        & (D > rtol * ((q_scale / 2) ** 2 + (p_scale / 3) ** 3))
        & (abs(d3) > rtol * d3_scale)
    )
    if not decides:
        return 0.0
    return 1.0 if d3 < 0 else -1.0


@numba.njit(**_JIT)
def _resolvent_root(a1, a2, a3, a4):
    """:func:`wingrock.model.characteristic.resolvent_root` of one point."""
    b, c, d = -2 * a2, a2 * a2 + a1 * a3 - 4 * a4, -_hurwitz(a1, a2, a3, a4)[0]
    p, q = c - b * b / 3, 2 * b**3 / 27 - b * c / 3 + d
    D = (q / 2) ** 2 + (p / 3) ** 3
    if D > 0:
        root = np.sqrt(D)
        v = np.cbrt(-q / 2 + root) + np.cbrt(-q / 2 - root)
    else:
        r = np.sqrt(np.maximum(-p / 3, 0.0))
        theta = np.arccos(np.minimum(np.maximum(-q / 2 / r**3, -1.0), 1.0))
        v = 2 * r * np.cos((theta + 2 * np.pi) / 3)
    u = v - b / 3
    for _ in range(2):
        value, slope = ((u + b) * u + c) * u + d, (3 * u + 2 * b) * u + c
        u = u - (value / slope if slope != 0 else 0.0)
    return u


@numba.njit(**_JIT)
def _dutch_roll_factor(a1, a2, a3, a4, rtol):
    """The real factorisation (H6) of one point, as :func:`wingrock.model.characteristic._factored_sign` makes it:
    (S of the Dutch roll's factor s^2 - S s + P, that factor's discriminant S^2 - 4 P (< 0: a complex pair; the
    factor of the smaller, of larger imaginary part), whether every choice clears rounding by ``rtol``)."""
    u = _resolvent_root(a1, a2, a3, a4)
    root = np.sqrt(a1 * a1 - 4 * u)
    big = -(a1 + np.copysign(root, a1)) / 2
    S1 = big
    S2 = u / big if big != 0 else 0.0
    P1 = (-a3 - S1 * (a2 - u)) / (S2 - S1)
    P2 = a2 - u - P1
    rho = np.maximum(np.maximum(abs(S1), abs(S2)), np.sqrt(np.maximum(abs(P1), abs(P2))))
    d1, d2 = S1 * S1 - 4 * P1, S2 * S2 - 4 * P2
    tol, tol2 = rtol * rho, rtol * rho * rho
    c = a2 * a2 + a1 * a3 - 4 * a4
    simple = abs((3 * u - 4 * a2) * u + c) > rtol * (3 * u * u + 4 * abs(a2 * u) + abs(c))
    back = (
        abs(-(S1 + S2) - a1) <= rtol * rho
        and abs(P1 + P2 + S1 * S2 - a2) <= rtol * rho**2
        and abs(-(S1 * P2 + S2 * P1) - a3) <= rtol * rho**3
        and abs(P1 * P2 - a4) <= rtol * rho**4
    )
    S_dr = S1 if d1 < d2 else S2
    d_dr = np.minimum(d1, d2)
    clear = simple and abs(S2 - S1) > tol and abs(d1) > tol2 and abs(d2) > tol2 and back
    clear = clear and (not d_dr < 0 or (abs(d1 - d2) > tol2 and abs(S_dr) > tol))
    return S_dr, d_dr, clear


@numba.njit(**_JIT)
def _factored_sign(a1, a2, a3, a4, rtol):
    """:func:`wingrock.model.characteristic._factored_sign` of one point."""
    S_dr, d_dr, clear = _dutch_roll_factor(a1, a2, a3, a4, rtol)
    if not clear:
        return 0.0
    if not d_dr < 0:
        return np.nan
    return 1.0 if S_dr >= 0 else -1.0


@numba.njit(**_JIT)
def _dutch_roll_reals(a, rtol, real, decided):
    """:func:`dutch_roll_real` of coefficients ``a`` (points, 4) into ``real`` and ``decided`` (points,)."""
    for i in range(a.shape[0]):
        a1, a2, a3, a4 = a[i, 0], a[i, 1], a[i, 2], a[i, 3]
        S, d, clear = _dutch_roll_factor(a1, a2, a3, a4, rtol)
        decided[i] = clear
        real[i] = np.nan
        if clear and d < 0:
            lam = complex(S / 2, np.sqrt(-d) / 2)
            for _ in range(2):  # Newton's method on (H1): the root to the rounding of the coefficients
                value = (((lam + a1) * lam + a2) * lam + a3) * lam + a4
                slope = ((4 * lam + 3 * a1) * lam + 2 * a2) * lam + a3
                if slope != 0:
                    lam = lam - value / slope
            real[i] = lam.real


@numba.njit(**_JIT)
def _dutch_roll_signs(a, rtol, out):
    """:func:`dutch_roll_sign` of coefficients ``a`` (points, 4) into ``out`` (points,), with the margin ``rtol``
    (an argument, not a global: numba would keep a global's value in its cache when only its module changes)."""
    for i in range(a.shape[0]):
        a1, a2, a3, a4 = a[i, 0], a[i, 1], a[i, 2], a[i, 3]
        sign = _one_pair_sign(a1, a2, a3, a4, rtol)
        out[i] = sign if sign != 0 else _factored_sign(a1, a2, a3, a4, rtol)


def dutch_roll_sign(a) -> np.ndarray:
    """The sign of Re lambda_DR where the polynomial decides it, as
    :func:`wingrock.model.characteristic.dutch_roll_sign`: +1 (Re >= 0), -1 (Re < 0), nan (no complex pair: no
    Dutch roll), 0 where the eigenvalues must decide. ``a``: coefficients (..., 4)."""
    a = np.ascontiguousarray(a, dtype=float)
    out = np.empty(a.shape[:-1])
    _dutch_roll_signs(a.reshape(-1, 4), CERTAIN_RTOL, out.reshape(-1))
    return out


def dutch_roll_real(a) -> tuple[np.ndarray, np.ndarray]:
    """(Re lambda_DR, nan without a complex pair, whether the polynomial decided) for coefficients ``a`` (..., 4):
    the Dutch-roll factor of the real factorisation (H6) where every choice of it clears rounding by
    :data:`~wingrock.model.characteristic.CERTAIN_RTOL` (as :func:`dutch_roll_sign` decides), its root polished by
    Newton's method on (H1), so that it is the eigenvalue to the rounding of the coefficients; where the
    factorisation does not decide (``decided`` False), the eigenvalues must (the value there is nan)."""
    a = np.ascontiguousarray(a, dtype=float)
    real, decided = np.empty(a.shape[:-1]), np.empty(a.shape[:-1], dtype=bool)
    _dutch_roll_reals(a.reshape(-1, 4), CERTAIN_RTOL, real.reshape(-1), decided.reshape(-1))
    return real, decided


def compile_all() -> bool:
    """Compile every function of the module on arguments of the types the scan passes, or load them from the
    cache: for a benchmark to time that apart from the work. Whether any was compiled (not in the cache)."""
    coef, flags = np.empty((1, 1, 4)), np.empty((1, 1), dtype=bool)
    base, tables, rows = np.zeros((1, 17)), np.zeros((1, 1)), np.zeros((1, 1), dtype=np.int64)
    class_coefficients(base, tables, rows, np.zeros(1, dtype=np.int64), 16, np.zeros((1, 3)), coef, flags)
    dutch_roll_sign(np.ones((1, 4)))
    dutch_roll_real(np.ones((1, 4)))
    return any(sum(f.stats.cache_misses.values()) for f in (class_coefficients, _dutch_roll_signs, _dutch_roll_reals))
