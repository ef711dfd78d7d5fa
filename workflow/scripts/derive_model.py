"""Rule derive_model: the parametric model of the selected reading (wingrock.model.parametric), once per aircraft."""

from wingrock.files import write_json
from wingrock.inputs import aircraft
from wingrock.model import parametric
from wingrock.pipeline import log, run_step
from wingrock.studies import parameter_studies


def main(sm):
    # to the order of the map's fold of cycles; the other studies truncate it to the fifth order
    order = max(parametric.ORDER, parameter_studies.FOLD_ORDER)
    model = parametric.ParametricModel.derive(aircraft.load(sm.input.aircraft), order=order)
    write_json(model.to_dict(), sm.output.json, exact=True)
    log.info("%d numbers, %d monomials to order %d", len(model.names), len(model.exponents), model.order)


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
