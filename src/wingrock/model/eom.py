"""Equations of motion (paper Sec. II, Eqs. 1-8), derived from first principles with sympy.

Two models are built from the same aircraft data:

* :func:`derive_cubic` -- the paper's Eq. 8: Lagrange's equations (Eq. 3) for the rotational
  kinetic energy with Ixz, generalised forces from the aerodynamic moments by virtual work, the
  trajectory assumptions of Eq. 7 replacing the yaw angle psi by the sideslip beta, and truncation
  at third order in x = (beta, phi, theta, beta', phi', theta').
* :func:`full_model` -- Euler's rigid-body equations with Ixz, exact 3-2-1 kinematics and the same
  aerodynamics and Eq. 7, in the states y = (beta, phi, theta, p, q, r).

With ``kinematics="exact"`` (the default) the Lagrangian uses the exact 3-2-1 relation between body
rates and Euler-angle rates, of which the paper's Eq. 2 is the second-order form; the cubic model is
then the exact third-order truncation of the full model (tests check the O(|x|^4) error). With
``kinematics="eq2"`` the Lagrangian uses Eq. 2 literally, as the paper did; the linear part is the
same and only cubic coefficients change.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import sympy as sp

from wingrock.inputs.aircraft import MODEL_SCALARS, Aircraft
from wingrock.model import expressions, series, states
from wingrock.model.regime import ROOTS, frequency

__all__ = [
    "a0",
    "X",
    "Y",
    "beta",
    "phi",
    "theta",
    "betad",
    "phid",
    "thetad",
    "p",
    "q",
    "r",
    "LATERAL_X",
    "LATERAL_Y",
    "EQUATIONS",
    "TERM_NAMES",
    "LINEAR_NAMES",
    "body_rates",
    "Constants",
    "moments",
    "sideslip_rate",
    "yaw_rate",
    "full_model",
    "CubicModel",
    "derive_cubic",
    "cubic_from_full",
    "as_floats",
    "parity",
    "to_dict",
    "from_dict",
    "coefficient_names",
    "named_functions",
    "markdown",
]

a0 = sp.Symbol("alpha0", real=True)
#: States of the cubic model (Eq. 8) and of the full model (named in :mod:`wingrock.model.states`).
X = tuple(sp.Symbol(n, real=True) for n in states.X_NAMES)
Y = tuple(sp.Symbol(n, real=True) for n in states.Y_NAMES)
beta, phi, theta, betad, phid, thetad = X
p, q, r = Y[3:]
betadd, phidd, thetadd = sp.symbols("betaddot phiddot thetaddot", real=True)
#: The lateral states of each model (indices :data:`wingrock.model.states.LATERAL_X_INDEX`, ``LATERAL_Y_INDEX``).
LATERAL_X = tuple(X[i] for i in states.LATERAL_X_INDEX)
LATERAL_Y = tuple(Y[i] for i in states.LATERAL_Y_INDEX)
EQUATIONS = ("beta", "phi", "theta")

# Paper term names (Eqs. 8 and 11). The lateral lists (e_i in the beta equation, c_i in the phi
# equation) and d1-d17 are read from the legible parts of Eq. 11 and checked against Eq. 20 and 26;
# the order of d18-d37 in the paper is not legible and is ours.
_LAT = [
    phi**3,
    phi**2 * phid,
    phi * phid**2,
    phid**3,
    beta**3,
    beta**2 * betad,
    beta * betad**2,
    betad**3,
    phi**2 * beta,
    phi**2 * betad,
    phid**2 * beta,
    phid**2 * betad,
    phi * beta**2,
    phi * betad**2,
    phid * beta**2,
    phid * betad**2,
    phi * theta,
    phi * thetad,
    phid * theta,
    phid * thetad,
    theta * beta,
    theta * betad,
    thetad * beta,
    thetad * betad,
    phi * theta**2,
    phid * theta**2,
    phi * thetad**2,
    phid * thetad**2,
    theta**2 * beta,
    theta**2 * betad,
    thetad**2 * beta,
    thetad**2 * betad,
    phi * phid * beta,
    phi * phid * betad,
    phi * beta * betad,
    phid * beta * betad,
    phi * theta * thetad,
    phid * theta * thetad,
    theta * thetad * beta,
    theta * thetad * betad,
]
_LON = [
    theta**2,
    theta * thetad,
    thetad**2,
    phi**2,
    phi * phid,
    phid**2,
    beta**2,
    beta * betad,
    betad**2,
    beta * phi,
    beta * phid,
    betad * phi,
    betad * phid,
    theta**3,
    theta**2 * thetad,
    theta * thetad**2,
    thetad**3,
]
_LON += [
    m * t
    for m in (
        phi**2,
        phid**2,
        beta**2,
        betad**2,
        phi * phid,
        beta * betad,
        beta * phi,
        beta * phid,
        betad * phi,
        betad * phid,
    )
    for t in (theta, thetad)
]
#: (equation, monomial) -> paper name of the nonlinear coefficients.
TERM_NAMES = {
    **{("beta", m): f"e{i}" for i, m in enumerate(_LAT, 1)},
    **{("phi", m): f"c{i}" for i, m in enumerate(_LAT, 1)},
    **{("theta", m): f"d{i}" for i, m in enumerate(_LON, 1)},
}
#: Linear coefficients of Eq. 8/10: name -> (equation, monomial, sign).
LINEAR_NAMES = {
    "omega1^2": ("beta", beta, -1),
    "eta1": ("beta", betad, 1),
    "kappa2": ("beta", phi, 1),
    "eta2": ("beta", phid, 1),
    "kappa1": ("phi", beta, 1),
    "kappa3": ("phi", phi, 1),
    "xi1": ("phi", betad, 1),
    "xi2": ("phi", phid, 1),
    "Omega^2": ("theta", theta, -1),
    "nu": ("theta", thetad, 1),
}


def body_rates(kinematics: str = "exact"):
    """Body rates (p, q, r) in terms of Euler angles and rates (Eq. 1; Eq. 2 for ``"eq2"``)."""
    psid = sp.Symbol("psidot", real=True)
    if kinematics == "exact":
        rates = (
            phid - psid * sp.sin(theta),
            thetad * sp.cos(phi) + psid * sp.cos(theta) * sp.sin(phi),
            -thetad * sp.sin(phi) + psid * sp.cos(theta) * sp.cos(phi),
        )
    elif kinematics == "eq2":
        rates = (phid - theta * psid, thetad + phi * psid, psid - phi * thetad)
    else:
        raise ValueError(f"unknown kinematics {kinematics!r} (use 'exact' or 'eq2')")
    return psid, rates


@dataclass(frozen=True)
class Constants:
    """Exact numbers from the data file: inertias, qbar S b, qbar S c, b/2V, c/2V, g/V."""

    Ixx: sp.Rational
    Iyy: sp.Rational
    Izz: sp.Rational
    Ixz: sp.Rational
    qSb: sp.Rational
    qSc: sp.Rational
    b2V: sp.Rational
    c2V: sp.Rational
    gV: sp.Rational

    @classmethod
    def of(cls, ac: Aircraft, symbols: dict | None = None) -> Constants:
        """From the data file's scalars, exact; ``symbols`` ({name of :data:`MODEL_SCALARS`: Symbol})
        replace some of them by symbols (the constants are then expressions in those symbols)."""
        v = {name: _exact(ac.scalar(name)) for name in MODEL_SCALARS}
        v.update({name: s for name, s in (symbols or {}).items() if name in v})
        qbar_S = _exact(0.5) * v["rho"] * v["V"] ** 2 * v["S"]
        return cls(
            v["Ixx"],
            v["Iyy"],
            v["Izz"],
            v["Ixz"],
            qbar_S * v["b"],
            qbar_S * v["c"],
            v["b"] / (2 * v["V"]),
            v["c"] / (2 * v["V"]),
            v["g"] / v["V"],
        )


def _exact(value) -> sp.Rational:
    """The exact decimal of the printed value."""
    return sp.Rational(repr(float(value)))


def _check_symbols(ac: Aircraft, symbols: dict | None) -> dict:
    """``symbols`` of :func:`full_model`, checked: names of :meth:`Aircraft.numbers`, sympy Symbols."""
    symbols = dict(symbols or {})
    known = ac.numbers()
    unknown = sorted(n for n in symbols if n not in known)
    if unknown:
        raise KeyError(f"not numbers of the data file: {', '.join(map(repr, unknown))} (known: {', '.join(known)})")
    bad = [n for n, s in symbols.items() if not isinstance(s, sp.Symbol)]
    if bad:
        raise TypeError(f"symbols must be sympy Symbols (got {symbols[bad[0]]!r} for {bad[0]!r})")
    return symbols


def moments(ac: Aircraft, k: Constants, pr, qr, rr, alpha, alphad, beta_, betad_, symbols: dict | None = None):
    """Aerodynamic moments (L, M, N) = qbar S (b C_l, c C_m, b C_n) for dimensional rates.

    ``symbols`` ({term name of :meth:`Aircraft.term_names`: Symbol}) replace those terms' coefficients."""
    subs = {
        "a0": a0,
        "alpha": alpha,
        "alphadot": alphad * k.c2V,
        "beta": beta_,
        "betadot": betad_ * k.b2V,
        "p": pr * k.b2V,
        "q": qr * k.c2V,
        "r": rr * k.b2V,
    }
    syms = {name: sp.Symbol(f"_{name}") for name in subs}
    names = ac.term_names() if symbols else {}
    out = []
    for name, factor in (("C_l", k.qSb), ("C_m", k.qSc), ("C_n", k.qSb)):
        if any(n in symbols for n in names.get(name, ())):
            expr = sp.Add(
                *[
                    symbols.get(n, _exact(t.coefficient)) * sp.Mul(*[syms[s] ** e for s, e in t.powers.items()])
                    for n, t in zip(names[name], ac.moments[name])
                ]
            )
        else:
            expr = ac.moment_expr(name, syms)
        out.append(factor * expr.xreplace({syms[n]: v for n, v in subs.items()}))
    return out


