# wingrock pipeline configuration (validated against config/schema.yaml).
# Aircraft data file (format documented in its header); bring your own aircraft in the same format.
aircraft: data/generic_fighter.txt
# Reading of the garbled appendix used for results/summary.json (declared in the data file).
reading: R1
# Readings built side by side for the replication report.
readings: [R1, R2]
# Kinematics in the Lagrangian: exact (3-2-1; Eq. 8 is then the exact cubic truncation of the full
# model) or eq2 (the paper's small-angle Eq. 2 literally).
kinematics: exact
# alpha0 grid for the coefficient tables (deg).
alpha0_grid:
  start_deg: 20.0
  stop_deg: 40.0
  points: 201
# Nominal angles of attack analysed and simulated (deg); must lie in the aircraft's validity range.
cases_deg: [29.1, 29.4, 31.0]
# Time integration (Sec. IV): DOP853 with these tolerances from the paper's initial attitude, zero
# body rates. Measurements use the final window_s seconds; histories are stored every store_every samples.
simulation:
  t_end_s: 600.0
  rtol: 1.0e-10
  atol: 1.0e-12
  dt_s: 0.01
  window_s: 40.0
  store_every: 2
  initial_attitude: {beta: 0.058, phi: 0.1, theta: 0.03}
# Numerical continuation (AUTO through xpplab) of the full model's limit cycles, and long simulations at
# sweep_deg (one job per angle) to check it; the report states where the analytic amplitude stays within
# `tolerance` of the continued one.
continuation:
  orbit_min_deg: 29.2
  orbit_max_deg: 36.5
  orbit_dsmax: 0.05
  timeout_s: 600
  tolerance: 0.05
  sweep_deg: [29.5, 30.0, 31.0, 32.0, 33.0, 34.0, 35.0, 36.0]
