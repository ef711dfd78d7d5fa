"""The ensemble of readings: the [candidates] section, the member count, the union's parameter vectors against
each reading's own model, the linear classes, and the consistency verdicts on a small declared ensemble."""

import json
import math
from pathlib import Path

import numpy as np
import pytest
from ensemble_helpers import shrink

from wingrock.inputs import aircraft
from wingrock.model import parametric
from wingrock.studies import ensemble

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "data" / "generic_fighter.txt"
BEFORE = json.loads((ROOT / "tests" / "data" / "readings_terms.json").read_text(encoding="utf-8"))
SMALL_IDS = ("L1", "L2", "L6", "N1")


def _terms(ac):
    return {m: [[t.coefficient, t.monomial, t.id, t.raw] for t in ts] for m, ts in ac.moments.items()}


@pytest.mark.parametrize("reading", ["R1", "R2"])
def test_readings_parse_to_their_recorded_terms(reading):
    """R1 and R2, each picked out of the [candidates] section, parse to the terms, term names and uncertain
    numbers recorded in tests/data/readings_terms.json."""
    ac = aircraft.parse(PAPER, reading)
    assert _terms(ac) == BEFORE[reading]
    assert ac.term_names() == BEFORE[f"{reading}_names"]
    assert sorted(ac.uncertainty) == BEFORE[f"{reading}_uncertainty"]


def test_member_count_is_the_product_of_the_declared_candidate_counts():
    text = PAPER.read_text(encoding="utf-8")
    section = text.split("\n[candidates]\n")[1].split("\n[C_l]\n")[0]
    declared = [
        line.split()[0]
        for line in section.splitlines()
        if line.strip() and not line.startswith("#") and "=" not in line
    ]
    counts = {i: declared.count(i) for i in dict.fromkeys(declared)}
    c = aircraft.candidates(PAPER)
    assert dict(zip(c.ids, c.counts)) == counts
    assert c.size == int(np.prod(list(counts.values()))) == 1179648
    compact = c.compact()
    assert [len(compact[i]) for i in c.ids] == c.counts
    assert compact["L6"][2] == []  # "none" is a candidate without terms
    assert ("C_l", 0.79, "a0^3*beta") in compact["L1"][0]


def test_a_file_without_candidates_has_no_ensemble():
    assert aircraft.candidates(ROOT / "tests" / "data" / "supercritical_fighter.txt") is None


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    path = tmp_path_factory.mktemp("ensemble") / "small.txt"
    path.write_text(shrink(SMALL_IDS), encoding="utf-8")
    c = aircraft.candidates(path)
    ens = ensemble.Ensemble(c, parametric.ParametricModel.derive(c.union))
    return path, ens, ensemble.criteria({}, aircraft.parse(path).stated)


def test_a_member_is_its_reading_through_the_union(small):
    path, ens, crit = small
    assert ens.size == 4 * 2 * 3 * 4
    ch = ens.reading("R2")
    own = parametric.ParametricModel.derive(aircraft.parse(path, "R2"))
    ref = parametric.evaluate(own, limit_cycle_deg=crit["limit_cycle_deg"])
    got = ensemble.evaluate_members(ens, ch, crit)[0]
    assert got["onset_deg"] == pytest.approx(ref.onset_deg, abs=1e-9)
    assert got["p1"] == pytest.approx(ref.p1, rel=1e-8)
    assert got["labels"] == "L1b L2b L6b N1b"


def test_the_vectorised_scan_gives_each_class_its_onset(small):
    _, ens, crit = small
    classes = np.arange(ens.n_classes)
    scan = ensemble.scan_classes(ens, classes, crit, batch=7)
    for cls in (0, 5, ens.n_classes - 1):
        P = ens.parameters(ens.class_choices([cls]))[0]
        exact = ensemble.parametric.onsets(ens.model, P)
        first = next((c["alpha0_deg"] for c in exact.crossings if c["direction"] == "up"), np.nan)
        assert scan["onset_deg"][cls] == pytest.approx(first, abs=1e-6, nan_ok=True)
    # every member of a class has the same linear terms
    members = ens.class_members(3)
    P = ens.parameters(members)
    assert np.ptp(P[:, ens.linear_terms], axis=0).max() == 0
    assert ens.class_sizes().sum() == ens.size


def test_r1_is_consistent_and_a_mutated_member_is_not(small):
    _, ens, crit = small
    r1 = ens.reading("R1")
    assert ensemble.evaluate_members(ens, r1, crit)[0]["consistent"]
    # the betadot reading of L2 moves the onset to about 33 deg: it breaks the stated onset
    mutated = r1.copy()
    mutated[ens.ids.index("L2")] = 1
    row = ensemble.evaluate_members(ens, mutated, crit)[0]
    assert not row["consistent"] and not row["onset_within"]
    # and a stated wing-rock angle below the onset is not met by R1
    row = ensemble.evaluate_members(ens, r1, {**crit, "wing_rock_deg": 29.0})[0]
    assert not row["consistent"] and not row["wing_rock"]


