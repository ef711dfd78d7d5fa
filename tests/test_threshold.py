"""Tests of wingrock.numerics.threshold: the unstable cycle read off a branch built to have one, and the gust
threshold of simulations against the closed-form unstable cycle of a Bautin normal form."""

import math

import numpy as np
import pytest

from wingrock.model import eom
from wingrock.numerics import codegen, responses, threshold

#: The settings of the simulations here: short runs of a fast field.
SETTINGS = responses.Settings(t_end=150.0, rtol=1e-10, atol=1e-12, dt=0.01, window=20.0)


def folded_branch(stable_past_fold=True):
    """A subcritical branch in the order AUTO continues it: from the Hopf point at 29 deg down to a fold at
    25 deg (unstable, amplitude sqrt(29 - alpha0) / 10), then back up to 27 deg past it (amplitude 0.2 + the
    same rise), stable or not."""
    down = np.linspace(29.0, 25.0, 9)
    up = np.linspace(25.5, 27.0, 4)
    return {
        "alpha0_deg": np.concatenate([down, up]),
        "beta_amp": np.concatenate([np.sqrt(29.0 - down) / 10, 0.2 + np.sqrt(up - 25.0) / 10]),
        "stable": np.concatenate([np.zeros(9), np.full(4, float(stable_past_fold))]),
    }


def test_the_unstable_cycle_is_the_leg_from_the_hopf_point_to_the_fold():
    branch = folded_branch()
    cycle = threshold.unstable_cycle(branch, "subcritical", 29.0)
    np.testing.assert_array_equal(cycle["alpha0_deg"], np.linspace(25.0, 29.0, 9))
    np.testing.assert_allclose(cycle["beta_amp"], np.sqrt(29.0 - np.linspace(25.0, 29.0, 9)) / 10)
    assert cycle["fold_deg"] == 25.0 and cycle["hopf_deg"] == 29.0
    # the stable cycle past the fold, interpolated where that leg reaches (25.5 to 27 deg), nan beyond
    beyond = cycle["stable_cycle_beta_amp"]
    inside = (cycle["alpha0_deg"] >= 25.5) & (cycle["alpha0_deg"] <= 27.0)
    assert np.isfinite(beyond[inside]).all() and np.isnan(beyond[~inside]).all()
    np.testing.assert_allclose(beyond[inside], 0.2 + np.sqrt(np.array([0.5, 1.0, 1.5, 2.0])) / 10, rtol=1e-12)
    assert threshold.check_angles(cycle) == pytest.approx([25.0 + 4 / 3, 25.0 + 8 / 3])


def test_no_unstable_cycle_without_a_subcritical_onset():
    branch = folded_branch()
    assert threshold.unstable_cycle(branch, "supercritical", 29.0) is None
    assert threshold.unstable_cycle(branch, "subcritical", None) is None
    stable_start = dict(branch, stable=np.ones(len(branch["stable"])))
    assert threshold.unstable_cycle(stable_start, "subcritical", 29.0) is None
    no_beyond = threshold.unstable_cycle(folded_branch(stable_past_fold=False), "subcritical", 29.0)
    assert np.isnan(no_beyond["stable_cycle_beta_amp"]).all()
    summary = threshold.threshold_summary(None, {}, [])
    assert not summary["exists"] and summary["at"] == [] and "No disturbance threshold" in summary["statement"]


MU, OMEGA = -0.16, 3.0
#: The field's parameter is alpha0 in radians, passed in degrees.
MU_DEG = math.degrees(MU)


@pytest.fixture(scope="module")
def bautin_field(tmp_path_factory):
    """The Bautin normal form z' = (mu + i omega) z + |z|^2 z - |z|^4 z in z = beta + i p, with the bank
    driven by the sideslip and the other states decaying, mu the field's parameter (in the place of alpha0 in
    radians): for -1/4 < mu < 0 the trim is stable, the unstable cycle has |z|^2 = (1 - sqrt(1 + 4 mu)) / 2 and
    the stable one (1 + sqrt(1 + 4 mu)) / 2. A pure sideslip beta0 starts on the circle |z| = beta0, so the
    gust threshold is the unstable cycle's radius exactly."""
    b, f, th, p, q, r = eom.Y
    rho2 = b**2 + p**2
    g = eom.a0 + rho2 - rho2**2
    rhs = [g * b - OMEGA * p, -f + b, -th, OMEGA * b + g * p, -q, -r]
    return codegen.compile_rhs(eom.Y, rhs, (eom.a0,), cache_dir=tmp_path_factory.mktemp("rhs"))


def test_the_gust_threshold_of_a_bautin_normal_form_is_its_unstable_cycle(bautin_field):
    unstable = math.sqrt((1 - math.sqrt(1 + 4 * MU)) / 2)
    stable = math.sqrt((1 + math.sqrt(1 + 4 * MU)) / 2)
    below = threshold.gust_outcome(bautin_field, MU_DEG, 0.9 * unstable, SETTINGS)
    above = threshold.gust_outcome(bautin_field, MU_DEG, 1.1 * unstable, SETTINGS)
    assert below["outcome"] == "trim" and above["outcome"] == "wing_rock"
    assert above["beta_amp"] == pytest.approx(stable, rel=1e-4)
    found = threshold.gust_threshold(bautin_field, MU_DEG, 0.5 * unstable, 1.5 * unstable, SETTINGS)
    assert found["beta0"] == pytest.approx(unstable, rel=threshold.GUST_RTOL)
    assert found["below"]["outcome"] == "trim" and found["above"]["outcome"] == "wing_rock"
    assert threshold.gust_threshold(bautin_field, MU_DEG, 1.2 * unstable, 2 * unstable, SETTINGS) is None


def test_a_decay_too_slow_to_tell_from_a_cycle_is_undecided_and_brackets_no_threshold(bautin_field):
    mu = -1e-5  # the trim barely stable, as next to the onset: the envelope decays at mu, unmeasurable in the run
    unstable = math.sqrt((1 - math.sqrt(1 + 4 * mu)) / 2)
    stable = math.sqrt((1 + math.sqrt(1 + 4 * mu)) / 2)
    below = threshold.gust_outcome(bautin_field, math.degrees(mu), 0.5 * unstable, SETTINGS)
    assert below["outcome"] == "undecided" and below["beta_amp"] == pytest.approx(0.5 * unstable, rel=0.01)
    above = threshold.gust_outcome(bautin_field, math.degrees(mu), 0.5, SETTINGS, cycle_beta=stable)
    assert above["outcome"] == "wing_rock" and above["beta_amp"] == pytest.approx(stable, rel=1e-4)
    assert threshold.gust_threshold(bautin_field, math.degrees(mu), 0.5 * unstable, 2 * unstable, SETTINGS) is None
