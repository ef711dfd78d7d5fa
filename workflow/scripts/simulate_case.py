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
    reference = runs["numerical"][1] if runs["numerical"][0].ok else runs["numerical_cubic"][1]
    case = {name: result for name, (_, result) in runs.items()}
    case["analytic_time_history"] = measured
    case["errors"] = cases.errors(measured, reference)

    # time histories, sampled every `store_every` output steps
    every = sm.params.simulation["store_every"]
    columns = {"t": resp.t[::every]}
    for name, (sim, _) in runs.items():
        tag = "full" if name == "numerical" else "cubic"
        for state in ("beta", "phi", "theta"):
            values = np.full(resp.t.size, np.nan)
            values[: sim.t.size] = sim[state]
            columns[f"{state}_{tag}"] = values[::every]
    for state in ("beta", "phi", "theta", "A1", "A3", "C", "C_small_modulus", "phi_amp", "theta_offset"):
        columns[f"{state}_analytic"] = getattr(resp, state)[::every]
    # the simulated third mode: the roll angle averaged over one Dutch-roll period
    phi = np.full(resp.t.size, np.nan)
    phi[: runs["numerical"][0].t.size] = runs["numerical"][0]["phi"]
    slow = cases.slow_part(resp.t, phi, 2 * np.pi / par["omega1"])
    columns["C_full"] = slow[::every]
    write_table(sm.output.csv, columns)

    case["errors"]["reference"] = "numerical" if runs["numerical"][0].ok else "numerical_cubic"
    case["third_mode"] = cases.third_mode(resp.t, slow, resp.C)
    write_json({"cases": {angle_key(alpha0): case}}, sm.output.json)


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
