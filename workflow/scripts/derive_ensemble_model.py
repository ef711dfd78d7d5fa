"""Rule derive_ensemble_model: the parametric model of the union of every declared candidate's terms."""

from wingrock.files import write_json
from wingrock.inputs import aircraft
from wingrock.model import parametric
from wingrock.pipeline import log, run_step


def main(sm):
    cands = aircraft.candidates(sm.input.data)
    if cands is None:
        write_json(
            {
                "statement": f"{sm.input.data} declares no [candidates] section: there is no ensemble of "
                "readings to evaluate."
            },
            sm.output.json,
        )
        log.info("no candidates declared")
        return
    model = parametric.ParametricModel.derive(cands.union)
    write_json(model.to_dict(), sm.output.json, exact=True)
    log.info("%d members, %d numbers in the union's model", cands.size, len(model.names))


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
