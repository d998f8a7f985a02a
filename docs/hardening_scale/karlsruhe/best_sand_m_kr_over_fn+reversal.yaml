name: Karlsruhe fine sand (start of the study, hardening_scale kn_over_fn+reversal)
  (calibrated), rescaled to hardening_scale m_kr_over_fn+reversal
source: 'granlab calibrate docs/hardening_scale/karlsruhe/kn_over_fn+reversal/calibrate.yaml:
  CMA-ES from docs/hardening_scale/karlsruhe/kn_over_fn+reversal/start_sand.yaml,
  objective mean_nrmse = 0.0874423 on TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22,
  TMD25'
parameters:
  kn0_N_per_mm: 158.92136462966445
  ne: 0.04
  krR: 0.26
  phi_c_deg: 31.51078998220394
  e_ref: 0.9974774255963292
  lambda: 0.04078439473106291
  xi: 0.16686465891312335
  n_b: 1.3663693076834793
  n_d: 1.1244020252067062
  A_d: 0.7740302550058127
  h: 1.6077307668254277
  hardening_scale: m_kr_over_fn
  d50_mm: 0.14
  hardening_memory: reversal
fabric:
  a20: 0.0
  a22: 0.0
  b22: 0.0
