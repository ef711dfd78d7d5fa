"""Rule write_ensemble_report: the ensemble of readings for a reader (ensemble/report.md)."""

from wingrock.files import read_json
from wingrock.outputs import report
from wingrock.pipeline import run_step


def main(sm):
    summary = read_json(sm.input.summary)
    with open(sm.output[0], "w", encoding="utf-8") as fh:
        if "statement" in summary:
            fh.write("# Every reading of the garbled data\n\n" + summary["statement"] + "\n")
        else:
            fh.write(report.ensemble_report(summary, read_json(sm.input.extremes)["extremes"]))


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
