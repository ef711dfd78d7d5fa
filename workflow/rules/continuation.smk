# Beyond the paper: AUTO continuation of the wing-rock branch and the analytic amplitude's accuracy.


rule continue_branch:
    input:
        code=source_files("workflow/scripts/continue_branch.py"),
        aircraft=rules.parse_appendix.output.json,
        analysis=f"{RES}/analysis/{{reading}}/summary.json",
    output:
        csv=f"{RES}/continuation/{{reading}}/branch.csv",
        floquet=f"{RES}/continuation/{{reading}}/floquet.csv",
        summary=f"{RES}/continuation/{{reading}}/summary.json",
    log:
        f"{RES}/logs/continue_branch/{{reading}}.log",
    benchmark:
        f"{RES}/benchmarks/continue_branch/{{reading}}.tsv"
    priority: chain_first
    params:
        continuation=config["continuation"],
    script:
        "../scripts/continue_branch.py"


rule continue_cubic:
    """Beyond the paper: the cubic model's symmetric cycle (AUTO), its bifurcations, the asymmetric cycles of a
    pitchfork (shooting) and the drift of its simulation at the limit-cycle angle against the critical multiplier."""
    input:
        code=source_files("workflow/scripts/continue_cubic.py"),
        aircraft=rules.parse_appendix.output.json,
        coefficients=rules.derive_eom.output.json,
        generated=rules.generate_code.output.json,
        analysis=f"{RES}/analysis/{{reading}}/summary.json",
        simulation=lambda w: f"{RES}/simulations/{w.reading}/{angle_key(angles(w.reading)['limit_cycle_deg'])}.json",
        history=lambda w: f"{RES}/simulations/{w.reading}/{angle_key(angles(w.reading)['limit_cycle_deg'])}.csv",
    output:
        csv=f"{RES}/continuation/{{reading}}/cubic_branch.csv",
        floquet=f"{RES}/continuation/{{reading}}/cubic_floquet.csv",
        asymmetric=f"{RES}/continuation/{{reading}}/cubic_asymmetric.csv",
        summary=f"{RES}/continuation/{{reading}}/cubic_summary.json",
    log:
        f"{RES}/logs/continue_cubic/{{reading}}.log",
    benchmark:
        f"{RES}/benchmarks/continue_cubic/{{reading}}.tsv"
    priority: figures_first
    params:
        continuation=config["continuation"],
        simulation=config["simulation"],
    script:
        "../scripts/continue_cubic.py"


rule compare_branch:
    input:
        code=source_files("workflow/scripts/compare_branch.py"),
        branch=rules.continue_branch.output.csv,
        continuation=rules.continue_branch.output.summary,
        generated=rules.generate_code.output.json,
        simulations=lambda w: simulations(w.reading, "sweep_deg"),
    output:
        csv=f"{RES}/continuation/{{reading}}/comparison.csv",
        summary=f"{RES}/continuation/{{reading}}/comparison.json",
    log:
        f"{RES}/logs/compare_branch/{{reading}}.log",
    benchmark:
        f"{RES}/benchmarks/compare_branch/{{reading}}.tsv"
    priority: figures_first
    params:
        tolerance=config["continuation"]["tolerance"],
    script:
        "../scripts/compare_branch.py"


rule analyse_theory:
    """Beyond the paper: exact third and fifth order against the branch, the paper's error budget."""
    input:
        code=source_files("workflow/scripts/analyse_theory.py"),
        branch=rules.continue_branch.output.csv,
        continuation=rules.continue_branch.output.summary,
        aircraft=rules.parse_appendix.output.json,
        coefficients=rules.derive_eom.output.json,
        generated=rules.generate_code.output.json,
        analysis=f"{RES}/analysis/{{reading}}/summary.json",
    output:
        csv=f"{RES}/continuation/{{reading}}/orders.csv",
        summary=f"{RES}/continuation/{{reading}}/theory.json",
        history=f"{RES}/continuation/{{reading}}/history_fifth_order.csv",
    log:
        f"{RES}/logs/analyse_theory/{{reading}}.log",
    benchmark:
        f"{RES}/benchmarks/analyse_theory/{{reading}}.tsv"
    priority: chain_first
    params:
        points=config["theory"]["branch_points"],
        simulation=config["simulation"],
    script:
        "../scripts/analyse_theory.py"


rule analyse_threshold:
    """Beyond the paper: below a subcritical onset, the disturbance that starts wing rock (the unstable cycle)."""
    input:
        code=source_files("workflow/scripts/analyse_threshold.py"),
        branch=rules.continue_branch.output.csv,
        continuation=rules.continue_branch.output.summary,
        aircraft=rules.parse_appendix.output.json,
        generated=rules.generate_code.output.json,
        analysis=f"{RES}/analysis/{{reading}}/summary.json",
    output:
        csv=f"{RES}/continuation/{{reading}}/threshold.csv",
        json=f"{RES}/continuation/{{reading}}/threshold.json",
    log:
        f"{RES}/logs/analyse_threshold/{{reading}}.log",
    benchmark:
        f"{RES}/benchmarks/analyse_threshold/{{reading}}.tsv"
    params:
        simulation=config["simulation"],
    script:
        "../scripts/analyse_threshold.py"
