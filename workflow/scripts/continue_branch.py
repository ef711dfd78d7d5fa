"""Rule continue_branch: AUTO continuation of the full model's wing-rock branch (xpplab).

Without an onset there is no branch to follow: the files are written empty (header only) and the summary
says so. A subcritical branch (p1 > 0) is the unstable one, followed below the onset.
"""

from wingrock.files import read_json, write_json, write_table
from wingrock.inputs import aircraft
from wingrock.model import eom
from wingrock.numerics import continuation, floquet
from wingrock.pipeline import log, run_step

#: Columns of branch.csv: the states whose amplitudes and means are tabulated.
AMPLITUDES, MEANS = ["beta", "phi", "theta"], ["theta"]


def main(sm):
    ac = aircraft.load(sm.input.aircraft)
    cfg, orbit_range = sm.params.continuation, read_json(sm.input.analysis)["angles"]["orbit_range_deg"]
    if orbit_range is None:
        log.info("no onset in the validity range: nothing to continue")
        write_table(sm.output.csv, {c: [] for c in continuation.branch_columns(AMPLITUDES, MEANS)}, exact=True)
        write_table(sm.output.floquet, {"alpha0_deg": []})
        write_json(
            {
                "onset_deg": {"continuation": None},
                "continuation": {
                    "hopf_deg": None,
                    "orbits": 0,
                    "range_deg": None,
                    "stable_everywhere": None,
                    "branch": "none",
                    "bifurcations": [],
                    "multipliers": None,
                },
            },
            sm.output.summary,
        )
        return
    result = continuation.hopf_continuation(
        eom.Y,
        eom.as_floats(eom.full_model(ac)),
        eom.a0,
        (ac.validity["alpha0_min"], ac.validity["alpha0_max"]),
        orbit_range,
        names=[str(s) for s in eom.Y],
        orbit_dsmax=cfg["orbit_dsmax"],
        timeout=cfg["timeout_s"],
    )
    hopf = result.hopf[0].alpha0_deg
    kind = "stable" if result.stable.all() else "unstable" if not result.stable.any() else "mixed"
    log.info(
        "Hopf point at %.6f deg; %d orbits over [%.3f, %.3f] deg (%s)",
        hopf,
        len(result.alpha0_deg),
        result.alpha0_deg.min(),
        result.alpha0_deg.max(),
        kind,
    )
    write_table(sm.output.csv, result.columns(amplitudes=AMPLITUDES, means=MEANS), exact=True)
    write_table(sm.output.floquet, floquet.multiplier_columns(result.alpha0_deg, result.multipliers))
    symmetric = floquet.symmetric_orbits(result.mean, result.amplitude)
    found = floquet.classify(result.alpha0_deg, result.multipliers, point_type=result.point_type, symmetric=symmetric)
    log.info("cycle bifurcations: %s", found)
    write_json(
        {
            "onset_deg": {"continuation": hopf},
            "continuation": {
                "hopf_deg": hopf,
                "orbits": int(len(result.alpha0_deg)),
                "range_deg": [float(result.alpha0_deg.min()), float(result.alpha0_deg.max())],
                "stable_everywhere": bool(result.stable.all()),
                "branch": kind,
                "bifurcations": [b.to_dict() for b in found],
                "multipliers": floquet.stability_statement(result.alpha0_deg, result.multipliers, found),
            },
        },
        sm.output.summary,
    )


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
