"""Rule simulate_case: both models and the analytic solution at one alpha0 (Sec. III.C, IV)."""
import numpy as np

from wingrock import aircraft, cases, eom, mts, predict
from wingrock.pipeline import angle_key, log, read_json, run_step, write_json, write_table


def main(sm):
    ac = aircraft.load(sm.input.aircraft)
    cubic = eom.from_dict(read_json(sm.input.coefficients))
    amp = mts.AmplitudeEquations.from_dict(read_json(sm.input.amplitude_equations))
    alpha0 = float(sm.wildcards.alpha0)
    settings = cases.Settings.from_config(sm.params.simulation)
    attitude = sm.params.simulation["initial_attitude"]
    models = cases.Models(ac, cubic)
    log.info("compiled both right-hand sides in %.1f s", models.full.compile_time + models.cubic.compile_time)
    runs = cases.simulate_models(models, alpha0, attitude, settings)
    for name, (sim, result) in runs.items():
        log.info("%s at %.1f deg: %s (%.2f s wall)", name, alpha0, sim.message, sim.wall_time)
    par = predict.Predictor(ac, cubic, amp).parameters(alpha0)
    resp, measured = cases.analytic_response(par, models, alpha0, attitude, settings)
    reference = "numerical" if runs["numerical"][0].ok else "numerical_cubic"
    case = {name: result for name, (_, result) in runs.items()}
    case["analytic_time_history"] = measured
    case["errors"] = {**cases.errors(measured, runs[reference][1]), "reference": reference}

    # histories on the full output grid (nan after an early stop)
    histories = {}
    for name, (sim, _) in runs.items():
        tag = "full" if name == "numerical" else "cubic"
        for state in ("beta", "phi", "theta"):
            values = np.full(resp.t.size, np.nan)
            values[: sim.t.size] = sim[state]
            histories[f"{state}_{tag}"] = values
    for state in ("beta", "phi", "theta", "A1", "A3", "C", "C_small_modulus", "phi_amp", "theta_offset"):
        histories[f"{state}_analytic"] = getattr(resp, state)
    # the simulated third mode: the roll angle averaged over one Dutch-roll period
    histories["C_full"] = cases.slow_part(resp.t, histories["phi_full"], 2 * np.pi / par["omega1"])
    case["third_mode"] = cases.third_mode(resp.t, histories["C_full"], resp.C)
    every = sm.params.simulation["store_every"]
    write_table(sm.output.csv, {"t": resp.t[::every], **{k: v[::every] for k, v in histories.items()}})
    write_json({"cases": {angle_key(alpha0): case}}, sm.output.json)


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
