"""The replication report: each statement of the paper beside our value and a verdict, per reading.

Built from the per-reading summaries (the same content as results/summary.json). Verdicts are
decided by stated rules, never by hand:

* "agrees": the paper's qualitative statement holds in our simulation, and a quantitative statement
  is met within the tolerance named in its row;
* "partly": the qualitative statement holds but the number misses the tolerance;
* "differs": the statement does not hold for our rebuild.
"""

from __future__ import annotations

from . import paper
from .pipeline import angle_key, markdown_table

#: Tolerances of the quantitative verdicts.
ONSET_TOL_DEG = 0.05          # onset angle against the paper's 29.23 deg
AMPLITUDE_TOL = 0.10          # analytic amplitude against the simulation (relative)
FREQUENCY_TOL = 0.01          # analytic lateral frequency against the simulation (relative)
RATIO_TOL = 0.01              # theta / lateral frequency against 2
OFFSET_TOL = 0.10             # analytic pitch offset m0 A1^2 against the simulated mean (relative)
THIRD_MODE_TOL = 0.5          # analytic extreme of C(t) against the simulated slow part (relative)


def _fmt(x, spec=".4g"):
    return "n/a" if x is None else format(x, spec)


def _pct(x):
    return None if x is None else 100 * x


def statements(s: dict) -> list[tuple[str, str, str, str]]:
    """Rows (statement, paper, ours, verdict) for one reading's summary ``s``."""
    rows = []
    onset = s["onset_deg"]
    ours = onset["mts_mu"]
    rows.append(("onset of wing rock (mu = 0)", f"{paper.ONSET_DEG} deg",
                 f"{ours:.3f} deg (eigenvalue {onset['eigenvalue']:.3f}, continuation "
                 f"{_fmt(onset.get('continuation'), '.3f')})",
                 "agrees" if abs(ours - paper.ONSET_DEG) <= ONSET_TOL_DEG else "differs"))
    c = s["cases"]
    if not all(angle_key(a) in c for a in (paper.STABLE_DEG, paper.WING_ROCK_DEG, paper.LIMIT_CYCLE_DEG)):
        return rows  # the configuration does not simulate the paper's angles
    stable = c[angle_key(paper.STABLE_DEG)]["numerical"]
    rows.append((f"stable at {paper.STABLE_DEG} deg", "response decays",
                 f"envelope {stable.get('envelope', stable['status'])}, mu = {s['linear'][angle_key(paper.STABLE_DEG)]['mu']:.4f}",
                 "agrees" if stable.get("envelope") in ("decaying", "no_oscillation") else "differs"))
    rock = c[angle_key(paper.WING_ROCK_DEG)]["numerical"]
    rows.append((f"wing rock at {paper.WING_ROCK_DEG} deg", "sustained oscillation",
                 f"limit cycle: {rock['limit_cycle']}, roll amplitude {_fmt(rock.get('phi_amp'))} rad",
                 "agrees" if rock["limit_cycle"] else "differs"))
    lco = c[angle_key(paper.LIMIT_CYCLE_DEG)]
    num, err = lco["numerical"], lco["errors"]
    ok_amp = err.get("beta_amp") is not None and abs(err["beta_amp"]) <= AMPLITUDE_TOL
    ok_freq = err.get("lateral_freq") is not None and abs(err["lateral_freq"]) <= FREQUENCY_TOL
    rows.append((f"{paper.LIMIT_CYCLE_DEG} deg: analytic amplitude history and limit-cycle frequency "
                 "'very well' predicted", "close agreement",
                 f"beta amplitude {_fmt(lco['analytic_time_history']['beta_amp'])} vs {_fmt(num.get('beta_amp'))} rad "
                 f"({_fmt(_pct(err.get('beta_amp')), '+.1f')}%), frequency {_fmt(lco['analytic_time_history']['lateral_freq'])} "
                 f"vs {_fmt(num.get('lateral_freq'))} rad/s ({_fmt(_pct(err.get('lateral_freq')), '+.2f')}%)",
                 "agrees" if num["limit_cycle"] and ok_amp and ok_freq else "partly" if num["limit_cycle"] else "differs"))
    ratio = num.get("freq_ratio")
    ok_ratio = ratio is not None and abs(ratio - 2) <= RATIO_TOL
    rows.append(("theta oscillates at twice the lateral frequency about a new equilibrium",
                 "ratio 2, offset predicted",
                 f"ratio {_fmt(ratio, '.4f')}; mean theta {_fmt(num.get('theta_mean'))} rad "
                 f"(analytic m0 A1^2 = {_fmt(lco['analytic']['theta_mean'])} rad)",
                 "agrees" if ok_ratio and err.get("theta_mean") is not None and abs(err["theta_mean"]) <= OFFSET_TOL else
                 "partly" if ok_ratio else "differs"))
    tm = lco.get("third_mode")
    if tm:
        same_sign = tm["numerical"]["extreme"] * tm["analytic"]["extreme"] > 0
        rows.append(("a slow third mode C(t) makes the roll initially asymmetric", "asymmetry, predicted",
                     f"slow part of the simulated roll reaches {tm['numerical']['extreme']:+.4f} rad at "
                     f"t = {tm['numerical']['t']:.1f} s; analytic C {tm['analytic']['extreme']:+.4f} rad at "
                     f"t = {tm['analytic']['t']:.1f} s",
                     "agrees" if same_sign and abs(tm["analytic"]["extreme"] / tm["numerical"]["extreme"] - 1) <= THIRD_MODE_TOL
                     else "partly" if same_sign else "differs"))
    return rows


