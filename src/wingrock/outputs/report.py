"""The report of one aircraft: its regime and numbers per reading and, where its data file states results
(the paper's aircraft: Go & Ramnath's statements), each stated result beside ours with a verdict.

Built from the per-reading summaries (the same content as results/<aircraft>/summary.json). Verdicts are
decided by stated rules, never by hand:

* "agrees": the stated qualitative statement holds in our simulation, and a quantitative statement
  is met within the tolerance named in its row;
* "partly": the qualitative statement holds but the number misses the tolerance;
* "differs": the statement does not hold for our rebuild.
"""

from __future__ import annotations

from wingrock.files import markdown_table
from wingrock.inputs.angles import angle_key
from wingrock.reduction import orders as theory_orders

__all__ = [
    "ONSET_TOL_DEG",
    "AMPLITUDE_TOL",
    "FREQUENCY_TOL",
    "RATIO_TOL",
    "OFFSET_TOL",
    "THIRD_MODE_TOL",
    "statements",
    "markdown",
    "study_markdown",
    "ensemble_report",
]

#: Tolerances of the quantitative verdicts.
ONSET_TOL_DEG = 0.05  # onset angle against the stated onset
AMPLITUDE_TOL = 0.10  # analytic amplitude against the simulation (relative)
FREQUENCY_TOL = 0.01  # analytic lateral frequency against the simulation (relative)
RATIO_TOL = 0.01  # theta / lateral frequency against 2
OFFSET_TOL = 0.10  # analytic pitch offset m0 A1^2 against the simulated mean (relative)
THIRD_MODE_TOL = 0.5  # analytic extreme of C(t) against the simulated slow part (relative)


def _fmt(x, spec=".4g"):
    return "n/a" if x is None else format(x, spec)


def _pct(x):
    return None if x is None else 100 * x


def statements(s: dict) -> list[tuple[str, str, str, str]]:
    """Rows (statement, stated, ours, verdict) for one reading's summary ``s``: one per result the data
    file states (its ``[stated]`` section, in the summary under ``stated``); none when it states nothing."""
    stated, rows = s.get("stated", {}), []
    onset = s["onset_deg"]
    if "onset_deg" in stated:
        ours = onset["mts_mu"]
        rows.append(
            (
                "onset of wing rock (mu = 0)",
                f"{stated['onset_deg']} deg",
                f"{_fmt(ours, '.3f')} deg (eigenvalue {_fmt(onset['eigenvalue'], '.3f')}, continuation "
                f"{_fmt(onset.get('continuation'), '.3f')})",
                "agrees" if ours is not None and abs(ours - stated["onset_deg"]) <= ONSET_TOL_DEG else "differs",
            )
        )
    c = s["cases"]
    if "stable_deg" in stated and angle_key(stated["stable_deg"]) in c:
        key = angle_key(stated["stable_deg"])
        stable = c[key]["numerical"]
        rows.append(
            (
                f"stable at {key} deg",
                "response decays",
                f"envelope {stable.get('envelope', stable['status'])}, mu = {_fmt(s['linear'][key].get('mu'))}",
                "agrees" if stable.get("envelope") in ("decaying", "no_oscillation") else "differs",
            )
        )
    if "wing_rock_deg" in stated and angle_key(stated["wing_rock_deg"]) in c:
        key = angle_key(stated["wing_rock_deg"])
        rock = c[key]["numerical"]
        rows.append(
            (
                f"wing rock at {key} deg",
                "sustained oscillation",
                f"limit cycle: {rock['limit_cycle']}, roll amplitude {_fmt(rock.get('phi_amp'))} rad",
                "agrees" if rock["limit_cycle"] else "differs",
            )
        )
    if "limit_cycle_deg" in stated and angle_key(stated["limit_cycle_deg"]) in c:
        key = angle_key(stated["limit_cycle_deg"])
        rows += _limit_cycle_rows(key, c[key])
    if "initial_beta" in stated:
        given = tuple(stated[f"initial_{k}"] for k in ("beta", "phi", "theta"))
        ours = tuple(c[min(c)]["numerical"]["initial_state"][k] for k in ("beta", "phi", "theta"))
        rows.append(
            (
                "initial attitude (beta, phi, theta)",
                f"{given} rad",
                f"{ours} rad, zero body rates",
                "agrees" if given == ours else "differs",
            )
        )
    return rows


