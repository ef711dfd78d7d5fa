"""One fixed matplotlib style and byte-reproducible figure files.

Every figure of the replication (Figs. 2-7 of Go & Ramnath) is drawn with
:data:`STYLE` and written with :func:`save_figure`, which produces ``stem.png``
and ``stem.pdf`` whose bytes depend only on the figure and the pinned
environment: no creation dates, no software stamp in the PNG, a fixed SVG hash
salt and TrueType (Type 42) fonts from the DejaVu family that matplotlib ships.
"""

import textwrap
from contextlib import contextmanager
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402 - after selecting the Agg backend
import numpy as np  # noqa: E402

from wingrock.files import read_table, write_table  # noqa: E402,F401 - the notebooks read and write tables here
from wingrock.paper.pitchfork import branches  # noqa: E402
from wingrock.reduction import orders as theory_orders  # noqa: E402 - light: no sympy

__all__ = [
    "read_table",
    "write_table",
    "apply_style",
    "save_figure",
    "fig2",
    "fig3",
    "fig4",
    "fig5",
    "fig6",
    "fig7",
    "fig_bifurcation",
    "fig_threshold",
    "fig_sensitivity",
    "fig_map",
    "fig_uncertainty",
    "fig_readings",
]

STYLE = {
    "figure.figsize": (6.0, 4.0),
    "figure.dpi": 100,
    "savefig.dpi": 150,
    "savefig.format": "png",
    "savefig.bbox": "standard",
    "figure.constrained_layout.use": True,
    "font.family": "sans-serif",
    "font.sans-serif": ["DejaVu Sans"],
    "mathtext.fontset": "dejavusans",
    "text.usetex": False,
    "font.size": 10,
    "axes.titlesize": 11,
    "axes.labelsize": 10,
    "xtick.labelsize": 9,
    "ytick.labelsize": 9,
    "legend.fontsize": 9,
    "lines.linewidth": 1.5,
    "lines.markersize": 4,
    "axes.linewidth": 0.8,
    "grid.linewidth": 0.5,
    "axes.grid": True,
    "grid.alpha": 0.4,
    "legend.frameon": False,
    "svg.hashsalt": "wingrock",
    "svg.fonttype": "path",
    "pdf.fonttype": 42,
    "ps.fonttype": 42,
    "path.simplify": False,
}

#: Metadata that removes the date/software stamps matplotlib writes by default.
PNG_METADATA = {"Software": None}
PDF_METADATA = {"CreationDate": None, "ModDate": None}


def apply_style():
    """Make :data:`STYLE` the global matplotlib style (used by the figure notebooks)."""
    matplotlib.rcParams.update(STYLE)


@contextmanager
def style():
    """Context manager applying :data:`STYLE` only inside the ``with`` block."""
    with matplotlib.rc_context(STYLE):
        yield


def save_figure(fig, stem):
    """Write ``fig`` to ``stem.png`` and ``stem.pdf`` deterministically.

    Parent directories are created. Returns the two paths ``(png, pdf)``.
    """
    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    png = stem.with_name(stem.name + ".png")
    pdf = stem.with_name(stem.name + ".pdf")
    with style():  # save-time settings (dpi, hash salt, font type) always from STYLE
        fig.savefig(png, format="png", metadata=PNG_METADATA)
        fig.savefig(pdf, format="pdf", metadata=PDF_METADATA)
    return png, pdf


# --- the paper's figures -------------------------------------------------------------------------


def _branch_plot(ax, brs, xlabel, ylabel):
    for br in brs:
        for stable, style in ((True, "-"), (False, "--")):
            y = [a if s == stable else float("nan") for a, s in zip(br.amplitude, br.stable)]
            ax.plot(br.parameter, y, style, color="k", label=f"{br.name}, {'stable' if stable else 'unstable'}")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)


def fig2(vartheta_range, c2, alpha0_deg):
    """Fig. 2: equilibria of the A3 equation (Eq. 37) against vartheta for the aircraft's c2."""
    s = np.union1d(np.linspace(*vartheta_range, 400), [0.0])  # the bifurcation point on the grid
    brs = branches(c2 / 8, s)
    fig, ax = plt.subplots()
    _branch_plot(ax, brs, r"$\vartheta$ (1/s)", r"$A_3$ (rad)")
    ax.set_title(rf"Fig. 2: $A_3$ equation, $\hat c_2$ = {c2:.4g} ($\alpha_0$ = {alpha0_deg:.1f} deg)")
    ax.set_ylim(bottom=-0.02)
    ax.legend()
    table = {
        "vartheta": s,
        "A3_trivial": brs[0].amplitude,
        "trivial_stable": brs[0].stable.astype(float),
        "A3_cycle": _on_grid(s, brs[1]),
        "cycle_stable": _on_grid(s, brs[1], "stable"),
    }
    return fig, table


def _on_grid(s, branch, field="amplitude"):
    out = np.full_like(s, np.nan)
    idx = np.searchsorted(s, branch.parameter)
    out[idx] = getattr(branch, field)
    return out


def fig3(mu_range, p1, alpha0_deg):
    """Fig. 3: A1 against mu for p1 > 0 (a) and p1 < 0 (b), with |p1| of the aircraft."""
    s = np.union1d(np.linspace(*mu_range, 400), [0.0])  # the bifurcation point on the grid
    fig, axes = plt.subplots(1, 2, figsize=(8.0, 3.6), sharey=True)
    table = {"mu": s}
    for ax, sign, tag in zip(axes, (1, -1), "ab"):
        b = sign * abs(p1)
        brs = branches(b, s)
        _branch_plot(ax, brs, r"$\mu$ (1/s)", r"$A_1$ (rad)")
        ax.set_title(f"{tag}) $p_1$ = {b:.4g}")
        table[f"A1_{tag}"] = _on_grid(s, brs[1])
        table[f"stable_{tag}"] = _on_grid(s, brs[1], "stable")
    axes[0].set_ylim(-0.02, 0.45)
    axes[1].legend(fontsize=7)
    fig.suptitle(rf"Fig. 3: bifurcation of $A_1$ (|$p_1$| at $\alpha_0$ = {alpha0_deg:.1f} deg)")
    return fig, table


