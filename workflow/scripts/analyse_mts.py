"""Rule analyse_mts: MTS parameters over alpha0, formulas, onset and checks (summary part)."""
import csv

import numpy as np

from wingrock import aircraft, analytic, eom, mts, predict
from wingrock.pipeline import angle_key, log, read_json, run_step, write_json


def main(sm):
    ac = aircraft.load(sm.input.aircraft)
    amp = mts.AmplitudeEquations.from_dict(read_json(sm.input.amplitude_equations))
    P = predict.Predictor(ac, eom.from_dict(read_json(sm.input.coefficients)), amp)
    grid = sm.params.grid
    alphas = np.linspace(grid["start_deg"], grid["stop_deg"], grid["points"])
    pars = [P.parameters(a) for a in alphas]
    with open(sm.output.csv, "w", newline="", encoding="utf-8") as fh:
        out = csv.writer(fh, lineterminator="\n")
        out.writerow(["alpha0_deg", *predict.COLUMNS, "A1_lco"])
        for a, par in zip(alphas, pars):
            steady = analytic.steady_state(par)
            out.writerow([f"{a:.4f}", *(f"{par[c]:.12g}" for c in predict.COLUMNS),
                          f"{steady.beta_amp:.12g}" if steady.limit_cycle else ""])

    onset_mu, onset_eig = P.onset_mu(), P.linear.onset(ac.validity["alpha0_min"], ac.validity["alpha0_max"])
    mu_grid = np.array([par["mu"] for par in pars])
    two_re = np.array([2 * P.linear.dutch_roll(a).real for a in alphas])
    p1_mts, p1_lyap = P.parameters(onset_eig)["p1"], P.p1_lyapunov(onset_eig)
    log.info("mu onset %.4f deg, eigenvalue onset %.4f deg; p1 at the Hopf point: MTS %.5g, Lyapunov %.5g",
             onset_mu, onset_eig, p1_mts, p1_lyap)
    checks = {
        "mu_vs_eigenvalue": {
            "onset_difference_deg": onset_mu - onset_eig,
            "max_abs_difference": float(np.max(np.abs(mu_grid - two_re))),
            "max_relative_difference_where_abs_2re_gt_0.05": max(
                (float(d / abs(e)) for d, e in zip(np.abs(mu_grid - two_re), two_re) if abs(e) > 0.05), default=None),
            "over_deg": [float(alphas[0]), float(alphas[-1])]},
        "p1_vs_lyapunov": {"alpha0_deg": onset_eig, "p1_mts": p1_mts, "p1_lyapunov": p1_lyap,
                           "relative_difference": (p1_mts - p1_lyap) / abs(p1_lyap)},
    }
    linear, cases = {}, {}
    values = {}
    for a in sm.params.cases:
        par = P.parameters(a)
        steady = analytic.steady_state(par)
        values[a] = par
        linear[angle_key(a)] = {"mu": par["mu"]}
        cases[angle_key(a)] = {"p1": par["p1"], "analytic": {
            "limit_cycle": steady.limit_cycle, "beta_amp": steady.beta_amp, "phi_amp": steady.phi_amp,
            "theta_mean": steady.theta_mean, "lateral_freq": steady.lateral_freq}}
    write_json({"onset_deg": {"mts_mu": onset_mu}, "linear": linear, "cases": cases, "checks": checks},
               sm.output.summary)
    with open(sm.output.md, "w", encoding="utf-8") as fh:
        fh.write(amp.to_markdown(f"Amplitude equations (multiple time scales), reading {ac.reading}"))
        fh.write("\n## Values\n\n| parameter | " + " | ".join(f"{a:.1f} deg" for a in sm.params.cases) + " |\n")
        fh.write("|---|" + "---|" * len(sm.params.cases) + "\n")
        for c in predict.COLUMNS:
            fh.write(f"| {c} | " + " | ".join(f"{values[a][c]:.6g}" for a in sm.params.cases) + " |\n")


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
