"""Any aircraft, any regime: the three test aircraft of tests/data/ built end to end through Snakemake.

Each is the paper's aircraft with one term changed (see the file headers): supercritical with its onset moved
to 32.6 deg, subcritical (p1 > 0), and stable throughout (no onset). They run with a small configuration
(builds.SMALL: one reading, 100 s simulations, a coarse alpha0 grid, no sweep, the orders of the theory at 8
branch points): the supercritical and then the stable one in the working directory of the session's default
build, after it, whose results must come out of them untouched, the subcritical one in a folder of its own,
started in the background at the beginning of the session (builds.py, fixture `regime_builds`). The
supercritical one draws all seven figures at its own angles, the others the figures whose code their regime
changes (builds.REGIME_FIGURES). A build runs the notebook kernels, AUTO and the derivation of the equations of
motion: the price of checking a regime end to end, and the first test here waits for them.
"""

import json
import math
import re

import numpy as np
import pytest
from builds import DEFAULT, FIGURES, REGIME_FIGURES, REPO_ROOT
from builds import REGIME_AIRCRAFT as AIRCRAFT

from wingrock.inputs import aircraft, angles
from wingrock.model import eom, linear, regime
from wingrock.numerics import threshold
from wingrock.paper import predict
from wingrock.theory import higher_order as wingrock_theory


@pytest.fixture(scope="module")
def builds(regime_builds):
    """{test aircraft: its results folder} (conftest.regime_builds, which also checks that the default
    aircraft's results came out of the first build untouched)."""
    return regime_builds


def _summary(builds, name):
    return json.loads((builds[name] / "summary.json").read_text())


@pytest.mark.parametrize("name", AIRCRAFT)
def test_regime_and_statement(builds, name):
    """The first of the module's tests waits for the three builds (see the module docstring): the regime and
    its statement are what the whole pipeline concludes."""
    s = _summary(builds, name)
    assert s["regime"] == AIRCRAFT[name]
    words = {
        "supercritical": "stable wing-rock limit cycle is born",
        "subcritical": "no stable wing rock",
        "no_onset": "No wing-rock onset in the validity range [20, 40] deg",
    }[AIRCRAFT[name]]
    assert len(s["statements"]) == 1 and words in s["statements"][0]
    report = (builds[name] / "report" / "replication.md").read_text()
    assert f"| R1 | {AIRCRAFT[name]} | {s['statements'][0]} |" in report


@pytest.mark.parametrize("name", AIRCRAFT)
def test_onset_lies_where_the_linear_scan_changes_sign(builds, name):
    """The onset of the summary is bracketed by the grid points of the linear scan where Re(Dutch roll)
    changes sign, the mu onset lies within 0.05 deg of it (mu is the O(eps) approximation of 2 Re), and AUTO
    finds its Hopf point there; without an onset every onset key is null and Re(Dutch roll) < 0 throughout."""
    s = _summary(builds, name)
    scan = s["linear_scan"]
    a, re_ = np.array(scan["alpha0_deg"]), np.array(scan["dutch_roll_real"], dtype=float)
    onset = s["onset_deg"]["eigenvalue"]
    if AIRCRAFT[name] == "no_onset":
        assert s["onset_deg"] == {"eigenvalue": None, "mts_mu": None, "continuation": None}
        assert np.all(re_ < 0) and s["continuation"]["orbits"] == 0
        return
    i = np.searchsorted(a, onset)
    assert re_[i - 1] < 0 < re_[i], (onset, a[i - 1], a[i])
    assert abs(s["onset_deg"]["mts_mu"] - onset) < 0.05
    assert abs(s["onset_deg"]["continuation"] - onset) < 1e-4


def test_supercritical_onset_moved_and_angles_follow(builds):
    s = _summary(builds, "supercritical_fighter")
    onset = s["onset_deg"]["eigenvalue"]
    assert 32.0 < onset < 33.0
    ang = s["angles"]
    assert ang["source"] == {k: "auto" for k in ("stable_deg", "unstable_deg", "limit_cycle_deg")}
    assert ang["stable_deg"] < onset < ang["unstable_deg"] < ang["limit_cycle_deg"]
    assert abs(ang["limit_cycle_deg"] - (onset + 1.75)) <= 0.05 + 1e-9
    c = s["cases"]
    assert c[f"{ang['stable_deg']:.1f}"]["numerical"]["envelope"] == "decaying"
    lco = c[f"{ang['limit_cycle_deg']:.1f}"]
    assert lco["numerical"]["limit_cycle"] and lco["analytic"]["limit_cycle"]
    assert lco["analytic"]["beta_amp"] == pytest.approx(lco["numerical"]["beta_amp"], rel=0.15)
    assert s["continuation"]["branch"] == "stable"


