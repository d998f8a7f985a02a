# Karlsruhe fine sand (start of the study, hardening_scale kn_over_fn) (calibrated): obtained by granlab 0.1.0 calibrate docs/hardening_scale/karlsruhe_mixed/kn_over_fn/calibrate.yaml
# started from docs/hardening_scale/karlsruhe_mixed/kn_over_fn/start_sand.yaml (kn0_N_per_mm = 44.9, phi_c_deg = 31.3, e_ref = 0.986, lambda = 0.0398, xi = 0.5, n_b = 1.31, n_d = 2.58, A_d = 0.66, h = 0.1);
# freed: kn0_N_per_mm in [5, 1000] (log), phi_c_deg in [26, 38] (linear), e_ref in [0.9, 1.3] (linear), lambda in [0.005, 0.5] (log), xi in [0.1, 1] (linear), n_b in [0.1, 5] (linear), n_d in [0.2, 8] (linear), A_d in [0.05, 5] (log), h in [0.002, 20] (log);
# best: kn0_N_per_mm = 9.68118, phi_c_deg = 31.3178, e_ref = 0.989902, lambda = 0.0410397, xi = 0.114431, n_b = 1.31175, n_d = 4.34297, A_d = 0.480394, h = 0.384616; objective (mean_nrmse, curves q_kPa: 1, eps_v: 1; undrained q_kPa: 1, p_kPa: 1) = 0.112669
# at generation 28, candidate 8; 360 evaluations in 30 generations, budget of 360 evaluations reached
# tests: TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22, TMD25, TMU3 (run config ../../../../configs/karlsruhe_drained_undrained.yaml);
# numerics of the calibration: rule bazant_oh_37, d_eps 0.005
name: Karlsruhe fine sand (start of the study, hardening_scale kn_over_fn) (calibrated)
source: 'granlab calibrate docs/hardening_scale/karlsruhe_mixed/kn_over_fn/calibrate.yaml:
  CMA-ES from docs/hardening_scale/karlsruhe_mixed/kn_over_fn/start_sand.yaml,
  objective mean_nrmse = 0.112669 on TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22,
  TMD25, TMU3'
parameters:
  kn0_N_per_mm: 9.681177625475048
  ne: 0.04
  krR: 0.26
  phi_c_deg: 31.317810176578206
  e_ref: 0.9899016336621009
  lambda: 0.041039709631113204
  xi: 0.11443111761311772
  n_b: 1.311747217754724
  n_d: 4.342974235762633
  A_d: 0.4803937717479501
  h: 0.38461571180832677
  hardening_scale: kn_over_fn
  d50_mm: 0.14
  hardening_memory: none
fabric:
  a20: 0.0
  a22: 0.0
  b22: 0.0
