"""A real aircraft from JSBSim: the import of its XML against JSBSim's own forces, the open-loop variant, the
trims, the project's extended frame against JSBSim's linearisation (eigenvalue and Hopf point), the onset
budget, one-line errors for bad XML, and the outputs of the ``jsbsim`` target."""

import json
import math
import textwrap

import numpy as np
import pytest

from wingrock.errors import InputError
from wingrock.files import read_table
from wingrock.jsbsim import analysis, catalog, check, fdm, lateral, xml_model

#: The altitude of the tests' trims (ft), as in config/config.yaml.
ALTITUDE_FT = 10000.0


@pytest.fixture(scope="module")
def f16(tmp_path_factory):
    """The imported F-16 and a study of its open-loop trims."""
    imported = analysis.import_aircraft("f16", tmp_path_factory.mktemp("jsbsim"))
    return imported, analysis.Study(imported["source"], imported["open_loop"], ALTITUDE_FT, 900.0, 80.0)


def _xml(tmp_path, body, name="bad.xml"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(body))
    return path


# --- tables and functions -------------------------------------------------------------------------


def test_a_two_variable_table_is_bilinear_and_holds_its_end_values(tmp_path):
    """On data of a plane the interpolation is exact; outside the breakpoints the end values hold (FGTable)."""
    path = _xml(
        tmp_path,
        """\
        <table>
          <independentVar lookup="row">aero/alpha-rad</independentVar>
          <independentVar lookup="column">aero/beta-rad</independentVar>
          <tableData>
                 -1.0  0.0  2.0
            0.0  -3.0  0.0  6.0
            1.0  -1.0  2.0  8.0
            3.0   3.0  6.0 12.0
          </tableData>
        </table>
        """,
    )
    doc = xml_model.parse_document(path)
    table = xml_model.Table.parse(doc, doc.root)
    r, c = np.array([0.25, 2.5, 1.0]), np.array([-0.5, 1.5, 0.0])
    assert np.allclose(table(r, c), 2 * r + 3 * c, rtol=0, atol=1e-12)
    assert table(10.0, 10.0) == pytest.approx(12.0) and table(-5.0, -5.0) == pytest.approx(-3.0)


def test_the_imported_aerodynamics_give_jsbsims_own_forces_and_moments(f16):
    """At a state away from trim (sideslip, roll and yaw rates) the project's evaluation of the F-16's
    functions and tables, with JSBSim's wind-to-body rotation and the moment transfer to the c.g., gives the
    body forces and moments JSBSim itself computes."""
    imported, study = f16
    trim = study.trim(36.0)
    session = study.session
    session.fdm["ic/beta-deg"] = 4.0
    session.fdm["ic/p-rad_sec"] = 0.2
    session.fdm["ic/r-rad_sec"] = -0.1
    with fdm.captured():
        session.fdm.run_ic()
    s = session.fdm
    state = {
        "alpha": s["aero/alpha-rad"],
        "beta": s["aero/beta-rad"],
        "p": s["velocities/p-aero-rad_sec"],
        "q": s["velocities/q-aero-rad_sec"],
        "r": s["velocities/r-aero-rad_sec"],
        "V": s["velocities/vt-fps"],
        "qbar": s["aero/qbar-psf"],
        "alphadot": 0.0,
        "betadot": 0.0,
    }
    held = {p: s[p] for p in trim["held"]}
    cg = np.array([s["inertia/cg-x-in"], s["inertia/cg-y-in"], s["inertia/cg-z-in"]]) / 12.0
    force, moment = study.aero.body_loads(state, held, cg)
    jsb_force = [s[f"forces/fb{c}-aero-lbs"] for c in "xyz"]
    jsb_moment = [s[f"moments/{c}-aero-lbsft"] for c in "lmn"]
    assert abs(state["beta"]) > 0.05 and abs(jsb_force[1]) > 100.0  # a real sideslip with a real side force
    assert np.allclose(force, jsb_force, rtol=1e-9, atol=1e-6)
    assert np.allclose(moment, jsb_moment, rtol=1e-9, atol=1e-5)


