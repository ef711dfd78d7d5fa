"""Hopf normal form of a polynomial vector field to any odd order (a general reduction engine).

For x' = f(x) = A x + N(x), f polynomial, with one complex pair lambda = sigma + i omega of A and
every other eigenvalue stable, the two-dimensional invariant manifold of that pair is parametrised
(Kuznetsov, *Elements of Applied Bifurcation Theory*, 3rd ed., Secs. 3.5 and 8.7; the
"parametrisation method") as

    x = W(z, zb) = q z + qb zb + sum_{2 <= j+k <= order} w_jk z^j zb^k,       (1)
    z' = g(z, zb) = lambda z + c1 z |z|^2 + c2 z |z|^4 + ...,                  (2)

with A q = lambda q, A^T p = conj(lambda) p, |q| = 1, <p, q> = conj(p).q = 1. Invariance,
DW g = f(W), is solved monomial by monomial (the homological equations):

    (j lambda + k conj(lambda) - A) w_jk + [j - k = 1] q g_jk = [N(W) - DW (g - lambda z)]_jk,   (3)

whose right side holds only w of lower degree. The resonant monomials z^2 zb and z^3 zb^2 are kept in
the normal form (2) with <p, w_jk> = 0 (the bordered system of Eq. 3), the others are removed; the
same holds for z^(m+1) zb^m at any order. The
linear operator is the whole A: the mode shape q and adjoint p are exact, every forced mode has its
own damping in its divisor, and quadratic terms of any equation (including the oscillator's own)
enter c1 through w_20, w_11. At sigma = 0, c1 is Kuznetsov's c1 (Eq. 3.20: l1 = Re c1 / omega) and
c2 his c2 at a Bautin point (Sec. 8.7: l2 = Re c2 / omega); for sigma != 0 Eq. 2 is the
near-resonant normal form, so the amplitude equation holds at every parameter value, not only at
the Hopf point.

With z = rho e^{i psi}, Eq. 2 is rho' = sigma rho + Re c1 rho^3 + Re c2 rho^5 and
psi' = omega + Im c1 rho^2 + Im c2 rho^4. In the paper's normalisation (Eq. 22, Eq. 48), with
A = 2 |q_index| rho the linear amplitude of the state ``index``:

    dA/dt = mu/2 A + p1 A^3 + p5 A^5,        dpsi/dt = omega + p4 A^2 + p6 A^4,                  (4)

mu = 2 sigma, p1 = Re c1/s^2, p5 = Re c2/s^4, p4 = Im c1/s^2, p6 = Im c2/s^4, s = 2 |q_index|
(p1 as in :func:`wingrock.paper.bifurcation.p1_from_l1`). Here p5 is the quintic coefficient, not the
A2^2 phase coefficient of the paper's Eq. 22. On the cycle A of Eq. 4, state i is
x_i(psi) = sum_h X_ih(A) e^{i h psi} (+ c.c. for h > 0), X_ih = sum_{j-k=h} w_jk,i rho^(j+k): the
mean offsets (X_i0: m0 A^2 and its A^4 correction), the 2-omega oscillation (X_i2) and the
harmonics of every state follow from W.

The engine refuses (:class:`ReductionError`) what it cannot do: non-polynomial or symbolic input,
an origin that is not an equilibrium, no oscillatory pair, another eigenvalue that is not stable,
and internal resonances |lambda_m -+ i k omega| < RESONANCE_TOLERANCE omega for k = 1..order
(frequency ratios near 1, 2, 3, ... for a lightly damped mode m).

Eq. 3 is solved degree by degree. At degree d only the degree-d part of N(W) is needed, and it holds
only the parts of W of degree < d; so every power prod_l W_l^e_l of the field's monomials is kept
as a truncated polynomial and only its degree-d part is added at step d, as the sum of
[W_l]_e [lower power]_(d-e) over e (a product of homogeneous parts is a convolution of their
coefficients, done by index arithmetic on the monomials).

:func:`hopf_normal_form_tangent` differentiates the whole reduction in forward mode with respect to
parameters of the coefficients (:class:`NormalFormTangent`): the eigenpair and its normalisation by
bordered systems, every solve M w = rhs of Eq. 3 as dw = M^-1 (drhs - dM w), the products by the
product rule. The derivatives are exact up to rounding, for sensitivity studies without finite
differences.
"""

from __future__ import annotations

from dataclasses import dataclass
from dataclasses import field as _field
from functools import cache, lru_cache

import numpy as np

__all__ = [
    "ORDER",
    "RESONANCE_TOLERANCE",
    "STABILITY_MARGIN",
    "PHASE_SAMPLES",
    "ReductionError",
    "PolynomialField",
    "NormalForm",
    "NormalFormTangent",
    "waves",
    "hopf_normal_form",
    "hopf_normal_form_tangent",
]

