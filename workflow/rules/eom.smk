# Sec. II: appendix data -> Eq. 8 coefficients -> linear analysis.


rule parse_appendix:
    input:
        code=source_files("workflow/scripts/parse_appendix.py"),
        data=config["aircraft"],
    output:
        json="results/aircraft/{reading}.json",
    log:
        "results/logs/parse_appendix/{reading}.log",
    script:
        "../scripts/parse_appendix.py"


rule derive_eom:
    input:
        code=source_files("workflow/scripts/derive_eom.py"),
        aircraft=rules.parse_appendix.output.json,
    output:
        json="results/eom/{reading}/coefficients.json",
    params:
        kinematics=config["kinematics"],
    log:
        "results/logs/derive_eom/{reading}.log",
    benchmark:
        "results/benchmarks/derive_eom/{reading}.tsv"
    script:
        "../scripts/derive_eom.py"


rule tabulate_coefficients:
    input:
        code=source_files("workflow/scripts/tabulate_coefficients.py"),
        coefficients=rules.derive_eom.output.json,
    output:
        csv="results/eom/{reading}/coefficients.csv",
        md="results/eom/{reading}/coefficients.md",
    params:
        grid=config["alpha0_grid"],
        cases=config["cases_deg"],
    log:
        "results/logs/tabulate_coefficients/{reading}.log",
    script:
        "../scripts/tabulate_coefficients.py"


rule analyse_linear:
    input:
        code=source_files("workflow/scripts/analyse_linear.py"),
        aircraft=rules.parse_appendix.output.json,
        coefficients=rules.derive_eom.output.json,
    output:
        json="results/eom/{reading}/linear.json",
    params:
        cases=config["cases_deg"],
        configfile=CONFIGFILE,
    log:
        "results/logs/analyse_linear/{reading}.log",
    script:
        "../scripts/analyse_linear.py"
