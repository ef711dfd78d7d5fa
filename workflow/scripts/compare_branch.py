"""Rule compare_branch: analytic amplitude against the continued branch and long simulations."""
import numpy as np

from wingrock import aircraft, eom, mts, predict
from wingrock.pipeline import log, read_json, read_table, run_step, write_json, write_table


def longest_run(a, ok):
    """[first, last] alpha0 of the longest run of consecutive branch points where ``ok`` holds."""
    best, start = None, None
    for i, flag in enumerate(list(ok) + [False]):
        if flag and start is None:
            start = i
        elif not flag and start is not None:
            if best is None or i - start > best[1] - best[0]:
                best = (start, i)
            start = None
    return None if best is None else [float(a[best[0]]), float(a[best[1] - 1])]


def main(sm):
    branch = read_table(sm.input.branch)
    if not np.all(np.diff(branch["alpha0_deg"]) > 0):
        raise ValueError(f"{sm.input.branch}: the branch folds back in alpha0; the comparison needs a "
                         "single-valued amplitude")
    P = predict.Predictor(aircraft.load(sm.input.aircraft), eom.from_dict(read_json(sm.input.coefficients)),
                          mts.AmplitudeEquations.from_dict(read_json(sm.input.amplitude_equations)))

    def amplitude(alpha0):  # Eq. 49; nan where no stable cycle is predicted
        s = P.steady(alpha0)
        return s.beta_amp if s.limit_cycle else np.nan

    a = branch["alpha0_deg"]
    analytic = np.array([amplitude(x) for x in a])
    error = (analytic - branch["beta_amp"]) / branch["beta_amp"]
    write_table(sm.output.csv, {"alpha0_deg": a, "beta_amp_continuation": branch["beta_amp"],
                                        "beta_amp_analytic": analytic, "relative_error": error,
                                        "stable": branch["stable"]})
    limit = longest_run(a, np.abs(error) <= sm.params.tolerance)
    points = {}
    for path in sm.input.simulations:
        (key, case), = read_json(path)["cases"].items()
        sim = case["numerical"]
        cont = float(np.interp(float(key), a, branch["beta_amp"]))
        points[key] = {"simulation_beta_amp": sim.get("beta_amp") if sim["limit_cycle"] else None,
                       "continuation_beta_amp": cont,
                       "analytic_beta_amp": amplitude(float(key)),
                       "simulation_status": sim["status"]}
    log.info("analytic amplitude within %.0f%% of the continued branch over %s deg", 100 * sm.params.tolerance, limit)
    write_json({"continuation": {"analytic_within_tolerance_deg": limit, "tolerance": sm.params.tolerance,
                                 "sweep": points}}, sm.output.summary)


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