# --- open loop and trims ----------------------------------------------------------------------------


def test_a_simulations_outcome_follows_its_measurements():
    base = {"departed": False, "beta_amplitude_rad": 0.3, "beta_growth_rate_1_s": 0.0, "window_s": 60.0}
    assert analysis.outcome(base) == "sustained"
    assert analysis.outcome({**base, "beta_growth_rate_1_s": 0.2 / 60}) == "grows"
    assert analysis.outcome({**base, "beta_growth_rate_1_s": -0.2 / 60}) == "decays"
    assert analysis.outcome({**base, "beta_amplitude_rad": 1e-4}) == "settles"
    assert analysis.outcome({**base, "departed": True}) == "departs"
    edge = analysis.SUSTAINED_CHANGE / base["window_s"]
    assert analysis.outcome({**base, "beta_growth_rate_1_s": 0.99 * edge}) == "sustained"
    assert analysis.outcome({**base, "beta_growth_rate_1_s": 1.01 * edge}) == "grows"


def test_the_open_loop_variant_keeps_its_surfaces_at_trim_where_the_original_moves_them(f16):
    """Under a sideslip disturbance the open-loop variant's surfaces do not move; the original F-16's flight
    control system moves them at once (so the check can fail)."""
    imported, study = f16
    study.trim(38.0)
    study.session.disturb(3.0)
    record = analysis.record_for(imported["open_loop"])
    surfaces = [k for k in record if k not in analysis.RECORD]
    assert {"elevator-pos-rad", "aileron-pos-rad", "rudder-pos-rad", "lef-pos-rad"} <= set(surfaces)
    open_loop = study.session.run(10.0, record)
    assert np.ptp(open_loop["beta"]) > 0.01
    for surface in surfaces:
        assert np.ptp(open_loop[surface]) == 0.0
    closed = fdm.Session(study.source.parent.parent, study.source.stem)
    closed.set_condition(open_loop["V"][0], ALTITUDE_FT, 38.0, beta_deg=3.0)
    closed_loop = closed.run(10.0, record)
    assert max(np.ptp(closed_loop[s]) for s in ("aileron-pos-rad", "rudder-pos-rad")) > 1e-3


def test_the_trims_are_jsbsims_one_g_level_trims_at_the_asked_angle(f16):
    imported, study = f16
    trims = [study.trim(a) for a in (22.0, 32.0, 42.0)]
    for a, t in zip((22.0, 32.0, 42.0), trims):
        assert math.degrees(t["alpha_rad"]) == pytest.approx(a, abs=1e-3)
        assert abs(t["gamma_rad"]) < 1e-6 and abs(t["qdot"]) < 1e-4
        # 1 g: the aerodynamic and thrust forces carry the weight (JSBSim's gravity less Earth's rotation)
        assert t["g_eff_fps2"] == pytest.approx(t["g_fps2"], rel=5e-3)
    speeds = [t["V_fps"] for t in trims]
    assert speeds[0] > speeds[1] > speeds[2]  # V falls as alpha0 grows


def test_a_trim_out_of_reach_says_why(f16):
    imported, study = f16
    with pytest.raises(fdm.TrimFailed, match="no 1-g level trim at alpha0 = 85 deg"):
        study.trim(85.0)


# --- the frames against JSBSim's linearisation -------------------------------------------------------


@pytest.mark.parametrize("alpha0", [20.0, 30.0, 34.0, 36.0, 40.0, 45.0])
def test_the_extended_frame_has_jsbsims_dutch_roll_eigenvalue(f16, alpha0):
    """Within 1e-3 1/s of JSBSim's FGLinearization at every trim; the paper's frame is far from it, so
    the additions matter."""
    imported, study = f16
    trim = study.trim(alpha0)
    jsb = study.dutch_roll(alpha0, "jsbsim", trim)
    ext = study.dutch_roll(alpha0, frozenset(lateral.TERMS), trim)
    paper = study.dutch_roll(alpha0, frozenset(), trim)
    assert abs(ext - jsb) < 1e-3
    assert abs(paper - jsb) > 1e-2