def fig4(parameters, onset_deg, stated_onset_deg=None):
    """Fig. 4: mu and p1 against alpha0, with the onset (root of mu; None: there is none) marked, beside
    the onset the data file states (the paper's, for its aircraft) when it states one."""
    a = parameters["alpha0_deg"]
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(6.0, 5.0))
    top.plot(a, parameters["mu"], "k")
    top.axhline(0, color="0.5", lw=0.8)
    bottom.plot(a, parameters["p1"], "k")
    if onset_deg is None:
        top.plot([], [], " ", label=r"no onset: $\mu$ keeps its sign")
    else:
        stated = "" if stated_onset_deg is None else f" (paper {stated_onset_deg:.2f})"
        top.axvline(onset_deg, color="C3", ls=":", label=rf"$\mu$ = 0 at {onset_deg:.2f} deg{stated}")
        bottom.axvline(onset_deg, color="C3", ls=":")
    top.set_ylabel(r"$\mu$ (1/s)")
    top.legend()
    bottom.set_ylabel(r"$p_1$ (1/(s rad$^2$))")
    bottom.set_xlabel(r"$\alpha_0$ (deg)")
    top.set_title(r"Fig. 4: variation of $\mu$ and $p_1$ with $\alpha_0$")
    return fig, {"alpha0_deg": a, "mu": parameters["mu"], "p1": parameters["p1"]}


_STATES = (("beta", r"$\beta$ (rad)"), ("phi", r"$\phi$ (rad)"), ("theta", r"$\theta$ (rad)"))


def _keep_in_view(ax, simulated, analytic):
    """Where the analytic solution blows up (p1 > 0, mu > 0: Eq. 56 has a finite-time singularity), keep
    the axes on the simulated motion instead of the singularity."""
    sim = np.nanmax(np.abs(simulated)) if np.isfinite(simulated).any() else 0.0
    ana = np.nanmax(np.abs(analytic)) if np.isfinite(analytic).any() else 0.0
    if sim > 0 and ana > 3 * sim:
        ax.set_ylim(-1.5 * sim, 1.5 * sim)


def _window_rows(history, t_max, step):
    """Rows of a stored time history with t <= t_max, every ``step`` s (the data behind a figure)."""
    t = history["t"]
    every = max(1, int(round(step / (t[1] - t[0]))))
    keep = np.flatnonzero(t <= t_max + 1e-9)[::every]
    return {k: v[keep] for k, v in history.items()}


def fig5(histories, t_max=300.0, step=0.1):
    """Fig. 5: responses on both sides of the onset: the full-model simulation with the analytic envelope
    (A1 and (|kappa1|/omega1^2) A1 + C, Eqs. 15-17, 56) and the analytic pitch offset m0 A1^2.

    ``histories`` maps an angle label ("29.1") to its stored time history.
    """
    fig, axes = plt.subplots(3, len(histories), sharex=True, figsize=(8.0, 6.0), squeeze=False)
    table = {}
    for j, (angle, hist) in enumerate(histories.items()):
        h = _window_rows(hist, t_max, step)
        table["t"] = h["t"]
        envelopes = {
            "beta": (h["A1_analytic"], 0 * h["t"]),
            "phi": (h["phi_amp_analytic"], h["C_analytic"]),
            "theta": (0 * h["t"], h["theta_offset_analytic"]),
        }
        for i, (state, label) in enumerate(_STATES):
            ax = axes[i, j]
            ax.plot(h["t"], h[f"{state}_full"], color="0.55", lw=0.3, label="numerical (full model)")
            amp, centre = envelopes[state]
            ax.plot(h["t"], centre + amp, color="C3", lw=1.0, ls="--", label="analytic")
            if state != "theta":
                ax.plot(h["t"], centre - amp, color="C3", lw=1.0, ls="--")
            _keep_in_view(ax, h[f"{state}_full"], centre + amp)
            table[f"{state}_full_{angle}"] = h[f"{state}_full"]
            table[f"{state}_analytic_upper_{angle}"] = centre + amp
            ax.set_ylabel(label)
        axes[0, j].set_title(rf"$\alpha_0$ = {angle} deg")
        axes[-1, j].set_xlabel("t (s)")
    # below the panels, where it covers no trace
    fig.legend(*axes[0, -1].get_legend_handles_labels(), loc="outside lower center", fontsize=7, ncol=2)
    fig.suptitle("Fig. 5: aircraft response near the onset (analytic envelope dashed)")
    return fig, table


def fig6(history, angle, t_max=40.0, step=0.01, fifth_order=None):
    """Fig. 6: response at the limit-cycle angle ``angle`` (a label, "31.0"), analytic over numerical, and
    beyond the paper the fifth-order history (``fifth_order``: its table, t and <state>_fifth_order)."""
    h = _window_rows(history, t_max, step)
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(7.0, 6.0))
    table = {"t": h["t"]}
    f5 = None if fifth_order is None else _window_rows(fifth_order, t_max, step)
    for ax, (state, label) in zip(axes, _STATES):
        ax.plot(h["t"], h[f"{state}_full"], color="k", lw=0.8, label="numerical (full model)")
        ax.plot(h["t"], h[f"{state}_cubic"], color="C0", lw=0.6, ls=":", label="numerical (Eq. 8)")
        ax.plot(h["t"], h[f"{state}_analytic"], color="C3", lw=0.8, ls="--", label="analytic (paper)")
        if f5 is not None:
            ax.plot(f5["t"], f5[f"{state}_fifth_order"], color="C2", lw=0.6, ls="-.", label="fifth order")
            table[f"{state}_fifth_order"] = f5[f"{state}_fifth_order"]
        _keep_in_view(ax, h[f"{state}_full"], h[f"{state}_analytic"])
        ax.set_ylabel(label)
        for tag in ("full", "cubic", "analytic"):
            table[f"{state}_{tag}"] = h[f"{state}_{tag}"]
    fig.legend(*axes[0].get_legend_handles_labels(), loc="outside lower center", fontsize=7, ncol=4)
    axes[-1].set_xlabel("t (s)")
    fig.suptitle(rf"Fig. 6: response at $\alpha_0$ = {angle} deg")
    return fig, table


