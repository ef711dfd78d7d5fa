"""Rule tabulate_coefficients: Eq. 8 coefficients over the alpha0 grid (CSV) and for a reader at the
simulated angles (Markdown)."""

import math

from wingrock.files import read_json, write_table
from wingrock.inputs import aircraft
from wingrock.model import eom
from wingrock.pipeline import alpha0_grid, run_step


def main(sm):
    data = read_json(sm.input.coefficients)
    cubic = eom.from_dict(data)
    values = eom.named_functions(cubic)
    names = eom.coefficient_names()
    validity = aircraft.load(sm.input.aircraft).validity
    alphas = alpha0_grid(sm.params.grid, validity)
    write_table(
        sm.output.csv, {"alpha0_deg": alphas, **{n: [values[n](math.radians(a)) for a in alphas] for n in names}}
    )
    with open(sm.output.md, "w", encoding="utf-8") as fh:
        fh.write(eom.markdown(cubic, data["reading"], read_json(sm.input.analysis)["angles"]["cases_deg"], values))


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
