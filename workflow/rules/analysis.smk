# Sec. III.A-B: multiple time scales, centre manifold and bifurcation analysis.


rule derive_mts:
    input:
        code=source_files("workflow/scripts/derive_mts.py"),
    output:
        json="results/analysis/amplitude_equations.json",
    log:
        "results/logs/derive_mts.log",
    benchmark:
        "results/benchmarks/derive_mts.tsv"
    script:
        "../scripts/derive_mts.py"


rule analyse_mts:
    input:
        code=source_files("workflow/scripts/analyse_mts.py"),
        aircraft=rules.parse_appendix.output.json,
        coefficients=rules.derive_eom.output.json,
        amplitude_equations=rules.derive_mts.output.json,
    output:
        csv="results/analysis/{reading}/parameters.csv",
        md="results/analysis/{reading}/formulas.md",
        summary="results/analysis/{reading}/summary.json",
    params:
        grid=config["alpha0_grid"],
        cases=config["cases_deg"],
    log:
        "results/logs/analyse_mts/{reading}.log",
    benchmark:
        "results/benchmarks/analyse_mts/{reading}.tsv"
    script:
        "../scripts/analyse_mts.py"
