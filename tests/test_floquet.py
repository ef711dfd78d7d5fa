"""The classifier of cycle bifurcations (wingrock.numerics.floquet) on constructed multipliers with known crossings,
the shooting of wingrock.numerics.shooting on a system with a known pitchfork of cycles, and the default build's
cycle bifurcations against the cubic model's simulation at the limit-cycle angle."""

import json
import math

import numpy as np
import pytest
from builds import DEFAULT

from wingrock.numerics import floquet, responses, shooting

#: 41 orbits from 30 to 34 deg, 0.1 deg apart.
ALPHA = np.linspace(30.0, 34.0, 41)


def branch(*columns, alpha=ALPHA):
    """Multipliers (orbits, n): the trivial 1 first, then the given columns (arrays or functions of alpha)."""
    cols = [np.ones(len(alpha))] + [np.asarray(c(alpha) if callable(c) else c, dtype=complex) for c in columns]
    return np.column_stack(cols)


def test_real_multiplier_through_plus_one_is_a_pitchfork_on_a_symmetric_branch():
    # mu = 1 + 0.05 (alpha - 31.23): through +1 at 31.23 deg, exactly (linear in alpha)
    m = branch(lambda a: 1 + 0.05 * (a - 31.23), lambda a: 0.5 + 0 * a, lambda a: -0.3 + 0 * a)
    found = floquet.classify(ALPHA, m, symmetric=np.ones(len(ALPHA), bool))
    assert len(found) == 1
    (b,) = found
    assert b.kind == "pitchfork" and b.stable_before
    assert b.alpha0_deg == pytest.approx(31.23, abs=1e-12)
    assert b.multiplier == pytest.approx(1.0, abs=1e-12)
    assert ALPHA[b.orbit] <= 31.23 <= ALPHA[b.orbit + 1]
    # without the symmetry it is a branch point of unknown kind
    assert floquet.classify(ALPHA, m)[0].kind == "branch_point"


def test_plus_one_where_alpha_turns_back_is_a_fold():
    # the branch goes up to 32 deg and back; along the arclength s the multiplier is 1 + 0.1 s with s = 0 at the
    # turn, where alpha0 = 32 - s^2
    s = np.linspace(-1.0, 1.0, 41)
    alpha = 32.0 - s**2
    m = branch(1 + 0.1 * s, 0.2 + 0 * s, alpha=alpha)
    (b,) = floquet.classify(alpha, m, symmetric=np.ones(len(s), bool))
    assert b.kind == "fold"
    assert b.alpha0_deg == pytest.approx(32.0, abs=0.05**2 + 1e-12)  # the turn lies inside the step s = 0 .. 0.05
    # AUTO's label alone makes it a fold as well
    up = np.linspace(30, 32, 41)
    labels = np.array([""] * 41, dtype=object)
    labels[20] = "LP"
    (b,) = floquet.classify(up, branch(1 + 0.1 * s, 0.2 + 0 * s, alpha=up), point_type=labels)
    assert b.kind == "fold"


def test_minus_one_is_a_period_doubling():
    m = branch(lambda a: -1 - 0.2 * (a - 32.55), lambda a: 0.1 + 0 * a)
    (b,) = floquet.classify(ALPHA, m)
    assert b.kind == "period_doubling"
    assert b.alpha0_deg == pytest.approx(32.55, abs=1e-12) and b.multiplier == pytest.approx(-1.0, abs=1e-12)


def test_complex_pair_through_the_circle_is_a_torus_reported_once():
    # r(alpha) = 1 + 0.1 (alpha - 33.05) at the angle 0.7 rad: |mu| = 1 at 33.05 deg, exactly
    r = 1 + 0.1 * (ALPHA - 33.05)
    pair = r * np.exp(0.7j)
    m = branch(pair, np.conj(pair), 0.3 + 0 * ALPHA)
    (b,) = floquet.classify(ALPHA, m)
    assert b.kind == "torus"
    assert b.alpha0_deg == pytest.approx(33.05, abs=1e-12)
    assert b.multiplier == pytest.approx(np.exp(0.7j), abs=1e-12)
    assert b.to_dict()["argument_deg"] == pytest.approx(math.degrees(0.7))


