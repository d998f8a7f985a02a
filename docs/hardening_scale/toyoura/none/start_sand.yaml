name: toyoura (start of the study, hardening_scale none)
source: Karlsruhe calibration of the hardening study, k_n0 scaled by d50
parameters:
  kn0_N_per_mm: 43.4999553535264
  ne: 0.04
  krR: 0.26
  phi_c_deg: 30.339842012490536
  e_ref: 1.046
  lambda: 0.03957715829566507
  xi: 0.5139070337906131
  n_b: 1.8767713070808412
  n_d: 0.4026606840809537
  A_d: 0.8184534011940495
  h: 538.9424117199746
  d50_mm: 0.2
  hardening_scale: none
  hardening_memory: none
fabric:
  a20: 0.0
  a22: 0.0
  b22: 0.0