def test_subcritical_branch_is_unstable_and_below_the_onset(builds):
    s = _summary(builds, "subcritical_fighter")
    onset = s["onset_deg"]["eigenvalue"]
    cont = s["continuation"]
    # the unstable branch leaves the Hopf point towards smaller alpha0 (its part past the fold may come back)
    assert cont["branch"] == "unstable" and cont["range_deg"][0] < onset - 1.0
    assert s["cases"]["31.0"]["p1"] > 0
    above = s["cases"][f"{s['angles']['limit_cycle_deg']:.1f}"]
    assert above["analytic_time_history"]["envelope"] == "diverges"
    assert above["numerical"]["status"] == "left_validity" and math.isfinite(above["numerical"]["t_stop"])
    table = np.genfromtxt(
        builds["subcritical_fighter"] / "continuation" / "R1" / "comparison.csv", delimiter=",", names=True
    )
    assert np.all(np.diff(table["alpha0_deg"]) > 0) and np.all(table["alpha0_deg"] <= onset + 1e-6)
    assert cont["fold_deg"] == pytest.approx(table["alpha0_deg"][0], abs=1e-9)


def test_subcritical_threshold_is_the_unstable_cycle_and_simulations_fall_either_side(builds):
    """Below the subcritical onset AUTO's unstable cycle bounds the trim's basin: at each check angle a
    sideslip disturbance CHECK_MARGIN below it returns to the trim and one above it does not, the bisected
    gust threshold lies within that margin of it, and the best order of the theory is within 2 % of it."""
    s = _summary(builds, "subcritical_fighter")
    th = s["threshold"]
    assert th["exists"] and th["hopf_deg"] == s["onset_deg"]["continuation"]
    assert th["fold_deg"] == pytest.approx(s["theory"]["fold"]["continuation_deg"], abs=1e-9)
    assert th["range_deg"] == [th["fold_deg"], th["hopf_deg"]] and not th["stable_cycle_beyond"]
    assert th["checked"] and "do not settle" not in th["statement"]
    assert [e["alpha0_deg"] for e in th["at"]] == pytest.approx(
        [th["fold_deg"] + f * (th["hopf_deg"] - th["fold_deg"]) for f in threshold.CHECK_FRACTIONS]
    )
    for e in th["at"]:
        A = e["auto_beta_amp"]
        assert e["below"]["beta0"] == pytest.approx((1 - threshold.CHECK_MARGIN) * A)
        assert e["above"]["beta0"] == pytest.approx((1 + threshold.CHECK_MARGIN) * A)
        assert e["below"]["outcome"] == "trim" and e["above"]["outcome"] == "departure"
        gust = e["gust"]
        assert gust["below"]["outcome"] == "trim" and gust["above"]["outcome"] == "departure"
        assert gust["above"]["beta0"] - gust["below"]["beta0"] <= threshold.GUST_RTOL * gust["above"]["beta0"]
        assert abs(gust["beta0"] / A - 1) < threshold.CHECK_MARGIN
        assert e[f"{wingrock_theory.BEST}_beta_amp"] == pytest.approx(A, rel=0.02)
    table = np.genfromtxt(
        builds["subcritical_fighter"] / "continuation" / "R1" / "threshold.csv", delimiter=",", names=True
    )
    assert table.dtype.names == ("alpha0_deg", "beta_amp", "stable_cycle_beta_amp", "beta_amp_fifth_order",
                                 f"beta_amp_{wingrock_theory.BEST}")  # fmt: skip
    a = table["alpha0_deg"]
    assert np.all(np.diff(a) > 0) and a[0] == pytest.approx(th["fold_deg"]) and a[-1] < th["hopf_deg"]
    assert np.all(np.diff(table["beta_amp"]) < 0)  # the threshold shrinks to zero at the onset
    report = (builds["subcritical_fighter"] / "report" / "replication.md").read_text()
    assert f"- reading R1: {th['statement']}" in report and "departure" in report
    assert "No disturbance threshold" in _summary(builds, "supercritical_fighter")["threshold"]["statement"]
    figure = np.genfromtxt(builds["subcritical_fighter"] / "figures" / "fig_threshold.csv", delimiter=",", names=True)
    np.testing.assert_allclose(figure["threshold_beta_amp"][: a.size], table["beta_amp"], rtol=1e-11)


