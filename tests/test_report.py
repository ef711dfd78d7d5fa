"""The verdict rules of wingrock.outputs.report.statements, on minimal synthetic summaries.

Each quantitative rule compares a number of ours with a stated one (or a measured error with zero) against a
tolerance of :mod:`wingrock.outputs.report`. Every rule is probed on both sides of its tolerance and on both
signs of the deviation: a deviation of ``INSIDE`` times the tolerance must give the agreeing verdict, one of
``OUTSIDE`` times it the disagreeing one. A tolerance applied ten times too large turns the outside probe into
an agreement, one ten times too small the inside probe into a disagreement, a lost ``abs`` fails the negative
side. The probes are built from the module's constants, so they follow a deliberate change of a tolerance;
:func:`test_tolerances_are_the_documented_ones` pins the values themselves.
"""

from wingrock.inputs.angles import angle_key
from wingrock.outputs import report

#: Probe deviations as fractions of a tolerance: just inside and just outside.
INSIDE, OUTSIDE = 0.99, 1.01
STATED_ONSET = 29.23
LIMIT_CYCLE = 31.0


def _case(limit_cycle=True, beta_err=0.0, freq_err=0.0, ratio=2.0, offset_err=0.0, third_mode=None):
    """One simulated case as the summary holds it, with the given errors of the analytic solution."""
    return {
        "numerical": {
            "limit_cycle": limit_cycle,
            "beta_amp": 0.29,
            "phi_amp": 0.54,
            "lateral_freq": 10.25,
            "freq_ratio": ratio,
            "theta_mean": -0.0127,
            "envelope": "steady",
            "status": "ok",
            "initial_state": {"beta": 0.058, "phi": 0.1, "theta": 0.03},
        },
        "errors": {"beta_amp": beta_err, "lateral_freq": freq_err, "theta_mean": offset_err},
        "analytic_time_history": {"beta_amp": 0.31, "lateral_freq": 10.25},
        "analytic": {"theta_mean": -0.0194},
        "third_mode": third_mode,
    }


def _summary(stated, onset=STATED_ONSET, cases=None):
    """A summary with only what :func:`report.statements` reads: the stated results, our onset, the cases."""
    cases = cases if cases is not None else {angle_key(LIMIT_CYCLE): _case()}
    return {
        "stated": stated,
        "onset_deg": {"mts_mu": onset, "eigenvalue": onset, "continuation": onset},
        "cases": cases,
        "linear": {k: {"mu": 0.0} for k in cases},
    }


def _verdicts(s):
    return {row[0]: row[3] for row in report.statements(s)}


def _limit_cycle_verdicts(**case):
    """Verdicts of the limit-cycle rows (amplitude/frequency, ratio/offset, third mode) of one case."""
    rows = report.statements(_summary({"limit_cycle_deg": LIMIT_CYCLE}, cases={angle_key(LIMIT_CYCLE): _case(**case)}))
    return [row[3] for row in rows]


def _sides(tol):
    """(inside deviations, outside deviations) of a tolerance, both signs."""
    return (INSIDE * tol, -INSIDE * tol), (OUTSIDE * tol, -OUTSIDE * tol)


def test_tolerances_are_the_documented_ones():
    """A regression pin of the verdict rules as the report states them to its reader ("onset within 0.05 deg;
    amplitude within 10%; frequency within 1%; frequency ratio within 0.01 of 2; pitch offset within 10%;
    extreme of the third mode within 50%"): a change of a tolerance is a change of the report's claims and must
    be made here too. The rule tests below follow the constants."""
    assert (
        report.ONSET_TOL_DEG,
        report.AMPLITUDE_TOL,
        report.FREQUENCY_TOL,
        report.RATIO_TOL,
        report.OFFSET_TOL,
        report.THIRD_MODE_TOL,
    ) == (0.05, 0.10, 0.01, 0.01, 0.10, 0.5)


def test_no_stated_results_no_rows():
    """A data file without a [stated] section gives no verdicts at all."""
    assert report.statements(_summary({})) == []


