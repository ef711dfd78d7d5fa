"""Rule continue_hopf_curve: AUTO's two-parameter continuation of the Hopf point in (alpha0, P) over the map's
range of P (hopf_curve.csv; header only when the check is off or there is no Hopf point)."""

import sympy as sp

from wingrock.files import read_json, write_table
from wingrock.inputs import aircraft
from wingrock.model import eom, parametric
from wingrock.numerics import continuation
from wingrock.pipeline import log, run_step
from wingrock.studies import parameter_studies


def main(sm):
    config = sm.params.map
    model = parametric.ParametricModel(read_json(sm.input.model))
    name, values = parameter_studies.map_axis(model, config, read_json(sm.input.sensitivity))
    columns = {"value": [], "alpha0_deg": [], "frequency": []}
    onset = parameter_studies.first_onset(model)
    if config["auto_check"] and onset is not None:
        ac = aircraft.load(sm.input.aircraft)
        P = sp.Symbol("P", real=True)
        rhs = eom.full_model(ac, symbols={name: P})
        curve = continuation.hopf_curve(
            eom.Y,
            list(rhs),
            eom.a0,
            P,
            model.validity,
            float(model.nominal[model.index[name]]),
            (float(values[0]), float(values[-1])),
            timeout=sm.params.timeout,
        )
        columns = {"value": curve.second, "alpha0_deg": curve.alpha0_deg, "frequency": curve.frequency}
        log.info("AUTO: %d points of the Hopf curve over %s", len(curve.second), name)
    else:
        log.info("no AUTO check (auto_check %s, onset %s)", config["auto_check"], onset)
    write_table(sm.output.csv, columns, exact=True)


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
