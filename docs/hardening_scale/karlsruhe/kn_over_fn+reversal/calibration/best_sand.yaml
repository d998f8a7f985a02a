# Karlsruhe fine sand (start of the study, hardening_scale kn_over_fn+reversal) (calibrated): obtained by granlab 0.1.0 calibrate docs/hardening_scale/karlsruhe/kn_over_fn+reversal/calibrate.yaml
# started from docs/hardening_scale/karlsruhe/kn_over_fn+reversal/start_sand.yaml (kn0_N_per_mm = 44.9, phi_c_deg = 31.3, e_ref = 0.986, lambda = 0.0398, xi = 0.5, n_b = 1.31, n_d = 2.58, A_d = 0.66, h = 0.03);
# freed: kn0_N_per_mm in [5, 1000] (log), phi_c_deg in [26, 38] (linear), e_ref in [0.9, 1.3] (linear), lambda in [0.005, 0.5] (log), xi in [0.1, 1] (linear), n_b in [0.1, 5] (linear), n_d in [0.2, 8] (linear), A_d in [0.05, 5] (log), h in [0.0006, 6] (log);
# best: kn0_N_per_mm = 158.921, phi_c_deg = 31.5108, e_ref = 0.997477, lambda = 0.0407844, xi = 0.166865, n_b = 1.36637, n_d = 1.1244, A_d = 0.77403, h = 0.0041801; objective (mean_nrmse, curves q_kPa: 1, eps_v: 1) = 0.0874423
# at generation 27, candidate 7; 360 evaluations in 30 generations, budget of 360 evaluations reached
# tests: TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22, TMD25 (run config ../../../../configs/karlsruhe_drained.yaml);
# numerics of the calibration: rule bazant_oh_37, d_eps 0.005
name: Karlsruhe fine sand (start of the study, hardening_scale kn_over_fn+reversal)
  (calibrated)
source: 'granlab calibrate docs/hardening_scale/karlsruhe/kn_over_fn+reversal/calibrate.yaml:
  CMA-ES from docs/hardening_scale/karlsruhe/kn_over_fn+reversal/start_sand.yaml,
  objective mean_nrmse = 0.0874423 on TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22,
  TMD25'
parameters:
  kn0_N_per_mm: 158.92136462966445
  ne: 0.04
  krR: 0.26
  phi_c_deg: 31.51078998220394
  e_ref: 0.9974774255963292
  lambda: 0.04078439473106291
  xi: 0.16686465891312335
  n_b: 1.3663693076834793
  n_d: 1.1244020252067062
  A_d: 0.7740302550058127
  h: 0.004180099993746113
  hardening_scale: kn_over_fn
  d50_mm: 0.14
  hardening_memory: reversal
fabric:
  a20: 0.0
  a22: 0.0
  b22: 0.0
