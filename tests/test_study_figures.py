"""The figures of the parameter studies (wingrock.outputs.figures.fig_sensitivity, fig_map, fig_uncertainty) and their
notebooks (workflow/notebooks/fig_sensitivity.ipynb, fig_map.ipynb, fig_uncertainty.ipynb).

The study's files (results/<aircraft>/study/) are written here from small studies of the package itself, as the
study rules write them: the sensitivities and a few uncertainty samples of the paper's aircraft, the stability
map of the Bautin test aircraft (a Bautin point on its onset curve) and that of the paper's aircraft (no onset
over part of its range), with an onset curve standing in for AUTO's Hopf curve. Each notebook is executed
twice (papermill, as the figure rules run it); the cases without data (no limit cycle, no uncertain number,
null quantiles and indices, no AUTO curve, no stable cycle) call the figure functions directly.
"""

import json
import math
from pathlib import Path

import matplotlib.pyplot as plt
import nbformat
import numpy as np
import pytest

from wingrock.files import read_table, write_json, write_table
from wingrock.inputs import aircraft
from wingrock.model import parametric
from wingrock.outputs import figures
from wingrock.outputs.notebooks import NOTEBOOK_DIR, execute_notebook
from wingrock.studies import parameter_studies

REPO_ROOT = Path(__file__).resolve().parents[1]
PAPER = REPO_ROOT / "data" / "generic_fighter.txt"
BAUTIN = REPO_ROOT / "tests" / "data" / "bautin_fighter.txt"
LIMIT_CYCLE_DEG = 31.0
MAP_NUMBER = "C_l:a0*p[L5]"
#: Small studies: values of P and alpha0 on the map, samples of the uncertainty study (16 * (D + 2) = 112 rows).
MAP_VALUES, MAP_ALPHAS, SAMPLES, SEED = 11, 6, 16, 1
STUDY_NOTEBOOKS = ("fig_sensitivity", "fig_map", "fig_uncertainty")


# -- the study's files, as the study rules write them -----------------------------------------------------


def write_sensitivity(folder, model, limit_cycle_deg):
    """sensitivity.csv and .json (workflow/scripts/analyse_sensitivity.py)."""
    rows, values = parameter_studies.sensitivity_rows(model, limit_cycle_deg=limit_cycle_deg)
    write_table(folder / "sensitivity.csv", {k: [r[k] for r in rows] for k in parameter_studies.SENSITIVITY_COLUMNS})
    write_json(
        {
            "reading": model.data["reading"],
            "limit_cycle_deg": limit_cycle_deg,
            "values": values,
            "relative_change": parameter_studies.RELATIVE_CHANGE,
            "ranked": rows,
        },
        folder / "sensitivity.json",
    )
    return rows


def write_map(folder, model, name, values, alpha0, auto=True):
    """map.csv, map_grid.csv, map.json (workflow/scripts/merge_map.py), hopf_curve.csv and fold_curve.csv, here
    the onset curve itself with the Dutch-roll frequency and the normal form's fold (``auto``; else header only,
    as without the AUTO check): AUTO's own curves are tested in test_study.py."""
    pts = parameter_studies.map_points(model, name, values, alpha0)
    points = {k: pts[k] for k in ("value", *parameter_studies.MAP_COLUMNS)}
    on = np.flatnonzero(np.isfinite(pts["onset_deg"])) if auto else np.array([], dtype=int)
    hopf = {
        "value": pts["value"][on],
        "alpha0_deg": pts["onset_deg"][on],
        "frequency": np.array(
            [
                model.dutch_roll(
                    math.radians(pts["onset_deg"][i]), parameter_studies._with(model, name, pts["value"][i])
                ).imag
                for i in on
            ]
        ),
    }
    write_table(folder / "hopf_curve.csv", hopf, exact=True)
    folded = np.flatnonzero(np.isfinite(pts["fold_deg"])) if auto else np.array([], dtype=int)
    fold = {"value": pts["value"][folded], "alpha0_deg": pts["fold_deg"][folded], "period": np.ones(len(folded))}
    write_table(folder / "fold_curve.csv", fold, exact=True)
    kind = parameter_studies.criticality(points)
    summary = parameter_studies.merge_map(model, name, pts, kind)
    summary["auto_check"] = parameter_studies.auto_check(read_table(folder / "hopf_curve.csv"), model, name)
    first = next((b["value"] for b in summary["bautin"] if b["fold_of_cycles"]), None)
    summary["fold_check"] = parameter_studies.fold_check(read_table(folder / "fold_curve.csv"), model, name, first)
    summary["bistable"] = parameter_studies.bistable_band({**points, "kind": kind}, fold, name)
    summary["alpha0_deg"] = [float(alpha0[0]), float(alpha0[-1])]
    write_table(folder / "map.csv", {**points, "kind": kind})
    write_table(
        folder / "map_grid.csv",
        {
            "value": np.repeat(points["value"], len(alpha0)),
            "alpha0_deg": np.tile(alpha0, len(points["value"])),
            "beta_amp": pts["beta_amp"].ravel(),
        },
    )
    write_json(summary, folder / "map.json")
    return summary


