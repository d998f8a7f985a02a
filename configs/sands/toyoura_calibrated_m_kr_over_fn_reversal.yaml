# toyoura (start of the study, hardening_scale m_kr_over_fn+reversal) (calibrated): obtained by granlab 0.1.0 calibrate docs/hardening_scale/toyoura/m_kr_over_fn+reversal/calibrate.yaml
# started from docs/hardening_scale/toyoura/m_kr_over_fn+reversal/start_sand.yaml (kn0_N_per_mm = 227.031, phi_c_deg = 31.5108, e_ref = 1.046, lambda = 0.0407844, xi = 0.166865, n_b = 1.36637, n_d = 1.1244, A_d = 0.77403, h = 1.60773);
# freed: kn0_N_per_mm in [5, 2000] (log), phi_c_deg in [26, 40] (linear), e_ref in [0.946, 1.596] (linear), lambda in [0.005, 0.5] (log), xi in [0.1, 1] (linear), n_b in [0.1, 5] (linear), n_d in [0.2, 8] (linear), A_d in [0.05, 5] (log), h in [0.230769, 2307.69] (log);
# best: kn0_N_per_mm = 753.732, phi_c_deg = 29.4344, e_ref = 1.01361, lambda = 0.134865, xi = 0.113848, n_b = 0.928699, n_d = 5.75033, A_d = 0.617795, h = 0.246125; objective (mean_nrmse, curves sigma_ratio: 1, eps_v: 1) = 0.15478
# at generation 6, candidate 11; 144 evaluations in 12 generations, budget of 144 evaluations reached
# tests: VI_TMD1, VI_TMD2, VI_TMD3, VI_TMD4, VI_TMD5, VI_TMD6 (run config ../../../../configs/toyoura_drained.yaml);
# numerics of the calibration: rule bazant_oh_37, d_eps 0.005
name: Toyoura sand (calibrated on VI_TMD1-6, the default hardening law m_kr_over_fn with the reversal memory, 144 evaluations; docs/hardening_scale.md)
source: 'granlab calibrate docs/hardening_scale/toyoura/m_kr_over_fn+reversal/calibrate.yaml:
  CMA-ES from docs/hardening_scale/toyoura/m_kr_over_fn+reversal/start_sand.yaml,
  objective mean_nrmse = 0.15478 on VI_TMD1, VI_TMD2, VI_TMD3, VI_TMD4, VI_TMD5, VI_TMD6'
# index void ratios (they bound e0; granlab/parameters.py, Sand.e0_range): experiments/toyoura_verdugo_ishihara1996/
# SOURCE.md, "Material values given by the database for this file: Gs = 2.65, e_max = 0.977, e_min = 0.597"
# (the Wang 2026 database's Verdugo & Ishihara 1996 file; also the sidecars VI_TMD1-6.yaml)
e_min: 0.597
e_max: 0.977
parameters:
  kn0_N_per_mm: 753.7322047132345
  ne: 0.04
  krR: 0.26
  phi_c_deg: 29.434415009502068
  e_ref: 1.013606034831273
  lambda: 0.13486470277572846
  xi: 0.11384823025569855
  n_b: 0.9286988952278513
  n_d: 5.7503334800107275
  A_d: 0.6177951143016367
  h: 0.24612506626908934
  hardening_scale: m_kr_over_fn
  d50_mm: 0.2
  hardening_memory: reversal
fabric:
  a20: 0.0
  a22: 0.0
  b22: 0.0
