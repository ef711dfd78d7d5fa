"""Rule generate_code: the compiled right-hand sides of both models and the sources of the MTS parameters of
one reading, so that the simulate_case jobs need no sympy (and find both fields compiled in the cache)."""

from wingrock.files import read_json, write_json
from wingrock.inputs import aircraft
from wingrock.model import eom
from wingrock.numerics import compiled
from wingrock.paper import mts, predict
from wingrock.pipeline import log, run_step


def main(sm):
    ac = aircraft.load(sm.input.aircraft)
    cubic = eom.from_dict(read_json(sm.input.coefficients))
    amp = mts.AmplitudeEquations.from_dict(read_json(sm.input.amplitude_equations))
    fields = compiled.Models.derive(ac, cubic)
    log.info(
        "generated and compiled both right-hand sides in %.1f s", fields.full.compile_time + fields.cubic.compile_time
    )
    write_json({"models": fields.to_dict(), "parameters": predict.sources(cubic, amp)}, sm.output.json)


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
