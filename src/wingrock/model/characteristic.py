"""The linear analysis from the characteristic polynomial of the lateral block, with the eigenvalues as the check.

The lateral block A (states beta, phi, p, r) of the trim's Jacobian, the one whose eigenvalues the Dutch-roll
route of :meth:`wingrock.model.parametric.ParametricModel.dutch_roll` takes, has the characteristic polynomial

    det(sI - A) = s^4 + a1 s^3 + a2 s^2 + a3 s + a4,   a_k = (-1)^k E_k(A)                          (H1)

with E_k the sum of the principal minors of order k (a1 = -trace A, a4 = det A): exact polynomials in the
entries of A, which are themselves the parametric model's functions of alpha0 and of the data file's numbers.
Its Hurwitz determinants are

    Delta_1 = a1,   Delta_2 = a1 a2 - a3,   Delta_3 = a1 a2 a3 - a1^2 a4 - a3^2,   Delta_4 = a4 Delta_3   (H2)

and by Orlando's formula Delta_3 is the product of the pairwise sums of the roots,

    Delta_3 = prod_{i<j} (lambda_i + lambda_j).                                                      (H3)

With one complex pair x +- iy and two real roots r1, r2 this is 2x (r1 + r2) |x + r1 + iy|^2 |x + r2 + iy|^2,
so where the two real roots (the roll and spiral modes) are negative, sign Re lambda = -sign Delta_3: the
Dutch roll turns unstable where Delta_3 changes sign from + to -. Where the quartic has exactly one complex
pair and (Descartes' rule of signs) no non-negative real root, as where a1..a4 > 0, the pair is the Dutch roll of the eigenvalue route (the only oscillatory lateral pair) and its sign is
decided by Delta_3 (:func:`dutch_roll_sign`). At a root of Delta_3 where a pair +-i omega sits on the imaginary
axis the quartic factors as

    (s^2 + omega^2) (s^2 + a1 s + a4 / omega^2),   omega^2 = a3 / a1 > 0,                           (H4)

(a pair of real roots +-r instead gives a3 / a1 = -r^2 < 0): the other two modes are stable where a1 > 0 and
a4 > 0, and the crossing pair, whatever the other modes do, is the Dutch roll (the oscillatory pair of largest imaginary part) where the other
factor's roots are real or have an imaginary part below omega, a4 / omega^2 - a1^2 / 4 < omega^2
(:func:`crossing_is_dutch_roll`).

Beyond the case of stable roll and spiral modes, the real factorisation of the quartic (H5, H6 of
:func:`dutch_roll_sign`) names the Dutch roll among two complex pairs and gives its sign with unstable other
modes. The correspondence with the eigenvalue route is exact by construction: where every choice of that
factorisation clears rounding by :data:`CERTAIN_RTOL`, the polynomial decides; at the few points where one does
not (a point within rounding of a sign change, of a coalescence of roots, of a tie in imaginary part) the
eigenvalues decide. Where a1..a4 > 0 and the quartic has exactly one complex pair, the sign of Delta_3 alone
decides (:func:`one_pair_sign`) and the factorisation is not computed. Onsets are the sign changes of
Re lambda_DR on the scan, refined as the roots of Delta_3 (:func:`newton`) where the bracket and the root
satisfy (H4), by the eigenvalues elsewhere (:func:`illinois`).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = [
    "CERTAIN_RTOL",
    "coefficients",
    "hurwitz",
    "resolvent_root",
    "one_pair_sign",
    "dutch_roll_sign",
    "crossing_is_dutch_roll",
    "illinois",
    "newton",
]

#: Brackets up to which :func:`newton` refines one at a time in Python numbers (its array steps cost more for few).
_ONE_BY_ONE = 4
#: Relative margin (to the sum of the absolute values of its terms) by which the discriminant and Delta_3 must
#: clear zero for the polynomial to decide a sign; nearer zero the eigenvalues decide.
CERTAIN_RTOL = 1e-8
_PAIRS = ((0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3))


def coefficients(A) -> np.ndarray:
    """a1..a4 of (H1) for a (..., 4, 4) array: shape (..., 4), the principal-minor sums with their signs. One matrix
    (4, 4) is done in the Python numbers of its entries (the same operations in the same order, without the cost
    of an array operation per term)."""
    A = np.asarray(A)
    if A.ndim == 2:
        return np.array(_principal_minor_sums(A.tolist()), dtype=A.dtype if A.dtype == object else None)
    rows = np.moveaxis(A, (-2, -1), (0, 1))
    a = _principal_minor_sums([[rows[i, j] for j in range(4)] for i in range(4)])
    return np.stack(np.broadcast_arrays(*a), axis=-1)


def _principal_minor_sums(m) -> tuple:
    """(a1, a2, a3, a4) of (H1) from the entries m[i][j] of A (numbers or arrays of them), written out: the 2x2
    principal minors, the 3x3 ones by their first rows, det A by Laplace's expansion along rows 0 and 1 (the 2x2
    minors of rows (0, 1) times their complements)."""
    (m00, m01, m02, m03), (m10, m11, m12, m13), (m20, m21, m22, m23), (m30, m31, m32, m33) = m
    a1 = -(m00 + m11 + m22 + m33)
    a2 = (
        (m00 * m11 - m01 * m10)
        + (m00 * m22 - m02 * m20)
        + (m00 * m33 - m03 * m30)
        + (m11 * m22 - m12 * m21)
        + (m11 * m33 - m13 * m31)
        + (m22 * m33 - m23 * m32)
    )
    a3 = (
        -(m00 * (m11 * m22 - m12 * m21) - m01 * (m10 * m22 - m12 * m20) + m02 * (m10 * m21 - m11 * m20))
        - (m00 * (m11 * m33 - m13 * m31) - m01 * (m10 * m33 - m13 * m30) + m03 * (m10 * m31 - m11 * m30))
        - (m00 * (m22 * m33 - m23 * m32) - m02 * (m20 * m33 - m23 * m30) + m03 * (m20 * m32 - m22 * m30))
        - (m11 * (m22 * m33 - m23 * m32) - m12 * (m21 * m33 - m23 * m31) + m13 * (m21 * m32 - m22 * m31))
    )
    a4 = (
        (m00 * m11 - m01 * m10) * (m22 * m33 - m23 * m32)
        - (m00 * m12 - m02 * m10) * (m21 * m33 - m23 * m31)
        + (m00 * m13 - m03 * m10) * (m21 * m32 - m22 * m31)
        + (m01 * m12 - m02 * m11) * (m20 * m33 - m23 * m30)
        - (m01 * m13 - m03 * m11) * (m20 * m32 - m22 * m30)
        + (m02 * m13 - m03 * m12) * (m20 * m31 - m21 * m30)
    )
    return a1, a2, a3, a4


def hurwitz(a) -> tuple[np.ndarray, np.ndarray]:
    """(Delta_3 of (H2), the sum of the absolute values of its three terms) for coefficients (..., 4); for one set
    (4,), two numbers, in the Python numbers of the coefficients."""
    a = np.asarray(a)
    a1, a2, a3, a4 = a.tolist() if a.ndim == 1 else np.moveaxis(a, -1, 0)
    terms = (a1 * a2 * a3, a1 * a1 * a4, a3 * a3)
    return terms[0] - terms[1] - terms[2], abs(terms[0]) + abs(terms[1]) + terms[2]


def resolvent_root(a) -> np.ndarray:
    """The smallest real root u of the resolvent cubic (H5) for coefficients (..., 4), polished by Newton's method:
    the pairing of the roots into the two real quadratic factors of (H6) (one complex pair and two real roots:
    the only real root; two complex pairs: each pair a factor; four real roots: the two smallest a factor)."""
    a1, a2, a3, a4 = np.moveaxis(np.asarray(a, dtype=float), -1, 0)
    b, c, d = -2 * a2, a2 * a2 + a1 * a3 - 4 * a4, -hurwitz(a)[0]
    p, q = c - b * b / 3, 2 * b**3 / 27 - b * c / 3 + d  # u = v - b / 3: v^3 + p v + q = 0
    D = (q / 2) ** 2 + (p / 3) ** 3
    one = D > 0
    v = np.empty_like(D)
    with np.errstate(invalid="ignore", divide="ignore"):
        q1, root = q[one], np.sqrt(D[one])
        v[one] = np.cbrt(-q1 / 2 + root) + np.cbrt(-q1 / 2 - root)
        three = ~one
        q3, r = q[three], np.sqrt(np.maximum(-p[three] / 3, 0.0))
        theta = np.arccos(np.clip(-q3 / 2 / r**3, -1.0, 1.0))
        v[three] = 2 * r * np.cos((theta + 2 * np.pi) / 3)  # the smallest of the three
    u = v - b / 3
    for _ in range(2):
        value, slope = ((u + b) * u + c) * u + d, (3 * u + 2 * b) * u + c
        with np.errstate(invalid="ignore", divide="ignore"):
            u = u - np.where(slope != 0, value / slope, 0.0)
    return u


def _simple(a, u) -> np.ndarray:
    """Whether u is a simple root of (H5) by :data:`CERTAIN_RTOL`: R'(u) = (u - u_2)(u - u_3) clear of zero
    against the sum of the absolute values of its terms (the discriminant of (H5), the quartic's, is the product
    of the squared differences of the u_k as of the roots)."""
    a1, a2, a3, a4 = np.moveaxis(np.asarray(a, dtype=float), -1, 0)
    c = a2 * a2 + a1 * a3 - 4 * a4
    return np.abs((3 * u - 4 * a2) * u + c) > CERTAIN_RTOL * (3 * u * u + 4 * np.abs(a2 * u) + np.abs(c))


def one_pair_sign(a) -> np.ndarray:
    """The sign of Re lambda_DR by the sign of Delta_3 alone where that decides it: -sign Delta_3 where a1..a4 > 0
    (no non-negative real root), the discriminant of the resolvent cubic (H5) is clearly negative (exactly one
    complex pair, the Dutch roll) and Delta_3 clears zero by :data:`CERTAIN_RTOL` (the other two roots are
    negative, so by (H3) Delta_3 has the sign of -Re lambda); 0 elsewhere. ``a``: coefficients (..., 4).

    The resolvent's discriminant is -108 D with D = (q / 2)^2 + (p / 3)^3 of its depressed form (as in
    :func:`resolvent_root`); D must clear zero by :data:`CERTAIN_RTOL` against the same sum with every term of p
    and q taken by its absolute value."""
    a1, a2, a3, a4 = np.moveaxis(np.asarray(a, dtype=float), -1, 0)
    d3, d3_scale = hurwitz(a)
    c, c_scale = a2 * a2 + a1 * a3 - 4 * a4, a2 * a2 + np.abs(a1 * a3) + 4 * np.abs(a4)
    p, p_scale = c - 4 * a2 * a2 / 3, c_scale + 4 * a2 * a2 / 3  # b = -2 a2 of (H5)
    q = -16 * a2**3 / 27 + 2 * a2 * c / 3 - d3
    q_scale = 16 * np.abs(a2) ** 3 / 27 + 2 * np.abs(a2) * c_scale / 3 + d3_scale
    D = (q / 2) ** 2 + (p / 3) ** 3
    decides = (
        (a1 > 0)
        & (a2 > 0)
        & (a3 > 0)
        & (a4 > 0)
        & (D > CERTAIN_RTOL * ((q_scale / 2) ** 2 + (p_scale / 3) ** 3))
        & (np.abs(d3) > CERTAIN_RTOL * d3_scale)
    )
    return np.where(decides, np.where(d3 < 0, 1.0, -1.0), 0.0)


def dutch_roll_sign(a) -> np.ndarray:
    """The sign of Re lambda_DR where the polynomial decides it: +1 (Re >= 0), -1 (Re < 0), nan (no complex
    pair: no Dutch roll), 0 where the eigenvalues must decide. ``a``: coefficients (..., 4).

    The quartic (H1) is the product of two real quadratic factors (s^2 - S_k s + P_k), k = 1, 2, with

        S_1 + S_2 = -a1,  P_1 + P_2 + S_1 S_2 = a2,  S_1 P_2 + S_2 P_1 = -a3,  P_1 P_2 = a4,            (H6)

    so u = S_1 S_2 is a root of the resolvent cubic, whose roots are the products of the pairwise sums
    (lambda_i + lambda_j)(lambda_k + lambda_l) of the three pairings and whose constant term is Delta_3 (H3):

        u^3 - 2 a2 u^2 + (a2^2 + a1 a3 - 4 a4) u - Delta_3 = 0.                                        (H5)

    With u (:func:`resolvent_root`), S_k are the roots of t^2 + a1 t + u and P_1 = (-a3 - S_1 (a2 - u)) / (S_2 - S_1);
    a factor with S_k^2 < 4 P_k is a complex pair S_k / 2 +- i sqrt(P_k - S_k^2 / 4). The Dutch roll is the pair
    of largest imaginary part (:func:`wingrock.model.linear.dutch_roll`) and the sign is that of its S_k. The
    polynomial decides where every one of these choices clears rounding by :data:`CERTAIN_RTOL` (a simple
    resolvent root, distinct S_k, each factor clearly real or complex, distinct imaginary parts, S of the Dutch
    roll clear of zero) and the factors give back a1..a4 to that margin. Where the two real roots are negative
    this is the sign of -Delta_3 (H3); where a complex pair crosses the imaginary axis it is the condition (H4).
    Where :func:`one_pair_sign` decides, its sign is taken and the factorisation is not computed."""
    a = np.asarray(a, dtype=float)
    sign = one_pair_sign(a)
    rest = sign == 0
    if rest.any():
        sign[rest] = _factored_sign(a[rest])
    return sign


def _factored_sign(a) -> np.ndarray:
    """:func:`dutch_roll_sign` by the real factorisation (H6) alone, for coefficients (..., 4)."""
    a1, a2, a3, a4 = np.moveaxis(a, -1, 0)
    u = resolvent_root(a)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        root = np.sqrt(a1 * a1 - 4 * u)
        big = -(a1 + np.copysign(root, a1)) / 2  # t^2 + a1 t + u without cancellation
        S1, S2 = big, np.where(big != 0, u / big, 0.0)
        P1 = (-a3 - S1 * (a2 - u)) / (S2 - S1)
        P2 = a2 - u - P1
        rho = np.maximum(np.maximum(np.abs(S1), np.abs(S2)), np.sqrt(np.maximum(np.abs(P1), np.abs(P2))))
        d1, d2 = S1 * S1 - 4 * P1, S2 * S2 - 4 * P2  # < 0: a complex pair
        tol, tol2 = CERTAIN_RTOL * rho, CERTAIN_RTOL * rho * rho
        back = np.stack([-(S1 + S2), P1 + P2 + S1 * S2, -(S1 * P2 + S2 * P1), P1 * P2], axis=-1)
        scale = np.stack([rho, rho**2, rho**3, rho**4], axis=-1)
        first = d1 < d2  # the factor of larger imaginary part when both are complex
        S_dr = np.where(first, S1, S2)
        d_dr = np.minimum(d1, d2)
        clear = (
            _simple(a, u)
            & (np.abs(S2 - S1) > tol)
            & (np.abs(d1) > tol2)
            & (np.abs(d2) > tol2)
            & np.all(np.abs(back - a) <= CERTAIN_RTOL * scale, axis=-1)
        )
        oscillatory = d_dr < 0
        clear &= ~oscillatory | ((np.abs(d1 - d2) > tol2) & (np.abs(S_dr) > tol))
    return np.where(clear, np.where(oscillatory, np.where(S_dr >= 0, 1.0, -1.0), np.nan), 0.0)


def crossing_is_dutch_roll(a) -> np.ndarray:
    """Whether a root of Delta_3 with coefficients ``a`` (..., 4) is the Dutch roll on the imaginary axis (H4):
    the pair there is complex, omega^2 = a3 / a1 > 0, and the other factor s^2 + a1 s + a4 / omega^2 has real
    roots or an imaginary part below omega, a4 / omega^2 - a1^2 / 4 < omega^2. (The other two modes are stable
    where, besides, a1 > 0 and a4 > 0: there Delta_3 changes sign from + to - as Re lambda_DR from - to +.) For one
    set (4,), a bool."""
    a = np.asarray(a)
    if a.ndim == 1:  # one set: Python numbers
        a1, a2, a3, a4 = a.tolist()
        w2 = a3 / a1 if a1 != 0 else math.copysign(math.inf, a3) if a3 != 0 else math.nan
        return bool(w2 > 0 and a4 / w2 - a1 * a1 / 4 < w2)
    a1, a2, a3, a4 = np.moveaxis(a, -1, 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        w2 = a3 / a1
        return (w2 > 0) & (a4 / w2 - a1 * a1 / 4 < w2)


def illinois(f, lo, hi, f_lo, f_hi, xtol: float, iterations: int = 100, *, bisect: bool = False) -> np.ndarray:
    """Roots of ``f`` in the brackets [lo, hi] (f_lo, f_hi of opposite signs), vectorised: the Illinois variant
    of regula falsi, each bracket until its step is below ``xtol`` (``bisect``: bisection until the bracket is,
    for a sign change that need not be a root, such as the jump of the Dutch roll from one pair to another).
    ``f(x, rows)`` evaluates the brackets ``rows`` at ``x``."""
    a, b = np.array(lo, dtype=float), np.array(hi, dtype=float)
    fa, fb = np.array(f_lo, dtype=float), np.array(f_hi, dtype=float)
    x = (a + b) / 2
    active = np.flatnonzero(fa != fb)
    x[fa == 0], x[fb == 0] = a[fa == 0], b[fb == 0]
    active = active[(fa[active] != 0) & (fb[active] != 0)]
    for _ in range(iterations):
        if not len(active):
            break
        i = active
        if bisect:
            new = (a[i] + b[i]) / 2
        else:
            new = b[i] - fb[i] * (b[i] - a[i]) / (fb[i] - fa[i])
        fc = f(new, i)
        flip = np.sign(fc) != np.sign(fb[i])
        a[i] = np.where(flip, b[i], a[i])
        fa[i] = np.where(flip, fb[i], fa[i] if bisect else fa[i] / 2)
        b[i], fb[i] = new, fc
        converged = (np.abs((a[i] - b[i]) if bisect else (new - x[i])) < xtol) | (fc == 0)
        x[i] = new
        active = i[~converged]
    return x


def newton(f, lo, hi, f_lo, f_hi, xtol: float, iterations: int = 100, start=None) -> tuple[np.ndarray, np.ndarray]:
    """Roots of ``f`` in the brackets [lo, hi] (f_lo, f_hi of opposite signs), vectorised: Newton's method kept
    in the bracket, from ``start`` where given and inside the bracket, else from its regula-falsi point, each
    bracket until its step is below ``xtol``; a step that would leave the bracket (or a zero or non-finite slope)
    bisects it instead. ``f(x, rows)`` gives (the values, their slopes, whatever else the caller keeps of the last
    evaluation) at ``x`` for the brackets ``rows``. Returns (the roots, the rows' last extras stacked in row
    order). Up to :data:`_ONE_BY_ONE` brackets take the same steps one bracket at a time in Python numbers (``f``
    asked for one row at a time)."""
    if len(np.atleast_1d(lo)) <= _ONE_BY_ONE:
        starts = [None] * len(np.atleast_1d(lo)) if start is None else np.atleast_1d(start).tolist()
        found = [
            _newton_one(f, k, float(a), float(b), float(fa), float(fb), xtol, iterations, s)
            for k, (a, b, fa, fb, s) in enumerate(
                zip(*(np.atleast_1d(v).tolist() for v in (lo, hi, f_lo, f_hi)), starts)
            )
        ]
        return np.array([x for x, _ in found]), (np.array([e for _, e in found]) if found else None)
    a, b = np.array(lo, dtype=float), np.array(hi, dtype=float)
    fa = np.array(f_lo, dtype=float)
    x = b - np.asarray(f_hi) * (b - a) / (np.asarray(f_hi) - fa)
    if start is not None:
        x = np.where(np.isfinite(start), start, x)
    x = np.where(np.isfinite(x) & (x > np.minimum(a, b)) & (x < np.maximum(a, b)), x, (a + b) / 2)
    extra = None
    active = np.arange(len(x))
    for _ in range(iterations):
        if not len(active):
            break
        i = active
        fx, slope, more = f(x[i], i)
        if extra is None:
            extra = np.zeros((len(x),) + more.shape[1:], dtype=more.dtype)
        extra[i] = more
        same = np.sign(fx) == np.sign(fa[i])
        a[i], fa[i] = np.where(same, x[i], a[i]), np.where(same, fx, fa[i])
        b[i] = np.where(same, b[i], x[i])
        with np.errstate(divide="ignore", invalid="ignore"):
            new = x[i] - fx / slope
        converged = (np.abs(new - x[i]) < xtol) | (fx == 0)
        inside = np.isfinite(new) & (new > np.minimum(a[i], b[i])) & (new < np.maximum(a[i], b[i]))
        new = np.where(inside | converged, new, (a[i] + b[i]) / 2)
        x[i] = np.where(fx == 0, x[i], new)
        active = i[~converged]
    return x, extra


def _sign(x: float) -> float:
    """np.sign of one number."""
    return 0.0 if x == 0 else 1.0 if x > 0 else -1.0 if x < 0 else math.nan


def _newton_one(f, row: int, a: float, b: float, fa: float, fb: float, xtol: float, iterations: int, start=None):
    """:func:`newton` of the one bracket ``row``, the same steps in Python numbers: (the root, its last extra)."""
    step = fb - fa
    x = b - fb * (b - a) / step if step != 0 else math.nan
    if start is not None and math.isfinite(start):
        x = start
    x = x if math.isfinite(x) and min(a, b) < x < max(a, b) else (a + b) / 2
    extra = None
    rows = np.array([row])
    for _ in range(iterations):
        values, slopes, more = f(np.array([x]), rows)
        fx, slope, extra = float(values[0]), float(slopes[0]), more[0]
        if _sign(fx) == _sign(fa):
            a, fa = x, fx
        else:
            b = x
        new = x - fx / slope if slope != 0 else math.nan
        converged = abs(new - x) < xtol or fx == 0
        if not (converged or (math.isfinite(new) and min(a, b) < new < max(a, b))):
            new = (a + b) / 2
        x = x if fx == 0 else new
        if converged:
            break
    return x, extra
