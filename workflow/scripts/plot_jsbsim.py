"""Rule plot_jsbsim: fig_jsbsim_linear and fig_jsbsim_histories (wingrock.jsbsim.figures)."""

from pathlib import Path

import numpy as np

from wingrock.files import read_json, read_table, write_table
from wingrock.jsbsim import figures
from wingrock.pipeline import run_step


def main(sm):
    linear_stem, histories_stem, bifurcation_stem, sensitivity_stem = (
        str(Path(out[0]).with_suffix(""))
        for out in (sm.output.linear, sm.output.histories, sm.output.bifurcation, sm.output.sensitivity)
    )
    linear = read_table(sm.input.linear)
    onsets = read_json(sm.input.onsets)
    figures.fig_jsbsim_linear(linear, onsets, linear_stem)
    plotted = figures.fig_jsbsim_bifurcation([read_json(p) for p in sm.input.sweep], onsets, bifurcation_stem)
    write_table(f"{bifurcation_stem}.csv", plotted)
    write_table(f"{sensitivity_stem}.csv", figures.fig_jsbsim_sensitivity(onsets["sensitivity"], sensitivity_stem))
    write_table(f"{linear_stem}.csv", linear)
    histories = {Path(p).stem: read_table(p) for p in sm.input.sims}
    models = {Path(p).stem: read_table(p) for p in sm.input.models}
    figures.fig_jsbsim_histories(histories, models, histories_stem)
    columns = {}
    for angle, h in sorted(histories.items(), key=lambda kv: float(kv[0])):
        columns.update({f"t_{angle}": h["t"], f"beta_{angle}": h["beta"], f"phi_{angle}": h["phi"]})
        m = models[angle]
        columns.update({f"t_model_{angle}": m["t"], **{f"{k}_{angle}": m[k] for k in m if k != "t"}})
    write_table(f"{histories_stem}.csv", {k: np.asarray(v) for k, v in columns.items()})


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