def test_the_extended_frame_has_jsbsims_hopf_points(f16):
    """The loss and the recovery of Dutch-roll stability within 0.05 deg of JSBSim's."""
    imported, study = f16
    ref = study.trim(35.0)
    for lo, hi in ((34.0, 36.0), (43.0, 45.0)):
        jsb = study.refine(lo, hi, "jsbsim", ref)
        ext = study.refine(lo, hi, frozenset(lateral.TERMS), ref)
        assert lo < jsb < hi
        assert abs(ext - jsb) < 0.05


def test_the_frame_without_additions_has_no_side_force(f16):
    """The paper's frame (Eq. 7): beta' = p sin(alpha0) - r cos(alpha0) + (g/V) cos(alpha0) phi and phi' = p
    exactly."""
    imported, study = f16
    trim = study.trim(30.0)
    A = lateral.frame_matrix(study.aero, trim, trim, ())
    a0 = trim["alpha_rad"]
    assert np.allclose(A[0], [0.0, math.sin(a0), -math.cos(a0), trim["g_eff_fps2"] / trim["V_fps"] * math.cos(a0)])
    assert np.allclose(A[3], [0.0, 1.0, 0.0, 0.0])


# --- the smooth fit and the project's own simulations ---------------------------------------------------


@pytest.fixture(scope="module")
def fitted_38(f16, tmp_path_factory):
    from wingrock.jsbsim import fit

    imported, study = f16
    trim, reference = study.trim(38.0), study.trim(35.0)
    fitted = fit.fit_moments(study.aero, trim, reference)
    path = fit.write_data_file(
        tmp_path_factory.mktemp("fit") / "f16_38.txt", fitted, study.aero, reference, 38.0, str(study.source)
    )
    return study, trim, reference, fitted, path


def test_the_smooth_model_is_the_projects_full_model_of_the_fitted_data_file(fitted_38):
    """Two independent routes to one right-hand side: the fit's polynomials evaluated in the paper's frame
    (wingrock.jsbsim.motion) and the project's sympy derivation (wingrock.model.eom.full_model) of the data
    file the fit writes, with its unit conversions."""
    import sympy as sp

    from wingrock.inputs import aircraft
    from wingrock.jsbsim import motion
    from wingrock.model import eom

    study, trim, reference, fitted, path = fitted_38
    ac = aircraft.parse(path)
    rhs = sp.lambdify([eom.a0, *eom.Y], list(eom.full_model(ac)))
    frame = motion.PaperFrame(study.aero, trim, reference, fitted)
    rng = np.random.default_rng(20261220)
    for y in rng.normal(0.0, 0.1, (5, 6)):
        ours, project = np.array(frame(0.0, y)), np.array(rhs(trim["alpha_rad"], *y), dtype=float)
        assert np.allclose(ours, project, rtol=1e-7, atol=1e-10)


def test_the_fit_keeps_the_tables_dutch_roll_and_reports_its_residuals(fitted_38):
    from wingrock.jsbsim import fit

    study, trim, reference, fitted, path = fitted_38
    table = lateral.dutch_roll(lateral.frame_matrix(study.aero, trim, reference, ()))
    frame_of_fit = frame_matrix_of_fit(study, trim, reference, fitted)
    assert abs(lateral.dutch_roll(frame_of_fit) - table) < 1e-3
    for _moment, parts in fitted.items():
        for _part, f in parts.items():
            assert 0.0 <= f["rms"] <= f["max"] <= f["range"]
            assert [b["beta_to_rad"] for b in f["bands"]][-1] == pytest.approx(fit.BOX["beta_rad"])