def write_uncertainty(folder, model, uncertainty, samples, seed, limit_cycle_deg):
    """samples.csv and uncertainty.json (workflow/scripts/design_samples.py, evaluate_samples.py in one chunk,
    analyse_uncertainty.py)."""
    d = parameter_studies.design(model, uncertainty, samples, seed)
    write_table(folder / "design.csv", parameter_studies.design_columns(model, d), exact=True)
    design = read_table(folder / "design.csv")
    rows = parameter_studies.evaluate_rows(
        model, parameter_studies.design_parameters(model, design), limit_cycle_deg=limit_cycle_deg
    )
    write_table(
        folder / "chunk_0.csv", {"row": list(range(len(rows))), **parameter_studies.result_table(rows)}, exact=True
    )
    joined = parameter_studies.join_samples(design, [read_table(folder / "chunk_0.csv")], list(uncertainty))
    summary = parameter_studies.analyse_samples(
        list(uncertainty),
        uncertainty,
        parameter_studies.sample_rows(joined),
        samples,
        seed,
        limit_cycle_deg,
        model.validity,
    )
    write_table(folder / "samples.csv", joined, exact=True)
    write_json(summary, folder / "uncertainty.json")
    return summary


@pytest.fixture(scope="module")
def inputs(tmp_path_factory):
    """The study files of the paper's aircraft (paper/) and the Bautin test aircraft's map (bautin/)."""
    root = tmp_path_factory.mktemp("study")
    paper, bautin = root / "paper", root / "bautin"
    paper.mkdir()
    bautin.mkdir()
    ac = aircraft.parse(PAPER)
    model = parametric.ParametricModel.derive(ac, order=5)
    alphas = np.linspace(*model.validity, MAP_ALPHAS)
    out = {"root": root, "paper": paper, "bautin": bautin, "model": model}
    out["sensitivity"] = write_sensitivity(paper, model, LIMIT_CYCLE_DEG)
    out["paper_map"] = write_map(
        paper, model, MAP_NUMBER, parameter_studies.map_values(model, MAP_NUMBER, 0.5, MAP_VALUES), alphas
    )
    uncertainty = parameter_studies.Uncertainty(ac.uncertainties())
    out["uncertainty"] = write_uncertainty(paper, model, uncertainty, SAMPLES, SEED, LIMIT_CYCLE_DEG)
    bmodel = parametric.ParametricModel.derive(aircraft.parse(BAUTIN), order=5)
    out["bautin_map"] = write_map(
        bautin,
        bmodel,
        MAP_NUMBER,
        parameter_studies.map_values(bmodel, MAP_NUMBER, 0.5, MAP_VALUES),
        np.linspace(*bmodel.validity, MAP_ALPHAS),
    )
    return out


def notebook_parameters(name, folder, out):
    inputs = {
        "fig_sensitivity": {
            "sensitivity_csv": folder / "sensitivity.csv",
            "sensitivity_json": folder / "sensitivity.json",
        },
        "fig_map": {
            "map_csv": folder / "map.csv",
            "map_grid_csv": folder / "map_grid.csv",
            "hopf_curve_csv": folder / "hopf_curve.csv",
            "fold_curve_csv": folder / "fold_curve.csv",
            "map_json": folder / "map.json",
        },
        "fig_uncertainty": {"samples_csv": folder / "samples.csv", "uncertainty_json": folder / "uncertainty.json"},
    }[name]
    return {
        "reading": "R1",
        "output_stem": str(out / name),
        "data_csv": str(out / f"{name}.csv"),
        **{k: str(v) for k, v in inputs.items()},
    }