def markdown(summaries: dict[str, dict], angles) -> str:
    """The replication report for the readings in ``summaries`` (first = the default reading)."""
    readings = list(summaries)
    out = ["# Replication report: Go & Ramnath, three-degree-of-freedom wing rock", "",
           "Every number below is computed by the pipeline from the appendix data "
           "(`data/generic_fighter.txt`); the paper's own statements are in the second column. "
           f"Readings of the garbled appendix: {', '.join(readings)} (see the data file and "
           "`../shared/paper/appendix-reading.md`). Verdict rules: onset within "
           f"{ONSET_TOL_DEG} deg; amplitude within {100 * AMPLITUDE_TOL:.0f}%; frequency within "
           f"{100 * FREQUENCY_TOL:.0f}%; frequency ratio within {RATIO_TOL} of 2; pitch offset within "
           f"{100 * OFFSET_TOL:.0f}%; extreme of the third mode within {100 * THIRD_MODE_TOL:.0f}% "
           "(see `wingrock.report`).", ""]
    for r in readings:
        out += [f"## The paper's statements, reading {r}", ""]
        out += markdown_table(("statement", "paper", "ours", "verdict"), statements(summaries[r])) + [""]
    out += ["## Onset angle three ways (deg)", ""]
    out += markdown_table(("reading", "paper", "root of mu (MTS)", "Dutch-roll eigenvalue", "Hopf point (AUTO)"),
                  [(r, paper.ONSET_DEG, f"{s['onset_deg']['mts_mu']:.4f}", f"{s['onset_deg']['eigenvalue']:.4f}",
                    _fmt(s["onset_deg"].get("continuation"), ".4f")) for r, s in summaries.items()]) + [""]
    out += ["## Analytic against numerical (full model)", "",
            "Relative errors (analytic - numerical)/numerical; theta offset as an absolute error in rad. "
            "Without a limit cycle the amplitude error is replaced by the error of the envelope's decay rate. "
            "'cubic' is the simulation of Eq. 8.", ""]
    rows = []
    for r, s in summaries.items():
        for a in angles:
            c = s["cases"][angle_key(a)]  # every configured case is simulated
            e = c["errors"]
            cycle = c["numerical"]["limit_cycle"]
            amp_err = e.get("beta_amp") if cycle else e.get("envelope_growth_rate")
            rows.append((r, angle_key(a), _fmt(c["numerical"].get("beta_amp")), _fmt(c["analytic_time_history"].get("beta_amp")),
                         _fmt(_pct(amp_err), "+.1f") + ("" if cycle else " (decay rate)"),
                         _fmt(_pct(e.get("lateral_freq")), "+.3f"), _fmt(e.get("theta_mean_abs"), "+.4f"),
                         _fmt(_pct(e.get("rise_time")), "+.1f"),
                         c["numerical_cubic"]["status"] + ("" if c["numerical_cubic"]["limit_cycle"] else ", no cycle")))
    out += markdown_table(("reading", "alpha0", "beta amp (sim)", "beta amp (analytic)", "amp err %", "freq err %",
                   "theta offset err (rad)", "rise time err %", "cubic model"), rows) + [""]
    out += ["## Independent checks of the theory", ""]
    rows = []
    for r, s in summaries.items():
        ch = s["checks"]
        rows.append((r, f"{ch['mu_vs_eigenvalue']['onset_difference_deg']:+.4f}",
                     f"{ch['mu_vs_eigenvalue']['max_abs_difference']:.4f}",
                     f"{ch['p1_vs_lyapunov']['p1_mts']:.4f}", f"{ch['p1_vs_lyapunov']['p1_lyapunov']:.4f}",
                     f"{100 * ch['p1_vs_lyapunov']['relative_difference']:+.1f}%"))
    out += markdown_table(("reading", "mu onset - eigenvalue onset (deg)", "max |mu - 2 Re(lambda_DR)| (1/s)",
                   "p1 (MTS) at Hopf", "p1 (Lyapunov, Kuznetsov)", "difference"), rows) + [""]
    out += ["## Where the asymptotic theory stays accurate (continuation)", ""]
    rows = []
    for r, s in summaries.items():
        cont = s["continuation"]
        within = cont["analytic_within_tolerance_deg"]
        rows.append((r, f"{cont['hopf_deg']:.4f}",
                     "none" if within is None else f"{within[0]:.2f} - {within[1]:.2f}",
                     "yes" if cont["stable_everywhere"] else "no"))
    out += markdown_table(("reading", "Hopf (deg)", f"analytic amplitude within {100 * summaries[readings[0]]['continuation']['tolerance']:.0f}% (deg)",
                   "branch stable throughout"), rows) + [""]
    rows = [(r, k, _fmt(v["continuation_beta_amp"]), _fmt(v["simulation_beta_amp"]), _fmt(v["analytic_beta_amp"]))
            for r, s in summaries.items() for k, v in sorted(s["continuation"]["sweep"].items(), key=lambda kv: float(kv[0]))]
    out += markdown_table(("reading", "alpha0", "beta amp, continuation", "beta amp, simulation", "beta amp, analytic"), rows)
    return "\n".join(out) + "\n"
