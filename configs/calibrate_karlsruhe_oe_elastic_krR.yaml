# A variant of the two-stage Karlsruhe calibration (docs/calibration_karlsruhe.md, "Two stages: the contact
# stiffness from the oedometric unloading"): stage one fixed k_n0 and n_e from the unloading
# branches of the drained oedometric tests OE1, OE5, OE9, OE12 (experiments/karlsruhe_elastic.py),
# which the triaxial tests cannot tell; stage two, this file: the protocol of
# configs/calibrate_karlsruhe.yaml (the eight drained tests, its objective, population, seed,
# 2400 evaluations) with k_n0 and n_e fixed (configs/sands/karlsruhe_fine_sand_oe_elastic.yaml)
# and the other nine parameters free, k_rR among them (the oedometric unloading measures the normal
# stiffness, not the tangential one), in the boxes of calibrate_karlsruhe_krR_ne_wide.yaml.
# Calibration of Karlsruhe fine sand (granlab calibrate; docs/calibration.md) on the eight drained
# triaxial compression tests of configs/karlsruhe_drained.yaml (TMD2, 5, 7, 10, 17, 20, 22, 25:
# e0 = 0.72-0.98, p0 = 100 and 400 kPa) against the measurements of Wichtmann & Triantafyllidis
# (2016), starting from the provisional set configs/sands/karlsruhe_fine_sand.yaml.
# Objective: mean over the tests of (NRMSE of q + NRMSE of eps_v) / 2.
# The TMU-MT-AP series of the data set is reserved for blind validation and is not used.
title: Karlsruhe fine sand, drained TMD tests (CMA-ES), k_n0 and n_e from the oedometric unloading, k_rR free
sand: karlsruhe_fine_sand_oe_elastic
run_config: karlsruhe_drained.yaml
tests: [TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22, TMD25]
# Start: the provisional set (k_n0, n_e, k_rR: stage one), except its critical state line, which was fitted to the end
# states of all 25 drained tests; here it starts from a fit to the eight tests' own end
# states (experiments/karlsruhe_csl.py on them is ill-posed with two pressure levels, so
# xi = 0.5 was fixed and e_ref, lambda fitted: 0.986, 0.0398, rms 0.023 in e), and all three
# are free, so nothing of the 17 predicted drained tests enters the calibration.
parameters:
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
  # the tangential stiffness ratio, which stage one does not measure (start: the sand's 1.38)
  krR: {lower: 0.05, upper: 5.0, scale: log}  # k_r / k_n [-]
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
