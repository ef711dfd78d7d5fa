"""Rule analyse_threshold: below a subcritical onset, the unstable cycle that bounds the trim's basin, the
smallest disturbance that starts wing rock: AUTO's along the branch and the fifth and the best order's at the same
angles (threshold.csv), and at the check angles the simulations from a sideslip disturbance just below and just
above it and the bisected threshold of a pure sideslip gust (threshold.json, the ``threshold`` part of
summary.json). Without a subcritical onset both say there is none."""

import numpy as np

from wingrock.files import read_json, read_table, write_json, write_table
from wingrock.inputs import aircraft
from wingrock.numerics import compiled, responses, threshold
from wingrock.pipeline import log, run_step
from wingrock.theory import higher_order

#: Theories tabulated beside AUTO's threshold.
THEORIES = ("fifth_order", higher_order.BEST)
#: At most this many of AUTO's points in threshold.csv, evenly spread over the leg.
POINTS = 40


def main(sm):
    regime = read_json(sm.input.analysis)["regime"]
    hopf = read_json(sm.input.continuation)["continuation"]["hopf_deg"]
    cycle = threshold.unstable_cycle(read_table(sm.input.branch), regime, hopf)
    columns = {"alpha0_deg": [], "beta_amp": [], "stable_cycle_beta_amp": [], **{f"beta_amp_{k}": [] for k in THEORIES}}
    theory, checks = {}, []
    if cycle is not None:
        forms = higher_order.normal_forms(aircraft.load(sm.input.aircraft))
        n = cycle["alpha0_deg"].size
        keep = np.unique(np.linspace(0, n - 1, min(n, POINTS)).round().astype(int))
        columns = {k: cycle[k][keep] for k in ("alpha0_deg", "beta_amp", "stable_cycle_beta_amp")}
        columns |= {f"beta_amp_{k}": forms[k].beta_amplitude(columns["alpha0_deg"]) for k in THEORIES}
        angles = threshold.check_angles(cycle)
        theory = {k: forms[k].beta_amplitude(angles) for k in THEORIES}
        field = compiled.Models.from_dict(read_json(sm.input.generated)["models"]).full
        settings = responses.Settings.from_config(sm.params.simulation)
        m = threshold.CHECK_MARGIN
        for a in angles:
            A = float(np.interp(a, cycle["alpha0_deg"], cycle["beta_amp"]))
            beyond = float(np.interp(a, cycle["alpha0_deg"], cycle["stable_cycle_beta_amp"]))
            large = beyond if np.isfinite(beyond) else None  # AUTO's stable cycle past the fold, where it has one
            check = {
                "alpha0_deg": a,
                "below": threshold.gust_outcome(field, a, (1 - m) * A, settings, cycle_beta=large),
                "above": threshold.gust_outcome(field, a, (1 + m) * A, settings, cycle_beta=large),
                "gust": threshold.gust_threshold(field, a, 0.5 * A, 2.0 * A, settings, cycle_beta=large),
            }
            log.info("at %.3f deg: threshold %.4f rad; below %s, above %s, gust %s", a, A, check["below"]["outcome"],
                     check["above"]["outcome"], None if check["gust"] is None else check["gust"]["beta0"])  # fmt: skip
            checks.append(check)
    summary = threshold.threshold_summary(cycle, theory, checks, sm.params.simulation["t_end_s"])
    log.info("%s", summary["statement"])
    write_table(sm.output.csv, columns)
    write_json({"threshold": summary}, sm.output.json)


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
