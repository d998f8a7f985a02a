# Karlsruhe fine sand (start of the study, hardening_scale sanisand_b0+reversal) (calibrated): obtained by granlab 0.1.0 calibrate docs/hardening_scale/karlsruhe/sanisand_b0+reversal/calibrate.yaml
# started from docs/hardening_scale/karlsruhe/sanisand_b0+reversal/start_sand.yaml (kn0_N_per_mm = 44.9, phi_c_deg = 31.3, e_ref = 0.986, lambda = 0.0398, xi = 0.5, n_b = 1.31, n_d = 2.58, A_d = 0.66, h = 84);
# freed: kn0_N_per_mm in [5, 1000] (log), phi_c_deg in [26, 38] (linear), e_ref in [0.9, 1.3] (linear), lambda in [0.005, 0.5] (log), xi in [0.1, 1] (linear), n_b in [0.1, 5] (linear), n_d in [0.2, 8] (linear), A_d in [0.05, 5] (log), h in [1.2, 600] (log);
# best: kn0_N_per_mm = 100.475, phi_c_deg = 34.0867, e_ref = 1.00763, lambda = 0.0316874, xi = 0.603055, n_b = 0.573741, n_d = 6.85485, A_d = 0.339351, h = 23.4894; objective (mean_nrmse, curves q_kPa: 1, eps_v: 1) = 0.129017
# at generation 12, candidate 10; 360 evaluations in 30 generations, budget of 360 evaluations reached
# tests: TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22, TMD25 (run config ../../../../configs/karlsruhe_drained.yaml);
# numerics of the calibration: rule bazant_oh_37, d_eps 0.005
name: Karlsruhe fine sand (start of the study, hardening_scale sanisand_b0+reversal)
  (calibrated)
source: 'granlab calibrate docs/hardening_scale/karlsruhe/sanisand_b0+reversal/calibrate.yaml:
  CMA-ES from docs/hardening_scale/karlsruhe/sanisand_b0+reversal/start_sand.yaml,
  objective mean_nrmse = 0.129017 on TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22,
  TMD25'
parameters:
  kn0_N_per_mm: 100.47532422232946
  ne: 0.04
  krR: 0.26
  phi_c_deg: 34.086747001112215
  e_ref: 1.0076263550011708
  lambda: 0.031687417884134456
  xi: 0.6030553381374762
  n_b: 0.5737414777771275
  n_d: 6.854849002419742
  A_d: 0.33935054990649993
  h: 23.489388322421735
  hardening_scale: sanisand_b0
  d50_mm: 0.14
  hardening_memory: reversal
fabric:
  a20: 0.0
  a22: 0.0
  b22: 0.0