def _limit_cycle_rows(key, lco):
    num, err, ana = lco["numerical"], lco.get("errors", {}), lco["analytic_time_history"]
    ok_amp = err.get("beta_amp") is not None and abs(err["beta_amp"]) <= AMPLITUDE_TOL
    ok_freq = err.get("lateral_freq") is not None and abs(err["lateral_freq"]) <= FREQUENCY_TOL
    rows = [
        (
            f"{key} deg: analytic amplitude history and limit-cycle frequency 'very well' predicted",
            "close agreement",
            f"beta amplitude {_fmt(ana.get('beta_amp'))} vs {_fmt(num.get('beta_amp'))} rad "
            f"({_fmt(_pct(err.get('beta_amp')), '+.1f')}%), frequency {_fmt(ana.get('lateral_freq'))} "
            f"vs {_fmt(num.get('lateral_freq'))} rad/s ({_fmt(_pct(err.get('lateral_freq')), '+.2f')}%)",
            "agrees" if num["limit_cycle"] and ok_amp and ok_freq else "partly" if num["limit_cycle"] else "differs",
        )
    ]
    ratio = num.get("freq_ratio")
    ok_ratio = ratio is not None and abs(ratio - 2) <= RATIO_TOL
    rows.append(
        (
            "theta oscillates at twice the lateral frequency about a new equilibrium",
            "ratio 2, offset predicted",
            f"ratio {_fmt(ratio, '.4f')}; mean theta {_fmt(num.get('theta_mean'))} rad "
            f"(analytic m0 A1^2 = {_fmt(lco['analytic']['theta_mean'])} rad)",
            "agrees"
            if ok_ratio and err.get("theta_mean") is not None and abs(err["theta_mean"]) <= OFFSET_TOL
            else "partly"
            if ok_ratio
            else "differs",
        )
    )
    tm = lco.get("third_mode")
    if tm and tm["numerical"] and tm["analytic"]:
        same_sign = tm["numerical"]["extreme"] * tm["analytic"]["extreme"] > 0
        rows.append(
            (
                "a slow third mode C(t) makes the roll initially asymmetric",
                "asymmetry, predicted",
                f"slow part of the simulated roll reaches {tm['numerical']['extreme']:+.4f} rad at "
                f"t = {tm['numerical']['t']:.1f} s; analytic C {tm['analytic']['extreme']:+.4f} rad at "
                f"t = {tm['analytic']['t']:.1f} s",
                "agrees"
                if same_sign and abs(tm["analytic"]["extreme"] / tm["numerical"]["extreme"] - 1) <= THIRD_MODE_TOL
                else "partly"
                if same_sign
                else "differs",
            )
        )
    return rows


def _angles_sentence(s):
    a = s["angles"]
    how = lambda k: a["source"][k]  # noqa: E731
    return (
        f"Figure angles: stable side {a['stable_deg']:.1f} deg ({how('stable_deg')}), unstable side "
        f"{a['unstable_deg']:.1f} deg ({how('unstable_deg')}), limit cycle {a['limit_cycle_deg']:.1f} deg "
        f"({how('limit_cycle_deg')}); simulated: {', '.join(angle_key(x) for x in a['cases_deg'])} deg."
    )


