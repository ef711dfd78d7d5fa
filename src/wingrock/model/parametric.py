"""The parametric model: derived once for the form of an aircraft, evaluated for any of its numbers.

The full model (:func:`wingrock.model.eom.full_model`, states y = (beta, phi, theta, p, q, r)) is

    beta'  = p sin(alpha0) - r cos(alpha0) + (g/V) phi cos(alpha0)            (Eq. 7)
    phi'   = p + (q sin(phi) + r cos(phi)) tan(theta)                           (3-2-1 kinematics)
    theta' = q cos(phi) - r sin(phi)
    (p', q', r') = I^-1 [(L, M, N) - omega x I omega]                          (Euler, with Ixz)
    (L, M, N) = qbar S (b C_l, c C_m, b C_n),   C = sum_k C_k m_k

Each aerodynamic monomial m_k (a0^i alpha^j beta^l betadot^m p^n ..., with alpha = theta, alphadot = q c/2V,
betadot = beta' b/2V and the rates made non-dimensional) is a polynomial in y whose coefficients depend on
alpha0, b/2V, c/2V and g/V only. :class:`ParametricModel` expands every m_k of an aircraft's data file once
(sympy) and turns the expansion into numpy code; the Taylor polynomial of the full model to any order then
follows for any values of the data file's numbers (:meth:`wingrock.inputs.aircraft.Aircraft.numbers`: inertias,
geometry, flight condition and every term coefficient) by array arithmetic, with no sympy per variant, and
vectorised over many variants and angles at once. Every operation is analytic, so complex-step
differentiation gives the exact derivatives of the coefficients with respect to every number and alpha0.

On that polynomial the module evaluates what a parameter study needs: the Dutch-roll eigenvalue and the
onset (its real part crossing zero, a Hopf point), the exact third-order p1 there (equal to the first
Lyapunov coefficient), the regime (:func:`wingrock.model.regime.classify`), the fifth-order limit cycle
(:mod:`wingrock.reduction.normal_form`), and their exact derivatives with respect to every number. One variant
is evaluated on its :class:`Family` (the polynomial with its numbers fixed, a function of alpha0 alone, what
depends on the numbers computed once), and its onsets are refined as the roots of the Hurwitz determinant
Delta_3 of the lateral characteristic polynomial (:mod:`wingrock.model.characteristic`), with the eigenvalues
where the polynomial does not decide:

    d alpha0*/d P = -(d Re lambda/d P) / (d Re lambda/d alpha0)      (implicit-function theorem)
    d lambda      = v_l^H dA v_r / (v_l^H v_r)                        (eigenvalue perturbation)

and, for p1 at the Hopf point and the amplitude at a fixed alpha0, the tangent of the normal-form reduction
(:func:`wingrock.reduction.normal_form.hopf_normal_form_tangent`) with the chain rule through alpha0*(P).
"""

from __future__ import annotations

import cmath
import math
import operator
from dataclasses import dataclass, field

import numpy as np

from wingrock.inputs.aircraft import MODEL_SCALARS, Aircraft
from wingrock.model import characteristic
from wingrock.model.regime import N_SCAN
from wingrock.model.states import LATERAL_Y_INDEX, Y_NAMES
from wingrock.reduction import normal_form

__all__ = [
    "ORDER",
    "ONSET_XTOL_DEG",
    "COMPLEX_STEP",
    "eq8_frequencies_squared",
    "ParametricModel",
    "Family",
    "Onsets",
    "onsets",
    "reduction",
    "try_reduction",
    "Variant",
    "evaluate",
    "sensitivities",
]

#: Order of the model by default: the fifth-order limit cycle.
ORDER = 5
#: Tolerance of the onset's root (deg), as the pipeline's :func:`wingrock.model.linear.crossings`.
ONSET_XTOL_DEG = 1e-10
#: Relative complex step of the derivatives (no subtraction, so any small step is exact to rounding).
COMPLEX_STEP = 1e-30
#: Families (:meth:`ParametricModel.family`) a model keeps, the most recent ones.
_FAMILIES_KEPT = 4
_BETA, _PHI, _THETA = (Y_NAMES.index(n) for n in ("beta", "phi", "theta"))
#: The lateral block of a Jacobian (6, 6).
_LATERAL = np.ix_(LATERAL_Y_INDEX, LATERAL_Y_INDEX)
#: The monomials of omega x I omega in the rows of (L, M, N).
_GYRO = ((0, "pq"), (0, "qr"), (1, "pr"), (1, "rr"), (1, "pp"), (2, "pq"), (2, "qr"))


def _gyroscopic(Ixx, Iyy, Izz, Ixz) -> dict:
    """The coefficients of omega x I omega, I = [[Ixx, 0, -Ixz], [0, Iyy, 0], [-Ixz, 0, Izz]], by monomial and row
    of (L, M, N) (the keys of :data:`_GYRO` joined: "pq0" is the coefficient of p q in the rolling moment's)."""
    return {
        "pq0": -Ixz,
        "qr0": Izz - Iyy,
        "pr1": Ixx - Izz,
        "rr1": -Ixz,
        "pp1": Ixz,
        "pq2": Iyy - Ixx,
        "qr2": Ixz,
    }


def _compositions(total: int, parts: int):
    """Exponent tuples of ``parts`` non-negative integers adding up to ``total``, lexicographically descending."""
    if parts == 1:
        yield (total,)
        return
    for first in range(total, -1, -1):
        for rest in _compositions(total - first, parts - 1):
            yield (first, *rest)


def _monomials(order: int) -> list[tuple[int, ...]]:
    """Exponent tuples in y of total degree 0..order, by degree, then lexicographically descending."""
    return [m for d in range(order + 1) for m in _compositions(d, 6)]