#: Highest degree of the reduction by default (fifth order: c2, p5, p6).
ORDER = 5
#: A mode m is in internal resonance if |lambda_m - i k omega| < RESONANCE_TOLERANCE omega for some
#: k = 1..order (its small divisor in Eq. 3); for an undamped mode: frequency ratio within 5% of k.
RESONANCE_TOLERANCE = 0.05
#: Every other eigenvalue must have Re(lambda_m) < -STABILITY_MARGIN omega.
STABILITY_MARGIN = 1e-9
#: Phase samples per period for the peak-to-peak amplitude of a reconstructed orbit.
PHASE_SAMPLES = 4096


class ReductionError(ValueError):
    """The system is outside what the normal-form reduction can do (the message says why)."""


@dataclass(frozen=True)
class PolynomialField:
    """x' = f(x) with f_i = sum_m coefficients[m, i] prod_l x_l^exponents[m, l] (numbers only)."""

    exponents: np.ndarray  # (monomials, n) non-negative integers
    coefficients: np.ndarray  # (monomials, n) real

    @property
    def dimension(self) -> int:
        return self.exponents.shape[1]

    @classmethod
    def from_sympy(cls, rhs, states) -> PolynomialField:
        """From sympy expressions polynomial in ``states`` with numeric coefficients."""
        states = list(states)
        import sympy as sp  # here: the numeric reductions (parameter studies) run without sympy

        rhs = [sp.sympify(e) for e in rhs]
        if len(rhs) != len(states):
            raise ReductionError(f"{len(rhs)} right-hand sides for {len(states)} states")
        terms = {}
        for i, e in enumerate(rhs):
            extra = e.free_symbols - set(states)
            if extra:
                raise ReductionError(
                    f"equation {i} has symbols {sorted(map(str, extra))} besides the "
                    "states: substitute numbers for them (the result is numeric)"
                )
            if not e.is_polynomial(*states):
                raise ReductionError(
                    f"equation {i} is not polynomial in the states ({e}): Taylor-expand "
                    "it first, e.g. wingrock.model.series.truncate(expr, states, 5)"
                )
            for mon, c in sp.Poly(e, *states).terms():
                terms.setdefault(mon, np.zeros(len(states)))[i] = float(c)
        if not terms:
            raise ReductionError("the vector field is zero")
        mons = sorted(terms)
        return cls(np.array(mons, dtype=int), np.array([terms[m] for m in mons]))

    @classmethod
    def from_accelerations(cls, accelerations, states) -> PolynomialField:
        """From n accelerations x_i'' of an n-degree-of-freedom system in the 2n states
        (x_1..x_n, x_1'..x_n') (the form :func:`wingrock.paper.mts.multiple_time_scales` takes)."""
        states = list(states)
        n = len(accelerations)
        if len(states) != 2 * n:
            raise ReductionError(f"{n} accelerations need 2*{n} states (positions, then velocities)")
        return cls.from_sympy([*states[n:], *accelerations], states)

    def jacobian(self) -> np.ndarray:
        """A = Df(0)."""
        A = np.zeros((self.dimension, self.dimension))
        rows, cols = _linear_terms(self.exponents)
        np.add.at(A.T, cols, np.asarray(self.coefficients, dtype=float)[rows])  # A[:, col] += c
        return A


def _linear_terms(exponents):
    """Rows of the linear monomials of ``exponents`` and the state of each."""
    exponents = np.asarray(exponents)
    rows = np.flatnonzero(exponents.sum(axis=1) == 1)
    return rows, exponents[rows].argmax(axis=1)


# --- truncated polynomials in (z, zb): complex arrays over the monomials of degree <= order --------


@dataclass(frozen=True, eq=False)
class _Basis:
    """Monomials z^j zb^k, j + k <= order, and the index structures of truncated products.

    The columns are in blocks of one degree d (from 0 up), j descending in a block, so (j, k) is
    column start[d] + k. The degree-d part of a product P Q of polynomials without constant term
    is ``np.add.reduceat(P[..., ia] * Q[..., ib], starts, axis=-1)`` for
    ``ia, ib, starts = products[d]``: ia and ib run over the pairs of columns whose degrees add up
    to d, sorted by the column k of the degree-d block they fall into, and starts[k] is the first
    pair of column k (a convolution of the blocks' coefficients as a segment sum: no BLAS call,
    whose threads would cost more CPU than the small products need). ``homological[d]`` is (j, k,
    the position of the resonant j - k = 1 or None, that of j = k or None) of the w_jk with j >= k
    that Eq. 3 solves for at degree d, j descending.
    """

    mons: tuple
    index: dict
    start: tuple
    products: dict
    homological: dict

    @property
    def size(self) -> int:
        return len(self.mons)


