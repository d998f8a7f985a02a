# Karlsruhe fine sand (start of the study, hardening_scale none) (calibrated): obtained by granlab 0.1.0 calibrate docs/hardening_scale/karlsruhe_mixed/none/calibrate.yaml
# started from docs/hardening_scale/karlsruhe_mixed/none/start_sand.yaml (kn0_N_per_mm = 44.9, phi_c_deg = 31.3, e_ref = 0.986, lambda = 0.0398, xi = 0.5, n_b = 1.31, n_d = 2.58, A_d = 0.66, h = 1400);
# freed: kn0_N_per_mm in [5, 1000] (log), phi_c_deg in [26, 38] (linear), e_ref in [0.9, 1.3] (linear), lambda in [0.005, 0.5] (log), xi in [0.1, 1] (linear), n_b in [0.1, 5] (linear), n_d in [0.2, 8] (linear), A_d in [0.05, 5] (log), h in [20, 10000] (log);
# best: kn0_N_per_mm = 15.9952, phi_c_deg = 30.7365, e_ref = 0.986336, lambda = 0.0288025, xi = 0.485302, n_b = 1.94747, n_d = 4.39937, A_d = 0.474367, h = 347.904; objective (mean_nrmse, curves q_kPa: 1, eps_v: 1; undrained q_kPa: 1, p_kPa: 1) = 0.101887
# at generation 29, candidate 10; 360 evaluations in 30 generations, budget of 360 evaluations reached
# tests: TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22, TMD25, TMU3 (run config ../../../../configs/karlsruhe_drained_undrained.yaml);
# numerics of the calibration: rule bazant_oh_37, d_eps 0.005
name: Karlsruhe fine sand (start of the study, hardening_scale none) (calibrated)
source: 'granlab calibrate docs/hardening_scale/karlsruhe_mixed/none/calibrate.yaml:
  CMA-ES from docs/hardening_scale/karlsruhe_mixed/none/start_sand.yaml,
  objective mean_nrmse = 0.101887 on TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22,
  TMD25, TMU3'
parameters:
  kn0_N_per_mm: 15.99518846898282
  ne: 0.04
  krR: 0.26
  phi_c_deg: 30.736472482213138
  e_ref: 0.986336211850966
  lambda: 0.028802481604533994
  xi: 0.4853022702740669
  n_b: 1.9474686352685406
  n_d: 4.399373226046261
  A_d: 0.47436710667765886
  h: 347.90379294124824
  hardening_scale: none
  d50_mm: 0.14
  hardening_memory: none
fabric:
  a20: 0.0
  a22: 0.0
  b22: 0.0
