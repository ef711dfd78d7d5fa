"""The ensemble of readings: the [candidates] section, the member count, the union's parameter vectors against
each reading's own model, the linear classes and their scan, the members chosen for the nonlinear evaluation and
their rows, the summary of a constructed scan and evaluation, and the consistency verdicts on a small declared
ensemble."""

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


def test_configured_criteria_replace_the_defaults_and_unknown_keys_are_ignored():
    """A configured value takes the place of the default (a number, not 'stated'); the entries left at 'stated'
    still come from the data file; a key the criteria do not know adds nothing."""
    stated = {"onset_deg": 29.23, "stable_deg": 29.1, "wing_rock_deg": 29.4, "limit_cycle_deg": 31.0}
    got = ensemble.criteria({"onset_tolerance_deg": 0.2, "wing_rock_deg": 30, "chunk_classes": 5}, stated)
    assert got == {
        "onset_tolerance_deg": 0.2,
        "onset_deg": 29.23,
        "stable_deg": 29.1,
        "wing_rock_deg": 30.0,
        "limit_cycle_deg": 31.0,
    }


def _fresh(small):
    """The small ensemble built anew in the calling test (the fixture's model reused: no sympy)."""
    _, ens, crit = small
    return ensemble.Ensemble(ens.cands, ens.model), crit


def test_the_linear_classes_of_the_small_ensemble(small):
    """Worked from the four ids' candidates: L1 (a0^3 beta, -a0^3 beta, a0^2 beta, -a0^2 beta; a0 is a parameter,
    so all four are linear and differ) has 4 classes, L2 (beta, betadot) 2, L6 (beta, betadot, none) 3, and N1
    (a0 beta, alpha beta, alpha p, a0 p) 3: alpha beta and alpha p are quadratic in the states, so N1b and N1c
    have the same (empty) linear signature. 4 * 2 * 3 * 3 = 72 classes; the varied linear coefficients are the
    ten linear candidate terms, none of the shared ones and none of the quadratic ones."""
    ens, _ = _fresh(small)
    assert ens.class_counts == [4, 2, 3, 3] and ens.n_classes == 72
    assert [list(c) for c in ens.linear_class] == [[0, 1, 2, 3], [0, 1], [0, 1, 2], [0, 1, 1, 2]]
    sizes = ens.class_sizes()
    assert sizes.sum() == 96 and sorted(set(sizes)) == [1, 2] and (sizes == 2).sum() == 4 * 2 * 3
    assert [ens.model.names[k] for k in ens.linear_terms] == [
        "C_l:a0^3*beta@122",
        "C_l:a0^3*beta@123",
        "C_l:a0^2*beta@124",
        "C_l:a0^2*beta@125",
        "C_l:beta[L2]",
        "C_l:betadot[L2]",
        "C_l:beta[L6]",
        "C_l:betadot[L6]",
        "C_n:a0*beta[N1]",
        "C_n:a0*p[N1]",
    ]


