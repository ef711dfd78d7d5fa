"""Rule evaluate_ensemble: the nonlinear results of one chunk of the members that need them."""

from wingrock.files import read_json, read_table, write_json
from wingrock.inputs import aircraft
from wingrock.model import parametric
from wingrock.pipeline import log, run_step
from wingrock.studies import ensemble


def main(sm):
    cands = aircraft.candidates(sm.input.data)
    ens = ensemble.Ensemble(cands, parametric.ParametricModel(read_json(sm.input.model)))
    ac = aircraft.parse(sm.input.data)
    crit = ensemble.criteria(sm.params.ensemble, ac.stated)
    scans = [read_table(f) for f in sm.input.scans]
    members = ensemble.members_to_evaluate(ens, scans, next(iter(ac.readings)))
    k, n = int(sm.wildcards.chunk), sm.params.chunks
    mine = members[k::n]
    rows = ensemble.evaluate_members(ens, ens.choices(mine), crit, progress=log.info)
    write_json({"rows": rows}, sm.output.json, exact=True)


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
