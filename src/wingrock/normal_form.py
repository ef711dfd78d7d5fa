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
(p1 as in :func:`wingrock.bifurcation.p1_from_l1`). Here p5 is the quintic coefficient, not the
A2^2 phase coefficient of the paper's Eq. 22. On the cycle A of Eq. 4, state i is
x_i(psi) = sum_h X_ih(A) e^{i h psi} (+ c.c. for h > 0), X_ih = sum_{j-k=h} w_jk,i rho^(j+k): the
mean offsets (X_i0: m0 A^2 and its A^4 correction), the 2-omega oscillation (X_i2) and the
harmonics of every state follow from W.

The engine refuses (:class:`ReductionError`) what it cannot do: non-polynomial or symbolic input,
an origin that is not an equilibrium, no oscillatory pair, another eigenvalue that is not stable,
and internal resonances |lambda_m -+ i k omega| < RESONANCE_TOLERANCE omega for k = 1..order
(frequency ratios near 1, 2, 3, ... for a lightly damped mode m).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.linalg
import sympy as sp

__all__ = ["ORDER", "RESONANCE_TOLERANCE", "STABILITY_MARGIN", "PHASE_SAMPLES", "ReductionError",
           "PolynomialField", "NormalForm", "hopf_normal_form"]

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

    exponents: np.ndarray      # (monomials, n) non-negative integers
    coefficients: np.ndarray   # (monomials, n) real

    @property
    def dimension(self) -> int:
        return self.exponents.shape[1]

    @classmethod
    def from_sympy(cls, rhs, states) -> "PolynomialField":
        """From sympy expressions polynomial in ``states`` with numeric coefficients."""
        states = list(states)
        rhs = [sp.sympify(e) for e in rhs]
        if len(rhs) != len(states):
            raise ReductionError(f"{len(rhs)} right-hand sides for {len(states)} states")
        terms = {}
        for i, e in enumerate(rhs):
            extra = e.free_symbols - set(states)
            if extra:
                raise ReductionError(f"equation {i} has symbols {sorted(map(str, extra))} besides the "
                                     "states: substitute numbers for them (the result is numeric)")
            if not e.is_polynomial(*states):
                raise ReductionError(f"equation {i} is not polynomial in the states ({e}): Taylor-expand "
                                     "it first, e.g. wingrock.series.truncate(expr, states, 5)")
            for mon, c in sp.Poly(e, *states).terms():
                terms.setdefault(mon, np.zeros(len(states)))[i] = float(c)
        if not terms:
            raise ReductionError("the vector field is zero")
        mons = sorted(terms)
        return cls(np.array(mons, dtype=int), np.array([terms[m] for m in mons]))

    @classmethod
    def from_accelerations(cls, accelerations, states) -> "PolynomialField":
        """From n accelerations x_i'' of an n-degree-of-freedom system in the 2n states
        (x_1..x_n, x_1'..x_n') (the form :func:`wingrock.mts.multiple_time_scales` takes)."""
        states = list(states)
        n = len(accelerations)
        if len(states) != 2 * n:
            raise ReductionError(f"{n} accelerations need 2*{n} states (positions, then velocities)")
        return cls.from_sympy([*states[n:], *accelerations], states)

    def jacobian(self) -> np.ndarray:
        """A = Df(0)."""
        A = np.zeros((self.dimension, self.dimension))
        for mon, c in zip(self.exponents, self.coefficients):
            if mon.sum() == 1:
                A[:, int(np.argmax(mon))] += c
        return A


# --- truncated polynomials in (z, zb): complex arrays over the monomials of degree <= order --------

@lru_cache(maxsize=None)
def _basis(order: int):
    """Monomials (j, k) with j + k <= order, their index, and the product table of the truncation."""
    mons = [(j, d - j) for d in range(order + 1) for j in range(d, -1, -1)]
    index = {m: i for i, m in enumerate(mons)}
    K = len(mons)
    table = np.zeros((K * K, K))
    for a, (ja, ka) in enumerate(mons):
        for b, (jb, kb) in enumerate(mons):
            if ja + jb + ka + kb <= order:
                table[a * K + b, index[ja + jb, ka + kb]] = 1.0
    dz, dzb, conj = (np.zeros((K, K)) for _ in range(3))  # d/dz, d/dzb and (j, k) -> (k, j)
    for a, (j, k) in enumerate(mons):
        if j:
            dz[a, index[j - 1, k]] = j
        if k:
            dzb[a, index[j, k - 1]] = k
        conj[a, index[k, j]] = 1.0
    return mons, index, table, dz, dzb, conj


