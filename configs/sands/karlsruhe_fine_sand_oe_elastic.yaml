# Karlsruhe fine sand: the start of the two-stage calibration (docs/calibration_karlsruhe.md,
# "Two stages: the contact stiffness from the oedometric unloading").
# - k_n0 and n_e: stage one, fitted to the unloading branches of the oedometric tests OE1, OE5,
#   OE9, OE12 (experiments/karlsruhe_elastic.py, with the other parameters of
#   karlsruhe_fine_sand_calibrated.yaml); k_rR: that set's. All three stay fixed in stage two.
# - the rest: the provisional set karlsruhe_fine_sand.yaml (which stage two frees).
name: Karlsruhe fine sand (k_n0, n_e from the oedometric unloading; provisional otherwise)
source: "k_n0, n_e: experiments/karlsruhe_elastic.py on OE1, OE5, OE9, OE12; k_rR: karlsruhe_fine_sand_calibrated.yaml; the rest: karlsruhe_fine_sand.yaml"
# index void ratios (they bound e0; granlab/parameters.py, Sand.e0_range): experiments/karlsruhe_fine_sand/SOURCE.md,
# "All specimens: Karlsruhe fine sand, ... e_max = 1.054, e_min = 0.677 (values from the papers / the Wang
# compilation)" (Wichtmann & Triantafyllidis; also the sidecars experiments/karlsruhe_fine_sand/TMD*.yaml)
e_min: 0.677
e_max: 1.054
parameters:
  kn0_N_per_mm: 21.75
  ne: 0.5649
  krR: 1.3818451396240172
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