@pytest.mark.parametrize("name", AIRCRAFT)
def test_no_paper_value_and_its_figures(builds, name):
    """A file without [stated] gets no stated-results table, no 'paper'/'stated' column and none of the paper's
    values (its theory is still named as the paper's); the figures of its build are drawn
    (builds.REGIME_FIGURES), and Fig. 4 names no paper value."""
    root = builds[name]
    report = (root / "report" / "replication.md").read_text()
    assert "## The stated results" not in report and "| statement | stated |" not in report
    assert "| reading | root of mu (MTS) | Dutch-roll eigenvalue | Hopf point (AUTO) |" in report
    assert not re.search(r"\| (paper|stated) \|", report)
    assert "29.23 " not in report and "stated" not in _summary(builds, name)
    assert f"`tests/data/{name}.txt`" in report
    for fig in REGIME_FIGURES[name]:
        assert (root / "figures" / f"{fig}.png").stat().st_size > 0
    if "fig4" in REGIME_FIGURES[name]:
        assert not re.search(r"\bpaper\b", (root / "notebooks" / "fig4.ipynb").read_text())
        assert (root / "figures" / "fig4.csv").read_text().splitlines()[0] == "alpha0_deg,mu,p1"


def test_the_smaller_figure_sets_draw_their_regimes_own_cases(builds):
    """The figures the subcritical and the stable aircraft keep (builds.REGIME_FIGURES) do draw what only
    their regime has, and the supercritical aircraft draws every figure."""
    sub, stable = builds["subcritical_fighter"] / "figures", builds["stable_fighter"] / "figures"
    for fig in ("fig5", "fig6", "fig7"):  # histories cut short where the motion left the validity range
        assert ",," in (sub / f"{fig}.csv").read_text(), fig
    branch = np.genfromtxt(sub / "fig_bifurcation.csv", delimiter=",", names=True)["alpha0_deg"]
    steps = np.diff(branch[np.isfinite(branch)])
    assert (steps < 0).any() and (steps > 0).any()  # down to the fold and back
    assert np.all(np.genfromtxt(stable / "fig4.csv", delimiter=",", names=True)["mu"] < 0)  # mu without a root
    assert (stable / "fig_bifurcation.csv").read_text().count("\n") == 1  # no branch: the header alone
    assert set(REGIME_FIGURES["supercritical_fighter"]) == set(FIGURES)


def test_summary_keys(builds, pipeline):
    """The keys every summary has, whatever the regime; `stated` only where the data file states results."""
    keys = {
        "reading",
        "regime",
        "statements",
        "regime_details",
        "angles",
        "onset_deg",
        "linear",
        "linear_scan",
        "cases",
        "checks",
        "continuation",
        "theory",
        "threshold",
    }
    for name in AIRCRAFT:
        assert set(_summary(builds, name)) == keys
    default = json.loads((pipeline / DEFAULT / "summary.json").read_text())
    assert set(default) == keys | {"stated"}
    assert default["stated"] == aircraft.parse(REPO_ROOT / "data" / "generic_fighter.txt").stated
    assert set(default["angles"]) == {
        "stable_deg",
        "unstable_deg",
        "limit_cycle_deg",
        "source",
        "cases_deg",
        "sweep_deg",
        "orbit_range_deg",
    }
    assert set(default["onset_deg"]) == {"eigenvalue", "mts_mu", "continuation"}
    case = default["cases"]["31.0"]
    assert set(case) == {
        "p1",
        "analytic",
        "analytic_fifth_order",
        "analytic_best_order",
        "numerical",
        "numerical_cubic",
        "analytic_time_history",
        "errors",
        "third_mode",
    }
    assert set(case["analytic_fifth_order"]) == set(case["analytic"]) == set(case["analytic_best_order"])
    theory = default["theory"]
    assert set(theory) == {
        "p1_hopf",
        "error_budget",
        "paper",
        *wingrock_theory.ORDERS,
        *wingrock_theory.RESUMMATION,
        "best_order",
        "convergence",
        "fold",
    }
    assert set(theory["p1_hopf"]) == {"paper_mts", "exact", "lyapunov"}
    assert theory["p1_hopf"]["exact"] == pytest.approx(theory["p1_hopf"]["lyapunov"], rel=1e-6)
    assert sum(theory["error_budget"].values()) == pytest.approx(
        100 * (theory["p1_hopf"]["paper_mts"] - theory["p1_hopf"]["exact"]) / abs(theory["p1_hopf"]["exact"]), abs=1e-6
    )
    for order in ("paper", *wingrock_theory.ORDERS, *wingrock_theory.RESUMMATION):
        assert set(theory[order]) == {"within_1pct_deg", "within_3pct_deg", "within_5pct_deg"}
    assert theory["fold"] is None  # supercritical