def fig7(history, angle, t_max=20.0, step=0.01):
    """Fig. 7: the slow third mode C(t) (Eq. 32 and Eq. 36) against the simulated roll angle.

    The simulated third mode is the roll angle averaged over one Dutch-roll period.
    """
    h = _window_rows(history, t_max, step)
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(7.0, 5.0), height_ratios=(2, 1))
    top.plot(h["t"], h["phi_full"], color="0.6", lw=0.7, label=r"$\phi$, numerical (full model)")
    top.plot(h["t"], h["C_analytic"], color="C3", lw=1.5, label=r"$C(t)$, Eq. 32 (cn)")
    top.set_ylabel("rad")
    _keep_in_view(top, h["phi_full"], h["C_analytic"])
    bottom.plot(h["t"], h["C_full"], color="k", lw=0.8, label=r"$\phi$ averaged over a Dutch-roll period, numerical")
    bottom.plot(h["t"], h["C_analytic"], color="C3", lw=1.5, label="Eq. 32 (cn)")
    bottom.plot(h["t"], h["C_small_modulus_analytic"], color="C0", lw=1.0, ls="--", label="Eq. 36")
    bottom.set_ylabel("C (rad)")
    bottom.set_xlabel("t (s)")
    # the legends below the panels, where they cover no trace (the roll angle fills the top panel)
    handles, labels = top.get_legend_handles_labels()
    more = [(h_, l_) for h_, l_ in zip(*bottom.get_legend_handles_labels()) if l_ not in ("Eq. 32 (cn)",)]
    fig.legend(
        handles + [h_ for h_, _ in more],
        labels + [l_ for _, l_ in more],
        loc="outside lower center",
        fontsize=7,
        ncol=2,
    )
    top.set_title(rf"Fig. 7: third mode and roll response at $\alpha_0$ = {angle} deg")
    table = {
        "t": h["t"],
        "phi_full": h["phi_full"],
        "C_full": h["C_full"],
        "C": h["C_analytic"],
        "C_small_modulus": h["C_small_modulus_analytic"],
    }
    return fig, table


#: Colours of the orders and the resummation, in their order (C0 is the simulation's, C3 the paper's MTS).
_ORDER_COLOURS = ("C1", "C2", "C4", "C5", "C6", "C7", "C8", "C9")
#: Higher orders of the amplitude equation drawn beside the paper's (orders.csv columns, label, colour, style):
#: those of :mod:`wingrock.reduction.orders`, the best order solid, the resummation dotted.
ORDERS = tuple(
    (
        key,
        theory_orders.LABELS[key],
        colour,
        "-" if key == theory_orders.BEST else ":" if key in theory_orders.RESUMMATION else "-.",
    )
    for key, colour in zip((*theory_orders.ORDERS, *theory_orders.RESUMMATION), _ORDER_COLOURS, strict=True)
)
#: The error panel is linear within +-ERROR_LINEAR_PCT % and logarithmic beyond, up to +-ERROR_CLIP_PCT %.
ERROR_LINEAR_PCT, ERROR_CLIP_PCT = 1.0, 100.0


#: Markers of the cycle bifurcations on fig_bifurcation, by kind (wingrock.numerics.floquet.KINDS).
BIFURCATION_MARKERS = {"fold": "s", "pitchfork": "D", "branch_point": "P", "period_doubling": "v", "torus": "*"}


def _cycle_bifurcations(ax, model, branch, found):
    """Mark each cycle bifurcation of ``model``'s branch at its angle and its branch's beta amplitude there (the
    amplitude interpolated between the two orbits around it), with its kind and angle; the table's columns."""
    a, amp = np.asarray(branch["alpha0_deg"], dtype=float), np.asarray(branch["beta_amp"], dtype=float)
    rows = {"bifurcation_model": [], "bifurcation_kind": [], "bifurcation_alpha0_deg": [], "bifurcation_beta_amp": []}
    for b in found:
        k = b["orbit"]
        x = b["alpha0_deg"]
        s = 0.0 if a[k + 1] == a[k] else (x - a[k]) / (a[k + 1] - a[k])
        y = float(amp[k] + s * (amp[k + 1] - amp[k]))
        ax.plot(x, y, BIFURCATION_MARKERS[b["kind"]], color="C4", mfc="none", ms=7)
        ax.annotate(
            f"{b['kind'].replace('_', ' ')} {x:.2f}$^\\circ$ ({model})",
            (x, y),
            textcoords="offset points",
            xytext=(4, -10),
            fontsize=6.5,
            color="C4",
        )
        for key, value in zip(rows, (model, b["kind"], x, y)):
            rows[key].append(value)
    return rows


def fig_bifurcation(branch, comparison, orders, sweep, tolerance, alpha_range, cubic=None, bifurcations=None):
    """Beyond the paper: the continued wing-rock branch (AUTO), the analytic amplitude sqrt(-mu/(2 p1)), every
    order of the theory and the Pade resummation (``orders``: orders.csv, in the branch's order, so that past a
    fold of cycles each order's line goes on from its unstable small cycle to its stable large one) and long
    simulations, with each
    theory's error against continuation on a symmetric-log axis (linear within +-1 %, clipped at +-100 % with a
    note: the paper's MTS error diverges at the Hopf point, where its onset differs); without a branch (no
    onset) the axes span ``alpha_range`` (deg) and say so. ``cubic`` is the cubic model's symmetric cycle
    (cubic_branch.csv), drawn in grey, and ``bifurcations`` ({"full": [...], "cubic": [...]}, the summaries'
    cycle bifurcations) are marked on their branches with their kind and angle."""
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(7.5, 7.0), height_ratios=(3, 2))
    a, amp, stable = branch["alpha0_deg"], branch["beta_amp"], branch["stable"] > 0.5
    top.plot(a, np.where(stable, amp, np.nan), color="k", label="continuation (AUTO), stable")
    top.plot(a, np.where(~stable, amp, np.nan), color="k", ls="--", label="continuation (AUTO), unstable")
    if cubic is not None and len(cubic["alpha0_deg"]):
        ca, camp, cst = cubic["alpha0_deg"], cubic["beta_amp"], cubic["stable"] > 0.5
        top.plot(ca, np.where(cst, camp, np.nan), color="0.55", lw=1.4, label="cubic Eq. 8, symmetric cycle, stable")
        top.plot(ca, np.where(~cst, camp, np.nan), color="0.55", lw=1.4, ls=":", label="cubic Eq. 8, unstable")
    top.plot(
        comparison["alpha0_deg"],
        comparison["beta_amp_analytic"],
        color="C3",
        ls="--",
        label=r"paper's MTS $\sqrt{-\mu/(2p_1)}$",
    )
    present = [o for o in ORDERS if f"beta_amp_{o[0]}" in orders]
    for key, label, colour, style in present:
        top.plot(orders["alpha0_deg"], orders[f"beta_amp_{key}"], color=colour, ls=style, lw=0.9, label=label)
    if not len(a):
        top.text(0.5, 0.5, "no onset in the validity range: no branch", transform=top.transAxes, ha="center")
        top.set_xlim(*alpha_range)
    angles = sorted(float(k) for k in sweep)
    sims = [sweep[f"{x:.1f}"]["simulation_beta_amp"] for x in angles]
    top.plot(
        angles, [np.nan if s is None else s for s in sims], "o", mfc="none", color="C0", label="simulation (full model)"
    )
    marks = {"bifurcation_model": [], "bifurcation_kind": [], "bifurcation_alpha0_deg": [], "bifurcation_beta_amp": []}
    for model, table in (("full", branch), ("cubic", cubic)):
        found = (bifurcations or {}).get(model) or []
        if table is not None and found:
            for key, values in _cycle_bifurcations(top, model, table, found).items():
                marks[key] += values
    top.set_ylabel(r"$\beta$ amplitude (rad)")
    if len(amp):
        top.set_ylim(0, 1.3 * np.nanmax(amp))  # a truncation that runs away past the branch stays out of view
    top.set_title("Wing-rock branch: continuation, theory and simulation")
    errors = {"paper's MTS": (comparison["alpha0_deg"], 100 * comparison["relative_error"], "C3", "-")}
    for key, label, colour, style in present:
        errors[label] = (orders["alpha0_deg"], 100 * orders[f"relative_error_{key}"], colour, style)
    clipped = False
    for x, e, colour, style in errors.values():
        e = np.asarray(e, dtype=float)
        with np.errstate(invalid="ignore"):
            clipped |= bool(np.any(np.abs(e) > ERROR_CLIP_PCT))
        bottom.plot(x, np.clip(e, -ERROR_CLIP_PCT, ERROR_CLIP_PCT), color=colour, ls=style, lw=0.9)
    bottom.axhspan(-100 * tolerance, 100 * tolerance, color="0.88", label=f"within {100 * tolerance:.0f}%")
    bottom.axhline(0, color="0.5", lw=0.5)
    bottom.set_yscale("symlog", linthresh=ERROR_LINEAR_PCT)
    bottom.set_ylim(-ERROR_CLIP_PCT * 1.05, ERROR_CLIP_PCT * 1.05)
    if clipped:
        bottom.text(
            0.99,
            0.03,
            f"clipped at $\\pm${ERROR_CLIP_PCT:.0f}% (the paper's MTS diverges at the Hopf point)",
            transform=bottom.transAxes,
            ha="right",
            va="bottom",
            fontsize=7,
            color="0.3",
        )
    bottom.set_ylabel("error against AUTO (%)\nsymlog, linear within $\\pm$1%")
    bottom.set_xlabel(r"$\alpha_0$ (deg)")
    fig.legend(*top.get_legend_handles_labels(), loc="outside right center", fontsize=7)
    table = {
        "alpha0_deg": a,
        "beta_amp_continuation": amp,
        "stable": branch["stable"],
        "beta_amp_analytic": comparison["beta_amp_analytic"],
        "relative_error": comparison["relative_error"],
        "orders_alpha0_deg": orders["alpha0_deg"],
        **{f"beta_amp_{key}": orders[f"beta_amp_{key}"] for key, *_ in present},
        "sweep_alpha0_deg": np.array(angles),
        "sweep_beta_amp_simulation": np.array(sims, dtype=float),
    }
    if cubic is not None:
        table.update(
            {
                "cubic_alpha0_deg": cubic["alpha0_deg"],
                "cubic_beta_amp": cubic["beta_amp"],
                "cubic_stable": cubic["stable"],
            }
        )
    if any(marks.values()):
        table.update({k: np.array(v) for k, v in marks.items()})
    return fig, table


