name: Karlsruhe fine sand (start of the study, hardening_scale none)
source: CSL fitted to TMD1-25 end states (experiments/karlsruhe_csl.py); other constants
  from the Hostun set of the seed paper, k_n0 scaled by d50
parameters:
  kn0_N_per_mm: 44.9
  ne: 0.04
  krR: 0.26
  phi_c_deg: 31.3
  e_ref: 0.9669
  lambda: 0.0247
  xi: 0.6307
  n_b: 1.31
  n_d: 2.58
  A_d: 0.66
  h: 1400.0
  d50_mm: 0.14
  hardening_scale: none
  hardening_memory: none
fabric:
  a20: 0.0
  a22: 0.0
  b22: 0.0