def test_continuation_summary_keys(builds, pipeline):
    """The keys of the continuation part for every aircraft: the full model's branch with its cycle bifurcations
    and what its multipliers show, and the cubic model's symmetric cycle (none without an onset)."""
    from wingrock.numerics import floquet

    full = {"hopf_deg", "orbits", "range_deg", "stable_everywhere", "branch", "bifurcations", "multipliers"}
    cubic = {"hopf_deg", "orbits", "range_deg", "bifurcations", "multipliers", "loses_stability", "asymmetric", "drift"}
    bifurcation = {"kind", "alpha0_deg", "multiplier", "argument_deg", "orbit", "stable_before"}
    summaries = {name: _summary(builds, name) for name in AIRCRAFT}
    summaries["default"] = json.loads((pipeline / DEFAULT / "summary.json").read_text())
    for name, summary in summaries.items():
        cont = summary["continuation"]
        assert full <= set(cont), name
        if name == "stable_fighter":
            assert cont["bifurcations"] == [] and cont["multipliers"] is None
            assert set(cont["cubic"]) == {"hopf_deg", "orbits", "reason"} and cont["cubic"]["hopf_deg"] is None
            continue
        assert set(cont["cubic"]) == cubic, name
        for b in cont["bifurcations"] + cont["cubic"]["bifurcations"]:
            assert set(b) == bifurcation and b["kind"] in floquet.KINDS
    default = summaries["default"]["continuation"]
    assert default["bifurcations"] == [] and default["multipliers"].startswith(
        "every nontrivial Floquet multiplier stays inside the unit circle"
    )
    cubic_part = default["cubic"]
    assert cubic_part["loses_stability"] == cubic_part["bifurcations"][0]
    assert set(cubic_part["asymmetric"]) == {
        "pitchfork_deg",
        "side",
        "criticality",
        "alpha0_deg",
        "phi_mean",
        "stable",
        "unstable",
        "largest_multiplier",
    }
    assert set(cubic_part["drift"]) == {
        "alpha0_deg",
        "floquet",
        "simulation",
        "relative_difference",
        "t_stop",
        "status",
    }
    assert set(cubic_part["drift"]["floquet"]) == {"alpha0_deg", "multiplier", "period", "growth_rate"}
    assert set(cubic_part["drift"]["simulation"]) == {"growth_rate", "t_start", "t_end"}


def test_the_fold_of_the_subcritical_branch_is_classified_a_fold(builds):
    """A known answer: the subcritical test aircraft's unstable branch turns back at a fold of cycles (where AUTO's
    branch reverses in alpha0, compare_branch's fold_deg, a sample of the branch); the classifier finds a real
    multiplier through +1 there and calls it a fold, between that sample and the farther of its neighbours."""
    cont = _summary(builds, "subcritical_fighter")["continuation"]
    folds = [b for b in cont["bifurcations"] if b["kind"] == "fold"]
    assert folds, cont["bifurcations"]
    a = np.genfromtxt(builds["subcritical_fighter"] / "continuation/R1/branch.csv", delimiter=",", names=True)[
        "alpha0_deg"
    ]
    turn = int(np.argmin(np.abs(a - cont["fold_deg"])))
    reach = max(abs(a[turn - 1] - a[turn]), abs(a[turn + 1] - a[turn]))
    assert abs(folds[0]["alpha0_deg"] - cont["fold_deg"]) <= reach


def test_classify_several_onsets_and_no_dutch_roll():
    """The two regimes no test aircraft has, on synthetic scans: mu crossing twice, and a gap in the Dutch roll."""
    grid = np.linspace(20, 40, 21)
    up_down = [{"alpha0_deg": 25.0, "direction": "up"}, {"alpha0_deg": 35.0, "direction": "down"}]
    found = regime.classify(grid, np.where((grid > 25) & (grid < 35), 0.1, -0.1), up_down, up_down, -1.0, (20, 40))
    assert found["regime"] == "several_onsets" and "25.000 deg (- to +); 35.000 deg (+ to -)" in found["statements"][0]
    real = np.where(grid > 37, np.nan, -0.5)
    found = regime.classify(grid, real, [], [], None, (20, 40))
    assert found["regime"] == "no_dutch_roll" and found["no_dutch_roll_deg"] == [[38.0, 40.0]]
    assert "38.0-40.0 deg" in found["statements"][0]


