"""The continued wing-rock branch of the appendix aircraft against eigenvalues and long simulations."""

import math

import numpy as np
import pytest

from wingrock import continuation, eom, models, signals, simulate


@pytest.fixture(scope="module")
def branch(appendix):
    """The paper's aircraft (R1, shared: conftest.appendix) and its branch continued by AUTO."""
    m = appendix("R1")
    res = continuation.hopf_continuation(eom.Y, eom.as_floats(m.full), eom.a0, (20, 40), (29.2, 31.5),
                                         names=[str(s) for s in eom.Y])
    return m, res


def test_hopf_point_is_the_eigenvalue_onset(branch):
    """Its setup (about 10 s) derives Eq. 8 of R1 (shared with the other modules, conftest.appendix) and
    continues the full model's branch with AUTO: the branch that the module checks."""
    m, res = branch
    onset = m.linear.onset(20, 40)
    assert len(res.hopf) == 1
    assert abs(res.hopf[0].alpha0_deg - onset) < 0.01
    assert res.alpha0_deg.max() >= 31.4


@pytest.mark.parametrize("alpha0_deg", [30.0, 31.0])
def test_continued_amplitude_equals_long_simulation(branch, alpha0_deg):
    m, res = branch
    ac = m.ac
    fields = models.Models.derive(ac, m.cubic)
    y0, _ = models.initial_states(fields.gV, alpha0_deg, {"beta": 0.058, "phi": 0.1, "theta": 0.03})
    sim = simulate.simulate(fields.full, y0, 400.0, params=[math.radians(alpha0_deg)], dt=0.01)
    assert sim.ok
    for state in ("beta", "phi"):
        simulated = signals.steady_amplitude(sim.t, sim[state], 40.0)
        continued = np.interp(alpha0_deg, res.alpha0_deg, res.amplitude[state])
        assert simulated == pytest.approx(continued, rel=0.01), state
    theta_mean = signals.steady_mean(sim.t, sim["theta"], 40.0)
    assert theta_mean == pytest.approx(np.interp(alpha0_deg, res.alpha0_deg, res.mean["theta"]), rel=0.01)
