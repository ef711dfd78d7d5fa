"""Rule merge_map: the chunks of the stability map joined (map.csv: the onset curve; map_grid.csv: the
fifth-order beta amplitude over (P, alpha0)), the Bautin points, the bistable band below a subcritical onset and the
checks of the onset curve and of the fold of cycles against AUTO (map.json)."""

import numpy as np

from wingrock.files import read_json, read_table, write_json, write_table
from wingrock.model import parametric
from wingrock.pipeline import log, run_step
from wingrock.studies import parameter_studies


def main(sm):
    model = parametric.ParametricModel(read_json(sm.input.model))
    chunks = [read_json(path) for path in sm.input.chunks]
    name = chunks[0]["parameter"]
    alpha0 = np.array(chunks[0]["alpha0_deg"])
    points = {
        k: np.concatenate([np.array(c[k], dtype=float) for c in chunks])
        for k in ("value", *parameter_studies.MAP_COLUMNS)
    }
    amp = np.concatenate([np.array(c["beta_amp"], dtype=float).reshape(-1, len(alpha0)) for c in chunks])
    kind = parameter_studies.criticality(points)
    summary = parameter_studies.merge_map(model, name, {**points, "beta_amp": amp}, kind)
    summary["auto_check"] = parameter_studies.auto_check(read_table(sm.input.hopf_curve), model, name)
    fold_curve = read_table(sm.input.fold_curve)
    first = next((b["value"] for b in summary["bautin"] if b["fold_of_cycles"]), None)
    summary["fold_check"] = parameter_studies.fold_check(fold_curve, model, name, first)
    summary["bistable"] = parameter_studies.bistable_band({**points, "kind": kind}, fold_curve, name)
    summary["alpha0_deg"] = [float(alpha0[0]), float(alpha0[-1])]
    write_table(sm.output.csv, {**points, "kind": kind})
    write_table(
        sm.output.grid,
        {
            "value": np.repeat(points["value"], len(alpha0)),
            "alpha0_deg": np.tile(alpha0, len(points["value"])),
            "beta_amp": amp.ravel(),
        },
    )
    write_json(summary, sm.output.json)
    log.info(
        "map over %s: stretches %s, Bautin points %s, AUTO check %s, fold check %s, bistable %s",
        name,
        summary["stretches"],
        summary["bautin"],
        summary["auto_check"],
        summary["fold_check"]["max_abs_difference_deg"],
        summary["bistable"],
    )


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
