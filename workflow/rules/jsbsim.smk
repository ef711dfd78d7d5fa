# A JSBSim aircraft (target `jsbsim`): the import of its XML and the open-loop variant, JSBSim's trims and
# linearisation over alpha0 with the project's two frames and the onset budget beside them, JSBSim's open-loop
# simulations (one job per angle), the figures and the report. Nothing here runs for the default target, and the
# rules' library sources are input functions, read only when a JSBSim job is planned (a call for the default
# target pays only for the check of the aircraft file).
from wingrock.jsbsim.check import check_jsbsim_at_start, sweep_angles

#: results/<aircraft file stem>/ of the JSBSim aircraft.
JSB_RES = f"results/{check_jsbsim_at_start(config['jsbsim'])}"
JSB = f"{JSB_RES}/jsbsim"
JSB_ANGLES = [angle_key(a) for a in config["jsbsim"]["simulate_deg"]]
JSB_SWEEP = sorted({angle_key(a) for a in sweep_angles(config["jsbsim"])} | set(JSB_ANGLES), key=float)


rule import_jsbsim:
    """The aircraft's aerodynamics from its XML (checked, with what the frames hold) and its open-loop variant."""
    input:
        code=lambda w: source_files("workflow/scripts/import_jsbsim.py"),
    output:
        model=f"{JSB}/model.json",
    log:
        f"{JSB_RES}/logs/import_jsbsim.log",
    benchmark:
        f"{JSB_RES}/benchmarks/import_jsbsim.tsv"
    params:
        aircraft=config["jsbsim"]["aircraft"],
        out_dir=f"{JSB}/aircraft",
    script:
        "../scripts/import_jsbsim.py"


rule trim_jsbsim:
    """JSBSim's trims and linearisation over alpha0, the Dutch roll in both frames, the Hopf points, the budget."""
    input:
        code=lambda w: source_files("workflow/scripts/trim_jsbsim.py"),
        model=rules.import_jsbsim.output.model,
    output:
        trims=f"{JSB}/trims.json",
        linear=f"{JSB}/linear.csv",
        onsets=f"{JSB}/onsets.json",
    log:
        f"{JSB_RES}/logs/trim_jsbsim.log",
    benchmark:
        f"{JSB_RES}/benchmarks/trim_jsbsim.tsv"
    params:
        cfg=config["jsbsim"],
    script:
        "../scripts/trim_jsbsim.py"


rule simulate_jsbsim:
    """JSBSim's open-loop simulation from the trim at one angle with a small sideslip, controls fixed."""
    input:
        code=lambda w: source_files("workflow/scripts/simulate_jsbsim.py"),
        model=rules.import_jsbsim.output.model,
    output:
        csv=f"{JSB}/simulations/{{alpha0}}.csv",
        json=f"{JSB}/simulations/{{alpha0}}.json",
    log:
        f"{JSB_RES}/logs/simulate_jsbsim/{{alpha0}}.log",
    benchmark:
        f"{JSB_RES}/benchmarks/simulate_jsbsim/{{alpha0}}.tsv"
    params:
        cfg=config["jsbsim"],
    script:
        "../scripts/simulate_jsbsim.py"


rule model_jsbsim:
    """The paper's frame at one angle: the local fit of the tables, the theory, the project's simulations."""
    input:
        code=lambda w: source_files("workflow/scripts/model_jsbsim.py"),
        model=rules.import_jsbsim.output.model,
        onsets=rules.trim_jsbsim.output.onsets,
    output:
        data=f"{JSB}/fit/{{alpha0}}.txt",
        csv=f"{JSB}/models/{{alpha0}}.csv",
        json=f"{JSB}/models/{{alpha0}}.json",
    log:
        f"{JSB_RES}/logs/model_jsbsim/{{alpha0}}.log",
    benchmark:
        f"{JSB_RES}/benchmarks/model_jsbsim/{{alpha0}}.tsv"
    params:
        cfg=config["jsbsim"],
    script:
        "../scripts/model_jsbsim.py"


rule plot_jsbsim:
    """The Dutch roll along alpha0, the time histories, JSBSim's sweep and the onset's sensitivities."""
    input:
        code=lambda w: source_files("workflow/scripts/plot_jsbsim.py"),
        linear=rules.trim_jsbsim.output.linear,
        onsets=rules.trim_jsbsim.output.onsets,
        sims=expand(f"{JSB}/simulations/{{alpha0}}.csv", alpha0=JSB_ANGLES),
        models=expand(f"{JSB}/models/{{alpha0}}.csv", alpha0=JSB_ANGLES),
        sweep=expand(f"{JSB}/simulations/{{alpha0}}.json", alpha0=JSB_SWEEP),
    output:
        linear=multiext(f"{JSB_RES}/figures/fig_jsbsim_linear", ".png", ".pdf", ".csv"),
        bifurcation=multiext(f"{JSB_RES}/figures/fig_jsbsim_bifurcation", ".png", ".pdf", ".csv"),
        sensitivity=multiext(f"{JSB_RES}/figures/fig_jsbsim_sensitivity", ".png", ".pdf", ".csv"),
        histories=multiext(f"{JSB_RES}/figures/fig_jsbsim_histories", ".png", ".pdf", ".csv"),
    log:
        f"{JSB_RES}/logs/plot_jsbsim.log",
    benchmark:
        f"{JSB_RES}/benchmarks/plot_jsbsim.tsv"
    script:
        "../scripts/plot_jsbsim.py"


rule write_jsbsim_report:
    """The aircraft's summary and report: onsets in both frames, the budget, JSBSim's simulations."""
    input:
        code=lambda w: source_files("workflow/scripts/write_jsbsim_report.py"),
        model=rules.import_jsbsim.output.model,
        trims=rules.trim_jsbsim.output.trims,
        onsets=rules.trim_jsbsim.output.onsets,
        sims=expand(f"{JSB}/simulations/{{alpha0}}.json", alpha0=JSB_ANGLES),
        models=expand(f"{JSB}/models/{{alpha0}}.json", alpha0=JSB_ANGLES),
        sweep=expand(f"{JSB}/simulations/{{alpha0}}.json", alpha0=JSB_SWEEP),
    output:
        summary=f"{JSB}/summary.json",
        report=f"{JSB_RES}/report/jsbsim.md",
    log:
        f"{JSB_RES}/logs/write_jsbsim_report.log",
    benchmark:
        f"{JSB_RES}/benchmarks/write_jsbsim_report.tsv"
    script:
        "../scripts/write_jsbsim_report.py"
