# wingrock: Go & Ramnath's three-degree-of-freedom wing-rock theory rebuilt from the appendix data.
# `snakemake -c2` runs the whole chain; config/config.yaml (validated by config/schema.yaml) drives it.
from snakemake.utils import validate

from wingrock.pipeline import check_config

configfile: "config/config.yaml"
CONFIGFILE = workflow.configfiles[-1]
# check_config names the file and line of a rejected key; validate() then applies the same schema.
check_config(config, "config/schema.yaml", CONFIGFILE)
validate(config, "config/schema.yaml")

wildcard_constraints:
    reading="[A-Za-z0-9_]+",

include: "workflow/rules/eom.smk"
include: "workflow/rules/analysis.smk"
include: "workflow/rules/summary.smk"


rule all:
    input:
        "results/summary.json",
        expand("results/eom/{reading}/coefficients.{ext}", reading=config["readings"], ext=("csv", "md")),
        expand("results/analysis/{reading}/{name}", reading=config["readings"], name=("parameters.csv", "formulas.md")),
