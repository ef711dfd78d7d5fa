"""Tests of wingrock.studies.parameter_studies: the Sobol' estimators against closed forms (one of a censored output)
and against SALib on the same samples, the design's structure, the censored onset, the stability map's Bautin
point and its onset curve against AUTO, the uncertainty study against the linearised variance and its first-order
indices against the bound of one."""

import math
from pathlib import Path

import numpy as np
import pytest
from SALib.analyze import sobol as salib_sobol

from wingrock.inputs import aircraft
from wingrock.model import parametric
from wingrock.pipeline import chunk, chunk_count
from wingrock.studies import parameter_studies

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "data" / "generic_fighter.txt"
BAUTIN = ROOT / "tests" / "data" / "bautin_fighter.txt"
#: The number the default map of both aircraft runs over (the largest onset sensitivity).
TOP = "C_l:a0*p[L5]"


@pytest.fixture(scope="module")
def paper():
    return parametric.ParametricModel.derive(aircraft.parse(PAPER))


@pytest.fixture(scope="module")
def bautin():
    return parametric.ParametricModel.derive(aircraft.parse(BAUTIN))


def test_chunks_cover_every_item_once():
    for items, per in ((41, 6), (7168, 1024), (5, 10), (0, 3)):
        n = chunk_count(items, per)
        covered = [i for k in range(n) for i in chunk(items, per, k)]
        assert covered == list(range(items))
        assert all(0 < len(chunk(items, per, k)) <= per for k in range(n))


def ishigami(x, a=7.0, b=0.1):
    return np.sin(x[:, 0]) + a * np.sin(x[:, 1]) ** 2 + b * x[:, 2] ** 4 * np.sin(x[:, 0])


def ishigami_design(samples, seed):
    """Saltelli's design of the Ishigami function's three inputs, uniform on [-pi, pi], and its outputs (blocks,
    5). The design needs names, nominal values and their index only."""
    model = type("M", (), {})()
    model.names, model.nominal = ("x1", "x2", "x3"), np.zeros(3)
    model.index = {n: i for i, n in enumerate(model.names)}
    u = parameter_studies.Uncertainty(
        {n: {"kind": "absolute", "amount": math.pi, "distribution": "uniform"} for n in model.names}
    )
    d = parameter_studies.design(model, u, samples, seed=seed)
    return d, ishigami(d["P"]).reshape(-1, 5)


def salib(y, D):
    """SALib's first-order and total indices and standard errors (its 95 % half-widths / 1.96) of Saltelli blocks
    y (blocks, D + 2), fed as SALib's own Saltelli sample with calc_second_order=False: A, AB1, ..., ABD, B."""
    problem = {"num_vars": D, "names": [f"x{i}" for i in range(D)], "bounds": [[0.0, 1.0]] * D}
    got = salib_sobol.analyze(
        problem, np.ravel(y), calc_second_order=False, num_resamples=parameter_studies.BOOTSTRAP, seed=1
    )
    z = 1.959963984540054
    return {"S1": got["S1"], "ST": got["ST"], "S1_se": got["S1_conf"] / z, "ST_se": got["ST_conf"] / z}


def assert_as_salib(ours, y, D):
    """Our indices are SALib's formulas on the same outputs (to rounding), our bootstrap standard errors its
    bootstrap's to their own sampling error (200 resamples of each: about 5 %; within 25 %)."""
    theirs = salib(y, D)
    for key in ("S1", "ST"):
        np.testing.assert_allclose(ours[key], theirs[key], rtol=1e-10, atol=1e-12)
        np.testing.assert_allclose(ours[f"{key}_se"], theirs[f"{key}_se"], rtol=0.25, atol=1e-12)