def test_the_no_onset_statements_say_what_the_scan_shows():
    """Three scans without a wing-rock onset: damped throughout, a Dutch roll that only regains its damping
    (a + to - crossing at 30 deg), and an eigenvalue that crosses - to + at 30 deg where mu does not."""
    grid = np.linspace(20, 40, 21)
    found = regime.classify(grid, np.full(grid.size, -0.2), [], [], None, (20, 40))
    assert found["regime"] == "no_onset" and found["onset_deg"] is None
    assert "neither mu nor the real part" in found["statements"][0] and "stable throughout" in found["statements"][0]
    down = [{"alpha0_deg": 30.0, "direction": "down"}]
    found = regime.classify(grid, 30.0 - grid, down, down, None, (20, 40))
    assert found["regime"] == "no_onset" and "only from unstable to stable" in found["statements"][0]
    up = [{"alpha0_deg": 30.0, "direction": "up"}]
    found = regime.classify(grid, grid - 30.0, up, [], -1.0, (20, 40))
    (statement,) = found["statements"]
    assert found["regime"] == "no_onset" and found["onset_deg"] is None and found["supercritical"] is None
    assert "neither" not in statement and "changes sign from - to + at 30.000 deg, but mu" in statement
    assert "damped below 30.000 deg and growing above it" in statement


def test_crossings_are_refined_roots():
    """linear.crossings finds every sign change of a function with known roots, with its direction."""
    found = linear.crossings(lambda x: math.sin(math.radians(x) * 20), 20.0, 40.0)
    roots = [k * 180 / 20 for k in range(3, 5)]  # sin(20 x) = 0 at x = k pi / 20 rad: 27 and 36 deg
    assert [c["direction"] for c in found] == ["down", "up"]
    assert [c["alpha0_deg"] for c in found] == pytest.approx(roots, abs=1e-8)


AUTO = {
    "figure_angles": dict.fromkeys(("stable_deg", "unstable_deg", "limit_cycle_deg"), "auto"),
    "cases_deg": [],
    "continuation": {"sweep_deg": "auto", "orbit_range_deg": "auto"},
}


def test_auto_angles_give_the_papers_own_angles_for_its_onset():
    """The placement rule of wingrock.inputs.angles, from the paper's computed onsets (R1, R2), lands on the angles the
    paper chose (29.1, 29.4, 31 deg) and on the sweep and orbit range pinned here."""
    for onset in (29.2372732595, 29.2590452985):
        placed = angles.place(AUTO, {}, {"onset_deg": onset, "supercritical": True}, (20, 40))
        assert (placed["stable_deg"], placed["unstable_deg"], placed["limit_cycle_deg"]) == (29.1, 29.4, 31.0)
        assert placed["sweep_deg"] == [29.5, 30.0, 31.0, 32.0, 33.0, 34.0, 35.0, 36.0]
        assert placed["orbit_range_deg"] == [29.2, 36.5]


def test_auto_angles_sides_mirror_and_limits():
    # each figure angle stays on its side of the onset after rounding, and inside the validity range
    for onset in (25.05, 25.149, 25.25, 39.9):
        p = angles.place(AUTO, {}, {"onset_deg": onset, "supercritical": True}, (20, 40))
        assert p["stable_deg"] < onset < p["unstable_deg"] <= 40 and p["limit_cycle_deg"] <= 40
        assert all(onset < a <= 40 for a in p["sweep_deg"])
    sub = angles.place(AUTO, {}, {"onset_deg": 29.2373, "supercritical": False}, (20, 40))
    assert sub["sweep_deg"] == [23.0, 24.0, 25.0, 26.0, 27.0, 28.0, 29.0] and sub["orbit_range_deg"] == [22.0, 29.3]
    none = angles.place(AUTO, {}, {"onset_deg": None, "supercritical": None}, (20, 40))
    assert (none["stable_deg"], none["unstable_deg"], none["limit_cycle_deg"]) == (25.0, 35.0, 30.0)
    assert none["sweep_deg"] == [] and none["orbit_range_deg"] is None


