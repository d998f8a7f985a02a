# Karlsruhe fine sand (k_n0, n_e from the oedometric unloading; provisional otherwise) (calibrated): obtained by granlab 0.1.0 calibrate configs/calibrate_karlsruhe_oe_elastic.yaml
# started from configs/sands/karlsruhe_fine_sand_oe_elastic.yaml (phi_c_deg = 31.3, e_ref = 0.986, lambda = 0.0398, xi = 0.5, n_b = 1.31, n_d = 2.58, A_d = 0.66, h = 5.34);
# freed: phi_c_deg in [26, 38] (linear), e_ref in [0.9, 1.3] (linear), lambda in [0.005, 0.5] (log), xi in [0.1, 1] (linear), n_b in [0.1, 5] (linear), n_d in [0.2, 8] (linear), A_d in [0.05, 5] (log), h in [0.01, 2000] (log);
# best: phi_c_deg = 30.9591, e_ref = 0.982477, lambda = 0.00734352, xi = 0.996245, n_b = 1.86304, n_d = 0.989214, A_d = 0.672396, h = 1.00812; objective (mean_nrmse, curves q_kPa: 1, eps_v: 1) = 0.0560943
# at generation 191, candidate 6; 2400 evaluations in 200 generations, budget of 2400 evaluations reached
# tests: TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22, TMD25 (run config karlsruhe_drained.yaml);
# numerics of the calibration: rule bazant_oh_37, d_eps 0.005
name: Karlsruhe fine sand (k_n0, n_e from the oedometric unloading; provisional otherwise)
  (calibrated)
source: 'granlab calibrate configs/calibrate_karlsruhe_oe_elastic.yaml: CMA-ES from
  configs/sands/karlsruhe_fine_sand_oe_elastic.yaml, objective mean_nrmse
  = 0.0560943 on TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22, TMD25'
parameters:
  kn0_N_per_mm: 21.75
  ne: 0.5649
  krR: 1.3818451396240172
  phi_c_deg: 30.959063935628635
  e_ref: 0.9824774197318168
  lambda: 0.00734352365058343
  xi: 0.9962449553860317
  n_b: 1.8630380065445673
  n_d: 0.9892135556901374
  A_d: 0.6723960737828929
  h: 1.008116277762906
  d50_mm: 0.14
fabric:
  a20: 0.0
  a22: 0.0
  b22: 0.0
