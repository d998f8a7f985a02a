# Karlsruhe fine sand, drained triaxial compression TMD1-25 against the measurements; p0 and e0
# from the first measured row; to 20 % axial strain.  configs/karlsruhe_drained.yaml holds the
# eight of these used for calibration.
# Written by experiments/karlsruhe_configs.py; sand: the calibration on TMD2, 5, 7, 10, 17, 20,
# 22, 25 (configs/sands/karlsruhe_fine_sand_calibrated.yaml, docs/calibration_karlsruhe.md).
title: Karlsruhe fine sand, drained triaxial TMD1-25 against the measurements
sand: karlsruhe_fine_sand_calibrated
numerics:
  rule: bazant_oh_37
tests:
- name: TMD1
  omega_deg: 0.0
  initial:
    p_kPa: 51.289
    e0: 0.9961
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.2
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMD1.csv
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
- name: TMD3
  omega_deg: 0.0
  initial:
    p_kPa: 201.81
    e0: 0.9751
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.2
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMD3.csv
- name: TMD4
  omega_deg: 0.0
  initial:
    p_kPa: 300.4
    e0: 0.97
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.2
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMD4.csv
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
- name: TMD6
  omega_deg: 0.0
  initial:
    p_kPa: 50.531
    e0: 0.8798
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.2
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMD6.csv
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
- name: TMD8
  omega_deg: 0.0
  initial:
    p_kPa: 200.11
    e0: 0.8589
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.2
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMD8.csv
- name: TMD9
  omega_deg: 0.0
  initial:
    p_kPa: 299.03
    e0: 0.8476
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.2
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMD9.csv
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
- name: TMD11
  omega_deg: 0.0
  initial:
    p_kPa: 51.564
    e0: 0.8401
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.2
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMD11.csv
- name: TMD12
  omega_deg: 0.0
  initial:
    p_kPa: 101.039
    e0: 0.8168
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.2
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMD12.csv
- name: TMD13
  omega_deg: 0.0
  initial:
    p_kPa: 200.4
    e0: 0.8178
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.2
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMD13.csv
- name: TMD14
  omega_deg: 0.0
  initial:
    p_kPa: 298.97
    e0: 0.8136
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.2
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMD14.csv
- name: TMD15
  omega_deg: 0.0
  initial:
    p_kPa: 392.41
    e0: 0.7993
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.2
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMD15.csv
- name: TMD16
  omega_deg: 0.0
  initial:
    p_kPa: 51.435
    e0: 0.7435
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.2
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMD16.csv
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
- name: TMD18
  omega_deg: 0.0
  initial:
    p_kPa: 201.22
    e0: 0.7483
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.2
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMD18.csv
- name: TMD19
  omega_deg: 0.0
  initial:
    p_kPa: 299.64
    e0: 0.7341
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.2
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMD19.csv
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
- name: TMD21
  omega_deg: 0.0
  initial:
    p_kPa: 49.461
    e0: 0.7328
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.2
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMD21.csv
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
- name: TMD23
  omega_deg: 0.0
  initial:
    p_kPa: 200.54
    e0: 0.7065
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.2
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMD23.csv
- name: TMD24
  omega_deg: 0.0
  initial:
    p_kPa: 301.51
    e0: 0.697
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.2
  experiment:
    path: ../experiments/karlsruhe_fine_sand/TMD24.csv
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
