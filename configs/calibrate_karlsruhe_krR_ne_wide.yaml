# The headline Karlsruhe calibration (since 2026-12-20): the protocol of
# configs/calibrate_karlsruhe.yaml (the eight drained tests, its objective, population, seed)
# with k_rR and n_e free as well (eleven parameters) and the boxes of k_n0 and h widened to
# [5, 1e4] N/mm and [0.01, 2000], which the optima of the narrower boxes touched
# (docs/calibration_karlsruhe.md). Result: configs/sands/karlsruhe_fine_sand_calibrated.yaml.
# Calibration of Karlsruhe fine sand (granlab calibrate; docs/calibration.md) on the eight drained
# triaxial compression tests of configs/karlsruhe_drained.yaml (TMD2, 5, 7, 10, 17, 20, 22, 25:
# e0 = 0.72-0.98, p0 = 100 and 400 kPa) against the measurements of Wichtmann & Triantafyllidis
# (2016), starting from the provisional set configs/sands/karlsruhe_fine_sand.yaml.
# Objective: mean over the tests of (NRMSE of q + NRMSE of eps_v) / 2.
# The TMU-MT-AP series of the data set is reserved for blind validation and is not used.
title: Karlsruhe fine sand, drained TMD tests (CMA-ES), k_rR and n_e free, wide boxes
sand: karlsruhe_fine_sand
run_config: karlsruhe_drained.yaml
tests: [TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22, TMD25]
# Start: the provisional set, except its critical state line, which was fitted to the end
# states of all 25 drained tests; here it starts from a fit to the eight tests' own end
# states (experiments/karlsruhe_csl.py on them is ill-posed with two pressure levels, so
# xi = 0.5 was fixed and e_ref, lambda fitted: 0.986, 0.0398, rms 0.023 in e), and all three
# are free, so nothing of the 17 predicted drained tests enters the calibration.
parameters:
  kn0_N_per_mm: {lower: 5.0, upper: 10000.0, scale: log}  # normal contact stiffness [N/mm]
  phi_c_deg: {lower: 26.0, upper: 38.0}                   # critical friction angle [deg]
  e_ref: {lower: 0.90, upper: 1.30, start: 0.986}         # CSL void ratio at p = 0 [-]
  lambda: {lower: 0.005, upper: 0.5, scale: log, start: 0.0398}  # CSL constant [-]
  xi: {lower: 0.1, upper: 1.0, start: 0.5}                # CSL exponent [-]
  n_b: {lower: 0.1, upper: 5.0}                           # bounding exponent [-]
  n_d: {lower: 0.2, upper: 8.0}                           # dilatancy exponent [-]
  A_d: {lower: 0.05, upper: 5.0, scale: log}              # dilatancy constant [-]
  # hardening (the default law, h_eff = h m k_r / (f_n w), w the distance since the last
  # reversal): starts at the Hostun value 5.34; a box 1e4 wide, in log scale, as the former
  # protocol's [0.005, 50] for kn_over_fn
  h: {lower: 0.01, upper: 2000.0, scale: log}  # hardening constant [-]
  # the two contact constants the drained-only protocol keeps at Hostun's values: boxes that
  # hold both of the paper's Table 2 sets (k_rR 0.26 and 4.09, n_e 0.04 and 0.85)
  krR: {lower: 0.05, upper: 5.0, scale: log}  # k_r / k_n [-]
  ne: {lower: 0.0, upper: 0.9}                # normal stiffness exponent [-]
curves: {q_kPa: 1.0, eps_v: 1.0}
objective: mean_nrmse
penalty: 1000.0
optimizer:
  population: 12
  sigma0: 0.25
  budget: 1200
  seed: 2026
  restarts: 1
# numerics: those of the run config (37 directions, adaptive increments), so that the
# predictions with configs/karlsruhe_*.yaml use the very model that was fitted
best_sets: {k: 5, min_distance: 0.1}
