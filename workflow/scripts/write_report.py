"""Rule write_report: the replication report (paper beside ours, every reading)."""
from wingrock import report
from wingrock.pipeline import read_json, run_step


def main(sm):
    summaries = {r: read_json(p) for r, p in zip(sm.params.readings, sm.input.summaries)}
    with open(sm.output[0], "w", encoding="utf-8") as fh:
        fh.write(report.markdown(summaries, sm.params.cases))


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