# --- beyond the paper: the parameter studies (wingrock.studies.parameter_studies) -----------------------


def _note(ax, text, shared_y=False):
    """A panel without data: greyed, without ticks (but those of a ``shared_y`` axis), with ``text`` in its
    middle instead of a failure."""
    ax.set_facecolor("0.93")
    ax.set_xticks([])
    if not shared_y:
        ax.set_yticks([])
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center", fontsize=8, color="0.25")


def _finite(x):
    x = np.asarray(x, dtype=float)
    return x[np.isfinite(x)]


#: The three quantities of the sensitivity study: column stem, panel title, unit.
SENSITIVITY_QUANTITIES = (
    ("onset_deg", "onset", "deg"),
    ("p1", r"$p_1$ at the onset", r"1/(s rad$^2$)"),
    ("beta_amp", r"fifth-order $\beta$ amplitude", "rad"),
)


#: The outcomes of fig_threshold's simulations: marker, face colour and legend label.
THRESHOLD_OUTCOMES = {
    "trim": ("o", "none", "simulation returns to the trim"),
    "wing_rock": ("^", "C3", "simulation ends in wing rock"),
    "departure": ("v", "C3", "simulation departs (leaves the models' range)"),
    "undecided": ("s", "0.5", "simulation undecided"),
}


