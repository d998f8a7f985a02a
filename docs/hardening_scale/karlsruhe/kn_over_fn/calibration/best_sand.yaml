# Karlsruhe fine sand (start of the study, hardening_scale kn_over_fn) (calibrated): obtained by granlab 0.1.0 calibrate docs/hardening_scale/karlsruhe/kn_over_fn/calibrate.yaml
# started from docs/hardening_scale/karlsruhe/kn_over_fn/start_sand.yaml (kn0_N_per_mm = 44.9, phi_c_deg = 31.3, e_ref = 0.986, lambda = 0.0398, xi = 0.5, n_b = 1.31, n_d = 2.58, A_d = 0.66, h = 0.1);
# freed: kn0_N_per_mm in [5, 1000] (log), phi_c_deg in [26, 38] (linear), e_ref in [0.9, 1.3] (linear), lambda in [0.005, 0.5] (log), xi in [0.1, 1] (linear), n_b in [0.1, 5] (linear), n_d in [0.2, 8] (linear), A_d in [0.05, 5] (log), h in [0.002, 20] (log);
# best: kn0_N_per_mm = 22.9659, phi_c_deg = 33.956, e_ref = 1.17766, lambda = 0.203257, xi = 0.102454, n_b = 0.987088, n_d = 3.64966, A_d = 0.466584, h = 0.097205; objective (mean_nrmse, curves q_kPa: 1, eps_v: 1) = 0.124403
# at generation 30, candidate 2; 360 evaluations in 30 generations, budget of 360 evaluations reached
# tests: TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22, TMD25 (run config ../../../../configs/karlsruhe_drained.yaml);
# numerics of the calibration: rule bazant_oh_37, d_eps 0.005
name: Karlsruhe fine sand (start of the study, hardening_scale kn_over_fn) (calibrated)
source: 'granlab calibrate docs/hardening_scale/karlsruhe/kn_over_fn/calibrate.yaml:
  CMA-ES from docs/hardening_scale/karlsruhe/kn_over_fn/start_sand.yaml,
  objective mean_nrmse = 0.124403 on TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22,
  TMD25'
parameters:
  kn0_N_per_mm: 22.96590627794547
  ne: 0.04
  krR: 0.26
  phi_c_deg: 33.955977688076
  e_ref: 1.1776603611971355
  lambda: 0.20325734772800824
  xi: 0.1024535844584815
  n_b: 0.987087988551634
  n_d: 3.6496623368254806
  A_d: 0.4665840913112184
  h: 0.09720495290757707
  d50_mm: 0.14
  hardening_scale: kn_over_fn
  hardening_memory: none
fabric:
  a20: 0.0
  a22: 0.0
  b22: 0.0
