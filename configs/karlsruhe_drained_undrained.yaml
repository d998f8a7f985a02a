# Karlsruhe fine sand, drained TMD1-25 and undrained TMU1-12 together (the two configs below in
# one): the run config of a calibration on drained and undrained tests (undrained_curves).
# Written by experiments/karlsruhe_configs.py.
title: Karlsruhe fine sand, drained TMD1-25 and undrained TMU1-12 against the measurements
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
