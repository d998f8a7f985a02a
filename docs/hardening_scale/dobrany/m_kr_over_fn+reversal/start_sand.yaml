name: dobrany (start of the study, hardening_scale m_kr_over_fn+reversal)
source: Karlsruhe calibration of the hardening study, k_n0 scaled by d50
parameters:
  kn0_N_per_mm: 526.8243237473376
  ne: 0.04
  krR: 0.26
  phi_c_deg: 31.51078998220394
  e_ref: 0.6377
  lambda: 0.04078439473106291
  xi: 0.16686465891312335
  n_b: 1.3663693076834793
  n_d: 1.1244020252067062
  A_d: 0.7740302550058127
  h: 1.6077307668254277
  hardening_scale: m_kr_over_fn
  d50_mm: 0.4641
  hardening_memory: reversal
fabric:
  a20: 0.0
  a22: 0.0
  b22: 0.0