def _product(P, Q, table):
    """Truncated product of polynomials P (..., K) and Q (K,) or (..., K)."""
    K = P.shape[-1]
    outer = P[..., :, None] * Q[..., None, :]
    return outer.reshape(*P.shape[:-1], K * K) @ table


def _nonlinear(field: PolynomialField, W, table, index):
    """N(W) = f(W) - A W, truncated, for W of shape (n, K)."""
    one = np.zeros(W.shape[1], dtype=complex)
    one[index[0, 0]] = 1.0
    memo = {(0,) * field.dimension: one}

    def value(mon):
        if mon not in memo:
            l = next(i for i, e in enumerate(mon) if e)
            lower = mon[:l] + (mon[l] - 1,) + mon[l + 1:]
            memo[mon] = _product(value(lower), W[l], table)
        return memo[mon]

    out = np.zeros_like(W)
    for mon, c in zip(field.exponents, field.coefficients):
        if mon.sum() >= 2:
            out += np.outer(c, value(tuple(int(e) for e in mon)))
    return out


def _critical_pair(A, omega_guess):
    lam_all, vl, vr = scipy.linalg.eig(A, left=True, right=True)
    upper = np.where(lam_all.imag > 1e-9 * max(1.0, np.abs(lam_all).max()))[0]
    if len(upper) == 0:
        raise ReductionError(f"no oscillatory eigenvalue pair (eigenvalues {np.round(lam_all, 6)}): "
                             "a Hopf reduction needs one")
    if omega_guess is None:
        i = upper[np.argmax(lam_all[upper].real)]
    else:
        i = upper[np.argmin(np.abs(lam_all[upper] - 1j * omega_guess))]
    lam = lam_all[i]
    others = np.delete(lam_all, [i, int(np.argmin(np.abs(lam_all - np.conj(lam))))])
    return lam, vr[:, i], vl[:, i], others


def _check_spectrum(lam, others, order):
    omega = lam.imag
    bad = others[others.real >= -STABILITY_MARGIN * omega]
    if len(bad):
        raise ReductionError(f"eigenvalue(s) {np.round(bad, 6)} besides the pair {lam:.6g} are not stable: "
                             "the invariant manifold is not two-dimensional and attracting")
    for k in range(1, order + 1):
        for lam_m in others:
            gap = abs(complex(lam_m.real, abs(lam_m.imag)) - 1j * k * omega)
            if gap < RESONANCE_TOLERANCE * omega:
                raise ReductionError(
                    f"internal resonance: eigenvalue {lam_m:.6g} is within {gap / omega:.3g} omega of "
                    f"{k} i omega (omega = {omega:.6g}; RESONANCE_TOLERANCE = {RESONANCE_TOLERANCE}), "
                    f"a {k}:1 ratio the single-mode reduction cannot handle")