def test_the_orbit_range_of_a_wing_rock_band_ends_at_its_second_hopf_point():
    # several_onsets: Re(Dutch roll) up at 30.346 and down again at 35.709 deg; the range stops on the last
    # 0.1 deg point before the second Hopf point instead of 7 deg past the first
    regime = {
        "onset_deg": 30.346,
        "supercritical": True,
        "crossings": {
            "eigenvalue": [{"alpha0_deg": 30.346, "direction": "up"}, {"alpha0_deg": 35.709, "direction": "down"}]
        },
    }
    assert angles.place(AUTO, {}, regime, (20, 40))["orbit_range_deg"] == [30.3, 35.7]
    # a band that ends beyond the validity range, and a down crossing below the onset, leave the usual range
    beyond = {**regime, "crossings": {"eigenvalue": [{"alpha0_deg": 30.346, "direction": "up"}]}}
    assert angles.place(AUTO, {}, beyond, (20, 40))["orbit_range_deg"] == [30.3, 37.5]
    below = {
        **regime,
        "crossings": {
            "eigenvalue": [{"alpha0_deg": 25.0, "direction": "down"}, {"alpha0_deg": 30.346, "direction": "up"}]
        },
    }
    assert angles.place(AUTO, {}, below, (20, 40))["orbit_range_deg"] == [30.3, 37.5]


def test_stated_angles_win_and_fall_back_to_auto():
    cfg = {
        **AUTO,
        "figure_angles": {"stable_deg": "stated", "unstable_deg": "stated", "limit_cycle_deg": 33.3},
        "cases_deg": [25.0],
    }
    p = angles.place(cfg, {"stable_deg": 28.0}, {"onset_deg": 29.2373, "supercritical": True}, (20, 40))
    assert (p["stable_deg"], p["unstable_deg"], p["limit_cycle_deg"]) == (28.0, 29.4, 33.3)
    assert p["source"] == {"stable_deg": "stated", "unstable_deg": "auto", "limit_cycle_deg": "config"}
    assert p["cases_deg"] == [25.0, 28.0, 29.4, 33.3]


def test_no_dutch_roll_where_omega1_squared_is_negative():
    """tests/data/no_dutch_roll_fighter.txt (weathercock-unstable, C_n beta < 0) has omega1^2 < 0 at low alpha0:
    there the theory has no parameters (None, not a math error), omega1 is nan in the coefficient tables, and
    the regime says where. (The pipeline builds it end to end as well; that build is left out of the suite, whose
    three aircraft above already run every rule.) Slow for a unit test: Eq. 8 and the predictor are derived for
    this aircraft."""
    ac = aircraft.parse(REPO_ROOT / "tests" / "data" / "no_dutch_roll_fighter.txt")
    cubic = eom.derive_cubic(ac)
    P = predict.Predictor(ac, cubic)
    assert P.parameters_or_none(20.0) is None and P.parameters_or_none(35.0)["omega1"] > 0
    assert math.isnan(eom.named_functions(cubic)["omega1"](math.radians(20.0)))
    grid = np.linspace(20, 40, 41)
    real = [math.nan if P.parameters_or_none(a) is None else P.linear.dutch_roll(a).real for a in grid]
    found = regime.classify(grid, real, [], [], None, (20, 40))
    assert found["regime"] == "no_dutch_roll" and found["no_dutch_roll_deg"][0][0] == 20.0


