# The paper's Hostun sand drained triaxial programme (Table 1: p0 = 100-800 kPa,
# e0 = 0.502-0.722; Biarez & Hicher 1994).  The measured curves are not public:
# this config runs without experiments.  Compare Fig. 2 of the paper.
# With the Table 2 critical state line, e_c = 0.78 at 100 kPa, 0.71 at 400 kPa and
# 0.67 at 800 kPa: the e0 = 0.722 tests at 400 and 800 kPa are loose, the others dense.
title: "Hostun sand, drained triaxial compression (paper Fig. 2 programme)"
sand: hostun
numerics:
  rule: bazant_oh_37      # the paper's 37 contact directions; increments: adaptive (the defaults)
tests:
  - name: hostun_p100_e0.550
    initial: {p_kPa: 100, e0: 0.550}
    steps: [{kind: triaxial, drainage: drained, direction: compression, until: {eps_a: 0.25}}]
  - name: hostun_p100_e0.722
    initial: {p_kPa: 100, e0: 0.722}
    steps: [{kind: triaxial, drainage: drained, direction: compression, until: {eps_a: 0.25}}]
  - name: hostun_p200_e0.600
    initial: {p_kPa: 200, e0: 0.600}
    steps: [{kind: triaxial, drainage: drained, direction: compression, until: {eps_a: 0.25}}]
  - name: hostun_p400_e0.502
    initial: {p_kPa: 400, e0: 0.502}
    steps: [{kind: triaxial, drainage: drained, direction: compression, until: {eps_a: 0.25}}]
  - name: hostun_p400_e0.722
    initial: {p_kPa: 400, e0: 0.722}
    steps: [{kind: triaxial, drainage: drained, direction: compression, until: {eps_a: 0.25}}]
  - name: hostun_p800_e0.722
    initial: {p_kPa: 800, e0: 0.722}
    steps: [{kind: triaxial, drainage: drained, direction: compression, until: {eps_a: 0.25}}]
