# Karlsruhe fine sand, calibrated with the default hardening law on the second protocol (the eight
# drained tests and TMU3), k_rR and n_e free as well (the headline calibration, drained only:
# karlsruhe_fine_sand_calibrated.yaml): obtained by granlab 0.1.0 calibrate configs/calibrate_karlsruhe_mixed_krR_ne.yaml
# started from configs/sands/karlsruhe_fine_sand.yaml (kn0_N_per_mm = 44.9, phi_c_deg = 31.3, e_ref = 0.986, lambda = 0.0398, xi = 0.5, n_b = 1.31, n_d = 2.58, A_d = 0.66, h = 5.34, krR = 0.26, ne = 0.04);
# freed: kn0_N_per_mm in [5, 1000] (log), phi_c_deg in [26, 38] (linear), e_ref in [0.9, 1.3] (linear), lambda in [0.005, 0.5] (log), xi in [0.1, 1] (linear), n_b in [0.1, 5] (linear), n_d in [0.2, 8] (linear), A_d in [0.05, 5] (log), h in [0.2, 2000] (log), krR in [0.05, 5] (log), ne in [0, 0.9] (linear);
# best: kn0_N_per_mm = 5.04452, phi_c_deg = 30.854, e_ref = 0.987622, lambda = 0.00870487, xi = 0.996318, n_b = 1.89875, n_d = 1.87675, A_d = 0.553973, h = 1.2049, krR = 4.45586, ne = 0.689452; objective (mean_nrmse, curves q_kPa: 1, eps_v: 1; undrained q_kPa: 1, p_kPa: 1) = 0.0574228
# at generation 196, candidate 4; 2400 evaluations in 200 generations, budget of 2400 evaluations reached
# tests: TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22, TMD25, TMU3 (run config karlsruhe_drained_undrained.yaml);
# numerics of the calibration: rule bazant_oh_37, adaptive increments (error_tol 5e-3, d_eps at most 5e-3);
# 1 of 2400 evaluations failed, 8.4 min on 2 workers; k_n0 ended at the lower bound of its box and
# xi near its upper bound (docs/calibration_karlsruhe.md)
name: Karlsruhe fine sand (calibrated on TMD2, 5, 7, 10, 17, 20, 22, 25 and TMU3; k_rR and n_e free)
source: 'granlab calibrate configs/calibrate_karlsruhe_mixed_krR_ne.yaml: CMA-ES from
  configs/sands/karlsruhe_fine_sand.yaml, objective mean_nrmse = 0.0574228
  on TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22, TMD25, TMU3'
# index void ratios (they bound e0; granlab/parameters.py, Sand.e0_range): experiments/karlsruhe_fine_sand/SOURCE.md,
# "All specimens: Karlsruhe fine sand, ... e_max = 1.054, e_min = 0.677 (values from the papers / the Wang
# compilation)" (Wichtmann & Triantafyllidis; also the sidecars experiments/karlsruhe_fine_sand/TMD*.yaml)
e_min: 0.677
e_max: 1.054
parameters:
  kn0_N_per_mm: 5.044516692535616
  ne: 0.6894515382218072
  krR: 4.455860383119688
  phi_c_deg: 30.854027689121786
  e_ref: 0.9876221028725253
  lambda: 0.008704870367164061
  xi: 0.9963176619763
  n_b: 1.8987521440083768
  n_d: 1.8767480674672352
  A_d: 0.5539726965133694
  h: 1.2048963698304516
  d50_mm: 0.14
fabric:
  a20: 0.0
  a22: 0.0
  b22: 0.0