def fig_threshold(table, summary, branch, alpha_range):
    """Beyond the paper: the disturbance that starts wing rock below a subcritical onset. The unstable cycle's
    beta amplitude along alpha0 (``table``: threshold.csv; AUTO, and the fifth and the best order beside it),
    the stable cycle past the fold where there is one, the whole AUTO branch (``branch``: branch.csv) faintly,
    the region that returns to the trim shaded, and at the check angles (``summary``: the ``threshold`` part of
    summary.json) the outcomes of the simulations from a sideslip disturbance below and above the threshold with
    the bisected threshold of a pure sideslip gust. Without a threshold the axes span ``alpha_range`` (deg) and
    carry the summary's statement."""
    fig, ax = plt.subplots(figsize=(7.0, 5.0))
    a, amp, stable = (np.asarray(branch[k], dtype=float) for k in ("alpha0_deg", "beta_amp", "stable"))
    ax.plot(a, np.where(stable > 0.5, amp, np.nan), color="0.6", lw=1.0,
            label="AUTO branch, stable" if (stable > 0.5).any() else None)  # fmt: skip
    ax.plot(a, np.where(stable > 0.5, np.nan, amp), color="0.6", lw=1.0, ls=":",
            label="AUTO branch, unstable" if (stable <= 0.5).any() else None)  # fmt: skip
    x, threshold = (np.asarray(table[k], dtype=float) for k in ("alpha0_deg", "beta_amp"))
    theories = [k[len("beta_amp_") :] for k in table if k.startswith("beta_amp_")]
    out = {"alpha0_deg": x, "threshold_beta_amp": threshold, "stable_cycle_beta_amp": table["stable_cycle_beta_amp"]}
    if summary["exists"]:
        ax.fill_between(x, 0, threshold, color="C2", alpha=0.15, lw=0, label="returns to the trim")
        ax.plot(x, threshold, color="C3", lw=2.2, ls="--", label="unstable cycle (AUTO): the threshold")
        beyond = np.asarray(table["stable_cycle_beta_amp"], dtype=float)
        ax.plot(x, beyond, color="C0", lw=2.0,
                label="stable cycle past the fold (AUTO)" if np.isfinite(beyond).any() else None)  # fmt: skip
        for k, style in zip(theories, ("-.", ":")):
            ax.plot(x, table[f"beta_amp_{k}"], color="k", lw=1.0, ls=style, label=f"theory, {k.replace('_', ' ')}")
            out[f"{k}_beta_amp"] = np.asarray(table[f"beta_amp_{k}"], dtype=float)
        seen = set()
        checks = {"check_alpha0_deg": [], "check_beta0": [], "check_outcome": []}
        for entry in summary["at"]:
            for side in ("below", "above"):
                run = entry[side]
                marker, face, label = THRESHOLD_OUTCOMES[run["outcome"]]
                ax.plot(entry["alpha0_deg"], run["beta0"], marker, ms=7, color="C3" if face != "none" else "C2",
                        mfc=face, mew=1.2, label=None if run["outcome"] in seen else label, zorder=4)  # fmt: skip
                seen.add(run["outcome"])
                checks["check_alpha0_deg"].append(entry["alpha0_deg"])
                checks["check_beta0"].append(run["beta0"])
                checks["check_outcome"].append(run["outcome"])
            gust = entry.get("gust")
            if gust is not None:
                ax.plot(entry["alpha0_deg"], gust["beta0"], "D", ms=5, color="k",
                        label=None if "gust" in seen else "threshold of a pure sideslip gust (simulations)")  # fmt: skip
                seen.add("gust")
        out |= {k: np.asarray(v) for k, v in checks.items()}
        ax.axvline(summary["hopf_deg"], color="0.3", lw=0.8, ls="--")
        ax.annotate("onset", (summary["hopf_deg"], 0), xytext=(3, 3), textcoords="offset points", fontsize=8)
        if summary["fold_deg"] is not None:
            ax.axvline(summary["fold_deg"], color="0.3", lw=0.8, ls="-.")
            ax.annotate("fold", (summary["fold_deg"], 0), xytext=(3, 3), textcoords="offset points", fontsize=8)
        lo, hi = summary["range_deg"]
        pad = 0.15 * (hi - lo)
        ax.set_xlim(lo - pad, hi + pad)
        ax.set_ylim(0, 1.3 * float(np.nanmax(np.concatenate([threshold, out["check_beta0"]]))))
    else:
        ax.set_xlim(*alpha_range)
        ax.text(0.5, 0.5, textwrap.fill(summary["statement"], 60), transform=ax.transAxes, ha="center",
                va="center", fontsize=9, bbox={"boxstyle": "round", "fc": "w", "ec": "0.6"})  # fmt: skip
    ax.set_xlabel(r"$\alpha_0$ (deg)")
    ax.set_ylabel(r"$\beta$ amplitude, disturbance $\beta_0$ (rad)")
    ax.set_title("The disturbance that starts wing rock below the onset")
    fig.legend(*ax.get_legend_handles_labels(), loc="outside lower center", ncol=2, fontsize=8)
    return fig, out


def fig_sensitivity(table, values, limit_cycle_deg, top=10):
    """Beyond the paper: a tornado of the ``top`` numbers of the data file with the largest onset change per
    10 % (``table``: sensitivity.csv, any order), one panel per quantity (the onset, p1 at the onset and the
    fifth-order beta amplitude at ``limit_cycle_deg``), with bars for a +10 % and a -10 % change of the number
    (the linear change, so symmetric). ``values`` are the nominal quantities (sensitivity.json's "values"); a
    quantity that does not exist (its column all nan) gets a grey panel with a note."""
    onset = np.asarray(table["onset_deg_per_10pct"], dtype=float)
    order = np.argsort(-np.nan_to_num(np.abs(onset), nan=-1.0), kind="stable")[:top]
    names = [str(n) for n in np.asarray(table["name"])[order]]
    y = np.arange(len(order))
    fig, axes = plt.subplots(1, 3, sharey=True, figsize=(9.0, 0.25 * len(order) + 2.2))
    out = {
        "rank": np.asarray(table["rank"], dtype=float)[order],
        "name": np.array(names, dtype=str),
        "value": np.asarray(table["value"], dtype=float)[order],
    }
    for ax, (key, title, unit) in zip(axes, SENSITIVITY_QUANTITIES):
        change = np.asarray(table[f"{key}_per_10pct"], dtype=float)[order]
        out[f"{key}_plus_10pct"], out[f"{key}_minus_10pct"] = change, -change
        nominal = (values or {}).get(key)
        where = "" if key != "beta_amp" or limit_cycle_deg is None else rf" at $\alpha_0$ = {limit_cycle_deg:.1f} deg"
        ax.set_title(f"{title}{where}", fontsize=9)
        ax.set_xlabel(f"change ({unit})" + ("" if nominal is None else f", nominal {nominal:.4g}"), fontsize=8)
        if not np.isfinite(change).any():
            reason = {
                "onset_deg": "no onset in the validity range",
                "p1": "no p1 (no onset, or the\nreduction is refused there)",
                "beta_amp": "no limit-cycle angle given"
                if limit_cycle_deg is None
                else "no stable fifth-order cycle at the limit-cycle angle",
            }[key]
            _note(ax, reason + ":\nno sensitivity", shared_y=True)
            continue
        ax.barh(y - 0.4, change, height=0.4, align="edge", color="C3", label="+10 %")  # above (inverted axis)
        ax.barh(y, -change, height=0.4, align="edge", color="C0", label="-10 %")
        ax.axvline(0, color="k", lw=0.8)
    axes[0].set_yticks(y, names, fontsize=8)
    axes[0].set_ylim(len(order) - 0.5, -0.5)  # the largest change on top
    from matplotlib.patches import Patch

    handles = [Patch(color="C3", label="number +10 %"), Patch(color="C0", label="number -10 %")]
    fig.legend(handles=handles, loc="outside lower center", ncol=2, fontsize=8)
    fig.suptitle(f"Sensitivities: the {len(order)} numbers that move the onset most (linear, per 10 %)")
    return fig, out


#: Line styles of the onset curve by the kind of the Hopf point (map.csv's kind).
MAP_KINDS = (
    ("supercritical", "-", "C0", "onset, supercritical ($p_1$ < 0)"),
    ("subcritical", "--", "C3", "onset, subcritical ($p_1$ > 0)"),
)


def _onset_segments(curve, bautin):
    """The onset curve with the Bautin points inserted, as (value, alpha0, kind) sorted by value: a Bautin
    point belongs to both kinds, so that the supercritical and subcritical pieces meet there."""
    v = np.asarray(curve["value"], dtype=float)
    a = np.asarray(curve["onset_deg"], dtype=float)
    kind = np.asarray(curve["kind"]).astype(str)
    v = np.concatenate([v, [b["value"] for b in bautin]])
    a = np.concatenate([a, [b["alpha0_deg"] for b in bautin]])
    kind = np.concatenate([kind, np.array(["bautin"] * len(bautin), dtype=str)])
    order = np.argsort(v, kind="stable")
    return v[order], a[order], kind[order]


