"""Rule analyse_theory: the paper's MTS, the exact third order and the fifth order against the continued
branch (orders.csv, one column per order), p1 at the Hopf point three ways, the paper's error budget, the
fifth-order prediction at every simulated angle (summary part) and its time history at the limit-cycle angle."""
import numpy as np

from wingrock import aircraft, eom, models, predict, theory
from wingrock.files import read_json, read_table, write_json, write_table
from wingrock.pipeline import angle_key, log, run_step


#: Length of the stored fifth-order history (s): what Fig. 6 shows, with margin.
HISTORY_S = 60.0


def main(sm):
    ac = aircraft.load(sm.input.aircraft)
    cubic = eom.from_dict(read_json(sm.input.coefficients))
    hopf = read_json(sm.input.continuation)["continuation"]["hopf_deg"]
    branch = read_table(sm.input.branch)
    # the orders cost ~0.2 s a point: evaluated on at most `points` branch points, evenly spaced in the branch
    n = len(branch["alpha0_deg"])
    keep = np.unique(np.linspace(0, n - 1, min(n, sm.params.points)).round().astype(int)) if n else np.array([], int)
    a, reference = branch["alpha0_deg"][keep], branch["beta_amp"][keep]
    order = np.argsort(a)
    a, reference = a[order], reference[order]
    # one predictor from the derived amplitude equations and one normal form per order serve every step below
    predictor = predict.Predictor(ac, cubic, generated=read_json(sm.input.generated)["parameters"])
    forms = theory.normal_forms(ac)
    amplitudes = theory.order_amplitudes(ac, cubic, a, predictor, forms)
    summary = theory.theory_summary(ac, cubic, a, reference, hopf, amplitudes, predictor, forms)
    log.info("p1 at the Hopf point %s; accuracy %s", summary["p1_hopf"],
             {k: v for k, v in summary.items() if k in ("paper", *theory.ORDERS)})
    with np.errstate(invalid="ignore", divide="ignore"):
        write_table(sm.output.csv, {"alpha0_deg": a, "beta_amp_continuation": reference,
                                    **{f"beta_amp_{k}": v for k, v in amplitudes.items()},
                                    **{f"relative_error_{k}": v / reference - 1 for k, v in amplitudes.items()}})
    fifth = forms["fifth_order"]
    placed = read_json(sm.input.analysis)["angles"]
    write_json({"theory": summary, "cases": {angle_key(x): {"analytic_fifth_order": fifth.steady(x)}
                                             for x in placed["cases_deg"]}}, sm.output.summary)
    # the fifth-order history at the limit-cycle angle (Fig. 6), from the simulations' initial state
    alpha0, sim = placed["limit_cycle_deg"], sm.params.simulation
    _, x0 = models.initial_states(float(eom.Constants.of(ac).gV), alpha0,
                                  models.initial_attitude(sim["initial_attitude"], ac.stated))
    t = models.output_grid(min(sim["t_end_s"], HISTORY_S), sim["dt_s"])
    nf = fifth.normal_form(alpha0)
    states = (np.full((len(eom.Y), t.size), np.nan) if nf is None
              else theory.history(nf, x0[0], x0[3], t, eom.Y.index(eom.beta)))
    write_table(sm.output.history, {"t": t, **{f"{s}_fifth_order": states[eom.Y.index(getattr(eom, s))]
                                               for s in ("beta", "phi", "theta")}})


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
