"""Rule model_jsbsim: the project's frames of a JSBSim aircraft at one angle: the local polynomial fit of its
tables (a data file of the project's format), the theory at the default order, and the project's simulations
of the paper's frame (tables, fit) and of the extended frame (tables) (wingrock.jsbsim.analysis.frame_models)."""

import numpy as np

from wingrock.files import read_json, write_json, write_table
from wingrock.jsbsim import analysis, fdm
from wingrock.pipeline import log, run_step


def main(sm):
    cfg = sm.params.cfg
    alpha0 = float(sm.wildcards.alpha0)
    model = read_json(sm.input.model)
    onsets = read_json(sm.input.onsets)
    study = analysis.Study(model["aircraft"], model["open_loop"], cfg["altitude_ft"], *cfg["speed_scan_fps"])
    columns = ("beta", "phi", "theta")
    names = ("table", "fit", "extended")
    try:
        if onsets["reference_deg"] is None:
            raise fdm.TrimFailed(onsets["statement"])
        results, histories = analysis.frame_models(
            study, alpha0, onsets["reference_deg"], cfg["simulation"], sm.output.data
        )
    except fdm.TrimFailed as err:  # a statement, not a failed build
        sm_out = {"alpha0_deg": alpha0, "trimmed": False, "statement": f"no trim: {err}"}
        write_json(sm_out, sm.output.json)
        write_table(sm.output.csv, {"t": [], **{f"{c}_{m}": [] for m in names for c in columns}})
        open(sm.output.data, "w", encoding="utf-8").write(f"# no trim at {alpha0:g} deg: {err}\n")
        log.info("%.1f deg: no trim: %s", alpha0, err)
        return
    results["trimmed"] = True
    write_json(results, sm.output.json)
    t = max((h["t"] for h in histories.values()), key=len)
    table = {"t": t}
    for name in names:
        h = histories[name]
        for c in columns:
            table[f"{c}_{name}"] = np.concatenate([h[c], np.full(len(t) - len(h[c]), np.nan)])
    write_table(sm.output.csv, table)
    log.info(
        "%.1f deg: theory: %s; table model: %s; fit: %s",
        alpha0,
        results["theory"]["statement"],
        results["simulations"]["table"]["statement"],
        results["simulations"]["fit"]["statement"],
    )


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
