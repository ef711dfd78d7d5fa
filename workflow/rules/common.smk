# Configuration checks, result paths, the angles of each reading and the table of figure notebooks.
import functools
from pathlib import Path

from wingrock.inputs.aircraft import parse as parse_aircraft
from wingrock.inputs.checks import check_at_start
from wingrock.files import read_json
from wingrock.outputs.notebooks import figure_parameters
from wingrock.inputs.angles import angle_key
from wingrock.pipeline import chunk_count, source_files

# Before any job: the whole configuration (schema, paths, angles against the validity range), the aircraft file
# for every reading; a bad input stops here with one line naming file and line (or --config) and value, and
# nothing under results/ is touched.
check_at_start(workflow)


wildcard_constraints:
    reading="[A-Za-z0-9_]+",
    alpha0="[0-9]+\\.[0-9]",


#: Everything built for the configured aircraft lives under results/<data file stem>/.
AIRCRAFT = Path(config["aircraft"]).stem
RES = f"results/{AIRCRAFT}"
#: The reading behind summary.json and the figures.
R = config["reading"]
#: The parameter studies of reading R (workflow/rules/study.smk).
STUDY = f"{RES}/study"
#: Where the studies take their limit-cycle angle from: the checkpoint's placed angles (``auto``) or nowhere.
LIMIT_CYCLE_SOURCE = f"{RES}/analysis/{R}/summary.json" if config["study"]["limit_cycle_deg"] == "auto" else []
#: Jobs of the map (values of P per job).
MAP_CHUNKS = chunk_count(config["study"]["map"]["points"], config["study"]["map"]["chunk_points"])


@functools.cache
def sample_chunks():
    """Jobs of the uncertainty study (design rows per job): the rows are samples * (D + 2) for D declared
    uncertainties (data file and configuration, checked at start). Read when a target needs them, so that
    planning another target (``-n``, ``--unlock``) parses no aircraft file for them."""
    uncertain = parse_aircraft(config["aircraft"], R).uncertainties(config["study"]["uncertainty"]["parameters"])
    rows = config["study"]["uncertainty"]["samples"] * (len(uncertain) + 2) if uncertain else 0
    return chunk_count(rows, config["study"]["uncertainty"]["chunk_rows"])


def angles(reading):
    """Figure angles, simulated cases, sweep and orbit range of a reading (wingrock.inputs.angles), placed by the
    checkpoint analyse_mts from the computed onset and the configuration."""
    return read_json(checkpoints.analyse_mts.get(reading=reading).output.summary)["angles"]


def simulations(reading, key, ext="json"):
    """The simulate_case outputs of a reading at the angles under ``key`` (cases_deg or sweep_deg)."""
    return [f"{RES}/simulations/{reading}/{angle_key(a)}.{ext}" for a in angles(reading)[key]]


def history(key):
    """The stored time history of the selected reading at the figure angle ``key``."""
    return lambda w: f"{RES}/simulations/{R}/{angle_key(angles(R)[key])}.csv"


def figures_first(wildcards):
    """Scheduling priority of the per-reading jobs: those of the figures' reading (and the figures, priority 1)
    before the other readings', whose short jobs then fill both cores at the end instead of one last figure
    running alone."""
    return 1 if wildcards.reading == R else 0


def chain_first(wildcards):
    """Scheduling priority of continue_branch and analyse_theory, the longest chain of a reading's jobs (one
    after the other): one above :func:`figures_first`, so that the other reading's chain runs while its
    simulations fill the second core, instead of alone at the end of the build."""
    return figures_first(wildcards) + 1