def test_onset_verdict_on_both_sides_of_its_tolerance():
    """Our onset (root of mu) within ONSET_TOL_DEG of the stated one agrees, just beyond it differs; no onset
    differs."""
    inside, outside = _sides(report.ONSET_TOL_DEG)
    key = "onset of wing rock (mu = 0)"
    for d in inside:
        assert _verdicts(_summary({"onset_deg": STATED_ONSET}, onset=STATED_ONSET + d))[key] == "agrees", d
    for d in outside:
        assert _verdicts(_summary({"onset_deg": STATED_ONSET}, onset=STATED_ONSET + d))[key] == "differs", d
    assert _verdicts(_summary({"onset_deg": STATED_ONSET}, onset=None))[key] == "differs"


def test_the_onset_row_compares_the_root_of_mu_not_the_eigenvalue_onset():
    """The paper's onset is the root of mu: the verdict follows ``mts_mu`` even where the eigenvalue onset and
    the continuation's Hopf point say otherwise."""
    s = _summary({"onset_deg": STATED_ONSET})
    s["onset_deg"] = {"mts_mu": STATED_ONSET, "eigenvalue": STATED_ONSET + 1.0, "continuation": STATED_ONSET + 1.0}
    assert _verdicts(s)["onset of wing rock (mu = 0)"] == "agrees"
    s["onset_deg"] = {"mts_mu": STATED_ONSET + 1.0, "eigenvalue": STATED_ONSET, "continuation": STATED_ONSET}
    assert _verdicts(s)["onset of wing rock (mu = 0)"] == "differs"


def test_amplitude_verdict_on_both_sides_of_its_tolerance():
    """The analytic beta amplitude within AMPLITUDE_TOL (relative) of the simulation agrees; beyond it the
    limit cycle still holds ('partly'); without a simulated limit cycle the statement differs."""
    inside, outside = _sides(report.AMPLITUDE_TOL)
    for e in inside:
        assert _limit_cycle_verdicts(beta_err=e)[0] == "agrees", e
    for e in outside:
        assert _limit_cycle_verdicts(beta_err=e)[0] == "partly", e
    assert _limit_cycle_verdicts(beta_err=None)[0] == "partly"  # no number to compare
    assert _limit_cycle_verdicts(limit_cycle=False)[0] == "differs"


def test_frequency_verdict_on_both_sides_of_its_tolerance():
    """The analytic lateral frequency within FREQUENCY_TOL (relative) of the simulation agrees, beyond it
    'partly' (with the amplitude exact)."""
    inside, outside = _sides(report.FREQUENCY_TOL)
    for e in inside:
        assert _limit_cycle_verdicts(freq_err=e)[0] == "agrees", e
    for e in outside:
        assert _limit_cycle_verdicts(freq_err=e)[0] == "partly", e
    assert _limit_cycle_verdicts(freq_err=None)[0] == "partly"


def test_frequency_ratio_verdict_on_both_sides_of_its_tolerance():
    """theta at twice the lateral frequency: a ratio within RATIO_TOL of 2 agrees (offset exact), beyond it the
    statement differs whatever the offset."""
    inside, outside = _sides(report.RATIO_TOL)
    for d in inside:
        assert _limit_cycle_verdicts(ratio=2 + d)[1] == "agrees", d
    for d in outside:
        assert _limit_cycle_verdicts(ratio=2 + d)[1] == "differs", d
    assert _limit_cycle_verdicts(ratio=None)[1] == "differs"


def test_pitch_offset_verdict_on_both_sides_of_its_tolerance():
    """With the ratio 2, the analytic pitch offset m0 A1^2 within OFFSET_TOL (relative) of the simulated mean
    agrees, beyond it 'partly'."""
    inside, outside = _sides(report.OFFSET_TOL)
    for e in inside:
        assert _limit_cycle_verdicts(offset_err=e)[1] == "agrees", e
    for e in outside:
        assert _limit_cycle_verdicts(offset_err=e)[1] == "partly", e
    assert _limit_cycle_verdicts(offset_err=None)[1] == "partly"


def test_third_mode_verdict_on_both_sides_of_its_tolerance():
    """The analytic extreme of C(t) within THIRD_MODE_TOL (relative) of the simulated slow part agrees; beyond
    it, of the same sign, 'partly'; of the opposite sign the asymmetry differs. No row without both extremes."""
    numerical = -0.0274
    inside, outside = _sides(report.THIRD_MODE_TOL)

    def verdict(ratio):
        tm = {"numerical": {"extreme": numerical, "t": 1.5}, "analytic": {"extreme": ratio * numerical, "t": 1.2}}
        return _limit_cycle_verdicts(third_mode=tm)[2]

    for d in inside:
        assert verdict(1 + d) == "agrees", d
    for d in outside:
        assert verdict(1 + d) == ("partly" if 1 + d > 0 else "differs"), d
    assert verdict(-1.0) == "differs"
    assert len(_limit_cycle_verdicts(third_mode=None)) == 2
    assert len(_limit_cycle_verdicts(third_mode={"numerical": None, "analytic": {"extreme": -0.01, "t": 1.0}})) == 2


