# Sec. III.C and IV: simulations of the full and the cubic model, and the analytic solution, one job per angle.


rule simulate_case:
    input:
        code=source_files("workflow/scripts/simulate_case.py"),
        aircraft=rules.parse_appendix.output.json,
        coefficients=rules.derive_eom.output.json,
        amplitude_equations=rules.derive_mts.output.json,
    output:
        json=f"{RES}/simulations/{{reading}}/{{alpha0}}.json",
        csv=f"{RES}/simulations/{{reading}}/{{alpha0}}.csv",
    params:
        simulation=config["simulation"],
    log:
        f"{RES}/logs/simulate_case/{{reading}}_{{alpha0}}.log",
    benchmark:
        f"{RES}/benchmarks/simulate_case/{{reading}}_{{alpha0}}.tsv"
    script:
        "../scripts/simulate_case.py"


rule benchmark_simulation:
    input:
        code=source_files("workflow/scripts/benchmark_simulation.py"),
        aircraft=rules.parse_appendix.output.json,
    output:
        json=f"{RES}/benchmarks/simulation/{{reading}}_{{alpha0}}.json",
    params:
        simulation=config["simulation"],
    log:
        f"{RES}/logs/benchmark_simulation/{{reading}}_{{alpha0}}.log",
    benchmark:
        f"{RES}/benchmarks/benchmark_simulation/{{reading}}_{{alpha0}}.tsv"
    script:
        "../scripts/benchmark_simulation.py"
