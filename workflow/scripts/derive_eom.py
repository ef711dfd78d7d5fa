"""Rule derive_eom: Lagrange's equations truncated at third order (Eq. 8)."""

import time

from wingrock.files import write_json
from wingrock.inputs import aircraft
from wingrock.model import eom
from wingrock.pipeline import log, run_step


def main(sm):
    ac = aircraft.load(sm.input.aircraft)
    start = time.perf_counter()
    cubic = eom.derive_cubic(ac, sm.params.kinematics)
    log.info(
        "Eq. 8 derived in %.1f s (%s kinematics): %s",
        time.perf_counter() - start,
        cubic.kinematics,
        ", ".join(f"{e} {len(t)} terms" for e, t in cubic.terms.items()),
    )
    write_json(eom.to_dict(cubic, ac.reading), sm.output.json)


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