def fig_map(curve, grid, auto_curve, summary, validity=None, fold_curve=None):
    """Beyond the paper: the stability map over (P, alpha0) for the map's number P (``summary``: map.json):
    filled contours of the fifth-order beta amplitude (``grid``: map_grid.csv, long format; blank where there
    is no stable cycle), the onset curve (``curve``: map.csv) solid where supercritical and dashed where
    subcritical, AUTO's two-parameter continuation of the Hopf point (``auto_curve``: hopf_curve.csv, may be
    empty) as markers on it, the Bautin points (stars, with the sign of p5) and the nominal value of P; below
    a subcritical onset the normal form's fold of cycles (map.csv's ``fold_deg``), AUTO's (``fold_curve``:
    fold_curve.csv, may be empty or None) and the bistable band between the fold and the onset, shaded. The
    lower panel gives that band's width, onset minus fold, which is too thin to read on the map: the normal
    form's at the map's values and, at the points of map.json's ``fold_check``, AUTO's and the normal form's.
    ``validity``: the alpha0 range (deg) of the axes (map.json's "alpha0_deg"); None: the grid's. The colours
    span the amplitudes up to their largest, or up to their 95 % quantile (arrow on the colour bar) when the
    largest is more than twice that (near a fold of cycles, where the fifth order leaves its range)."""
    name = summary["parameter"]
    bautin = summary.get("bautin", [])
    gv, ga, gb = (np.asarray(grid[k], dtype=float) for k in ("value", "alpha0_deg", "beta_amp"))
    if validity is None and len(ga):
        validity = (float(ga.min()), float(ga.max()))
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(7.0, 7.0), sharex=True, height_ratios=(3, 1))
    xs, ys = np.unique(gv), np.unique(ga)
    if np.isfinite(gb).any() and len(xs) > 1 and len(ys) > 1:
        Z = np.full((len(ys), len(xs)), np.nan)
        Z[np.searchsorted(ys, ga), np.searchsorted(xs, gv)] = gb
        top, q95 = float(np.nanmax(gb)), float(np.nanquantile(gb, 0.95))
        high = top > 2 * q95
        levels = np.linspace(0.0, q95 if high else top, 11)
        filled = ax.contourf(
            xs,
            ys,
            np.ma.masked_invalid(Z),
            levels=levels,
            cmap="viridis",
            alpha=0.85,
            extend="max" if high else "neither",
        )
        fig.colorbar(filled, ax=ax, label=r"fifth-order $\beta$ amplitude (rad)")
        ax.fill(
            [],
            [],
            facecolor="white",
            edgecolor="0.6",
            lw=0.6,
            label="no stable fifth-order cycle (stable trim, or past the quintic's reach)",
        )
    else:
        ax.text(
            0.5,
            0.04,
            "no stable fifth-order cycle on the map",
            transform=ax.transAxes,
            ha="center",
            fontsize=8,
            color="0.25",
        )
    v, a, kind = _onset_segments(curve, bautin)
    for k, ls, colour, label in MAP_KINDS:
        on = (kind == k) | (kind == "bautin")
        if (kind == k).any():
            ax.plot(v, np.where(on, a, np.nan), ls=ls, color=colour, lw=2.0, label=label)
    kinds = np.asarray(curve["kind"]).astype(str)
    onset = np.asarray(curve["onset_deg"], dtype=float)
    unknown = (kinds == "none") & np.isfinite(onset)  # an onset whose reduction is refused: no p1
    if unknown.any():
        ax.plot(
            np.asarray(curve["value"], dtype=float)[unknown],
            onset[unknown],
            "x",
            color="0.3",
            ms=5,
            label="onset without $p_1$ (reduction refused)",
        )
    none = (kinds == "none") & ~np.isfinite(onset)
    if none.any():
        cv = np.asarray(curve["value"], dtype=float)
        edges = np.concatenate([[cv[0]], (cv[1:] + cv[:-1]) / 2, [cv[-1]]])
        for i in np.flatnonzero(none):
            ax.axvspan(
                edges[i],
                edges[i + 1],
                color="0.8",
                lw=0,
                label="no onset in the validity range" if i == np.flatnonzero(none)[0] else None,
            )
    av, aa = (np.asarray(auto_curve[k], dtype=float) for k in ("value", "alpha0_deg"))
    check = summary.get("auto_check") or {}
    if len(av):
        worst = check.get("max_abs_difference_deg")
        ax.plot(
            av,
            aa,
            "o",
            ms=2.5,
            color="k",
            mfc="none",
            mew=0.6,
            label="AUTO: Hopf point continued in (P, "
            + r"$\alpha_0$)"
            + ("" if worst is None else f", largest difference {worst:.2g} deg"),
        )
    else:
        ax.plot([], [], " ", label="AUTO: no continued Hopf curve")
    for i, b in enumerate(bautin):
        sign = "<" if b["p5"] < 0 else ">"
        ax.plot(
            b["value"],
            b["alpha0_deg"],
            "*",
            ms=13,
            color="gold",
            mec="k",
            mew=0.8,
            zorder=5,
            label="Bautin point ($p_1$ = 0)" if i == 0 else None,
        )
        ax.annotate(
            f"Bautin, $p_5$ {sign} 0" + (": fold of cycles" if b.get("fold_of_cycles") else ""),
            (b["value"], b["alpha0_deg"]),
            xytext=(8, 8),
            textcoords="offset points",
            fontsize=8,
            bbox={"boxstyle": "round", "fc": "w", "ec": "0.5", "alpha": 0.85},
        )
    ax.axvline(summary["nominal"], color="0.3", ls=":", lw=1.0, label=f"nominal {name} = {summary['nominal']:.4g}")
    fv, fa = (
        (np.array([]), np.array([]))
        if fold_curve is None
        else (np.asarray(fold_curve[k], dtype=float) for k in ("value", "alpha0_deg"))
    )
    band = _fold_panels(ax, bx, curve, fv, fa, summary)
    lo, hi = summary.get("range", (float(np.min(curve["value"])), float(np.max(curve["value"]))))
    ax.set_xlim(lo, hi)
    if validity is not None:
        ax.set_ylim(*validity)
    bx.set_xlabel(f"{name} (the map's number P)")
    ax.set_ylabel(r"$\alpha_0$ (deg)")
    ax.set_title(f"Stability map over {name} and " + r"$\alpha_0$")
    ax.grid(False)
    # one column: the labels are long, and two side by side are wider than the figure
    fig.legend(*ax.get_legend_handles_labels(), loc="outside lower center", ncol=1, fontsize=8)
    out = {k: np.asarray(curve[k], dtype=float) for k in ("value", "onset_deg", "p1", "p5", "fold_deg")}
    out["kind"] = np.asarray(curve["kind"]).astype(str)
    out |= {
        "auto_value": av,
        "auto_alpha0_deg": aa,
        "fold_auto_value": fv,
        "fold_auto_alpha0_deg": fa,
        **band,
        "bautin_value": np.array([b["value"] for b in bautin], dtype=float),
        "bautin_alpha0_deg": np.array([b["alpha0_deg"] for b in bautin], dtype=float),
        "bautin_p5": np.array([b["p5"] for b in bautin], dtype=float),
        "grid_value": gv,
        "grid_alpha0_deg": ga,
        "grid_beta_amp": gb,
    }
    return fig, out