@pytest.fixture(scope="module")
def executed(inputs):
    """Each study notebook executed twice on the same inputs ({name: [run a folder, run b folder]}); the map
    notebook on the Bautin test aircraft's map."""
    runs = {}
    for name in STUDY_NOTEBOOKS:
        folder = inputs["bautin" if name == "fig_map" else "paper"]
        runs[name] = []
        for run in ("a", "b"):
            out = inputs["root"] / "figures" / run
            execute_notebook(
                REPO_ROOT / NOTEBOOK_DIR / f"{name}.ipynb",
                out / f"{name}.ipynb",
                notebook_parameters(name, folder, out),
                cwd=REPO_ROOT,
                log=out / f"{name}.log",
            )
            runs[name].append(out)
    return runs


def _save(fig, table, stem):
    """Write the figure and its data as the notebooks do, and close it."""
    png, pdf = figures.save_figure(fig, stem)
    write_table(f"{stem}.csv", table)
    plt.close(fig)
    assert png.stat().st_size > 0 and pdf.stat().st_size > 0
    return read_table(f"{stem}.csv")


def _texts(fig):
    """Every text of the figure's panels: notes, annotations and titles."""
    return [t.get_text() for ax in fig.axes for t in (*ax.texts, ax.title)]


# -- the notebooks -----------------------------------------------------------------------------------------


@pytest.mark.build
@pytest.mark.parametrize("name", STUDY_NOTEBOOKS)
def test_notebook_writes_figure_and_data_byte_identically(name, executed):
    """Both runs write PNG, PDF, CSV and the executed notebook; PNG, PDF and CSV are byte-identical."""
    a, b = executed[name]
    for ext in ("png", "pdf", "csv", "ipynb"):
        assert (a / f"{name}.{ext}").stat().st_size > 0, ext
    for ext in ("png", "pdf", "csv"):
        assert (a / f"{name}.{ext}").read_bytes() == (b / f"{name}.{ext}").read_bytes(), ext
    nb = nbformat.read(a / f"{name}.ipynb", as_version=4)
    assert any("injected-parameters" in c.metadata.get("tags", []) for c in nb.cells)


def test_committed_study_notebooks_take_the_rule_parameters():
    """The parameters cell names every input the study rules pass, plus reading, output_stem and data_csv."""
    for name in STUDY_NOTEBOOKS:
        nb = nbformat.read(REPO_ROOT / NOTEBOOK_DIR / f"{name}.ipynb", as_version=4)
        cell = next(c for c in nb.cells if "parameters" in c.metadata.get("tags", []))
        assigned = {line.split("=")[0].strip() for line in cell.source.splitlines() if "=" in line}
        expected = set(notebook_parameters(name, Path("."), Path(".")))
        assert assigned == expected, name


@pytest.mark.build
def test_tornado_table_is_the_ten_largest_onset_changes(inputs, executed):
    table = read_table(executed["fig_sensitivity"][0] / "fig_sensitivity.csv")
    rows = inputs["sensitivity"]
    assert len(table["name"]) == 10
    expected = sorted(rows, key=lambda r: -abs(r["onset_deg_per_10pct"]))[:10]
    assert table["name"].tolist() == [r["name"] for r in expected]
    assert table["rank"].tolist() == list(range(1, 11))
    change = np.abs(table["onset_deg_plus_10pct"])
    assert np.all(np.diff(change) <= 0)
    assert change[-1] >= max(abs(r["onset_deg_per_10pct"]) for r in rows if r["name"] not in table["name"])
    for key in ("onset_deg", "p1", "beta_amp"):  # symmetric: the linear change of -10 % is minus that of +10 %
        np.testing.assert_allclose(table[f"{key}_plus_10pct"], [r[f"{key}_per_10pct"] for r in expected], rtol=1e-11)
        np.testing.assert_array_equal(table[f"{key}_minus_10pct"], -table[f"{key}_plus_10pct"])
    assert np.isfinite(table["beta_amp_plus_10pct"]).all()  # the limit cycle at 31 deg exists