def markdown(summaries: dict[str, dict], source: str, name: str, sensitivity: dict | None = None) -> str:
    """The report for the readings in ``summaries`` (first = the default reading) of the aircraft ``name``
    read from the data file ``source``: its regime, its own numbers and, where the file states results
    (the paper's aircraft does), those beside ours with verdicts; with ``sensitivity`` (study/sensitivity.json
    of the default reading) the numbers of the data file that drive the onset."""
    readings = list(summaries)
    stated = any(s.get("stated") for s in summaries.values())
    out = [
        f"# Wing-rock report: {name}",
        "",
        f"Every number below is computed by the pipeline from `{source}` with the theory of Go & Ramnath, "
        '"Analytical Theory of Three-Degree-of-Freedom Aircraft Wing Rock". '
        f"Readings: {', '.join(readings)} (declared in the data file). "
        + (
            "The results the data file states are in the column 'stated'. Verdict rules: onset within "
            f"{ONSET_TOL_DEG} deg; amplitude within {100 * AMPLITUDE_TOL:.0f}%; frequency within "
            f"{100 * FREQUENCY_TOL:.0f}%; frequency ratio within {RATIO_TOL} of 2; pitch offset within "
            f"{100 * OFFSET_TOL:.0f}%; extreme of the third mode within {100 * THIRD_MODE_TOL:.0f}% "
            "(see `wingrock.outputs.report`)."
            if stated
            else "The data file states no results to compare with."
        ),
        "",
    ]
    out += ["## Regime", ""]
    out += markdown_table(
        ("reading", "regime", "statement"), [(r, s["regime"], " ".join(s["statements"])) for r, s in summaries.items()]
    ) + [""]
    out += [f"- reading {r}: {_angles_sentence(s)}" for r, s in summaries.items()] + [""]
    if stated:
        for r in readings:
            out += [f"## The stated results, reading {r}", ""]
            out += markdown_table(("statement", "stated", "ours", "verdict"), statements(summaries[r])) + [""]
    out += ["## Onset angle three ways (deg)", ""]
    head = (
        "reading",
        *(("stated",) if stated else ()),
        "root of mu (MTS)",
        "Dutch-roll eigenvalue",
        "Hopf point (AUTO)",
    )
    out += markdown_table(
        head,
        [
            (
                r,
                *((s.get("stated", {}).get("onset_deg", "n/a"),) if stated else ()),
                _fmt(s["onset_deg"]["mts_mu"], ".4f"),
                _fmt(s["onset_deg"]["eigenvalue"], ".4f"),
                _fmt(s["onset_deg"].get("continuation"), ".4f"),
            )
            for r, s in summaries.items()
        ],
    ) + [""]
    out += [
        "## Analytic against numerical (full model)",
        "",
        "Relative errors (analytic - numerical)/numerical; theta offset as an absolute error in rad. "
        "Without a limit cycle the amplitude error is replaced by the error of the envelope's decay rate. "
        "'cubic' is the simulation of Eq. 8.",
        "",
    ]
    rows = []
    for r, s in summaries.items():
        for a in s["angles"]["cases_deg"]:
            c = s["cases"][angle_key(a)]  # every placed case is simulated
            e = c.get("errors", {})
            num, ana = c["numerical"], c["analytic_time_history"]
            cycle = num["limit_cycle"]
            amp_err = e.get("beta_amp") if cycle else e.get("envelope_growth_rate")
            sim = (
                _fmt(num.get("beta_amp")) if num["status"] == "ok" else f"{num['status']} at t = {num['t_stop']:.1f} s"
            )
            theory = (
                _fmt(ana.get("beta_amp"))
                if ana["envelope"] not in ("diverges", "none")
                else f"diverges at t = {ana['t_diverge']:.1f} s"
                if ana["envelope"] == "diverges"
                else "none"
            )
            fifth = c.get("analytic_fifth_order", {}).get("beta_amp")
            rows.append(
                (
                    r,
                    angle_key(a),
                    sim,
                    theory,
                    _fmt(fifth),
                    _fmt(_pct(amp_err), "+.1f") + ("" if cycle or amp_err is None else " (decay rate)"),
                    _fmt(_pct(e.get("lateral_freq")), "+.3f"),
                    _fmt(e.get("theta_mean_abs"), "+.4f"),
                    _fmt(_pct(e.get("rise_time")), "+.1f"),
                    c["numerical_cubic"]["status"] + ("" if c["numerical_cubic"]["limit_cycle"] else ", no cycle"),
                )
            )
    out += markdown_table(
        (
            "reading",
            "alpha0",
            "beta amp (sim)",
            "beta amp (analytic)",
            "beta amp (5th order)",
            "amp err %",
            "freq err %",
            "theta offset err (rad)",
            "rise time err %",
            "cubic model",
        ),
        rows,
    ) + [""]
    out += ["## Independent checks of the theory", ""]
    rows = []
    for r, s in summaries.items():
        mu, p1 = s["checks"].get("mu_vs_eigenvalue", {}), s["checks"].get("p1_vs_lyapunov")
        rows.append(
            (
                r,
                _fmt(mu.get("onset_difference_deg"), "+.4f"),
                _fmt(mu.get("max_abs_difference"), ".4f"),
                *(
                    (f"{p1['p1_mts']:.4f}", f"{p1['p1_lyapunov']:.4f}", f"{100 * p1['relative_difference']:+.1f}%")
                    if p1
                    else ("n/a (no Hopf point)",) * 3
                ),
            )
        )
    out += markdown_table(
        (
            "reading",
            "mu onset - eigenvalue onset (deg)",
            "max |mu - 2 Re(lambda_DR)| (1/s)",
            "p1 (MTS) at Hopf",
            "p1 (Lyapunov, Kuznetsov)",
            "difference",
        ),
        rows,
    ) + [""]
    out += [
        "## Where the asymptotic theory stays accurate (continuation)",
        "",
        "The analytic amplitude sqrt(-mu/(2 p1)) against the continued branch of the full model, on the side "
        "of the onset where the branch lies (unstable orbits for a subcritical onset).",
        "",
    ]
    rows = []
    for r, s in summaries.items():
        cont = s["continuation"]
        within = cont["analytic_within_tolerance_deg"]
        rows.append(
            (
                r,
                _fmt(cont["hopf_deg"], ".4f"),
                cont["branch"],
                _fmt(cont.get("fold_deg"), ".3f"),
                "none" if within is None else f"{within[0]:.2f} - {within[1]:.2f}",
            )
        )
    out += markdown_table(
        (
            "reading",
            "Hopf (deg)",
            "continued orbits",
            "fold (deg)",
            f"analytic amplitude within {100 * summaries[readings[0]]['continuation']['tolerance']:.0f}% (deg)",
        ),
        rows,
    ) + [""]
    rows = [
        (
            r,
            k,
            _fmt(v["continuation_beta_amp"]),
            _fmt(v["simulation_beta_amp"]),
            v["simulation_status"],
            _fmt(v["analytic_beta_amp"]),
        )
        for r, s in summaries.items()
        for k, v in sorted(s["continuation"]["sweep"].items(), key=lambda kv: float(kv[0]))
    ]
    if rows:
        out += markdown_table(
            ("reading", "alpha0", "beta amp, continuation", "beta amp, simulation", "simulation", "beta amp, analytic"),
            rows,
        )
    out += [""] + cycle_bifurcations_section(summaries)
    out += [""] + _theory_section(summaries) + _threshold_section(summaries)
    if sensitivity is not None:
        out += [""] + sensitivity_section(sensitivity)
    return "\n".join(out).rstrip("\n") + "\n"


