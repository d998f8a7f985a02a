# Cambria sand: the paper's Table 2 (calibrated on drained triaxial tests of Ochiai & Lade
# 1983), d50 from its Table 1; m, V, X from Taiebat & Dafalias (2008).
# k_rR > 1 gives a negative elastic Poisson ratio under the static hypothesis (nu ~ -0.22):
# the set is reproduced as published.
name: Cambria sand
source: "seed paper, Table 2 (k_n0 ... h, a20) and Table 1 (d50); m, V, X: Taiebat & Dafalias (2008)"
parameters:
  kn0_N_per_mm: 25.4
  ne: 0.85
  krR: 4.09
  phi_c_deg: 28.7
  e_ref: 2.54
  lambda: 0.30
  xi: 0.48
  n_b: 0.29
  n_d: 1.81
  A_d: 0.33
  h: 15.3
  d50_mm: 1.42
  m: 0.01
  V: 1000
  X: 0
  p_ref_kPa: 100
fabric:                 # cross-anisotropic (Table 1), a22 = b22 = 0
  a20: 0.2
  a22: 0.0
  b22: 0.0
