# The paper's Hostun sand drained triaxial programme (Table 1: p0 = 100-800 kPa,
# e0 = 0.502-0.722; Biarez & Hicher 1994).  The measured curves are not public:
# this config runs without experiments.  Compare Fig. 2 of the paper.
title: "Hostun sand, drained triaxial compression (paper Fig. 2 programme)"
sand: hostun
numerics:
  rule: bazant_oh_37
  d_eps: 0.001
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
  - name: hostun_p400_e0.680
    initial: {p_kPa: 400, e0: 0.680}
    steps: [{kind: triaxial, drainage: drained, direction: compression, until: {eps_a: 0.25}}]
  - name: hostun_p800_e0.650
    initial: {p_kPa: 800, e0: 0.650}
    steps: [{kind: triaxial, drainage: drained, direction: compression, until: {eps_a: 0.25}}]
