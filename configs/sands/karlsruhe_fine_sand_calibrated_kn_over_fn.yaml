# The calibration of 2026-12-15/16 under the former default hardening law (kn_over_fn, no memory),
# kept as an option; the default's is karlsruhe_fine_sand_calibrated.yaml.
# Karlsruhe fine sand, calibrated: obtained by granlab 0.1.0 calibrate configs/calibrate_karlsruhe.yaml
# started from configs/sands/karlsruhe_fine_sand.yaml (kn0_N_per_mm = 44.9, phi_c_deg = 31.3, e_ref = 0.986, lambda = 0.0398, xi = 0.5, n_b = 1.31, n_d = 2.58, A_d = 0.66, h = 0.1);
# freed: kn0_N_per_mm in [5, 1000] (log), phi_c_deg in [26, 38] (linear), e_ref in [0.9, 1.3] (linear), lambda in [0.005, 0.5] (log), xi in [0.1, 1] (linear), n_b in [0.1, 5] (linear), n_d in [0.2, 8] (linear), A_d in [0.05, 5] (log), h in [0.005, 50] (log);
# best: kn0_N_per_mm = 35.1518, phi_c_deg = 31.3751, e_ref = 0.976654, lambda = 0.0188802, xi = 0.477937, n_b = 1.5128, n_d = 1.76499, A_d = 0.567654, h = 0.076802; objective (mean_nrmse, curves q_kPa: 1, eps_v: 1) = 0.0962094
# at generation 199, candidate 5; 2400 evaluations in 200 generations, budget of 2400 evaluations reached
# tests: TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22, TMD25 (run config karlsruhe_drained.yaml);
# numerics of the calibration: rule bazant_oh_37, adaptive increments (error_tol 1e-2, d_eps at most 1e-2);
# 1200 evaluations, then resumed (--resume --budget 2400) after a change of the driver (first
# adaptive increment of a step 1e-2 of the largest) and of the contact-return retries
name: Karlsruhe fine sand (calibrated on TMD2, 5, 7, 10, 17, 20, 22, 25; hardening_scale kn_over_fn)
source: 'granlab calibrate configs/calibrate_karlsruhe.yaml: CMA-ES from configs/sands/karlsruhe_fine_sand.yaml,
  objective mean_nrmse = 0.0962094 on TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22,
  TMD25'
# index void ratios (they bound e0; granlab/parameters.py, Sand.e0_range): experiments/karlsruhe_fine_sand/SOURCE.md,
# "All specimens: Karlsruhe fine sand, ... e_max = 1.054, e_min = 0.677 (values from the papers / the Wang
# compilation)" (Wichtmann & Triantafyllidis; also the sidecars experiments/karlsruhe_fine_sand/TMD*.yaml)
e_min: 0.677
e_max: 1.054
parameters:
  kn0_N_per_mm: 35.15184168169957
  ne: 0.04
  krR: 0.26
  phi_c_deg: 31.375088443339685
  e_ref: 0.9766540256480127
  lambda: 0.018880194173194795
  xi: 0.4779368848253204
  n_b: 1.5127989136980762
  n_d: 1.7649924159572556
  A_d: 0.5676542114899115
  h: 0.07680197986297756
  hardening_scale: kn_over_fn
  hardening_memory: none
  d50_mm: 0.14
fabric:
  a20: 0.0
  a22: 0.0
  b22: 0.0
