# Hostun sand: the paper's Table 2 (calibrated by CMA-ES on drained triaxial tests of
# Biarez & Hicher 1994), d50 from its Table 1; m, V, X from Taiebat & Dafalias (2008).
name: Hostun sand
source: "seed paper, Table 2 (k_n0 ... h) and Table 1 (d50); m, V, X: Taiebat & Dafalias (2008)"
parameters:
  kn0_N_per_mm: 417     # k_n0 [N/mm]
  ne: 0.04              # n_e [-]
  krR: 0.26             # k_rR [-]
  phi_c_deg: 31.3       # phi_c [deg]
  e_ref: 1.20           # e_ref [-]
  lambda: 0.43          # lambda [-]
  xi: 0.15              # xi [-]
  n_b: 1.31             # n_b [-]
  n_d: 2.58             # n_d [-]
  A_d: 0.66             # A_d [-]
  h: 5.34               # h [-]
  d50_mm: 1.30          # d50 [mm]
  m: 0.01               # m [-]
  V: 1000               # V [-]
  X: 0                  # X [-]
  p_ref_kPa: 100        # p_ref [kPa]
fabric:                 # isotropic (Table 1: "Isotropic")
  a20: 0.0
  a22: 0.0
  b22: 0.0
