"""Rule simulate_jsbsim: JSBSim's open-loop simulation from its trim at one angle (wingrock.jsbsim)."""

from wingrock.files import read_json, write_json, write_table
from wingrock.jsbsim import analysis, fdm
from wingrock.pipeline import log, run_step

#: Samples kept of the simulation (every second step of JSBSim's 120 Hz).
STORE_EVERY = 2


def main(sm):
    cfg = sm.params.cfg
    alpha0 = float(sm.wildcards.alpha0)
    model = read_json(sm.input.model)
    study = analysis.Study(model["aircraft"], model["open_loop"], cfg["altitude_ft"], *cfg["speed_scan_fps"])
    try:
        trim = study.trim(alpha0)
    except fdm.TrimFailed as err:  # a statement, not a failed build: the report says why there is no run
        write_table(sm.output.csv, {k: [] for k in ("t", *analysis.record_for(model["open_loop"]))})
        write_json({"alpha0_deg": alpha0, "statement": f"no simulation: {err}", "trimmed": False}, sm.output.json)
        log.info("%.1f deg: no trim: %s", alpha0, err)
        return
    sim = cfg["simulation"]
    study.session.disturb(sim["beta0_deg"])
    h = study.session.run(sim["t_end_s"], analysis.record_for(model["open_loop"]), every=STORE_EVERY)
    write_table(sm.output.csv, h)
    result = analysis.measure_history(h, sim["window_s"], trim["theta_rad"])
    result.update(
        alpha0_deg=alpha0,
        trimmed=True,
        V_trim_fps=trim["V_fps"],
        theta_trim_rad=trim["theta_rad"],
        jsbsim_eigenvalues=[[complex(z).real, complex(z).imag] for z in trim["jsbsim_eigenvalues"]],
        jsbsim_modes=trim["jsbsim_modes"],
    )
    result["outcome"] = analysis.outcome(result)
    result["statement"] = analysis.statement(result, trim)
    write_json(result, sm.output.json)
    log.info("%.1f deg: %s", alpha0, result["statement"])


run_step(main, snakemake)  # noqa: F821 - injected by Snakemake
