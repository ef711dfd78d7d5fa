"""One fixed matplotlib style and byte-reproducible figure files.

Every figure of the replication (Figs. 2-7 of Go & Ramnath) is drawn with
:data:`STYLE` and written with :func:`save_figure`, which produces ``stem.png``
and ``stem.pdf`` whose bytes depend only on the figure and the pinned
environment: no creation dates, no software stamp in the PNG, a fixed SVG hash
salt and TrueType (Type 42) fonts from the DejaVu family that matplotlib ships.
"""

from contextlib import contextmanager
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402 - after selecting the Agg backend
import numpy as np  # noqa: E402

from .files import read_table, write_table  # noqa: E402,F401 - the notebooks read and write tables here
from .pitchfork import branches  # noqa: E402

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
            ax.plot(br.parameter, y, style, color="k",
                    label=f"{br.name}, {'stable' if stable else 'unstable'}")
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
    table = {"vartheta": s, "A3_trivial": brs[0].amplitude, "trivial_stable": brs[0].stable.astype(float),
             "A3_cycle": _on_grid(s, brs[1]), "cycle_stable": _on_grid(s, brs[1], "stable")}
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
        envelopes = {"beta": (h["A1_analytic"], 0 * h["t"]), "phi": (h["phi_amp_analytic"], h["C_analytic"]),
                     "theta": (0 * h["t"], h["theta_offset_analytic"])}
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
    axes[0, -1].legend(loc="lower right", fontsize=7)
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
    top.legend(loc="upper right", fontsize=8)
    bottom.plot(h["t"], h["C_full"], color="k", lw=0.8, label=r"$\phi$ averaged over a Dutch-roll period, numerical")
    bottom.plot(h["t"], h["C_analytic"], color="C3", lw=1.5, label="Eq. 32 (cn)")
    bottom.plot(h["t"], h["C_small_modulus_analytic"], color="C0", lw=1.0, ls="--", label="Eq. 36")
    bottom.set_ylabel("C (rad)")
    bottom.set_xlabel("t (s)")
    bottom.legend(loc="lower right", fontsize=7)
    top.set_title(rf"Fig. 7: third mode and roll response at $\alpha_0$ = {angle} deg")
    table = {"t": h["t"], "phi_full": h["phi_full"], "C_full": h["C_full"], "C": h["C_analytic"],
             "C_small_modulus": h["C_small_modulus_analytic"]}
    return fig, table


#: Higher orders of the amplitude equation drawn beside the paper's (orders.csv columns, label, colour).
ORDERS = (("third_order", "exact third order", "C1"), ("fifth_order", "fifth order", "C2"))


def fig_bifurcation(branch, comparison, orders, sweep, tolerance, alpha_range):
    """Beyond the paper: the continued wing-rock branch (AUTO), the analytic amplitude sqrt(-mu/(2 p1)), the
    exact third and the fifth order (``orders``: orders.csv) and long simulations, with each theory's error
    against continuation; without a branch (no onset) the axes span ``alpha_range`` (deg) and say so."""
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(7.0, 6.0), height_ratios=(2, 1))
    a, amp, stable = branch["alpha0_deg"], branch["beta_amp"], branch["stable"] > 0.5
    top.plot(a, np.where(stable, amp, np.nan), color="k", label="continuation (AUTO), stable")
    top.plot(a, np.where(~stable, amp, np.nan), color="k", ls="--", label="continuation (AUTO), unstable")
    top.plot(comparison["alpha0_deg"], comparison["beta_amp_analytic"], color="C3", ls="--",
             label=r"paper's MTS $\sqrt{-\mu/(2p_1)}$")
    for key, label, colour in ORDERS:
        top.plot(orders["alpha0_deg"], orders[f"beta_amp_{key}"], color=colour, ls="-.", lw=1.0, label=label)
    if not len(a):
        top.text(0.5, 0.5, "no onset in the validity range: no branch", transform=top.transAxes, ha="center")
        top.set_xlim(*alpha_range)
    angles = sorted(float(k) for k in sweep)
    sims = [sweep[f"{x:.1f}"]["simulation_beta_amp"] for x in angles]
    top.plot(angles, [np.nan if s is None else s for s in sims], "o", mfc="none", color="C0",
             label="simulation (full model)")
    top.set_ylabel(r"$\beta$ amplitude (rad)")
    top.legend(fontsize=8)
    top.set_title("Wing-rock branch: continuation, theory and simulation")
    bottom.plot(comparison["alpha0_deg"], 100 * comparison["relative_error"], color="C3", label="paper's MTS")
    for key, label, colour in ORDERS:
        bottom.plot(orders["alpha0_deg"], 100 * orders[f"relative_error_{key}"], color=colour, ls="-.", lw=1.0,
                    label=label)
    bottom.axhspan(-100 * tolerance, 100 * tolerance, color="0.85", label=f"within {100 * tolerance:.0f}%")
    bottom.set_ylabel("error against AUTO (%)")
    bottom.set_xlabel(r"$\alpha_0$ (deg)")
    bottom.legend(fontsize=7, ncol=2)
    table = {"alpha0_deg": a, "beta_amp_continuation": amp, "stable": branch["stable"],
             "beta_amp_analytic": comparison["beta_amp_analytic"],
             "relative_error": comparison["relative_error"],
             "orders_alpha0_deg": orders["alpha0_deg"],
             **{f"beta_amp_{key}": orders[f"beta_amp_{key}"] for key, _, _ in ORDERS},
             "sweep_alpha0_deg": np.array(angles), "sweep_beta_amp_simulation": np.array(sims, dtype=float)}
    return fig, table
