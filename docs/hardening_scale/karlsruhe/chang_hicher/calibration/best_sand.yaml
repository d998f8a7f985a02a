# Karlsruhe fine sand (start of the study, hardening_scale chang_hicher) (calibrated): obtained by granlab 0.1.0 calibrate docs/hardening_scale/karlsruhe/chang_hicher/calibrate.yaml
# started from docs/hardening_scale/karlsruhe/chang_hicher/start_sand.yaml (kn0_N_per_mm = 44.9, phi_c_deg = 31.3, e_ref = 0.986, lambda = 0.0398, xi = 0.5, n_b = 1.31, n_d = 2.58, A_d = 0.66, h = 0.2);
# freed: kn0_N_per_mm in [5, 1000] (log), phi_c_deg in [26, 38] (linear), e_ref in [0.9, 1.3] (linear), lambda in [0.005, 0.5] (log), xi in [0.1, 1] (linear), n_b in [0.1, 5] (linear), n_d in [0.2, 8] (linear), A_d in [0.05, 5] (log), h in [0.002, 20] (log);
# best: kn0_N_per_mm = 138.442, phi_c_deg = 31.9376, e_ref = 0.954212, lambda = 0.0079924, xi = 0.153161, n_b = 1.92638, n_d = 3.49277, A_d = 0.428847, h = 0.0532942; objective (mean_nrmse, curves q_kPa: 1, eps_v: 1) = 0.10089
# at generation 28, candidate 8; 360 evaluations in 30 generations, budget of 360 evaluations reached
# tests: TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22, TMD25 (run config ../../../../configs/karlsruhe_drained.yaml);
# numerics of the calibration: rule bazant_oh_37, d_eps 0.005
name: Karlsruhe fine sand (start of the study, hardening_scale chang_hicher) (calibrated)
source: 'granlab calibrate docs/hardening_scale/karlsruhe/chang_hicher/calibrate.yaml:
  CMA-ES from docs/hardening_scale/karlsruhe/chang_hicher/start_sand.yaml,
  objective mean_nrmse = 0.10089 on TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22,
  TMD25'
parameters:
  kn0_N_per_mm: 138.4417775330915
  ne: 0.04
  krR: 0.26
  phi_c_deg: 31.937593575867847
  e_ref: 0.9542117595465324
  lambda: 0.007992404931094127
  xi: 0.1531609196479813
  n_b: 1.9263808926332437
  n_d: 3.4927686494000105
  A_d: 0.4288474554869256
  h: 0.05329415142123702
  d50_mm: 0.14
  hardening_scale: chang_hicher
  hardening_memory: none
fabric:
  a20: 0.0
  a22: 0.0
  b22: 0.0
