# wingrock: Go & Ramnath's three-degree-of-freedom wing-rock theory rebuilt from the appendix data.
# `snakemake -c2` runs the whole chain; config/config.yaml (validated by config/schema.yaml) drives it.
from snakemake.utils import validate

from wingrock import paper
from wingrock.pipeline import angle_key, check_config, source_files

configfile: "config/config.yaml"
CONFIGFILE = workflow.configfiles[-1]
# check_config names the file and line of a rejected key; validate() then applies the same schema.
check_config(config, "config/schema.yaml", CONFIGFILE)
validate(config, "config/schema.yaml")

wildcard_constraints:
    reading="[A-Za-z0-9_]+",
    alpha0="[0-9]+\\.[0-9]",

# `snakemake --lint` asks for a conda environment or container per rule; these machines have no conda, and
# every rule runs in the one pinned environment of environment.txt.
include: "workflow/rules/eom.smk"
include: "workflow/rules/analysis.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/continuation.smk"
include: "workflow/rules/summary.smk"

# One papermill-executed notebook per figure (workflow/rules/notebooks.smk): extra inputs and parameters.
# Figs. 2-7 are drawn at the paper's angles, whatever cases_deg lists.
R = config["reading"]
NEAR = [angle_key(a) for a in (paper.STABLE_DEG, paper.WING_ROCK_DEG)]
LCO = angle_key(paper.LIMIT_CYCLE_DEG)
ANALYSIS = {"parameters_csv": f"results/analysis/{R}/parameters.csv"}
FIGURE_NOTEBOOKS = {
    "fig2": {"data": list(ANALYSIS.values()), "params": {"reading": R, "alpha0_deg": paper.LIMIT_CYCLE_DEG, **ANALYSIS}},
    "fig3": {"data": list(ANALYSIS.values()), "params": {"reading": R, "alpha0_deg": paper.LIMIT_CYCLE_DEG, **ANALYSIS}},
    "fig4": {"data": [*ANALYSIS.values(), f"results/analysis/{R}/summary.json"],
             "params": {"reading": R, **ANALYSIS, "analysis_json": f"results/analysis/{R}/summary.json"}},
    "fig5": {"data": [f"results/simulations/{R}/{a}.csv" for a in NEAR],
             "params": {"reading": R, "histories": {a: f"results/simulations/{R}/{a}.csv" for a in NEAR}}},
    **{name: {"data": [f"results/simulations/{R}/{LCO}.csv"],
              "params": {"reading": R, "angle": LCO, "history": f"results/simulations/{R}/{LCO}.csv"}}
       for name in ("fig6", "fig7")},
    "fig_bifurcation": {
        "data": [f"results/continuation/{R}/{f}" for f in ("branch.csv", "comparison.csv", "comparison.json")],
        "params": {"reading": R, **{f"{stem}_{ext}": f"results/continuation/{R}/{stem}.{ext}"
                                    for stem, ext in (("branch", "csv"), ("comparison", "csv"), ("comparison", "json"))}}},
}


include: "workflow/rules/notebooks.smk"


rule all:
    input:
        "results/summary.json",
        "results/report/replication.md",
        f"results/benchmarks/simulation/{R}_{LCO}.json",
        expand("results/figures/{name}.{ext}", name=FIGURE_NOTEBOOKS, ext=("png", "pdf", "csv")),
        expand("results/eom/{reading}/coefficients.{ext}", reading=config["readings"], ext=("csv", "md")),
        expand("results/analysis/{reading}/{name}", reading=config["readings"], name=("parameters.csv", "formulas.md")),
