# toyoura (start of the study, hardening_scale none) (calibrated): obtained by granlab 0.1.0 calibrate docs/hardening_scale/toyoura/none/calibrate.yaml
# started from docs/hardening_scale/toyoura/none/start_sand.yaml (kn0_N_per_mm = 43.5, phi_c_deg = 30.3398, e_ref = 1.046, lambda = 0.0395772, xi = 0.513907, n_b = 1.87677, n_d = 0.402661, A_d = 0.818453, h = 377.26);
# freed: kn0_N_per_mm in [5, 2000] (log), phi_c_deg in [26, 40] (linear), e_ref in [0.946, 1.596] (linear), lambda in [0.005, 0.5] (log), xi in [0.1, 1] (linear), n_b in [0.1, 5] (linear), n_d in [0.2, 8] (linear), A_d in [0.05, 5] (log), h in [20, 10000] (log);
# best: kn0_N_per_mm = 61.1101, phi_c_deg = 29.94, e_ref = 0.949037, lambda = 0.0507289, xi = 0.121674, n_b = 0.805589, n_d = 2.14503, A_d = 0.474859, h = 724.596; objective (mean_nrmse, curves sigma_ratio: 1, eps_v: 1) = 0.25617
# at generation 11, candidate 10; 144 evaluations in 12 generations, budget of 144 evaluations reached
# tests: VI_TMD1, VI_TMD2, VI_TMD3, VI_TMD4, VI_TMD5, VI_TMD6 (run config ../../../../configs/toyoura_drained.yaml);
# numerics of the calibration: rule bazant_oh_37, d_eps 0.005
name: Toyoura sand (calibrated on VI_TMD1-6, hardening_scale none, 144 evaluations; docs/hardening_scale.md)
source: 'granlab calibrate docs/hardening_scale/toyoura/none/calibrate.yaml:
  CMA-ES from docs/hardening_scale/toyoura/none/start_sand.yaml,
  objective mean_nrmse = 0.25617 on VI_TMD1, VI_TMD2, VI_TMD3, VI_TMD4, VI_TMD5, VI_TMD6'
# index void ratios (they bound e0; granlab/parameters.py, Sand.e0_range): experiments/toyoura_verdugo_ishihara1996/
# SOURCE.md, "Material values given by the database for this file: Gs = 2.65, e_max = 0.977, e_min = 0.597"
# (the Wang 2026 database's Verdugo & Ishihara 1996 file; also the sidecars VI_TMD1-6.yaml)
e_min: 0.597
e_max: 0.977
parameters:
  kn0_N_per_mm: 61.110080551202756
  ne: 0.04
  krR: 0.26
  phi_c_deg: 29.9399710741104
  e_ref: 0.9490369208604287
  lambda: 0.050728908258489115
  xi: 0.12167353848786389
  n_b: 0.8055889723254261
  n_d: 2.145030455829034
  A_d: 0.47485916296871034
  h: 724.5955819605009
  d50_mm: 0.2
  hardening_scale: none
  hardening_memory: none
fabric:
  a20: 0.0
  a22: 0.0
  b22: 0.0
