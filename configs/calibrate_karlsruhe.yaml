# Calibration of Karlsruhe fine sand (granlab calibrate; docs/calibration.md) on the eight drained
# triaxial compression tests of configs/karlsruhe_drained.yaml (TMD2, 5, 7, 10, 17, 20, 22, 25:
# e0 = 0.72-0.98, p0 = 100 and 400 kPa) against the measurements of Wichtmann & Triantafyllidis
# (2016), starting from the provisional set configs/sands/karlsruhe_fine_sand.yaml.
# Objective: mean over the tests of (NRMSE of q + NRMSE of eps_v) / 2.
# The TMU-MT-AP series of the data set is reserved for blind validation and is not used.
title: Karlsruhe fine sand, drained TMD tests (CMA-ES)
sand: karlsruhe_fine_sand
run_config: karlsruhe_drained.yaml
tests: [TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22, TMD25]
parameters:
  kn0_N_per_mm: {lower: 10.0, upper: 500.0, scale: log}   # normal contact stiffness [N/mm]
  phi_c_deg: {lower: 26.0, upper: 38.0}                   # critical friction angle [deg]
  e_ref: {lower: 0.90, upper: 1.15}                       # CSL void ratio at p = 0 [-]
  n_b: {lower: 0.2, upper: 4.0}                           # bounding exponent [-]
  n_d: {lower: 0.5, upper: 6.0}                           # dilatancy exponent [-]
  A_d: {lower: 0.1, upper: 3.0, scale: log}               # dilatancy constant [-]
  h: {lower: 0.5, upper: 50.0, scale: log}                # hardening constant [-]
curves: {q_kPa: 1.0, eps_v: 1.0}
objective: mean_nrmse
penalty: 1000.0
optimizer:
  population: 12
  sigma0: 0.25
  budget: 1500
  seed: 2026
  restarts: 1
# coarser than the run config (37 directions, d_eps = 1e-3) for speed; check the best set at the
# run config's numerics afterwards (granlab run with the best sand)
numerics:
  rule: bazant_oh_21
  d_eps: 0.002
best_sets: {k: 5, min_distance: 0.1}
