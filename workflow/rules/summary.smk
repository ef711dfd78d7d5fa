# results/summary.json: the contract later steps extend; one part file per step, merged per reading,
# and the replication report that sets the readings side by side.

SUMMARY_PARTS = [
    "results/eom/{reading}/linear.json",
    "results/analysis/{reading}/summary.json",
    *[f"results/simulations/{{reading}}/{angle_key(a)}.json" for a in config["cases_deg"]],
    "results/continuation/{reading}/summary.json",
    "results/continuation/{reading}/comparison.json",
]


rule merge_summary:
    input:
        parts=SUMMARY_PARTS,
        code=source_files("workflow/scripts/merge_summary.py"),
    output:
        "results/summaries/{reading}.json",
    log:
        "results/logs/merge_summary/{reading}.log",
    script:
        "../scripts/merge_summary.py"


rule write_summary:
    input:
        f"results/summaries/{config['reading']}.json",
    output:
        "results/summary.json",
    log:
        "results/logs/write_summary.log",
    shell:
        "cp {input} {output} 2> {log}"


rule write_report:
    input:
        summaries=expand("results/summaries/{reading}.json", reading=config["readings"]),
        code=source_files("workflow/scripts/write_report.py"),
    output:
        report("results/report/replication.md", caption="../report/replication.rst", category="Report"),
    params:
        readings=config["readings"],
        cases=config["cases_deg"],
    log:
        "results/logs/write_report.log",
    script:
        "../scripts/write_report.py"