def frame_matrix_of_fit(study, trim, reference, fitted):
    """The fitted paper's frame linearised by central differences of its right-hand side (lateral block)."""
    from wingrock.jsbsim import motion

    frame = motion.PaperFrame(study.aero, trim, reference, fitted)
    idx = [0, 3, 5, 1]  # beta, p, r, phi of y = (beta, phi, theta, p, q, r)
    A = np.zeros((4, 4))
    for j, k in enumerate(idx):
        dy = np.zeros(6)
        dy[k] = 1e-7
        A[:, j] = (np.array(frame(0.0, dy))[idx] - np.array(frame(0.0, -dy))[idx]) / 2e-7
    return A


def test_the_extended_frames_nonlinear_motion_linearises_to_jsbsims(f16):
    """The extended frame's nonlinear equations (wind-axis angles, gravity, thrust held, the tables' force and
    moment about the c.g.) at rest at the trim, and their lateral Jacobian is the linear extended frame's and
    JSBSim's (an independent derivation of the same motion)."""
    from wingrock.jsbsim import motion

    imported, study = f16
    for alpha0 in (30.0, 38.0):
        trim = study.trim(alpha0)
        frame = motion.ExtendedFrame(study.aero, trim)
        rest = frame.rhs(0.0, frame.y0)
        assert np.max(np.abs(rest)) < 1e-3  # FGTrim's tolerances (qdot 1e-4 rad/s^2, wdot 1e-3 ft/s^2)
        idx = [0, 4, 6, 2]  # beta, p, r, phi of y = (beta, alpha, phi, theta, p, q, r)
        A = np.zeros((4, 4))
        for j, k in enumerate(idx):
            dy = np.zeros(7)
            dy[k] = 1e-7
            A[:, j] = (frame.rhs(0.0, frame.y0 + dy)[idx] - frame.rhs(0.0, frame.y0 - dy)[idx]) / 2e-7
        assert np.allclose(A, lateral.frame_matrix(study.aero, trim, trim), atol=1e-5)
        assert abs(lateral.dutch_roll(A) - study.dutch_roll(alpha0, "jsbsim", trim)) < 1e-4


def test_the_paper_frame_of_the_tables_at_rest_stays_at_rest(f16):
    """The trim is an equilibrium of the project's table model (the trim's pitching moment taken off)."""
    from wingrock.jsbsim import motion

    imported, study = f16
    frame = motion.PaperFrame(study.aero, study.trim(38.0), study.trim(35.0))
    assert np.allclose(frame(0.0, np.zeros(6)), 0.0, atol=1e-12)


def test_the_onsets_sensitivity_to_a_table_is_the_shift_of_the_refined_hopf_point(f16):
    """The eigenvalue-derivative sensitivity of the extended frame's Hopf point against the Hopf points
    refined by trimming for the function 0.3 % larger and smaller (a secant close to the Hopf point, where
    the interpolated tables are smooth in alpha0)."""
    import copy

    imported, study = f16
    reference = study.trim(35.0)
    terms = frozenset(lateral.TERMS)
    hopf = study.refine(34.0, 36.0, terms, reference)
    rows = analysis.onset_sensitivities(study, hopf)
    top = rows[0]
    assert top["function"] == "aero/coefficient/Clp"  # the roll damping drives the F-16's onset
    shifts = []
    for factor in (1.003, 0.997):
        variant = copy.copy(study)
        variant.aero = study.aero.scaled({top["function"]: factor})
        shifts.append(variant.refine(34.0, 36.0, terms, reference))
    secant = (shifts[0] - shifts[1]) / (np.log(1.003) - np.log(0.997))
    assert secant == pytest.approx(top["dalpha_dlns_deg"], rel=0.02)
    assert all(abs(r["dalpha_dlns_deg"]) <= abs(top["dalpha_dlns_deg"]) for r in rows)


# --- the budget --------------------------------------------------------------------------------------


