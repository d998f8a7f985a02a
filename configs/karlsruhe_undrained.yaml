# Karlsruhe fine sand, undrained triaxial compression and extension (TMU), initial void ratios
# from a third-party transcription (see the experiment sidecars), PROVISIONAL sand set.
title: Karlsruhe fine sand, undrained triaxial (TMU subset) against the measurements
sand: karlsruhe_fine_sand
numerics:
  rule: bazant_oh_37      # the paper's 37 contact directions; increments: adaptive (the defaults)
tests:
- name: TMU1
  omega_deg: 0.0
  initial:
    p_kPa: 100.541
    e0: 0.828
  steps:
  - kind: triaxial
    drainage: undrained
    direction: compression
    until:
      eps_a: 0.15
      liquefaction: true
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMU1.csv
- name: TMU2
  omega_deg: 0.0
  initial:
    p_kPa: 198.438
    e0: 0.814
  steps:
  - kind: triaxial
    drainage: undrained
    direction: compression
    until:
      eps_a: 0.15
      liquefaction: true
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMU2.csv
- name: TMU5
  omega_deg: 0.0
  initial:
    p_kPa: 200.032
    e0: 0.946
  steps:
  - kind: triaxial
    drainage: undrained
    direction: compression
    until:
      eps_a: 0.15
      liquefaction: true
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMU5.csv
- name: TMU7
  omega_deg: 0.0
  initial:
    p_kPa: 100.931
    e0: 0.828
  steps:
  - kind: triaxial
    drainage: undrained
    direction: extension
    until:
      eps_a: -0.1
      liquefaction: true
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMU7.csv
