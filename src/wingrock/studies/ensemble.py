"""The ensemble of readings of a garbled data file: every combination of its declared candidates.

A data file's ``[candidates]`` section (:func:`wingrock.inputs.aircraft.candidates`) lists, per garbled term id, each
candidate reading of its glyphs; a member of the ensemble picks one per id. One
:class:`~wingrock.model.parametric.ParametricModel` is derived for the union of every candidate's terms, and a member is
the union with the coefficients of the terms it does not have set to zero, so no member needs sympy.

The linear results (the onset, the sign of Re lambda_DR at the stated stable and wing-rock angles) depend only
on the linear terms (state degree at most one; a0 is a parameter, not a state), so the members fall into
*linear classes*, one per distinct choice of the linear terms. Each class is scanned once, vectorised over
classes: the Jacobian is linear in the term coefficients (the scalars are shared by every member), so it is a
fixed matrix plus a basis matrix per linear term, J(alpha0) = J_0(alpha0) + sum_k C_k D_k(alpha0), and the
Dutch-roll eigenvalues on the 81-point scan of :func:`wingrock.model.parametric.onsets` follow for thousands of
classes at once. Only the members of the classes that pass the linear criteria get the nonlinear evaluation
(:func:`wingrock.model.parametric.evaluate`: exact onset, p1, regime, fifth-order cycle at the limit-cycle angle) and
the fifth-order cycle at the wing-rock angle.

A member is *consistent* with the paper when its onset lies within ``onset_tolerance_deg`` of the stated onset,
it is stable at the stated stable angle (Re lambda_DR < 0) and shows wing rock at the stated wing-rock angle
(Re lambda_DR > 0 and a stable fifth-order limit cycle).
"""

from __future__ import annotations

import math

import numpy as np

from wingrock.inputs.aircraft import SYMBOLS, Candidates
from wingrock.model import characteristic, parametric
from wingrock.model.parametric import ParametricModel
from wingrock.model.regime import N_SCAN
from wingrock.model.states import LATERAL_Y_INDEX, Y_NAMES

__all__ = [
    "RESULTS",
    "CRITERIA",
    "criteria",
    "Ensemble",
    "scan_classes",
    "evaluate_members",
    "variance_shares",
    "one_at_a_time",
    "members_to_evaluate",
    "summarise",
]

#: The nonlinear results of a member, with what they are.
RESULTS = {
    "onset_deg": "onset (deg)",
    "p1": "p1 at the Hopf point",
    "beta_amp": "beta amplitude at the limit-cycle angle (rad)",
    "phi_amp": "roll amplitude at the limit-cycle angle (rad)",
    "theta_mean": "pitch offset at the limit-cycle angle (rad)",
}
#: The default consistency criteria (config key ``ensemble``, whose values in config/config.yaml restate these):
#: ``stated`` takes the data file's [stated] value.
#: ``amplitudes_deg`` is the angle of the amplitudes, the [stated] limit-cycle angle by default.
CRITERIA = {
    "onset_tolerance_deg": 0.05,
    "onset_deg": "stated",
    "stable_deg": "stated",
    "wing_rock_deg": "stated",
    "amplitudes_deg": "stated",
}
#: The [stated] field and the criteria key of each configured one.
_STATED_KEY = {"amplitudes_deg": "limit_cycle_deg"}
_STATES = tuple(s for s in SYMBOLS if s != "a0")
_REFINE_XTOL_DEG = 1e-8
#: The entries of the polynomial route at a scan point, as positions in the flattened Jacobian (6 x 6): the
#: lateral block row-major (:data:`wingrock.model.states.LATERAL_Y_INDEX`), then dq'/dtheta (minus Omega^2 of
#: Eq. 8) at :data:`_PITCH`.
_ENTRIES = np.array(
    [6 * i + j for i in LATERAL_Y_INDEX for j in LATERAL_Y_INDEX] + [6 * Y_NAMES.index("q") + Y_NAMES.index("theta")]
)
_PITCH = 16
#: Classes per vectorised step of :func:`scan_classes` by route: the polynomial route's arrays are a few entries
#: per scan point, so it takes larger steps (fewer calls, the same memory as the eigenvalue route's Jacobians).
_BATCH = {"polynomial": 8192, "eigenvalues": 2048}
#: Onsets the polynomial route refines together (:func:`_refine_hurwitz`): enough that the calls' overhead is
#: small against their work, few enough that the complex-step Jacobians of the model stay a few tens of MB.
_REFINE_ROWS = 8192


def criteria(configured: dict, stated: dict) -> dict:
    """The consistency criteria (onset_tolerance_deg, onset_deg, stable_deg, wing_rock_deg and limit_cycle_deg,
    the angle of the amplitudes): each ``stated`` entry replaced by the data file's [stated] value. Raises
    ValueError naming the entry when the file does not state it."""
    out = {}
    for key, value in {**CRITERIA, **(configured or {})}.items():
        if key not in CRITERIA:
            continue
        field = _STATED_KEY.get(key, key)
        if value == "stated":
            if field not in stated:
                raise ValueError(f"ensemble.{key} is 'stated', but the data file's [stated] section has no {field}")
            value = stated[field]
        out[field] = float(value)
    return out