def sideslip_rate(k: Constants, pr, rr, phi_):
    """Eq. 7: beta' = p sin(alpha0) - r cos(alpha0) + (g/V) phi cos(alpha0)."""
    return pr * sp.sin(a0) - rr * sp.cos(a0) + k.gV * phi_ * sp.cos(a0)


def yaw_rate(k: Constants, psid, pr, rr) -> sp.Expr:
    """Eq. 7 solved for psi' = Psi(beta', phi, theta, phi', theta'), with the body rates p, r of
    :func:`body_rates` (linear in psi'): p sin(alpha0) - r cos(alpha0) + (g/V) phi cos(alpha0) - beta' = a psi' + c
    = 0 gives psi' = c / -a, the expression ``sympy.solve`` returns (tests compare), without the cost of solving."""
    residual = sideslip_rate(k, pr, rr, phi) - betad
    return residual.subs(psid, 0) / -sp.diff(residual, psid)


def full_model(ac: Aircraft, symbols: dict | None = None) -> sp.Matrix:
    """dy/dt for y = (beta, phi, theta, p, q, r): Euler's equations with Ixz, exact 3-2-1 kinematics.

    Aerodynamics with alpha = theta and alpha' = q (Eq. 7); beta' from Eq. 7.

    ``symbols`` ({name: sympy Symbol}, names of :meth:`Aircraft.numbers`: ``"Ixx"``, ``"V"``, ...,
    ``"C_l:p[L4]"``, ``"C_n:alpha*r"``) keep those numbers of the data file as symbols, e.g. as
    parameters of a continuation; without it every number is an exact rational.
    """
    symbols = _check_symbols(ac, symbols)
    k = Constants.of(ac, symbols)
    L, M, N = moments(ac, k, p, q, r, theta, q, beta, sideslip_rate(k, p, r, phi), symbols)
    inertia = sp.Matrix([[k.Ixx, 0, -k.Ixz], [0, k.Iyy, 0], [-k.Ixz, 0, k.Izz]])
    w = sp.Matrix([p, q, r])
    wdot = inertia.LUsolve(sp.Matrix([L, M, N]) - w.cross(inertia * w))
    return sp.Matrix(
        [
            sideslip_rate(k, p, r, phi),
            p + (q * sp.sin(phi) + r * sp.cos(phi)) * sp.tan(theta),
            q * sp.cos(phi) - r * sp.sin(phi),
            *[sp.expand(e) for e in wdot],
        ]
    )


