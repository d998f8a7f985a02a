# Karlsruhe fine sand, calibrated with the default hardening law, k_rR and n_e free as well (the
# headline calibration, with them fixed: karlsruhe_fine_sand_calibrated.yaml): obtained by granlab 0.1.0 calibrate configs/calibrate_karlsruhe_krR_ne.yaml
# started from configs/sands/karlsruhe_fine_sand.yaml (kn0_N_per_mm = 44.9, phi_c_deg = 31.3, e_ref = 0.986, lambda = 0.0398, xi = 0.5, n_b = 1.31, n_d = 2.58, A_d = 0.66, h = 5.34, krR = 0.26, ne = 0.04);
# freed: kn0_N_per_mm in [5, 1000] (log), phi_c_deg in [26, 38] (linear), e_ref in [0.9, 1.3] (linear), lambda in [0.005, 0.5] (log), xi in [0.1, 1] (linear), n_b in [0.1, 5] (linear), n_d in [0.2, 8] (linear), A_d in [0.05, 5] (log), h in [0.2, 2000] (log), krR in [0.05, 5] (log), ne in [0, 0.9] (linear);
# best: kn0_N_per_mm = 43.1444, phi_c_deg = 30.932, e_ref = 0.993237, lambda = 0.0117801, xi = 0.908367, n_b = 1.95532, n_d = 0.938362, A_d = 0.673313, h = 0.20149, krR = 2.70731, ne = 0.731546; objective (mean_nrmse, curves q_kPa: 1, eps_v: 1) = 0.0517132
# at generation 200, candidate 7; 2400 evaluations in 200 generations, budget of 2400 evaluations reached
# tests: TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22, TMD25 (run config karlsruhe_drained.yaml);
# numerics of the calibration: rule bazant_oh_37, adaptive increments (error_tol 5e-3, d_eps at most 5e-3);
# 0 of 2400 evaluations failed, 14.4 min on 2 workers; h ended at the lower bound of its box
# (docs/calibration_karlsruhe.md)
name: Karlsruhe fine sand (calibrated on TMD2, 5, 7, 10, 17, 20, 22, 25; k_rR and n_e free)
source: 'granlab calibrate configs/calibrate_karlsruhe_krR_ne.yaml: CMA-ES from configs/sands/karlsruhe_fine_sand.yaml,
  objective mean_nrmse = 0.0517132 on TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22,
  TMD25'
# index void ratios (they bound e0; granlab/parameters.py, Sand.e0_range): experiments/karlsruhe_fine_sand/SOURCE.md,
# "All specimens: Karlsruhe fine sand, ... e_max = 1.054, e_min = 0.677 (values from the papers / the Wang
# compilation)" (Wichtmann & Triantafyllidis; also the sidecars experiments/karlsruhe_fine_sand/TMD*.yaml)
e_min: 0.677
e_max: 1.054
parameters:
  kn0_N_per_mm: 43.14440826886884
  ne: 0.7315462558902672
  krR: 2.707312598534392
  phi_c_deg: 30.932010398602383
  e_ref: 0.9932371797252492
  lambda: 0.011780080749844567
  xi: 0.9083671038854021
  n_b: 1.9553199727947936
  n_d: 0.9383617337015873
  A_d: 0.673312572767253
  h: 0.20148977765990705
  d50_mm: 0.14
fabric:
  a20: 0.0
  a22: 0.0
  b22: 0.0