def _kinematics(order: int, where: dict) -> np.ndarray:
    """Taylor coefficients (monomials, 2) of the parameter-free rows phi' = p + (q sin phi + r cos phi) tan theta
    and theta' = q cos phi - r sin phi to ``order``, from the series of sin, cos and tan (exact rationals, then
    doubles): each product of one rate with powers of phi and theta is one monomial."""
    import sympy as sp

    x = sp.Symbol("x")
    tan = sp.Poly(sp.series(sp.tan(x), x, 0, order + 1).removeO(), x)
    t = [float(tan.coeff_monomial(x**j)) for j in range(order + 1)]
    sin = [0.0 if k % 2 == 0 else (-1) ** (k // 2) / math.factorial(k) for k in range(order + 1)]
    cos = [0.0 if k % 2 else (-1) ** (k // 2) / math.factorial(k) for k in range(order + 1)]
    kin = np.zeros((len(where), 2))

    def add(row, rate, i, j, c):  # c * rate * phi^i * theta^j, rate = index of p, q or r in y
        if c and 1 + i + j <= order:
            mon = [0] * 6
            mon[1], mon[2], mon[rate] = i, j, 1
            kin[where[tuple(mon)], row] += c

    add(0, 3, 0, 0, 1.0)
    for i in range(order + 1):
        for j in range(order + 1):
            add(0, 4, i, j, sin[i] * t[j])
            add(0, 5, i, j, cos[i] * t[j])
        add(1, 4, i, 0, cos[i])
        add(1, 5, i, 0, -sin[i])
    return kin


def eq8_frequencies_squared(alpha0_rad, P, index: dict, beta_column, pitch) -> tuple[np.ndarray, np.ndarray]:
    """(omega1^2, Omega^2) of Eq. 8 (:meth:`ParametricModel.frequencies_squared`) from the column of beta in the
    lateral block (..., 4) (the derivatives of beta', phi', p', r' with respect to beta) and dq'/dtheta
    (``pitch``); ``index``: the numbers' positions in ``P``."""
    gV = P[..., index["g"]] / P[..., index["V"]]
    a = alpha0_rad
    w2 = -(gV * np.cos(a) * beta_column[..., 1] + np.sin(a) * beta_column[..., 2] - np.cos(a) * beta_column[..., 3])
    return w2, -pitch


class ParametricModel:
    """The Taylor polynomial of the full model of ``ac``'s form to ``order``, for any of its numbers.

    ``names`` are the numbers of the data file (:meth:`Aircraft.numbers`) in a fixed order and ``nominal``
    their values in the file. Arrays of parameter vectors have the numbers on their last axis.
    """

    def __init__(self, data: dict):
        """From :meth:`to_dict` (no sympy); :meth:`derive` makes one from an aircraft."""
        self.data = data
        self.order = int(data["order"])
        self.names = tuple(data["names"])
        self.nominal = np.array(data["nominal"], dtype=float)
        self.index = {n: i for i, n in enumerate(self.names)}
        self.validity = tuple(data["validity"])
        self._all_monomials = np.array(data["monomials"], dtype=int)
        self._term_moment = np.array(data["term_moment"], dtype=int)
        self._term_param = np.array(data["term_param"], dtype=int)
        self._entry_term = np.array(data["entry_term"], dtype=int)
        self._entry_mon = np.array(data["entry_monomial"], dtype=int)
        self._kinematics = np.array(data["kinematics"], dtype=float).reshape(-1, 2)
        code = compile(data["source"], "<wingrock.model.parametric entries>", "exec")
        # the entries on arrays (numpy), and on one real or complex angle in Python numbers (math, cmath)
        self._entries, self._entries_real, self._entries_complex = (
            _compiled(code, {name: getattr(module, name) for name in ("sin", "cos", "tan", "sqrt", "exp")})
            for module in (np, math, cmath)
        )
        where = {tuple(int(e) for e in m): i for i, m in enumerate(self._all_monomials)}
        unit = lambda *e: where.get(tuple(e), -1)  # noqa: E731
        self._mon = {
            "phi": unit(0, 1, 0, 0, 0, 0),
            "p": unit(0, 0, 0, 1, 0, 0),
            "r": unit(0, 0, 0, 0, 0, 1),
            "pq": unit(0, 0, 0, 1, 1, 0),
            "qr": unit(0, 0, 0, 0, 1, 1),
            "pr": unit(0, 0, 0, 1, 0, 1),
            "pp": unit(0, 0, 0, 2, 0, 0),
            "rr": unit(0, 0, 0, 0, 0, 2),
        }
        # monomials that can be non-zero for some values of the numbers (the others are left out of the field)
        structural = np.zeros(len(self._all_monomials), dtype=bool)
        structural[self._entry_mon] = True
        structural[np.any(self._kinematics != 0, axis=1)] = True
        structural[[i for i in self._mon.values() if i >= 0]] = True
        structural[self._all_monomials.sum(axis=1) == 1] = True
        self._keep = np.flatnonzero(structural)
        self.exponents = self._all_monomials[self._keep]
        self._linear = np.array([where[tuple(int(i == j) for i in range(6))] for j in range(6)])
        self._layouts = {}
        self._linear_rows = np.searchsorted(self._keep, self._linear)  # the linear monomials in exponents
        self._linear_key = tuple(self._linear_rows.tolist())
        self._families = {}
        self._family_layouts = {}
        self._varying = None
        # the monomials up to each order (indices into exponents)
        self._orders = {k: np.flatnonzero(self.exponents.sum(axis=1) <= k) for k in range(1, self.order + 1)}

    @classmethod
    def derive(cls, ac: Aircraft, order: int = ORDER) -> ParametricModel:
        """Expand every aerodynamic monomial of ``ac``'s data file in the states (sympy, once) and the
        kinematic rows to ``order``; the numbers stay parameters."""
        import sympy as sp

        numbers = ac.numbers()
        names = list(numbers)
        index = {n: i for i, n in enumerate(names)}
        mons = _monomials(order)
        where = {m: i for i, m in enumerate(mons)}
        y = tuple(sp.Symbol(n, real=True) for n in Y_NAMES)
        beta, phi, theta, p, q, r = y
        a0, b2V, c2V, gV = sp.symbols("a0 b2V c2V gV", real=True)
        betadot = p * sp.sin(a0) - r * sp.cos(a0) + gV * phi * sp.cos(a0)
        subs = {
            "a0": a0,
            "alpha": theta,
            "alphadot": q * c2V,
            "beta": beta,
            "betadot": betadot * b2V,
            "p": p * b2V,
            "q": q * c2V,
            "r": r * b2V,
        }
        # the expansion of every term's monomial: (term, y-monomial) -> coefficient(a0, b2V, c2V, gV)
        entries, term_moment, term_param = {}, [], []
        term_names = ac.term_names()
        for m_i, moment in enumerate(("C_l", "C_m", "C_n")):
            for name, term in zip(term_names[moment], ac.moments[moment]):
                k = len(term_param)
                term_moment.append(m_i)
                term_param.append(index[name])
                expr = sp.expand(sp.Mul(*[subs[s] ** e for s, e in term.powers.items()]))
                for mon, c in sp.Poly(expr, *y).terms():
                    if sum(mon) <= order:
                        entries[k, where[mon]] = c
        keys = sorted(entries)
        printer = sp.printing.numpy.NumPyPrinter(
            {"fully_qualified_modules": False, "inline": True, "allow_unknown_functions": False}
        )
        reduced, exprs = sp.cse([entries[key] for key in keys])
        body = [f"    {printer.doprint(v)} = {printer.doprint(e)}".replace("numpy.", "") for v, e in reduced]
        body.append("    return [" + ", ".join(printer.doprint(e).replace("numpy.", "") for e in exprs) + "]")
        source = "def entries(a0, b2V, c2V, gV):\n" + "\n".join(body) + "\n"
        kin = _kinematics(order, where)
        return cls(
            {
                "order": order,
                "aircraft": ac.name,
                "source_file": ac.source,
                "reading": ac.reading,
                "names": names,
                "nominal": list(numbers.values()),
                "validity": [ac.validity["alpha0_min"], ac.validity["alpha0_max"]],
                "monomials": [list(m) for m in mons],
                "term_moment": term_moment,
                "term_param": term_param,
                "entry_term": [k for k, _ in keys],
                "entry_monomial": [m for _, m in keys],
                "kinematics": kin.ravel().tolist(),
                "source": source,
            }
        )

    def to_dict(self) -> dict:
        """JSON-ready form, read back by the constructor without sympy."""
        return self.data

    # -- the polynomial ---------------------------------------------------------------------------------

    def _values(self, P):
        P = np.asarray(P)
        return {n: P[..., self.index[n]] for n in MODEL_SCALARS}

    def _layout(self, monomials):
        """Index arrays of a set of monomials (indices into :attr:`exponents`; None: all), made once."""
        key = None if monomials is None else tuple(int(m) for m in np.atleast_1d(monomials))
        if key not in self._layouts:
            rows = self._keep if key is None else self._keep[list(key)]
            position = np.full(len(self._all_monomials), -1)
            position[rows] = np.arange(len(rows))
            take = np.flatnonzero(position[self._entry_mon] >= 0)
            flat = self._term_moment[self._entry_term[take]] * len(rows) + position[self._entry_mon[take]]
            scatter = np.zeros((len(take), 3 * len(rows)))
            scatter[np.arange(len(take)), flat] = 1.0
            gyro = [
                (row, position[self._mon[mon]], mon)
                for row, mon in _GYRO
                if self._mon[mon] >= 0 and position[self._mon[mon]] >= 0
            ]
            sideslip = [(position[self._mon[mon]], mon) for mon in ("p", "r", "phi") if position[self._mon[mon]] >= 0]
            self._layouts[key] = (rows, take, scatter, gyro, sideslip, self._kinematics[rows])
        return self._layouts[key]

    def _family_layout(self, key) -> _FamilyLayout:
        """The :class:`_FamilyLayout` of the monomials ``key`` (a tuple of indices into :attr:`exponents`, None:
        all), made once."""
        found = self._family_layouts.get(key)
        if found is None:
            rows, take, _, gyro, sideslip, kinematics = self._layout(None if key is None else list(key))
            position = np.full(len(self._all_monomials), -1)
            position[rows] = np.arange(len(rows))
            varying = self._varying_entries()[take]
            template = np.zeros((len(rows), 6))
            template[:, 1:3] = kinematics
            found = self._family_layouts[key] = _FamilyLayout(
                _items(take),
                _items(take[varying]),
                _items(take[~varying]),
                np.flatnonzero(varying),
                np.flatnonzero(~varying),
                self._entry_term[take],
                self._term_moment[self._entry_term[take]],
                position[self._entry_mon[take]],
                tuple((int(moment), int(row), mon) for moment, row, mon in gyro),
                template,
                tuple((mon, int(row)) for row, mon in sideslip),
            )
        return found

    def family(self, P=None) -> Family:
        """The one-parameter family of the variant ``P`` (default: nominal), a vector of the numbers (real or
        complex): :class:`Family`. The last few are kept, so that the onsets and the reductions of one variant
        share the work that depends on its numbers alone."""
        P = self.nominal if P is None else np.asarray(P)
        if P.ndim != 1:
            raise ValueError(f"one vector of the {len(self.names)} numbers, not an array of shape {P.shape}")
        key = (P.dtype.str, P.tobytes())
        found = self._families.get(key)
        if found is None:
            if len(self._families) >= _FAMILIES_KEPT:
                del self._families[next(iter(self._families))]
            found = self._families[key] = Family(self, P)
        return found

    def _varying_entries(self) -> np.ndarray:
        """Whether each value of the generated entries depends on alpha0 (the others are numbers of the
        variant alone): read off once from the entries at two angles."""
        if self._varying is None:
            values = self._entries(np.array([0.25, 0.5]), 0.5, 0.25, 0.125)
            self._varying = np.array([np.ndim(v) > 0 for v in values])
        return self._varying

    def coefficients(self, alpha0_rad, P=None, *, monomials=None) -> np.ndarray:
        """Taylor coefficients of the full model, shape (..., monomials, 6): row m, column i is the
        coefficient of monomial ``exponents[m]`` in dy_i/dt, for alpha0 (rad) and numbers ``P`` (default:
        nominal) broadcast against each other. Complex input gives complex output (complex-step
        derivatives). ``monomials``: indices into :attr:`exponents` to compute (default: all)."""
        P = self.nominal if P is None else np.asarray(P)
        a = np.asarray(alpha0_rad)
        batch = np.broadcast_shapes(a.shape, P.shape[:-1])
        dtype = np.result_type(a, P, float)
        rows, take, scatter, gyro, sideslip, kinematics = self._layout(monomials)
        v = self._values(P)
        qS = 0.5 * v["rho"] * v["V"] ** 2 * v["S"]
        b2V, c2V, gV = v["b"] / (2 * v["V"]), v["c"] / (2 * v["V"]), v["g"] / v["V"]
        values = self._entries(a, b2V, c2V, gV)
        values = np.stack(np.broadcast_arrays(np.zeros(batch, dtype), *[values[e] for e in take])[1:], axis=-1)
        factor = np.stack([qS * v["b"], qS * v["c"], qS * v["b"]], axis=-1)  # (..., 3)
        coef = P[..., self._term_param] * factor[..., self._term_moment]  # (..., terms)
        moments = ((coef[..., self._entry_term[take]] * values) @ scatter).reshape(batch + (3, len(rows)))
        Ixx, Iyy, Izz, Ixz = v["Ixx"], v["Iyy"], v["Izz"], v["Ixz"]
        inertia_terms = _gyroscopic(Ixx, Iyy, Izz, Ixz)
        for row, at, mon in gyro:
            moments[..., row, at] -= inertia_terms[f"{mon}{row}"]
        zero = np.zeros_like(Ixx)
        inertia = np.stack(
            [np.stack([Ixx, zero, -Ixz], -1), np.stack([zero, Iyy, zero], -1), np.stack([-Ixz, zero, Izz], -1)], -2
        )
        rates = np.linalg.solve(np.broadcast_to(inertia, batch + (3, 3)), moments)  # (..., 3, rows)
        out = np.zeros(batch + (len(rows), 6), dtype=dtype)
        out[..., 3:] = np.swapaxes(rates, -1, -2)
        out[..., 1:3] = kinematics
        sideslip_rate = {"p": np.sin(a), "r": -np.cos(a), "phi": gV * np.cos(a)}  # Eq. 7
        for at, mon in sideslip:
            out[..., at, 0] = sideslip_rate[mon]
        return out

    def field(self, alpha0_deg: float, P=None) -> normal_form.PolynomialField:
        """The Taylor polynomial at alpha0 (deg) for the numbers ``P`` (default: nominal)."""
        return normal_form.PolynomialField(self.exponents, self.coefficients(math.radians(alpha0_deg), P))

    def jacobian(self, alpha0_rad, P=None) -> np.ndarray:
        """Df(0) of the full model, shape (..., 6, 6)."""
        linear = np.searchsorted(self._keep, self._linear)
        return np.swapaxes(self.coefficients(alpha0_rad, P, monomials=linear), -1, -2)

    def frequencies_squared(self, alpha0_rad, P=None, J=None) -> tuple[np.ndarray, np.ndarray]:
        """(omega1^2, Omega^2) of Eq. 8: minus the coefficients of beta in beta'' and of theta in theta''. With
        x = T y, T e_beta = e_beta and T e_theta = e_theta, so they are rows of T times columns of Df(0) (``J``,
        computed when not given): beta'' = sin(alpha0) p' - cos(alpha0) r' + (g/V) cos(alpha0) phi', theta'' = q'."""
        P = self.nominal if P is None else np.asarray(P)
        a = np.asarray(alpha0_rad)
        J = self.jacobian(a, P) if J is None else J
        return eq8_frequencies_squared(a, P, self.index, J[..., LATERAL_Y_INDEX, 0], J[..., 4, 2])

    def dutch_roll_real(self, alpha0_rad, P=None, J=None) -> np.ndarray:
        """Re lambda_DR where the theory has a Dutch roll, nan elsewhere: where the lateral block has no
        oscillatory pair or Eq. 8 has omega1^2 <= 0 or Omega^2 <= 0 (as the pipeline's regime); ``J``: the
        Jacobian, computed when not given."""
        J = self.jacobian(alpha0_rad, P) if J is None else J
        w2, W2 = self.frequencies_squared(alpha0_rad, P, J)
        return np.where((w2 > 0) & (W2 > 0), self.dutch_roll(alpha0_rad, P, J).real, np.nan)

    def dutch_roll(self, alpha0_rad, P=None, J=None) -> np.ndarray:
        """The Dutch-roll eigenvalue (the oscillatory lateral eigenvalue of largest imaginary part,
        :func:`wingrock.model.linear.dutch_roll`), nan where the lateral block has no oscillatory pair (``J``: the
        Jacobian, computed when not given)."""
        J = self.jacobian(alpha0_rad, P) if J is None else J
        if np.ndim(J) == 2 and not np.iscomplexobj(J):  # one matrix: LAPACK's dgeev, the choice in Python
            from scipy.linalg import lapack

            wr, wi, *_, info = lapack.dgeev(J[_LATERAL], compute_vl=0, compute_vr=0)
            if info:
                raise np.linalg.LinAlgError("Eigenvalues did not converge")  # as numpy.linalg.eigvals says
            upper = [complex(re, im) for re, im in zip(wr.tolist(), wi.tolist()) if im > 1e-9]
            return np.complex128(max(upper, key=lambda lam: lam.imag) if upper else complex(np.nan, 0.0))
        lam = np.linalg.eigvals(J[..., LATERAL_Y_INDEX, :][..., :, LATERAL_Y_INDEX])
        imag = np.where(lam.imag > 1e-9, lam.imag, -np.inf)
        best = np.argmax(imag, axis=-1)
        out = np.take_along_axis(lam, best[..., None], axis=-1)[..., 0]
        return np.where(np.take_along_axis(imag, best[..., None], axis=-1)[..., 0] > -np.inf, out, np.nan + 0j)

    # -- derivatives --------------------------------------------------------------------------------------

    def directions(self, P=None, *, alpha0: bool = True) -> tuple[np.ndarray, np.ndarray]:
        """Complex-step inputs: (alpha0 steps, parameter vectors), one row per number (and a last row for
        alpha0 when ``alpha0``), each with an imaginary step h in that one input; see :meth:`steps`."""
        P = self.nominal if P is None else np.asarray(P, dtype=float)
        n = len(self.names)
        h = self.steps(P)
        Pc = np.repeat(P[None, :].astype(complex), n + alpha0, axis=0)
        Pc[np.arange(n), np.arange(n)] += 1j * h
        da = np.zeros(n + alpha0, dtype=complex)
        if alpha0:
            da[-1] = 1j * COMPLEX_STEP
        return da, Pc

    def steps(self, P=None) -> np.ndarray:
        """The complex step of each number: COMPLEX_STEP relative, absolute for a number that is zero."""
        P = self.nominal if P is None else np.asarray(P, dtype=float)
        return COMPLEX_STEP * np.maximum(np.abs(P), 1.0)

    def coefficient_derivatives(self, alpha0_rad: float, P=None, *, alpha0: bool = True) -> np.ndarray:
        """d(coefficients)/d(number) for every number, and d/d alpha0 (rad) as the last row when ``alpha0``:
        shape (numbers [+ 1], monomials, 6), exact to rounding (complex step)."""
        P = self.nominal if P is None else np.asarray(P, dtype=float)
        da, Pc = self.directions(P, alpha0=alpha0)
        h = np.append(self.steps(P), COMPLEX_STEP) if alpha0 else self.steps(P)
        return self.coefficients(alpha0_rad + da, Pc).imag / h[:, None, None]

    def dutch_roll_derivatives(self, alpha0_rad: float, P=None) -> tuple[complex, np.ndarray, complex]:
        """(lambda_DR, d lambda/d number (numbers,), d lambda/d alpha0 (rad)) by eigenvalue perturbation."""
        import scipy.linalg

        P = self.nominal if P is None else np.asarray(P, dtype=float)
        J = self.jacobian(alpha0_rad, P)[np.ix_(LATERAL_Y_INDEX, LATERAL_Y_INDEX)]
        lam, vl, vr = scipy.linalg.eig(J, left=True, right=True)
        i = int(np.argmax(np.where(lam.imag > 1e-9, lam.imag, -np.inf)))
        da, Pc = self.directions(P)
        h = np.append(self.steps(P), COMPLEX_STEP)
        dJ = (
            self.jacobian(alpha0_rad + da, Pc)[..., LATERAL_Y_INDEX, :][..., :, LATERAL_Y_INDEX].imag / h[:, None, None]
        )
        left, right = vl[:, i], vr[:, i]
        dlam = np.einsum("i,kij,j->k", left.conj(), dJ, right) / (left.conj() @ right)
        return complex(lam[i]), dlam[:-1], complex(dlam[-1])


def _compiled(code, namespace: dict):
    """The function ``entries`` that ``code`` defines, its functions from ``namespace``."""
    exec(code, namespace)  # noqa: S102 - our code
    return namespace["entries"]


def _items(indices):
    """A function giving the tuple of the items ``indices`` of a sequence (also for one or no index)."""
    indices = [int(i) for i in indices]
    if len(indices) == 1:
        return lambda seq, i=indices[0]: (seq[i],)
    return operator.itemgetter(*indices) if indices else lambda seq: ()


@dataclass(frozen=True, eq=False)
class _FamilyLayout:
    """What :class:`Family` needs of a set of monomials besides the numbers, made once per model (from
    :meth:`ParametricModel._layout`): the generated entries it takes, which of them vary with alpha0 (the others
    are numbers of the variant alone), the moment (L, M, N) and monomial row of each, the gyroscopic terms, the
    template of the coefficients (rows, 6) with the kinematic rows filled in, and where the sideslip rates go."""

    taken: object  # values of the entries -> the tuple of the taken ones
    taken_varying: object
    taken_fixed: object
    varying: np.ndarray  # positions among the taken of those that vary with alpha0
    fixed: np.ndarray
    term: np.ndarray  # the term (index into the terms) of each taken entry
    moment: np.ndarray  # 0, 1, 2 for L, M, N
    row: np.ndarray  # the monomial row of each taken entry
    gyro: tuple  # (moment, row, monomial name) of omega x I omega
    template: np.ndarray  # (rows, 6)
    sideslip: tuple  # (monomial name, row) of the sideslip rates of Eq. 7


class Family:
    """The one-parameter family y' = f(y; alpha0) of one variant: :class:`ParametricModel`'s Taylor polynomial with
    the numbers ``P`` fixed, a function of alpha0 alone (made by :meth:`ParametricModel.family`).

    What depends on the numbers alone is computed once: qbar S b C_k (qbar S c C_k) of every expansion entry with
    the inverse of the inertia matrix folded in (closed form, the xz block's determinant Ixx Izz - Ixz^2), the
    gyroscopic part of the Euler equations, b/2V, c/2V and g/V. The coefficients at one or a few angles then cost
    the generated entries and one matrix product; that is what the root finding of the onsets and the reductions
    of one variant ask for. The same sums as :meth:`ParametricModel.coefficients` in another order: equal to
    rounding. Complex numbers or angles give complex coefficients (complex-step derivatives)."""

    def __init__(self, model: ParametricModel, P):
        self.model = model
        self.P = np.array(P)
        v = model._values(self.P)
        V = v["V"]
        self.b2V, self.c2V, self.gV = v["b"] / (2 * V), v["c"] / (2 * V), v["g"] / V
        self._scalars = tuple(x.item() for x in (self.b2V, self.c2V, self.gV))  # Python numbers
        self._real = not np.iscomplexobj(self.P)
        qS = 0.5 * v["rho"] * V**2 * v["S"]
        self._coef = self.P[model._term_param] * np.array([qS * v["b"], qS * v["c"], qS * v["b"]])[model._term_moment]
        Ixx, Iyy, Izz, Ixz = v["Ixx"], v["Iyy"], v["Izz"], v["Ixz"]
        det = Ixx * Izz - Ixz * Ixz
        zero = 0 * Ixx
        # I^-1 for I = [[Ixx, 0, -Ixz], [0, Iyy, 0], [-Ixz, 0, Izz]], and the terms of omega x I omega by moment
        self._inverse_inertia = np.array(
            [[Izz / det, zero, Ixz / det], [zero, 1 / Iyy, zero], [Ixz / det, zero, Ixx / det]]
        )
        self._gyro = _gyroscopic(Ixx, Iyy, Izz, Ixz)
        self._weights = {}

    def _weighted(self, monomials):
        """(the layout, the rates' weights (entries taken, 3 rows), their constant part (3 rows)) of a set of
        monomials (indices into :attr:`ParametricModel.exponents`, None: all), made once per family: the rates
        p', q', r' of row r are sum_e value_e qbar S C_e I^-1[:, moment_e] over the entries e of row r, minus
        I^-1 (omega x I omega)."""
        key = (
            monomials if monomials is None or isinstance(monomials, tuple) else tuple(np.atleast_1d(monomials).tolist())
        )
        found = self._weights.get(key)
        if found is None:
            layout = self.model._family_layout(key)
            R = len(layout.template)
            weights = np.zeros((len(layout.term), 3, R), dtype=np.result_type(self._coef, self._inverse_inertia))
            weights[np.arange(len(layout.term)), :, layout.row] = (
                self._coef[layout.term, None] * self._inverse_inertia.T[layout.moment]
            )
            G = np.zeros((3, R), dtype=weights.dtype)
            for moment, row, mon in layout.gyro:
                G[moment, row] = self._gyro[f"{mon}{moment}"]
            found = self._weights[key] = (
                layout,
                weights.reshape(len(layout.term), 3 * R),
                -(self._inverse_inertia @ G).ravel(),
            )
        return found

    def coefficients(self, alpha0_rad, monomials=None) -> np.ndarray:
        """:meth:`ParametricModel.coefficients` of this variant at alpha0 (rad; a scalar or 1-D array): shape
        ([angles,] monomials, 6)."""
        layout, weights, constant = self._weighted(monomials)
        a = np.asarray(alpha0_rad)
        dtype = np.result_type(a, weights)
        if a.ndim == 0:
            x = a.item()
            real = self._real and not isinstance(x, complex)
            s, c = (math.sin(x), math.cos(x)) if real else (cmath.sin(x), cmath.cos(x))
            try:
                values = (self.model._entries_real if real else self.model._entries_complex)(x, *self._scalars)
            except (ValueError, OverflowError):  # outside math's domain: numpy's nan and inf
                values = self.model._entries(a, self.b2V, self.c2V, self.gV)
            out = layout.template.astype(dtype)
            out[:, 3:] = (np.array(layout.taken(values), dtype=dtype) @ weights + constant).reshape(3, -1).T
        else:
            s, c = np.sin(a), np.cos(a)
            values = self.model._entries(a, self.b2V, self.c2V, self.gV)
            V = np.empty((len(a), len(weights)), dtype=dtype)
            V[:, layout.varying] = np.array(layout.taken_varying(values)).T
            V[:, layout.fixed] = np.array(layout.taken_fixed(values), dtype=dtype)
            out = np.repeat(layout.template.astype(dtype)[None], len(a), axis=0)
            out[..., 3:] = np.swapaxes((V @ weights + constant).reshape(len(a), 3, -1), -1, -2)
        rates = {"p": s, "r": -c, "phi": self._scalars[2] * c}  # Eq. 7
        for mon, row in layout.sideslip:
            out[..., row, 0] = rates[mon]
        return out

    def jacobian(self, alpha0_rad) -> np.ndarray:
        """Df(0) at alpha0 (rad; a scalar or 1-D array), shape ([angles,] 6, 6): :meth:`ParametricModel.jacobian`
        of this variant."""
        return np.swapaxes(self.coefficients(alpha0_rad, self.model._linear_key), -1, -2)


@dataclass
class Onsets:
    """The linear scan of one variant and its Dutch-roll crossings (deg); ``dutch_roll_real`` is nan where the
    lateral block has no oscillatory pair or Eq. 8 has omega1^2 <= 0 or Omega^2 <= 0. ``mu_per_deg``: d mu / d
    alpha0 (1/s per deg, mu = 2 Re lambda_DR) at each crossing where the refinement gave it, None elsewhere (and an
    empty list where none was computed)."""

    grid_deg: np.ndarray
    dutch_roll_real: np.ndarray
    crossings: list[dict] = field(default_factory=list)
    mu_per_deg: list[float | None] = field(default_factory=list, repr=False)


def onsets(model: ParametricModel, P=None, n_scan: int = N_SCAN) -> Onsets | list[Onsets]:
    """Every sign change of Re(lambda_DR) in the validity range, bracketed by a scan of ``n_scan`` points (the scan
    of :func:`wingrock.model.linear.crossings`) and refined to :data:`ONSET_XTOL_DEG` by :func:`_refine`: as the
    root of the Hurwitz determinant Delta_3 where the characteristic polynomial decides, by brentq on Re lambda_DR
    elsewhere. For a 2-D ``P`` (variants, numbers) one scan per row, and a list is returned."""
    P = model.nominal if P is None else np.asarray(P, dtype=float)
    if P.ndim == 2:
        return [onsets(model, row, n_scan) for row in P]
    family = model.family(P)
    grid = np.linspace(*model.validity, n_scan)
    J = family.jacobian(np.radians(grid))
    values = model.dutch_roll_real(np.radians(grid), P, J)
    fa, fb = values[:-1], values[1:]
    brackets = np.flatnonzero(np.isfinite(fa) & np.isfinite(fb) & (((fa < 0) & (fb >= 0)) | ((fa >= 0) & (fb < 0))))
    roots, slopes = _refine(family, grid, J, brackets)
    found = [
        {"alpha0_deg": float(root), "direction": "up" if values[i] < 0 else "down"} for i, root in zip(brackets, roots)
    ]
    return Onsets(grid, values, found, slopes)


def _refine(family: Family, grid, J, brackets) -> tuple[np.ndarray, list[float | None]]:
    """The roots of Re lambda_DR in the scan's brackets [grid[i], grid[i + 1]] for i in ``brackets`` (``J``: the
    Jacobians on the grid), and d mu / d alpha0 at those refined by the polynomial.

    The rules of :mod:`wingrock.model.characteristic`: where Delta_3 (H2) of the lateral block changes sign between
    the two ends, each clearing zero by :data:`~wingrock.model.characteristic.CERTAIN_RTOL`, the root is that of
    Delta_3 by :func:`~wingrock.model.characteristic.newton` (its slope by a complex step in alpha0), kept where a
    pair on the imaginary axis is the Dutch roll there (H4, :func:`~wingrock.model.characteristic.crossing_is_dutch_roll`):
    there Re lambda_DR = 0. Every other bracket (another factor of Delta_3 changing sign as well, the Dutch roll
    jumping from one complex pair to the other, an end within rounding of zero) is refined by brentq on Re
    lambda_DR of the eigenvalues (the route of :func:`wingrock.model.linear.crossings`). d mu / d alpha0 comes
    from the last Newton step's polynomial (:func:`_mu_per_deg`)."""
    from scipy.optimize import brentq

    roots, slopes = np.full(len(brackets), np.nan), [None] * len(brackets)
    if not len(brackets):
        return roots, slopes
    ends = [characteristic.coefficients(J[i][_LATERAL]) for i in (*brackets, *(brackets + 1))]
    d3, scale = np.array([characteristic.hurwitz(a) for a in ends]).T
    clear = np.abs(d3) > characteristic.CERTAIN_RTOL * scale
    lo, hi = d3[: len(brackets)], d3[len(brackets) :]
    usable = np.flatnonzero(clear[: len(brackets)] & clear[len(brackets) :] & (np.sign(lo) != np.sign(hi)))
    if len(usable):
        root, at_root = characteristic.newton(
            lambda x, rows: _delta_3(family, x),
            grid[brackets[usable]],
            grid[brackets[usable] + 1],
            lo[usable],
            hi[usable],
            ONSET_XTOL_DEG,
        )
        good = np.array([characteristic.crossing_is_dutch_roll(a) for a in at_root.real], dtype=bool)
        roots[usable[good]] = root[good]
        for k in np.flatnonzero(good):
            slopes[usable[k]] = _mu_per_deg(at_root[k], 1j * math.sqrt(at_root[k, 2].real / at_root[k, 0].real))

    def real(a_deg):
        return float(family.model.dutch_roll(None, J=family.jacobian(math.radians(a_deg))).real)

    for k in np.flatnonzero(np.isnan(roots)):
        i = brackets[k]
        roots[k] = brentq(real, grid[i], grid[i + 1], xtol=ONSET_XTOL_DEG, rtol=4 * np.finfo(float).eps)
    return roots, slopes


def _delta_3(family: Family, alpha0_deg) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(Delta_3 (H2 of :mod:`wingrock.model.characteristic`), d Delta_3 / d alpha0 per degree, the coefficients
    a1..a4 of (H1) with their complex-step parts) of the family's lateral block at the angles ``alpha0_deg``, one
    angle at a time: the polynomial of one matrix is Python arithmetic."""
    coef = [
        characteristic.coefficients(family.jacobian(math.radians(x) + 1j * COMPLEX_STEP)[_LATERAL])
        for x in alpha0_deg.tolist()
    ]
    d3 = np.array([characteristic.hurwitz(c)[0] for c in coef])
    return d3.real, d3.imag / COMPLEX_STEP * (math.pi / 180), np.array(coef)


def _mu_per_deg(coef, lam) -> float:
    """d mu / d alpha0 (1/s per deg, mu = 2 Re lambda) of the root ``lam`` of (H1) whose coefficients (with their
    complex steps in alpha0, rad) are ``coef``: by implicit differentiation of det(lambda I - A(alpha0)) = 0,

        d lambda / d alpha0 = -(a1' lambda^3 + a2' lambda^2 + a3' lambda + a4') / (4 lambda^3 + 3 a1 lambda^2
                              + 2 a2 lambda + a3),   a_k' = Im a_k(alpha0 + i h) / h."""
    a1, a2, a3, a4 = (complex(c).real for c in coef)
    d1, d2, d3, d4 = (complex(c).imag / COMPLEX_STEP for c in coef)
    dlam = -(((d1 * lam + d2) * lam + d3) * lam + d4) / (((4 * lam + 3 * a1) * lam + 2 * a2) * lam + a3)
    return 2 * dlam.real * (math.pi / 180)


def _onset_mu_per_deg(family: Family, onset_deg: float) -> float:
    """d mu / d alpha0 (1/s per deg) at the crossing ``onset_deg`` by :func:`_mu_per_deg`, the Dutch roll by the
    eigenvalues."""
    J = family.jacobian(math.radians(onset_deg) + 1j * COMPLEX_STEP)
    lam = complex(family.model.dutch_roll(None, J=J.real))
    return _mu_per_deg(characteristic.coefficients(J[_LATERAL]), lam)


def reduction(model: ParametricModel, alpha0_deg: float, P=None, *, order: int = ORDER, tangent=None):
    """The normal form of the variant ``P`` at alpha0 on its Dutch-roll pair, A the beta amplitude, to
    ``order`` (at most the model's), or ``(NormalForm, NormalFormTangent)`` when ``tangent`` holds coefficient
    derivatives (:meth:`ParametricModel.coefficient_derivatives`). Raises
    :class:`wingrock.reduction.normal_form.ReductionError` saying why where the engine refuses (no Dutch roll there, an
    internal resonance, another unstable mode, a singular system)."""
    if order > model.order:
        raise ValueError(f"order {order} exceeds the model's {model.order}")
    P = model.nominal if P is None else np.asarray(P, dtype=float)
    keep = model._orders.get(order)
    keep = np.flatnonzero(model.exponents.sum(axis=1) <= order) if keep is None else keep
    coefficients = model.family(P).coefficients(math.radians(alpha0_deg))
    field_ = normal_form.PolynomialField(model.exponents[keep], coefficients[keep])
    lam = model.dutch_roll(None, P, J=coefficients[model._linear_rows].T)
    if not np.isfinite(lam):
        raise normal_form.ReductionError(f"no Dutch roll at {alpha0_deg:g} deg (no oscillatory lateral pair)")
    try:
        if tangent is None:
            return normal_form.hopf_normal_form(field_, order=order, index=_BETA, omega_guess=float(lam.imag))
        return normal_form.hopf_normal_form_tangent(
            field_, tangent[:, keep], order=order, index=_BETA, omega_guess=float(lam.imag)
        )
    except np.linalg.LinAlgError as err:
        raise normal_form.ReductionError(f"a singular homological system at {alpha0_deg:g} deg ({err})") from None


def try_reduction(model: ParametricModel, alpha0_deg: float, P=None, order: int = ORDER, tangent=None):
    """:func:`reduction` as ``(result, None)``, or ``(None, reason)`` where the engine refuses (the message of its
    :class:`wingrock.reduction.normal_form.ReductionError`)."""
    try:
        return reduction(model, alpha0_deg, P, order=order, tangent=tangent), None
    except normal_form.ReductionError as err:
        return None, str(err)


@dataclass
class Variant:
    """What a parameter study keeps of one variant (one vector of the data file's numbers)."""

    regime: str
    onset_deg: float | None
    p1: float | None  # exact third order at the onset (the first Lyapunov coefficient's p1)
    mu_per_deg: float | None  # d mu / d alpha0 at the onset (1/s per deg), mu = 2 Re lambda_DR
    beta_amp: float | None  # fifth-order beta amplitude (rad) at the limit-cycle angle: 0 where the trim
    # is stable there (mu < 0), None where mu > 0 without a stable cycle
    phi_amp: float | None
    theta_mean: float | None
    lateral_freq: float | None
    refused: str | None = None  # where and why the reduction engine refused

    def to_dict(self) -> dict:
        return dict(self.__dict__)


def evaluate(
    model: ParametricModel,
    P=None,
    *,
    limit_cycle_deg: float | None = None,
    fifth: bool = True,
    scan: Onsets | None = None,
) -> Variant:
    """Onset, regime, p1 at the onset and (``fifth``) the fifth-order limit cycle at ``limit_cycle_deg``
    for the numbers ``P`` (default: nominal). The regime is :func:`wingrock.model.regime.classify`'s on the scan
    (``scan``: :func:`onsets` of ``P``, computed when not given), with mu = 2 Re lambda_DR (the exact
    theory's) and the exact p1; d mu / d alpha0 at the onset is exact too, by implicit differentiation of the
    characteristic polynomial (:func:`_mu_per_deg`: the scan's where its refinement gave it)."""
    from wingrock.model import regime

    P = model.nominal if P is None else np.asarray(P, dtype=float)
    scan = onsets(model, P) if scan is None else scan
    onset = regime.first_up(scan.crossings)
    p1 = slope = None
    refused = None
    if onset is not None:
        nf, why = try_reduction(model, onset, P, 3)
        if nf is None:
            refused = f"at the onset {onset:.4f} deg: {why}"
        else:
            p1 = nf.p1
        first = next(i for i, c in enumerate(scan.crossings) if c["direction"] == "up")
        slope = scan.mu_per_deg[first] if first < len(scan.mu_per_deg) else None
        slope = _onset_mu_per_deg(model.family(P), onset) if slope is None else slope
    found = regime.classify(
        scan.grid_deg,
        scan.dutch_roll_real,
        scan.crossings,
        scan.crossings,
        p1,
        model.validity,
    )
    cycle = {"beta_amp": None, "phi_amp": None, "theta_mean": None, "lateral_freq": None}
    if fifth and limit_cycle_deg is not None:
        nf, why = try_reduction(model, limit_cycle_deg, P, 5)
        if nf is None:
            refused = refused or f"at {limit_cycle_deg:g} deg: {why}"
        else:
            A = nf.steady_amplitude()
            if A is not None:
                amp = nf.half_peak_to_peak(A, (_BETA, _PHI))
                cycle = {
                    "beta_amp": float(amp[0]),
                    "phi_amp": float(amp[1]),
                    "theta_mean": float(nf.harmonics(A)[_THETA, 0].real),
                    "lateral_freq": float(nf.frequency(A)),
                }
            elif nf.mu < 0:  # the trim is stable there: disturbances decay, the motion has no amplitude
                cycle = {"beta_amp": 0.0, "phi_amp": 0.0, "theta_mean": 0.0, "lateral_freq": None}
    onset = found["onset_deg"]
    return Variant(
        found["regime"],
        onset,
        p1 if onset is not None else None,
        slope if onset is not None else None,
        **cycle,
        refused=refused,
    )


def sensitivities(model: ParametricModel, P=None, *, limit_cycle_deg: float | None = None) -> dict:
    """Exact derivatives of the onset (deg), of p1 at the onset and of the fifth-order beta amplitude at
    ``limit_cycle_deg`` with respect to every number: {"onset_deg": (numbers,), "p1": ..., "beta_amp": ...}
    (None where the quantity does not exist), plus the values themselves under "values".

    The onset by the implicit-function theorem on Re lambda_DR(alpha0, P) = 0; p1 = p1(alpha0*(P), P) by the
    normal form's tangent and the chain rule; the amplitude at fixed alpha0 by the normal form's tangent.
    Without an onset, "margin" is the derivative of the largest Re lambda_DR over the validity range (at the
    alpha0 where it is largest, which does not move to first order): how much nearer the Dutch roll comes to
    instability, the onset's stand-in; with its value and angle under "values"."""
    from scipy.optimize import minimize_scalar

    from wingrock.model import regime

    P = model.nominal if P is None else np.asarray(P, dtype=float)
    out = {"values": {}, "onset_deg": None, "p1": None, "beta_amp": None, "margin": None}
    scan = onsets(model, P)
    onset = regime.first_up(scan.crossings)
    if onset is None and np.isfinite(scan.dutch_roll_real).any():
        i = int(np.nanargmax(scan.dutch_roll_real))
        lo, hi = scan.grid_deg[max(i - 1, 0)], scan.grid_deg[min(i + 1, len(scan.grid_deg) - 1)]
        best = minimize_scalar(
            lambda a: -float(model.dutch_roll(math.radians(a), P).real),
            bounds=(lo, hi),
            method="bounded",
            options={"xatol": 1e-9},
        )
        where = float(best.x) if -best.fun >= scan.dutch_roll_real[i] else float(scan.grid_deg[i])
        lam, dlam, _ = model.dutch_roll_derivatives(math.radians(where), P)
        out["margin"] = dlam.real
        out["values"].update(margin=lam.real, margin_deg=where)
    if onset is not None:
        lam, dlam, dlam_da = model.dutch_roll_derivatives(math.radians(onset), P)
        donset_rad = -dlam.real / dlam_da.real
        out["onset_deg"] = np.degrees(donset_rad)
        out["values"]["onset_deg"] = onset
        dC = model.coefficient_derivatives(math.radians(onset), P)
        reduced, _ = try_reduction(model, onset, P, 3, tangent=dC)
        if reduced is not None:
            nf, tan = reduced
            dp1 = tan.dp1
            out["p1"] = dp1[:-1] + dp1[-1] * donset_rad
            out["values"]["p1"] = nf.p1
    if limit_cycle_deg is not None:
        dC = model.coefficient_derivatives(math.radians(limit_cycle_deg), P, alpha0=False)
        reduced, _ = try_reduction(model, limit_cycle_deg, P, 5, tangent=dC)
        if reduced is not None:
            nf, tan = reduced
            A = nf.steady_amplitude()
            if A is not None:
                dA = tan.dsteady_amplitude(nf)
                out["beta_amp"] = tan.dhalf_peak_to_peak(nf, A, dA)[:, _BETA]
                out["values"]["beta_amp"] = float(nf.half_peak_to_peak(A)[_BETA])
    return out
