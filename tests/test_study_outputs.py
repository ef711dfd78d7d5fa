"""The files of the parameter studies: the keys and columns of each, and the claims the reports make from them.

The study files come from the session's small study build (fixture ``study_builds``, builds.STUDY_SMALL: the paper's aircraft,
reading R1, a 5 x 4 map, 16 samples of the data file's five uncertain numbers); the sensitivity section of the
replication report from the default build (``pipeline``)."""

import json
import re

import numpy as np
import pytest
from builds import DEFAULT

from wingrock.files import read_table
from wingrock.inputs import aircraft
from wingrock.model import parametric
from wingrock.studies import parameter_studies

STUDY = f"{DEFAULT}/study"
UNCERTAIN = ["C_l:p[L3]", "C_l:p[L4]", "C_l:a0*p[L5]", "C_l:a0^2*p[L5]", "C_l:a0^3*p[L5]"]


@pytest.fixture(scope="module")
def files(study_builds):
    root = study_builds["local"] / STUDY
    return {
        "root": root,
        **{
            name: json.loads((root / f"{name}.json").read_text())
            for name in ("sensitivity", "map", "uncertainty", "model")
        },
        **{
            f"{name}_csv": read_table(root / f"{name}.csv")
            for name in ("sensitivity", "map", "map_grid", "hopf_curve", "samples")
        },
        "report": (root / "report.md").read_text(),
    }


def _header(path):
    return path.read_text().splitlines()[0].split(",")


def test_sensitivity_files_have_their_columns_and_one_row_per_number(files, repo_root):
    numbers = aircraft.parse(repo_root / "data" / "generic_fighter.txt").numbers()
    assert _header(files["root"] / "sensitivity.csv") == list(parameter_studies.SENSITIVITY_COLUMNS)
    table = files["sensitivity_csv"]
    assert sorted(table["name"]) == sorted(numbers)
    js = json.loads((files["root"] / "sensitivity.json").read_text())
    assert set(js) == {"reading", "limit_cycle_deg", "values", "relative_change", "ranked"}
    assert set(js["values"]) == {"onset_deg", "p1", "beta_amp"} and js["limit_cycle_deg"] == 31.0
    assert [r["name"] for r in js["ranked"]] == list(table["name"])
    assert np.allclose([r["onset_deg_per_10pct"] for r in js["ranked"]], table["onset_deg_per_10pct"], rtol=1e-11)


def test_map_files_have_their_columns_and_the_configured_points(files):
    assert _header(files["root"] / "map.csv") == ["value", "onset_deg", "p1", "p5", "l2", "fold_deg", "kind"]
    assert _header(files["root"] / "map_grid.csv") == ["value", "alpha0_deg", "beta_amp"]
    assert _header(files["root"] / "hopf_curve.csv") == ["value", "alpha0_deg", "frequency"]
    # the paper's aircraft has no Bautin point on its map: no fold of cycles to continue, no bistable band
    assert (files["root"] / "fold_curve.csv").read_text() == "value,alpha0_deg,period\n"
    assert len(files["map_csv"]["value"]) == 5 and len(files["map_grid_csv"]["value"]) == 5 * 4
    m = json.loads((files["root"] / "map.json").read_text())
    assert set(m) == {
        "parameter", "nominal", "range", "stretches", "bautin", "auto_check", "alpha0_deg", "fold_check", "bistable"
    }  # fmt: skip
    assert m["bautin"] == [] and m["bistable"] is None
    assert m["fold_check"] == {
        "points": 0,
        "order": parameter_studies.FOLD_ORDER,
        "rows": [],
        "max_abs_difference_deg": None,
    }
    assert np.isnan(files["map_csv"]["fold_deg"]).all()
    assert set(m["auto_check"]) == {
        "points",
        "outside_validity",
        "max_abs_difference_deg",
        "tolerance_deg",
        "within",
        "range",
    }
    assert m["parameter"] == "C_l:a0*p[L5]" == files["sensitivity_csv"]["name"][0]  # auto: the largest onset change
    assert (
        m["auto_check"]["within"]
        and m["auto_check"]["points"] == len(files["hopf_curve_csv"]["value"]) - m["auto_check"]["outside_validity"]
    )
    assert set(files["map_csv"]["kind"]) <= {"supercritical", "subcritical", "none"}


