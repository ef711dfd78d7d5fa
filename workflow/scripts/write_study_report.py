"""Rule write_study_report: the parameter studies for a reader (study/report.md)."""

from wingrock.files import read_json
from wingrock.outputs import report
from wingrock.pipeline import run_step


def main(sm):
    with open(sm.output[0], "w", encoding="utf-8") as fh:
        fh.write(
            report.study_markdown(
                read_json(sm.input.sensitivity), read_json(sm.input.map), read_json(sm.input.uncertainty)
            )
        )


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
