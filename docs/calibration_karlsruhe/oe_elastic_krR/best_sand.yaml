# Karlsruhe fine sand (k_n0, n_e from the oedometric unloading; provisional otherwise) (calibrated): obtained by granlab 0.1.0 calibrate configs/calibrate_karlsruhe_oe_elastic_krR.yaml
# started from configs/sands/karlsruhe_fine_sand_oe_elastic.yaml (phi_c_deg = 31.3, e_ref = 0.986, lambda = 0.0398, xi = 0.5, n_b = 1.31, n_d = 2.58, A_d = 0.66, h = 5.34, krR = 1.38185);
# freed: phi_c_deg in [26, 38] (linear), e_ref in [0.9, 1.3] (linear), lambda in [0.005, 0.5] (log), xi in [0.1, 1] (linear), n_b in [0.1, 5] (linear), n_d in [0.2, 8] (linear), A_d in [0.05, 5] (log), h in [0.01, 2000] (log), krR in [0.05, 5] (log);
# best: phi_c_deg = 30.9299, e_ref = 0.982377, lambda = 0.0072655, xi = 0.999258, n_b = 1.86396, n_d = 0.981921, A_d = 0.671013, h = 0.320927, krR = 4.31449; objective (mean_nrmse, curves q_kPa: 1, eps_v: 1) = 0.0556183
# at generation 164, candidate 5; 2400 evaluations in 200 generations, budget of 2400 evaluations reached
# tests: TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22, TMD25 (run config karlsruhe_drained.yaml);
# numerics of the calibration: rule bazant_oh_37, d_eps 0.005
name: Karlsruhe fine sand (k_n0, n_e from the oedometric unloading; provisional otherwise)
  (calibrated)
source: 'granlab calibrate configs/calibrate_karlsruhe_oe_elastic_krR.yaml: CMA-ES
  from configs/sands/karlsruhe_fine_sand_oe_elastic.yaml, objective mean_nrmse
  = 0.0556183 on TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22, TMD25'
parameters:
  kn0_N_per_mm: 21.75
  ne: 0.5649
  krR: 4.314487490945256
  phi_c_deg: 30.929926733554147
  e_ref: 0.9823765668028555
  lambda: 0.007265495226553241
  xi: 0.9992582931211619
  n_b: 1.8639642602298365
  n_d: 0.9819205067659948
  A_d: 0.6710134856646036
  h: 0.32092709966283983
  d50_mm: 0.14
fabric:
  a20: 0.0
  a22: 0.0
  b22: 0.0