def _bifurcations(found):
    return "none" if not found else "; ".join(f"{b['kind']} at {b['alpha0_deg']:.3f} deg" for b in found)


def _cubic_sentence(reading, cubic):
    """What the cubic model's symmetric cycle turns into, and the drift of its simulation against the multiplier."""
    lost = cubic["loses_stability"]
    if lost is None:
        return [f"{reading}: the cubic model's symmetric cycle does not lose stability along its branch."]
    out = [
        f"{reading}: the cubic model's symmetric cycle loses stability at {lost['alpha0_deg']:.3f} deg "
        f"({lost['kind']}, multiplier {lost['multiplier'][0]:.6f}{lost['multiplier'][1]:+.6f}i)."
    ]
    asym = cubic["asymmetric"]
    if asym is not None:
        state = "stable" if asym["stable"] else "unstable" if asym["unstable"] else "of mixed stability"
        out.append(
            f"The asymmetric cycles born there (mean roll {asym['phi_mean'][0]:.4f} to {asym['phi_mean'][1]:.4f} rad, "
            f"by shooting) lie {asym['side']} it, from {asym['alpha0_deg'][0]:.4f} to {asym['alpha0_deg'][1]:.4f} deg: "
            f"a {asym['criticality']} pitchfork of cycles, the asymmetric cycles {state} (largest nontrivial "
            f"|mu| {asym['largest_multiplier']:.6f})."
        )
    drift = cubic["drift"]
    if drift is not None:
        rate = drift["floquet"]
        text = (
            f"At {drift['alpha0_deg']:.1f} deg the critical multiplier {rate['multiplier'][0]:.5f} over the period "
            f"{rate['period']:.5f} s gives ln|mu|/T = {rate['growth_rate']:.5f} 1/s"
        )
        if drift["simulation"] is not None:
            sim = drift["simulation"]
            text += (
                f"; the simulated drift of the cubic model (its roll averaged over a period) grows at "
                f"{sim['growth_rate']:.5f} 1/s from {sim['t_start']:.0f} to {sim['t_end']:.0f} s "
                f"({100 * drift['relative_difference']:+.1f}% from the multiplier's)"
            )
        out.append(
            text + f"; the simulation ends with status {drift['status']} at t = {_fmt(drift['t_stop'], '.1f')} s."
        )
    return [" ".join(out)]


def _models(cont):
    """(model, its part of the summary) for the full model's branch and, where it has one, the cubic model's."""
    cubic = cont.get("cubic", {})
    return [("full", cont)] + ([("cubic (Eq. 8)", cubic)] if cubic.get("hopf_deg") is not None else [])


#: The introduction of :func:`cycle_bifurcations_section`.
CYCLE_INTRO = (
    "Along each continued branch the nontrivial Floquet multipliers are followed from orbit to orbit: a real one "
    "through +1 is a fold (the branch turns back) or, on a symmetric orbit, a symmetry-breaking pitchfork of cycles; "
    "through -1 a period doubling; a complex pair a torus. Angles are interpolated between orbits."
)


def cycle_bifurcations_section(summaries) -> list[str]:
    """Beyond the paper: the limit cycle's own bifurcations from its Floquet multipliers, for the full model's
    branch and the cubic model's symmetric cycle of every reading (:mod:`wingrock.numerics.floquet`)."""
    rows = [
        (r, model, _range(part["range_deg"]), _bifurcations(part["bifurcations"]), part["multipliers"] or "no branch")
        for r, s in summaries.items()
        for model, part in _models(s["continuation"])
    ]
    header = ("reading", "model", "branch (deg)", "cycle bifurcations", "multipliers")
    out = ["## Beyond the paper: the limit cycle's own bifurcations (Floquet multipliers)", "", CYCLE_INTRO, ""]
    out += markdown_table(header, rows) + [""]
    for r, s in summaries.items():
        for _, part in _models(s["continuation"])[1:]:
            out += _cubic_sentence(r, part) + [""]
    return out


#: Labels of the theories compared with the continued branch (summary "theory" keys): the paper's and those of
#: :mod:`wingrock.reduction.orders`.
THEORIES = {"paper": "paper's MTS (Eq. 10 ordering)", **theory_orders.NAMES}