def _fold_panels(ax, bx, curve, fv, fa, summary) -> dict:
    """fig_map's folds of cycles: the normal form's and AUTO's fold curves and the shaded bistable band on the
    map ``ax``, the band's width on ``bx``; the width columns of the plotted data."""
    v, onset, nf = (np.asarray(curve[k], dtype=float) for k in ("value", "onset_deg", "fold_deg"))
    check = summary.get("fold_check") or {}
    rows = check.get("rows", [])
    cv = np.array([r["value"] for r in rows], dtype=float)
    auto_width = np.array([r["onset_deg"] - r["auto_deg"] for r in rows], dtype=float)
    nf_width = np.array([r["onset_deg"] - r["normal_form_deg"] for r in rows], dtype=float)
    fifth_width = np.array([r["onset_deg"] - r["fifth_order_deg"] for r in rows], dtype=float)
    order = np.argsort(cv)
    colour = "C3"
    if np.isfinite(nf).any():
        ax.fill_between(v, nf, onset, where=np.isfinite(nf), color=colour, alpha=0.35, lw=0, label="bistable band")
        ax.plot(v, nf, "-.", color=colour, lw=1.2, label=f"fold of cycles, normal form (order {check.get('order', 5)})")
        bx.plot(
            v,
            onset - nf,
            "-.",
            color=colour,
            lw=1.2,
            label=f"normal form (order {check.get('order', 5)}), the map's values",
        )
    if len(fv):
        ax.plot(fv, fa, "s", ms=2.0, color="k", mfc="none", mew=0.5, label="AUTO: fold of cycles continued")
    if len(cv):
        bx.plot(cv[order], auto_width[order], "s", ms=4, color="k", mfc="none", label="AUTO's fold")
        at = "at AUTO's points"
        bx.plot(cv[order], nf_width[order], "x", ms=4, color=colour, label=f"normal form (order {check['order']}) {at}")
        if check["order"] != 5:
            bx.plot(cv[order], fifth_width[order], "+", ms=5, color="0.4", label=f"normal form (order 5) {at}")
    if not (np.isfinite(nf).any() or len(fv)):
        bx.text(0.5, 0.5, "no fold of cycles on the map", transform=bx.transAxes, ha="center", va="center")
    else:
        bx.legend(fontsize=7, loc="best")
    bx.set_ylabel("band width (deg)\nonset - fold")
    bx.set_ylim(bottom=0)
    return {
        "band_nf_width_deg": onset - nf,
        "check_value": cv[order],
        "check_auto_width_deg": auto_width[order],
        "check_nf_width_deg": nf_width[order],
        "check_fifth_order_width_deg": fifth_width[order],
    }


#: The two quantities of the uncertainty study: samples.csv column, axis label, colour.
UNCERTAINTY_QUANTITIES = (
    ("onset_deg", "onset (deg)", "C0"),
    ("beta_amp", r"fifth-order $\beta$ amplitude (rad)", "C2"),
)
#: The outputs of the Sobol' bars: uncertainty.json's "sobol" key
#: (wingrock.studies.parameter_studies.SOBOL_OUTPUTS), legend label, colour.
SOBOL_BARS = (
    ("onset_censored_deg", "censored onset", "C0"),
    ("beta_amp", "beta amplitude", "C2"),
)


def _histogram(ax, x, quantiles, label, colour):
    """Counts of the finite ``x`` with the 5, 50 and 95 % quantiles of uncertainty.json marked."""
    x = _finite(x)
    if len(x) < 2 or quantiles is None:
        return None
    edges = np.histogram_bin_edges(x, bins="auto")
    counts, _ = np.histogram(x, edges)
    ax.stairs(counts, edges, fill=True, color=colour, alpha=0.6)
    for q, ls in (("q05", ":"), ("q50", "-"), ("q95", ":")):
        ax.axvline(
            quantiles[q],
            color="k",
            ls=ls,
            lw=1.0,
            label=f"{int(q[1:])} %: {quantiles[q]:.4g} $\\pm$ {1.96 * quantiles[q + '_se']:.2g}",
        )
    ax.set_xlabel(label)
    ax.set_ylabel("samples")
    ax.set_ylim(0, 1.45 * counts.max())  # room for the legend above the bars
    ax.legend(fontsize=7, loc="upper right", ncol=1)
    return edges, counts


