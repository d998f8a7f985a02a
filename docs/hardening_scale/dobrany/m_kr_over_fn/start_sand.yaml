name: dobrany (start of the study, hardening_scale m_kr_over_fn)
source: Karlsruhe calibration of the hardening study, k_n0 scaled by d50
parameters:
  kn0_N_per_mm: 76.13197931138924
  ne: 0.04
  krR: 0.26
  phi_c_deg: 33.955977688076
  e_ref: 0.6377
  lambda: 0.20325734772800824
  xi: 0.1024535844584815
  n_b: 0.987087988551634
  n_d: 3.6496623368254806
  A_d: 0.4665840913112184
  h: 37.3865203490681
  d50_mm: 0.4641
  hardening_scale: m_kr_over_fn
  hardening_memory: none
fabric:
  a20: 0.0
  a22: 0.0
  b22: 0.0