class Ensemble:
    """Members of a declared ensemble as parameter vectors of the union's model.

    ``choices`` arrays hold one candidate index per id (columns in ``cands.ids`` order); a member's index is
    the mixed-radix number of its choices (the first id most significant, :func:`numpy.ravel_multi_index`)."""

    def __init__(self, cands: Candidates, model: ParametricModel | None = None):
        self.cands = cands
        self.model = model
        self.ids = list(cands.ids)
        self.counts = cands.counts
        self.size = cands.size
        union = cands.union
        names = union.term_names()
        self._param = {t.line: names[m][i] for m, terms in union.moments.items() for i, t in enumerate(terms)}
        self._linear_line = {
            t.line: sum(t.powers.get(s, 0) for s in _STATES) <= 1 for terms in union.moments.values() for t in terms
        }
        # each candidate's own lines, and its linear signature (the linear lines with their coefficients)
        self._lines = [[[t[3] for t in c.terms] for c in cands.candidates[i]] for i in self.ids]
        self.linear_class = []  # per id: the class of each candidate
        self.class_counts = []
        self._class_rep = []  # per id: a candidate of each class
        for i in self.ids:
            signatures, cls, reps = {}, [], []
            for k, c in enumerate(cands.candidates[i]):
                key = tuple(sorted((m, coef, mono) for m, coef, mono, line in c.terms if self._linear_line[line]))
                if key not in signatures:
                    signatures[key] = len(signatures)
                    reps.append(k)
                cls.append(signatures[key])
            self.linear_class.append(np.array(cls))
            self.class_counts.append(len(signatures))
            self._class_rep.append(np.array(reps))
        self.n_classes = math.prod(self.class_counts)
        if model is not None:
            self._tables()

    def _tables(self):
        m = self.model
        shared = set(self.cands.shared)
        base = m.nominal.copy()
        for line, name in self._param.items():
            if line not in shared:
                base[m.index[name]] = 0.0
        self.base = base
        self._add = []
        for j, i in enumerate(self.ids):
            table = np.zeros((self.counts[j], len(m.names)))
            for k, c in enumerate(self.cands.candidates[i]):
                for _, coef, _, line in c.terms:
                    table[k, m.index[self._param[line]]] += coef
            self._add.append(table)
        self.linear_terms = np.array(
            sorted(m.index[self._param[line]] for line, lin in self._linear_line.items() if lin and line not in shared)
        )

    # -- members ---------------------------------------------------------------------------------------------

    def choices(self, members) -> np.ndarray:
        """Candidate indices (members, ids) of member indices."""
        return np.stack(np.unravel_index(np.asarray(members, dtype=np.int64), self.counts), axis=-1)

    def members(self, choices) -> np.ndarray:
        return np.ravel_multi_index(tuple(np.asarray(choices).T), self.counts)

    def labels(self, choices) -> list[str]:
        """The picked labels of each member, space separated."""
        return [
            " ".join(self.cands.candidates[i][int(k)].label for i, k in zip(self.ids, row))
            for row in np.atleast_2d(choices)
        ]

    def parameters(self, choices) -> np.ndarray:
        """Parameter vectors (members, numbers) of the union's model."""
        choices = np.atleast_2d(choices)
        P = np.repeat(self.base[None, :], len(choices), axis=0)
        for j, table in enumerate(self._add):
            P += table[choices[:, j]]
        return P

    def reading(self, name: str) -> np.ndarray:
        """The choices of a named reading (R1, R2, ...)."""
        return np.array(self.cands.choice(name))

    # -- linear classes --------------------------------------------------------------------------------------

    def class_of(self, choices) -> np.ndarray:
        """The linear class index of each member."""
        choices = np.atleast_2d(choices)
        cls = np.stack([self.linear_class[j][choices[:, j]] for j in range(len(self.ids))], axis=-1)
        return np.ravel_multi_index(tuple(cls.T), self.class_counts)

    def class_choices(self, classes) -> np.ndarray:
        """A representative member (choices) of each linear class."""
        cls = np.stack(np.unravel_index(np.asarray(classes, dtype=np.int64), self.class_counts), axis=-1)
        return np.stack([self._class_rep[j][cls[:, j]] for j in range(len(self.ids))], axis=-1)

    def class_members(self, cls: int) -> np.ndarray:
        """Every member (choices) of one linear class."""
        c = np.unravel_index(int(cls), self.class_counts)
        options = [np.flatnonzero(self.linear_class[j] == c[j]) for j in range(len(self.ids))]
        grid = np.meshgrid(*options, indexing="ij")
        return np.stack([g.ravel() for g in grid], axis=-1)

    def class_sizes(self) -> np.ndarray:
        """Members per linear class, shape (n_classes,)."""
        per = [np.bincount(self.linear_class[j], minlength=self.class_counts[j]) for j in range(len(self.ids))]
        out = per[0]
        for p in per[1:]:
            out = np.multiply.outer(out, p)
        return np.asarray(out).ravel()