def lagrange_equations(ac: Aircraft, kinematics: str = "exact"):
    """Eq. 3 in (phi, theta, psi) with psi' eliminated through Eq. 7.

    Returns three expressions E_i(x, x'') = 0, linear in (beta'', phi'', theta''), exact (not yet
    truncated), for the coordinates phi, theta, psi in that order.
    """
    k = Constants.of(ac)
    psid, (pr, qr, rr) = body_rates(kinematics)
    psidd = sp.Symbol("psiddot", real=True)
    coords, rates, accels = (phi, theta), (phid, thetad, psid), (phidd, thetadd, psidd)
    T = sp.Rational(1, 2) * (k.Ixx * pr**2 + k.Iyy * qr**2 + k.Izz * rr**2 - 2 * k.Ixz * pr * rr)
    L, M, N = moments(ac, k, pr, qr, rr, theta, qr, beta, betad)
    omega = (pr, qr, rr)
    psi_rate = yaw_rate(k, psid, pr, rr)
    state_rates = {beta: betad, phi: phid, theta: thetad, betad: betadd, phid: phidd, thetad: thetadd}
    psi_acc = sum(sp.diff(psi_rate, s) * v for s, v in state_rates.items())
    eqs = []
    for qi, qdi in zip((phi, theta, sp.Symbol("psi")), rates):
        dT = sp.diff(T, qdi)
        ddt = sum(sp.diff(dT, c) * cd for c, cd in zip(coords, rates[:2])) + sum(
            sp.diff(dT, v) * a for v, a in zip(rates, accels)
        )
        Q = sum(m * sp.diff(w, qdi) for m, w in zip((L, M, N), omega))  # virtual work
        eqs.append(ddt - sp.diff(T, qi) - Q)
    return [e.xreplace({psidd: psi_acc}).xreplace({psid: psi_rate}) for e in eqs]


