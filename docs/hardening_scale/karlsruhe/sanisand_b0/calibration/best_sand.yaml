# Karlsruhe fine sand (start of the study, hardening_scale sanisand_b0) (calibrated): obtained by granlab 0.1.0 calibrate docs/hardening_scale/karlsruhe/sanisand_b0/calibrate.yaml
# started from docs/hardening_scale/karlsruhe/sanisand_b0/start_sand.yaml (kn0_N_per_mm = 44.9, phi_c_deg = 31.3, e_ref = 0.986, lambda = 0.0398, xi = 0.5, n_b = 1.31, n_d = 2.58, A_d = 0.66, h = 280);
# freed: kn0_N_per_mm in [5, 1000] (log), phi_c_deg in [26, 38] (linear), e_ref in [0.9, 1.3] (linear), lambda in [0.005, 0.5] (log), xi in [0.1, 1] (linear), n_b in [0.1, 5] (linear), n_d in [0.2, 8] (linear), A_d in [0.05, 5] (log), h in [4, 2000] (log);
# best: kn0_N_per_mm = 58.0463, phi_c_deg = 30.5363, e_ref = 1.0386, lambda = 0.0785596, xi = 0.176309, n_b = 1.72462, n_d = 1.15041, A_d = 0.573868, h = 88.1618; objective (mean_nrmse, curves q_kPa: 1, eps_v: 1) = 0.0920723
# at generation 14, candidate 9; 360 evaluations in 30 generations, budget of 360 evaluations reached
# tests: TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22, TMD25 (run config ../../../../configs/karlsruhe_drained.yaml);
# numerics of the calibration: rule bazant_oh_37, d_eps 0.005
name: Karlsruhe fine sand (start of the study, hardening_scale sanisand_b0) (calibrated)
source: 'granlab calibrate docs/hardening_scale/karlsruhe/sanisand_b0/calibrate.yaml:
  CMA-ES from docs/hardening_scale/karlsruhe/sanisand_b0/start_sand.yaml,
  objective mean_nrmse = 0.0920723 on TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22,
  TMD25'
parameters:
  kn0_N_per_mm: 58.046266395326164
  ne: 0.04
  krR: 0.26
  phi_c_deg: 30.536306681362703
  e_ref: 1.03859688941797
  lambda: 0.0785595786126246
  xi: 0.17630896794585255
  n_b: 1.7246175979020597
  n_d: 1.1504072113387784
  A_d: 0.5738678740565704
  h: 88.16183778878964
  d50_mm: 0.14
  hardening_scale: sanisand_b0
  hardening_memory: none
fabric:
  a20: 0.0
  a22: 0.0
  b22: 0.0