def test_sample_files_have_their_columns_and_the_whole_design(files):
    declared = [e["name"] for e in files["uncertainty"]["uncertain"]]
    assert _header(files["root"] / "samples.csv") == [
        "row",
        "block",
        "matrix",
        *declared,
        *parameter_studies.RESULT_COLUMNS,
    ]
    s = files["samples_csv"]
    assert len(s["row"]) == 16 * (len(UNCERTAIN) + 2) and list(s["row"]) == list(range(len(s["row"])))
    u = files["uncertainty"]
    assert set(u) == {
        "samples",
        "evaluations",
        "seed",
        "method",
        "uncertain",
        "limit_cycle_deg",
        "quantiles",
        "regime_probability",
        "causes",
        "censored_onset",
        "sobol",
    }
    assert sorted(e["name"] for e in u["uncertain"]) == sorted(UNCERTAIN)
    for key in ("onset_deg", "beta_amp"):
        assert set(u["quantiles"][key]) == {"q05", "q50", "q95", "q05_se", "q50_se", "q95_se", "mean", "count"}
    for key in parameter_studies.SOBOL_OUTPUTS:
        assert set(u["sobol"][key]) == {"S1", "ST", "S1_se", "ST_se", "S1_sum", "S1_sum_se", "blocks", "missing"}
        assert u["sobol"][key]["blocks"] == 16  # every block, none selected away
    assert sum(p["p"] for p in u["regime_probability"].values()) == pytest.approx(1)
    # the censored onset: the onset where there is one, an end of the validity range where not, counted
    has = np.isfinite(s["onset_deg"])
    np.testing.assert_array_equal(s["onset_censored_deg"][has], s["onset_deg"][has])
    c = u["censored_onset"]
    assert set(s["onset_censored_deg"][~has]) <= set(c["validity_deg"]) and np.isfinite(s["onset_censored_deg"]).all()
    assert c["at_alpha0_min"] + c["at_alpha0_max"] == (~has).sum()
    onset = s["onset_deg"][s["matrix"] == "A"]
    assert u["quantiles"]["onset_deg"]["q50"] == pytest.approx(np.quantile(onset[np.isfinite(onset)], 0.5), rel=1e-11)


def test_the_stored_model_is_the_derived_one(files, repo_root):
    stored = parametric.ParametricModel(files["model"])
    # to the order of the map's fold of cycles (the other studies truncate it to the fifth)
    order = max(parametric.ORDER, parameter_studies.FOLD_ORDER)
    fresh = parametric.ParametricModel.derive(aircraft.parse(repo_root / "data" / "generic_fighter.txt"), order)
    assert stored.order == order
    assert stored.names == fresh.names
    np.testing.assert_array_equal(stored.coefficients(0.5), fresh.coefficients(0.5))


def _rows(report, heading):
    """The table rows (lists of cells) under the first heading that starts with ``heading``."""
    part = report.split(heading, 1)[1].split("\n## ", 1)[0]
    return [
        [c.strip() for c in line.strip("|").split("|")]
        for line in part.splitlines()
        if line.startswith("| ")
        and not line.startswith("| rank")
        and not line.startswith("| quantity")
        and not line.startswith("| regime")
        and not line.startswith("| number")
        and not line.startswith("| stretch")
    ]


def test_the_study_report_states_what_the_files_hold(files):
    report, ranked = files["report"], json.loads((files["root"] / "sensitivity.json").read_text())["ranked"]
    rows = _rows(report, "## Which numbers")
    assert len(rows) == 10
    for row, r in zip(rows, ranked):
        assert row[1] == f"`{r['name']}`" and float(row[3]) == pytest.approx(r["onset_deg_per_10pct"], abs=5e-5)
    u = files["uncertainty"]
    onset_row = next(line for line in report.splitlines() if line.startswith("| onset (deg)"))
    q = u["quantiles"]["onset_deg"]
    assert [float(x) for x in re.findall(r"(\d+\.\d{4}) \+-", onset_row)] == pytest.approx(
        [q["q05"], q["q50"], q["q95"]], abs=5e-5
    )
    for key in parameter_studies.SOBOL_OUTPUTS:  # the sum of the first-order indices, over every block
        s = u["sobol"][key]
        assert f"over all 16 blocks; the first-order indices add up to {s['S1_sum']:.3f} +- " in report
    c = u["censored_onset"]
    assert f"no onset below it: {c['at_alpha0_max']} of {u['evaluations']} evaluations" in report
    check = json.loads((files["root"] / "map.json").read_text())["auto_check"]
    assert f"{check['points']} points" in report and "within 0.01 deg" in report


def test_the_replication_report_ranks_the_numbers_by_onset_sensitivity(pipeline):
    report = (pipeline / DEFAULT / "report" / "replication.md").read_text()
    ranked = read_table(pipeline / STUDY / "sensitivity.csv")
    rows = _rows(report, "## Which numbers of the data file drive the onset")
    assert [r[1] for r in rows] == [f"`{n}`" for n in ranked["name"][:10]]
    # the paper's aircraft: its roll damping drives the onset, the a0 p term of C_l most
    assert rows[0][1] == "`C_l:a0*p[L5]`" and all("C_l:" in r[1] for r in rows[:5])
