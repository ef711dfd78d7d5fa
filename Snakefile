# wingrock: Go & Ramnath's three-degree-of-freedom wing-rock theory rebuilt from an aircraft data file.
# `snakemake -c2` runs the whole chain for the configured aircraft (default: the paper's, data/generic_fighter.txt);
# config/config.yaml (validated by config/schema.yaml) drives it, and everything is written to results/<aircraft>/.

from snakemake.utils import min_version

min_version("9.27")


configfile: "config/config.yaml"


# `snakemake --lint` asks for a conda environment or container per rule; these machines have no conda, and
# every rule runs in the one pinned environment of environment.txt.
include: "workflow/rules/common.smk"
include: "workflow/rules/eom.smk"
include: "workflow/rules/analysis.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/continuation.smk"
include: "workflow/rules/summary.smk"
include: "workflow/rules/study.smk"
include: "workflow/rules/ensemble.smk"
include: "workflow/rules/notebooks.smk"
include: "workflow/rules/jsbsim.smk"


rule all:
    input:
        f"{RES}/summary.json",
        f"{RES}/report/replication.md",
        expand(f"{RES}/figures/{{name}}.{{ext}}", name=FIGURE_NOTEBOOKS, ext=("png", "pdf", "csv")),
        expand(f"{RES}/eom/{{reading}}/coefficients.{{ext}}", reading=config["readings"], ext=("csv", "md")),
        expand(
            f"{RES}/analysis/{{reading}}/{{name}}", reading=config["readings"], name=("parameters.csv", "formulas.md")
        ),
        f"{STUDY}/sensitivity.csv",


rule study:
    """The parameter studies of the selected reading: sensitivities, stability map, uncertainty; not in `all`."""
    input:
        f"{STUDY}/report.md",
        f"{STUDY}/sensitivity.csv",
        f"{STUDY}/map.csv",
        f"{STUDY}/map_grid.csv",
        f"{STUDY}/samples.csv",
        expand(f"{RES}/figures/{{name}}.{{ext}}", name=["fig_sensitivity", *STUDY_FIGURES], ext=("png", "pdf", "csv")),


rule jsbsim:
    """A JSBSim aircraft (config key jsbsim): onsets in both frames against JSBSim's own; not in `all`."""
    input:
        f"{JSB}/summary.json",
        f"{JSB_RES}/report/jsbsim.md",
        rules.plot_jsbsim.output,


rule benchmarks:
    """The simulation benchmark (compiled against plain lambdify) at the limit-cycle angle; not in `all`."""
    input:
        lambda w: f"{RES}/benchmarks/simulation/{R}_{angle_key(angles(R)['limit_cycle_deg'])}.json",
