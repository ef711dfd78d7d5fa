# results/summary.json: the contract later steps extend; one part file per step, merged here.

SUMMARY_PARTS = [
    "results/eom/{reading}/linear.json",
    "results/analysis/{reading}/summary.json",
    *[f"results/simulations/{{reading}}/{angle_key(a)}.json" for a in config["cases_deg"]],
    "results/continuation/{reading}/summary.json",
    "results/continuation/{reading}/comparison.json",
]


rule write_summary:
    input:
        expand(SUMMARY_PARTS, reading=config["reading"]),
    output:
        "results/summary.json",
    params:
        reading=config["reading"],
    log:
        "results/logs/write_summary.log",
    script:
        "../scripts/write_summary.py"
