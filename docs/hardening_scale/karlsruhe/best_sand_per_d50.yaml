name: Karlsruhe fine sand (start of the study, hardening_scale none) (calibrated),
  rescaled to hardening_scale per_d50
source: 'granlab calibrate docs/hardening_scale/karlsruhe/none/calibrate.yaml:
  CMA-ES from docs/hardening_scale/karlsruhe/none/start_sand.yaml,
  objective mean_nrmse = 0.0872925 on TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22,
  TMD25'
parameters:
  kn0_N_per_mm: 30.449968747468485
  ne: 0.04
  krR: 0.26
  phi_c_deg: 30.339842012490536
  e_ref: 1.0154482041298634
  lambda: 0.03957715829566507
  xi: 0.5139070337906131
  n_b: 1.8767713070808412
  n_d: 0.4026606840809537
  A_d: 0.8184534011940495
  h: 75.45193764079646
  d50_mm: 0.14
  hardening_scale: per_d50
  hardening_memory: none
fabric:
  a20: 0.0
  a22: 0.0
  b22: 0.0