@dataclass
class CubicModel:
    """Eq. 8: x'' = sum over monomials of coefficient(alpha0) * monomial, for beta, phi, theta."""

    terms: dict[str, dict[sp.Expr, sp.Expr]]  # equation -> {monomial: exact coefficient in alpha0}
    kinematics: str

    def rhs(self) -> list[sp.Expr]:
        """Accelerations (beta'', phi'', theta'') as polynomials in the states."""
        return [sp.Add(*[c * m for m, c in self.terms[e].items()]) for e in EQUATIONS]

    def first_order(self) -> sp.Matrix:
        """dx/dt for x = (beta, phi, theta, beta', phi', theta')."""
        return sp.Matrix([betad, phid, thetad, *self.rhs()])

    def coefficient(self, equation: str, monomial: sp.Expr) -> sp.Expr:
        return self.terms[equation].get(monomial, sp.S.Zero)

    def jacobian(self) -> sp.Matrix:
        """Jacobian of :meth:`first_order` at the trim x = 0, exact in alpha0: rows (beta', phi', theta')
        select the rates, the others hold the coefficients of the linear monomials. The same expressions as
        ``first_order().jacobian(X)`` at x = 0, read off the terms (cheaper than differentiating)."""
        n = len(EQUATIONS)
        return sp.Matrix(
            2 * n, 2 * n, lambda i, j: int(j == i + n) if i < n else self.coefficient(EQUATIONS[i - n], X[j])
        )

    def tensors(self, alpha0: float):
        """A, B, C of :func:`wingrock.paper.bifurcation.derivative_tensors` for :meth:`first_order` at the trim and
        alpha0 (rad), read off the monomials as :meth:`jacobian` is (cheaper than differentiating): the entry
        (i, j, k, ...) of a monomial's equation i is its coefficient evaluated by sympy at alpha0 times the
        exponent of x_j, then of x_k, ... as each derivative lowers it, multiplied in that order, so the numbers
        are those of sympy's derivatives bit for bit (the tests compare them)."""
        import numpy as np  # here: the rest of the module needs sympy only

        n, m = len(X), len(EQUATIONS)
        tensors = [np.zeros((n,) * (d + 1)) for d in (1, 2, 3)]
        tensors[0][range(m), range(m, n)] = 1.0  # (beta, phi, theta)' = (beta', phi', theta')
        for row, equation in enumerate(EQUATIONS, start=m):
            for monomial, coefficient in self.terms[equation].items():
                powers = monomial.as_powers_dict()
                exponents = [int(powers.get(s, 0)) for s in X]
                value = coefficient.subs(a0, alpha0)
                for order in set(itertools.permutations([j for j, k in enumerate(exponents) for _ in range(k)])):
                    left, entry = list(exponents), value
                    for j in order:
                        entry, left[j] = entry * left[j], left[j] - 1
                    tensors[len(order) - 1][(row, *order)] = float(entry)
        return tuple(tensors)

    def linear(self) -> dict[str, sp.Expr]:
        """Named linear coefficients (omega1^2, eta1, kappa1, ..., nu) of Eqs. 8 and 10."""
        return {n: s * self.coefficient(e, m) for n, (e, m, s) in LINEAR_NAMES.items()}

    def named(self) -> dict[str, sp.Expr]:
        """Every coefficient under its paper name (linear names plus e_i, c_i, d_i)."""
        out = self.linear()
        for (e, m), name in TERM_NAMES.items():
            out[name] = self.coefficient(e, m)
        return out