def test_regime_and_theory_tables_have_their_columns(builds, pipeline):
    """The headers of the tables the regime and theory steps write, for the default, the subcritical and the
    stable aircraft, and the fifth-order columns agreeing with the summary where both exist."""
    orders = ("paper", *wingrock_theory.ORDERS, *wingrock_theory.RESUMMATION)
    expected = {
        "continuation/R1/orders.csv": [
            "alpha0_deg",
            "beta_amp_continuation",
            "leg",
            *(f"beta_amp_{o}" for o in orders),
            *(f"relative_error_{o}" for o in orders),
            "convergence_radius_beta_amp",
        ],
        "continuation/R1/history_fifth_order.csv": ["t", "beta_fifth_order", "phi_fifth_order", "theta_fifth_order"],
        "continuation/R1/comparison.csv": [
            "alpha0_deg",
            "beta_amp_continuation",
            "beta_amp_analytic",
            "relative_error",
            "stable",
        ],
        "continuation/R1/branch.csv": [
            "alpha0_deg",
            "period",
            "beta_amp",
            "phi_amp",
            "theta_amp",
            "theta_mean",
            "stable",
        ],
        "continuation/R1/cubic_branch.csv": [
            "alpha0_deg",
            "period",
            *(f"{s}_{k}" for k in ("amp", "mean") for s in ("beta", "phi", "theta")),
            "stable",
        ],
        "continuation/R1/cubic_asymmetric.csv": ["phi_mean", "alpha0_deg", "period", "multiplier_max", "stable"],
    }
    multipliers = ["alpha0_deg", *(f"multiplier{i}_{p}" for i in range(1, 7) for p in ("re", "im"))]
    for root in (pipeline / DEFAULT, builds["subcritical_fighter"], builds["stable_fighter"]):
        for path, header in expected.items():
            assert (root / path).read_text().splitlines()[0].split(",") == header, (root, path)
        for path in ("continuation/R1/floquet.csv", "continuation/R1/cubic_floquet.csv"):
            header = (root / path).read_text().splitlines()[0].split(",")
            assert header == (["alpha0_deg"] if root == builds["stable_fighter"] else multipliers), (root, path)
    table = np.genfromtxt(pipeline / DEFAULT / "continuation/R1/orders.csv", delimiter=",", names=True)
    assert np.allclose(
        table["relative_error_fifth_order"],
        table["beta_amp_fifth_order"] / table["beta_amp_continuation"] - 1,
        equal_nan=True,
    )


def test_subcritical_fold_of_cycles_is_predicted(builds):
    """The subcritical test aircraft: the fifth and seventh orders' fold of cycles within 0.3 deg of AUTO's
    (25.43 deg). The cubic has none; the higher truncations have none either, as the cycle at the fold (beta
    amplitude about 0.40 rad) lies past the radius of convergence of the amplitude series (about 0.36 rad)."""
    th = _summary(builds, "subcritical_fighter")["theory"]
    fold = th["fold"]
    assert fold["continuation_deg"] == pytest.approx(25.43, abs=0.01)
    for order in ("fifth_order", "seventh_order"):
        assert abs(fold["difference_deg"][order]) < 0.3, order
    assert fold["predicted_deg"]["third_order"] is None  # the cubic has no fold
    table = np.genfromtxt(builds["subcritical_fighter"] / "continuation/R1/orders.csv", delimiter=",", names=True)
    assert (table["leg"] == 1).any()  # the points past the fold, compared with the stable large cycle


# The statements below are the sentences a reader of the summary gets, written out here as they should read
# (not produced by classify), on scans built so that exactly one regime applies.
GRID = np.linspace(20, 40, 21)
UP30 = [{"alpha0_deg": 30.0, "direction": "up"}]
RESULT_KEYS = {"regime", "statements", "onset_deg", "supercritical", "crossings", "no_dutch_roll_deg"}


def test_classify_supercritical_says_a_stable_cycle_is_born():
    mu_up = [{"alpha0_deg": 30.2, "direction": "up"}]
    found = regime.classify(GRID, GRID - 30.0, UP30, mu_up, -0.5, (20, 40))
    assert set(found) == RESULT_KEYS
    assert found["regime"] == "supercritical" and found["onset_deg"] == 30.0 and found["supercritical"] is True
    assert found["statements"] == [
        "Supercritical Hopf bifurcation at 30.000 deg (p1 = -0.5 < 0): a stable wing-rock limit cycle is born at "
        "the onset and grows with alpha0."
    ]
    assert found["crossings"] == {"eigenvalue": UP30, "mu": mu_up} and found["no_dutch_roll_deg"] == []


def test_classify_subcritical_says_no_stable_wing_rock():
    found = regime.classify(GRID, GRID - 30.0, UP30, UP30, 0.25, (20, 40))
    assert found["regime"] == "subcritical" and found["onset_deg"] == 30.0 and found["supercritical"] is False
    assert found["statements"] == [
        "Subcritical Hopf bifurcation at 30.000 deg (p1 = +0.25 > 0): no stable small limit cycle is born. Above "
        "the onset the motion grows out of the small-amplitude theory; below it an unstable limit cycle bounds the "
        "disturbances that decay: no stable wing rock is predicted."
    ]


