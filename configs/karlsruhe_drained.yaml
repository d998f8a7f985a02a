# Karlsruhe fine sand, drained triaxial compression: the eight TMD tests of the calibration
# (they span density and pressure; configs/calibrate_karlsruhe.yaml), initial states as measured
# (first row of each file), with the calibrated set (configs/sands/karlsruhe_fine_sand_calibrated.yaml;
# the calibration itself starts from the provisional configs/sands/karlsruhe_fine_sand.yaml).
# granlab run reports NRMSE against the data; granlab plot overlays them.
# All 25 drained tests: configs/karlsruhe_drained_all.yaml.
title: Karlsruhe fine sand, drained triaxial (the eight calibration tests) against the measurements
sand: karlsruhe_fine_sand_calibrated
numerics:
  rule: bazant_oh_37      # the paper's 37 contact directions; increments: adaptive (the defaults)
tests:
- name: TMD2
  omega_deg: 0.0
  initial:
    p_kPa: 100.124
    e0: 0.9753
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.2
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMD2.csv
- name: TMD5
  omega_deg: 0.0
  initial:
    p_kPa: 398.37
    e0: 0.9598
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.2
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMD5.csv
- name: TMD7
  omega_deg: 0.0
  initial:
    p_kPa: 101.644
    e0: 0.8622
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.2
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMD7.csv
- name: TMD10
  omega_deg: 0.0
  initial:
    p_kPa: 401.29
    e0: 0.8468
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.2
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMD10.csv
- name: TMD17
  omega_deg: 0.0
  initial:
    p_kPa: 100.28
    e0: 0.7582
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.2
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMD17.csv
- name: TMD20
  omega_deg: 0.0
  initial:
    p_kPa: 402.27
    e0: 0.7526
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.2
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMD20.csv
- name: TMD22
  omega_deg: 0.0
  initial:
    p_kPa: 99.914
    e0: 0.7351
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.2
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMD22.csv
- name: TMD25
  omega_deg: 0.0
  initial:
    p_kPa: 399.18
    e0: 0.7178
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.2
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMD25.csv