@dataclass(frozen=True)
class NormalForm:
    """Result of :func:`hopf_normal_form`: Eqs. 1-4 of the module docstring."""

    order: int
    eigenvalue: complex         # lambda = sigma + i omega of the reduced pair
    c: tuple[complex, ...]      # (c1, c2, ...): coefficients of z |z|^2, z |z|^4, ... in Eq. 2
    scale: float                # s = 2 |q_index|: A = s rho
    index: int                  # the state whose amplitude A is
    W: np.ndarray               # (n, K) coefficients w_jk of Eq. 1 (column order of _basis(order))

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
        poly = np.polynomial.Polynomial([self.mu / 2, *self.radial])
        roots = [u.real for u in poly.roots() if abs(u.imag) <= 1e-12 * abs(u) and u.real > 0]
        u = min(roots, default=None)
        return None if u is None or poly.deriv()(u) >= 0 else float(np.sqrt(u))

    def frequency(self, A) -> float:
        """dpsi/dt of Eq. 4 (rad/s) at amplitude A."""
        return self.omega + sum(w * A ** (2 * k) for k, w in enumerate(self.angular, 1))

    def harmonics(self, A) -> np.ndarray:
        """(n, order + 1) complex X_ih of the cycle of amplitude A: x_i = X_i0 + 2 Re sum_h X_ih e^{ih psi}."""
        mons = _basis(self.order)[0]
        rho = A / self.scale
        X = np.zeros((self.W.shape[0], self.order + 1), dtype=complex)
        for a, (j, k) in enumerate(mons):
            if j >= k:
                X[:, j - k] += self.W[:, a] * rho ** (j + k)
        return X

    def orbit(self, A, samples: int = PHASE_SAMPLES) -> np.ndarray:
        """(n, samples) states over one period of the cycle of amplitude A, uniform in psi."""
        X = self.harmonics(A)
        psi = 2 * np.pi * np.arange(samples) / samples
        waves = np.exp(1j * np.outer(np.arange(1, self.order + 1), psi))
        return X[:, :1].real + 2 * (X[:, 1:] @ waves).real

    def half_peak_to_peak(self, A) -> np.ndarray:
        """Half peak-to-peak of every state on the cycle of amplitude A (as the continuation measures)."""
        x = self.orbit(A)
        return (x.max(axis=1) - x.min(axis=1)) / 2


def hopf_normal_form(field: PolynomialField, *, order: int = ORDER, index: int = 0,
                     omega_guess: float | None = None) -> NormalForm:
    """Normal form (Eqs. 1-4) of ``field`` at the origin, to the odd ``order`` (3: c1; 5: c1, c2; ...).

    The reduced pair is the complex eigenvalue with the largest real part, or the one nearest
    i ``omega_guess``; A is the amplitude of state ``index``. Raises :class:`ReductionError`
    (see the module docstring).
    """
    if order < 3 or order % 2 == 0:
        raise ReductionError(f"order must be odd and at least 3, not {order}")
    mons, index_of, table, dz, dzb, conj = _basis(order)
    lows = [m for m, c in zip(field.exponents, field.coefficients) if m.sum() == 0 and np.any(c)]
    if lows:
        raise ReductionError("the origin is not an equilibrium (constant terms in the vector field)")
    A = field.jacobian()
    lam, q, p, others = _critical_pair(A, omega_guess)
    _check_spectrum(lam, others, order)
    if abs(q[index]) < 1e-12 * np.abs(q).max():
        raise ReductionError(f"state {index} does not take part in the mode {lam:.6g}")
    q = q / np.linalg.norm(q)
    q = q * abs(q[index]) / q[index]          # q_index real and positive
    p = p / np.conj(np.vdot(p, q))            # <p, q> = 1
    n, K = len(q), len(mons)
    W = np.zeros((n, K), dtype=complex)
    W[:, index_of[1, 0]], W[:, index_of[0, 1]] = q, np.conj(q)
    g = np.zeros(K, dtype=complex)            # nonlinear part of Eq. 2
    eye = np.eye(n)
    for d in range(2, order + 1):
        gb = conj @ np.conj(g)                # zb' = conj(g) as a polynomial in (z, zb)
        rhs = _nonlinear(field, W, table, index_of) - _product(W @ dz, g, table) - _product(W @ dzb, gb, table)
        for j in range(d, (d + 1) // 2 - 1, -1):
            k = d - j
            a = index_of[j, k]
            M = (j * lam + k * np.conj(lam)) * eye - A
            if j - k == 1:
                bordered = np.block([[M, q[:, None]], [np.conj(p)[None, :], np.zeros((1, 1))]])
                sol = np.linalg.solve(bordered, np.append(rhs[:, a], 0))
                W[:, a], g[a] = sol[:n], sol[n]
            else:
                W[:, a] = np.linalg.solve(M, rhs[:, a])
            if j == k:
                W[:, a] = W[:, a].real        # w_jj is real for a real field
            W[:, index_of[k, j]] = np.conj(W[:, a])
    c = tuple(complex(g[index_of[m + 1, m]]) for m in range(1, (order - 1) // 2 + 1))
    return NormalForm(order, complex(lam), c, float(2 * abs(q[index])), index, W)