def test_shapley_shares_of_an_additive_value_are_the_single_effects():
    effects = {
        "side_force": 1.0,
        "axial_force": -0.5,
        "flight_condition": 0.25,
        "moment_transfer": 2.0,
        "euler_kinematics": -1.5,
    }
    shares = lateral.shapley(lambda s: sum(effects[p] for p in s))
    assert shares == pytest.approx(effects)


def test_shapley_shares_split_an_interaction_equally_and_add_up():
    def value(s):
        return 3.0 * ("side_force" in s and "moment_transfer" in s) + 1.0 * ("axial_force" in s)

    shares = lateral.shapley(value)
    assert shares["side_force"] == pytest.approx(1.5) and shares["moment_transfer"] == pytest.approx(1.5)
    assert shares["flight_condition"] == pytest.approx(0.0) and shares["euler_kinematics"] == pytest.approx(0.0)
    assert sum(shares.values()) == pytest.approx(value(frozenset(lateral.TERMS)) - value(frozenset()))


# --- bad input ---------------------------------------------------------------------------------------


def test_a_file_that_is_not_xml_stops_at_its_line(tmp_path):
    path = _xml(tmp_path, "<fdm_config>\n <metrics>\n  <wingarea>300</wingarea>\n </metric>\n</fdm_config>\n")
    with pytest.raises(xml_model.XmlError) as err:
        xml_model.read_aero(path)
    assert str(err.value).startswith(f"{path}:4: not well-formed XML") and "\n" not in str(err.value)


GOOD_METRICS = """\
<fdm_config name="test">
 <metrics>
  <wingarea unit="FT2"> 300 </wingarea>
  <wingspan unit="FT"> 30 </wingspan>
  <chord unit="FT"> 11 </chord>
  <location name="AERORP" unit="IN"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
 </metrics>
 <aerodynamics>
  <axis name="ROLL">
   <function name="aero/coefficient/Clb">
    {body}
   </function>
  </axis>
 </aerodynamics>
</fdm_config>
"""


def test_an_unsupported_function_element_is_named_with_its_file_and_line(tmp_path):
    body = "<ifthen><value>1</value><value>2</value><value>3</value></ifthen>"
    path = _xml(tmp_path, GOOD_METRICS.format(body=body))
    with pytest.raises(xml_model.XmlError) as err:
        xml_model.read_aero(path)
    assert str(err.value).startswith(f"{path}:11: <ifthen> is a function element this import does not support")


def test_a_missing_reference_point_and_a_non_number_are_named(tmp_path):
    path = _xml(tmp_path, GOOD_METRICS.replace('name="AERORP"', 'name="EYEPOINT"').format(body="<value>1</value>"))
    with pytest.raises(xml_model.XmlError, match=r":2: <metrics> has no <location name=\"AERORP\">"):
        xml_model.read_aero(path)
    path = _xml(tmp_path, GOOD_METRICS.format(body="<value>one</value>"), "nan.xml")
    with pytest.raises(xml_model.XmlError, match=r"nan.xml:11: <value> holds no number \(one\)"):
        xml_model.read_aero(path)


def test_the_configuration_is_checked_before_any_job(tmp_path):
    cfg = {
        "aircraft": "f16",
        "altitude_ft": 10000,
        "alpha0_deg": {"start": 20, "stop": 50, "step": 1},
        "reference_deg": "auto",
        "speed_scan_fps": [900, 80],
        "simulate_deg": [36],
        "sweep_angles_deg": {"start": 30, "stop": 48, "step": 1},
        "simulation": {"t_end_s": 600, "beta0_deg": 1.0, "window_s": 60},
    }
    assert check.check_jsbsim_config(cfg) == "f16"
    with pytest.raises(InputError, match="jsbsim:no_such_aircraft: no such aircraft"):
        check.check_jsbsim_config({**cfg, "aircraft": "no_such_aircraft"})
    with pytest.raises(InputError, match="an angle lies outside"):
        check.check_jsbsim_config({**cfg, "simulate_deg": [60]})
    with pytest.raises(InputError, match="the sweep's angles have one decimal and lie inside"):
        check.check_jsbsim_config({**cfg, "sweep_angles_deg": {"start": 45, "stop": 55, "step": 5}})
    assert check.sweep_angles({**cfg, "sweep_angles_deg": {"start": 30, "stop": 31, "step": 0.1}}) == [
        round(30 + 0.1 * k, 1) for k in range(11)
    ]
    assert check.sweep_angles({**cfg, "sweep_angles_deg": "auto"}) == [float(a) for a in range(20, 51)]
    bad = _xml(tmp_path, GOOD_METRICS.format(body="<value>one</value>"))
    with pytest.raises(xml_model.XmlError, match=r"bad.xml:11: <value> holds no number"):
        check.check_jsbsim_config({**cfg, "aircraft": str(bad)})