def test_sobol_indices_of_the_ishigami_function_are_its_closed_form():
    # Ishigami & Homma (1990), x_i uniform on [-pi, pi]: V = a^2/8 + b pi^4/5 + b^2 pi^8/18 + 1/2,
    # V1 = (1 + b pi^4/5)^2 / 2, V2 = a^2/8, V13 = 8 b^2 pi^8/225; S3 = 0, ST3 = V13 / V
    a, b = 7.0, 0.1
    V = a**2 / 8 + b * math.pi**4 / 5 + b**2 * math.pi**8 / 18 + 0.5
    V1, V2, V13 = (1 + b * math.pi**4 / 5) ** 2 / 2, a**2 / 8, 8 * b**2 * math.pi**8 / 225
    S1, ST = np.array([V1, V2, 0]) / V, np.array([V1 + V13, V2, V13]) / V
    _, y = ishigami_design(4096, seed=7)
    got = parameter_studies.sobol_indices(y, 3, seed=7)
    for key, exact in (("S1", S1), ("ST", ST)):
        err = np.abs(np.array(got[key]) - exact)
        se = np.array(got[f"{key}_se"])
        assert np.all(err <= 4 * se + 0.01), (key, got[key], exact)
        assert np.all(se < 0.05)


def test_sobol_indices_are_salibs_on_the_same_samples():
    _, y = ishigami_design(1024, seed=3)
    assert_as_salib(parameter_studies.sobol_indices(y, 3, seed=3), y, 3)


def test_sobol_indices_of_a_censored_output_are_its_closed_form():
    # Y = 30 + min(X1, c) + X2 + 0 X3, X_i independent uniform on [0, 1] (an onset of about 30 deg censored at
    # c: half the samples are): additive, so S_i = ST_i = V_i / (V1 + V2) with V2 = 1/12 and
    # V1 = Var min(X1, c) = E[min^2] - E[min]^2 = (c^2 - 2 c^3/3) - (c - c^2/2)^2 = c^3/3 - c^4/4.
    c, N, D = 0.5, 2**14, 3
    V1, V2 = c**3 / 3 - c**4 / 4, 1 / 12
    exact = np.array([V1, V2, 0.0]) / (V1 + V2)  # 5/21, 16/21, 0
    # independent samples in Saltelli's block order (A, AB1, AB2, AB3, B), so that the bootstrap's standard
    # error is the estimator's
    rng = np.random.default_rng(20261223)
    A, B = rng.random((N, D)), rng.random((N, D))
    X = np.stack([A, *(np.where(np.arange(D) == i, B, A) for i in range(D)), B], axis=1)
    y = 30 + np.minimum(X[..., 0], c) + X[..., 1]
    assert 0.45 < np.mean(X[:, [0, -1], 0] > c) < 0.55
    got = parameter_studies.sobol_indices(y, D, seed=5)
    assert got["blocks"] == N and got["missing"] == 0
    for key in ("S1", "ST"):
        se = np.array(got[f"{key}_se"])
        # about 0.005 at this N for the outputs centred on their mean (without the centring the 30 would make it
        # 0.5 or more): within 3 of them the closed form, and a selection's estimate (below) falls outside
        assert np.all(se < 0.01), (key, se)
        assert np.all(np.abs(np.array(got[key]) - exact) <= 3 * se + 1e-12), (key, got[key], exact)
    assert abs(got["S1_sum"] - 1) <= 3 * got["S1_sum_se"] and got["S1_sum_se"] < 0.02
    assert_as_salib(got, y, D)
    # the blocks without a censored value alone: X1 uniform on [0, c] there, S1 = c^2 / (c^2 + 1) = 0.2, the bias
    # of the selection the indices no longer make (SALib on those blocks)
    kept = np.all(X[..., 0] <= c, axis=1)
    selected = salib(y[kept], D)["S1"][0]
    assert selected == pytest.approx(c**2 / (c**2 + 1), abs=0.02)
    assert abs(selected - exact[0]) > 3 * got["S1_se"][0]


def test_an_output_that_some_variant_lacks_gets_no_indices_rather_than_those_of_a_selection():
    _, y = ishigami_design(64, seed=3)
    y[5, 2] = np.nan
    got = parameter_studies.sobol_indices(y, 3, seed=3)
    assert got["S1"] is None and got["ST"] is None and got["S1_sum"] is None
    assert got["blocks"] == 64 and got["missing"] == 1


