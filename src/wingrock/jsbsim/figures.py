"""The figures of a JSBSim aircraft: the Dutch-roll eigenvalue along alpha0 (JSBSim's linearisation and the
project's two frames, the Hopf points) and JSBSim's open-loop time histories at the simulated angles."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402 - after selecting the Agg backend
import numpy as np  # noqa: E402

from wingrock.outputs.figures import save_figure, style  # noqa: E402

__all__ = [
    "fig_jsbsim_linear",
    "fig_jsbsim_histories",
    "fig_jsbsim_bifurcation",
    "fig_jsbsim_sensitivity",
    "OUTCOME_MARKERS",
]

_FRAMES = (
    ("jsbsim", "JSBSim linearisation", "k", "-"),
    ("extended", "extended frame", "C1", "--"),
    ("paper", "paper's frame (Eq. 7)", "C0", ":"),
)


def fig_jsbsim_linear(linear: dict, onsets: dict, stem: str):
    """Re and Im of the Dutch-roll eigenvalue against alpha0, the refined Hopf points marked."""
    with style():
        fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(6.0, 5.0))
        for key, label, color, ls in _FRAMES:
            ax1.plot(linear["alpha0_deg"], linear[f"{key}_re"], ls, color=color, label=label)
            ax2.plot(linear["alpha0_deg"], linear[f"{key}_im"], ls, color=color)
            for o in onsets["onsets"][key]:
                ax1.plot([o["refined_deg"]], [0.0], "o", color=color, mfc="none")
        ax1.axhline(0.0, color="0.5", lw=0.8)
        ax1.set_ylabel(r"Re $\lambda_{DR}$ (1/s)")
        ax2.set_ylabel(r"Im $\lambda_{DR}$ (rad/s)")
        ax2.set_xlabel(r"$\alpha_0$ (deg)")
        ax1.legend(loc="upper left")
        ax1.set_title("Dutch roll of the open-loop trims (circles: Hopf points)")
        save_figure(fig, stem)
        plt.close(fig)


def fig_jsbsim_histories(histories: dict, models: dict, stem: str):
    """beta and phi of JSBSim's open-loop simulations, one row per angle, with the project's extended frame
    (tables) and paper's frame (tables and polynomial fit) overlaid."""
    with style():
        n = len(histories)
        fig, axes = plt.subplots(n, 2, sharex=True, figsize=(8.0, 1.9 * n + 0.8), squeeze=False)
        for row, (angle, h) in zip(axes, sorted(histories.items(), key=lambda kv: float(kv[0]))):
            m = models.get(angle, {})
            for ax, var in zip(row, ("beta", "phi")):
                ax.plot(h["t"], np.degrees(h[var]), color="k", lw=0.8, label="JSBSim")
                if len(m.get("t", ())):
                    ax.plot(
                        m["t"],
                        np.degrees(m[f"{var}_extended"]),
                        color="C2",
                        lw=0.8,
                        label="extended frame, tables (constant V)",
                    )
                    ax.plot(m["t"], np.degrees(m[f"{var}_table"]), color="C0", lw=0.8, label="paper's frame, tables")
                    ax.plot(m["t"], np.degrees(m[f"{var}_fit"]), "--", color="C1", lw=0.8, label="paper's frame, fit")
                if not len(h["t"]):
                    ax.text(0.5, 0.5, "no trim at this angle (see the report)", transform=ax.transAxes, ha="center")
            row[0].set_ylabel(f"{angle} deg\n" + r"$\beta$ (deg)")
            row[1].set_ylabel(r"$\phi$ (deg)")
        axes[0, 0].set_title(r"$\beta$ from the trim with a small sideslip")
        axes[0, 1].set_title(r"$\phi$")
        for ax in axes[-1]:
            ax.set_xlabel("t (s)")
        handles, labels = axes[0, 0].get_legend_handles_labels()
        fig.legend(handles, labels, loc="outside lower center", ncol=2)
        save_figure(fig, stem)
        plt.close(fig)


