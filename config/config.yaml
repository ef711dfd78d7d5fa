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