def test_the_trivial_multiplier_is_found_where_another_passes_through_one_beside_it():
    # the crossing multiplier is the one closest to 1 at the crossing orbit, and the multiplier born at a Hopf
    # point starts at 1 as well: neither is taken for the trivial one, in whichever column AUTO puts it
    crossing = 1 + 0.05 * (ALPHA - 31.0)  # exactly 1 at the orbit of 31 deg
    hopf = 1 - 0.2 * (ALPHA - 30.0)
    m = branch(crossing, hopf)
    rng = np.random.default_rng(3)
    shuffled = np.array([row[rng.permutation(3)] for row in m])
    ordered, trivial = floquet.tracks(shuffled)
    np.testing.assert_allclose(ordered[:, trivial], 1.0)
    found = floquet.classify(ALPHA, shuffled, symmetric=np.ones(len(ALPHA), bool))
    assert [(b.kind, round(b.alpha0_deg, 12)) for b in found] == [("pitchfork", 31.0)]


def test_a_multiplier_that_touches_the_circle_within_the_dead_band_crosses_nothing():
    # near a Hopf point: the multiplier born there is 1 - 1e-8 and flickers to 1 + 1e-8
    m = branch(1 + 1e-8 * np.cos(np.arange(41.0)), 0.4 + 0 * ALPHA)
    assert floquet.classify(ALPHA, m) == []
    text = floquet.stability_statement(ALPHA, m, [])
    assert text.startswith("every nontrivial Floquet multiplier stays inside the unit circle over [30.000, 34.000] deg")


def test_critical_rate_is_log_modulus_over_period():
    m = branch(lambda a: 1 + 0.05 * (a - 31.0), lambda a: 0.5 + 0 * a)
    period = 0.6 + 0 * ALPHA
    rate = floquet.critical_rate(ALPHA, m, period, 32.0)
    assert rate["multiplier"] == pytest.approx([1.05, 0.0]) and rate["growth_rate"] == pytest.approx(
        math.log(1.05) / 0.6
    )
    assert floquet.critical_rate(ALPHA, m, period, 35.0) is None


def test_drift_growth_rate_of_a_growing_offset():
    # roll = 0.5 sin(2 pi t / T) + 1e-3 exp(0.02 t): the mean over a period is the offset; its rate is 0.02 1/s
    t = np.arange(0, 400, 0.005)
    T = 0.625  # 125 samples: the running mean spans one period exactly
    roll = 0.5 * np.sin(2 * np.pi * t / T) + 1e-3 * np.exp(0.02 * t)
    out = floquet.drift_growth_rate(t, responses.slow_part(t, roll, T), T, 10.0, 0.5)
    assert out["growth_rate"] == pytest.approx(0.02, rel=1e-3)
    assert out["t_end"] == pytest.approx(math.log(0.05 / 1e-3) / 0.02, abs=0.5)  # |C| reaches 10 % of 0.5


def test_shooting_finds_the_subcritical_asymmetric_cycles_of_a_pitchfork():
    # A stable circle x^2 + y^2 = 1 of period 2 pi, times z' = a z + z^3 - z^5 with a = alpha0 - C (rad):
    # symmetric under (x, y, z) -> -(x, y, z) with a half-period shift. The symmetric cycle (z = 0) has the
    # multiplier exp(2 pi a) along z, through +1 at a = 0; the asymmetric cycles z = c solve a + c^2 - c^4 = 0,
    # so they lie below (a = c^4 - c^2 < 0): a subcritical pitchfork, and unstable (a + 3c^2 - 5c^4 = 2c^2 - 4c^4 > 0).
    C = 0.5

    def func(t, u, p):
        x, y, z = u
        a = p[0] - C
        r2 = x * x + y * y
        return np.array([-y + x * (1 - r2), x + y * (1 - r2), a * z + z**3 - z**5])

    at = math.degrees(C)
    x, T = shooting.settle(func, np.array([0.5, 0.0, 0.0]), at - 5.0, 30.0, 1)
    sym = shooting.symmetric_orbit(func, x, T, at, 1, 2, (0, 1, 2))
    assert sym.period == pytest.approx(2 * np.pi, rel=1e-8) and abs(sym.mean) < 1e-10
    orbits = shooting.asymmetric_orbits(func, sym, [0.05, 0.1, 0.2], 1, 2)
    for o, c in zip(orbits, (0.05, 0.1, 0.2)):
        assert o.mean == pytest.approx(c, rel=1e-9)
        assert math.radians(o.alpha0_deg) - C == pytest.approx(c**4 - c**2, abs=1e-9)
        assert o.period == pytest.approx(2 * np.pi, rel=1e-8)
    rows = shooting.asymmetric_columns(orbits)
    expected = [math.exp(2 * np.pi * (2 * c**2 - 4 * c**4)) for c in (0.05, 0.1, 0.2)]
    np.testing.assert_allclose(rows["multiplier_max"], expected, rtol=1e-5)
    assert rows["stable"] == [0.0, 0.0, 0.0]


