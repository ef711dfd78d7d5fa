"""A JSBSim aircraft's tables as a smooth model at one trim: the project's aircraft data file (paper's frame)
by least squares.

The linear terms are the tables' own slopes at the trim (central differences inside one table cell), so that
the fitted frame has the tables' Dutch roll and onset; least squares fits the nonlinear terms.

The reduction needs derivatives to high order, and JSBSim's tables are piecewise linear (the F-16's
breakpoints lie every 5 deg in alpha and beta). At a trim alpha0, each moment coefficient of the paper's
frame,

    C_l = L / (qbar S b),  C_m = (M - M_trim) / (qbar S c),  C_n = N / (qbar S b)

(moments about the aerodynamic reference point at the reference trim's speed, density and Mach number, the
controls and every held value of the trim, the trim's own pitching moment taken off so that the trim is an
equilibrium, as in Eq. 7), is fitted by a polynomial in the data file's symbols alpha (the deviation from
alpha0) to :data:`ALPHA_DEGREE` (total degree :data:`TOTAL_DEGREE` in alpha and beta) and beta to the odd (C_l, C_n) or even (C_m) powers of
:data:`BETA_POWERS`, plus, for each rate the moment reads (p, r, q, beta-dot, alpha-dot, non-dimensional as
in the data file), the rate times such a polynomial of the matching parity. The fit is local, one data file
per alpha0, so that its coefficients stay of the size of the aerodynamic derivatives (a polynomial in alpha0
over the whole range needs cancelling coefficients beyond the data file's plausible range, and cannot follow
the kinks of the tables in alpha anyway). Polynomials because the reduction differentiates the model at the
trim to order 15 and the data file holds polynomials; least squares over the box the motion visits
(:data:`BOX`) rather than interpolation because no polynomial matches a table's kinks, and the residuals
say how far the fit stands for the table: their largest value in bands of |beta| is reported, and
``stands_to_beta_rad`` is the largest |beta| up to which the residual stays below :data:`STANDS_FRACTION` of
the moment's range over the box.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from wingrock.jsbsim.lateral import paper_held
from wingrock.jsbsim.xml_model import AeroModel, motion_state

__all__ = [
    "VALIDITY_HALF_WIDTH_DEG",
    "ALPHA_DEGREE",
    "TOTAL_DEGREE",
    "BETA_POWERS",
    "BOX",
    "STANDS_FRACTION",
    "SI",
    "samples",
    "fit_moments",
    "write_data_file",
]

#: Highest power of the alpha deviation in every polynomial factor, and the highest total degree in
#: (alpha, beta) of a term (higher cross terms only chase the tables' kinks, with large coefficients).
ALPHA_DEGREE = 3
TOTAL_DEGREE = 5
#: Powers of beta: odd for C_l and C_n (and for the factor of an even rate in them), even for C_m.
BETA_POWERS = {"odd": (1, 3, 5), "even": (0, 2, 4)}
#: The box the fit covers: alpha deviation and |beta| (rad), the number of samples along each.
BOX = {"alpha_rad": 0.1, "beta_rad": 0.5, "alpha_points": 9, "beta_points": 21}
#: Residual (as a fraction of the moment's range over the box) up to which the fit stands for the table.
STANDS_FRACTION = 0.05
#: Half-width (deg) of the validity range of a local fit's data file around its angle.
VALIDITY_HALF_WIDTH_DEG = 0.05
#: US to SI units of the data file.
SI = {"ft": 0.3048, "slug_ft2": 1.3558179483314004, "slug_ft3": 515.3788183931961}
_MOMENTS = {"C_l": ("ROLL", "L", "b", "odd"), "C_m": ("PITCH", "M", "cbar", "even"), "C_n": ("YAW", "N", "b", "odd")}
#: The data file's non-dimensional rates: state key, length (b or cbar), parity in the lateral variables.
_RATES = {
    "p": ("p", "b", "odd"),
    "r": ("r", "b", "odd"),
    "q": ("q", "cbar", "even"),
    "betadot": ("betadot", "b", "odd"),
    "alphadot": ("alphadot", "cbar", "even"),
}
_READS = {
    "p": ("velocities/p-aero-rad_sec", "velocities/p-rad_sec"),
    "r": ("velocities/r-aero-rad_sec", "velocities/r-rad_sec"),
    "q": ("velocities/q-aero-rad_sec", "velocities/q-rad_sec"),
    "betadot": ("aero/betadot-rad_sec",),
    "alphadot": ("aero/alphadot-rad_sec",),
}
_STEP = 1e-6


def _pairs():
    return [(0, n) for n in range(ALPHA_DEGREE + 1)]


def _moment_reads(aero: AeroModel, axes) -> set[str]:
    reads, todo, seen = set(), [n for a in axes for n in aero.moments.get(a, [])], set()
    while todo:
        name = todo.pop()
        if name in seen or name not in aero.functions:
            continue
        seen.add(name)
        props = aero.functions[name].properties()
        reads |= props
        todo += [p for p in props if p in aero.functions]
    return reads


def samples(aero: AeroModel, trims: list[dict], reference: dict):
    """Each moment coefficient of the paper's frame and its slope in each rate it reads, on the box around
    the trims (one for a local fit): (a0, alpha, beta) arrays and {moment: {"static": C, rate:
    dC/d(rate, non-dimensional)}}."""
    V, rho = reference["V_fps"], reference["rho_slug_ft3"]
    qbar = 0.5 * rho * V**2
    da = np.linspace(-BOX["alpha_rad"], BOX["alpha_rad"], BOX["alpha_points"])
    db = np.linspace(-BOX["beta_rad"], BOX["beta_rad"], BOX["beta_points"])
    a0s, alphas, betas = [], [], []
    out = {m: {"static": []} for m in _MOMENTS}
    rates = {
        m: [r for r in _RATES if set(_READS[r]) & _moment_reads(aero, (ax, alt))]
        for m, (ax, alt, *_) in _MOMENTS.items()
    }
    for m in out:
        out[m].update({r: [] for r in rates[m]})
    for t in trims:
        held = paper_held(t, reference)
        A, B = np.meshgrid(t["alpha_rad"] + da, db, indexing="ij")
        base = motion_state(A, V, qbar, beta=B)
        trim_state = {**base, "alpha": t["alpha_rad"], "beta": 0.0}
        sums = aero.axis_sums(base, held)
        m_trim = aero.axis_sums(trim_state, held).get("PITCH", aero.axis_sums(trim_state, held).get("M", 0.0))
        a0s.append(np.full(A.shape, t["alpha_rad"]))
        alphas.append(A - t["alpha_rad"])
        betas.append(B)
        for m, (ax, alt, length, _) in _MOMENTS.items():
            scale = qbar * aero.metrics["S"] * aero.metrics[length]
            value = sums.get(ax, sums.get(alt, 0.0)) * np.ones(A.shape)
            if m == "C_m":
                value = value - m_trim
            out[m]["static"].append(value / scale)
            for r in rates[m]:
                key, rlength, _ = _RATES[r]
                plus, minus = aero.axis_sums({**base, key: _STEP}, held), aero.axis_sums({**base, key: -_STEP}, held)
                slope = (plus.get(ax, plus.get(alt, 0.0)) - minus.get(ax, minus.get(alt, 0.0))) / (2 * _STEP)
                # per non-dimensional rate: rate_nd = rate * length / (2 V)
                out[m][r].append(np.ones(A.shape) * slope * 2 * V / aero.metrics[rlength] / scale)
    grid = tuple(np.concatenate([x.ravel() for x in arrays]) for arrays in (a0s, alphas, betas))
    return grid, {m: {k: np.concatenate([x.ravel() for x in v]) for k, v in d.items()} for m, d in out.items()}


def _basis(a0, alpha, beta, beta_powers):
    cols, names = [], []
    for k in beta_powers:
        for m, n in _pairs():
            if n + k > TOTAL_DEGREE:
                continue
            cols.append(a0**m * alpha**n * beta**k)
            names.append((m, n, k))
    return np.stack(cols, axis=1), names


def _bands(beta, residual, scale):
    edges = np.linspace(0.0, BOX["beta_rad"], 6)
    bands, stands = [], 0.0
    for lo, hi in zip(edges[:-1], edges[1:]):
        sel = (np.abs(beta) >= lo - 1e-12) & (np.abs(beta) <= hi + 1e-12)
        worst = float(np.max(np.abs(residual[sel])))
        bands.append({"beta_from_rad": float(lo), "beta_to_rad": float(hi), "max_residual": worst})
    for band in bands:
        if band["max_residual"] > STANDS_FRACTION * scale:
            break
        stands = band["beta_to_rad"]
    return bands, stands


def _slope(aero: AeroModel, trim: dict, reference: dict, moment: str, var: str) -> float:
    """d C / d var of a moment coefficient of the paper's frame at the trim (central difference inside one
    table cell)."""
    V, rho = reference["V_fps"], reference["rho_slug_ft3"]
    qbar = 0.5 * rho * V**2
    held = paper_held(trim, reference)
    ax, alt, length, _ = _MOMENTS[moment]
    base = motion_state(trim["alpha_rad"], V, qbar)
    plus, minus = dict(base), dict(base)
    plus[var] += _STEP
    minus[var] -= _STEP
    sp, sm = aero.axis_sums(plus, held), aero.axis_sums(minus, held)
    d = (sp.get(ax, sp.get(alt, 0.0)) - sm.get(ax, sm.get(alt, 0.0))) / (2 * _STEP)
    return float(d / (qbar * aero.metrics["S"] * aero.metrics[length]))


def fit_moments(aero: AeroModel, trim: dict, reference: dict) -> dict:
    """Least-squares polynomials of every moment coefficient and rate factor at ``trim``, with their residuals.

    Returns {moment: {part: {"terms": [(coefficient, exponents a0, alpha, beta)], "rms", "max", "range",
    "bands", "stands_to_beta_rad"}}} where part is "static" or a rate (the exponent of a0 is 0)."""
    (a0, alpha, beta), data = samples(aero, [trim], reference)
    trims_of = {m: trim for m in _MOMENTS}
    out = {}
    for m, (_, _, _, parity) in _MOMENTS.items():
        out[m] = {}
        for part, values in data[m].items():
            if part == "static":
                powers = BETA_POWERS[parity]
            else:
                same = _RATES[part][2] == parity  # an odd rate in an odd moment: an even factor in beta
                powers = BETA_POWERS["even" if same else "odd"]
            X, names = _basis(a0, alpha, beta, powers)
            # the linear terms are the tables' own slopes at the trim, so that the fitted frame has the tables'
            # Dutch roll and onset; least squares fits the rest
            fixed = {}
            at_trim = np.flatnonzero((np.abs(alpha) < 1e-12) & (np.abs(beta) < 1e-12))[0]
            if part == "static":
                lin = (0, 1, 0) if parity == "even" else (0, 0, 1)
                fixed[names.index(lin)] = _slope(
                    aero, trims_of[m], reference, m, "alpha" if parity == "even" else "beta"
                )
                if (0, 0, 0) in names:  # C_m - C_m(trim) vanishes at the trim
                    fixed[names.index((0, 0, 0))] = 0.0
            elif (0, 0, 0) in names:
                fixed[names.index((0, 0, 0))] = float(values[at_trim])
            free = [i for i in range(len(names)) if i not in fixed]
            rhs = values - sum((X[:, i] * v for i, v in fixed.items()), np.zeros_like(values))
            norms = np.linalg.norm(X[:, free], axis=0)
            sol, *_ = np.linalg.lstsq(X[:, free] / norms, rhs, rcond=None)
            coef = np.zeros(len(names))
            coef[free] = sol / norms
            for i, v in fixed.items():
                coef[i] = v
            residual = X @ coef - values
            span = float(np.ptp(values)) or 1.0
            bands, stands = _bands(beta, residual, span)
            out[m][part] = {
                "terms": [(float(c), *e) for c, e in zip(coef, names)],
                "rms": float(np.sqrt(np.mean(residual**2))),
                "max": float(np.max(np.abs(residual))),
                "range": span,
                "bands": bands,
                "stands_to_beta_rad": stands,
            }
    return out


def _monomial(m, n, k, rate=None):
    parts = [
        f"a0^{m}" if m > 1 else "a0" if m == 1 else "",
        f"alpha^{n}" if n > 1 else "alpha" if n == 1 else "",
        f"beta^{k}" if k > 1 else "beta" if k == 1 else "",
        rate or "",
    ]
    text = "*".join(p for p in parts if p)
    return text or "1"


def write_data_file(
    path, fitted: dict, aero: AeroModel, reference: dict, alpha0_deg: float, source: str, drop_below: float = 1e-9
) -> Path:
    """The project's aircraft data file of the fitted paper's frame at ``alpha0_deg`` (the format of
    data/generic_fighter.txt; its validity range is :data:`VALIDITY_HALF_WIDTH_DEG` around the angle)."""
    alpha0_range_deg = (alpha0_deg - VALIDITY_HALF_WIDTH_DEG, alpha0_deg + VALIDITY_HALF_WIDTH_DEG)
    lines = [
        f"# {aero.name}: the paper's frame fitted to the JSBSim tables of {Path(source).name}",
        "# (wingrock.jsbsim.fit; the moments about the aerodynamic reference point, the reference trim's flight",
        f"# condition at alpha0 = {reference['alpha0_deg']:.4f} deg, the controls fixed at the trim at",
        f"# alpha0 = {alpha0_deg:g} deg, valid there only: the fit is local).",
        "",
        "[aircraft]",
        f"name = {aero.name} (JSBSim tables, polynomial fit)",
        "",
        "[readings]",
        "R1 = least-squares fit of the JSBSim tables (wingrock.jsbsim.fit)",
        "",
        "[inertia]",
        f"Ixx = {reference['Ixx'] * SI['slug_ft2']:.10g} kg m^2",
        f"Iyy = {reference['Iyy'] * SI['slug_ft2']:.10g} kg m^2",
        f"Izz = {reference['Izz'] * SI['slug_ft2']:.10g} kg m^2",
        f"Ixz = {-reference['Ixz'] * SI['slug_ft2']:.10g} kg m^2",
        "",
        "[geometry]",
        f"b = {aero.metrics['b'] * SI['ft']:.10g} m",
        f"c = {aero.metrics['cbar'] * SI['ft']:.10g} m",
        f"S = {aero.metrics['S'] * SI['ft'] ** 2:.10g} m^2",
        "",
        "[flight]",
        f"rho = {reference['rho_slug_ft3'] * SI['slug_ft3']:.10g} kg/m^3",
        f"V = {reference['V_fps'] * SI['ft']:.10g} m/s",
        f"g = {reference['g_eff_fps2'] * SI['ft']:.10g} m/s^2",
        "",
        "[validity]",
        f"alpha0_min = {alpha0_range_deg[0]:g} deg",
        f"alpha0_max = {alpha0_range_deg[1]:g} deg",
        "",
    ]
    for moment, parts in fitted.items():
        lines += [f"[{moment}]"]
        for part, fit in parts.items():
            rate = None if part == "static" else part
            for c, m, n, k in fit["terms"]:
                if abs(c) > drop_below:
                    lines.append(f'{c:.12g}  {_monomial(m, n, k, rate)}  -  *  "fit"')
        lines.append("")
    lines.append("[end]")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path
