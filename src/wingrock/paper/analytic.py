"""Analytical approximation of the solution (paper Sec. III.C, Eqs. 15-19, 32-36, 49-60).

From the MTS parameters at one alpha0 and an initial state, the leading-order solution is

    beta  = A1 sin Psi1,                      Psi1 = omega1 t + B1(t)            (Eq. 15)
    phi   = -(kappa1/omega1^2) A1 sin Psi1 + C(t)                                (Eqs. 16-17)
    theta = A2 sin Psi2 + m0 A1^2 + m1 A1^2 cos 2Psi1 + m2 A1^2 sin 2Psi1         (Eqs. 18-19)

with A2 from Eq. 53 (A2(0) exp(nu t/2)), A1 from the exact solution Eq. 56 of Eq. 54, the phases from
Eq. 22 and 25, and the third mode C(t) from the elliptic-function solution Eq. 32 whose amplitude
A3 follows Eq. 52 (or the small-modulus form Eq. 36). Time is in seconds: the coefficients are
unscaled, so the bookkeeping epsilon is 1 and tau1 = tau2 = t.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = [
    "Steady",
    "cycle_amplitude",
    "steady_state",
    "Response",
    "amplitude_A1",
    "amplitude_A3",
    "third_mode",
    "response",
]


@dataclass
class Steady:
    """Steady wing-rock state predicted by Eqs. 49-50 (None values where no stable cycle exists)."""

    limit_cycle: bool
    beta_amp: float | None
    phi_amp: float | None
    theta_mean: float | None
    lateral_freq: float | None


def cycle_amplitude(mu, p1):
    """Eq. 49: the cycle's amplitude sqrt(-mu/(2 p1)) where it is real (mu and p1 of opposite signs: the stable
    cycle above a supercritical onset, the unstable one below a subcritical onset; 0 at mu = 0), nan elsewhere
    and where p1 = 0. Floats or arrays, broadcast."""
    mu, p1 = np.asarray(mu, dtype=float), np.asarray(p1, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(p1 != 0, -mu / (2 * p1), np.nan)
    out = np.where(ratio >= 0, np.sqrt(np.where(ratio >= 0, ratio, 0.0)), np.nan)
    return float(out) if out.ndim == 0 else out


def steady_state(par: dict) -> Steady:
    """Eq. 49: A1 = sqrt(-mu/(2 p1)), A2 = 0; amplitudes, pitch offset and lateral frequency.

    A stable limit cycle exists only for mu > 0 and p1 < 0 (Sec. III.B). The lateral frequency is
    omega1 plus the steady phase rate dB1/dt = p3 + p4 A1^2 (Eqs. 22, 50).
    """
    if not (par["mu"] > 0 and par["p1"] < 0):
        return Steady(False, None, None, None, None)
    A1 = cycle_amplitude(par["mu"], par["p1"])
    return Steady(
        True,
        A1,
        abs(par["kappa1"]) / par["omega1"] ** 2 * A1,
        par["m0"] * A1**2,
        par["omega1"] + par["p3"] + par["p4"] * A1**2,
    )


def _forced_theta(par, A1, Psi1):
    """Eq. 19: the pitch response forced at twice the lateral phase."""
    return A1**2 * (par["m0"] + par["m1"] * np.cos(2 * Psi1) + par["m2"] * np.sin(2 * Psi1))


@dataclass
class Response:
    """Analytical time histories on a uniform grid."""

    t: np.ndarray
    beta: np.ndarray
    phi: np.ndarray
    theta: np.ndarray
    A1: np.ndarray
    A2: np.ndarray
    A3: np.ndarray
    C: np.ndarray
    C_small_modulus: np.ndarray
    phi_amp: np.ndarray  # (|kappa1|/omega1^2) A1, the Dutch-roll part of the roll amplitude
    theta_offset: np.ndarray  # m0 A1^2, the new pitch equilibrium (Eq. 19)


def amplitude_A1(t, A1_0, par, A2_0):
    """Eq. 56 with Eq. 55: A1 = exp(I) / sqrt(K2 - 2 p1 int exp(2 I)), I = int a, a = mu/2 + p2 A2^2.

    Evaluated as A1 = 1/sqrt(exp(-2I)/A1_0^2 - 2 p1 G) with G = exp(-2I) int_0^t exp(2I) advanced
    step by step (G' = 1 - 2 a G), which never overflows. Returns nan after a finite-time blow-up
    (p1 > 0, mu > 0).
    """
    nu = par["nu"]
    I = par["mu"] / 2 * t + par["p2"] * A2_0**2 * (np.expm1(nu * t) / nu if nu != 0 else t)
    dI = np.diff(I)
    decay = np.exp(-2 * dI)
    G = np.zeros_like(t)
    dt = np.diff(t)
    for n in range(len(dt)):
        G[n + 1] = G[n] * decay[n] + 0.5 * dt[n] * (decay[n] + 1.0)
    with np.errstate(invalid="ignore", over="ignore"):
        denom = np.exp(-2 * I) / A1_0**2 - 2 * par["p1"] * G
        return np.where(denom > 0, 1 / np.sqrt(np.where(denom > 0, denom, 1.0)), np.nan)


def amplitude_A3(t, A3_0, par):
    """Eq. 52, the solution of Eq. 51 dA3/dt = vartheta/2 A3 + c2/8 A3^3 (nan after a blow-up)."""
    th, c2 = par["vartheta"], par["c2"]
    # u = 1/A3^2 obeys u' = -vartheta u - c2/4: u = (u0 + k) exp(-vartheta t) - k, k = c2/(4 vartheta);
    # written with exp(-|vartheta| t) only, so that long records do not overflow
    u0 = 1 / A3_0**2
    if th == 0:
        num, den = 1.0, u0 - c2 / 4 * t
    else:
        k, decay = c2 / (4 * th), np.exp(-abs(th) * t)
        num, den = (decay, u0 + k - k * decay) if th < 0 else (1.0, (u0 + k) * decay - k)
    with np.errstate(invalid="ignore"):
        return np.where(den > 0, np.sqrt(num / np.where(den > 0, den, 1.0)), np.nan)


def _cn(u, m):
    """Jacobi cn(u | m) for any m <= 1; a negative parameter (softening, u1 < 0) by the
    reciprocal-modulus transformation cn(u | m) = cd(u sqrt(1-m) | -m/(1-m))."""
    # scipy.special here and in third_mode: the steps that only need steady_state (analyse_mts, generate_code
    # through wingrock.paper.predict) skip its import
    from scipy.special import ellipj

    m = np.asarray(m, dtype=float)
    if np.all(m >= 0):
        return ellipj(u, m)[1]
    mu = np.where(m < 0, -m / (1 - m), m)
    v = np.where(m < 0, u * np.sqrt(1 - m), u)
    _, cn, dn, _ = ellipj(v, mu)
    return np.where(m < 0, cn / dn, cn)


def third_mode(t, C0, Cdot0, par):
    """C(t): Eq. 32 (cn, modulus Eq. 31) with amplitude A3(t) of Eq. 52, and Eq. 36 (small modulus).

    A3(0) comes from the energy of C'' + omega2^2 C + u1 C^3 = 0 at (C0, C0'); the phase from C0 and the
    sign of C0'. The cn argument accumulates the amplitude-dependent frequency
    omega2 sqrt(1 + u1 A3^2/omega2^2) as A3 evolves.
    """
    from scipy.integrate import cumulative_trapezoid
    from scipy.special import ellipk, ellipkinc

    w2, u1 = par["omega2"], par["u1"]
    energy = 0.5 * Cdot0**2 + 0.5 * w2**2 * C0**2 + 0.25 * u1 * C0**4
    if u1 < 0 and not (energy < w2**4 / (-4 * u1) and abs(C0) < w2 / math.sqrt(-u1)):
        raise ValueError(
            f"the slow roll mode has no bounded oscillation: C0 = {C0:.3g}, energy {energy:.3g} "
            f"against the barrier omega2^4/(-4 u1) = {w2**4 / (-4 * u1):.3g} of Eq. 27"
        )
    A3_0 = math.sqrt(2 * energy / w2**2) if u1 == 0 else math.sqrt((-(w2**2) + math.sqrt(w2**4 + 4 * u1 * energy)) / u1)
    if A3_0 == 0:
        zero = np.zeros_like(t)
        return zero, zero, zero
    A3 = amplitude_A3(t, A3_0, par)
    rate = w2 * np.sqrt(1 + u1 / w2**2 * A3**2)
    m = u1 * A3**2 / (2 * (w2**2 + u1 * A3**2))  # k^2 of Eq. 31
    m0 = float(m[0])
    # initial phase: C0 = A3_0 cn(u0 | m0), with u0 in (0, 2K) when C0' < 0 (cn decreasing) else negative
    u_start = ellipkinc(math.acos(max(-1.0, min(1.0, C0 / A3_0))), m0)
    u_start = u_start if Cdot0 <= 0 else 4 * ellipk(m0) - u_start
    phase = u_start + cumulative_trapezoid(rate, t, initial=0)
    C = A3 * _cn(phase, m)
    # Eq. 36: sin form with the small-modulus frequency omega2 (1 + 3/8 u1 A3^2 / omega2^2)
    w_small = w2 * (1 + 3 / 8 * u1 / w2**2 * A3**2)
    B3 = math.atan2(C0, Cdot0 / w2)
    theta3 = B3 + cumulative_trapezoid(w_small, t, initial=0)
    return C, A3 * np.sin(theta3), A3


def response(par: dict, x0, t) -> Response:
    """Analytical time histories from the state x0 = (beta, phi, theta, beta', phi', theta') at t = 0."""
    from scipy.integrate import cumulative_trapezoid

    t = np.asarray(t, dtype=float)
    b0, f0, th0, bd0, fd0, thd0 = x0
    w1, Om, k1 = par["omega1"], par["Omega"], par["kappa1"]
    # leading-order decomposition of the initial state (Eqs. 15-19)
    A1_0 = math.hypot(b0, bd0 / w1)
    B1_0 = math.atan2(b0, bd0 / w1)
    C0, Cdot0 = f0 + k1 / w1**2 * b0, fd0 + k1 / w1**2 * bd0
    forced0 = _forced_theta(par, A1_0, np.array(B1_0))
    forced_rate0 = A1_0**2 * 2 * w1 * (-par["m1"] * math.sin(2 * B1_0) + par["m2"] * math.cos(2 * B1_0))
    s2, c2_ = th0 - float(forced0), (thd0 - forced_rate0) / Om
    A2_0, B2_0 = math.hypot(s2, c2_), math.atan2(s2, c2_)
    A2 = A2_0 * np.exp(par["nu"] / 2 * t)  # Eq. 53
    A1 = amplitude_A1(t, A1_0, par, A2_0)  # Eq. 56
    integral = lambda y: cumulative_trapezoid(y, t, initial=0)  # noqa: E731
    Psi1 = w1 * t + B1_0 + par["p3"] * t + par["p4"] * integral(A1**2) + par["p5"] * integral(A2**2)
    Psi2 = Om * t + B2_0 + par["q3"] * integral(A1**2) + par["q4"] * t + par["q5"] * integral(A2**2)
    C, C_small, A3 = third_mode(t, C0, Cdot0, par)
    beta = A1 * np.sin(Psi1)
    phi = -k1 / w1**2 * beta + C
    theta = A2 * np.sin(Psi2) + _forced_theta(par, A1, Psi1)
    return Response(t, beta, phi, theta, A1, A2, A3, C, C_small, abs(k1) / w1**2 * A1, par["m0"] * A1**2)
