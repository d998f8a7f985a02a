# Karlsruhe fine sand (provisional) (calibrated): obtained by granlab 0.1.0 calibrate configs/calibrate_karlsruhe_wide.yaml
# started from configs/sands/karlsruhe_fine_sand.yaml (kn0_N_per_mm = 44.9, phi_c_deg = 31.3, e_ref = 0.986, lambda = 0.0398, xi = 0.5, n_b = 1.31, n_d = 2.58, A_d = 0.66, h = 5.34);
# freed: kn0_N_per_mm in [5, 10000] (log), phi_c_deg in [26, 38] (linear), e_ref in [0.9, 1.3] (linear), lambda in [0.005, 0.5] (log), xi in [0.1, 1] (linear), n_b in [0.1, 5] (linear), n_d in [0.2, 8] (linear), A_d in [0.05, 5] (log), h in [0.01, 2000] (log);
# best: kn0_N_per_mm = 6736.51, phi_c_deg = 31.1675, e_ref = 0.963535, lambda = 0.00501906, xi = 0.860233, n_b = 1.64199, n_d = 0.918716, A_d = 0.69586, h = 0.0394906; objective (mean_nrmse, curves q_kPa: 1, eps_v: 1) = 0.0798944
# at generation 195, candidate 1; 2400 evaluations in 200 generations, budget of 2400 evaluations reached
# tests: TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22, TMD25 (run config karlsruhe_drained.yaml);
# numerics of the calibration: rule bazant_oh_37, d_eps 0.005
name: Karlsruhe fine sand (provisional) (calibrated)
source: 'granlab calibrate configs/calibrate_karlsruhe_wide.yaml: CMA-ES from configs/sands/karlsruhe_fine_sand.yaml,
  objective mean_nrmse = 0.0798944 on TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22,
  TMD25'
parameters:
  kn0_N_per_mm: 6736.5084859466
  ne: 0.04
  krR: 0.26
  phi_c_deg: 31.16748594657454
  e_ref: 0.9635349881655547
  lambda: 0.005019057945093774
  xi: 0.8602326621075614
  n_b: 1.6419856339277137
  n_d: 0.9187160011358391
  A_d: 0.6958595443949872
  h: 0.039490594546571244
  d50_mm: 0.14
fabric:
  a20: 0.0
  a22: 0.0
  b22: 0.0