def derive_cubic(ac: Aircraft, kinematics: str = "exact") -> CubicModel:
    """Eq. 8 by Lagrange's equations and third-order truncation in x.

    The Lagrange equations A(x) x'' = b(x) are expanded as truncated series (:mod:`wingrock.model.series`)
    and solved order by order: x''_1 = A0^-1 b1, x''_2 = A0^-1 (b2 - A1 x''_1),
    x''_3 = A0^-1 (b3 - A1 x''_2 - A2 x''_1).
    """
    accels = (betadd, phidd, thetadd)
    eqs = lagrange_equations(ac, kinematics)
    order = 3
    A = [[None] * 3 for _ in range(3)]
    b = []
    memo = {}  # the equations share most subexpressions: expand each once, to the order of b
    for i, e in enumerate(eqs):
        for j, acc in enumerate(accels):
            A[i][j] = series.taylor(sp.diff(e, acc), X, order, memo)[:order]
        b.append(series.taylor(-e.xreplace({acc: 0 for acc in accels}), X, order, memo))
    A0inv = sp.Matrix(3, 3, lambda i, j: A[i][j][0]).inv().applyfunc(sp.expand)  # expanded, as the series
    sol = [[sp.S.Zero] * 3]  # sol[k][j]: degree-k part of x''_j, expanded
    for deg in range(1, order + 1):
        rhs = [
            sp.Add(
                b[i][deg],
                *[-series.expand_product(A[i][j][deg - m], sol[m][j]) for j in range(3) for m in range(1, deg)],
            )
            for i in range(3)
        ]
        sol.append([sp.Add(*[series.expand_product(A0inv[i, j], rhs[j]) for j in range(3)]) for i in range(3)])
    terms = {}
    for j, name in enumerate(EQUATIONS):
        poly = sp.Poly(sp.Add(*[sol[d][j] for d in range(1, order + 1)]), *X, expand=False)  # expanded already
        terms[name] = {
            sp.Mul(*[s**k for s, k in zip(X, mon)]): sp.nsimplify(c) if c.is_Number else c for mon, c in poly.terms()
        }
    return CubicModel(terms, kinematics)


def cubic_from_full(ac: Aircraft) -> list[sp.Expr]:
    """Accelerations (beta'', phi'', theta'') of the full model, as exact functions of x.

    Maps x = (beta, phi, theta, beta', phi', theta') to the body rates (inverting Eq. 7 and the exact
    kinematics), then differentiates beta', phi', theta' along the full model's flow. Used to check
    the truncated model against the full one.
    """
    k = Constants.of(ac)
    f = full_model(ac)
    psid, (pr, qr, rr) = body_rates("exact")
    psi_rate = yaw_rate(k, psid, pr, rr)
    to_y = {p: pr.subs(psid, psi_rate), q: qr.subs(psid, psi_rate), r: rr.subs(psid, psi_rate)}
    out = []
    for row in f[:3]:
        acc = sum(sp.diff(row, s) * fs for s, fs in zip(Y, f))
        out.append(acc.xreplace(to_y))
    return out


def as_floats(exprs) -> list[sp.Expr]:
    """Exact rational coefficients as double-precision floats, for code generators (numba, XPP)."""
    return [e.xreplace({n: sp.Float(float(n), 17) for n in e.atoms(sp.Rational) if not n.is_Integer}) for e in exprs]


def parity(expr: sp.Expr) -> set[int]:
    """Parities (0 even, 1 odd) of the lateral degree of the monomials of ``expr``."""
    return {sum(mon[X.index(s)] for s in LATERAL_X) % 2 for mon in sp.Poly(expr, *X).monoms()}


