name: Karlsruhe fine sand (start of the study, hardening_scale kn_over_fn) (calibrated),
  rescaled to hardening_scale m_kr_over_fn
source: 'granlab calibrate docs/hardening_scale/karlsruhe/kn_over_fn/calibrate.yaml:
  CMA-ES from docs/hardening_scale/karlsruhe/kn_over_fn/start_sand.yaml,
  objective mean_nrmse = 0.124403 on TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22,
  TMD25'
parameters:
  kn0_N_per_mm: 22.96590627794547
  ne: 0.04
  krR: 0.26
  phi_c_deg: 33.955977688076
  e_ref: 1.1776603611971355
  lambda: 0.20325734772800824
  xi: 0.1024535844584815
  n_b: 0.987087988551634
  n_d: 3.6496623368254806
  A_d: 0.4665840913112184
  h: 37.3865203490681
  d50_mm: 0.14
  hardening_scale: m_kr_over_fn
  hardening_memory: none
fabric:
  a20: 0.0
  a22: 0.0
  b22: 0.0