# -- the default build -----------------------------------------------------------------------------------------


def _summary(pipeline):
    return json.loads((pipeline / DEFAULT / "summary.json").read_text())


def test_the_cubic_models_symmetric_cycle_drifts_at_the_rate_of_its_critical_multiplier(pipeline):
    """The default build (R1): the cubic model's symmetric cycle loses stability at a symmetry-breaking pitchfork
    below the limit-cycle angle, where the simulation of the cubic model drifts away from it; the drift's
    exponential growth rate, measured here from the stored history independently of the rule, is ln|mu|/T of
    the critical multiplier there within 5 % (the multiplier's own rate is about 1 % of its period's rate: a
    wrong multiplier, angle or period would miss by far more)."""
    from wingrock.files import read_table

    cubic = _summary(pipeline)["continuation"]["cubic"]
    lost = cubic["loses_stability"]
    at = cubic["drift"]["alpha0_deg"]
    assert lost["kind"] == "pitchfork" and lost["alpha0_deg"] < at
    assert cubic["drift"]["status"] == "left_validity"
    history = read_table(pipeline / DEFAULT / "simulations" / "R1" / f"{at:.1f}.csv")
    t, roll = history["t"], history["phi_cubic"]
    keep = np.isfinite(roll)
    t, roll = t[keep], roll[keep]
    period = cubic["drift"]["floquet"]["period"]
    n = int(round(period / (t[1] - t[0])))
    offset = np.convolve(roll, np.ones(n) / n, mode="valid")
    tc = t[n // 2 : n // 2 + len(offset)]
    window = (tc >= 60.0) & (np.abs(offset) < 0.05)  # past the transient, while the drift is small
    slope = np.polyfit(tc[window], np.log(np.abs(offset[window])), 1)[0]
    assert slope == pytest.approx(cubic["drift"]["floquet"]["growth_rate"], rel=0.05)
    assert cubic["drift"]["relative_difference"] == pytest.approx(
        slope / cubic["drift"]["floquet"]["growth_rate"] - 1, abs=0.05
    )


def test_a_crossing_met_twice_is_reported_once():
    # AUTO retraces the branch (the same orbits, back and forth) and, at the second pass, the same crossing again;
    # and at a fold the trivial multiplier and the crossing one (a Jordan block) both leave the dead band
    up = branch(lambda a: 1 + 0.05 * (a - 31.23), lambda a: 0.5 + 0 * a)
    alpha = np.concatenate([ALPHA, ALPHA[::-1]])
    found = floquet.classify(alpha, np.concatenate([up, up[::-1]]), symmetric=np.ones(len(alpha), bool))
    assert [(b.kind, round(b.alpha0_deg, 9)) for b in found] == [("pitchfork", 31.23)]
    s = np.linspace(-1.0, 1.0, 41)
    jordan = branch(1 + 0.1 * s, 1 - 0.1 * s, 0.2 + 0 * s, alpha=32.0 - s**2)  # 1 +- d both cross at the turn
    assert [b.kind for b in floquet.classify(32.0 - s**2, jordan)] == ["fold"]
