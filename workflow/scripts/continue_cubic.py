"""Rule continue_cubic: the paper's cubic model (Eq. 8), its symmetric cycle continued from its Hopf point (AUTO),
the cycle's bifurcations from the Floquet multipliers, the asymmetric cycles of a symmetry-breaking pitchfork
(shooting) and the check against the drift of the cubic model's simulation at the limit-cycle angle.

Without an onset, or without a Hopf point of the cubic model, the tables are written empty (header only) and the
summary says so.
"""

import numpy as np

from wingrock.files import read_json, read_table, write_json, write_table
from wingrock.inputs import aircraft
from wingrock.model import eom
from wingrock.model.states import LATERAL_X_INDEX, X_NAMES
from wingrock.numerics import compiled, continuation, floquet, responses, shooting
from wingrock.pipeline import log, run_step

#: Columns of cubic_branch.csv: every state's amplitude and mean (the means of beta and phi vanish on the
#: symmetric cycle).
AMPLITUDES = MEANS = ["beta", "phi", "theta"]
#: AUTO has jumped (to another branch) where one step in alpha0 exceeds this many times both steps beside it (its
#: steps grow at most about twofold from one to the next, from the Hopf point on).
JUMP_FACTOR = 10.0
#: The section of the shooting (beta' = 0) and the state whose mean measures the asymmetry (phi).
PHASE, ASYMMETRY = X_NAMES.index("betadot"), X_NAMES.index("phi")


def empty(sm, reason):
    log.info("%s: nothing to continue", reason)
    write_table(sm.output.csv, {c: [] for c in continuation.branch_columns(AMPLITUDES, MEANS)}, exact=True)
    write_table(sm.output.floquet, {"alpha0_deg": []})
    write_table(sm.output.asymmetric, {c: [] for c in shooting.ASYMMETRIC_COLUMNS})
    write_json({"continuation": {"cubic": {"hopf_deg": None, "orbits": 0, "reason": reason}}}, sm.output.summary)


def asymmetric_branch(fields, start, result, pitchfork):
    """The symmetric orbit at the pitchfork and the asymmetric cycles branching there (shooting), from the cubic
    model's cycle on the stable side, reached from the simulations' initial attitude ``start``."""
    k = pitchfork.orbit
    _, x0 = compiled.initial_states(fields.gV, result.alpha0_deg[k], start)
    field = fields.cubic.func
    x, T = shooting.settle(field, np.array(x0), result.alpha0_deg[k], shooting.SETTLE_S, PHASE)
    sym = shooting.symmetric_orbit(field, x, T, pitchfork.alpha0_deg, PHASE, ASYMMETRY, LATERAL_X_INDEX)
    roll = float(np.interp(pitchfork.alpha0_deg, result.alpha0_deg[k : k + 2], result.amplitude["phi"][k : k + 2]))
    means = [f * roll for f in shooting.ASYMMETRY_FRACTIONS]
    return sym, shooting.asymmetric_orbits(field, sym, means, PHASE, ASYMMETRY)