def test_the_censored_onset_is_the_onset_or_the_end_of_the_validity_range_that_bounds_it():
    grid = np.linspace(20.0, 40.0, 5)
    up = [{"alpha0_deg": 29.2, "direction": "up"}, {"alpha0_deg": 37.0, "direction": "down"}]
    cases = [
        (parametric.Onsets(grid, np.array([-1.0, -0.5, 0.5, 0.2, -0.1]), up), 29.2),  # the onset
        (parametric.Onsets(grid, np.array([-1.0, -0.8, -0.5, -0.3, -0.1])), 40.0),  # damped throughout
        (parametric.Onsets(grid, np.array([0.3, 0.2, 0.1, 0.05, 0.01])), 20.0),  # undamped from 20 deg on
        (parametric.Onsets(grid, np.array([0.3, 0.1, -0.1, -0.3, -0.5]), [up[1]]), 20.0),  # from 20 deg to a down
        (parametric.Onsets(grid, np.array([np.nan, -0.5, -0.4, -0.3, -0.2])), 40.0),  # no Dutch roll at 20 deg
    ]
    for scan, expected in cases:
        assert parameter_studies.censored_onset(scan, (20.0, 40.0)) == expected


def test_the_design_takes_a_power_of_two_samples():
    model = type("M", (), {"names": ("x",), "nominal": np.zeros(1), "index": {"x": 0}})()
    u = parameter_studies.Uncertainty({"x": {"kind": "absolute", "amount": 1.0, "distribution": "normal"}})
    assert len(parameter_studies.design(model, u, 16, seed=1)["P"]) == 16 * 3
    with pytest.raises(ValueError, match="power of two, not 1000"):
        parameter_studies.design(model, u, 1000, seed=1)


def test_the_design_changes_one_number_per_matrix(paper):
    names = ["C_l:p[L3]", "C_l:p[L4]", "V"]
    u = parameter_studies.Uncertainty(
        {
            "C_l:p[L3]": {"kind": "relative", "amount": 0.1, "distribution": "normal"},
            "C_l:p[L4]": {"kind": "relative", "amount": 0.2, "distribution": "uniform"},
            "V": {"kind": "absolute", "amount": 5.0, "distribution": "normal"},
        }
    )
    d = parameter_studies.design(paper, u, 1024, seed=11)
    idx = [paper.index[n] for n in names]
    P = d["P"].reshape(1024, 5, -1)
    others = np.setdiff1d(np.arange(len(paper.names)), idx)
    assert np.all(P[:, :, others] == paper.nominal[others])
    for i in range(3):
        changed = P[:, 1 + i, idx] != P[:, 0, idx]
        assert np.all(changed[:, i]) and not np.any(np.delete(changed, i, axis=1))
        assert np.array_equal(P[:, 1 + i, idx[i]], P[:, 4, idx[i]])
    A = P[:, 0, idx]
    assert A[:, 0].std() == pytest.approx(0.1 * 0.18, rel=0.03)
    assert A[:, 1].min() >= -0.22 * 1.2 and A[:, 1].max() <= -0.22 * 0.8
    assert A[:, 1].std() == pytest.approx(0.2 * 0.22 / math.sqrt(3), rel=0.03)  # uniform: half-width / sqrt 3
    assert A[:, 2].mean() == pytest.approx(100.0, abs=0.05) and A[:, 2].std() == pytest.approx(5.0, rel=0.03)
    assert list(d["matrix"][:5]) == ["A", "AB1", "AB2", "AB3", "B"]
    again = parameter_studies.design(paper, u, 1024, seed=11)
    assert np.array_equal(again["P"], d["P"])


def test_the_bautin_aircraft_map_crosses_a_bautin_point_where_a_fold_of_cycles_is_born(bautin):
    values = parameter_studies.map_values(bautin, TOP, 0.5, 11)
    points = parameter_studies.map_points(bautin, TOP, values, [])
    summary = parameter_studies.merge_map(bautin, TOP, points)
    assert len(summary["bautin"]) == 1
    b = summary["bautin"][0]
    assert values[0] < b["value"] < values[-1] and b["fold_of_cycles"] and b["p5"] < 0
    # at the refined point p1 vanishes, and on either side the onset is of opposite criticality
    P = bautin.nominal.copy()
    P[bautin.index[TOP]] = b["value"]
    onset = parameter_studies.first_onset(bautin, P)
    assert onset == pytest.approx(b["alpha0_deg"], abs=1e-9)
    assert abs(parametric.reduction(bautin, onset, P, order=3).p1) < 1e-8
    kinds = [s["kind"] for s in summary["stretches"] if s["kind"] != "none"]
    assert sorted(kinds) == ["subcritical", "supercritical"]


