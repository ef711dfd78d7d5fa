"""Rule analyse_linear: the Dutch-roll eigenvalue over the alpha0 grid, its sign changes and the eigenvalue
onset (summary part)."""

import math

from wingrock.files import read_json, write_json
from wingrock.inputs import aircraft
from wingrock.model import eom, linear, regime
from wingrock.pipeline import alpha0_grid, log, run_step


def main(sm):
    ac = aircraft.load(sm.input.aircraft)
    lo, hi = ac.validity["alpha0_min"], ac.validity["alpha0_max"]
    lin = linear.Linearisation(eom.from_dict(read_json(sm.input.coefficients)))

    def real_part(a):  # nan where the lateral mode is not oscillatory
        try:
            return lin.dutch_roll(a).real
        except ValueError:
            return math.nan

    grid = alpha0_grid(sm.params.grid, ac.validity)
    crossings = linear.crossings(real_part, lo, hi)
    onset = regime.first_up(crossings)
    log.info(
        "Re(Dutch roll) changes sign at %s; eigenvalue onset %s deg",
        [f"{c['alpha0_deg']:.4f} ({c['direction']})" for c in crossings] or "no angle",
        onset,
    )
    scan = {"alpha0_deg": [float(a) for a in grid], "dutch_roll_real": [real_part(a) for a in grid]}
    write_json({"onset_deg": {"eigenvalue": onset}, "linear_scan": {**scan, "crossings": crossings}}, sm.output.json)


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