@pytest.mark.build
def test_map_table_holds_the_curve_the_auto_points_and_the_bautin_point(inputs, executed):
    folder = inputs["bautin"]
    table = read_table(executed["fig_map"][0] / "fig_map.csv")
    curve = read_table(folder / "map.csv")
    grid, auto = read_table(folder / "map_grid.csv"), read_table(folder / "hopf_curve.csv")
    summary = json.loads((folder / "map.json").read_text())
    n = len(curve["value"])
    assert n == MAP_VALUES and len(table["value"]) == n * MAP_ALPHAS  # the grid is the longest column
    for key in ("value", "onset_deg", "p1", "p5"):
        np.testing.assert_array_equal(table[key][:n], curve[key])
        assert np.isnan(table[key][n:]).all()
    assert table["kind"][:n].tolist() == curve["kind"].tolist()
    assert {"supercritical", "subcritical", "none"} <= set(curve["kind"])
    assert len(auto["value"]) == np.isfinite(curve["onset_deg"]).sum() > 0
    for key in ("value", "alpha0_deg"):  # hopf_curve.csv is exact, the figure's data have 12 digits
        np.testing.assert_allclose(table[f"auto_{key}"][: len(auto["value"])], auto[key], rtol=1e-11)
        assert np.isnan(table[f"auto_{key}"][len(auto["value"]) :]).all()
    for key in ("value", "alpha0_deg", "beta_amp"):
        np.testing.assert_array_equal(table[f"grid_{key}"], grid[key])
    (b,) = summary["bautin"]
    assert b["p5"] < 0 and b["fold_of_cycles"]
    assert table["bautin_value"][0] == b["value"] and table["bautin_p5"][0] == b["p5"]
    assert np.isnan(table["bautin_value"][1:]).all()
    # the folds: below the subcritical onsets only, drawn as written, the band's width onset - fold > 0
    folds = read_table(folder / "fold_curve.csv")
    sub = curve["kind"] == "subcritical"
    assert np.isfinite(curve["fold_deg"][sub]).all() and np.isnan(curve["fold_deg"][~sub]).all()
    np.testing.assert_array_equal(table["fold_deg"][:n], curve["fold_deg"])
    np.testing.assert_allclose(table["fold_auto_value"][: len(folds["value"])], folds["value"], rtol=1e-11)
    width = table["band_nf_width_deg"][:n]
    np.testing.assert_allclose(width[sub], (curve["onset_deg"] - curve["fold_deg"])[sub], rtol=1e-11)
    assert (width[sub] > 0).all()
    band = summary["bistable"]
    assert band["range"] == [float(curve["value"][sub].min()), float(curve["value"][sub].max())]
    assert band["max_width_deg"] == pytest.approx(float(np.nanmax(width)), rel=1e-9)  # map.json: 10 digits


@pytest.mark.build
def test_uncertainty_table_holds_histograms_quantiles_and_indices(inputs, executed):
    summary = inputs["uncertainty"]
    table = read_table(executed["fig_uncertainty"][0] / "fig_uncertainty.csv")
    samples = read_table(inputs["paper"] / "samples.csv")
    names = [u["name"] for u in summary["uncertain"]]
    assert table["name"][: len(names)].tolist() == names
    A = samples["matrix"] == "A"
    assert A.sum() == SAMPLES
    assert np.nansum(table["onset_deg_count"]) == np.isfinite(samples["onset_deg"][A]).sum()
    assert np.nansum(table["beta_amp_count"]) == np.isfinite(samples["beta_amp"][A]).sum()
    q = summary["quantiles"]["onset_deg"]
    np.testing.assert_allclose(table["onset_deg_quantile"][:3], [q["q05"], q["q50"], q["q95"]], rtol=1e-11)
    assert summary["sobol"]["onset_censored_deg"]["S1"] is not None
    assert [key for key, _, _ in figures.SOBOL_BARS] == list(parameter_studies.SOBOL_OUTPUTS)
    for key in parameter_studies.SOBOL_OUTPUTS:  # the indices where every variant has a value, else nan
        indices = summary["sobol"][key]
        for column in ("S1", "ST", "S1_se", "ST_se"):
            got = table[f"{column}_{key}" if "_se" not in column else f"{column[:2]}_{key}_se"][: len(names)]
            if indices[column] is None:
                assert np.isnan(got).all()
            else:
                np.testing.assert_allclose(got, indices[column], rtol=1e-11)