@pytest.mark.build
def test_the_onset_curve_is_autos_two_parameter_continuation_of_the_hopf_point(paper):
    import sympy as sp

    from wingrock.model import eom
    from wingrock.numerics import continuation

    ac = aircraft.parse(PAPER)
    values = parameter_studies.map_values(paper, TOP, 0.2, 5)
    P = sp.Symbol("P", real=True)
    curve = continuation.hopf_curve(
        eom.Y,
        list(eom.full_model(ac, symbols={TOP: P})),
        eom.a0,
        P,
        paper.validity,
        float(paper.nominal[paper.index[TOP]]),
        (float(values[0]), float(values[-1])),
    )
    check = parameter_studies.auto_check({"value": curve.second, "alpha0_deg": curve.alpha0_deg}, paper, TOP)
    assert check["points"] >= 10 and check["within"]
    assert check["max_abs_difference_deg"] < 1e-6


def test_sensitivity_rows_are_ranked_by_the_onset_change(paper):
    rows, values = parameter_studies.sensitivity_rows(paper, limit_cycle_deg=31.0)
    assert [r["rank"] for r in rows] == list(range(1, len(paper.names) + 1))
    assert sorted(r["name"] for r in rows) == sorted(paper.names)
    change = [abs(r["onset_deg_per_10pct"]) for r in rows]
    assert change == sorted(change, reverse=True)
    assert set(rows[0]) == set(parameter_studies.SENSITIVITY_COLUMNS)
    assert rows[0]["name"] == TOP
    top = rows[0]
    assert top["onset_deg_per_10pct"] == pytest.approx(top["d_onset_deg"] * 0.1 * top["value"], rel=1e-12)


def uncertainty_study(model, u, samples, seed):
    """The design, its evaluated rows (with their matrix) and uncertainty.json of the uncertainties ``u``, without
    a limit-cycle angle (no amplitudes)."""
    d = parameter_studies.design(model, u, samples, seed=seed)
    rows = parameter_studies.evaluate_rows(model, d["P"], limit_cycle_deg=None)
    for r, m in zip(rows, d["matrix"]):
        r["matrix"] = m
    return d, rows, parameter_studies.analyse_samples(list(u), u, rows, samples, seed, None, model.validity)


def test_uncertainty_of_the_onset_follows_the_linearised_variance(paper):
    # 10 % on the roll-damping terms: the onset is close to linear in them, so its variance and first-order
    # indices are those of the exact gradient, Var = sum (d onset/d P_i sigma_i)^2, S_i = (d_i sigma_i)^2 / Var
    ac = aircraft.parse(PAPER)
    u = parameter_studies.Uncertainty(ac.uncertainties())
    names = list(u)
    _, rows, out = uncertainty_study(paper, u, 64, 5)
    grad = parametric.sensitivities(paper)["onset_deg"][[paper.index[n] for n in names]]
    share = (grad * u.sigma(paper)) ** 2
    sd = math.sqrt(share.sum())
    q = out["quantiles"]["onset_deg"]
    assert (q["q95"] - q["q05"]) / (2 * 1.645) == pytest.approx(sd, rel=0.25)
    s = out["sobol"]["onset_censored_deg"]
    assert np.allclose(s["S1"], share / share.sum(), atol=4 * np.array(s["S1_se"]) + 0.05)
    # a bound on the errors that widen that tolerance: those of 64 blocks of a centred estimator (about 0.1),
    # where an estimator that does not centre the onsets of 29 +- 3 deg has errors near 1
    assert max(s["S1_se"]) < 0.15
    assert out["regime_probability"]["supercritical"]["p"] + out["regime_probability"]["no_onset"]["p"] == 1
    # every sample of A without an onset is counted under that cause, and it is a no_onset regime
    missing = sum(r["onset_deg"] is None for r in rows if r["matrix"] == "A")
    assert out["causes"].get("no_onset", 0) == missing == round(64 * out["regime_probability"]["no_onset"]["p"])