def _name(equation: str, monomial: sp.Expr) -> str:
    for n, (e, m, _) in LINEAR_NAMES.items():
        if (e, m) == (equation, monomial):
            return n
    return TERM_NAMES[equation, monomial]


def to_dict(cubic: CubicModel, reading: str) -> dict:
    """JSON-ready form: every coefficient as an exact sympy string in alpha0, keyed by monomial."""
    return {
        "reading": reading,
        "kinematics": cubic.kinematics,
        "states": [str(s) for s in X],
        "equations": {
            e: {
                str(m): {"name": _name(e, m), "coefficient": str(c)}
                for m, c in sorted(cubic.terms[e].items(), key=lambda mc: _name(e, mc[0]))
            }
            for e in EQUATIONS
        },
    }


def from_dict(data: dict) -> CubicModel:
    """Inverse of :func:`to_dict` (the text read by :func:`wingrock.model.expressions.parse`, not evaluated)."""
    names = {**expressions.FUNCTIONS, **{str(s): s for s in (*X, a0)}}
    terms = {
        e: {
            expressions.parse(m, names): expressions.parse(v["coefficient"], names)
            for m, v in data["equations"][e].items()
        }
        for e in EQUATIONS
    }
    return CubicModel(terms, data["kinematics"])


def coefficient_names() -> list[str]:
    """omega1, Omega, the other linear coefficients, then e1-e40, c1-c40, d1-d37 (table order)."""
    return ["omega1", "Omega", *[n for n in LINEAR_NAMES if "^2" not in n], *TERM_NAMES.values()]


def named_functions(cubic: CubicModel):
    """{paper name: f(alpha0 in rad)} for omega1, Omega (nan where their square is negative) and every named
    coefficient."""
    named = cubic.named()
    # docstring_limit=0: the same functions without printing each expression once more for its docstring
    out = {n: sp.lambdify(a0, e, "math", docstring_limit=0) for n, e in named.items() if "^2" not in n}
    for name in ROOTS:
        square = sp.lambdify(a0, named[f"{name}^2"], "math", docstring_limit=0)
        out[name] = lambda a, square=square: frequency(square(a))
    return out


def markdown(cubic: CubicModel, reading: str, angles_deg, values=None) -> str:
    """Eq. 8 for a reader: each coefficient with its monomial and value at the given angles (``values``:
    :func:`named_functions` of ``cubic``, made here when not given)."""
    values = values or named_functions(cubic)
    head = "| name | term | " + " | ".join(f"{a:.1f} deg" for a in angles_deg) + " |"
    rule = "|---|---|" + "---|" * len(angles_deg)
    out = [
        f"# Equations of motion (Eq. 8), reading {reading}",
        "",
        f"Kinematics used in the Lagrangian: `{cubic.kinematics}`. States: "
        r"$\beta, \phi, \theta$ (rad) and their rates; time in s.",
        "",
        r"$$\ddot\beta + \omega_1^2\beta = \eta_1\dot\beta + \kappa_2\phi + \eta_2\dot\phi + \sum_i e_i m_i,\quad"
        r"\ddot\phi = \kappa_1\beta + \kappa_3\phi + \xi_1\dot\beta + \xi_2\dot\phi + \sum_i c_i m_i,\quad"
        r"\ddot\theta + \Omega^2\theta = \nu\dot\theta + \sum_i d_i n_i$$",
        "",
        "Names e1-e40, c1-c40 and d1-d17 follow the paper's Eq. 8/11 term lists (read from the OCR "
        "and checked against Eqs. 20 and 26); d18-d37 are numbered in our order because the paper's "
        "list is not legible there.",
        "",
        "## Linear coefficients",
        "",
        head,
        rule,
    ]
    for n in coefficient_names()[:10]:
        out.append(f"| {n} | | " + " | ".join(f"{values[n](math.radians(a)):.6g}" for a in angles_deg) + " |")
    for e, letter in (("beta", "e"), ("phi", "c"), ("theta", "d")):
        out += ["", f"## Nonlinear terms of the {e} equation ({letter}_i)", "", head, rule]
        for (eq, m), n in TERM_NAMES.items():
            if eq != e:
                continue
            out.append(
                f"| {n} | ${sp.latex(m)}$ | "
                + " | ".join(f"{values[n](math.radians(a)):.6g}" for a in angles_deg)
                + " |"
            )
    return "\n".join(out) + "\n"