def fig_uncertainty(samples, summary):
    """Beyond the paper: the uncertainty study (``samples``: samples.csv, ``summary``: uncertainty.json):
    histograms over the A sample of the onset and of the fifth-order beta amplitude at the limit-cycle angle
    with the 5, 50 and 95 % quantiles (and 1.96 bootstrap standard errors), and the first-order and total
    Sobol' indices of the onset censored to the validity range and of the amplitude (:data:`SOBOL_BARS`, over
    every block) with 1.96-standard-error bars per uncertain number, the sum of the first-order indices in the
    legend. A quantity without data (a null in the summary) gets a note instead of its histogram or bars."""
    fig, axes = plt.subplot_mosaic([["onset_deg", "beta_amp"], ["sobol", "sobol"]], figsize=(8.0, 6.5))
    matrix = np.asarray(samples.get("matrix", np.array([], dtype=str))).astype(str)
    A = matrix == "A"
    lc = summary.get("limit_cycle_deg")
    out = {}
    for key, label, colour in UNCERTAINTY_QUANTITIES:
        ax = axes[key]
        x = np.asarray(samples.get(key, np.full(len(matrix), np.nan)), dtype=float)[A]
        q = (summary.get("quantiles") or {}).get(key)
        title = (
            "onset"
            if key == "onset_deg"
            else (r"$\beta$ amplitude" + ("" if lc is None else rf" at $\alpha_0$ = {lc:.1f} deg"))
        )
        ax.set_title(f"{title}: {len(_finite(x))} of {int(A.sum())} samples", fontsize=9)
        hist = _histogram(ax, x, q, label, colour)
        if hist is None:
            reason = (
                "no samples"
                if not A.any()
                else {
                    "onset_deg": "no onset in (enough) samples",
                    "beta_amp": "no limit-cycle angle given"
                    if lc is None
                    else "no stable fifth-order cycle in (enough) samples",
                }[key]
            )
            _note(ax, reason + ":\nno distribution")
            edges, counts = np.array([]), np.array([])
        else:
            edges, counts = hist
        out[f"{key}_bin_left"], out[f"{key}_bin_right"], out[f"{key}_count"] = edges[:-1], edges[1:], counts
        out[f"{key}_quantile"] = np.array([np.nan if q is None else q[k] for k in ("q05", "q50", "q95")])
        out[f"{key}_quantile_se"] = np.array([np.nan if q is None else q[k + "_se"] for k in ("q05", "q50", "q95")])
    out["quantile_level"] = np.array([0.05, 0.5, 0.95])
    ax = axes["sobol"]
    names = [u["name"] for u in summary.get("uncertain", [])]
    x = np.arange(len(names))
    out["name"] = np.array(names, dtype=str)
    missing = []
    bars = [(output, index) for output in SOBOL_BARS for index in ("S1", "ST")]
    width = 0.8 / len(bars)
    for i, ((key, name, colour), index) in enumerate(bars):
        s = (summary.get("sobol") or {}).get(key) or {}
        value, se = s.get(index), s.get(f"{index}_se")
        column = f"{index}_{key}"
        if value is None or not names:
            out[column] = out[f"{column}_se"] = np.full(len(names), np.nan)
            if index == "S1":
                missing.append(
                    f"{name}: no indices ({s.get('missing', 0)} evaluations without a value, "
                    f"{s.get('blocks', 0)} blocks)"
                )
            continue
        value = np.array(value, dtype=float)
        se = np.array(se, dtype=float)
        total = f" (sum {s['S1_sum']:.2f}, se {s['S1_sum_se']:.2f})" if index == "S1" else ""
        ax.bar(
            x - 0.4 + (i + 0.5) * width,
            value,
            width,
            yerr=1.96 * se,
            capsize=2,
            color=colour,
            alpha=1.0 if index == "ST" else 0.5,
            hatch=None,
            error_kw={"lw": 0.8},
            label=f"{index}, {name}{total}",
        )
        out[column], out[f"{column}_se"] = value, se
    ax.axhline(0, color="k", lw=0.8)
    ax.set_xticks(x, names, fontsize=8, rotation=15)
    ax.set_ylabel("Sobol' index")
    ax.set_title(
        r"first-order (S1, light) and total (ST) Sobol' indices, $\pm$1.96 se"
        + "".join(f"\n{m}" for m in missing if names),
        fontsize=9,
    )
    if not names:
        _note(ax, "no uncertain numbers declared: no Sobol' indices")
    if ax.get_legend_handles_labels()[0]:  # below the figure: clear of the error bars
        fig.legend(*ax.get_legend_handles_labels(), loc="outside lower center", ncol=2, fontsize=8)
    probability = summary.get("regime_probability") or {}
    regimes = ", ".join(
        f"{k.replace('_', ' ')} {100 * p['p']:.0f} %"
        for k, p in sorted(probability.items(), key=lambda kp: (-kp[1]["p"], kp[0]))
        if p["p"] > 0
    )
    fig.suptitle(f"Uncertainty study: {summary.get('samples', 0)} samples" + (f" ({regimes})" if regimes else ""))
    return fig, out


def fig_readings(onsets, members, summary):
    """Beyond the paper: every reading of the garbled appendix. Left: histogram of the onset of every member
    (``onsets``: ensemble/onsets.csv, one row per linear class weighted by its members) over the validity
    range, with the consistent band (stated onset +- tolerance) shaded and the count without an onset stated.
    Right: the fifth-order beta amplitude at the limit-cycle angle of the consistent members (``members``:
    ensemble/members.csv) against their onset, with the named readings (``summary``: ensemble/summary.json)
    marked. Returns the figure and the plotted data (the consistent members)."""
    crit = summary["criteria"]
    onset = np.asarray(onsets["onset_deg"], dtype=float)
    size = np.asarray(onsets["size"], dtype=float)
    has = np.isfinite(onset)
    fig, (left, right) = plt.subplots(1, 2, figsize=(10.0, 4.2))
    lo, hi = (float(np.nanmin(onset)) if has.any() else 20.0), (float(np.nanmax(onset)) if has.any() else 40.0)
    left.hist(
        onset[has],
        bins=np.linspace(lo, hi, 81),
        weights=size[has],
        color="C0",
        alpha=0.8,
        label="members with an onset",
    )
    band = (crit["onset_deg"] - crit["onset_tolerance_deg"], crit["onset_deg"] + crit["onset_tolerance_deg"])
    left.axvspan(*band, color="C3", alpha=0.3, label=f"stated onset +- {crit['onset_tolerance_deg']:g} deg")
    left.set_xlabel(r"onset $\alpha_0^*$ (deg)")
    left.set_ylabel("members")
    left.set_title(f"{summary['members']} members, {summary['members_without_onset']} without an onset")
    left.legend(loc="upper left", fontsize=8)
    ok = np.asarray(members["consistent"], dtype=float) > 0
    amp = np.asarray(members["beta_amp"], dtype=float)
    mon = np.asarray(members["onset_deg"], dtype=float)
    shown = ok & np.isfinite(amp)
    right.plot(
        mon[shown],
        amp[shown],
        "o",
        ms=3,
        color="C0",
        alpha=0.6,
        label=f"consistent members ({int(ok.sum())}; {int((ok & ~np.isfinite(amp)).sum())} without a cycle)",
    )
    for k, (name, r) in enumerate(summary["readings"].items()):
        if r["beta_amp"] is not None:
            right.plot(
                r["onset_deg"],
                r["beta_amp"],
                "*",
                ms=13,
                color=f"C{k + 1}",
                mec="k",
                mew=0.6,
                label=f"{name}" + ("" if r["consistent"] else " (not consistent)"),
            )
        else:
            right.axvline(
                r["onset_deg"],
                color=f"C{k + 1}",
                ls="--",
                lw=1.0,
                label=f"{name}: no stable fifth-order cycle at {crit['limit_cycle_deg']:g} deg",
            )
    right.axvspan(*band, color="C3", alpha=0.12)
    right.set_xlabel(r"onset $\alpha_0^*$ (deg)")
    right.set_ylabel(rf"fifth-order $\beta$ amplitude at {crit['limit_cycle_deg']:g} deg (rad)")
    right.legend(loc="best", fontsize=8)
    table = {"member": np.asarray(members["member"])[ok], "onset_deg": mon[ok], "beta_amp": amp[ok]}
    return fig, table