def test_the_class_scan_agrees_with_each_representatives_own_eigenvalues(small):
    """Every one of the 72 classes of an ensemble built in this test, scanned in batches of 16 (the last one
    partial), against the representative's own Dutch-roll eigenvalue (its Jacobian, no linear superposition):
    the onset is a root of Re lambda_DR (negative 1e-6 deg below it, not negative 1e-6 deg above) inside the
    first grid interval where it turns from negative to non-negative, nan where there is none; the crossing
    count is the number of sign changes on the grid; Re lambda_DR at the stable and wing-rock angles is the
    eigenvalue's there; and the linear verdict is the three criteria applied to those numbers. The stable angle
    is moved to 29.25 deg so that both verdicts occur among the classes whose onset lies within the tolerance."""
    ens, crit = _fresh(small)
    crit = {**crit, "stable_deg": 29.25}
    classes = np.arange(ens.n_classes)
    scan = ensemble.scan_classes(ens, classes, crit, batch=16)
    m = ens.model
    P = ens.parameters(ens.class_choices(classes))[:, None, :]

    def re(deg):
        return m.dutch_roll(np.radians(np.asarray(deg, dtype=float)).reshape(len(classes), -1), P).real

    grid = np.linspace(*m.validity, 81)
    r = re(np.broadcast_to(grid, (len(classes), 81)))
    sign = r >= 0
    assert list(scan["crossings"]) == list((sign[:, 1:] != sign[:, :-1]).sum(axis=1))
    up = ~sign[:, :-1] & sign[:, 1:]
    on = scan["onset_deg"]
    assert list(np.isfinite(on)) == list(up.any(axis=1))
    k, f = np.argmax(up, axis=1), np.isfinite(on)
    assert np.all((grid[k[f]] <= on[f]) & (on[f] <= grid[k[f] + 1]))
    below, above = re(np.stack([on - 1e-6, on + 1e-6], axis=1)).T[:, f]
    assert np.all(below < 0) and np.all(above >= 0)
    at = re(np.broadcast_to([crit["stable_deg"], crit["wing_rock_deg"]], (len(classes), 2)))
    np.testing.assert_allclose(scan["re_stable"], at[:, 0], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(scan["re_wing_rock"], at[:, 1], rtol=1e-9, atol=1e-12)
    within = np.abs(on - crit["onset_deg"]) <= crit["onset_tolerance_deg"]
    verdict = within & (at[:, 0] < 0) & (at[:, 1] > 0)
    assert list(scan["linear_consistent"]) == list(verdict)
    assert 0 < verdict.sum() < within.sum()


def test_the_members_to_evaluate_are_the_passing_classes_the_readings_and_the_one_at_a_time_variants(small):
    """On the small ensemble (counts 4, 2, 3, 4; member = 24 L1 + 12 L2 + 4 L6 + N1; linear classes in the
    mixed radix 4, 2, 3, 3 of (L1, L2, L6, class of N1), N1b and N1c sharing N1's class 1): two scan chunks, the
    classes 7 = (0, 0, 2, 1) and 40 = (2, 0, 1, 1) passing and 5 = (0, 0, 1, 2) not. Class 7 holds members 9 and
    10, class 40 members 53 and 54, class 5 member 7, which must not appear. R1 is member 0, R2 member 41; the
    one-at-a-time variants of R1 are 24, 48, 72 (L1), 12 (L2), 4, 8 (L6) and 1, 2, 3 (N1)."""
    ens = ensemble.Ensemble(small[1].cands)  # no model: the member bookkeeping needs none
    scans = [
        {"class": np.array([5, 40]), "linear_consistent": np.array([False, True])},
        {"class": np.array([7]), "linear_consistent": np.array([True])},
    ]
    got = ensemble.members_to_evaluate(ens, scans, "R1")
    assert list(got) == [0, 1, 2, 3, 4, 8, 9, 10, 12, 24, 41, 48, 53, 54, 72]
    assert sorted(ens.members(ens.class_members(40))) == [53, 54]


def test_a_members_aircraft_is_a_copy_named_after_the_member(small):
    """The member's aircraft carries R2's coefficients (L1b's -0.79 on its own line, zero on L1a's) and is named
    'member 41'; the union it is made from keeps every coefficient it had (a simulation of one member must not
    change the next one's starting point)."""
    ens, _ = _fresh(small)
    union = ens.cands.union
    before = {m: [t.coefficient for t in ts] for m, ts in union.moments.items()}
    ac = ensemble.member_aircraft(ens, 41)
    assert ac.reading == "member 41"
    assert {m: [t.coefficient for t in ts] for m, ts in union.moments.items()} == before
    by_line = {t.line: t.coefficient for t in ac.moments["C_l"]}
    assert by_line[123] == -0.79 and by_line[122] == 0.0 and by_line[128] == -0.08 and by_line[127] == 0.0


def test_a_simulated_members_record_names_the_member_and_the_angle(small):
    """One second of R2's member at 30.5 deg: the record says which member and angle it is, next to the
    simulation's own fields (it reached the end time)."""
    from wingrock.numerics import responses

    _, ens, _ = small
    settings = responses.Settings.from_config(
        {"t_end_s": 1.0, "rtol": 1e-8, "atol": 1e-10, "dt_s": 0.01, "window_s": 0.5, "store_every": 2}
    )
    got = ensemble.simulate_member(ens, np.int64(41), 30.5, settings, {"beta": 0.05, "phi": 0.0, "theta": 0.0})
    assert got["member"] == 41 and type(got["member"]) is int
    assert got["alpha0_deg"] == 30.5
    assert got["status"] == "ok" and got["t_stop"] == pytest.approx(1.0)


def _row(member, consistent, onset, p1, beta, phi, theta):
    keys = ("onset_deg", "p1", "beta_amp", "phi_amp", "theta_mean")
    return {"member": member, "consistent": consistent, **dict(zip(keys, (onset, p1, beta, phi, theta)))}


def test_the_summary_of_a_constructed_scan_and_evaluation(tmp_path):
    """A three-id ensemble (L8 with one candidate, L9 with two, N1 with four: 8 members, member = 4 L9 + N1;
    R1 is member 0, R2 member 1) with hand-made evaluations of members 0 to 5 (consistent: 0, 1, 4, 5) and a
    hand-made scan of four classes (sizes 3, 2, 2, 1; onsets 29, 29.25, none, 31; the first two linearly
    consistent, given as the 0/1 column of the scan tables) against the criteria onset 29 +- 0.25 deg, the tolerance exact in binary, so that 29.25 lies
    on its closed edge. Worked by hand: 5 members with the onset within the tolerance, 5 linearly consistent,
    2 without onset; spreads over the consistent members (onset 28.75 / 29.05 / 29.25 of 4, the beta amplitude
    of 3, the pitch offset of 1); the one-at-a-time ranges of L9 (members 0 and 4) and N1 (members 0 to 3),
    L8 having nothing to vary; the variance shares of the onset over the consistent members (total sum of
    squares 0.1325, between L9's groups 0.04, between N1's 0.09, L8's 0) and of the beta amplitude (0.02 in
    all, L9 0.015, N1 0); where the two rankings differ (beta: N1 by range, L9 by share); and the extremes of
    the beta amplitude. The same with every member marked inconsistent: the scan's counts stay, the rest is empty."""
    path = tmp_path / "three.txt"
    path.write_text(shrink(("L8", "L9", "N1")), encoding="utf-8")
    ens = ensemble.Ensemble(aircraft.candidates(path))
    rows = [
        _row(0, True, 29.0, -1.0, 0.1, 0.2, 0.01),
        _row(1, True, 29.25, -2.0, None, None, None),
        _row(2, False, None, None, None, None, None),
        _row(3, False, 31.0, -4.0, 0.5, 0.6, None),
        _row(4, True, 28.75, -3.0, 0.3, 0.1, None),
        _row(5, True, 29.1, -0.5, 0.2, 0.3, None),
    ]
    scan = {
        "size": [3, 2, 2, 1],
        "onset_deg": np.array([29.0, 29.25, np.nan, 31.0]),
        "linear_consistent": [1, 1, 0, 0],  # as the scan tables hold it
    }
    crit = {"onset_tolerance_deg": 0.25, "onset_deg": 29.0, "stable_deg": 28.5, "wing_rock_deg": 29.5}
    s = ensemble.summarise(ens, scan, rows, "R1", ["R1", "R2"], crit)
    assert (s["source"], s["ids"], s["candidates"]) == (str(path), ["L8", "L9", "N1"], {"L8": 1, "L9": 2, "N1": 4})
    assert (s["members"], s["linear_classes"], s["default_reading"]) == (8, 3, "R1")
    assert s["results"] == ensemble.RESULTS and s["criteria"] == crit
    counts = {
        k: s[k]
        for k in (
            "members_with_onset_within_tolerance",
            "linear_consistent_members",
            "evaluated_members",
            "consistent_members",
            "members_without_onset",
            "consistent_without_cycle_at_limit_cycle_angle",
        )
    }
    assert counts == {
        "members_with_onset_within_tolerance": 5,
        "linear_consistent_members": 5,
        "evaluated_members": 6,
        "consistent_members": 4,
        "members_without_onset": 2,
        "consistent_without_cycle_at_limit_cycle_angle": 1,
    }
    sp = s["spreads"]
    assert sp["onset_deg"] == {"min": 28.75, "median": pytest.approx(29.05, abs=1e-12), "max": 29.25, "count": 4}
    assert sp["p1"] == {"min": -3.0, "median": -1.5, "max": -0.5, "count": 4}
    assert sp["beta_amp"] == {"min": 0.1, "median": 0.2, "max": 0.3, "count": 3}
    assert sp["theta_mean"] == {"min": 0.01, "median": 0.01, "max": 0.01, "count": 1}
    oat = s["one_at_a_time"]
    assert set(oat) == {"L9", "N1"}
    assert oat["L9"]["onset_deg"] == {"range": 0.25, "missing": 0, "values": {"L9a": 29.0, "L9b": 28.75}}
    assert oat["L9"]["theta_mean"] == {"range": None, "missing": 1, "values": {"L9a": 0.01, "L9b": None}}
    assert oat["L9"]["consistent"] == ["L9a", "L9b"]
    assert oat["N1"]["p1"] == {
        "range": 3.0,
        "missing": 1,
        "values": {"N1a": -1.0, "N1b": -2.0, "N1c": None, "N1d": -4.0},
    }
    assert oat["N1"]["beta_amp"]["range"] == pytest.approx(0.4, rel=1e-12) and oat["N1"]["beta_amp"]["missing"] == 2
    assert oat["N1"]["consistent"] == ["N1a", "N1b"]
    onset = s["variance_shares"]["onset_deg"]
    assert onset["L8"] == 0.0
    assert onset["L9"] == pytest.approx(0.04 / 0.1325, rel=1e-9) and onset["N1"] == pytest.approx(
        0.09 / 0.1325, rel=1e-9
    )
    beta = s["variance_shares"]["beta_amp"]
    assert (
        beta["L8"] == 0.0 and beta["L9"] == pytest.approx(0.75, rel=1e-9) and beta["N1"] == pytest.approx(0, abs=1e-12)
    )
    assert s["variance_shares"]["theta_mean"] == {"L8": None, "L9": None, "N1": None}
    most = s["most_influential"]
    assert most["onset_deg"] == {
        "one_at_a_time": "N1",
        "one_at_a_time_range": 2.0,
        "variance_share": "N1",
        "share": pytest.approx(0.09 / 0.1325, rel=1e-9),
    }
    assert most["beta_amp"]["one_at_a_time"] == "N1" and most["beta_amp"]["variance_share"] == "L9"
    assert most["beta_amp"]["one_at_a_time_range"] == pytest.approx(0.4, rel=1e-12)
    # the pitch offset is known for member 0 alone among the one-at-a-time members: nothing to rank
    assert most["theta_mean"] == dict.fromkeys(("one_at_a_time", "one_at_a_time_range", "variance_share", "share"))
    assert s["readings"] == {"R1": rows[0], "R2": rows[1]}
    assert s["extremes"] == {"smallest_beta_amp": rows[0], "largest_beta_amp": rows[4]}
    # with no consistent member: no spreads, no shares, no extremes, and the scan's counts unchanged
    none = ensemble.summarise(ens, scan, [{**r, "consistent": False} for r in rows], "R1", ["R1"], crit)
    assert none["consistent_members"] == 0 and none["members_with_onset_within_tolerance"] == 5
    assert none["spreads"] == dict.fromkeys(ensemble.RESULTS) and none["extremes"] == {}
    assert all(v == {"L8": None, "L9": None, "N1": None} for v in none["variance_shares"].values())
    assert none["one_at_a_time"]["N1"]["consistent"] == []


def test_each_members_row_reports_its_own_eigenvalues_cycles_verdicts_and_progress(small):
    """Twelve members (0 to 11) at the stated angles, with a recorded progress callback (one call per member:
    fewer than twenty members, one a step), then two variations of the criteria on R1:

    * every row has exactly the documented fields; R1's (member 0) is consistent, stable, within the tolerance,
      supercritical and unrefused; each row's stability is the sign of its Re lambda_DR at the stable angle,
      and that value is the linear scan's for the member's class (a second, independent route), with members of
      both signs among the twelve;
    * with the wing-rock angle at the limit-cycle angle (31 deg), the cycle measured there by the member's own
      fifth-order reduction is the one :func:`wingrock.model.parametric.evaluate` reports (the beta amplitude);
      and with the stable angle at 29.25 deg, above R1's onset (29.237 deg), R1 is no longer stable, so not
      consistent although its onset and wing rock pass;
    * at 80 deg R1 has no Dutch roll: the row says so (the reduction's refusal), and claims no wing rock."""
    _, ens, crit = small
    calls = []
    rows = ensemble.evaluate_members(ens, ens.choices(np.arange(12)), crit, progress=lambda *a: calls.append(a))
    assert calls == [("member %d of %d", n + 1, 12) for n in range(12)]
    fields = {"member", "labels", "regime", *ensemble.RESULTS, "re_stable", "re_wing_rock", "wing_rock_beta_amp"}
    fields |= {"stable", "wing_rock", "onset_within", "consistent", "refused"}
    assert all(set(r) == fields for r in rows) and [r["member"] for r in rows] == list(range(12))
    r1 = rows[0]
    assert r1["labels"] == "L1a L2a L6a N1a" and r1["regime"] == "supercritical" and r1["refused"] is None
    assert r1["consistent"] and r1["stable"] and r1["onset_within"] and r1["wing_rock"]
    classes = ens.class_of(ens.choices(np.arange(12)))
    scan = ensemble.scan_classes(ens, classes, crit)
    np.testing.assert_allclose([r["re_stable"] for r in rows], scan["re_stable"], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose([r["re_wing_rock"] for r in rows], scan["re_wing_rock"], rtol=1e-9, atol=1e-12)
    assert [r["stable"] for r in rows] == [bool(v < 0) for v in scan["re_stable"]]
    assert 0 < sum(r["stable"] for r in rows) < 12

    at31 = {**crit, "wing_rock_deg": crit["limit_cycle_deg"], "stable_deg": 29.25}
    (r1,) = ensemble.evaluate_members(ens, ens.reading("R1"), at31)
    assert r1["wing_rock_beta_amp"] == pytest.approx(r1["beta_amp"], rel=1e-9) and r1["beta_amp"] > 0.1
    assert r1["wing_rock"] and r1["onset_within"] and r1["re_stable"] > 0
    assert not r1["stable"] and not r1["consistent"]

    (far,) = ensemble.evaluate_members(ens, ens.reading("R1"), {**crit, "wing_rock_deg": 80.0})
    assert "no Dutch roll at 80 deg" in far["refused"]
    assert far["wing_rock_beta_amp"] is None and not far["wing_rock"] and not far["consistent"]


def test_the_linear_filter_keeps_an_onset_on_the_edge_of_the_tolerance(small):
    """The scan's onset is refined to 1e-8 deg, the exact evaluation's to 1e-10 deg: a class whose onset lies on
    the edge of the tolerance must pass the linear filter so that the exact evaluation decides, and one 1e-5 deg
    beyond the edge must not. R1's class (damped at the stable angle, undamped at the wing-rock angle) with the
    stated onset put at its onset plus the tolerance, and then 1e-5 deg further. The crossing counts are
    integers (the scan tables hold counts)."""
    _, ens, crit = small
    cls = ens.class_of(ens.reading("R1")[None])
    onset = ensemble.scan_classes(ens, cls, crit)["onset_deg"][0]
    tol = crit["onset_tolerance_deg"]
    edge = ensemble.scan_classes(ens, cls, {**crit, "onset_deg": onset + tol})
    beyond = ensemble.scan_classes(ens, cls, {**crit, "onset_deg": onset + tol + 1e-5})
    assert list(edge["linear_consistent"]) == [True] and list(beyond["linear_consistent"]) == [False]
    assert np.issubdtype(edge["crossings"].dtype, np.integer) and list(edge["crossings"]) == [1]


def test_variance_shares_need_two_values_and_two_suffice():
    """Two members differing in A only (y = 1 and 3): A explains all of the variance, B none; one member (or
    one with a value) leaves nothing to share."""
    choices = np.array([[0, 0], [1, 0]])
    ens = type("E", (), {"ids": ["A", "B"], "choices": lambda self, members: choices[members]})()
    rows = [{"member": 0, "p1": 1.0}, {"member": 1, "p1": 3.0}]
    assert ensemble.variance_shares(ens, rows, "p1") == {"A": 1.0, "B": 0.0}
    assert ensemble.variance_shares(ens, [rows[0], {"member": 1, "p1": None}], "p1") == {"A": None, "B": None}


def test_undamped_without_a_stable_cycle_is_not_wing_rock():
    """The paper's R2 has no stable fifth-order cycle at 31 deg although its Dutch roll is undamped there: with
    the wing-rock angle put at 31 deg its row reports Re lambda_DR > 0, no cycle, and no wing rock."""
    c = aircraft.candidates(PAPER)
    ens = ensemble.Ensemble(c, parametric.ParametricModel.derive(c.union))
    crit = {**ensemble.criteria({}, aircraft.parse(PAPER).stated), "wing_rock_deg": 31.0}
    (r2,) = ensemble.evaluate_members(ens, ens.reading("R2"), crit)
    assert r2["re_wing_rock"] > 0 and r2["wing_rock_beta_amp"] is None
    assert not r2["wing_rock"] and not r2["consistent"]


def test_the_scan_finds_onsets_up_to_the_end_of_the_validity_range(tmp_path):
    """An ensemble of the roll-damping ids L3, L4 and L5 (96 classes, most without an onset in the validity
    range): the scan's onsets are parametric.onsets' first up-crossings of each representative, nan where it
    has none, including one class whose onset lies in the last grid interval, (39.75, 40] deg, where the
    bracket's upper end is the validity range's end."""
    path = tmp_path / "damping.txt"
    path.write_text(shrink(("L3", "L4", "L5")), encoding="utf-8")
    c = aircraft.candidates(path)
    ens = ensemble.Ensemble(c, parametric.ParametricModel.derive(c.union))
    crit = ensemble.criteria({}, aircraft.parse(path).stated)
    scan = ensemble.scan_classes(ens, np.arange(ens.n_classes), crit)
    # the classes with an onset, and as many without (the exact scan is the expensive part)
    none = np.flatnonzero(np.isnan(scan["onset_deg"]))
    some = np.flatnonzero(np.isfinite(scan["onset_deg"]))
    assert len(none) > ens.n_classes / 2
    classes = np.concatenate([some, none[:: len(none) // len(some)][: len(some)]])
    exact = parametric.onsets(ens.model, ens.parameters(ens.class_choices(classes)))
    first = np.array([next((c["alpha0_deg"] for c in e.crossings if c["direction"] == "up"), np.nan) for e in exact])
    np.testing.assert_allclose(scan["onset_deg"][classes], first, rtol=0, atol=1e-6)
    assert list(scan["crossings"][classes]) == [len(e.crossings) for e in exact]
    assert (first > 39.75).sum() == 1
