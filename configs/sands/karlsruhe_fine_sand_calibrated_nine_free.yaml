# The headline calibration until 2026-12-20 (nine free parameters, configs/calibrate_karlsruhe.yaml);
# since then configs/sands/karlsruhe_fine_sand_calibrated.yaml holds the drained-only calibration
# with k_rR and n_e free and wider boxes (configs/calibrate_karlsruhe_krR_ne_wide.yaml).
# Karlsruhe fine sand, calibrated with the default hardening law (m_kr_over_fn with the reversal
# memory; the former default's calibration: karlsruhe_fine_sand_calibrated_kn_over_fn.yaml): obtained by granlab 0.1.0 calibrate configs/calibrate_karlsruhe.yaml
# started from configs/sands/karlsruhe_fine_sand.yaml (kn0_N_per_mm = 44.9, phi_c_deg = 31.3, e_ref = 0.986, lambda = 0.0398, xi = 0.5, n_b = 1.31, n_d = 2.58, A_d = 0.66, h = 5.34);
# freed: kn0_N_per_mm in [5, 1000] (log), phi_c_deg in [26, 38] (linear), e_ref in [0.9, 1.3] (linear), lambda in [0.005, 0.5] (log), xi in [0.1, 1] (linear), n_b in [0.1, 5] (linear), n_d in [0.2, 8] (linear), A_d in [0.05, 5] (log), h in [0.2, 2000] (log);
# best: kn0_N_per_mm = 965.209, phi_c_deg = 31.1677, e_ref = 0.964008, lambda = 0.005431, xi = 0.841668, n_b = 1.64001, n_d = 0.903297, A_d = 0.699706, h = 0.281398; objective (mean_nrmse, curves q_kPa: 1, eps_v: 1) = 0.0800011
# at generation 199, candidate 7; 2400 evaluations in 200 generations, budget of 2400 evaluations reached
# tests: TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22, TMD25 (run config karlsruhe_drained.yaml);
# numerics of the calibration: rule bazant_oh_37, adaptive increments (error_tol 5e-3, d_eps at most 5e-3);
# 0 of 2400 evaluations failed, 26.4 min on 2 workers (docs/calibration_karlsruhe.md)
name: Karlsruhe fine sand (calibrated on TMD2, 5, 7, 10, 17, 20, 22, 25)
source: 'granlab calibrate configs/calibrate_karlsruhe.yaml: CMA-ES from configs/sands/karlsruhe_fine_sand.yaml,
  objective mean_nrmse = 0.0800011 on TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22,
  TMD25'
# index void ratios (they bound e0; granlab/parameters.py, Sand.e0_range): experiments/karlsruhe_fine_sand/SOURCE.md,
# "All specimens: Karlsruhe fine sand, ... e_max = 1.054, e_min = 0.677 (values from the papers / the Wang
# compilation)" (Wichtmann & Triantafyllidis; also the sidecars experiments/karlsruhe_fine_sand/TMD*.yaml)
e_min: 0.677
e_max: 1.054
parameters:
  kn0_N_per_mm: 965.2088641876812
  ne: 0.04
  krR: 0.26
  phi_c_deg: 31.16772324225676
  e_ref: 0.9640079742720747
  lambda: 0.005430999624942172
  xi: 0.8416683168313825
  n_b: 1.6400121234364209
  n_d: 0.9032973457989744
  A_d: 0.6997057277991299
  h: 0.2813984920738717
  d50_mm: 0.14
fabric:
  a20: 0.0
  a22: 0.0
  b22: 0.0
