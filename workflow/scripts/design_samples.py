"""Rule design_samples: Saltelli's design of the declared uncertainties (data file [uncertainty] and the
configuration) on a scrambled Sobol' sequence: design.csv, one row per variant."""

from wingrock.files import read_json, write_table
from wingrock.inputs import aircraft
from wingrock.model import parametric
from wingrock.pipeline import log, run_step
from wingrock.studies import parameter_studies


def main(sm):
    model = parametric.ParametricModel(read_json(sm.input.model))
    config = sm.params.uncertainty
    uncertain = parameter_studies.Uncertainty(aircraft.load(sm.input.aircraft).uncertainties(config["parameters"]))
    d = parameter_studies.design(model, uncertain, config["samples"], config["seed"])
    log.info("%d uncertain numbers, %d samples: %d variants", len(uncertain), config["samples"], len(d["P"]))
    write_table(sm.output.csv, parameter_studies.design_columns(model, d), exact=True)


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