# -- the linear scan -------------------------------------------------------------------------------------------


class _Linear:
    """J(alpha0) = J_0 + sum_k C_k D_k on a set of angles, for the linear terms of an ensemble, and the entries of
    the characteristic-polynomial route (:data:`_ENTRIES`: the lateral block and dq'/dtheta) per linear class as
    a base plus one table row per id: a class picks one candidate per id, and the linear terms of the
    candidates of different ids add, so the entries a class adds to the base are the sum of what its choice of
    each id adds (an id of one linear class is in the base)."""

    def __init__(self, ens: Ensemble, alpha0_rad):
        m = ens.model
        a = np.asarray(alpha0_rad, dtype=float)
        P0 = ens.base.copy()
        P0[ens.linear_terms] = 0.0
        self.terms = ens.linear_terms
        E = np.repeat(P0[None, :], len(self.terms) + 1, axis=0)
        E[np.arange(1, len(self.terms) + 1), self.terms] += 1.0
        J = m.jacobian(a[..., None], E)  # (..., K + 1, 6, 6)
        self.J0 = J[..., 0, :, :]  # the linear terms of the candidates at zero
        self.D = J[..., 1:, :, :] - J[..., :1, :, :]  # one per linear term, at coefficient 1
        D = self.D.reshape(self.D.shape[:-2] + (36,))[..., _ENTRIES]  # (angles, K, entries)
        self.varying = np.flatnonzero(np.any(D != 0, axis=(0, 1)))  # the entries that depend on the choices
        D = D[..., self.varying]
        self.base = np.ascontiguousarray(self.J0.reshape(self.J0.shape[:-2] + (36,))[..., _ENTRIES])
        # per id, what each of its linear classes adds (class, angles, varying), from its representative
        tables = []
        for j in range(len(ens.ids)):
            C = ens._add[j][ens._class_rep[j]][:, self.terms]
            added = np.einsum("ck,akv->cav", C, D)
            if len(added) == 1:
                self.base[..., self.varying] += added[0]
            else:
                tables.append((j, added))
        self._ids = np.array([j for j, _ in tables], dtype=np.int64)
        self._offsets = np.cumsum([0] + [len(t) for _, t in tables])[:-1].astype(np.int64)
        width = len(a) * len(self.varying)
        self.tables = np.concatenate([t.reshape(len(t), width) for _, t in tables] or [np.zeros((0, width))])
        gV = m.nominal[m.index["g"]] / m.nominal[m.index["V"]]
        self._beta_weights = np.stack([gV * np.cos(a), np.sin(a), np.cos(a)], axis=-1)
        self._class_counts = ens.class_counts

    def jacobian(self, C):
        """(members, ..., 6, 6) for the linear coefficients C (members, K) (angles as given to the constructor)."""
        return self.J0[None] + np.einsum("mk,...kij->m...ij", C, self.D)

    def rows(self, classes) -> np.ndarray:
        """The table rows (classes, ids of more than one linear class) of linear classes."""
        choice = np.unravel_index(np.asarray(classes, dtype=np.int64), self._class_counts)
        out = np.empty((len(classes), len(self._ids)), dtype=np.int64)
        for t, j in enumerate(self._ids):
            out[:, t] = self._offsets[t] + choice[j]
        return out

    def coefficients(self, rows) -> tuple[np.ndarray, np.ndarray]:
        """(a1..a4 of (H1) (classes, angles, 4), whether Eq. 8 has a Dutch roll (classes, angles)) of the classes of
        table ``rows`` (:meth:`rows`), by :func:`wingrock.numerics.quartic.class_coefficients`."""
        from wingrock.numerics import quartic  # numba: only where the polynomial route runs

        coef = np.empty((len(rows), len(self.base), 4))
        dutch_roll = np.empty((len(rows), len(self.base)), dtype=bool)
        quartic.class_coefficients(
            self.base, self.tables, rows, self.varying, _PITCH, self._beta_weights, coef, dutch_roll
        )
        return coef, dutch_roll

    def lateral(self, rows, angles) -> tuple[np.ndarray, np.ndarray]:
        """(the lateral blocks (..., 4, 4), dq'/dtheta (...)) of the classes of table rows ``rows`` (..., ids)
        (:meth:`rows`) at the angles of indices ``angles`` (...), broadcast against each other; summed as
        :meth:`coefficients` sums them, so that the blocks are the ones whose coefficients it gives."""
        rows, angles = np.asarray(rows), np.asarray(angles)
        shape = np.broadcast_shapes(rows.shape[:-1], angles.shape)
        out = np.array(np.broadcast_to(self.base[angles], shape + self.base.shape[-1:]))
        tables = self.tables.reshape(len(self.tables), len(self.base), len(self.varying))
        added = np.zeros(shape + (len(self.varying),))
        for t in range(rows.shape[-1]):
            added += tables[rows[..., t], angles]
        out[..., self.varying] += added
        return out[..., :_PITCH].reshape(shape + (4, 4)), out[..., _PITCH]