def _threshold_section(summaries) -> list[str]:
    """Where wing rock starts below a subcritical onset (summary ``threshold``, :mod:`wingrock.numerics.threshold`):
    each reading's statement and, at the check angles, AUTO's threshold beside the theory's and the
    simulations'."""
    out = ["## The disturbance that starts wing rock", ""]
    out += [f"- reading {r}: {s['threshold']['statement']}" for r, s in summaries.items()] + [""]
    rows = [
        (
            r,
            f"{e['alpha0_deg']:.3f}",
            f"{e['auto_beta_amp']:.4f}",
            *(_fmt(e.get(f"{k}_beta_amp"), ".4f") for k in ("fifth_order", theory_orders.BEST)),
            f"{e['below']['beta0']:.4f}: {e['below']['outcome']}",
            f"{e['above']['beta0']:.4f}: {e['above']['outcome']}",
            "none" if e["gust"] is None else f"{e['gust']['beta0']:.4f}",
        )
        for r, s in summaries.items()
        for e in s["threshold"]["at"]
    ]
    if rows:
        out += markdown_table(
            ("reading", "alpha0", "threshold beta amp (AUTO)", "fifth order", theory_orders.NAMES[theory_orders.BEST],
             "sideslip below: outcome", "sideslip above: outcome", "pure sideslip gust threshold"),
            rows,
        ) + [""]  # fmt: skip
    return out


def _range(pair):
    return "none" if pair is None else f"{pair[0]:.2f} - {pair[1]:.2f}"


def _theory_section(summaries):
    """Beyond the paper: p1 at the Hopf point three ways, the paper's error budget, accuracy of each order, the
    convergence limit of the amplitude series and the fold of cycles of a subcritical onset."""
    out = [
        "## Beyond the paper: how good is the paper's theory, and a consistent one",
        "",
        "p1 at the Hopf point from the paper's MTS, from the exact third-order reduction (full linear operator: "
        "exact Dutch-roll eigenvector and adjoint, damped pitch response; `wingrock.reduction.normal_form`) and from the first "
        "Lyapunov coefficient of the full model (Kuznetsov); the paper's error split into its approximations "
        "(Shapley shares in percent of |p1 exact|, adding up to the total; `wingrock.paper.error_budget`).",
        "",
    ]
    rows = []
    for r, s in summaries.items():
        th = s["theory"]
        p1, budget = th["p1_hopf"], th["error_budget"] or {}
        rows.append(
            (
                r,
                _fmt(p1["paper_mts"], ".5f"),
                _fmt(p1["exact"], ".7f"),
                _fmt(p1["lyapunov"], ".7f"),
                *(_fmt(budget.get(k), "+.2f") for k in ("pitch_damping", "eigenvector", "adjoint", "hopf_frequency")),
            )
        )
    out += markdown_table(
        (
            "reading",
            "p1 paper (MTS)",
            "p1 exact third order",
            "p1 Lyapunov",
            "pitch damping %",
            "eigenvector %",
            "adjoint %",
            "Hopf frequency %",
        ),
        rows,
    ) + [""]
    percents = [f"{100 * tol:g}%" for tol in theory_orders.TOLERANCES.values()]
    out += [
        f"Where each theory's beta amplitude stays within {', '.join(percents[:-1])} and {percents[-1]} of the "
        "continued branch (deg, the longest "
        "run of branch points); the per-point values are in `continuation/<reading>/orders.csv`. The default "
        "predictions at the simulated angles (`analytic_best_order` in the summary) use the order marked best.",
        "",
    ]
    rows = []
    for r, s in summaries.items():
        th = s["theory"]
        for key, label in THEORIES.items():
            ranges = th.get(key)
            if ranges is None:
                continue
            best = " (best)" if th.get("best_order") == key else ""
            rows.append((r, label + best, *(_range(ranges.get(t)) for t in theory_orders.TOLERANCES)))
    out += markdown_table(("reading", "theory", *(f"within {x}" for x in percents)), rows) + [""]
    out += [
        "Convergence of the amplitude series dA/dt = A (mu/2 + p1 A^2 + p5 A^4 + ...): its radius A_c in the "
        "beta amplitude by the root test over the computed coefficients (of the highest order) at each branch "
        "point, against the amplitude A of the cycle there. Beyond the first alpha0 where A >= A_c no "
        "truncation converges.",
        "",
    ]
    rows = []
    for r, s in summaries.items():
        c = s["theory"].get("convergence")
        if c is None:
            rows.append((r, "n/a (no branch)", "n/a", "n/a", "n/a"))
            continue
        rows.append(
            (
                r,
                "whole branch (A < A_c)" if c["limit_deg"] is None else f"{c['limit_deg']:.2f}",
                f"{_fmt(c['radius_min'], '.3f')} - {_fmt(c['radius_max'], '.3f')}",
                _fmt(c["max_amplitude_over_radius"], ".3f"),
                c["method"],
            )
        )
    out += markdown_table(
        ("reading", "no truncation converges beyond (deg)", "A_c over the branch (rad)", "largest A / A_c", "estimate"),
        rows,
    ) + [""]
    folds = {r: s["theory"].get("fold") for r, s in summaries.items() if s["theory"].get("fold")}
    if folds:
        out += [
            "Fold of cycles of the subcritical onset (deg): each order's against the continuation's "
            "(none: that truncation has no fold between the Hopf point and the validity range's end).",
            "",
        ]
        rows = [
            (
                r,
                label,
                _fmt(f["predicted_deg"].get(key), ".3f"),
                _fmt(f["continuation_deg"], ".3f"),
                _fmt(f["difference_deg"].get(key), "+.3f"),
            )
            for r, f in folds.items()
            for key, label in THEORIES.items()
            if key in f["predicted_deg"]
        ]
        out += markdown_table(("reading", "theory", "fold", "fold (AUTO)", "difference"), rows) + [""]
    return out


