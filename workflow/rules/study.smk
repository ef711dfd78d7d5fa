# Parameter studies on the parametric model of the selected reading (target `study`): the sensitivities of the
# onset, of p1 and of the fifth-order amplitude to every number of the data file; the stability map over alpha0
# and one number P, checked against AUTO's two-parameter continuation of the Hopf point and of the fold of cycles
# born at a Bautin point; the uncertainty study.
# The map and the samples run in chunks, one job each, so that an executor plugin spreads them over a cluster.


rule derive_model:
    """The parametric model: every aerodynamic monomial expanded once (sympy), the numbers left as parameters."""
    input:
        code=source_files("workflow/scripts/derive_model.py"),
        aircraft=f"{RES}/aircraft/{R}.json",
    output:
        json=f"{STUDY}/model.json",
    log:
        f"{RES}/logs/derive_model.log",
    benchmark:
        f"{RES}/benchmarks/derive_model.tsv"
    script:
        "../scripts/derive_model.py"


rule analyse_sensitivity:
    input:
        code=source_files("workflow/scripts/analyse_sensitivity.py"),
        model=rules.derive_model.output.json,
        analysis=LIMIT_CYCLE_SOURCE,
    output:
        csv=f"{STUDY}/sensitivity.csv",
        json=f"{STUDY}/sensitivity.json",
    log:
        f"{RES}/logs/analyse_sensitivity.log",
    benchmark:
        f"{RES}/benchmarks/analyse_sensitivity.tsv"
    params:
        limit_cycle_deg=config["study"]["limit_cycle_deg"],
    script:
        "../scripts/analyse_sensitivity.py"


rule evaluate_map:
    """One chunk of the map: the onset, p1, p5 and the fifth-order amplitude over alpha0 at its values of P."""
    input:
        code=source_files("workflow/scripts/evaluate_map.py"),
        model=rules.derive_model.output.json,
        sensitivity=rules.analyse_sensitivity.output.json,
    output:
        json=f"{STUDY}/map/chunk_{{chunk}}.json",
    log:
        f"{RES}/logs/evaluate_map/{{chunk}}.log",
    benchmark:
        f"{RES}/benchmarks/evaluate_map/{{chunk}}.tsv"
    params:
        map=config["study"]["map"],
        chunks=MAP_CHUNKS,
    script:
        "../scripts/evaluate_map.py"


rule continue_hopf_curve:
    """AUTO's two-parameter continuation of the Hopf point in (alpha0, P), the check of the onset curve."""
    input:
        code=source_files("workflow/scripts/continue_hopf_curve.py"),
        aircraft=f"{RES}/aircraft/{R}.json",
        model=rules.derive_model.output.json,
        sensitivity=rules.analyse_sensitivity.output.json,
    output:
        csv=f"{STUDY}/hopf_curve.csv",
    log:
        f"{RES}/logs/continue_hopf_curve.log",
    benchmark:
        f"{RES}/benchmarks/continue_hopf_curve.tsv"
    params:
        map=config["study"]["map"],
        timeout=config["continuation"]["timeout_s"],
    script:
        "../scripts/continue_hopf_curve.py"


rule continue_fold_curve:
    """AUTO's two-parameter continuation of the fold of cycles born at a Bautin point, in (alpha0, P)."""
    input:
        code=source_files("workflow/scripts/continue_fold_curve.py"),
        aircraft=f"{RES}/aircraft/{R}.json",
        model=rules.derive_model.output.json,
        sensitivity=rules.analyse_sensitivity.output.json,
    output:
        csv=f"{STUDY}/fold_curve.csv",
    log:
        f"{RES}/logs/continue_fold_curve.log",
    benchmark:
        f"{RES}/benchmarks/continue_fold_curve.tsv"
    params:
        map=config["study"]["map"],
        timeout=config["continuation"]["timeout_s"],
    script:
        "../scripts/continue_fold_curve.py"


rule merge_map:
    input:
        code=source_files("workflow/scripts/merge_map.py"),
        model=rules.derive_model.output.json,
        chunks=expand(f"{STUDY}/map/chunk_{{chunk}}.json", chunk=range(MAP_CHUNKS)),
        hopf_curve=rules.continue_hopf_curve.output.csv,
        fold_curve=rules.continue_fold_curve.output.csv,
        sensitivity=rules.analyse_sensitivity.output.json,
    output:
        csv=f"{STUDY}/map.csv",
        grid=f"{STUDY}/map_grid.csv",
        json=f"{STUDY}/map.json",
    log:
        f"{RES}/logs/merge_map.log",
    benchmark:
        f"{RES}/benchmarks/merge_map.tsv"
    params:
        map=config["study"]["map"],
    script:
        "../scripts/merge_map.py"


rule design_samples:
    """Saltelli's design of the declared uncertainties on a scrambled Sobol' sequence."""
    input:
        code=source_files("workflow/scripts/design_samples.py"),
        model=rules.derive_model.output.json,
        aircraft=f"{RES}/aircraft/{R}.json",
    output:
        csv=f"{STUDY}/uncertainty/design.csv",
    log:
        f"{RES}/logs/design_samples.log",
    benchmark:
        f"{RES}/benchmarks/design_samples.tsv"
    params:
        uncertainty=config["study"]["uncertainty"],
    script:
        "../scripts/design_samples.py"


rule evaluate_samples:
    """One chunk of the design's rows: onset, regime, p1 and the fifth-order limit cycle of each variant."""
    input:
        code=source_files("workflow/scripts/evaluate_samples.py"),
        model=rules.derive_model.output.json,
        design=rules.design_samples.output.csv,
        analysis=LIMIT_CYCLE_SOURCE,
    output:
        csv=f"{STUDY}/uncertainty/chunk_{{chunk}}.csv",
    log:
        f"{RES}/logs/evaluate_samples/{{chunk}}.log",
    benchmark:
        f"{RES}/benchmarks/evaluate_samples/{{chunk}}.tsv"
    params:
        rows=config["study"]["uncertainty"]["chunk_rows"],
        limit_cycle_deg=config["study"]["limit_cycle_deg"],
    script:
        "../scripts/evaluate_samples.py"


rule analyse_uncertainty:
    input:
        code=source_files("workflow/scripts/analyse_uncertainty.py"),
        design=rules.design_samples.output.csv,
        chunks=lambda w: expand(f"{STUDY}/uncertainty/chunk_{{chunk}}.csv", chunk=range(sample_chunks())),
        aircraft=f"{RES}/aircraft/{R}.json",
        analysis=LIMIT_CYCLE_SOURCE,
    output:
        samples=f"{STUDY}/samples.csv",
        json=f"{STUDY}/uncertainty.json",
    log:
        f"{RES}/logs/analyse_uncertainty.log",
    benchmark:
        f"{RES}/benchmarks/analyse_uncertainty.tsv"
    params:
        uncertainty=config["study"]["uncertainty"],
        limit_cycle_deg=config["study"]["limit_cycle_deg"],
    script:
        "../scripts/analyse_uncertainty.py"


rule write_study_report:
    input:
        code=source_files("workflow/scripts/write_study_report.py"),
        sensitivity=rules.analyse_sensitivity.output.json,
        map=rules.merge_map.output.json,
        uncertainty=rules.analyse_uncertainty.output.json,
    output:
        report(f"{STUDY}/report.md", caption="../report/study.rst", category="Study"),
    log:
        f"{RES}/logs/write_study_report.log",
    benchmark:
        f"{RES}/benchmarks/write_study_report.tsv"
    script:
        "../scripts/write_study_report.py"
