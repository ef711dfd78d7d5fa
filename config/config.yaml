# wingrock pipeline configuration (validated against config/schema.yaml).
# Aircraft data file (format documented in its header); bring your own aircraft in the same format.
# Everything the pipeline builds for it goes to results/<file stem>/ (here results/generic_fighter/).
aircraft: data/generic_fighter.txt
# Reading of the garbled appendix used for summary.json and the figures (declared in the data file).
reading: R1
# Readings built side by side for the replication report.
readings: [R1, R2]
# Kinematics in the Lagrangian: exact (3-2-1; Eq. 8 is then the exact cubic truncation of the full
# model) or eq2 (the paper's small-angle Eq. 2 literally).
kinematics: exact
# alpha0 grid for the coefficient tables and the scans of mu and the eigenvalues (deg); auto: the
# aircraft's validity range.
alpha0_grid:
  start_deg: auto
  stop_deg: auto
  points: 201
# Angles of the figures (deg): Fig. 5 on the stable and the unstable side of the onset, Figs. 2, 3, 6, 7 at
# the limit-cycle angle. "stated": the data file's [stated] angle, else "auto"; "auto": placed from the
# computed onset by the offsets wingrock.inputs.angles.OFFSETS_DEG; or a number.
figure_angles:
  stable_deg: stated
  unstable_deg: stated
  limit_cycle_deg: stated
# Angles simulated in addition to the figure angles (deg); each must lie in the aircraft's validity range.
cases_deg: []
# Time integration (Sec. IV): DOP853 with these tolerances from the initial attitude (rad) with zero body
# rates ("stated": the data file's [stated] initial attitude, else wingrock.numerics.compiled.DEFAULT_ATTITUDE).
# Measurements use the final window_s seconds; histories are stored every store_every samples. rtol, atol,
# dt_s and window_s are the library's defaults (wingrock.numerics.simulate.RTOL, ATOL, DT_S and
# wingrock.numerics.signals.WINDOW_S, the values a direct call uses; the tests keep them equal).
simulation:
  t_end_s: 600.0
  rtol: 1.0e-10
  atol: 1.0e-12
  dt_s: 0.01
  window_s: 40.0
  store_every: 2
  initial_attitude: stated
# Numerical continuation (AUTO through xpplab) of the full model's limit cycles (and the cubic model's) within orbit_range_deg, and
# long simulations at sweep_deg (one job per angle) to check it; "auto" places both from the onset
# (wingrock.inputs.angles.SWEEP_FIRST_DEG, SWEEP_SPAN_DEG, ORBIT_SPAN_DEG). orbit_dsmax and timeout_s are the
# library's defaults (wingrock.numerics.continuation.ORBIT_DSMAX, TIMEOUT_S; the tests keep them equal). The
# report states where the analytic amplitude stays within `tolerance` of the branch.
continuation:
  orbit_range_deg: auto
  orbit_dsmax: 0.05
  timeout_s: 600
  tolerance: 0.05
  sweep_deg: auto
# Beyond the paper: the exact third order and the fifth order of the amplitude equation (wingrock.theory.higher_order) are
# compared with the continued branch at this many of its points (each point is reduced at every order).
theory:
  branch_points: 40
# Parameter studies on the parametric model of the selected reading (wingrock.model.parametric, wingrock.studies.parameter_studies): the
# sensitivities of the onset, of p1 and of the fifth-order amplitude to every number of the data file, the
# stability map over alpha0 and one number P, and the uncertainty study (target `study`, see config/README.md).
study:
  # alpha0 (deg) of the amplitude results; auto: the figures' limit-cycle angle.
  limit_cycle_deg: auto
  map:
    # P: a number of the data file (a scalar such as Ixx or V, or a term such as C_l:p[L4]); auto: the number
    # with the largest onset sensitivity.
    parameter: auto
    # P over its value +- half_width (relative; absolute for a number that is zero), in `points` values, and
    # alpha0 over the validity range in `alpha0_points`; each job evaluates `chunk_points` values of P.
    half_width: 0.5
    points: 41
    alpha0_points: 41
    chunk_points: 6
    # Check the onset curve against AUTO's two-parameter continuation of the Hopf point (within
    # wingrock.studies.parameter_studies.AUTO_TOLERANCE_DEG), and continue the fold of cycles born at a Bautin
    # point with AUTO beside the normal form's.
    auto_check: true
  uncertainty:
    # Base samples of Saltelli's design on a scrambled Sobol' sequence (a power of two); with D uncertain
    # numbers the study evaluates samples * (D + 2) variants, `chunk_rows` per job.
    samples: 1024
    seed: 20261217
    chunk_rows: 1024
    # Uncertainties added to (or replacing) the data file's [uncertainty] section: {name: "10 % normal"}.
    parameters: {}

# The ensemble of readings (target `ensemble`, wingrock.studies.ensemble): every combination of the candidates the data
# file's [candidates] section declares. A member is consistent with the paper when its onset lies within
# onset_tolerance_deg of onset_deg, it is stable (Re lambda_DR < 0) at stable_deg and shows wing rock
# (Re lambda_DR > 0 with a stable fifth-order cycle) at wing_rock_deg; the amplitudes are taken at
# amplitudes_deg (the [stated] limit-cycle angle). `stated`: the data file's [stated] value. The criteria are
# the library's defaults (wingrock.studies.ensemble.CRITERIA; the tests keep them equal).
ensemble:
  onset_tolerance_deg: 0.05
  onset_deg: stated
  stable_deg: stated
  wing_rock_deg: stated
  amplitudes_deg: stated
  # linear classes per scan_ensemble job; evaluate_ensemble jobs for the nonlinear results
  chunk_classes: 240000
  member_chunks: 2

# A JSBSim aircraft (target `jsbsim`, wingrock.jsbsim; see docs/jsbsim.md): a name of the jsbsim package's aircraft
# folder (f16) or a path to an aircraft XML; everything goes to results/<its file stem>/. Its open-loop variant is
# trimmed by JSBSim in 1-g level flight at altitude_ft (gear up) at alpha0 from start to stop every step deg, found
# by scanning the speed from speed_scan_fps[0] down to speed_scan_fps[1] ft/s. The paper's frame flies the
# flight condition of the trim at reference_deg (auto: the middle of the range). JSBSim's open-loop simulations
# start from the trim at each of simulate_deg with the sideslip beta0_deg and fly t_end_s seconds; the last
# window_s seconds are measured. JSBSim alone also flies the angles of sweep_angles_deg ({start, stop, step} in
# deg; auto: every angle of alpha0_deg), for fig_jsbsim_bifurcation.
jsbsim:
  aircraft: f16
  altitude_ft: 10000
  alpha0_deg: {start: 20, stop: 50, step: 1}
  reference_deg: auto
  speed_scan_fps: [900, 80]
  simulate_deg: [36, 38, 40]
  sweep_angles_deg: auto
  simulation:
    t_end_s: 600
    beta0_deg: 1.0
    window_s: 60