#: Numbers of the data file listed in the report's sensitivity table.
TOP_SENSITIVITIES = 10


def sensitivity_section(sensitivity: dict, top: int = TOP_SENSITIVITIES) -> list[str]:
    """Lines of the report's table of the ``top`` numbers with the largest onset sensitivity (sensitivity.json)."""
    v, angle = sensitivity["values"], sensitivity["limit_cycle_deg"]
    out = [f"## Which numbers of the data file drive the onset (reading {sensitivity['reading']})", ""]
    change = f"when one number grows by {100 * sensitivity['relative_change']:g} % of its value"
    if v.get("onset_deg") is None:
        margin = v.get("margin")
        out += [
            "There is no onset in the validity range at the data file's numbers, so the onset has no sensitivity. "
            + (
                "The table ranks the numbers by the change of the largest real part of the Dutch-roll eigenvalue "
                f"over the validity range (now {margin:+.4g} 1/s at {v['margin_deg']:.2f} deg; positive: the "
                f"Dutch roll comes nearer to instability) {change} (`study/sensitivity.csv` has every number)."
                if margin is not None
                else "There is no Dutch roll in the validity range either: nothing to rank."
            ),
            "",
        ]
        if margin is None:
            return out
        rows = [
            (r["rank"], f"`{r['name']}`", f"{r['value']:g}", _signed(r["margin_per_10pct"], ".4g"))
            for r in sensitivity["ranked"][:top]
        ]
        return out + markdown_table(("rank", "number", "value", "largest Re(lambda_DR) (1/s)"), rows) + [""]
    out += [
        f"Exact derivatives of the parametric model (`study/sensitivity.csv` has every number): the change of the "
        f"onset (now {_fmt(v.get('onset_deg'), '.4f')} deg), of p1 at the onset (now {_fmt(v.get('p1'))}) and "
        f"of the fifth-order beta amplitude at {angle:g} deg (now {_fmt(v.get('beta_amp'))} rad) {change}, "
        "ranked by the onset's.",
        "",
    ]
    rows = [
        (
            r["rank"],
            f"`{r['name']}`",
            f"{r['value']:g}",
            _signed(r["onset_deg_per_10pct"], ".4f"),
            _signed(r["p1_per_10pct"], ".4g"),
            _signed(r["beta_amp_per_10pct"], ".4g"),
        )
        for r in sensitivity["ranked"][:top]
    ]
    return out + markdown_table(("rank", "number", "value", "onset (deg)", "p1", "beta amplitude (rad)"), rows) + [""]


def _signed(x, spec):
    return "n/a" if x is None or x != x else format(x, "+" + spec)


def _fold_lines(m: dict) -> list[str]:
    """The stability map's fold of cycles: the bistable band's statement and the normal form's fold against
    AUTO's (map.json's ``bistable`` and ``fold_check``)."""
    out = [f"- {m['bistable']['statement']}"] if m.get("bistable") else []
    check = m.get("fold_check") or {}
    rows = check.get("rows", [])
    if not rows:
        return out + ["- No fold of cycles continued by AUTO (no Bautin point with p5 < 0, or the check is off)."]
    out += [
        f"- AUTO's two-parameter continuation of the fold of cycles against the normal form's (order {check['order']} "
        f"and 5), nearest the Bautin point first (`study/fold_curve.csv`; largest difference at order "
        f"{check['order']}: {_fmt(check['max_abs_difference_deg'], '.2e')} deg):",
        "",
    ]
    out += markdown_table(
        ("P", "distance from the Bautin point", "onset (deg)", "fold, AUTO (deg)", f"order {check['order']} - AUTO",
         "order 5 - AUTO"),
        [
            (f"{r['value']:.6g}", f"{r['distance']:.4g}", f"{r['onset_deg']:.4f}", f"{r['auto_deg']:.4f}",
             _fmt(r["difference_deg"], "+.2e"), _fmt(r["fifth_order_difference_deg"], "+.2e"))
            for r in rows
        ],
    )  # fmt: skip
    return out


