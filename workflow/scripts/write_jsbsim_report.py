"""Rule write_jsbsim_report: summary.json and report/jsbsim.md of a JSBSim aircraft (wingrock.jsbsim.report)."""

from pathlib import Path

from wingrock.files import read_json, write_json
from wingrock.jsbsim import report
from wingrock.pipeline import run_step


def main(sm):
    sims = [read_json(p) for p in sm.input.sims]
    models = [read_json(p) for p in sm.input.models]
    sweep = [read_json(p) for p in sm.input.sweep]
    summary = report.summary(
        read_json(sm.input.model), read_json(sm.input.trims), read_json(sm.input.onsets), sims, models, sweep
    )
    write_json(summary, sm.output.summary)
    Path(sm.output.report).parent.mkdir(parents=True, exist_ok=True)
    Path(sm.output.report).write_text(report.report(summary), encoding="utf-8")


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
