# dobrany (start of the study, hardening_scale none) (calibrated): obtained by granlab 0.1.0 calibrate docs/hardening_scale/dobrany/none/calibrate.yaml
# started from docs/hardening_scale/dobrany/none/start_sand.yaml (kn0_N_per_mm = 100.942, phi_c_deg = 30.3398, e_ref = 0.6377, lambda = 0.0395772, xi = 0.513907, n_b = 1.87677, n_d = 0.402661, A_d = 0.818453, h = 162.577);
# freed: kn0_N_per_mm in [5, 2000] (log), phi_c_deg in [26, 40] (linear), e_ref in [0.5377, 1.188] (linear), lambda in [0.005, 0.5] (log), xi in [0.1, 1] (linear), n_b in [0.1, 5] (linear), n_d in [0.2, 8] (linear), A_d in [0.05, 5] (log), h in [20, 10000] (log);
# best: kn0_N_per_mm = 257.503, phi_c_deg = 31.0031, e_ref = 0.709743, lambda = 0.0261612, xi = 0.573424, n_b = 2.34444, n_d = 2.35447, A_d = 0.337077, h = 322.788; objective (mean_nrmse, curves q_kPa: 1, eps_v: 1) = 0.112768
# at generation 8, candidate 4; 144 evaluations in 12 generations, budget of 144 evaluations reached
# tests: CID1, CID2, CID3 (run config ../../../../configs/dobrany_drained.yaml);
# numerics of the calibration: rule bazant_oh_37, d_eps 0.005
name: Dobrany sand (calibrated on CID1-3, hardening_scale none, 144 evaluations; docs/hardening_scale.md)
source: 'granlab calibrate docs/hardening_scale/dobrany/none/calibrate.yaml:
  CMA-ES from docs/hardening_scale/dobrany/none/start_sand.yaml,
  objective mean_nrmse = 0.112768 on CID1, CID2, CID3'
parameters:
  kn0_N_per_mm: 257.50314071451805
  ne: 0.04
  krR: 0.26
  phi_c_deg: 31.00314616051384
  e_ref: 0.7097427563796246
  lambda: 0.026161212195982733
  xi: 0.5734241673139858
  n_b: 2.3444391112280143
  n_d: 2.3544680883731
  A_d: 0.33707695106794355
  h: 322.78825417186556
  d50_mm: 0.4641
  hardening_scale: none
  hardening_memory: none
fabric:
  a20: 0.0
  a22: 0.0
  b22: 0.0