def test_classify_several_onsets_lists_every_crossing():
    up_down = [{"alpha0_deg": 25.0, "direction": "up"}, {"alpha0_deg": 35.0, "direction": "down"}]
    found = regime.classify(GRID, np.where((GRID > 25) & (GRID < 35), 0.1, -0.1), up_down, up_down, -1.0, (20, 40))
    assert found["regime"] == "several_onsets" and found["onset_deg"] == 25.0
    assert found["statements"] == [
        "mu changes sign 2 times in [20, 40] deg: 25.000 deg (- to +); 35.000 deg (+ to -). Wing rock sets in and "
        "dies out again; each crossing is a Hopf point of its own."
    ]


def test_classify_no_dutch_roll_names_single_angles_and_ranges():
    real = np.where((GRID == 24.0) | (GRID >= 38.0), np.nan, -0.5)
    found = regime.classify(GRID, list(real), [], [], None, (20, 40))
    assert found["regime"] == "no_dutch_roll" and found["no_dutch_roll_deg"] == [[24.0, 24.0], [38.0, 40.0]]
    assert found["onset_deg"] is None and found["supercritical"] is None
    assert found["statements"] == [
        "The lateral mode is not oscillatory at 24.0 deg, 38.0-40.0 deg (no oscillatory lateral eigenvalue, or "
        "omega1^2 <= 0 in Eq. 8): there is no Dutch roll there, and the theory, which is built on the Dutch-roll "
        "oscillation, does not apply."
    ]


@pytest.mark.parametrize(
    ("real", "state"),
    [
        (0.2, "unstable throughout: the Dutch roll grows at every angle"),
        (-0.2, "stable throughout: the Dutch roll is damped at every angle"),
    ],
)
def test_classify_no_onset_of_a_scan_of_one_sign(real, state):
    """A small positive Re(lambda) (below 1) is unstable, not stable."""
    found = regime.classify(GRID, np.full(GRID.size, real), [], [], None, (20, 40))
    assert found["regime"] == "no_onset" and found["onset_deg"] is None and found["supercritical"] is None
    assert found["statements"] == [
        "No wing-rock onset in the validity range [20, 40] deg: neither mu nor the real part of the Dutch-roll "
        f"eigenvalue changes sign from - to +; the trim is {state}."
    ]


def test_classify_no_onset_of_a_dutch_roll_that_regains_its_damping():
    down = [{"alpha0_deg": 30.0, "direction": "down"}]
    found = regime.classify(GRID, 30.0 - GRID, down, down, None, (20, 40))
    assert found["statements"] == [
        "No wing-rock onset in the validity range [20, 40] deg: neither mu nor the real part of the Dutch-roll "
        "eigenvalue changes sign from - to +; the trim is stable at the highest angles: the Dutch roll changes "
        "stability only from unstable to stable with increasing alpha0."
    ]


def test_runs_and_longest_run():
    """Index ranges of the runs of a flag sequence (a run at the end included), and the grid span of the
    longest (the first of two equal ones)."""
    flags = [True, True, False, True, True, True, False, True]
    assert regime.runs(flags) == [(0, 2), (3, 6), (7, 8)]
    assert regime.runs([False, False]) == [] and regime.runs([True]) == [(0, 1)]
    grid = np.arange(8.0) * 2.0
    assert regime.longest_run(grid, flags) == [6.0, 10.0]
    assert regime.longest_run(grid, [True, True, False, True, True, False, False, False]) == [0.0, 2.0]
    assert regime.longest_run(grid, [False] * 8) is None


@pytest.mark.parametrize(
    ("p1", "expected"),
    [
        (None, ("undecided", None, "the reduction refused there, so p1 is not known")),
        (0.0, ("undecided", None, "p1 = 0 exactly (a degenerate Hopf point, where the fifth order decides)")),
        (-1e-300, ("supercritical", True, None)),
        (1e-300, ("subcritical", False, None)),
    ],
)
def test_an_onset_whose_p1_does_not_decide_is_undecided(p1, expected):
    """An onset at 30 deg with p1 unknown (the reduction refused) or exactly zero: neither super- nor
    subcritical, and the statement says why; the smallest p1 of either sign decides."""
    name, supercritical, why = expected
    grid = np.linspace(20, 40, 21)
    up = [{"alpha0_deg": 30.0, "direction": "up"}]
    found = regime.classify(grid, grid - 30.0, up, up, p1, (20, 40))
    assert (found["regime"], found["supercritical"], found["onset_deg"]) == (name, supercritical, 30.0)
    if why is not None:
        assert found["statements"] == [
            "Hopf bifurcation at 30.000 deg whose criticality the third-order theory does not decide: "
            f"{why}; neither a stable limit cycle nor its absence is predicted."
        ]
    assert name in regime.REGIMES
