"""Checkpoint analyse_mts: MTS parameters over alpha0, formulas, onset, checks, the regime and the angles
placed from it (summary part)."""

import math

import numpy as np

from wingrock.files import read_json, write_json, write_table
from wingrock.inputs import aircraft, angles
from wingrock.inputs.angles import angle_key
from wingrock.model import eom, linear, regime
from wingrock.paper import analytic, mts, predict
from wingrock.pipeline import alpha0_grid, log, run_step


def main(sm):
    ac = aircraft.load(sm.input.aircraft)
    amp = mts.AmplitudeEquations.from_dict(read_json(sm.input.amplitude_equations))
    P = predict.Predictor(
        ac, eom.from_dict(read_json(sm.input.coefficients)), generated=read_json(sm.input.generated)["parameters"]
    )
    lin = read_json(sm.input.linear)
    lo, hi = ac.validity["alpha0_min"], ac.validity["alpha0_max"]
    alphas = alpha0_grid(sm.params.grid, ac.validity)
    pars = [P.parameters_or_none(a) for a in alphas]  # None where there is no Dutch roll: empty cells
    steady = [None if par is None else analytic.steady_state(par) for par in pars]
    write_table(
        sm.output.csv,
        {
            "alpha0_deg": alphas,
            **{c: [math.nan if par is None else par[c] for par in pars] for c in predict.COLUMNS},
            "A1_lco": [s.beta_amp if s is not None and s.limit_cycle else math.nan for s in steady],
        },
    )

    def mu(a):
        par = P.parameters_or_none(a)
        return math.nan if par is None else par["mu"]

    mu_crossings = linear.crossings(mu, lo, hi)
    onset_mu = regime.first_up(mu_crossings)
    onset_eig = lin["onset_deg"]["eigenvalue"]
    scan = lin["linear_scan"]
    # no Dutch roll for the theory where the lateral eigenvalues are not oscillatory or omega1^2 <= 0 (same grid)
    dutch_roll_real = [math.nan if x is None or par is None else x for x, par in zip(scan["dutch_roll_real"], pars)]
    checks, p1_onset = {}, None
    if onset_eig is not None:
        p1_onset, p1_lyap = P.parameters(onset_eig)["p1"], P.p1_lyapunov(onset_eig)
        log.info("p1 at the Hopf point %.4f deg: MTS %.5g, Lyapunov %.5g", onset_eig, p1_onset, p1_lyap)
        checks["p1_vs_lyapunov"] = {
            "alpha0_deg": onset_eig,
            "p1_mts": p1_onset,
            "p1_lyapunov": p1_lyap,
            "relative_difference": (p1_onset - p1_lyap) / abs(p1_lyap),
        }
    mu_grid = np.array([math.nan if par is None else par["mu"] for par in pars])
    two_re = 2 * np.array(dutch_roll_real)
    finite = np.isfinite(mu_grid) & np.isfinite(two_re)
    if finite.any():
        d, e = np.abs(mu_grid - two_re)[finite], two_re[finite]
        checks["mu_vs_eigenvalue"] = {
            "onset_difference_deg": None if None in (onset_mu, onset_eig) else onset_mu - onset_eig,
            "max_abs_difference": float(np.max(d)),
            "max_relative_difference_where_abs_2re_gt_0.05": max(
                (float(x / abs(y)) for x, y in zip(d, e) if abs(y) > 0.05), default=None
            ),
            "over_deg": [float(alphas[0]), float(alphas[-1])],
        }
    found = regime.classify(scan["alpha0_deg"], dutch_roll_real, scan["crossings"], mu_crossings, p1_onset, (lo, hi))
    placed = angles.place(sm.params.angles, ac.stated, found, (lo, hi))
    log.info("regime %s; mu onset %s deg; angles %s", found["regime"], onset_mu, placed)

    per_case, cases, values = {}, {}, {}
    for a in placed["cases_deg"]:
        key = angle_key(a)
        eigenvalues = P.linear.eigenvalues(a)
        per_case[key] = {"eigenvalues": [[z.real, z.imag] for z in eigenvalues]}
        par = P.parameters_or_none(a)
        if par is None:
            cases[key] = {"p1": None, "analytic": vars(analytic.Steady(False, None, None, None, None))}
            continue
        dr = P.linear.dutch_roll(a)
        values[a] = par
        per_case[key].update(mu=par["mu"], omega1=par["omega1"], Omega=par["Omega"], dutch_roll=[dr.real, dr.imag])
        cases[key] = {"p1": par["p1"], "analytic": vars(analytic.steady_state(par))}
    summary = {
        "onset_deg": {"mts_mu": onset_mu},
        "regime": found["regime"],
        "statements": found["statements"],
        "regime_details": {k: found[k] for k in ("crossings", "no_dutch_roll_deg", "supercritical")},
        "angles": placed,
        "linear": per_case,
        "cases": cases,
        "checks": checks,
    }
    if ac.stated:
        summary["stated"] = ac.stated
    write_json(summary, sm.output.summary)
    with open(sm.output.md, "w", encoding="utf-8") as fh:
        fh.write(amp.to_markdown(f"Amplitude equations (multiple time scales), reading {ac.reading}"))
        fh.write("\n## Values\n\n| parameter | " + " | ".join(f"{a:.1f} deg" for a in values) + " |\n")
        fh.write("|---|" + "---|" * len(values) + "\n")
        for c in predict.COLUMNS:
            fh.write(f"| {c} | " + " | ".join(f"{values[a][c]:.6g}" for a in values) + " |\n")


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
