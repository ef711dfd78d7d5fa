"""Rule continue_fold_curve: AUTO's two-parameter continuation of the fold of cycles born at the map's first
Bautin point with p5 < 0, over the subcritical stretch next to it (fold_curve.csv; header only when the check
is off, the map has no such Bautin point or the normal form has no fold there)."""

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
    columns = {"value": [], "alpha0_deg": [], "period": []}
    start = None
    if config["auto_check"]:
        points = parameter_studies.map_points(model, name, values, [])
        points["kind"] = parameter_studies.criticality(points)
        start = parameter_studies.fold_start(parameter_studies.merge_map(model, name, points), points)
    if start is not None:
        value, second_range = start
        log.info("AUTO: the fold of cycles from %s = %.6g over [%.6g, %.6g]", name, value, *second_range)
        P = sp.Symbol("P", real=True)
        curve = continuation.fold_curve(
            eom.Y,
            list(eom.full_model(aircraft.load(sm.input.aircraft), symbols={name: P})),
            eom.a0,
            P,
            model.validity,
            value,
            second_range,
            timeout=sm.params.timeout,
        )
        columns = {"value": curve.second, "alpha0_deg": curve.alpha0_deg, "period": curve.period}
        log.info(
            "AUTO: %d points of the fold curve (fold at %.6f deg at the start)",
            len(curve.second),
            curve.fold_alpha0_deg,
        )
    else:
        log.info(
            "no fold curve (auto_check %s; no Bautin point with a fold of cycles on the map)", config["auto_check"]
        )
    write_table(sm.output.csv, columns, exact=True)


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