def test_summary_counts_and_influences(small):
    _, ens, crit = small
    classes = np.arange(ens.n_classes)
    scan = ensemble.scan_classes(ens, classes, crit)
    scan.update({"class": classes, "size": ens.class_sizes()})
    members = ensemble.members_to_evaluate(ens, [scan], "R1")
    rows = ensemble.evaluate_members(ens, ens.choices(members), crit)
    s = ensemble.summarise(ens, scan, rows, "R1", ["R1", "R2"], crit)
    assert s["members"] == 96
    assert s["readings"]["R1"]["consistent"]
    consistent = [r for r in rows if r["consistent"]]
    assert s["consistent_members"] == len(consistent) >= 1
    # every consistent member passed the linear filter, and the filter is exact for the linear criteria
    assert s["linear_consistent_members"] >= s["consistent_members"]
    assert set(s["one_at_a_time"]) == set(SMALL_IDS)
    assert set(s["variance_shares"]) == set(ensemble.RESULTS)
    assert all(set(shares) == set(SMALL_IDS) for shares in s["variance_shares"].values())


def test_variance_shares_are_the_correlation_ratios_of_unequal_groups():
    """Six members of two ids: y = 4, 6 where A is 0 and 1, 3, 1, 3 where A is 1 (groups of two and four), B
    alternating. Mean 3, total sum of squares 18; between A's groups 2 (5 - 3)^2 + 4 (2 - 3)^2 = 12, so eta^2 =
    2/3; between B's (means 2 and 4, three members each) 6, so 1/3. A member without a value is left out."""
    choices = np.array([[0, 0], [0, 1], [1, 0], [1, 1], [1, 0], [1, 1], [0, 0]])
    ens = type("E", (), {"ids": ["A", "B"], "choices": lambda self, members: choices[members]})()
    y = [4.0, 6.0, 1.0, 3.0, 1.0, 3.0, None]
    rows = [{"member": m, "onset_deg": v} for m, v in enumerate(y)]
    shares = ensemble.variance_shares(ens, rows, "onset_deg")
    assert shares["A"] == pytest.approx(2 / 3, rel=1e-12) and shares["B"] == pytest.approx(1 / 3, rel=1e-12)
    flat = [{"member": m, "onset_deg": 1.0} for m in range(6)]
    assert ensemble.variance_shares(ens, flat, "onset_deg") == {"A": None, "B": None}


def test_criteria_take_the_stated_values_and_say_what_is_missing():
    assert (
        ensemble.criteria({}, {"onset_deg": 29.23, "stable_deg": 29.1, "wing_rock_deg": 29.4, "limit_cycle_deg": 31.0})[
            "onset_tolerance_deg"
        ]
        == 0.05
    )
    with pytest.raises(ValueError, match="stable_deg"):
        ensemble.criteria({}, {"onset_deg": 29.23})


def test_the_papers_named_readings_are_consistent_members():
    c = aircraft.candidates(PAPER)
    ens = ensemble.Ensemble(c, parametric.ParametricModel.derive(c.union))
    crit = ensemble.criteria({}, aircraft.parse(PAPER).stated)
    rows = ensemble.evaluate_members(ens, np.stack([ens.reading("R1"), ens.reading("R2")]), crit)
    assert [r["consistent"] for r in rows] == [True, True]
    assert rows[0]["onset_deg"] == pytest.approx(29.2373, abs=1e-4)
    # R2 has no stable fifth-order cycle at 31 deg: reported, not dropped
    assert rows[1]["beta_amp"] is None
    # R1 lies in its own linear class, whose members share one linearisation: the class's representative has
    # R1's Jacobian (and so its onset), at an angle either side of the onset
    r1 = ens.reading("R1")
    cls = ens.class_of(r1[None])
    assert any(np.array_equal(m, r1) for m in ens.class_members(int(cls[0])))
    P = ens.parameters(np.stack([r1, ens.class_choices(cls)[0]]))
    for alpha0 in (25.0, 33.0):
        J = ens.model.jacobian(math.radians(alpha0), P)
        np.testing.assert_allclose(J[1], J[0], rtol=1e-13, atol=1e-13 * np.abs(J[0]).max())


