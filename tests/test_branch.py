"""The continued wing-rock branch of the appendix aircraft against eigenvalues and long simulations."""

import math
from pathlib import Path

import numpy as np
import pytest

from wingrock.model import eom
from wingrock.numerics import compiled, continuation, signals, simulate


@pytest.fixture(scope="module")
def branch(appendix):
    """The paper's aircraft (R1, shared: conftest.appendix) and its branch continued by AUTO."""
    m = appendix("R1")
    res = continuation.hopf_continuation(
        eom.Y, eom.as_floats(m.full), eom.a0, (20, 40), (29.2, 31.5), names=[str(s) for s in eom.Y]
    )
    return m, res


@pytest.mark.build
def test_hopf_point_is_the_eigenvalue_onset(branch):
    """Its setup derives Eq. 8 of R1 (shared with the other modules, conftest.appendix) and
    continues the full model's branch with AUTO: the branch that the module checks."""
    m, res = branch
    onset = m.linear.onset(20, 40)
    assert len(res.hopf) == 1
    assert abs(res.hopf[0].alpha0_deg - onset) < 0.01
    assert res.alpha0_deg.max() >= 31.4


@pytest.mark.build
@pytest.mark.parametrize("alpha0_deg", [30.0, 31.0])
def test_continued_amplitude_equals_long_simulation(branch, alpha0_deg):
    m, res = branch
    ac = m.ac
    fields = compiled.Models.derive(ac, m.cubic)
    y0, _ = compiled.initial_states(fields.gV, alpha0_deg, {"beta": 0.058, "phi": 0.1, "theta": 0.03})
    sim = simulate.simulate(fields.full, y0, 400.0, params=[math.radians(alpha0_deg)], dt=0.01)
    assert sim.ok
    for state in ("beta", "phi"):
        simulated = signals.steady_amplitude(sim.t, sim[state], 40.0)
        continued = np.interp(alpha0_deg, res.alpha0_deg, res.amplitude[state])
        assert simulated == pytest.approx(continued, rel=0.01), state
    theta_mean = signals.steady_mean(sim.t, sim["theta"], 40.0)
    assert theta_mean == pytest.approx(np.interp(alpha0_deg, res.alpha0_deg, res.mean["theta"]), rel=0.01)


def _table(path):
    return np.genfromtxt(path, delimiter=",", names=True)


def test_best_order_meets_the_accuracy_targets_on_the_builds_own_branch(pipeline):
    """The default build (R1): its best order is within 1 % of its own AUTO branch up to 33 deg and within 3 %
    over the whole branch; at 31 deg its frequency is within 0.1 % and its pitch offset within 5 % of the
    simulation; orders.csv has every order's error and the convergence radius at each point."""
    import json

    from wingrock.theory import higher_order

    root = pipeline / "results" / "generic_fighter"
    summary = json.loads((root / "summary.json").read_text())
    th = summary["theory"]
    best = th["best_order"]
    assert best == higher_order.BEST
    table = _table(root / "continuation" / "R1" / "orders.csv")
    a, error = table["alpha0_deg"], np.abs(table[f"relative_error_{best}"])
    assert np.all(error[a <= 33.0] <= 0.01) and np.all(error <= 0.03)
    assert a.max() >= 36.5  # the whole branch
    assert th[best]["within_1pct_deg"][1] >= 33.0 and th[best]["within_3pct_deg"] == [a.min(), a.max()]
    for key in (*higher_order.ORDERS, *higher_order.RESUMMATION):
        assert set(th[key]) == set(higher_order.TOLERANCES)
        assert np.allclose(
            table[f"relative_error_{key}"],
            table[f"beta_amp_{key}"] / table["beta_amp_continuation"] - 1,
            equal_nan=True,
        )
    case = summary["cases"]["31.0"]
    ours, sim = case["analytic_best_order"], case["numerical"]
    assert ours["lateral_freq"] == pytest.approx(sim["lateral_freq"], rel=1e-3)
    assert ours["theta_mean"] == pytest.approx(sim["theta_mean"], rel=0.05)
    assert set(ours) == set(case["analytic_fifth_order"])
    radius = table["convergence_radius_beta_amp"]
    assert np.all(np.isfinite(radius) & (radius > 0))
    # well inside the radius the high orders converge on AUTO's branch: where A < A_c / 2 the fifteenth order is
    # within 2e-5 of it and nearer than the thirteenth wherever the thirteenth is off by more than 1e-6 (its
    # resonant corrections of orders 13 and up are what make the difference)
    inside = table["beta_amp_continuation"] < 0.5 * radius
    e13, e15 = (np.abs(table[f"relative_error_{k}"][inside]) for k in ("thirteenth_order", "fifteenth_order"))
    assert inside.sum() >= 10 and np.all(e15 <= 2e-5)
    assert np.all(e15[e13 > 1e-6] < e13[e13 > 1e-6]) and (e13 > 1e-6).sum() >= 3
    conv = th["convergence"]
    assert conv["radius_min"] == pytest.approx(radius.min()) and conv["radius_max"] == pytest.approx(radius.max())


@pytest.mark.build
def test_a_wing_rock_band_is_followed_from_one_hopf_point_to_the_other():
    # tests/data/band_fighter.txt: roll damping that recovers at high alpha0 gives a band of wing rock between two
    # Hopf points; the placed orbit range takes AUTO from the first to the second, and the default order of the
    # theory follows the branch over the whole band, where the cycle grows and shrinks to nothing again
    from wingrock.inputs import aircraft, angles
    from wingrock.model import eom, parametric, regime
    from wingrock.numerics import continuation
    from wingrock.theory import higher_order

    ac = aircraft.parse(Path(__file__).resolve().parent / "data" / "band_fighter.txt")
    model = parametric.ParametricModel.derive(ac, max(higher_order.ORDERS.values()))
    scan = parametric.onsets(model)
    found = regime.classify(scan.grid_deg, scan.dutch_roll_real, scan.crossings, scan.crossings, -1.0, model.validity)
    assert found["regime"] == "several_onsets"
    up, down = (c["alpha0_deg"] for c in scan.crossings)
    config = {
        "figure_angles": dict.fromkeys(("stable_deg", "unstable_deg", "limit_cycle_deg"), "auto"),
        "cases_deg": [],
        "continuation": {"sweep_deg": "auto", "orbit_range_deg": "auto"},
    }
    orbit = angles.place(config, {}, found, model.validity)["orbit_range_deg"]
    result = continuation.hopf_continuation(
        eom.Y,
        eom.as_floats(eom.full_model(ac)),
        eom.a0,
        model.validity,
        orbit,
        names=[str(s) for s in eom.Y],
        orbit_dsmax=0.05,
    )
    assert [h.alpha0_deg for h in result.hopf] == pytest.approx([up, down], abs=1e-6)
    assert result.alpha0_deg.min() == pytest.approx(up, abs=1e-3) and down - result.alpha0_deg.max() < 0.01
    assert result.stable.all()
    best = higher_order.AircraftNormalForm(ac, higher_order.ORDERS[higher_order.BEST], model)
    for a in (31.0, 33.0, 35.0, 35.5):
        j = int(np.argmin(np.abs(result.alpha0_deg - a)))
        assert best.beta_amplitude([result.alpha0_deg[j]])[0] == pytest.approx(result.amplitude["beta"][j], rel=1e-3)