# One papermill-executed notebook per figure (workflow/rules/notebooks.smk). "inputs" are named inputs of the
# rule, passed to the notebook as parameters of the same name; "params" are further parameters and "caption"
# the figure angles its caption states (functions of the wildcards allowed).
ANALYSIS = f"{RES}/analysis/{R}"
CONTINUATION = f"{RES}/continuation/{R}"
FIGURE_NOTEBOOKS = {
    **{
        name: {
            "inputs": {"parameters_csv": f"{ANALYSIS}/parameters.csv"},
            "params": {"alpha0_deg": lambda w: angles(R)["limit_cycle_deg"]},
        }
        for name in ("fig2", "fig3")
    },
    "fig4": {"inputs": {"parameters_csv": f"{ANALYSIS}/parameters.csv", "analysis_json": f"{ANALYSIS}/summary.json"}},
    "fig5": {
        "inputs": {"histories": lambda w: [history(k)(w) for k in ("stable_deg", "unstable_deg")]},
        "caption": lambda w: [angle_key(angles(R)[k]) for k in ("stable_deg", "unstable_deg")],
    },
    **{
        name: {
            "inputs": {"history": history("limit_cycle_deg"), **extra},
            "caption": lambda w: [angle_key(angles(R)["limit_cycle_deg"])],
        }
        for name, extra in (("fig6", {"fifth_order_csv": f"{CONTINUATION}/history_fifth_order.csv"}), ("fig7", {}))
    },
    "fig_bifurcation": {
        "inputs": {
            "branch_csv": f"{CONTINUATION}/branch.csv",
            "comparison_csv": f"{CONTINUATION}/comparison.csv",
            "comparison_json": f"{CONTINUATION}/comparison.json",
            "orders_csv": f"{CONTINUATION}/orders.csv",
            "parameters_csv": f"{ANALYSIS}/parameters.csv",
            "cubic_branch_csv": f"{CONTINUATION}/cubic_branch.csv",
            "continuation_json": f"{CONTINUATION}/summary.json",
            "cubic_json": f"{CONTINUATION}/cubic_summary.json",
        }
    },
    "fig_threshold": {
        "inputs": {
            "threshold_csv": f"{CONTINUATION}/threshold.csv",
            "threshold_json": f"{CONTINUATION}/threshold.json",
            "branch_csv": f"{CONTINUATION}/branch.csv",
            "parameters_csv": f"{ANALYSIS}/parameters.csv",
        }
    },
}
FIGURE_NOTEBOOKS["fig_sensitivity"] = {
    "inputs": {"sensitivity_csv": f"{STUDY}/sensitivity.csv", "sensitivity_json": f"{STUDY}/sensitivity.json"}
}
# The figures of the parameter studies that only the target `study` draws, by the same rules.
STUDY_FIGURES = {
    "fig_map": {
        "inputs": {
            "map_csv": f"{STUDY}/map.csv",
            "map_grid_csv": f"{STUDY}/map_grid.csv",
            "hopf_curve_csv": f"{STUDY}/hopf_curve.csv",
            "fold_curve_csv": f"{STUDY}/fold_curve.csv",
            "map_json": f"{STUDY}/map.json",
        }
    },
    "fig_uncertainty": {
        "inputs": {"samples_csv": f"{STUDY}/samples.csv", "uncertainty_json": f"{STUDY}/uncertainty.json"}
    },
}
# The figure of the ensemble of readings that only the target `ensemble` draws (workflow/rules/ensemble.smk).
ENS = f"{RES}/ensemble"
ENSEMBLE_FIGURES = {
    "fig_readings": {
        "inputs": {
            "onsets_csv": f"{ENS}/onsets.csv",
            "members_csv": f"{ENS}/members.csv",
            "summary_json": f"{ENS}/summary.json",
        }
    },
}


@functools.cache
def ensemble_counts():
    """(linear classes of the declared ensemble, jobs that scan them, jobs that evaluate its members), all 0
    without candidates. Counted when a target needs them, so that planning another target (``-n``,
    ``--unlock``) neither imports the ensemble's numerics nor reads the candidates."""
    from wingrock.inputs.aircraft import candidates
    from wingrock.studies.ensemble import Ensemble

    cands = candidates(config["aircraft"])
    if cands is None:
        return 0, 0, 0
    classes = Ensemble(cands).n_classes
    return classes, chunk_count(classes, config["ensemble"]["chunk_classes"]), config["ensemble"]["member_chunks"]


def ensemble_chunks(kind):
    """The chunk files of the scan (``kind`` "scan", .csv) or of the members' evaluation ("members", .json)."""
    count, ext = {"scan": (1, "csv"), "members": (2, "json")}[kind]
    return lambda w: expand(f"{ENS}/{kind}/chunk_{{chunk}}.{ext}", chunk=range(ensemble_counts()[count]))


def notebook_parameters(name, extra):
    """The papermill parameters of figure notebook ``name`` (workflow/rules/notebooks.smk): its output paths,
    the reading and each extra parameter of FIGURE_NOTEBOOKS, functions of the wildcards evaluated."""

    def parameters(wildcards):
        values = {k: v(wildcards) if callable(v) else v for k, v in extra.items()}
        return figure_parameters(name, RES, reading=R, **values)

    return parameters
