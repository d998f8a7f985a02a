# toyoura (start of the study, hardening_scale m_kr_over_fn) (calibrated): obtained by granlab 0.1.0 calibrate docs/hardening_scale/toyoura/m_kr_over_fn/calibrate.yaml
# started from docs/hardening_scale/toyoura/m_kr_over_fn/start_sand.yaml (kn0_N_per_mm = 32.8084, phi_c_deg = 33.956, e_ref = 1.046, lambda = 0.203257, xi = 0.102454, n_b = 0.987088, n_d = 3.64966, A_d = 0.466584, h = 37.3865);
# freed: kn0_N_per_mm in [5, 2000] (log), phi_c_deg in [26, 40] (linear), e_ref in [0.946, 1.596] (linear), lambda in [0.005, 0.5] (log), xi in [0.1, 1] (linear), n_b in [0.1, 5] (linear), n_d in [0.2, 8] (linear), A_d in [0.05, 5] (log), h in [0.769231, 7692.31] (log);
# best: kn0_N_per_mm = 19.6329, phi_c_deg = 30.2809, e_ref = 0.949532, lambda = 0.0289295, xi = 0.803884, n_b = 1.32971, n_d = 4.37412, A_d = 0.306575, h = 1222.54; objective (mean_nrmse, curves sigma_ratio: 1, eps_v: 1) = 0.202766
# at generation 11, candidate 7; 144 evaluations in 12 generations, budget of 144 evaluations reached
# tests: VI_TMD1, VI_TMD2, VI_TMD3, VI_TMD4, VI_TMD5, VI_TMD6 (run config ../../../../configs/toyoura_drained.yaml);
# numerics of the calibration: rule bazant_oh_37, d_eps 0.005
name: Toyoura sand (calibrated on VI_TMD1-6, hardening_scale m_kr_over_fn, 144 evaluations; docs/hardening_scale.md)
source: 'granlab calibrate docs/hardening_scale/toyoura/m_kr_over_fn/calibrate.yaml:
  CMA-ES from docs/hardening_scale/toyoura/m_kr_over_fn/start_sand.yaml,
  objective mean_nrmse = 0.202766 on VI_TMD1, VI_TMD2, VI_TMD3, VI_TMD4, VI_TMD5,
  VI_TMD6'
# index void ratios (they bound e0; granlab/parameters.py, Sand.e0_range): experiments/toyoura_verdugo_ishihara1996/
# SOURCE.md, "Material values given by the database for this file: Gs = 2.65, e_max = 0.977, e_min = 0.597"
# (the Wang 2026 database's Verdugo & Ishihara 1996 file; also the sidecars VI_TMD1-6.yaml)
e_min: 0.597
e_max: 0.977
parameters:
  kn0_N_per_mm: 19.632909383841703
  ne: 0.04
  krR: 0.26
  phi_c_deg: 30.280911383139493
  e_ref: 0.9495318554474286
  lambda: 0.028929518009955937
  xi: 0.8038843887456845
  n_b: 1.3297070936931517
  n_d: 4.374121929567383
  A_d: 0.30657532391170456
  h: 1222.5418826049802
  d50_mm: 0.2
  hardening_scale: m_kr_over_fn
  hardening_memory: none
fabric:
  a20: 0.0
  a22: 0.0
  b22: 0.0
