# hardening study: dobrany drained tests, hardening_scale m_kr_over_fn+reversal
title: dobrany drained (CMA-ES), hardening_scale m_kr_over_fn+reversal
sand: start_sand.yaml
run_config: ../../../../configs/dobrany_drained.yaml
tests: [CID1, CID2, CID3]
parameters:
  kn0_N_per_mm: {lower: 5.0, upper: 2000.0, scale: log, start: 526.824}
  phi_c_deg: {lower: 26.0, upper: 40.0}
  e_ref: {lower: 0.5377, upper: 1.188, start: 0.6377}
  lambda: {lower: 0.005, upper: 0.5, scale: log}
  xi: {lower: 0.1, upper: 1.0}
  n_b: {lower: 0.1, upper: 5.0}
  n_d: {lower: 0.2, upper: 8.0}
  A_d: {lower: 0.05, upper: 5.0, scale: log}
  h: {lower: 0.230769, upper: 2307.69, scale: log, start: 1.60773}
curves: {q_kPa: 1.0, eps_v: 1.0}
objective: mean_nrmse
penalty: 1000.0
optimizer: {population: 12, sigma0: 0.25, budget: 144, seed: 2026, restarts: 1}
best_sets: {k: 5, min_distance: 0.1}
