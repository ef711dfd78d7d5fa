"""Rule continue_branch: AUTO continuation of the full model's wing-rock branch (xpplab)."""
import numpy as np

from wingrock import aircraft, continuation, eom

from wingrock.pipeline import log, run_step, write_json, write_table


def main(sm):
    ac = aircraft.load(sm.input.aircraft)
    cfg = sm.params.continuation
    rhs = eom.as_floats(eom.full_model(ac))
    result = continuation.hopf_continuation(
        eom.Y, rhs, eom.a0, (ac.validity["alpha0_min"], ac.validity["alpha0_max"]),
        (cfg["orbit_min_deg"], cfg["orbit_max_deg"]), names=[str(s) for s in eom.Y],
        orbit_dsmax=cfg["orbit_dsmax"], timeout=cfg["timeout_s"])
    hopf = result.hopf[0].alpha0_deg
    log.info("Hopf point at %.6f deg; %d orbits over [%.3f, %.3f] deg", hopf, len(result.alpha0_deg),
             result.alpha0_deg.min(), result.alpha0_deg.max())
    result.to_csv(sm.output.csv, amplitudes=["beta", "phi", "theta"], means=["theta"])
    # Floquet multipliers of every orbit, sorted by modulus (one is the trivial multiplier 1)
    mult = np.array([sorted(m, key=abs, reverse=True) for m in result.multipliers])
    columns = {"alpha0_deg": result.alpha0_deg}
    for i in range(mult.shape[1]):
        columns[f"multiplier{i + 1}_re"], columns[f"multiplier{i + 1}_im"] = mult[:, i].real, mult[:, i].imag
    write_table(sm.output.floquet, columns)
    write_json({"onset_deg": {"continuation": hopf},
                "continuation": {"hopf_deg": hopf, "orbits": int(len(result.alpha0_deg)),
                                 "range_deg": [float(result.alpha0_deg.min()), float(result.alpha0_deg.max())],
                                 "stable_everywhere": bool(result.stable.all())}}, sm.output.summary)


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