def study_markdown(sensitivity: dict, stability_map: dict, uncertainty: dict) -> str:
    """study/report.md: the sensitivities, the stability map and the uncertainty study of one reading."""
    out = [f"# Parameter studies, reading {sensitivity['reading']}", ""] + sensitivity_section(sensitivity)
    m = stability_map
    out += [
        "## Stability map",
        "",
        f"The onset over `{m['parameter']}` from {m['range'][0]:g} to {m['range'][1]:g} (nominal {m['nominal']:g}; "
        "`study/map.csv`, `fig_map`), with p1 along it:",
        "",
    ]
    out += markdown_table(
        ("stretch", f"from {m['parameter']}", "to"),
        [(s["kind"], f"{s['from']:g}", f"{s['to']:g}") for s in m["stretches"]],
    ) + [""]
    out += [f"- {b['statement']}" for b in m["bautin"]] or [
        "- No Bautin point (p1 = 0) on the onset curve in this range."
    ]
    check = m["auto_check"]
    if check["points"]:
        out.append(
            f"- AUTO's two-parameter continuation of the Hopf point: {check['points']} points, largest "
            f"difference from the onset curve {_fmt(check['max_abs_difference_deg'], '.2e')} deg "
            f"({'within' if check['within'] else 'outside'} {check['tolerance_deg']:g} deg)."
        )
    else:
        out.append("- No AUTO check (switched off, or no Hopf point at the nominal numbers).")
    out += _fold_lines(m)
    out += ["", "## Uncertainty", ""]
    u = uncertainty
    if not u["uncertain"]:
        return "\n".join(out + [u["statement"], ""])
    listed = ", ".join(
        f"`{e['name']}` ({100 * e['amount']:g} % {e['distribution']})"
        if e["kind"] == "relative"
        else f"`{e['name']}` (+-{e['amount']:g} {e['distribution']})"
        for e in u["uncertain"]
    )
    out += [f"{u['samples']} samples ({u['evaluations']} variants, seed {u['seed']}; {u['method']}) of {listed}.", ""]
    rows = []
    for key, label, spec in (
        ("onset_deg", "onset (deg)", ".4f"),
        ("beta_amp", f"beta amplitude at {u['limit_cycle_deg']:g} deg (rad)", ".4f"),
    ):
        q = u["quantiles"][key]
        rows.append(
            (
                label,
                *(
                    ("n/a",) * 3
                    if q is None
                    else (f"{q[f'q{p}']:{spec}} +- {q[f'q{p}_se']:.1g}" for p in ("05", "50", "95"))
                ),
                "n/a" if q is None else q["count"],
            )
        )
    out += markdown_table(("quantity", "5 %", "50 %", "95 %", "samples"), rows) + [""]
    out += markdown_table(
        ("regime", "probability"),
        [(k, f"{p['p']:.4f} +- {p['se']:.1g}") for k, p in u["regime_probability"].items() if p["p"] > 0],
    ) + [""]
    if u["causes"]:
        out += [
            "Samples without a result, by cause: " + ", ".join(f"{k} {v}" for k, v in u["causes"].items()) + ".",
            "",
        ]
    c = u["censored_onset"]
    lo, hi = c["validity_deg"]
    labels = {
        "onset_censored_deg": f"onset censored to the validity range [{lo:g}, {hi:g}] deg (a variant without an "
        f"onset counts as {hi:g} deg, no onset below it: {c['at_alpha0_max']} of {u['evaluations']} evaluations; "
        f"or as {lo:g} deg where its Dutch roll is undamped from {lo:g} deg on: {c['at_alpha0_min']})",
        "beta_amp": f"beta amplitude at {u['limit_cycle_deg']:g} deg (0 where the trim is stable)",
    }
    for key, label in labels.items():
        s = u["sobol"][key]
        if s is None or s["S1"] is None:
            why = (
                f"{s['missing']} of {u['evaluations']} evaluations have no value (causes above), and indices over "
                "the blocks without them would be those of a selection of the samples"
                if s and s["missing"]
                else "too few samples, or no variance"
            )
            out += [f"Sobol' indices of the {label}: not available ({why}).", ""]
            continue
        out += [
            f"Sobol' indices of the {label}, over all {s['blocks']} blocks; the first-order indices add up to "
            f"{s['S1_sum']:.3f} +- {s['S1_sum_se']:.2g}:",
            "",
        ]
        out += markdown_table(
            ("number", "first order S1", "total ST"),
            [
                (f"`{e['name']}`", f"{a:.3f} +- {da:.2g}", f"{b:.3f} +- {db:.2g}")
                for e, a, da, b, db in zip(u["uncertain"], s["S1"], s["S1_se"], s["ST"], s["ST_se"])
            ],
        ) + [""]
    return "\n".join(out)


