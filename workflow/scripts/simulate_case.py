"""Rule simulate_case: both models and the analytic solution at one alpha0 (Sec. III.C, IV)."""

import numpy as np

from wingrock.files import read_json, write_json, write_table
from wingrock.inputs import aircraft
from wingrock.inputs.angles import angle_key
from wingrock.numerics import compiled, responses
from wingrock.paper.parameters import Parameters
from wingrock.pipeline import log, run_step

#: Analytic histories stored beside the simulated ones.
ANALYTIC = ("beta", "phi", "theta", "A1", "A3", "C", "C_small_modulus", "phi_amp", "theta_offset")


def main(sm):
    ac = aircraft.load(sm.input.aircraft)
    generated = read_json(sm.input.generated)
    alpha0 = float(sm.wildcards.alpha0)
    settings = responses.Settings.from_config(sm.params.simulation)
    attitude = compiled.initial_attitude(sm.params.simulation["initial_attitude"], ac.stated)
    fields = compiled.Models.from_dict(generated["models"])
    log.info("loaded both right-hand sides in %.1f s", fields.full.compile_time + fields.cubic.compile_time)
    runs = responses.simulate_models(fields, alpha0, attitude, settings)
    for name, (sim, _result) in runs.items():
        log.info("%s at %.1f deg: %s (%.2f s wall)", name, alpha0, sim.message, sim.wall_time)
    case = {name: result for name, (_, result) in runs.items()}
    t = compiled.output_grid(settings.t_end, settings.dt)
    # histories on the full output grid (nan after an early stop)
    histories = {}
    for name, (sim, _) in runs.items():
        tag = "full" if name == "numerical" else "cubic"
        for state in ("beta", "phi", "theta"):
            values = np.full(t.size, np.nan)
            values[: sim.t.size] = sim[state]
            histories[f"{state}_{tag}"] = values

    par = Parameters(generated["parameters"]).parameters_or_none(alpha0)
    try:
        if par is None:
            raise ValueError("no lateral oscillation (omega1^2 <= 0): the theory has no solution here")
        resp, measured = responses.analytic_response(par, fields, alpha0, attitude, settings)
    except ValueError as err:  # a regime the analytic solution does not cover: say so, keep the simulations
        log.info("no analytic solution at %.1f deg: %s", alpha0, err)
        case["analytic_time_history"] = {"limit_cycle": False, "envelope": "none", "reason": str(err)}
        histories.update({f"{state}_analytic": np.full(t.size, np.nan) for state in ANALYTIC})
        histories["C_full"] = np.full(t.size, np.nan)
    else:
        reference = "numerical" if runs["numerical"][0].ok else "numerical_cubic"
        case["analytic_time_history"] = measured
        case["errors"] = {**responses.errors(measured, runs[reference][1]), "reference": reference}
        histories.update({f"{state}_analytic": getattr(resp, state) for state in ANALYTIC})
        # the simulated third mode: the roll angle averaged over one Dutch-roll period
        histories["C_full"] = responses.slow_part(t, histories["phi_full"], 2 * np.pi / par["omega1"])
        case["third_mode"] = responses.third_mode(t, histories["C_full"], resp.C)
    every = sm.params.simulation["store_every"]
    write_table(sm.output.csv, {"t": t[::every], **{k: v[::every] for k, v in histories.items()}})
    write_json({"cases": {angle_key(alpha0): case}}, sm.output.json)


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