def test_the_first_order_indices_of_the_onset_add_up_to_at_most_one(paper):
    # 20 % on the paper's five roll-damping terms: a quarter of the variants have no onset below 40 deg, so that
    # the complete blocks were a third of the design and their first-order indices added up to 1.47 +- 0.14;
    # the censored onset keeps every block
    ac = aircraft.parse(PAPER)
    u = parameter_studies.Uncertainty({n: dict(e, amount=0.2) for n, e in ac.uncertainties().items()})
    d, rows, out = uncertainty_study(paper, u, 256, 7)
    without = sum(r["onset_deg"] is None for r in rows)
    blocks = {b for b, r in zip(d["block"], rows) if r["onset_deg"] is None}
    assert len(blocks) > 256 / 2  # the blocks the indices used to drop
    assert out["censored_onset"]["at_alpha0_max"] + out["censored_onset"]["at_alpha0_min"] == without
    s = out["sobol"]["onset_censored_deg"]
    assert s["blocks"] == 256 and s["missing"] == 0
    assert s["S1_sum"] <= 1 + 2 * s["S1_sum_se"], (s["S1_sum"], s["S1_sum_se"])
    assert s["S1_sum"] == pytest.approx(sum(s["S1"]), rel=1e-12)
    censored = np.array([r["onset_censored_deg"] for r in rows])
    assert_as_salib(s, censored.reshape(-1, len(u) + 2), len(u))
    # no limit-cycle angle: no variant has an amplitude, so it gets no indices
    assert out["sobol"]["beta_amp"]["S1"] is None and out["sobol"]["beta_amp"]["missing"] == len(rows)


def test_quantiles_and_regime_probabilities_are_the_base_samples_with_their_closed_form_errors():
    """1024 base samples (matrix A) with onsets on a uniform grid over [20, 40] deg and 300 subcritical: the
    quantiles are the grid's (linear interpolation, h = p (n - 1)), their bootstrap standard errors those of a
    uniform's quantiles, sqrt(p (1 - p) / n) / f with f = 1/20 per deg, and the regime probabilities binomial;
    the other matrices' rows (onset 100 deg, no onset) must not enter any of them."""
    n = 1024
    names = ["x"]
    u = parameter_studies.Uncertainty({"x": {"kind": "absolute", "amount": 1.0, "distribution": "uniform"}})
    grid = 20 + 20 * (np.arange(n) + 0.5) / n
    order = np.random.default_rng(3).permutation(n)
    rows = []
    for j in range(n):
        onset = float(grid[order[j]])
        regime = "subcritical" if j < 300 else "supercritical"
        base = {"onset_deg": onset, "onset_censored_deg": onset, "beta_amp": 0.1, "cause": "-", "regime": regime}
        other = {
            "onset_deg": 100.0,
            "onset_censored_deg": 40.0,
            "beta_amp": 0.1,
            "cause": "no_onset",
            "regime": "no_onset",
        }
        rows += [{"matrix": "A", **base}, {"matrix": "AB1", **other}, {"matrix": "B", **other}]
    out = parameter_studies.analyse_samples(names, u, rows, n, 11, 31.0, (20.0, 40.0))
    q = out["quantiles"]["onset_deg"]
    assert q["count"] == n and q["mean"] == pytest.approx(30.0, rel=1e-12)
    for p in parameter_studies.QUANTILES:
        key = f"q{round(100 * p):02d}"
        assert q[key] == pytest.approx(20 + 20 * (p * (n - 1) + 0.5) / n, rel=1e-12), key
        assert q[f"{key}_se"] == pytest.approx(20 * math.sqrt(p * (1 - p) / n), rel=0.3), key
    prob = out["regime_probability"]
    assert prob["subcritical"]["p"] == 300 / n and prob["no_onset"]["p"] == 0
    assert prob["subcritical"]["se"] == pytest.approx(math.sqrt(300 / n * (1 - 300 / n) / n), rel=1e-12)
    assert out["causes"] == {}
    # a constant output (the amplitude here) has no indices, not indices of its rounding
    assert out["sobol"]["beta_amp"]["S1"] is None and out["sobol"]["onset_censored_deg"]["S1"] is not None
