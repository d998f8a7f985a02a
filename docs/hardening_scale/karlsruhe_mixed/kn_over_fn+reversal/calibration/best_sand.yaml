# Karlsruhe fine sand (start of the study, hardening_scale kn_over_fn+reversal) (calibrated): obtained by granlab 0.1.0 calibrate docs/hardening_scale/karlsruhe_mixed/kn_over_fn+reversal/calibrate.yaml
# started from docs/hardening_scale/karlsruhe_mixed/kn_over_fn+reversal/start_sand.yaml (kn0_N_per_mm = 44.9, phi_c_deg = 31.3, e_ref = 0.986, lambda = 0.0398, xi = 0.5, n_b = 1.31, n_d = 2.58, A_d = 0.66, h = 0.03);
# freed: kn0_N_per_mm in [5, 1000] (log), phi_c_deg in [26, 38] (linear), e_ref in [0.9, 1.3] (linear), lambda in [0.005, 0.5] (log), xi in [0.1, 1] (linear), n_b in [0.1, 5] (linear), n_d in [0.2, 8] (linear), A_d in [0.05, 5] (log), h in [0.0006, 6] (log);
# best: kn0_N_per_mm = 13.6776, phi_c_deg = 30.8569, e_ref = 0.958413, lambda = 0.00751641, xi = 0.56604, n_b = 1.34452, n_d = 0.338987, A_d = 1.1984, h = 0.132167; objective (mean_nrmse, curves q_kPa: 1, eps_v: 1; undrained q_kPa: 1, p_kPa: 1) = 0.100561
# at generation 29, candidate 4; 360 evaluations in 30 generations, budget of 360 evaluations reached
# tests: TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22, TMD25, TMU3 (run config ../../../../configs/karlsruhe_drained_undrained.yaml);
# numerics of the calibration: rule bazant_oh_37, d_eps 0.005
name: Karlsruhe fine sand (start of the study, hardening_scale kn_over_fn+reversal)
  (calibrated)
source: 'granlab calibrate docs/hardening_scale/karlsruhe_mixed/kn_over_fn+reversal/calibrate.yaml:
  CMA-ES from docs/hardening_scale/karlsruhe_mixed/kn_over_fn+reversal/start_sand.yaml,
  objective mean_nrmse = 0.100561 on TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22,
  TMD25, TMU3'
parameters:
  kn0_N_per_mm: 13.677636048754387
  ne: 0.04
  krR: 0.26
  phi_c_deg: 30.856910545565487
  e_ref: 0.9584128885317686
  lambda: 0.007516407591484964
  xi: 0.5660402342840857
  n_b: 1.344520566204121
  n_d: 0.3389869990825315
  A_d: 1.1984039491783802
  h: 0.1321665172339232
  hardening_scale: kn_over_fn
  d50_mm: 0.14
  hardening_memory: reversal
fabric:
  a20: 0.0
  a22: 0.0
  b22: 0.0
