"""Rule analyse_ensemble: counts, consistency, spreads and influences of the ensemble of readings."""

import numpy as np

from wingrock.files import read_json, read_table, write_json, write_table
from wingrock.inputs import aircraft
from wingrock.model import parametric
from wingrock.pipeline import log, run_step
from wingrock.studies import ensemble


def main(sm):
    model = read_json(sm.input.model)
    if "statement" in model:
        write_json({"statement": model["statement"], "members": 0}, sm.output.json)
        for path in (sm.output.members, sm.output.onsets):
            write_table(path, {"member": []})
        return
    cands = aircraft.candidates(sm.input.data)
    ens = ensemble.Ensemble(cands, parametric.ParametricModel(model))
    ac = aircraft.parse(sm.input.data)
    crit = ensemble.criteria(sm.params.ensemble, ac.stated)
    scans = [read_table(f) for f in sm.input.scans]
    scan = {k: np.concatenate([s[k] for s in scans]) for k in scans[0]}
    scan["linear_consistent"] = scan["linear_consistent"].astype(bool)
    rows = sorted((r for f in sm.input.members for r in read_json(f)["rows"]), key=lambda r: r["member"])
    summary = ensemble.summarise(ens, scan, rows, next(iter(ac.readings)), list(ac.readings), crit)
    write_json(summary, sm.output.json)
    cols = [
        "member",
        "labels",
        "consistent",
        "onset_within",
        "stable",
        "wing_rock",
        "regime",
        "onset_deg",
        "p1",
        "beta_amp",
        "phi_amp",
        "theta_mean",
        "re_stable",
        "re_wing_rock",
        "wing_rock_beta_amp",
    ]
    write_table(
        sm.output.members,
        {c: [np.nan if r[c] is None else (int(r[c]) if isinstance(r[c], bool) else r[c]) for r in rows] for c in cols},
    )
    write_table(
        sm.output.onsets,
        {k: scan[k] for k in ("class", "size", "onset_deg", "crossings", "re_stable", "re_wing_rock")}
        | {"linear_consistent": scan["linear_consistent"].astype(int)},
    )
    log.info("%d members, %d consistent", summary["members"], summary["consistent_members"])


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