def test_a_members_aircraft_has_its_readings_full_model(small):
    # the symbolic model the extremes are simulated with: the union's terms with the member's coefficients (zero
    # for the candidates it does not pick) is the same vector field as the named reading's own
    from wingrock.model import eom

    path, ens, _ = small
    member = int(ens.members(ens.reading("R2")[None])[0])
    own = eom.full_model(aircraft.parse(path, "R2"))
    via = eom.full_model(ensemble.member_aircraft(ens, member))
    rng = np.random.default_rng(2)
    for _ in range(3):
        point = {s: v for s, v in zip((*eom.Y, eom.a0), [*rng.uniform(-0.2, 0.2, 6), 0.52])}
        a, b = (np.array([float(e.evalf(subs=point)) for e in f]) for f in (own, via))
        np.testing.assert_allclose(b, a, rtol=1e-12, atol=1e-12 * np.abs(a).max())


def test_a_simulated_member_is_the_pipelines_simulation_of_its_reading(small):
    # the paper's R1 through the union of a small ensemble, simulated at 31 deg for 100 s, against the cubic-free
    # full-model simulation of the reading itself (wingrock.numerics.responses.simulate_models' settings)
    from wingrock.model import eom
    from wingrock.numerics import codegen, compiled, responses, simulate

    path, ens, _ = small
    settings = responses.Settings.from_config(
        {"t_end_s": 100.0, "rtol": 1e-10, "atol": 1e-12, "dt_s": 0.01, "window_s": 20.0, "store_every": 2}
    )
    attitude = {"beta": 0.058, "phi": 0.1, "theta": 0.03}
    member = int(ens.members(ens.reading("R1")[None])[0])
    got = ensemble.simulate_member(ens, member, 31.0, settings, attitude)
    ac = aircraft.parse(path, "R1")
    field = codegen.compile_rhs(
        eom.Y, eom.as_floats(eom.full_model(ac)), (eom.a0,), cache_dir=codegen.default_cache_dir()
    )
    y0, _ = compiled.initial_states(float(eom.Constants.of(ac).gV), 31.0, attitude)
    sim = simulate.simulate(
        field, y0, 100.0, params=[np.radians(31.0)], rtol=1e-10, atol=1e-12, dt=0.01, validity=responses.VALIDITY
    )
    expected = responses.measure(sim.t, sim["beta"], sim["phi"], sim["theta"], 20.0)
    assert got["status"] == sim.status
    assert got["beta_amp"] == pytest.approx(expected["beta_amp"], rel=1e-9)
    assert got["theta_mean"] == pytest.approx(expected["theta_mean"], rel=1e-9)


@pytest.mark.parametrize("stable_deg", [None, 29.25])
def test_the_class_scans_counts_are_those_of_every_member_evaluated_one_by_one(small, stable_deg):
    """The summary's counts come from one scan per linear class; evaluating all 96 members one by one must give
    the same: the members whose onset lies within the tolerance, the linearly consistent ones (that onset,
    damped at the stable angle, undamped at the wing-rock angle) and those without an onset. With the stable
    angle moved to 29.25 deg, above the onsets of two members within the tolerance, the stability test at the
    stable angle decides for members the onset criterion alone would pass."""
    _, ens, crit = small
    crit = crit if stable_deg is None else {**crit, "stable_deg": stable_deg}
    classes = np.arange(ens.n_classes)
    scan = ensemble.scan_classes(ens, classes, crit)
    scan.update({"class": classes, "size": ens.class_sizes()})
    rows = ensemble.evaluate_members(ens, ens.choices(np.arange(ens.size)), crit)
    s = ensemble.summarise(ens, scan, rows, "R1", ["R1", "R2"], crit)
    within = [r for r in rows if r["onset_within"]]
    assert s["members_with_onset_within_tolerance"] == len(within)
    linear = [r for r in within if r["re_stable"] < 0 and r["re_wing_rock"] > 0]
    assert s["linear_consistent_members"] == len(linear)
    assert s["members_without_onset"] == sum(r["onset_deg"] is None for r in rows)
    assert s["consistent_members"] == sum(r["consistent"] for r in rows)
    if stable_deg is not None:
        assert len(linear) < len(within)  # the stable angle removes some members the onset alone keeps
    # the most influential id of each result is the one with the largest share and the largest one-at-a-time range
    for k in ensemble.RESULTS:
        shares = {i: v for i, v in s["variance_shares"][k].items() if v is not None}
        ranges = {i: e[k]["range"] for i, e in s["one_at_a_time"].items() if e[k]["range"] is not None}
        most = s["most_influential"][k]
        if shares:  # ties may go either way: the id named has the largest value
            assert shares[most["variance_share"]] == max(shares.values()) == most["share"], k
        if ranges:
            assert ranges[most["one_at_a_time"]] == max(ranges.values()) == most["one_at_a_time_range"], k
            assert min(ranges.values()) < max(ranges.values())  # the ids do differ here
