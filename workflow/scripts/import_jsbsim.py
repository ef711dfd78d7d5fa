"""Rule import_jsbsim: the aircraft's aerodynamics from its XML and its open-loop variant (wingrock.jsbsim)."""

from wingrock.files import write_json
from wingrock.jsbsim import analysis
from wingrock.pipeline import log, run_step


def main(sm):
    model = analysis.import_aircraft(sm.params.aircraft, sm.params.out_dir)
    write_json(model, sm.output.model)
    aero = model["aero"]
    log.info("%s: %d functions; held at trim: %s", aero["name"], len(aero["functions"]), ", ".join(aero["held"]))


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