def scan_classes(ens: Ensemble, classes, crit: dict, batch: int | None = None, *, route: str = "polynomial") -> dict:
    """The linear scan of each linear class (its representative member): the first up-crossing of Re lambda_DR in
    the validity range (the onset, nan where none), the number of crossings, Re lambda_DR at the stable and
    wing-rock angles, and whether the class passes the linear criteria.

    ``route="polynomial"``: the signs of Re lambda_DR on the scan from the characteristic polynomial, its
    coefficients summed point by point from the tables of :class:`_Linear` (:meth:`_Linear.coefficients`) and
    the sign from them (:func:`wingrock.numerics.quartic.dutch_roll_sign`, the eigenvalues where it cannot
    decide), the onset as the root of the Hurwitz determinant Delta_3 (:func:`_refine_hurwitz`, for the onsets
    of several batches at once, :data:`_REFINE_ROWS`) and Re lambda_DR at the stable and wing-rock angles as the
    root of the polynomial's Dutch-roll factor (:func:`_dutch_roll_real`); ``route="eigenvalues"``: the
    Dutch-roll eigenvalues of the full Jacobians at every scan point and the onset as the root of Re lambda_DR
    (refined to 1e-8 deg), the check. Both give the same crossings; Re lambda_DR at the two angles agrees to
    rounding (the root of the polynomial of the same lateral blocks, their terms summed in another order,
    polished to the rounding of its coefficients). ``batch``: classes per vectorised step, :data:`_BATCH` of the
    route by default."""
    if route not in _BATCH:
        raise ValueError(f"route must be 'polynomial' or 'eigenvalues', not {route!r}")
    batch = _BATCH[route] if batch is None else batch
    m = ens.model
    classes = np.asarray(classes, dtype=np.int64)
    grid = np.linspace(*m.validity, N_SCAN)
    angles = np.radians(np.concatenate([grid, [crit["stable_deg"], crit["wing_rock_deg"]]]))
    if route == "polynomial":
        lin, at = _Linear(ens, angles[:N_SCAN]), _Linear(ens, angles[N_SCAN:])
    else:
        lin = at = _Linear(ens, angles)
    out = {k: np.full(len(classes), np.nan) for k in ("onset_deg", "re_stable", "re_wing_rock")}
    out["crossings"] = np.zeros(len(classes), dtype=int)
    pending = []  # the polynomial route's brackets of the onsets, refined together (_REFINE_ROWS)

    def refine():
        where, *brackets = (np.concatenate(x) for x in zip(*pending))
        out["onset_deg"][where] = _refine_hurwitz(m, *brackets)
        pending.clear()

    for s in range(0, len(classes), batch):
        sl = slice(s, s + batch)
        if route == "eigenvalues":
            P = ens.parameters(ens.class_choices(classes[sl]))
            real = m.dutch_roll_real(angles[None, :], m.nominal, at.jacobian(P[:, lin.terms]))
            r = real[:, :N_SCAN]
        else:
            picks = lin.rows(classes[sl])  # the same rows of either angles' tables
            real = _dutch_roll_real(m, at, picks)
            coef, dutch_roll = lin.coefficients(picks)
            r, decided = _decide(m, m.nominal, coef, dutch_roll, lambda i, a, picks=picks: lin.lateral(picks[i], a)[0])
        out["re_stable"][sl], out["re_wing_rock"][sl] = real[:, -2], real[:, -1]
        fa, fb = r[:, :-1], r[:, 1:]
        ok = np.isfinite(fa) & np.isfinite(fb)
        up = ok & (fa < 0) & (fb >= 0)
        down = ok & (fa >= 0) & (fb < 0)
        out["crossings"][sl] = (up | down).sum(axis=1)
        has = up.any(axis=1)
        first = np.argmax(up, axis=1)
        rows = np.flatnonzero(has)
        if not len(rows):
            continue
        lo, hi = grid[first[rows]], grid[first[rows] + 1]
        if route == "eigenvalues":
            out["onset_deg"][s + rows] = _refine(m, P[rows], lo, hi)
        else:
            P = ens.parameters(ens.class_choices(classes[s + rows]))
            ends = (rows, first[rows]), (rows, first[rows] + 1)
            start = _interpolated_roots(grid, coef[rows], first[rows])
            pending.append(
                (s + rows, P, lo, hi, coef[ends[0]], coef[ends[1]], decided[ends[0]] & decided[ends[1]], start)
            )
            if sum(len(x[0]) for x in pending) >= _REFINE_ROWS:
                refine()
    if pending:
        refine()
    out["linear_consistent"] = (
        (np.abs(out["onset_deg"] - crit["onset_deg"]) <= crit["onset_tolerance_deg"] + 1e-6)
        & (out["re_stable"] < 0)
        & (out["re_wing_rock"] > 0)
    )
    return out


