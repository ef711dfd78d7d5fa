"""Rule write_report: the report of the aircraft (its regime, its numbers, stated results beside ours)."""

from wingrock.files import read_json
from wingrock.inputs import aircraft
from wingrock.outputs import report
from wingrock.pipeline import run_step


def main(sm):
    summaries = {r: read_json(p) for r, p in zip(sm.params.readings, sm.input.summaries)}
    ac = aircraft.load(sm.input.aircraft)
    with open(sm.output[0], "w", encoding="utf-8") as fh:
        fh.write(report.markdown(summaries, ac.source, ac.name, read_json(sm.input.sensitivity)))


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
