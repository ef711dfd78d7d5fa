"""Rule trim_jsbsim: JSBSim's trims and linearisation over alpha0, the Dutch roll in JSBSim and in the
project's two frames, the Hopf points refined by trimming at the crossings, and the onset budget."""

import numpy as np

from wingrock.files import read_json, write_json, write_table
from wingrock.jsbsim import analysis, fdm, lateral
from wingrock.pipeline import log, run_step

FRAMES = {"jsbsim": "jsbsim", "extended": frozenset(lateral.TERMS), "paper": frozenset()}


def main(sm):
    cfg = sm.params.cfg
    model = read_json(sm.input.model)
    study = analysis.Study(model["aircraft"], model["open_loop"], cfg["altitude_ft"], *cfg["speed_scan_fps"])
    log.info("speed scan: %d trims, %s", len(study.scan.speeds), study.scan.reason)
    a = cfg["alpha0_deg"]
    grid = np.round(np.arange(a["start"], a["stop"] + a["step"] / 2, a["step"]), 9)
    trims, failures = [], []
    for k, alpha0 in enumerate(grid):
        try:
            trims.append(study.trim(alpha0))
        except fdm.TrimFailed as err:
            failures.append({"alpha0_deg": float(alpha0), "reason": str(err)})
        log.info(
            "trim %d/%d at %.2f deg: %s",
            k + 1,
            len(grid),
            alpha0,
            failures[-1]["reason"] if failures and failures[-1]["alpha0_deg"] == alpha0 else "ok",
        )
    if not trims:  # a statement in the report, not a failed build
        statement = f"no trim over alpha0 = {grid[0]:g} to {grid[-1]:g} deg: {failures[0]['reason']}"
        log.info("%s", statement)
        names = ["alpha0_deg", "V_fps", "theta_rad", "rho_slug_ft3", "mach"]
        write_table(sm.output.linear, {k: [] for k in names + [f"{f}_{p}" for f in FRAMES for p in ("re", "im")]})
        budget = {
            "paper_deg": None,
            "extended_deg": None,
            "shift_deg": None,
            "defined": False,
            "shares_deg": {t: None for t in lateral.TERMS},
            "subsets": {},
        }
        write_json(
            {
                "reference_deg": None,
                "altitude_ft": cfg["altitude_ft"],
                "onsets": {f: [] for f in FRAMES},
                "budget": budget,
                "failures": failures,
                "scan_stop": study.scan.reason,
                "max_eigenvalue_gap": None,
                "statement": statement,
                "sensitivity": None,
            },
            sm.output.onsets,
        )
        write_json({"trims": [], "failures": failures, "open_loop": model["open_loop"]}, sm.output.trims)
        return
    angles = np.array([t["alpha0_deg"] for t in trims])
    ref_deg = 0.5 * (angles[0] + angles[-1]) if cfg["reference_deg"] == "auto" else cfg["reference_deg"]
    reference = study.trim(angles[np.argmin(np.abs(angles - ref_deg))])
    columns = {
        "alpha0_deg": angles,
        **{k: np.array([t[k] for t in trims]) for k in ("V_fps", "theta_rad", "rho_slug_ft3", "mach")},
    }
    for name, frame in FRAMES.items():
        lam = [study.dutch_roll(x, frame, reference) for x in angles]
        columns[f"{name}_re"] = np.array([np.nan if z is None else z.real for z in lam])
        columns[f"{name}_im"] = np.array([np.nan if z is None else z.imag for z in lam])
    write_table(sm.output.linear, columns)
    onsets = {}
    for name, frame in FRAMES.items():
        found = []
        for x, kind in lateral.crossings(angles, columns[f"{name}_re"]):
            i = int(np.searchsorted(angles, x))
            refined = study.refine(angles[i - 1], angles[i], frame, reference)
            found.append({"grid_deg": x, "refined_deg": refined, "kind": kind})
        onsets[name] = found
        log.info("%s frame: %s", name, [(round(f["refined_deg"], 4), f["kind"]) for f in found] or "no crossing")

    def first_loss(terms):
        re = []
        for x in angles:
            lam = study.dutch_roll(x, frozenset(terms), reference)
            re.append(np.nan if lam is None else lam.real)
        losses = [x for x, kind in lateral.crossings(angles, np.array(re)) if kind == "loss"]
        return losses[0] if losses else np.nan

    losses = [o["refined_deg"] for o in onsets["extended"] if o["kind"] == "loss"]
    sensitivity = {"hopf_deg": losses[0], "rows": analysis.onset_sensitivities(study, losses[0])} if losses else None
    values = {}
    shares = lateral.shapley(lambda s: values.setdefault(s, first_loss(s)))
    total = values[frozenset(lateral.TERMS)] - values[frozenset()]
    budget = {
        "paper_deg": values[frozenset()],
        "extended_deg": values[frozenset(lateral.TERMS)],
        "shift_deg": total,
        "shares_deg": shares,
        "defined": bool(np.isfinite(total)),
        "subsets": {"+".join(sorted(s)) or "paper": v for s, v in values.items()},
    }
    write_json(
        {
            "reference_deg": reference["alpha0_deg"],
            "altitude_ft": cfg["altitude_ft"],
            "onsets": onsets,
            "budget": budget,
            "failures": failures,
            "sensitivity": sensitivity,
            "scan_stop": study.scan.reason,
            "statement": f"{len(trims)} of {len(grid)} trims",
            "max_eigenvalue_gap": float(
                np.nanmax(
                    np.hypot(
                        columns["jsbsim_re"] - columns["extended_re"], columns["jsbsim_im"] - columns["extended_im"]
                    )
                )
            ),
        },
        sm.output.onsets,
    )
    for t in trims:
        t["jsbsim_eigenvalues"] = [[z.real, z.imag] for z in map(complex, t["jsbsim_eigenvalues"])]
    write_json({"trims": trims, "failures": failures, "open_loop": model["open_loop"]}, sm.output.trims)


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