def _dutch_roll_real(model, lin: _Linear, rows) -> np.ndarray:
    """Re lambda_DR (classes, angles of ``lin``) of the classes of table rows ``rows`` where Eq. 8 has a Dutch
    roll, nan elsewhere (as :meth:`~wingrock.model.parametric.ParametricModel.dutch_roll_real`): the root of the
    Dutch-roll factor of their characteristic polynomials (:func:`wingrock.numerics.quartic.dutch_roll_real`),
    the Dutch-roll eigenvalues of their lateral blocks where it does not decide."""
    from wingrock.numerics import quartic  # numba: only where the polynomial route runs

    coef, dutch_roll = lin.coefficients(rows)
    real, decided = quartic.dutch_roll_real(coef)
    rest = np.nonzero(dutch_roll & ~decided)
    if len(rest[0]):
        blocks = lin.lateral(rows[rest[0]], rest[1])[0]
        real[rest] = model.dutch_roll(None, model.nominal, J=_as_full(blocks)).real
    return np.where(dutch_roll, real, np.nan)


def _dutch_roll_signs(model, alpha0_rad, A, pitch, P=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(the sign of Re lambda_DR, +1 for Re >= 0, -1 below, nan without a Dutch roll (as
    :meth:`~wingrock.model.parametric.ParametricModel.dutch_roll_real`), the coefficients of (H1), whether the
    polynomial decided) at the angles ``alpha0_rad`` (scan points,) for lateral blocks ``A`` (rows, scan points,
    4, 4) and dq'/dtheta ``pitch`` (rows, scan points), as :func:`_decide`. ``P``: the scalars (g, V) of Eq. 8,
    the model's nominal ones by default."""
    P = model.nominal if P is None else P
    w2, W2 = parametric.eq8_frequencies_squared(alpha0_rad, P, model.index, A[..., 0], pitch)
    coef = characteristic.coefficients(A)
    sign, decided = _decide(model, P, coef, (w2 > 0) & (W2 > 0), lambda *where: A[where])
    return sign, coef, decided


def _decide(model, P, coef, dutch_roll, blocks) -> tuple[np.ndarray, np.ndarray]:
    """(the sign of Re lambda_DR as :func:`_dutch_roll_signs`, whether the polynomial decided) from the coefficients
    ``coef`` (..., 4) of (H1) where Eq. 8 has a Dutch roll (``dutch_roll``, nan elsewhere):
    :func:`wingrock.numerics.quartic.dutch_roll_sign`, and the Dutch-roll eigenvalues of the lateral blocks
    ``blocks(*where)`` (the points of the indices ``where``, (points, 4, 4)) where it does not decide."""
    from wingrock.numerics import quartic  # numba: only where the polynomial route runs

    sign = np.where(dutch_roll, quartic.dutch_roll_sign(coef), np.nan)
    decided = sign != 0
    if not decided.all():
        where = np.nonzero(~decided)
        lam = model.dutch_roll(None, P, J=_as_full(blocks(*where))).real
        sign[where] = np.where(np.isfinite(lam), np.where(lam >= 0, 1.0, -1.0), np.nan)
    return sign, decided


def _as_full(A, pitch=None) -> np.ndarray:
    """Lateral blocks (..., 4, 4) as Jacobians (..., 6, 6): the longitudinal rows and columns zero but for
    dq'/dtheta (``pitch`` (...), the entry Omega^2 of Eq. 8 reads) where given."""
    J = np.zeros(A.shape[:-2] + (6, 6))
    J[..., np.array(LATERAL_Y_INDEX)[:, None], np.array(LATERAL_Y_INDEX)[None, :]] = A
    if pitch is not None:
        J[..., 4, 2] = pitch
    return J


def _delta_3(model, P, alpha0_deg) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(Delta_3 (Eq. H2 of :mod:`wingrock.model.characteristic`), its slope d Delta_3 / d alpha0 per degree by a
    complex step, the coefficients a1..a4) of the lateral blocks of the rows of ``P`` at ``alpha0_deg``."""
    step = parametric.COMPLEX_STEP
    J = model.jacobian(np.radians(alpha0_deg) + 1j * step, P)
    coef = characteristic.coefficients(J[..., LATERAL_Y_INDEX, :][..., LATERAL_Y_INDEX])
    d3 = characteristic.hurwitz(coef)[0]
    return d3.real, d3.imag / step * (np.pi / 180), coef.real


def _interpolated_roots(grid, coef, first) -> np.ndarray:
    """First guesses of the roots of Delta_3 in the brackets [grid[first], grid[first + 1]] (deg) of rows of
    coefficients ``coef`` (rows, scan points, 4) of (H1) on ``grid``: the root in the bracket of the cubic through
    Delta_3 at four scan points around it (the bracket and its neighbours; the first or last four at an end of
    the scan), by Newton's method on the cubic from the regula-falsi point; nan where it leaves the bracket.
    Newton's method on Delta_3 from there (:func:`_refine_hurwitz`) needs one step fewer than from the
    regula-falsi point."""
    left = np.clip(first - 1, 0, len(grid) - 4)
    points = left[:, None] + np.arange(4)
    x = grid[points]
    f = characteristic.hurwitz(np.take_along_axis(coef, points[..., None], axis=1))[0]
    lo, hi = grid[first], grid[first + 1]
    f_lo, f_hi = f[np.arange(len(f)), first - left], f[np.arange(len(f)), first + 1 - left]
    with np.errstate(divide="ignore", invalid="ignore"):
        # Newton's divided differences: f0 + f01 (t - x0) + f012 (t - x0)(t - x1) + f0123 (t - x0)(t - x1)(t - x2)
        d1 = np.diff(f, axis=1) / np.diff(x, axis=1)
        d2 = (d1[:, 1:] - d1[:, :-1]) / (x[:, 2:] - x[:, :-2])
        d3 = (d2[:, 1] - d2[:, 0]) / (x[:, 3] - x[:, 0])
        t = hi - f_hi * (hi - lo) / (f_hi - f_lo)
        for _ in range(4):
            u0, u1, u2 = t - x[:, 0], t - x[:, 1], t - x[:, 2]
            value = f[:, 0] + u0 * (d1[:, 0] + u1 * (d2[:, 0] + u2 * d3))
            slope = d1[:, 0] + d2[:, 0] * (u0 + u1) + d3 * (u1 * u2 + u0 * u2 + u0 * u1)
            t = t - value / slope
    return np.where(np.isfinite(t) & (t > lo) & (t < hi), t, np.nan)


def _refine_hurwitz(model, P, lo, hi, coef_lo, coef_hi, decided, start=None) -> np.ndarray:
    """The onset in [lo, hi] per row of P as the root of Delta_3 (Eq. H2 of :mod:`wingrock.model.characteristic`)
    by :func:`wingrock.model.characteristic.newton` (the slope by a complex step in alpha0, from ``start`` where
    given, e.g. :func:`_interpolated_roots`) to :data:`wingrock.model.parametric.ONSET_XTOL_DEG`, where both ends
    were decided by the polynomial, Delta_3 changes sign between them and the root is the Dutch roll on the
    imaginary axis (H4); the other rows (where another factor of Delta_3 changes sign as well, as where the Dutch
    roll jumps from one complex pair to the other) as the sign change of Re lambda_DR by the eigenvalues, by
    bisection."""

    def delta_3(x, rows):
        return _delta_3(model, P[idx[rows]], x)

    f_lo, f_hi = characteristic.hurwitz(coef_lo)[0], characteristic.hurwitz(coef_hi)[0]
    usable = decided & (np.sign(f_lo) * np.sign(f_hi) < 0)
    out = np.full(len(P), np.nan)
    idx = np.flatnonzero(usable)
    if len(idx):
        root, at_root = characteristic.newton(
            delta_3,
            lo[idx],
            hi[idx],
            f_lo[idx],
            f_hi[idx],
            parametric.ONSET_XTOL_DEG,
            start=None if start is None else start[idx],
        )
        good = characteristic.crossing_is_dutch_roll(at_root)
        out[idx[good]] = root[good]
        usable[idx[~good]] = False
    if not usable.all():
        rest = np.flatnonzero(~usable)

        def real(x, rows):
            return model.dutch_roll(np.radians(x), P[rest[rows]]).real

        f_lo, f_hi = real(lo[rest], slice(None)), real(hi[rest], slice(None))
        out[rest] = characteristic.illinois(
            real, lo[rest], hi[rest], f_lo, f_hi, parametric.ONSET_XTOL_DEG, bisect=True
        )
    return out


def _refine(model, P, lo, hi, iterations: int = 60) -> np.ndarray:
    """The root of Re lambda_DR (unmasked, as the eigenvalue route of :func:`wingrock.model.parametric.onsets`) in [lo, hi] per
    row of P, by the Illinois variant of regula falsi, vectorised over the rows."""

    def f(x):
        return model.dutch_roll(np.radians(x), P).real

    a, b = lo.astype(float).copy(), hi.astype(float).copy()
    fa, fb = f(a), f(b)
    c = (a + b) / 2
    for _ in range(iterations):
        usable = np.isfinite(fa) & np.isfinite(fb) & (fb != fa)
        new = np.where(usable, b - fb * (b - a) / np.where(usable, fb - fa, 1.0), (a + b) / 2)
        fc = f(new)
        flip = np.sign(fc) != np.sign(fb)
        a, fa = np.where(flip, b, a), np.where(flip, fb, fa / 2)
        b, fb = new, fc
        done = np.max(np.abs(new - c)) < _REFINE_XTOL_DEG
        c = new
        if done:
            break
    return c


# -- the nonlinear evaluation --------------------------------------------------------------------------------------


def evaluate_members(ens: Ensemble, choices, crit: dict, progress=None) -> list[dict]:
    """The full results of each member: :func:`wingrock.model.parametric.evaluate` at the limit-cycle angle (onset,
    regime, p1, fifth-order beta and roll amplitudes, pitch offset), Re lambda_DR at the stable and wing-rock
    angles, the fifth-order cycle at the wing-rock angle, and whether the member is consistent."""
    m = ens.model
    choices = np.atleast_2d(choices)
    rows = []
    step = max(1, len(choices) // 10)
    for n, row in enumerate(choices):
        if progress and n % step == 0:
            progress("member %d of %d", n + 1, len(choices))
        P = ens.parameters(row[None])[0]
        v = parametric.evaluate(m, P, limit_cycle_deg=crit["limit_cycle_deg"])
        re_s, re_w = m.dutch_roll(np.radians([crit["stable_deg"], crit["wing_rock_deg"]]), P).real
        nf, why = parametric.try_reduction(m, crit["wing_rock_deg"], P, 5)
        cycle = None if nf is None else nf.steady_amplitude()
        wing_rock = bool(re_w > 0 and cycle is not None)
        onset_ok = v.onset_deg is not None and abs(v.onset_deg - crit["onset_deg"]) <= crit["onset_tolerance_deg"]
        rows.append(
            {
                "member": int(ens.members(row[None])[0]),
                "labels": ens.labels(row[None])[0],
                "regime": v.regime,
                "onset_deg": v.onset_deg,
                "p1": v.p1,
                "beta_amp": v.beta_amp,
                "phi_amp": v.phi_amp,
                "theta_mean": v.theta_mean,
                "re_stable": float(re_s),
                "re_wing_rock": float(re_w),
                "wing_rock_beta_amp": None if cycle is None else float(nf.half_peak_to_peak(cycle)[0]),
                "stable": bool(re_s < 0),
                "wing_rock": wing_rock,
                "onset_within": bool(onset_ok),
                "consistent": bool(onset_ok and re_s < 0 and wing_rock),
                "refused": v.refused or why,
            }
        )
    return rows


def variance_shares(ens: Ensemble, rows: list[dict], key: str) -> dict:
    """Per id: the share of the variance of ``key`` over ``rows`` explained by the id's candidate (the
    correlation ratio eta^2 = Var(E[y | candidate]) / Var(y)); None where y does not vary or is missing."""
    y = np.array([np.nan if r[key] is None else r[key] for r in rows], dtype=float)
    keep = np.isfinite(y)
    if keep.sum() < 2:
        return {i: None for i in ens.ids}
    y = y[keep]
    ch = ens.choices([r["member"] for r, k in zip(rows, keep) if k])
    total = np.sum((y - y.mean()) ** 2)
    out = {}
    for j, i in enumerate(ens.ids):
        if total == 0:
            out[i] = None
            continue
        between = 0.0
        for k in np.unique(ch[:, j]):
            sel = ch[:, j] == k
            between += sel.sum() * (y[sel].mean() - y.mean()) ** 2
        out[i] = float(between / total)
    return out


def _spread(values) -> dict | None:
    x = np.array([v for v in values if v is not None and math.isfinite(v)], dtype=float)
    if len(x) == 0:
        return None
    return {"min": float(x.min()), "median": float(np.median(x)), "max": float(x.max()), "count": int(len(x))}


def one_at_a_time(ens: Ensemble, reading: str) -> dict[str, np.ndarray]:
    """{id: choices (candidates, ids)}: each candidate of the id with the other ids as the named reading picks."""
    base = ens.reading(reading)
    out = {}
    for j, i in enumerate(ens.ids):
        ch = np.repeat(base[None, :], ens.counts[j], axis=0)
        ch[:, j] = np.arange(ens.counts[j])
        out[i] = ch
    return out


def members_to_evaluate(ens: Ensemble, scans: list[dict], default: str) -> np.ndarray:
    """The members that get the nonlinear evaluation, sorted: every member of a linear class that passes the
    linear criteria, the named readings and the one-at-a-time variants of the ``default`` reading."""
    chosen = [
        ens.members(ens.class_members(int(c)))
        for s in scans
        for c in np.asarray(s["class"])[np.asarray(s["linear_consistent"]) > 0]
    ]
    chosen += [ens.members(ens.reading(r)[None]) for r in ens.cands.picks]
    chosen += [ens.members(ch) for ch in one_at_a_time(ens, default).values()]
    return np.unique(np.concatenate(chosen)) if chosen else np.empty(0, dtype=np.int64)


def summarise(ens: Ensemble, scan: dict, rows: list[dict], default: str, readings: list[str], crit: dict) -> dict:
    """summary.json: the member counts (all, consistent, without an onset), the spreads of the results over the
    consistent members, the one-at-a-time range of each result over the candidates of each id (the others as the
    ``default`` reading picks), the variance share of each id over the consistent members, the id that moves each
    result most, and where the named readings stand. ``scan``: the merged class scan (``size`` members per
    class); ``rows``: the evaluated members (:func:`evaluate_members`)."""
    by_member = {r["member"]: r for r in rows}
    sizes = np.asarray(scan["size"], dtype=np.int64)
    consistent = [r for r in rows if r["consistent"]]
    no_onset = int(sizes[~np.isfinite(scan["onset_deg"])].sum())
    with_onset = np.isfinite(scan["onset_deg"])
    near = with_onset & (np.abs(scan["onset_deg"] - crit["onset_deg"]) <= crit["onset_tolerance_deg"])
    spreads = {k: _spread([r[k] for r in consistent]) for k in RESULTS}
    oat = {}
    for i, ch in one_at_a_time(ens, default).items():
        if len(ch) < 2:
            continue
        mine = [by_member[int(m)] for m in ens.members(ch)]
        labels = [c.label for c in ens.cands.candidates[i]]
        entry = {}
        for k in RESULTS:
            vals = [r[k] for r in mine if r[k] is not None]
            entry[k] = {
                "range": float(max(vals) - min(vals)) if len(vals) > 1 else None,
                "missing": len(mine) - len(vals),
                "values": {lb: r[k] for lb, r in zip(labels, mine)},
            }
        entry["consistent"] = [lb for lb, r in zip(labels, mine) if r["consistent"]]
        oat[i] = entry
    shares = {k: variance_shares(ens, consistent, k) for k in RESULTS}
    most = {}
    for k in RESULTS:
        ranked_oat = sorted(((e[k]["range"], i) for i, e in oat.items() if e[k]["range"] is not None), reverse=True)
        ranked_share = sorted(((v, i) for i, v in shares[k].items() if v is not None), reverse=True)
        most[k] = {
            "one_at_a_time": ranked_oat[0][1] if ranked_oat else None,
            "one_at_a_time_range": ranked_oat[0][0] if ranked_oat else None,
            "variance_share": ranked_share[0][1] if ranked_share else None,
            "share": ranked_share[0][0] if ranked_share else None,
        }
    named = {r: by_member[int(ens.members(ens.reading(r)[None])[0])] for r in readings}
    amp = [r for r in consistent if r["beta_amp"] is not None]
    extremes = {}
    if amp:
        lo, hi = min(amp, key=lambda r: r["beta_amp"]), max(amp, key=lambda r: r["beta_amp"])
        extremes = {"smallest_beta_amp": lo, "largest_beta_amp": hi}
    return {
        "source": ens.cands.source,
        "ids": ens.ids,
        "candidates": dict(zip(ens.ids, ens.counts)),
        "members": int(ens.size),
        "linear_classes": int(ens.n_classes),
        "results": RESULTS,
        "members_with_onset_within_tolerance": int(sizes[near].sum()),
        "linear_consistent_members": int(sizes[np.asarray(scan["linear_consistent"], bool)].sum()),
        "evaluated_members": len(rows),
        "consistent_members": len(consistent),
        "members_without_onset": no_onset,
        "criteria": crit,
        "spreads": spreads,
        "consistent_without_cycle_at_limit_cycle_angle": sum(r["beta_amp"] is None for r in consistent),
        "one_at_a_time": oat,
        "default_reading": default,
        "variance_shares": shares,
        "most_influential": most,
        "readings": named,
        "extremes": extremes,
    }


def member_aircraft(ens: Ensemble, member: int):
    """The aircraft of one member: the union's terms with the member's coefficients (zero for the terms of the
    candidates it does not pick), for the symbolic models (the full model's simulation)."""
    import copy

    P = ens.parameters(ens.choices([member]))[0]
    ac = copy.deepcopy(ens.cands.union)
    index = {n: i for i, n in enumerate(ens.model.names)}
    for moment, names in ac.term_names().items():
        for name, term in zip(names, ac.moments[moment]):
            term.coefficient = float(P[index[name]])
    ac.reading = f"member {member}"
    return ac


def simulate_member(ens: Ensemble, member: int, alpha0_deg: float, settings, attitude: dict) -> dict:
    """The full model's simulation of one member at alpha0 (deg) from ``attitude`` (the pipeline's
    :func:`wingrock.numerics.responses.simulate_models` settings, ``settings``: :class:`wingrock.numerics.responses.Settings`): its status
    and, where it ends on a limit cycle, the measured amplitudes, pitch offset and frequency."""
    from wingrock.model import eom
    from wingrock.numerics import codegen, responses
    from wingrock.numerics.compiled import initial_states

    ac = member_aircraft(ens, member)
    field = codegen.compile_rhs(
        eom.Y, eom.as_floats(eom.full_model(ac)), (eom.a0,), cache_dir=codegen.default_cache_dir()
    )
    y0, _ = initial_states(float(eom.Constants.of(ac).gV), alpha0_deg, attitude)
    _, result = responses.fly(field, y0, alpha0_deg, settings)
    return {"member": int(member), "alpha0_deg": alpha0_deg, **result}