# --- the jsbsim target -------------------------------------------------------------------------------


def test_the_jsbsim_target_writes_its_outputs_with_their_keys_and_columns(jsbsim_build):
    res = jsbsim_build / "results" / "f16"
    linear = read_table(res / "jsbsim" / "linear.csv")
    frames = ("jsbsim", "extended", "paper")
    assert set(linear) == {"alpha0_deg", "V_fps", "theta_rad", "rho_slug_ft3", "mach"} | {
        f"{f}_{p}" for f in frames for p in ("re", "im")
    }
    assert np.allclose(linear["alpha0_deg"], np.arange(30.0, 47.0, 2.0))
    assert np.nanmax(np.abs(linear["jsbsim_re"] - linear["extended_re"])) < 1e-3
    summary = json.loads((res / "jsbsim" / "summary.json").read_text())
    assert set(summary) >= {
        "onset_deg",
        "crossings",
        "budget",
        "held_at_trim",
        "open_loop",
        "simulations",
        "trims",
        "paper_frame_models",
    }
    onsets = summary["crossings"]
    assert [o["kind"] for o in onsets["jsbsim"]] == ["loss", "recovery"]
    for ext, jsb in zip(onsets["extended"], onsets["jsbsim"]):
        assert abs(ext["refined_deg"] - jsb["refined_deg"]) < 0.05
    budget = summary["budget"]
    assert sum(budget["shares_deg"].values()) == pytest.approx(budget["shift_deg"], abs=1e-9)
    assert budget["shift_deg"] == pytest.approx(budget["extended_deg"] - budget["paper_deg"])
    sim = summary["simulations"]["38.0"]
    assert sim["surfaces_moved_rad"] == 0.0
    assert set(sim) >= {
        "beta_amplitude_rad",
        "phi_amplitude_rad",
        "frequency_rad_s",
        "theta_mean_offset_rad",
        "statement",
        "jsbsim_eigenvalues",
    }
    models = summary["paper_frame_models"]["38.0"]
    assert set(models) >= {"dutch_roll", "fit", "theory", "simulations", "reference_deg"}
    assert set(models["simulations"]) == {"table", "fit", "extended"} and "statement" in models["theory"]
    assert (res / "jsbsim" / "fit" / "38.0.txt").read_text().rstrip().endswith("[end]")
    history = read_table(res / "jsbsim" / "models" / "38.0.csv")
    assert set(history) == {"t", *(f"{c}_{m}" for m in ("table", "fit", "extended") for c in ("beta", "phi", "theta"))}
    report = (res / "report" / "jsbsim.md").read_text()
    assert "## JSBSim beside the project's models" in report
    assert str(catalog.package_root()) not in report and str(jsbsim_build) not in report  # any machine reads it
    assert models["theory"]["statement"] in report
    assert f"{summary['max_eigenvalue_gap_1_s']:.2e} 1/s" in report
    assert f"{budget['shift_deg']:.3f} deg" in report
    sweep = summary["sweep"]
    assert [r["alpha0_deg"] for r in sweep] == [38.0, 40.0]
    assert all(r["outcome"] in analysis.OUTCOMES for r in sweep)
    plotted = read_table(res / "figures" / "fig_jsbsim_bifurcation.csv")
    assert set(plotted) == {"alpha0_deg", "beta_amplitude_rad", "phi_amplitude_rad", "outcome"}
    assert "## Where JSBSim's aircraft rocks (fig_jsbsim_bifurcation)" in report
    sens = summary["sensitivity"]
    assert sens["hopf_deg"] == pytest.approx(onsets["extended"][0]["refined_deg"])
    assert {"function", "axis", "dalpha_dlns_deg", "shift_10pct_deg", "dre_dlns_1_s"} <= set(sens["rows"][0])
    assert "## Which table drives the onset (fig_jsbsim_sensitivity)" in report
    for name in ("fig_jsbsim_linear", "fig_jsbsim_histories", "fig_jsbsim_bifurcation", "fig_jsbsim_sensitivity"):
        for ext in ("png", "pdf", "csv"):
            assert (res / "figures" / f"{name}.{ext}").stat().st_size > 0


