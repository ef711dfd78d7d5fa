"""Rule analyse_theory: the paper's MTS, the exact third order and the fifth order against the continued
branch (orders.csv, one column per order), p1 at the Hopf point three ways, the paper's error budget, and the
fifth-order prediction at every simulated angle (summary part)."""
import numpy as np

from wingrock import aircraft, eom, theory
from wingrock.files import read_json, read_table, write_json, write_table
from wingrock.pipeline import angle_key, log, run_step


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
    amplitudes = theory.order_amplitudes(ac, cubic, a)
    summary = theory.theory_summary(ac, cubic, a, reference, hopf, amplitudes)
    log.info("p1 at the Hopf point %s; accuracy %s", summary["p1_hopf"],
             {k: v for k, v in summary.items() if k in ("paper", *theory.ORDERS)})
    with np.errstate(invalid="ignore", divide="ignore"):
        write_table(sm.output.csv, {"alpha0_deg": a, "beta_amp_continuation": reference,
                                    **{f"beta_amp_{k}": v for k, v in amplitudes.items()},
                                    **{f"relative_error_{k}": v / reference - 1 for k, v in amplitudes.items()}})
    fifth = theory.AircraftNormalForm(ac, theory.ORDERS["fifth_order"])
    cases = {angle_key(x): {"analytic_fifth_order": fifth.steady(x)}
             for x in read_json(sm.input.analysis)["angles"]["cases_deg"]}
    write_json({"theory": summary, "cases": cases}, sm.output.summary)


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
