# results/<aircraft>/summary.json: one part file per step, merged per reading, and the replication report that
# sets the readings side by side.


rule merge_summary:
    input:
        parts=lambda w: [
            f"{RES}/eom/{w.reading}/linear.json",
            f"{RES}/analysis/{w.reading}/summary.json",
            *simulations(w.reading, "cases_deg"),
            f"{RES}/continuation/{w.reading}/summary.json",
            f"{RES}/continuation/{w.reading}/cubic_summary.json",
            f"{RES}/continuation/{w.reading}/comparison.json",
            f"{RES}/continuation/{w.reading}/theory.json",
            f"{RES}/continuation/{w.reading}/threshold.json",
        ],
        code=source_files("workflow/scripts/merge_summary.py"),
    output:
        f"{RES}/summaries/{{reading}}.json",
    log:
        f"{RES}/logs/merge_summary/{{reading}}.log",
    benchmark:
        f"{RES}/benchmarks/merge_summary/{{reading}}.tsv"
    script:
        "../scripts/merge_summary.py"


rule write_summary:
    input:
        f"{RES}/summaries/{R}.json",
    output:
        f"{RES}/summary.json",
    log:
        f"{RES}/logs/write_summary.log",
    shell:
        "cp {input} {output} 2> {log}"


rule write_report:
    input:
        summaries=expand(f"{RES}/summaries/{{reading}}.json", reading=config["readings"]),
        aircraft=f"{RES}/aircraft/{R}.json",
        sensitivity=f"{STUDY}/sensitivity.json",
        code=source_files("workflow/scripts/write_report.py"),
    output:
        report(f"{RES}/report/replication.md", caption="../report/replication.rst", category="Report"),
    log:
        f"{RES}/logs/write_report.log",
    benchmark:
        f"{RES}/benchmarks/write_report.tsv"
    params:
        readings=config["readings"],
    script:
        "../scripts/write_report.py"
