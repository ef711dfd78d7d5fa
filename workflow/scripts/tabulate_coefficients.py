"""Rule tabulate_coefficients: Eq. 8 coefficients over the alpha0 grid (CSV) and for a reader (Markdown)."""
import csv
import math

import numpy as np

from wingrock import eom
from wingrock.pipeline import read_json, run_step


def main(sm):
    data = read_json(sm.input.coefficients)
    cubic = eom.from_dict(data)
    values = eom.named_functions(cubic)
    names = eom.coefficient_names()
    grid = sm.params.grid
    with open(sm.output.csv, "w", newline="", encoding="utf-8") as fh:
        out = csv.writer(fh, lineterminator="\n")
        out.writerow(["alpha0_deg", *names])
        for a in np.linspace(grid["start_deg"], grid["stop_deg"], grid["points"]):
            out.writerow([f"{a:.4f}", *(f"{values[n](math.radians(a)):.12g}" for n in names)])
    with open(sm.output.md, "w", encoding="utf-8") as fh:
        fh.write(eom.markdown(cubic, data["reading"], sm.params.cases))


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
