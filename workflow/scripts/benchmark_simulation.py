"""Rule benchmark_simulation: the 31 deg case with the compiled and with a plain-lambdify rhs."""

import math

from wingrock.files import write_json
from wingrock.inputs import aircraft
from wingrock.model import eom
from wingrock.numerics import compiled, simulate
from wingrock.pipeline import log, run_step


def main(sm):
    ac = aircraft.load(sm.input.aircraft)
    alpha0, s = float(sm.wildcards.alpha0), sm.params.simulation
    y0, _ = compiled.initial_states(
        float(eom.Constants.of(ac).gV), alpha0, compiled.initial_attitude(s["initial_attitude"], ac.stated)
    )
    result = simulate.benchmark(
        eom.Y,
        eom.as_floats(eom.full_model(ac)),
        y0,
        s["t_end_s"],
        params=(eom.a0,),
        param_values=[math.radians(alpha0)],
        rtol=s["rtol"],
        atol=s["atol"],
        dt=s["dt_s"],
        repeat=3,
    )
    log.info("full model at %.1f deg over %g s: %s", alpha0, s["t_end_s"], result)
    write_json(result, sm.output.json)


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