def test_qualitative_verdicts_follow_the_simulation():
    """Stable side: agrees when the envelope decays (or nothing oscillates), differs when it grows; wing-rock
    side: agrees with a simulated limit cycle only."""
    stable, rock = 29.1, 29.4
    for envelope, verdict in (
        ("decaying", "agrees"),
        ("no_oscillation", "agrees"),
        ("grows", "differs"),
        ("steady", "differs"),
    ):
        case = _case()
        case["numerical"]["envelope"] = envelope
        v = _verdicts(_summary({"stable_deg": stable}, cases={angle_key(stable): case}))
        assert v[f"stable at {angle_key(stable)} deg"] == verdict, envelope
    for cycle, verdict in ((True, "agrees"), (False, "differs")):
        v = _verdicts(_summary({"wing_rock_deg": rock}, cases={angle_key(rock): _case(limit_cycle=cycle)}))
        assert v[f"wing rock at {angle_key(rock)} deg"] == verdict


def test_initial_attitude_verdict_is_exact_equality():
    """The simulated initial attitude agrees only if it is the stated one, component by component."""
    stated = {"initial_beta": 0.058, "initial_phi": 0.1, "initial_theta": 0.03}
    key = "initial attitude (beta, phi, theta)"
    assert _verdicts(_summary(stated))[key] == "agrees"
    for k in ("beta", "phi", "theta"):
        case = _case()
        case["numerical"]["initial_state"][k] += 1e-3
        assert _verdicts(_summary(stated, cases={angle_key(LIMIT_CYCLE): case}))[key] == "differs", k


def test_rows_only_for_stated_angles_that_were_simulated():
    """A stated angle with no simulated case gives no row (nothing to compare), not a verdict."""
    s = _summary({"stable_deg": 29.1, "wing_rock_deg": 29.4, "limit_cycle_deg": 31.5})
    assert report.statements(s) == []


def test_cycle_bifurcations_section_states_each_crossing_and_the_drift():
    """The section names every cycle bifurcation with its angle, what the cubic model's symmetric cycle turns
    into and the simulated drift beside the multiplier's rate, from the summary's numbers."""
    pitchfork = {"kind": "pitchfork", "alpha0_deg": 30.91, "multiplier": [1.0, 0.0], "argument_deg": 0.0}
    summary = {
        "continuation": {
            "range_deg": [29.24, 36.73],
            "bifurcations": [],
            "multipliers": "every nontrivial Floquet multiplier stays inside the unit circle",
            "cubic": {
                "hopf_deg": 29.24,
                "range_deg": [29.24, 36.55],
                "bifurcations": [pitchfork],
                "multipliers": "the nontrivial Floquet multipliers cross the unit circle",
                "loses_stability": pitchfork,
                "asymmetric": {
                    "side": "below",
                    "criticality": "subcritical",
                    "alpha0_deg": [30.906, 30.9099],
                    "phi_mean": [0.012, 0.12],
                    "stable": False,
                    "unstable": True,
                    "largest_multiplier": 1.0006,
                },
                "drift": {
                    "alpha0_deg": 31.0,
                    "floquet": {"multiplier": [1.0075, 0.0], "period": 0.6176, "growth_rate": 0.01203},
                    "simulation": {"growth_rate": 0.01218, "t_start": 40.0, "t_end": 218.0},
                    "relative_difference": 0.0125,
                    "status": "left_validity",
                    "t_stop": 396.6,
                },
            },
        }
    }
    text = "\n".join(report.cycle_bifurcations_section({"R1": summary}))
    assert "| R1 | full | 29.24 - 36.73 | none |" in text
    assert "| R1 | cubic (Eq. 8) | 29.24 - 36.55 | pitchfork at 30.910 deg |" in text
    assert "loses stability at 30.910 deg (pitchfork" in text and "a subcritical pitchfork of cycles" in text
    assert "ln|mu|/T = 0.01203 1/s" in text and "grows at 0.01218 1/s" in text and "+1.2%" in text
