"""Rule scan_ensemble: one chunk of the linear classes of the ensemble of readings (wingrock.studies.ensemble)."""

import numpy as np

from wingrock.files import read_json, write_table
from wingrock.inputs import aircraft
from wingrock.model import parametric
from wingrock.pipeline import chunk, log, run_step
from wingrock.studies import ensemble


def main(sm):
    cands = aircraft.candidates(sm.input.data)
    ens = ensemble.Ensemble(cands, parametric.ParametricModel(read_json(sm.input.model)))
    crit = ensemble.criteria(sm.params.ensemble, aircraft.parse(sm.input.data).stated)
    mine = chunk(ens.n_classes, sm.params.ensemble["chunk_classes"], int(sm.wildcards.chunk))
    classes = np.arange(mine.start, mine.stop)
    scan = ensemble.scan_classes(ens, classes, crit)
    log.info(
        "%d classes, %d with an onset, %d pass the linear criteria",
        len(classes),
        np.isfinite(scan["onset_deg"]).sum(),
        scan["linear_consistent"].sum(),
    )
    write_table(
        sm.output.csv,
        {
            "class": classes,
            "size": ens.class_sizes()[classes],
            **{k: scan[k] for k in ("onset_deg", "crossings", "re_stable", "re_wing_rock")},
            "linear_consistent": scan["linear_consistent"].astype(int),
        },
        exact=True,
    )


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
