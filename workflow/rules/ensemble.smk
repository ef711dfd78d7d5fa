# The ensemble of readings (target `ensemble`): every combination of the candidates the data file declares for
# its garbled terms ([candidates]), evaluated on one parametric model of the union of their terms. The linear
# classes (distinct choices of the linear terms) are scanned in chunks, one job each; the members that pass the
# linear criteria, the named readings and the one-at-a-time variants of the default reading get the nonlinear
# evaluation, also in chunks. Not in `all`: the default build keeps its time.


rule derive_ensemble_model:
    """The parametric model of the union of every candidate's terms (or a statement: no candidates declared)."""
    input:
        code=source_files("workflow/scripts/derive_ensemble_model.py", "studies.ensemble"),
        data=config["aircraft"],
    output:
        json=f"{ENS}/model.json",
    log:
        f"{RES}/logs/derive_ensemble_model.log",
    benchmark:
        f"{RES}/benchmarks/derive_ensemble_model.tsv"
    script:
        "../scripts/derive_ensemble_model.py"


rule scan_ensemble:
    """One chunk of the linear classes: onset, Re lambda_DR at the stable and wing-rock angles, linear criteria."""
    input:
        code=source_files("workflow/scripts/scan_ensemble.py"),
        data=config["aircraft"],
        model=rules.derive_ensemble_model.output.json,
    output:
        csv=f"{ENS}/scan/chunk_{{chunk}}.csv",
    log:
        f"{RES}/logs/scan_ensemble/{{chunk}}.log",
    benchmark:
        f"{RES}/benchmarks/scan_ensemble/{{chunk}}.tsv"
    params:
        ensemble=config["ensemble"],
    script:
        "../scripts/scan_ensemble.py"


rule evaluate_ensemble:
    """One chunk of the members that need the nonlinear results: exact onset, p1, fifth-order cycles."""
    input:
        code=source_files("workflow/scripts/evaluate_ensemble.py"),
        data=config["aircraft"],
        model=rules.derive_ensemble_model.output.json,
        scans=ensemble_chunks("scan"),
    output:
        json=f"{ENS}/members/chunk_{{chunk}}.json",
    log:
        f"{RES}/logs/evaluate_ensemble/{{chunk}}.log",
    benchmark:
        f"{RES}/benchmarks/evaluate_ensemble/{{chunk}}.tsv"
    params:
        ensemble=config["ensemble"],
        chunks=lambda w: ensemble_counts()[2],
    script:
        "../scripts/evaluate_ensemble.py"


rule analyse_ensemble:
    input:
        code=source_files("workflow/scripts/analyse_ensemble.py"),
        data=config["aircraft"],
        model=rules.derive_ensemble_model.output.json,
        scans=ensemble_chunks("scan"),
        members=ensemble_chunks("members"),
    output:
        json=f"{ENS}/summary.json",
        members=f"{ENS}/members.csv",
        onsets=f"{ENS}/onsets.csv",
    log:
        f"{RES}/logs/analyse_ensemble.log",
    benchmark:
        f"{RES}/benchmarks/analyse_ensemble.tsv"
    params:
        ensemble=config["ensemble"],
    script:
        "../scripts/analyse_ensemble.py"


rule simulate_extremes:
    """The full model's simulation of the consistent members at the extremes of the beta amplitude."""
    input:
        code=source_files("workflow/scripts/simulate_extremes.py"),
        data=config["aircraft"],
        model=rules.derive_ensemble_model.output.json,
        summary=rules.analyse_ensemble.output.json,
    output:
        json=f"{ENS}/extremes.json",
    log:
        f"{RES}/logs/simulate_extremes.log",
    benchmark:
        f"{RES}/benchmarks/simulate_extremes.tsv"
    params:
        simulation=config["simulation"],
    script:
        "../scripts/simulate_extremes.py"


rule write_ensemble_report:
    input:
        code=source_files("workflow/scripts/write_ensemble_report.py"),
        summary=rules.analyse_ensemble.output.json,
        extremes=rules.simulate_extremes.output.json,
    output:
        report(f"{ENS}/report.md", caption="../report/ensemble.rst", category="Ensemble"),
    log:
        f"{RES}/logs/write_ensemble_report.log",
    benchmark:
        f"{RES}/benchmarks/write_ensemble_report.tsv"
    script:
        "../scripts/write_ensemble_report.py"


rule ensemble:
    """Every reading of the garbled appendix: counts, consistency with the paper, spreads, fig_readings."""
    input:
        f"{ENS}/summary.json",
        f"{ENS}/report.md",
        lambda w: expand(
            f"{RES}/figures/{{name}}.{{ext}}",
            name=list(ENSEMBLE_FIGURES) if ensemble_counts()[0] else [],
            ext=("png", "pdf", "csv"),
        ),
