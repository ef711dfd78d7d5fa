"""Rule analyse_uncertainty: the evaluated design joined (samples.csv) and its statistics (uncertainty.json):
quantiles, regime probabilities, causes of missing results, the censored onsets and Sobol' indices over every
block, with standard errors."""

from wingrock.files import read_table, write_json, write_table
from wingrock.inputs import aircraft
from wingrock.pipeline import log, run_step
from wingrock.studies import parameter_studies


def main(sm):
    config = sm.params.uncertainty
    ac = aircraft.load(sm.input.aircraft)
    uncertain = parameter_studies.Uncertainty(ac.uncertainties(config["parameters"]))
    design = read_table(sm.input.design)
    chunks = [read_table(path) for path in sm.input.chunks]
    samples = parameter_studies.join_samples(design, chunks, list(uncertain))
    angle = parameter_studies.limit_cycle_angle(sm.params.limit_cycle_deg, sm.input.get("analysis"))
    summary = parameter_studies.analyse_samples(
        list(uncertain),
        uncertain,
        parameter_studies.sample_rows(samples),
        config["samples"],
        config["seed"],
        angle,
        (ac.validity["alpha0_min"], ac.validity["alpha0_max"]),
    )
    write_table(sm.output.samples, samples, exact=True)
    write_json(summary, sm.output.json)
    log.info("quantiles %s; regimes %s", summary["quantiles"], summary["regime_probability"])


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
