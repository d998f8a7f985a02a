# dobrany (start of the study, hardening_scale m_kr_over_fn+reversal) (calibrated): obtained by granlab 0.1.0 calibrate docs/hardening_scale/dobrany/m_kr_over_fn+reversal/calibrate.yaml
# started from docs/hardening_scale/dobrany/m_kr_over_fn+reversal/start_sand.yaml (kn0_N_per_mm = 526.824, phi_c_deg = 31.5108, e_ref = 0.6377, lambda = 0.0407844, xi = 0.166865, n_b = 1.36637, n_d = 1.1244, A_d = 0.77403, h = 1.60773);
# freed: kn0_N_per_mm in [5, 2000] (log), phi_c_deg in [26, 40] (linear), e_ref in [0.5377, 1.188] (linear), lambda in [0.005, 0.5] (log), xi in [0.1, 1] (linear), n_b in [0.1, 5] (linear), n_d in [0.2, 8] (linear), A_d in [0.05, 5] (log), h in [0.230769, 2307.69] (log);
# best: kn0_N_per_mm = 1001.35, phi_c_deg = 36.4401, e_ref = 0.644661, lambda = 0.0099724, xi = 0.105852, n_b = 1.33979, n_d = 2.46684, A_d = 0.387229, h = 0.943083; objective (mean_nrmse, curves q_kPa: 1, eps_v: 1) = 0.114679
# at generation 7, candidate 1; 144 evaluations in 12 generations, budget of 144 evaluations reached
# tests: CID1, CID2, CID3 (run config ../../../../configs/dobrany_drained.yaml);
# numerics of the calibration: rule bazant_oh_37, d_eps 0.005
name: dobrany (start of the study, hardening_scale m_kr_over_fn+reversal) (calibrated)
source: 'granlab calibrate docs/hardening_scale/dobrany/m_kr_over_fn+reversal/calibrate.yaml:
  CMA-ES from docs/hardening_scale/dobrany/m_kr_over_fn+reversal/start_sand.yaml,
  objective mean_nrmse = 0.114679 on CID1, CID2, CID3'
parameters:
  kn0_N_per_mm: 1001.3532909691806
  ne: 0.04
  krR: 0.26
  phi_c_deg: 36.440125128432854
  e_ref: 0.6446609724098963
  lambda: 0.009972398409539576
  xi: 0.10585230025311905
  n_b: 1.339786066023796
  n_d: 2.466840011435894
  A_d: 0.38722907086132125
  h: 0.9430826815657517
  hardening_scale: m_kr_over_fn
  d50_mm: 0.4641
  hardening_memory: reversal
fabric:
  a20: 0.0
  a22: 0.0
  b22: 0.0
