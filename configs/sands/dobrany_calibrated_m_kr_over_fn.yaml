# dobrany (start of the study, hardening_scale m_kr_over_fn) (calibrated): obtained by granlab 0.1.0 calibrate docs/hardening_scale/dobrany/m_kr_over_fn/calibrate.yaml
# started from docs/hardening_scale/dobrany/m_kr_over_fn/start_sand.yaml (kn0_N_per_mm = 76.132, phi_c_deg = 33.956, e_ref = 0.6377, lambda = 0.203257, xi = 0.102454, n_b = 0.987088, n_d = 3.64966, A_d = 0.466584, h = 37.3865);
# freed: kn0_N_per_mm in [5, 2000] (log), phi_c_deg in [26, 40] (linear), e_ref in [0.5377, 1.188] (linear), lambda in [0.005, 0.5] (log), xi in [0.1, 1] (linear), n_b in [0.1, 5] (linear), n_d in [0.2, 8] (linear), A_d in [0.05, 5] (log), h in [0.769231, 7692.31] (log);
# best: kn0_N_per_mm = 57.898, phi_c_deg = 34.6715, e_ref = 0.667849, lambda = 0.0052195, xi = 0.113556, n_b = 1.94435, n_d = 2.9494, A_d = 0.30452, h = 51.2594; objective (mean_nrmse, curves q_kPa: 1, eps_v: 1) = 0.0862452
# at generation 6, candidate 8; 144 evaluations in 12 generations, budget of 144 evaluations reached
# tests: CID1, CID2, CID3 (run config ../../../../configs/dobrany_drained.yaml);
# numerics of the calibration: rule bazant_oh_37, d_eps 0.005
name: Dobrany sand (calibrated on CID1-3, hardening_scale m_kr_over_fn, 144 evaluations; docs/hardening_scale.md)
source: 'granlab calibrate docs/hardening_scale/dobrany/m_kr_over_fn/calibrate.yaml:
  CMA-ES from docs/hardening_scale/dobrany/m_kr_over_fn/start_sand.yaml,
  objective mean_nrmse = 0.0862452 on CID1, CID2, CID3'
parameters:
  kn0_N_per_mm: 57.8979720414607
  ne: 0.04
  krR: 0.26
  phi_c_deg: 34.67149784404792
  e_ref: 0.667848576403334
  lambda: 0.005219504050987218
  xi: 0.1135564926809007
  n_b: 1.9443475346409937
  n_d: 2.9493991335002794
  A_d: 0.3045199282993613
  h: 51.25936971412477
  d50_mm: 0.4641
  hardening_scale: m_kr_over_fn
  hardening_memory: none
fabric:
  a20: 0.0
  a22: 0.0
  b22: 0.0
