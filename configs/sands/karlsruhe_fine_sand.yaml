# Karlsruhe fine sand: a PROVISIONAL set, not a calibration.
# - critical state line (e_ref, lambda, xi): least-squares fit to the end states (eps_a >= 20 %)
#   of the drained tests TMD1-25 by experiments/karlsruhe_csl.py (rms 0.023 in e);
# - contact parameters: Hostun's (paper Table 2; h under the default hardening law, m_kr_over_fn
#   with the reversal memory), with k_n0 scaled by d50 (0.14 / 1.30) so that
#   the elastic moduli K = (N/V) l^2 k_n / 9 stay those of the Hostun set;
# - d50 = 0.14 mm (Wichtmann & Triantafyllidis 2016).
# The calibration of this sand (granlab calibrate) replaces it.
name: Karlsruhe fine sand (provisional)
source: "CSL fitted to TMD1-25 end states (experiments/karlsruhe_csl.py); other constants from the Hostun set of the seed paper, k_n0 scaled by d50"
# index void ratios (they bound e0; granlab/parameters.py, Sand.e0_range): experiments/karlsruhe_fine_sand/SOURCE.md,
# "All specimens: Karlsruhe fine sand, ... e_max = 1.054, e_min = 0.677 (values from the papers / the Wang
# compilation)" (Wichtmann & Triantafyllidis; also the sidecars experiments/karlsruhe_fine_sand/TMD*.yaml)
e_min: 0.677
e_max: 1.054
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
  h: 5.34
  d50_mm: 0.14
fabric: {a20: 0.0, a22: 0.0, b22: 0.0}