def ensemble_report(s: dict, simulated: dict | None = None) -> str:
    """ensemble/report.md: the ensemble of readings of a data file's garbled terms (wingrock.studies.ensemble.summarise)
    for a reader: the counts, the criteria, the spreads over the consistent members, the named readings, the
    extremes of the beta amplitude (with ``simulated``, ensemble/extremes.json's entries: their full-model
    simulations) and the id that moves each result most."""
    results = s["results"]
    c = s["criteria"]
    product = " x ".join(str(n) for n in s["candidates"].values())
    out = [
        "# Every reading of the garbled data",
        "",
        f"Source: `{s['source']}`. Each garbled term id declares its candidate readings ([candidates]); a member "
        f"picks one per id: {product} = **{s['members']}** members, in {s['linear_classes']} distinct linear "
        "readings (the linear results depend on the linear terms only).",
        "",
        "A member is consistent with the paper when its onset (first - to + crossing of Re lambda_DR) lies within "
        f"{c['onset_tolerance_deg']:g} deg of {c['onset_deg']:g} deg, it is stable at {c['stable_deg']:g} deg "
        f"(Re lambda_DR < 0) and shows wing rock at {c['wing_rock_deg']:g} deg (Re lambda_DR > 0 with a stable "
        f"fifth-order limit cycle). Amplitudes and the pitch offset are the fifth order's at "
        f"{c['limit_cycle_deg']:g} deg.",
        "",
        *markdown_table(
            ("members", "count"),
            [
                ("all", s["members"]),
                ("without an onset in the validity range", s["members_without_onset"]),
                ("onset within the tolerance", s["members_with_onset_within_tolerance"]),
                (
                    "passing the linear criteria (onset, stable, Re lambda_DR > 0 at the wing-rock angle)",
                    s["linear_consistent_members"],
                ),
                ("consistent (also a stable fifth-order cycle at the wing-rock angle)", s["consistent_members"]),
                (
                    "consistent, but no stable fifth-order cycle at the limit-cycle angle",
                    s["consistent_without_cycle_at_limit_cycle_angle"],
                ),
            ],
        ),
        "",
        "## Spread over the consistent members",
        "",
    ]
    rows = []
    for k, what in results.items():
        sp = s["spreads"][k]
        most = s["most_influential"][k]
        rows.append(
            (
                what,
                *(("n/a",) * 4 if sp is None else (_fmt(sp["min"]), _fmt(sp["median"]), _fmt(sp["max"]), sp["count"])),
                f"{most['variance_share'] or 'n/a'} ({_fmt(most['share'], '.2f')})",
                f"{most['one_at_a_time'] or 'n/a'} ({_fmt(most['one_at_a_time_range'])})",
            )
        )
    out += markdown_table(
        (
            "result",
            "min",
            "median",
            "max",
            "members",
            "largest variance share",
            f"largest one-at-a-time range (others at {s['default_reading']})",
        ),
        rows,
    )
    out += ["", "## The named readings", ""]
    out += markdown_table(
        ("reading", "consistent", "onset (deg)", "p1", "beta amp", "roll amp", "pitch offset", "regime", "picks"),
        [
            (
                name,
                "yes" if r["consistent"] else "no",
                _fmt(r["onset_deg"], ".4f"),
                _fmt(r["p1"]),
                _fmt(r["beta_amp"]),
                _fmt(r["phi_amp"]),
                _fmt(r["theta_mean"]),
                r["regime"],
                f"`{r['labels']}`",
            )
            for name, r in s["readings"].items()
        ],
    )
    if s.get("extremes"):
        out += ["", "## Extremes of the beta amplitude among the consistent members", ""]
        out += markdown_table(
            ("member", "beta amp", "roll amp", "pitch offset", "onset (deg)", "p1", "picks"),
            [
                (
                    key.replace("_", " "),
                    _fmt(r["beta_amp"]),
                    _fmt(r["phi_amp"]),
                    _fmt(r["theta_mean"]),
                    _fmt(r["onset_deg"], ".4f"),
                    _fmt(r["p1"]),
                    f"`{r['labels']}`",
                )
                for key, r in s["extremes"].items()
            ],
        )
        if simulated:
            out += [
                "",
                "The same members simulated (the full model, as the pipeline's simulations, at "
                f"{next(iter(simulated.values()))['alpha0_deg']:g} deg): the spread is the model's, not only the "
                "theory's.",
                "",
            ]
            out += markdown_table(
                (
                    "member",
                    "simulation",
                    "beta amp (sim)",
                    "beta amp (theory)",
                    "roll amp (sim)",
                    "roll amp (theory)",
                    "pitch offset (sim)",
                    "pitch offset (theory)",
                ),
                [
                    (
                        key.replace("_", " "),
                        e["simulation"]["message"] if not e["simulation"].get("limit_cycle") else "limit cycle",
                        _fmt(e["simulation"].get("beta_amp")),
                        _fmt(e["theory"]["beta_amp"]),
                        _fmt(e["simulation"].get("phi_amp")),
                        _fmt(e["theory"]["phi_amp"]),
                        _fmt(e["simulation"].get("theta_mean")),
                        _fmt(e["theory"]["theta_mean"]),
                    )
                    for key, e in simulated.items()
                ],
            )
    out += [
        "",
        f"## Each garbled id, one at a time (the others at {s['default_reading']})",
        "",
        "The range of each result over the id's candidates, and the share of its variance over the consistent "
        "members that the id's candidate explains (eta^2).",
        "",
    ]
    rows = []
    for i, e in s["one_at_a_time"].items():
        rows.append(
            (
                i,
                s["candidates"][i],
                ", ".join(e["consistent"]) or "none",
                *(f"{_fmt(e[k]['range'])} / {_fmt(s['variance_shares'][k].get(i), '.2f')}" for k in results),
            )
        )
    out += markdown_table(
        ("id", "candidates", "consistent candidates", *[f"{k}: range / share" for k in results]), rows
    )
    return "\n".join(out) + "\n"