@cache
def _basis(order: int) -> _Basis:
    mons = tuple((j, d - j) for d in range(order + 1) for j in range(d, -1, -1))
    start = tuple(d * (d + 1) // 2 for d in range(order + 2))
    products = {}
    for d in range(2, order + 1):
        ia, ib, kc = [], [], []
        for e in range(1, d):
            for ka in range(e + 1):
                for kb in range(d - e + 1):
                    ia.append(start[e] + ka)
                    ib.append(start[d - e] + kb)
                    kc.append(ka + kb)
        by_column = np.argsort(kc, kind="stable")
        starts = np.searchsorted(np.asarray(kc)[by_column], np.arange(d + 1))
        products[d] = (np.array(ia)[by_column], np.array(ib)[by_column], starts)
    homological = {}
    for d in range(2, order + 1):
        js = np.arange(d, (d + 1) // 2 - 1, -1)
        ks = d - js
        res = np.flatnonzero(js - ks == 1)
        mid = np.flatnonzero(js == ks)
        homological[d] = (js, ks, int(res[0]) if len(res) else None, int(mid[0]) if len(mid) else None)
    return _Basis(mons, {m: i for i, m in enumerate(mons)}, start, products, homological)


@dataclass(frozen=True, eq=False)
class _Powers:
    """The powers prod_l W_l^e_l that N(W) needs, as rows of one array P (n + rows, K).

    Rows 0..n-1 are W itself; row n + r is W_factor[r] times row lower[r], the rows sorted by
    degree, ``active[d]`` of them of degree <= d. Term t of N is ``coefficients[terms[t]]`` times
    row ``term_rows[t]`` (the field's monomials of degree 2..order; higher ones vanish in the
    truncation). ``constant`` are the field's monomials of degree 0, ``linear`` (rows, states) its
    linear ones and the state of each (:func:`_linear_terms`).
    """

    rows: int
    factor: np.ndarray
    lower: np.ndarray
    active: tuple
    terms: np.ndarray
    term_rows: np.ndarray
    constant: np.ndarray
    linear: tuple


def _powers(exponents, order: int) -> _Powers:
    e = np.ascontiguousarray(exponents, dtype=np.int64)
    return _powers_cached(e.tobytes(), e.shape, order)


@lru_cache(maxsize=64)
def _powers_cached(key: bytes, shape: tuple, order: int) -> _Powers:
    exponents = np.frombuffer(key, dtype=np.int64).reshape(shape)
    n = shape[1]
    slot, factor, lower, degree = {}, [], [], []

    def row(mon):  # W_l times the power one lower in its first state l
        if sum(mon) == 1:
            return mon.index(1)
        if mon not in slot:
            l = next(i for i, e in enumerate(mon) if e)
            below = row(mon[:l] + (mon[l] - 1,) + mon[l + 1 :])
            slot[mon] = len(factor)
            factor.append(l)
            lower.append(below)
            degree.append(sum(mon))
        return n + slot[mon]

    terms = [t for t, mon in enumerate(exponents) if 2 <= mon.sum() <= order]
    term_rows = [row(tuple(int(e) for e in exponents[t])) for t in terms]
    perm = np.argsort(degree, kind="stable")
    new = np.empty(len(perm), dtype=int)
    new[perm] = np.arange(len(perm))
    renumber = np.vectorize(lambda r: r if r < n else n + new[r - n], otypes=[int])
    lower = np.asarray(lower, dtype=int)[perm]
    degree = np.asarray(degree, dtype=int)[perm]
    return _Powers(
        len(perm),
        np.asarray(factor, dtype=int)[perm],
        renumber(lower) if len(lower) else lower,
        tuple(int(np.sum(degree <= d)) for d in range(order + 1)),
        np.asarray(terms, dtype=int),
        renumber(np.asarray(term_rows, dtype=int)) if terms else np.zeros(0, dtype=int),
        np.flatnonzero(exponents.sum(axis=1) == 0),
        _linear_terms(exponents),
    )


def _critical_pair(A, omega_guess):
    """(lambda, its right eigenvector q, its left eigenvector p (p^H A = lambda p^H), the other eigenvalues) of the
    reduced pair of ``A``: the complex eigenvalue of largest real part, or the one nearest i ``omega_guess``. One
    call of LAPACK's dgeev for both eigenvectors (its complex ones as the real and imaginary columns of a pair),
    the eigenvalues chosen among in Python (a handful of them)."""
    from scipy.linalg import lapack  # here: importing the engine (e.g. for the Snakefile's plans) loads no scipy

    wr, wi, vl, vr, info = lapack.dgeev(A)
    if info:
        raise np.linalg.LinAlgError("Eigenvalues did not converge")  # as numpy.linalg.eig says
    lam_all = wr + 1j * wi
    values = lam_all.tolist()
    size = max(1.0, max(abs(v) for v in values))
    upper = [k for k, v in enumerate(values) if v.imag > 1e-9 * size]
    if not upper:
        raise ReductionError(
            f"no oscillatory eigenvalue pair (eigenvalues {np.round(lam_all, 6)}): a Hopf reduction needs one"
        )
    if omega_guess is None:
        i = max(upper, key=lambda k: values[k].real)
    else:
        i = min(upper, key=lambda k: abs(values[k] - 1j * omega_guess))
    # the eigenvector of wr + i wi (wi > 0) is column i + i column i + 1 (i + 1 holds the conjugate's)
    q, p = vr[:, i] + 1j * vr[:, i + 1], vl[:, i] + 1j * vl[:, i + 1]
    pair = min(range(len(values)), key=lambda k: abs(values[k] - values[i].conjugate()))
    return lam_all[i], q, p, lam_all[[k for k in range(len(values)) if k not in (i, pair)]]


def _solve(systems, right) -> np.ndarray:
    """The solutions (m, n) of the m systems (m, n, n) with right sides (m, n), one call of LAPACK's zgesv each
    (for a few small systems it costs less than a batched numpy solve)."""
    from scipy.linalg import lapack

    out = np.empty_like(right)
    for t in range(len(systems)):
        _, _, out[t], info = lapack.zgesv(systems[t], right[t])
        if info:
            raise np.linalg.LinAlgError("Singular matrix")  # as numpy.linalg.solve says
    return out


def _check_spectrum(lam, others, order):
    omega = lam.imag
    bad = others[others.real >= -STABILITY_MARGIN * omega]
    if len(bad):
        raise ReductionError(
            f"eigenvalue(s) {np.round(bad, 6)} besides the pair {lam:.6g} are not stable: "
            "the invariant manifold is not two-dimensional and attracting"
        )
    for k in range(1, order + 1):
        for lam_m in others.tolist():
            gap = abs(complex(lam_m.real, abs(lam_m.imag)) - 1j * k * omega)
            if gap < RESONANCE_TOLERANCE * omega:
                raise ReductionError(
                    f"internal resonance: eigenvalue {lam_m:.6g} is within {gap / omega:.3g} omega of "
                    f"{k} i omega (omega = {omega:.6g}; RESONANCE_TOLERANCE = {RESONANCE_TOLERANCE}), "
                    f"a {k}:1 ratio the single-mode reduction cannot handle"
                )


@cache
def _harmonic_columns(order: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(the columns z^j zb^k with j >= k of :func:`_basis`, their degrees j + k, their harmonics j - k)."""
    jk = np.array(_basis(order).mons)
    cols = np.flatnonzero(jk[:, 0] >= jk[:, 1])
    return cols, jk[cols].sum(axis=1), jk[cols, 0] - jk[cols, 1]


def _harmonic_weights(order: int, rho: float) -> np.ndarray:
    """H (columns, order + 1) with H[(j, k), j - k] = rho^(j + k) for j >= k: X = W H of :meth:`NormalForm.harmonics`."""
    cols, degree, harmonic = _harmonic_columns(order)
    H = np.zeros((_basis(order).size, order + 1))
    H[cols, harmonic] = rho**degree
    return H


@lru_cache(maxsize=16)
def waves(order: int, samples: int = PHASE_SAMPLES) -> np.ndarray:
    """(order, samples) e^{i h psi} for h = 1..order at ``samples`` phases uniform over a period (read-only)."""
    psi = 2 * np.pi * np.arange(samples) / samples
    out = np.exp(1j * np.outer(np.arange(1, order + 1), psi))
    out.flags.writeable = False
    return out


@dataclass(frozen=True)
class NormalForm:
    """Result of :func:`hopf_normal_form`: Eqs. 1-4 of the module docstring."""

    order: int
    eigenvalue: complex  # lambda = sigma + i omega of the reduced pair
    c: tuple[complex, ...]  # (c1, c2, ...): coefficients of z |z|^2, z |z|^4, ... in Eq. 2
    scale: float  # s = 2 |q_index|: A = s rho
    index: int  # the state whose amplitude A is
    W: np.ndarray  # (n, K) coefficients w_jk of Eq. 1 (column order of _basis(order).mons)

    @property
    def mu(self) -> float:
        return 2 * self.eigenvalue.real

    @property
    def omega(self) -> float:
        return self.eigenvalue.imag

    @property
    def c1(self) -> complex:
        return self.c[0]

    @property
    def c2(self) -> complex | None:
        return self.c[1] if len(self.c) > 1 else None

    @property
    def l1(self) -> float:
        """Re c1 / omega (Kuznetsov's first Lyapunov coefficient at sigma = 0)."""
        return self.c1.real / self.omega

    @property
    def l2(self) -> float | None:
        """Re c2 / omega (Kuznetsov's second Lyapunov coefficient at a Bautin point)."""
        return None if self.c2 is None else self.c2.real / self.omega

    @property
    def radial(self) -> np.ndarray:
        """(p1, p5, p7, ...): dA/dt = mu/2 A + sum_k radial[k-1] A^(2k+1) (Eq. 4 and beyond)."""
        return np.array([ck.real / self.scale ** (2 * k) for k, ck in enumerate(self.c, 1)])

    @property
    def angular(self) -> np.ndarray:
        """(p4, p6, ...): dpsi/dt = omega + sum_k angular[k-1] A^(2k)."""
        return np.array([ck.imag / self.scale ** (2 * k) for k, ck in enumerate(self.c, 1)])

    @property
    def p1(self) -> float:
        return float(self.radial[0])

    @property
    def p5(self) -> float:
        return float(self.radial[1]) if len(self.c) > 1 else 0.0

    @property
    def p4(self) -> float:
        return float(self.angular[0])

    @property
    def p6(self) -> float:
        return float(self.angular[1]) if len(self.c) > 1 else 0.0

    def steady_amplitude(self) -> float | None:
        """Stable cycle of the amplitude equation on the branch born at mu = 0, or None (mu <= 0,
        p1 >= 0, or past the fold of the truncated equation): the smallest root u = A^2 > 0 of
        mu/2 + p1 u + p5 u^2 + ... = 0, with a negative slope there (stability)."""
        if not (self.mu > 0 and self.p1 < 0):
            return None
        from numpy.polynomial import polynomial  # the functions of np.polynomial.Polynomial's default domain

        coef = np.array([self.mu / 2, *self.radial])
        roots = [u.real for u in polynomial.polyroots(coef).tolist() if abs(u.imag) <= 1e-12 * abs(u) and u.real > 0]
        u = min(roots, default=None)
        return None if u is None or polynomial.polyval(u, polynomial.polyder(coef)) >= 0 else float(np.sqrt(u))

    def frequency(self, A) -> float:
        """dpsi/dt of Eq. 4 (rad/s) at amplitude A."""
        return self.omega + sum(w * A ** (2 * k) for k, w in enumerate(self.angular, 1))

    def harmonics(self, A) -> np.ndarray:
        """(n, order + 1) complex X_ih of the cycle of amplitude A: x_i = X_i0 + 2 Re sum_h X_ih e^{ih psi}."""
        return self.W @ _harmonic_weights(self.order, A / self.scale)

    def orbit(self, A, samples: int = PHASE_SAMPLES, states=None) -> np.ndarray:
        """(n, samples) states over one period of the cycle of amplitude A, uniform in psi (``states``: the
        indices of the states to reconstruct, default all)."""
        X = self.harmonics(A)
        X = X if states is None else X[list(states)]
        return X[:, :1].real + 2 * (X[:, 1:] @ waves(self.order, samples)).real

    def half_peak_to_peak(self, A, states=None) -> np.ndarray:
        """Half peak-to-peak of every state (or of ``states``) on the cycle of amplitude A (as the continuation
        measures)."""
        x = self.orbit(A, states=states)
        return (x.max(axis=1) - x.min(axis=1)) / 2


@dataclass(frozen=True, eq=False)
class NormalFormTangent:
    """First derivatives of a :class:`NormalForm` with respect to m real parameters of the field
    (:func:`hopf_normal_form_tangent`); row t of every array belongs to parameter t.

    They are the derivatives of exactly what :func:`hopf_normal_form` returns, with its
    normalisation (|q| = 1, q_index real and positive, <p, q> = 1), which they keep: W and the
    phases of the harmonics depend on it, mu, omega, the coefficients of Eq. 4 and the half
    peak-to-peak do not. :attr:`base` is the normal form they belong to; the methods taking a
    normal form ``nf`` refuse any other.
    """

    deigenvalue: np.ndarray  # (m,) complex: d lambda
    dc: np.ndarray  # (m, len(c)) complex: d c1, d c2, ...
    dscale: np.ndarray  # (m,): d s
    dW: np.ndarray  # (m, n, K) complex: d w_jk
    base: NormalForm = _field(repr=False)  # the normal form these are the derivatives of

    @property
    def dmu(self) -> np.ndarray:
        return 2 * self.deigenvalue.real

    @property
    def domega(self) -> np.ndarray:
        return self.deigenvalue.imag

    def _powers_of_scale(self):
        k = np.arange(1, len(self.base.c) + 1)
        s = self.base.scale
        return np.array(self.base.c), 2 * k, s ** (2 * k), self.dscale[:, None] / s

    @property
    def dradial(self) -> np.ndarray:
        """(m, len(c)): derivatives of (p1, p5, p7, ...) of :attr:`NormalForm.radial`."""
        c, k2, s2k, ds_s = self._powers_of_scale()
        return (self.dc.real - k2 * c.real * ds_s) / s2k

    @property
    def dangular(self) -> np.ndarray:
        """(m, len(c)): derivatives of (p4, p6, ...) of :attr:`NormalForm.angular`."""
        c, k2, s2k, ds_s = self._powers_of_scale()
        return (self.dc.imag - k2 * c.imag * ds_s) / s2k

    @property
    def dp1(self) -> np.ndarray:
        return self.dradial[:, 0]

    def _check(self, nf: NormalForm) -> None:
        b = self.base
        if nf is not b and (nf.order, nf.c, nf.scale, nf.eigenvalue) != (b.order, b.c, b.scale, b.eigenvalue):
            raise ValueError("nf is not the normal form this tangent was computed at")

    def dsteady_amplitude(self, nf: NormalForm) -> np.ndarray | None:
        """(m,) derivative of ``nf.steady_amplitude()``, None where that is None.

        The root u = A^2 of F(u) = mu/2 + p1 u + p5 u^2 + ... moves by du = -dF(u) / F'(u)
        (implicit differentiation; F'(u) < 0 on a stable cycle), and dA = du / (2 A).
        """
        self._check(nf)
        A = nf.steady_amplitude()
        if A is None:
            return None
        u = A * A
        k = np.arange(1, len(nf.c) + 1)
        slope = np.sum(k * nf.radial * u ** (k - 1))
        dF = self.dmu / 2 + self.dradial @ u**k
        return -dF / slope / (2 * A)

    def dharmonics(self, nf: NormalForm, A, dA) -> np.ndarray:
        """(m, n, order + 1) complex derivative of ``nf.harmonics(A)`` when A moves by ``dA``
        ((m,) or a scalar; 0 for the harmonics at a fixed amplitude)."""
        self._check(nf)
        basis = _basis(nf.order)
        m = len(self.deigenvalue)
        dA = np.broadcast_to(np.asarray(dA, dtype=float), (m,))
        rho = A / nf.scale
        drho = dA / nf.scale - A * self.dscale / nf.scale**2
        cols, D, h = _harmonic_columns(nf.order)
        H = _harmonic_weights(nf.order, rho)
        dH = np.zeros((m, basis.size, nf.order + 1))
        dH[:, cols, h] = (D * rho ** np.maximum(D - 1, 0))[None, :] * drho[:, None]
        return self.dW @ H + nf.W @ dH

    def dhalf_peak_to_peak(self, nf: NormalForm, A, dA) -> np.ndarray:
        """(m, n) derivative of ``nf.half_peak_to_peak(A)`` when A moves by ``dA``.

        Each state's maximum and minimum over the fixed phase samples are differentiated at the
        samples where they are attained: exact for the discrete extremes (away from ties).
        """
        x = nf.orbit(A)
        samples = x.shape[1]
        dX = self.dharmonics(nf, A, dA)
        h = np.arange(1, nf.order + 1)

        def at(sample):
            psi = 2 * np.pi * sample / samples
            waves = np.exp(1j * psi[:, None] * h[None, :])  # (n, order)
            return dX[..., 0].real + 2 * np.einsum("mnh,nh->mn", dX[..., 1:], waves).real

        return (at(x.argmax(axis=1)) - at(x.argmin(axis=1))) / 2


def hopf_normal_form(
    field: PolynomialField, *, order: int = ORDER, index: int = 0, omega_guess: float | None = None
) -> NormalForm:
    """Normal form (Eqs. 1-4) of ``field`` at the origin, to the odd ``order`` (3: c1; 5: c1, c2; ...).

    The reduced pair is the complex eigenvalue with the largest real part, or the one nearest
    i ``omega_guess``; A is the amplitude of state ``index``. Raises :class:`ReductionError`
    (see the module docstring).
    """
    return _reduce(field, order, index, omega_guess)[0]


def hopf_normal_form_tangent(
    field: PolynomialField, dcoefficients, *, order: int = ORDER, index: int = 0, omega_guess: float | None = None
) -> tuple[NormalForm, NormalFormTangent]:
    """:func:`hopf_normal_form` and its exact first derivatives with respect to m parameters.

    Parameters
    ----------
    field, order, index, omega_guess
        As for :func:`hopf_normal_form`.
    dcoefficients : array (m, monomials, n)
        d field.coefficients / d theta_t for the m real parameters theta_t, on the monomial rows of
        ``field.exponents``. The constant terms' derivatives must vanish (the equilibrium stays at
        the origin; :class:`ReductionError` otherwise); a wrong shape or complex values raise
        ValueError.

    Returns
    -------
    (NormalForm, NormalFormTangent)
        The normal form (the same as :func:`hopf_normal_form`'s) and its derivatives, by forward
        differentiation of every step of the reduction (eigenpair, normalisation, Eq. 3 degree by
        degree), all m directions at once.
    """
    return _reduce(field, order, index, omega_guess, dcoefficients)


def _eigen_tangent(A, lam, q, ell, index, dA):
    """d lambda, d q, d ell (one row per direction) of A q = lambda q, ell A = lambda ell under
    dA (m, n, n), with the normalisation of :func:`_reduce`: |q| = 1 and q_index real (d|q|^2 = 0,
    Im(dq_index / q_index) = 0) and ell q = 1."""
    n, m = len(q), len(dA)
    L = A - lam * np.eye(n)
    zero = np.zeros((1, 1))
    # (A - lambda) dq0 - dlambda q = -dA q with ell dq0 = 0 (bordered; ell (A - lambda) = 0 gives dlambda)
    sol = np.linalg.solve(
        np.block([[L, -q[:, None]], [ell[None, :], zero]]), np.concatenate([-(dA @ q), np.zeros((m, 1))], axis=1).T
    ).T
    dq0, dlam = sol[:, :n], sol[:, n]
    alpha = -(dq0 @ np.conj(q)).real / np.vdot(q, q).real - 1j * (dq0[:, index] / q[index]).imag
    dq = dq0 + alpha[:, None] * q
    # (A - lambda)^T dell = -(dA - dlambda)^T ell with dell q = -ell dq
    rhs = -(np.einsum("mji,j->mi", dA, ell) - dlam[:, None] * ell)
    sol = np.linalg.solve(
        np.block([[L.T, ell[:, None]], [q[None, :], zero]]), np.concatenate([rhs, -(dq @ ell)[:, None]], axis=1).T
    ).T
    return dlam, dq, sol[:, :n]


def _reduce(field: PolynomialField, order: int, index: int, omega_guess, dcoefficients=None):
    """The reduction of :func:`hopf_normal_form` and, with ``dcoefficients``, its tangent."""
    if order < 3 or order % 2 == 0:
        raise ReductionError(f"order must be odd and at least 3, not {order}")
    basis = _basis(order)
    exponents = np.asarray(field.exponents)
    coefficients = np.asarray(field.coefficients, dtype=float)
    powers = _powers(exponents, order)
    if len(powers.constant) and np.any(coefficients[powers.constant]):
        raise ReductionError("the origin is not an equilibrium (constant terms in the vector field)")
    n = exponents.shape[1]
    A = np.zeros((n, n))
    np.add.at(A.T, powers.linear[1], coefficients[powers.linear[0]])  # A[:, state] += its column (Df(0))
    lam, q, p, others = _critical_pair(A, omega_guess)
    _check_spectrum(lam, others, order)
    if abs(q[index]) < 1e-12 * np.abs(q).max():
        raise ReductionError(f"state {index} does not take part in the mode {lam:.6g}")
    q = q / np.linalg.norm(q)
    q = q * abs(q[index]) / q[index]  # q_index real and positive
    p = p / np.conj(np.vdot(p, q))  # <p, q> = 1
    ell = np.conj(p)  # ell A = lambda ell, ell q = 1
    K = basis.size
    P = np.zeros((n + powers.rows, K), dtype=complex)
    W = P[:n]  # the first rows of P are W (a view)
    W[:, basis.index[1, 0]], W[:, basis.index[0, 1]] = q, np.conj(q)
    g = np.zeros(K, dtype=complex)  # nonlinear part of Eq. 2
    C = coefficients[powers.terms]  # (terms, n)
    prow, factor, lower = powers.term_rows, powers.factor, powers.lower
    eye = np.eye(n)
    tangent = dcoefficients is not None
    if tangent:
        if np.iscomplexobj(dcoefficients):
            raise ValueError("dcoefficients must be real: derivatives with respect to real parameters")
        dcoef = np.asarray(dcoefficients, dtype=float)
        if dcoef.ndim != 3 or dcoef.shape[1:] != coefficients.shape:
            raise ValueError(
                f"dcoefficients must have the shape (m, {coefficients.shape[0]}, "
                f"{coefficients.shape[1]}) (m parameters), not {dcoef.shape}"
            )
        if np.any(dcoef[:, powers.constant]):
            raise ReductionError(
                "the constant terms have non-zero derivatives: the equilibrium leaves "
                "the origin, which the tangent of the reduction does not follow"
            )
        m = dcoef.shape[0]
        dA = np.zeros((m, n, n))
        for r, col in zip(*powers.linear):
            dA[:, :, col] += dcoef[:, r, :]
        dlam, dq, dell = _eigen_tangent(A, lam, q, ell, index, dA)
        dP = np.zeros((m, n + powers.rows, K), dtype=complex)
        dW = dP[:, :n]
        dW[:, :, basis.index[1, 0]], dW[:, :, basis.index[0, 1]] = dq, np.conj(dq)
        dg = np.zeros((m, K), dtype=complex)
        dC = dcoef[:, powers.terms]  # (m, terms, n)
    for d in range(2, order + 1):
        lo = basis.start[d]
        block = slice(lo, lo + d + 1)
        # the degree-d part of every power: sum_e [W_l]_e [lower]_(d-e), all known at degree < d
        R = powers.active[d]
        if R:
            ia, ib, starts = basis.products[d]
            fi, li = factor[:R, None], lower[:R, None]
            X, Y = P[fi, ia], P[li, ib]
            P[n : n + R, block] = np.add.reduceat(X * Y, starts, axis=-1)
            if tangent:
                dP[:, n : n + R, block] = np.add.reduceat(dP[:, fi, ia] * Y + X * dP[:, li, ib], starts, axis=-1)
        powers_d = P[prow, block]
        rhs = C.T @ powers_d  # [N(W)]_d, (n, d + 1)
        if tangent:
            drhs = np.swapaxes(dC, 1, 2) @ powers_d + C.T @ dP[:, prow, block]
        # minus [DW (g - lambda z)]_d: W_z g + W_zb conj(g) over the resonant z^(r+1) zb^r of lower degree
        for r in range(1, (d - 2) // 2 + 1):
            e = d - 2 * r - 1  # degree of W_z, W_zb in the product
            a_r = basis.index[r + 1, r]
            jz, kzb = np.arange(e + 1, 0, -1), np.arange(1, e + 2)
            part = W[:, basis.start[e + 1] : basis.start[e + 2]]
            wz, wzb = part[:, :-1] * jz, part[:, 1:] * kzb
            rhs[:, r : r + e + 1] -= wz * g[a_r]
            rhs[:, r + 1 : r + e + 2] -= wzb * np.conj(g[a_r])
            if tangent:
                dpart = dW[:, :, basis.start[e + 1] : basis.start[e + 2]]
                dgr = dg[:, a_r, None, None]
                drhs[:, :, r : r + e + 1] -= dpart[..., :-1] * jz * g[a_r] + wz * dgr
                drhs[:, :, r + 1 : r + e + 2] -= dpart[..., 1:] * kzb * np.conj(g[a_r]) + wzb * np.conj(dgr)
        # Eq. 3 for every w_jk of degree d (j >= k) at once: the systems M w = rhs, M = (j lambda + k conj(lambda))
        # I - A, bordered by (q, ell) for the resonant j - k = 1 (g_jk its last unknown) and by a unit diagonal
        # element for the others (their last unknown is 0)
        js, ks, res, mid = basis.homological[d]
        systems = np.zeros((len(js), n + 1, n + 1), dtype=complex)
        systems[:, :n, :n] = (js * lam + ks * np.conj(lam))[:, None, None] * eye - A
        systems[:, n, n] = 1.0
        if res is not None:
            systems[res, :n, n], systems[res, n, :n], systems[res, n, n] = q, ell, 0.0
        right = np.zeros((len(js), n + 1), dtype=complex)
        right[:, :n] = rhs[:, ks].T
        solutions = _solve(systems, right)
        W[:, lo + ks] = solutions[:, :n].T
        if res is not None:
            g[lo + ks[res]] = solutions[res, n]
        if mid is not None:
            W[:, lo + ks[mid]] = W[:, lo + ks[mid]].real  # w_jj is real for a real field
        W[:, lo + js] = np.conj(W[:, lo + ks])  # w_kj = conj(w_jk)
        if tangent:
            for t, (j, k) in enumerate(zip(js.tolist(), ks.tolist())):
                a, sol = lo + k, solutions[t]
                # d(M w) = d rhs: M dw = d rhs - dM w, dM = (j dlambda + k conj(dlambda)) I - dA
                dMw = (j * dlam + k * np.conj(dlam))[:, None] * sol[:n] - dA @ sol[:n]
                if t == res:
                    top = drhs[:, :, k] - dMw - dq * sol[n]
                    dsol = np.linalg.solve(systems[t], np.concatenate([top, -(dell @ sol[:n])[:, None]], axis=1).T).T
                    dW[:, :, a], dg[:, a] = dsol[:, :n], dsol[:, n]
                else:
                    dW[:, :, a] = np.linalg.solve(systems[t, :n, :n], (drhs[:, :, k] - dMw).T).T
                if j == k:
                    dW[:, :, a] = dW[:, :, a].real
                dW[:, :, lo + j] = np.conj(dW[:, :, a])
    resonant = [basis.index[r + 1, r] for r in range(1, (order - 1) // 2 + 1)]
    c = tuple(complex(g[a]) for a in resonant)
    nf = NormalForm(order, complex(lam), c, float(2 * abs(q[index])), index, W.copy())
    if not tangent:
        return nf, None
    dscale = 2 * (np.conj(q[index]) * dq[:, index]).real / abs(q[index])
    return nf, NormalFormTangent(dlam, dg[:, resonant], dscale, dW.copy(), nf)
