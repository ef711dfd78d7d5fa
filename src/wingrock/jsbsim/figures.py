"""The figures of a JSBSim aircraft: the Dutch-roll eigenvalue along alpha0 (JSBSim's linearisation and the
project's two frames, the Hopf points) and JSBSim's open-loop time histories at the simulated angles."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402 - after selecting the Agg backend
import numpy as np  # noqa: E402

from wingrock.outputs.figures import save_figure, style  # noqa: E402

__all__ = ["fig_jsbsim_linear", "fig_jsbsim_histories"]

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