def main(sm):
    ac = aircraft.load(sm.input.aircraft)
    cfg, placed = sm.params.continuation, read_json(sm.input.analysis)["angles"]
    if placed["orbit_range_deg"] is None:
        return empty(sm, "no onset in the validity range")
    cubic = eom.from_dict(read_json(sm.input.coefficients))
    try:
        result = continuation.hopf_continuation(
            eom.X,
            eom.as_floats(cubic.first_order()),
            eom.a0,
            (ac.validity["alpha0_min"], ac.validity["alpha0_max"]),
            placed["orbit_range_deg"],
            names=list(X_NAMES),
            orbit_dsmax=cfg["orbit_dsmax"],
            timeout=cfg["timeout_s"],
        )
    except continuation.NoHopfError as err:
        return empty(sm, str(err))
    symmetric = floquet.symmetric_orbits(result.mean, result.amplitude)
    # the symmetric cycle only, up to where AUTO leaves it of its own accord: at a branch point (an asymmetric
    # orbit) or by a jump in alpha0 past a bifurcation (a step far longer than those beside it)
    n = len(symmetric) if symmetric.all() else int(np.argmin(symmetric))
    steps = np.abs(np.diff(result.alpha0_deg[:n]))
    jumps = [k for k in range(1, len(steps) - 1) if steps[k] > JUMP_FACTOR * max(steps[k - 1], steps[k + 1])]
    n = jumps[0] + 1 if jumps else n
    result = continuation.truncated(result, n)
    found = floquet.classify(
        result.alpha0_deg, result.multipliers, point_type=result.point_type, symmetric=symmetric[:n]
    )
    lost = next((b for b in found if b.stable_before), None)
    log.info("cubic model: Hopf point at %.6f deg, %d symmetric orbits, %s", result.hopf[0].alpha0_deg, n, found)
    write_table(sm.output.csv, result.columns(amplitudes=AMPLITUDES, means=MEANS), exact=True)
    write_table(sm.output.floquet, floquet.multiplier_columns(result.alpha0_deg, result.multipliers))
    summary = {
        "hopf_deg": result.hopf[0].alpha0_deg,
        "orbits": n,
        "range_deg": [float(result.alpha0_deg.min()), float(result.alpha0_deg.max())],
        "bifurcations": [b.to_dict() for b in found],
        "multipliers": floquet.stability_statement(result.alpha0_deg, result.multipliers, found),
        "loses_stability": lost.to_dict() if lost else None,
        "asymmetric": None,
        "drift": None,
    }
    rows = {c: [] for c in shooting.ASYMMETRIC_COLUMNS}
    fields = compiled.Models.from_dict(read_json(sm.input.generated)["models"])
    if lost is not None and lost.kind == "pitchfork":
        start = compiled.initial_attitude(sm.params.simulation["initial_attitude"], ac.stated)
        _, orbits = asymmetric_branch(fields, start, result, lost)
        rows = shooting.asymmetric_columns(orbits)
        below = all(o.alpha0_deg < lost.alpha0_deg for o in orbits)
        stable = [bool(s) for s in rows["stable"]]
        summary["asymmetric"] = {
            "pitchfork_deg": lost.alpha0_deg,
            "side": "below" if below else "above",
            "criticality": "subcritical" if below else "supercritical",
            "alpha0_deg": [float(min(rows["alpha0_deg"])), float(max(rows["alpha0_deg"]))],
            "phi_mean": [float(min(rows["phi_mean"])), float(max(rows["phi_mean"]))],
            "stable": all(stable),
            "unstable": not any(stable),
            "largest_multiplier": float(max(rows["multiplier_max"])),
        }
    write_table(sm.output.asymmetric, rows)
    at = placed["limit_cycle_deg"]
    rate = floquet.critical_rate(result.alpha0_deg, result.multipliers, result.period, at)
    case = read_json(sm.input.simulation)["cases"]
    sim = next(iter(case.values()))["numerical_cubic"]
    if rate is not None and rate["growth_rate"] > 0:
        history = read_table(sm.input.history)
        keep = np.isfinite(history["phi_cubic"])  # up to where the simulation left the validity region
        t = history["t"][keep]
        k = int(np.argmin(np.abs(result.alpha0_deg - at)))
        drift = floquet.drift_growth_rate(
            t,
            responses.slow_part(t, history["phi_cubic"][keep], rate["period"]),
            rate["period"],
            sm.params.simulation["window_s"],
            result.amplitude["phi"][k],
        )
        summary["drift"] = {
            "alpha0_deg": at,
            "floquet": rate,
            "simulation": drift,
            "relative_difference": None if drift is None else drift["growth_rate"] / rate["growth_rate"] - 1,
            "t_stop": sim.get("t_stop"),
            "status": sim.get("status"),
        }
    log.info("cubic model at %s deg: %s", at, summary["drift"])
    write_json({"continuation": {"cubic": summary}}, sm.output.summary)


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
