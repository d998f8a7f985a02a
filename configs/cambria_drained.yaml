# The paper's Cambria sand programme (Table 1: p0 = 50-400 kPa, e0 = 0.535,
# cross-anisotropic; Ochiai & Lade 1983): loading parallel (omega = 0 deg) and
# perpendicular (omega = 90 deg) to the deposition direction.  The measured curves
# are not public: this config runs without experiments.  Compare Fig. 3 of the paper.
title: "Cambria sand, drained triaxial compression at omega = 0 and 90 deg (paper Fig. 3 programme)"
sand: cambria
numerics:
  rule: bazant_oh_37      # the paper's 37 contact directions; increments: adaptive (the defaults)
tests:
  - {name: cambria_p50_w0,   omega_deg: 0,  initial: {p_kPa: 50,  e0: 0.535}, steps: [{kind: triaxial, until: {eps_a: 0.20}}]}
  - {name: cambria_p50_w90,  omega_deg: 90, initial: {p_kPa: 50,  e0: 0.535}, steps: [{kind: triaxial, until: {eps_a: 0.20}}]}
  - {name: cambria_p100_w0,  omega_deg: 0,  initial: {p_kPa: 100, e0: 0.535}, steps: [{kind: triaxial, until: {eps_a: 0.20}}]}
  - {name: cambria_p100_w90, omega_deg: 90, initial: {p_kPa: 100, e0: 0.535}, steps: [{kind: triaxial, until: {eps_a: 0.20}}]}
  - {name: cambria_p200_w0,  omega_deg: 0,  initial: {p_kPa: 200, e0: 0.535}, steps: [{kind: triaxial, until: {eps_a: 0.20}}]}
  - {name: cambria_p200_w90, omega_deg: 90, initial: {p_kPa: 200, e0: 0.535}, steps: [{kind: triaxial, until: {eps_a: 0.20}}]}
  - {name: cambria_p400_w0,  omega_deg: 0,  initial: {p_kPa: 400, e0: 0.535}, steps: [{kind: triaxial, until: {eps_a: 0.20}}]}
  - {name: cambria_p400_w90, omega_deg: 90, initial: {p_kPa: 400, e0: 0.535}, steps: [{kind: triaxial, until: {eps_a: 0.20}}]}
