"""Rule analyse_theory: the paper's MTS and every order of the theory (and the Pade resummation) against the
continued branch (orders.csv, one column per theory, and the convergence radius of the amplitude series at each
point), p1 at the Hopf point three ways, the paper's error budget, the convergence limit, the fold of cycles of a
subcritical onset, the fifth-order and the best order's prediction at every simulated angle (summary part) and
the fifth-order time history at the limit-cycle angle."""

import numpy as np

from wingrock.files import read_json, read_table, write_json, write_table
from wingrock.inputs import aircraft
from wingrock.inputs.angles import angle_key
from wingrock.model import eom
from wingrock.numerics import compiled
from wingrock.paper import predict
from wingrock.pipeline import log, run_step
from wingrock.theory import higher_order

#: Length of the stored fifth-order history (s): what Fig. 6 shows, with margin.
HISTORY_S = 60.0


def main(sm):
    ac = aircraft.load(sm.input.aircraft)
    cubic = eom.from_dict(read_json(sm.input.coefficients))
    hopf = read_json(sm.input.continuation)["continuation"]["hopf_deg"]
    branch = read_table(sm.input.branch)
    # evaluated on at most `points` branch points, evenly spaced along the branch and in its order from the Hopf
    # point, so that the points past a fold of cycles follow the ones before it
    n = len(branch["alpha0_deg"])
    keep = np.unique(np.linspace(0, n - 1, min(n, sm.params.points)).round().astype(int)) if n else np.array([], int)
    a, reference = branch["alpha0_deg"][keep], branch["beta_amp"][keep]
    legs = higher_order.branch_legs(a)
    full_legs = higher_order.branch_legs(branch["alpha0_deg"])
    turn = np.flatnonzero(full_legs)
    continuation_fold = float(branch["alpha0_deg"][turn[0] - 1]) if turn.size else None
    # one predictor from the derived amplitude equations and one Taylor expansion for every order serve every step
    predictor = predict.Predictor(ac, cubic, generated=read_json(sm.input.generated)["parameters"])
    forms = higher_order.normal_forms(ac)
    amplitudes = higher_order.order_amplitudes(a, predictor, forms, legs)
    lo, hi = ac.validity["alpha0_min"], ac.validity["alpha0_max"]
    side = (
        None
        if hopf is None
        else (
            lo
            if forms["third_order"].normal_form(hopf) is not None and forms["third_order"].normal_form(hopf).p1 > 0
            else hi
        )
    )
    summary = higher_order.theory_summary(
        ac,
        cubic,
        a,
        reference,
        hopf,
        amplitudes,
        predictor,
        forms,
        legs,
        fold_limit_deg=side,
        continuation_fold_deg=continuation_fold,
    )
    log.info(
        "p1 at the Hopf point %s; accuracy %s; convergence %s; fold %s",
        summary["p1_hopf"],
        {k: v for k, v in summary.items() if k in ("paper", *higher_order.ORDERS, *higher_order.RESUMMATION)},
        summary["convergence"],
        summary["fold"],
    )
    best = forms[higher_order.BEST]
    radius = higher_order.radius_along(best, a)
    with np.errstate(invalid="ignore", divide="ignore"):
        write_table(
            sm.output.csv,
            {
                "alpha0_deg": a,
                "beta_amp_continuation": reference,
                "leg": legs,
                **{f"beta_amp_{k}": v for k, v in amplitudes.items()},
                **{f"relative_error_{k}": v / reference - 1 for k, v in amplitudes.items()},
                "convergence_radius_beta_amp": radius,
            },
        )
    fifth = forms["fifth_order"]
    placed = read_json(sm.input.analysis)["angles"]
    write_json(
        {
            "theory": summary,
            "cases": {
                angle_key(x): {"analytic_fifth_order": fifth.steady(x), "analytic_best_order": best.steady(x)}
                for x in placed["cases_deg"]
            },
        },
        sm.output.summary,
    )
    # the fifth-order history at the limit-cycle angle (Fig. 6), from the simulations' initial state
    alpha0, sim = placed["limit_cycle_deg"], sm.params.simulation
    _, x0 = compiled.initial_states(
        float(eom.Constants.of(ac).gV), alpha0, compiled.initial_attitude(sim["initial_attitude"], ac.stated)
    )
    t = compiled.output_grid(min(sim["t_end_s"], HISTORY_S), sim["dt_s"])
    nf = fifth.normal_form(alpha0)
    states = (
        np.full((len(eom.Y), t.size), np.nan)
        if nf is None
        else higher_order.history(nf, x0[0], x0[3], t, eom.Y.index(eom.beta), rtol=sim["rtol"], atol=sim["atol"])
    )
    write_table(
        sm.output.history,
        {"t": t, **{f"{s}_fifth_order": states[eom.Y.index(getattr(eom, s))] for s in ("beta", "phi", "theta")}},
    )


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
