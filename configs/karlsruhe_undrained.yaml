# Karlsruhe fine sand, undrained triaxial compression (TMU1-6) and extension (TMU7-12) against
# the measurements; p0 from the first measured row, e0 from a third-party transcription (see the
# experiment sidecars); each test sheared to the largest axial strain measured.
# Written by experiments/karlsruhe_configs.py; sand: the calibration on TMD2, 5, 7, 10, 17, 20,
# 22, 25 (configs/sands/karlsruhe_fine_sand_calibrated.yaml, docs/calibration_karlsruhe.md).
title: Karlsruhe fine sand, undrained triaxial TMU1-12 against the measurements
sand: karlsruhe_fine_sand_calibrated
numerics:
  rule: bazant_oh_37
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
      eps_a: 0.0699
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
      eps_a: 0.0327
      liquefaction: true
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMU2.csv
- name: TMU3
  omega_deg: 0.0
  initial:
    p_kPa: 300.471
    e0: 0.822
  steps:
  - kind: triaxial
    drainage: undrained
    direction: compression
    until:
      eps_a: 0.0818
      liquefaction: true
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMU3.csv
- name: TMU4
  omega_deg: 0.0
  initial:
    p_kPa: 401.318
    e0: 0.819
  steps:
  - kind: triaxial
    drainage: undrained
    direction: compression
    until:
      eps_a: 0.085
      liquefaction: true
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMU4.csv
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
      eps_a: 0.2716
      liquefaction: true
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMU5.csv
- name: TMU6
  omega_deg: 0.0
  initial:
    p_kPa: 200.072
    e0: 0.728
  steps:
  - kind: triaxial
    drainage: undrained
    direction: compression
    until:
      eps_a: 0.0354
      liquefaction: true
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMU6.csv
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
      eps_a: -0.0798
      liquefaction: true
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMU7.csv
- name: TMU8
  omega_deg: 0.0
  initial:
    p_kPa: 200.384
    e0: 0.853
  steps:
  - kind: triaxial
    drainage: undrained
    direction: extension
    until:
      eps_a: -0.0855
      liquefaction: true
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMU8.csv
- name: TMU9
  omega_deg: 0.0
  initial:
    p_kPa: 300.918
    e0: 0.828
  steps:
  - kind: triaxial
    drainage: undrained
    direction: extension
    until:
      eps_a: -0.0729
      liquefaction: true
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMU9.csv
- name: TMU10
  omega_deg: 0.0
  initial:
    p_kPa: 400.644
    e0: 0.827
  steps:
  - kind: triaxial
    drainage: undrained
    direction: extension
    until:
      eps_a: -0.0651
      liquefaction: true
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMU10.csv
- name: TMU11
  omega_deg: 0.0
  initial:
    p_kPa: 199.937
    e0: 0.964
  steps:
  - kind: triaxial
    drainage: undrained
    direction: extension
    until:
      eps_a: -0.2074
      liquefaction: true
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMU11.csv
- name: TMU12
  omega_deg: 0.0
  initial:
    p_kPa: 200.472
    e0: 0.698
  steps:
  - kind: triaxial
    drainage: undrained
    direction: extension
    until:
      eps_a: -0.0207
      liquefaction: true
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMU12.csv
