# hardening study: the protocol of configs/calibrate_karlsruhe.yaml with TMU3, hardening_scale kn_over_fn+reversal
title: Karlsruhe fine sand, drained TMD tests and TMU3 (CMA-ES), hardening_scale kn_over_fn+reversal
sand: start_sand.yaml
run_config: ../../../../configs/karlsruhe_drained_undrained.yaml
tests: [TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22, TMD25, TMU3]
parameters:
  kn0_N_per_mm: {lower: 5.0, upper: 1000.0, scale: log}
  phi_c_deg: {lower: 26.0, upper: 38.0}
  e_ref: {lower: 0.90, upper: 1.30, start: 0.986}
  lambda: {lower: 0.005, upper: 0.5, scale: log, start: 0.0398}
  xi: {lower: 0.1, upper: 1.0, start: 0.5}
  n_b: {lower: 0.1, upper: 5.0}
  n_d: {lower: 0.2, upper: 8.0}
  A_d: {lower: 0.05, upper: 5.0, scale: log}
  h: {lower: 0.0006, upper: 6, scale: log, start: 0.03}
curves: {q_kPa: 1.0, eps_v: 1.0}
undrained_curves: {q_kPa: 1.0, p_kPa: 1.0}
objective: mean_nrmse
penalty: 1000.0
optimizer: {population: 12, sigma0: 0.25, budget: 360, seed: 2026, restarts: 1}
best_sets: {k: 5, min_distance: 0.1}
