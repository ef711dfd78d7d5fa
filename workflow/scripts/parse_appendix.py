"""Rule parse_appendix: the aircraft data file, one reading -> results/<aircraft>/aircraft/<reading>.json."""

from wingrock.files import write_json
from wingrock.inputs import aircraft
from wingrock.pipeline import log, run_step


def main(sm):
    ac = aircraft.parse(sm.input.data, sm.wildcards.reading)
    write_json(ac.to_dict(), sm.output.json)
    log.info(
        "%s, reading %s: %s", ac.source, ac.reading, ", ".join(f"{m} {len(t)} terms" for m, t in ac.moments.items())
    )


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
