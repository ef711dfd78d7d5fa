"""Rule compare_branch: analytic amplitude against the continued branch and long simulations.

The analytic amplitude is Eq. 49, sqrt(-mu/(2 p1)), wherever it is real: the stable cycle above a
supercritical onset, the unstable one below a subcritical onset. The branch is compared from the Hopf point
to its first fold (where it turns back in alpha0), the part where the amplitude is a function of alpha0.
"""

import math

import numpy as np

from wingrock.files import read_json, read_table, write_json, write_table
from wingrock.model.regime import longest_run
from wingrock.paper.analytic import cycle_amplitude
from wingrock.paper.parameters import Parameters
from wingrock.pipeline import log, run_step

#: Columns of comparison.csv.
COLUMNS = ("alpha0_deg", "beta_amp_continuation", "beta_amp_analytic", "relative_error", "stable")


def main(sm):
    tolerance = sm.params.tolerance
    if read_json(sm.input.continuation)["continuation"]["orbits"] == 0:
        write_table(sm.output.csv, {c: [] for c in COLUMNS})
        write_json(
            {
                "continuation": {
                    "analytic_within_tolerance_deg": None,
                    "tolerance": tolerance,
                    "fold_deg": None,
                    "sweep": {},
                }
            },
            sm.output.summary,
        )
        return
    branch = read_table(sm.input.branch)  # in AUTO's order, from the Hopf point outwards
    steps = np.sign(np.diff(branch["alpha0_deg"]))
    turns = np.flatnonzero(steps != steps[0])
    fold = None if not turns.size else float(branch["alpha0_deg"][turns[0]])
    if fold is not None:  # compare the single-valued part between the Hopf point and the first fold
        log.info("the branch folds back at %.3f deg; compared up to the fold", fold)
        branch = {k: v[: turns[0] + 1] for k, v in branch.items()}
    if steps[0] < 0:  # a subcritical branch runs towards smaller alpha0
        branch = {k: v[::-1] for k, v in branch.items()}
    P = Parameters(read_json(sm.input.generated)["parameters"])  # the MTS parameters, without sympy

    def amplitude(alpha0):  # Eq. 49, stable or unstable cycle; nan where it is not real
        par = P.parameters_or_none(alpha0)
        return math.nan if par is None else cycle_amplitude(par["mu"], par["p1"])

    a = branch["alpha0_deg"]
    analytic = np.array([amplitude(x) for x in a])
    error = (analytic - branch["beta_amp"]) / branch["beta_amp"]
    write_table(sm.output.csv, dict(zip(COLUMNS, (a, branch["beta_amp"], analytic, error, branch["stable"]))))
    limit = longest_run(a, np.abs(error) <= tolerance)
    points = {}
    for path in sm.input.simulations:
        ((key, case),) = read_json(path)["cases"].items()
        sim = case["numerical"]
        inside = a[0] <= float(key) <= a[-1]
        analytic_amp = amplitude(float(key))
        points[key] = {
            "simulation_beta_amp": sim.get("beta_amp") if sim["limit_cycle"] else None,
            "continuation_beta_amp": float(np.interp(float(key), a, branch["beta_amp"])) if inside else None,
            "analytic_beta_amp": None if math.isnan(analytic_amp) else analytic_amp,
            "simulation_status": sim["status"],
        }
    log.info("analytic amplitude within %.0f%% of the continued branch over %s deg", 100 * tolerance, limit)
    write_json(
        {
            "continuation": {
                "analytic_within_tolerance_deg": limit,
                "tolerance": tolerance,
                "fold_deg": fold,
                "sweep": points,
            }
        },
        sm.output.summary,
    )


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