def test_the_docs_table_of_the_package_aircraft_is_the_surveys():
    """docs/jsbsim-aircraft.md holds what ``python -m wingrock.jsbsim.survey`` prints for the installed package."""
    from pathlib import Path

    from wingrock.jsbsim import survey

    rows = survey.survey()
    page = (Path(__file__).resolve().parents[1] / "docs" / "jsbsim-aircraft.md").read_text()
    assert survey.markdown(rows) in page
    by_name = {r["aircraft"]: r for r in rows}
    assert by_name["f16"]["analysable"] and by_name["f16"]["lateral_alpha_max_deg"] == pytest.approx(45.0, abs=0.1)
    assert not by_name["blank"]["imports"] and "blank.xml:1:" in by_name["blank"]["error"]
    assert "lateral tables end below" in " ".join(by_name["c172p"]["lacks"])


def test_jsbsims_modes_are_named_by_their_eigenvectors(f16):
    """At 40 deg the F-16's open-loop trim has an unstable Dutch roll (the lateral block's oscillatory pair) and
    a longitudinal divergence (an eigenvalue the lateral block does not have)."""
    imported, study = f16
    trim = study.trim(40.0)
    lateral_ev = np.linalg.eigvals(np.array(trim["jsbsim_lateral"]))
    names = {m["mode"]: complex(*m["eigenvalue"]) for m in trim["jsbsim_modes"]}
    assert abs(names["Dutch roll"] - lateral.dutch_roll(np.array(trim["jsbsim_lateral"]))) < 1e-9
    divergence = names["longitudinal divergence"]
    assert divergence.real > 0 and np.min(np.abs(lateral_ev - divergence)) > 1e-3


@pytest.mark.build
def test_a_bad_jsbsim_configuration_stops_before_any_job_with_one_line(tmp_path):
    """A sweep outside the trimmed range and an aircraft file with a non-number, each through Snakemake: one
    line naming the key or the file, line and element, exit 1, nothing built."""
    from builds import OUTPUT_DIR, run_snakemake

    bad = _xml(tmp_path, GOOD_METRICS.format(body="<value>one</value>"))
    cases = (
        ({"jsbsim": {"sweep_angles_deg": {"start": 45, "stop": 60, "step": 5}}}, "--config jsbsim.sweep_angles_deg="),
        ({"jsbsim": {"aircraft": str(bad)}}, f"{bad}:11: <value> holds no number (one)"),
    )
    for k, (overrides, expected) in enumerate(cases):
        workdir = OUTPUT_DIR / f"jsbsim_bad_{k}"
        proc = run_snakemake(workdir, ["jsbsim", "-n"], overrides, check=False)
        lines = [ln for ln in proc.stderr.splitlines() if ln.strip()]
        assert proc.returncode == 1 and lines[-1].startswith(expected), proc.stderr[-2000:]
        assert "Traceback" not in proc.stderr and not (workdir / "results").exists()
