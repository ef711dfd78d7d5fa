"""Rule derive_mts: the MTS amplitude equations of Eq. 10 with symbolic coefficients (Sec. III.A)."""

import time

from wingrock.files import write_json
from wingrock.paper import mts
from wingrock.pipeline import log, run_step


def main(sm):
    start = time.perf_counter()
    amp = mts.eq10_amplitude_equations()
    log.info("MTS amplitude equations derived in %.1f s", time.perf_counter() - start)
    write_json(amp.to_dict(), sm.output.json)


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