#: Marker of each outcome of a JSBSim simulation (wingrock.jsbsim.analysis.OUTCOMES).
OUTCOME_MARKERS = {
    "sustained": ("o", "k", "sustained wing rock"),
    "grows": ("^", "C3", "still growing"),
    "decays": ("v", "C0", "still decaying"),
    "settles": ("x", "C2", "settles (amplitude 0)"),
    "departs": ("s", "C1", "departs"),
}


def fig_jsbsim_bifurcation(sweep: list[dict], onsets: dict, stem: str) -> dict:
    """JSBSim's beta and phi amplitude after the transient against alpha0, each point marked by what the
    motion does, with the Hopf points of JSBSim's linearisation and the paper frame's onset; returns the
    plotted data."""
    rows = sorted((r for r in sweep if r.get("trimmed", True)), key=lambda r: r["alpha0_deg"])
    data = {
        "alpha0_deg": np.array([r["alpha0_deg"] for r in rows]),
        "beta_amplitude_rad": np.array([r["beta_amplitude_rad"] for r in rows]),
        "phi_amplitude_rad": np.array([r["phi_amplitude_rad"] for r in rows]),
        "outcome": np.array([r["outcome"] for r in rows]),
    }
    with style():
        fig, axes = plt.subplots(2, 1, sharex=True, figsize=(6.0, 5.0))
        for ax, key, label in zip(axes, ("beta_amplitude_rad", "phi_amplitude_rad"), (r"$\beta$", r"$\phi$")):
            for kind, (marker, color, text) in OUTCOME_MARKERS.items():
                sel = data["outcome"] == kind
                if sel.any():
                    ax.plot(
                        data["alpha0_deg"][sel], np.degrees(data[key][sel]), marker, color=color, ls="none", label=text
                    )
            for frame, color, ls, text in (
                ("jsbsim", "k", "-", "Hopf points, JSBSim's linearisation"),
                ("paper", "C0", ":", "Hopf points, paper's frame"),
            ):
                for k, o in enumerate(onsets["onsets"][frame]):
                    ax.axvline(o["refined_deg"], color=color, ls=ls, lw=0.8, label=text if k == 0 else None)
            ax.set_ylabel(f"{label} amplitude (deg)")
        axes[0].set_title("JSBSim, open loop: amplitude after the transient")
        axes[1].set_xlabel(r"$\alpha_0$ (deg)")
        axes[0].legend(loc="upper left", fontsize=8)
        save_figure(fig, stem)
        plt.close(fig)
    return data


def fig_jsbsim_sensitivity(sensitivity: dict | None, stem: str) -> dict:
    """The shift of the extended frame's Hopf point for a 10 % larger function, one bar per function that
    moves it; returns the plotted data."""
    rows = [r for r in (sensitivity or {}).get("rows", []) if abs(r["dalpha_dlns_deg"]) > 1e-9]
    data = {
        "function": np.array([r["function"] for r in rows], dtype=str),
        "shift_10pct_deg": np.array([r["shift_10pct_deg"] for r in rows]),
    }
    with style():
        fig, ax = plt.subplots(figsize=(6.0, 0.35 * max(len(rows), 3) + 1.2))
        y = np.arange(len(rows))[::-1]
        ax.barh(y, data["shift_10pct_deg"], color=["C3" if v > 0 else "C0" for v in data["shift_10pct_deg"]])
        ax.set_yticks(y, [n.split("/")[-1] for n in data["function"]])
        ax.axvline(0.0, color="0.3", lw=0.8)
        ax.set_xlabel("shift of the onset for the function 10 % larger (deg)")
        title = (
            "no onset in the range" if not rows else f"the onset at {sensitivity['hopf_deg']:.2f} deg (extended frame)"
        )
        ax.set_title(f"Which table drives the onset: {title}")
        save_figure(fig, stem)
        plt.close(fig)
    return data
