"""Rule evaluate_samples: one chunk of the design's variants (onset, regime, p1, fifth-order limit cycle)."""

from wingrock.files import read_json, read_table, write_table
from wingrock.model import parametric
from wingrock.pipeline import chunk, log, run_step
from wingrock.studies import parameter_studies


def main(sm):
    model = parametric.ParametricModel(read_json(sm.input.model))
    design = read_table(sm.input.design)
    mine = chunk(len(design["row"]), sm.params.rows, int(sm.wildcards.chunk))
    angle = parameter_studies.limit_cycle_angle(sm.params.limit_cycle_deg, sm.input.get("analysis"))
    P = parameter_studies.design_parameters(model, design)[mine.start : mine.stop]
    rows = parameter_studies.evaluate_rows(model, P, limit_cycle_deg=angle, progress=log.info)
    write_table(sm.output.csv, {"row": list(mine), **parameter_studies.result_table(rows)}, exact=True)


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