# -- the cases without data ---------------------------------------------------------------------------------


def test_sensitivity_without_limit_cycle_or_onset_notes_the_missing_panels(inputs, tmp_path):
    table = read_table(inputs["paper"] / "sensitivity.csv")
    table["beta_amp_per_10pct"] = np.full(len(table["name"]), np.nan)
    figures.apply_style()
    fig, out = figures.fig_sensitivity(table, {"onset_deg": 29.2, "p1": -2.1}, None)
    assert any("no limit-cycle angle" in t for t in _texts(fig))
    assert len(_save(fig, out, tmp_path / "no_cycle")["name"]) == 10
    assert len(out["name"]) == 10 and np.isnan(out["beta_amp_plus_10pct"]).all()
    for key in ("onset_deg_per_10pct", "p1_per_10pct"):
        table[key] = np.full(len(table["name"]), np.nan)
    fig, out = figures.fig_sensitivity(table, {}, None, top=3)
    assert sum("no sensitivity" in t for t in _texts(fig)) == 3
    _save(fig, out, tmp_path / "no_onset")
    assert out["name"].tolist() == table["name"][:3].tolist()  # nothing to rank by: the file's order


def test_map_draws_without_auto_curve_or_cycles(inputs, tmp_path):
    folder = inputs["paper"]
    curve = read_table(folder / "map.csv")
    grid = read_table(folder / "map_grid.csv")
    summary = json.loads((folder / "map.json").read_text())
    assert summary["bautin"] == [] and "none" in curve["kind"]
    empty = {"value": np.array([]), "alpha0_deg": np.array([]), "frequency": np.array([])}
    no_cycles = dict(grid, beta_amp=np.full(len(grid["beta_amp"]), np.nan))
    figures.apply_style()
    fig, out = figures.fig_map(curve, no_cycles, empty, summary, [20.0, 40.0])
    assert any("no stable fifth-order cycle" in t for t in _texts(fig))
    labels = fig.legends[0].get_texts()
    assert any("no continued Hopf curve" in t.get_text() for t in labels)
    assert fig.axes[0].get_ylim() == (20.0, 40.0) and len(fig.axes) == 2  # the map and the band, no colour bar
    assert any("no fold of cycles on the map" in t for t in _texts(fig))
    _save(fig, out, tmp_path / "no_cycles")
    np.testing.assert_array_equal(out["onset_deg"], curve["onset_deg"])
    assert len(out["auto_value"]) == 0 and len(out["bautin_value"]) == 0


def test_uncertainty_with_nulls_draws_notes(inputs, tmp_path):
    samples = read_table(inputs["paper"] / "samples.csv")
    summary = json.loads((inputs["paper"] / "uncertainty.json").read_text())
    summary["quantiles"] = {"onset_deg": None, "beta_amp": None}
    summary["limit_cycle_deg"] = None
    for s in summary["sobol"].values():
        s.update(S1=None, ST=None, S1_se=None, ST_se=None)
    figures.apply_style()
    fig, out = figures.fig_uncertainty(samples, summary)
    texts = _texts(fig)
    assert any("no onset in" in t for t in texts) and any("no limit-cycle angle" in t for t in texts)
    assert any("censored onset: no indices" in t for t in texts)
    _save(fig, out, tmp_path / "nulls")
    assert len(out["onset_deg_count"]) == 0 and np.isnan(out["S1_onset_censored_deg"]).all()
    # no uncertain number at all (no [uncertainty] section): a samples.csv without rows, no indices
    none = parameter_studies.Uncertainty({})
    model = inputs["model"]
    folder = inputs["root"] / "certain"
    folder.mkdir(exist_ok=True)
    summary = write_uncertainty(folder, model, none, SAMPLES, SEED, LIMIT_CYCLE_DEG)
    samples = read_table(folder / "samples.csv")
    assert len(samples["row"]) == 0 and summary["uncertain"] == []
    fig, out = figures.fig_uncertainty(samples, summary)
    assert any("no uncertain numbers" in t for t in _texts(fig))
    assert sum("no distribution" in t for t in _texts(fig)) == 2
    _save(fig, out, tmp_path / "no_uncertainty")
    assert len(out["name"]) == 0 and len(out["onset_deg_count"]) == 0
