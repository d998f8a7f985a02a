# Karlsruhe fine sand, calibrated, with the hardening scale m_kr_over_fn without memory (h_eff = h m k_r/f_n;
# docs/hardening_scale.md, docs/calibration_karlsruhe.md).
# m_kr_over_fn is kn_over_fn with h multiplied by m k_rR = 0.01 x 0.26 = 0.0026 (m and k_rR are fixed
# in the calibration), so the calibration of configs/calibrate_karlsruhe.yaml under m_kr_over_fn is
# the 2400-evaluation calibration under kn_over_fn (configs/sands/karlsruhe_fine_sand_calibrated_kn_over_fn.yaml)
# with h = 0.07680197986297756 / 0.0026: the same material to round-off (objective on the eight tests,
# metric of granlab.analysis.compare: 0.0934764367 under both scales).
# A fresh 360-evaluation run of the same protocol (docs/hardening_scale/karlsruhe/kn_over_fn/, seed 2026)
# reached 0.1244 and, resumed to 504 evaluations, did not improve (docs/hardening_scale.md).
# Calibration: TMD2, TMD5, TMD7, TMD10, TMD17, TMD20, TMD22, TMD25; freed kn0_N_per_mm, phi_c_deg, e_ref,
# lambda, xi, n_b, n_d, A_d, h; numerics rule bazant_oh_37, adaptive increments.
name: Karlsruhe fine sand (calibrated on TMD2, 5, 7, 10, 17, 20, 22, 25; hardening_scale m_kr_over_fn)
source: 'granlab calibrate configs/calibrate_karlsruhe.yaml: CMA-ES from configs/sands/karlsruhe_fine_sand.yaml,
  2400 evaluations under kn_over_fn, h rescaled to m_kr_over_fn (docs/calibration_karlsruhe.md)'
# index void ratios (they bound e0; granlab/parameters.py, Sand.e0_range): experiments/karlsruhe_fine_sand/SOURCE.md,
# "All specimens: Karlsruhe fine sand, ... e_max = 1.054, e_min = 0.677 (values from the papers / the Wang
# compilation)" (Wichtmann & Triantafyllidis; also the sidecars experiments/karlsruhe_fine_sand/TMD*.yaml)
e_min: 0.677
e_max: 1.054
parameters:
  kn0_N_per_mm: 35.15184168169957
  ne: 0.04
  krR: 0.26
  phi_c_deg: 31.375088443339685
  e_ref: 0.9766540256480127
  lambda: 0.018880194173194795
  xi: 0.4779368848253204
  n_b: 1.5127989136980762
  n_d: 1.7649924159572556
  A_d: 0.5676542114899115
  h: 29.539223024222135
  d50_mm: 0.14
  hardening_scale: m_kr_over_fn
  hardening_memory: none
fabric:
  a20: 0.0
  a22: 0.0
  b22: 0.0
