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
(:mod:`wingrock.reduction.normal_form`), and their exact derivatives with respect to every number:

    d alpha0*/d P = -(d Re lambda/d P) / (d Re lambda/d alpha0)      (implicit-function theorem)
    d lambda      = v_l^H dA v_r / (v_l^H v_r)                        (eigenvalue perturbation)

and, for p1 at the Hopf point and the amplitude at a fixed alpha0, the tangent of the normal-form reduction
(:func:`wingrock.reduction.normal_form.hopf_normal_form_tangent`) with the chain rule through alpha0*(P).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from wingrock.inputs.aircraft import MODEL_SCALARS, Aircraft
from wingrock.model.regime import N_SCAN
from wingrock.model.states import LATERAL_Y_INDEX, Y_NAMES
from wingrock.reduction import normal_form

__all__ = [
    "ORDER",
    "ONSET_XTOL_DEG",
    "COMPLEX_STEP",
    "eq8_frequencies_squared",
    "ParametricModel",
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
_BETA, _PHI, _THETA = (Y_NAMES.index(n) for n in ("beta", "phi", "theta"))
#: The monomials of omega x I omega in the rows of (L, M, N).
_GYRO = ((0, "pq"), (0, "qr"), (1, "pr"), (1, "rr"), (1, "pp"), (2, "pq"), (2, "qr"))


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
        namespace = {"sin": np.sin, "cos": np.cos, "tan": np.tan, "sqrt": np.sqrt, "exp": np.exp}
        exec(compile(data["source"], "<wingrock.model.parametric entries>", "exec"), namespace)  # noqa: S102 - our code
        self._entries = namespace["entries"]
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
        # omega x I omega, I = [[Ixx, 0, -Ixz], [0, Iyy, 0], [-Ixz, 0, Izz]]
        inertia_terms = {
            "pq0": -Ixz,
            "qr0": Izz - Iyy,
            "pr1": Ixx - Izz,
            "rr1": -Ixz,
            "pp1": Ixz,
            "pq2": Iyy - Ixx,
            "qr2": Ixz,
        }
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
        lam = np.linalg.eigvals(J[..., LATERAL_Y_INDEX, :][..., :, LATERAL_Y_INDEX])
        imag = np.where(lam.imag > 1e-9, lam.imag, -np.inf)
        best = np.argmax(imag, axis=-1)
        out = np.take_along_axis(lam, best[..., None], axis=-1)[..., 0]
        return np.where(np.isfinite(np.max(imag, axis=-1)), out, np.nan + 0j)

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


@dataclass
class Onsets:
    """The linear scan of one variant and its Dutch-roll crossings (deg); ``dutch_roll_real`` is nan where the
    lateral block has no oscillatory pair or Eq. 8 has omega1^2 <= 0 or Omega^2 <= 0."""

    grid_deg: np.ndarray
    dutch_roll_real: np.ndarray
    crossings: list[dict] = field(default_factory=list)


def onsets(model: ParametricModel, P=None, n_scan: int = N_SCAN) -> Onsets | list[Onsets]:
    """Every sign change of Re(lambda_DR) in the validity range: a scan of ``n_scan`` points brackets it
    and brentq refines it to :data:`ONSET_XTOL_DEG` (the scan of :func:`wingrock.model.linear.crossings`). For a 2-D
    ``P`` (variants, numbers) the scans of all variants are one array computation, and a list is returned."""
    from scipy.optimize import brentq

    P = model.nominal if P is None else np.asarray(P, dtype=float)
    grid = np.linspace(*model.validity, n_scan)
    a = np.radians(grid) if P.ndim == 1 else np.radians(grid)[None, :]
    Pg = P if P.ndim == 1 else P[:, None, :]
    real = model.dutch_roll_real(a, Pg)

    def refine(row, values):
        def f(a_deg):
            return float(model.dutch_roll(math.radians(a_deg), row).real)

        found = []
        for lo, hi, fa, fb in zip(grid, grid[1:], values, values[1:]):
            if np.isfinite(fa) and np.isfinite(fb) and (fa < 0 <= fb or fa >= 0 > fb):
                found.append(
                    {
                        "alpha0_deg": float(brentq(f, lo, hi, xtol=ONSET_XTOL_DEG, rtol=4 * np.finfo(float).eps)),
                        "direction": "up" if fa < 0 else "down",
                    }
                )
        return Onsets(grid, values, found)

    if P.ndim == 1:
        return refine(P, real)
    return [refine(row, values) for row, values in zip(P, real)]


def reduction(model: ParametricModel, alpha0_deg: float, P=None, *, order: int = ORDER, tangent=None):
    """The normal form of the variant ``P`` at alpha0 on its Dutch-roll pair, A the beta amplitude, to
    ``order`` (at most the model's), or ``(NormalForm, NormalFormTangent)`` when ``tangent`` holds coefficient
    derivatives (:meth:`ParametricModel.coefficient_derivatives`). Raises
    :class:`wingrock.reduction.normal_form.ReductionError` saying why where the engine refuses (no Dutch roll there, an
    internal resonance, another unstable mode, a singular system)."""
    if order > model.order:
        raise ValueError(f"order {order} exceeds the model's {model.order}")
    P = model.nominal if P is None else np.asarray(P, dtype=float)
    keep = np.flatnonzero(model.exponents.sum(axis=1) <= order)
    coefficients = model.coefficients(math.radians(alpha0_deg), P, monomials=keep)
    field_ = normal_form.PolynomialField(model.exponents[keep], coefficients)
    linear = np.searchsorted(keep, np.searchsorted(model._keep, model._linear))
    lam = model.dutch_roll(None, P, J=np.swapaxes(coefficients[linear], -1, -2))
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
    theory's) and the exact p1."""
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
        h = 1e-6
        below, above = model.dutch_roll(np.radians([onset - h, onset + h]), P).real
        slope = float(2 * (above - below) / (2 * h))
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
