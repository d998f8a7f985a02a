# Karlsruhe fine sand, calibrated on the eight drained tests with the default hardening law, k_rR and n_e
# free and wide boxes (the headline set since 2026-12-20; the nine-parameter set before it:
# karlsruhe_fine_sand_calibrated_nine_free.yaml): obtained by granlab 0.1.0 calibrate configs/calibrate_karlsruhe_krR_ne_wide.yaml
# started from configs/sands/karlsruhe_fine_sand.yaml (kn0_N_per_mm = 44.9, phi_c_deg = 31.3, e_ref = 0.986, lambda = 0.0398, xi = 0.5, n_b = 1.31, n_d = 2.58, A_d = 0.66, h = 5.34, krR = 0.26, ne = 0.04);
# freed: kn0_N_per_mm in [5, 10000] (log), phi_c_deg in [26, 38] (linear), e_ref in [0.9, 1.3] (linear), lambda in [0.005, 0.5] (log), xi in [0.1, 1] (linear), n_b in [0.1, 5] (linear), n_d in [0.2, 8] (linear), A_d in [0.05, 5] (log), h in [0.01, 2000] (log), krR in [0.05, 5] (log), ne in [0, 0.9] (linear);
# best: kn0_N_per_mm = 118.182, phi_c_deg = 30.9709, e_ref = 1.01311, lambda = 0.0271596, xi = 0.613196, n_b = 1.94711, n_d = 0.891505, A_d = 0.683161, h = 0.138694, krR = 1.38185, ne = 0.756631; objective (mean_nrmse, curves q_kPa: 1, eps_v: 1) = 0.0515927
# at generation 200, candidate 6; 2400 evaluations in 200 generations, budget of 2400 evaluations reached
# tests: TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22, TMD25 (run config karlsruhe_drained.yaml);
# numerics of the calibration: rule bazant_oh_37, adaptive increments (error_tol 5e-3, d_eps at most 5e-3);
# 3 of 2400 evaluations failed (folds), 36.8 min on 2 workers beside other jobs (docs/calibration_karlsruhe.md)
name: Karlsruhe fine sand (calibrated on TMD2, 5, 7, 10, 17, 20, 22, 25; k_rR and n_e free)
source: 'granlab calibrate configs/calibrate_karlsruhe_krR_ne_wide.yaml: CMA-ES from configs/sands/karlsruhe_fine_sand.yaml,
  objective mean_nrmse = 0.0515927 on TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22,
  TMD25'
# index void ratios (they bound e0; granlab/parameters.py, Sand.e0_range): experiments/karlsruhe_fine_sand/SOURCE.md,
# "All specimens: Karlsruhe fine sand, ... e_max = 1.054, e_min = 0.677 (values from the papers / the Wang
# compilation)" (Wichtmann & Triantafyllidis; also the sidecars experiments/karlsruhe_fine_sand/TMD*.yaml)
e_min: 0.677
e_max: 1.054
parameters:
  kn0_N_per_mm: 118.18162941005693
  ne: 0.7566305347610678
  krR: 1.3818451396240172
  phi_c_deg: 30.970916329622323
  e_ref: 1.0131098588727108
  lambda: 0.02715960742799941
  xi: 0.6131956962327826
  n_b: 1.9471124957469348
  n_d: 0.8915053121288534
  A_d: 0.6831613513790875
  h: 0.13869431935215001
  d50_mm: 0.14
fabric:
  a20: 0.0
  a22: 0.0
  b22: 0.0
