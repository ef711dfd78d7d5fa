"""The parameter studies through a cluster executor: snakemake-executor-plugin-cluster-generic submits every job
with a submit script of the test's own (tests/cluster/submit.sh, a separate local process per job, as the plugin's
own tests do), and the results are byte for byte those of the local run."""

from pathlib import Path

from builds import snapshot

#: What the two builds must share byte for byte: every study output and the study figures (not the logs and
#: benchmark files, which hold times).
COMPARED = ("results/generic_fighter/study", "results/generic_fighter/figures", "results/generic_fighter/notebooks")


def _results(workdir: Path) -> dict:
    out = {}
    for folder in COMPARED:
        out |= {Path(folder) / k: v for k, v in snapshot(workdir / folder).items()}
    return out


def test_a_study_run_through_the_cluster_executor_equals_the_local_run(study_builds):
    local, cluster = _results(study_builds["local"]), _results(study_builds["cluster"])
    assert sorted(local) == sorted(cluster)
    differ = [str(p) for p in local if local[p] != cluster[p]]
    assert not differ, f"files that differ between the local and the cluster run: {differ}"
    names = {p.name for p in local}
    for expected in (
        "report.md",
        "sensitivity.csv",
        "sensitivity.json",
        "map.csv",
        "map_grid.csv",
        "map.json",
        "hopf_curve.csv",
        "fold_curve.csv",
        "samples.csv",
        "uncertainty.json",
        "model.json",
        "chunk_0.json",
        "chunk_2.json",
        "chunk_0.csv",
        "chunk_2.csv",
        "fig_sensitivity.png",
        "fig_map.pdf",
        "fig_uncertainty.csv",
    ):
        assert expected in names, expected
    # the jobs really went through the submit script: one external job id per job
    submitted = study_builds["cluster_output"].count("with external jobid")
    assert submitted >= 15, study_builds["cluster_output"][-2000:]
