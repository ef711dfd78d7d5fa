# Beyond the paper: AUTO continuation of the wing-rock branch and the analytic amplitude's accuracy.


rule continue_branch:
    input:
        code=source_files("workflow/scripts/continue_branch.py"),
        aircraft=rules.parse_appendix.output.json,
    output:
        csv="results/continuation/{reading}/branch.csv",
        floquet="results/continuation/{reading}/floquet.csv",
        summary="results/continuation/{reading}/summary.json",
    params:
        continuation=config["continuation"],
    log:
        "results/logs/continue_branch/{reading}.log",
    benchmark:
        "results/benchmarks/continue_branch/{reading}.tsv"
    script:
        "../scripts/continue_branch.py"


rule compare_branch:
    input:
        code=source_files("workflow/scripts/compare_branch.py"),
        branch=rules.continue_branch.output.csv,
        aircraft=rules.parse_appendix.output.json,
        coefficients=rules.derive_eom.output.json,
        amplitude_equations=rules.derive_mts.output.json,
        simulations=lambda w: [f"results/simulations/{w.reading}/{angle_key(a)}.json"
                               for a in config["continuation"]["sweep_deg"]],
    output:
        csv="results/continuation/{reading}/comparison.csv",
        summary="results/continuation/{reading}/comparison.json",
    params:
        tolerance=config["continuation"]["tolerance"],
    log:
        "results/logs/compare_branch/{reading}.log",
    script:
        "../scripts/compare_branch.py"
