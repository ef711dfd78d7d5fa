"""Rule analyse_sensitivity: exact derivatives of the onset, of p1 and of the fifth-order beta amplitude with
respect to every number of the data file (sensitivity.csv ranked by the onset's, sensitivity.json)."""

from wingrock.files import read_json, write_json, write_table
from wingrock.model import parametric
from wingrock.pipeline import log, run_step
from wingrock.studies import parameter_studies


def main(sm):
    model = parametric.ParametricModel(read_json(sm.input.model))
    angle = parameter_studies.limit_cycle_angle(sm.params.limit_cycle_deg, sm.input.get("analysis"))
    rows, values = parameter_studies.sensitivity_rows(model, limit_cycle_deg=angle)
    write_table(sm.output.csv, {k: [r[k] for r in rows] for k in parameter_studies.SENSITIVITY_COLUMNS})
    write_json(
        {
            "reading": model.data["reading"],
            "limit_cycle_deg": angle,
            "values": values,
            "relative_change": parameter_studies.RELATIVE_CHANGE,
            "ranked": rows,
        },
        sm.output.json,
    )
    log.info("largest onset sensitivities: %s", [(r["name"], r["onset_deg_per_10pct"]) for r in rows[:5]])


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
