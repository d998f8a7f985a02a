# Karlsruhe fine sand (start of the study, hardening_scale none) (calibrated): obtained by granlab 0.1.0 calibrate docs/hardening_scale/karlsruhe/none/calibrate.yaml
# started from docs/hardening_scale/karlsruhe/none/start_sand.yaml (kn0_N_per_mm = 44.9, phi_c_deg = 31.3, e_ref = 0.986, lambda = 0.0398, xi = 0.5, n_b = 1.31, n_d = 2.58, A_d = 0.66, h = 1400);
# freed: kn0_N_per_mm in [5, 1000] (log), phi_c_deg in [26, 38] (linear), e_ref in [0.9, 1.3] (linear), lambda in [0.005, 0.5] (log), xi in [0.1, 1] (linear), n_b in [0.1, 5] (linear), n_d in [0.2, 8] (linear), A_d in [0.05, 5] (log), h in [20, 10000] (log);
# best: kn0_N_per_mm = 30.45, phi_c_deg = 30.3398, e_ref = 1.01545, lambda = 0.0395772, xi = 0.513907, n_b = 1.87677, n_d = 0.402661, A_d = 0.818453, h = 538.942; objective (mean_nrmse, curves q_kPa: 1, eps_v: 1) = 0.0872925
# at generation 29, candidate 4; 360 evaluations in 30 generations, budget of 360 evaluations reached
# tests: TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22, TMD25 (run config ../../../../configs/karlsruhe_drained.yaml);
# numerics of the calibration: rule bazant_oh_37, d_eps 0.005
name: Karlsruhe fine sand (start of the study, hardening_scale none) (calibrated)
source: 'granlab calibrate docs/hardening_scale/karlsruhe/none/calibrate.yaml:
  CMA-ES from docs/hardening_scale/karlsruhe/none/start_sand.yaml,
  objective mean_nrmse = 0.0872925 on TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22,
  TMD25'
parameters:
  kn0_N_per_mm: 30.449968747468485
  ne: 0.04
  krR: 0.26
  phi_c_deg: 30.339842012490536
  e_ref: 1.0154482041298634
  lambda: 0.03957715829566507
  xi: 0.5139070337906131
  n_b: 1.8767713070808412
  n_d: 0.4026606840809537
  A_d: 0.8184534011940495
  h: 538.9424117199746
  d50_mm: 0.14
  hardening_scale: none
  hardening_memory: none
fabric:
  a20: 0.0
  a22: 0.0
  b22: 0.0
