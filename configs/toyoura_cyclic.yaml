# Toyoura sand, undrained cyclic triaxial SJT-01..35 (SJTU, GDS; Dr 10/20/30 %, sigma'_c ~ 150 kPa,
# q_s = 0-36 kPa, q_cyc = 25/30/36 kPa, 0.05 Hz) against the measurements.
# The sand: the default hardening law's Toyoura calibration (on drained tests only;
# configs/sands/toyoura_calibrated_m_kr_over_fn_reversal.yaml); it liquefies these tests far earlier than
# measured (a subject of its own, not tuned here).
# Records that start after some cycling: SJT-14 (du = 18 kPa, p' = 132.3 kPa at its first row) and SJT-18
# (du = 12 kPa, p' = 139.5 kPa, q = 21.9 kPa falling): their p' here is the record's sigma'_c (132.8, 137.7
# kPa) with no pore pressure and no memory of the earlier cycles, and their measured ru is the source's
# du/p'0 (from its own reference, 0.12 and 0.08 at the first row); SJT-18 cycles extension first.
# Written by experiments/toyoura_cyclic_configs.py from the sidecars of experiments/toyoura_fujian_cyclic/
# (raw source: ../shared/data/toyoura_fujian_cyclic_undrained_kugeo/, ku-geo/flow-liquefaction-prediction, MIT).
# Initial state of each test (docs/cyclic.md): isotropic p' = sigma'_c of the record (sigma_c_kPa), e0 from
# Dr with e_max/e_min = 0.977/0.597 (e0 = e_max - Dr (e_max - e_min), taken after consolidation: Dr 10/20/30 %
# -> e0 0.939/0.901/0.863); the static shear q_s applied drained at constant p' (triaxial, lateral: p, until
# q_kPa: q_s), as the laboratory did (the records start cycling with du = 0 and p' = sigma'_c +- 1 kPa);
# then undrained stress-controlled cycles of +-q_cyc about q_s, compression first, to the onset (DA or SA
# of 5 %, liquefaction) or 200 cycles.  N_L (onset block: ru >= 0.95, DA >= 5 %, SA >= 5 %, else the flow
# instability) is reported for the run and its record in summary.json and the printed table.
title: Toyoura sand, undrained cyclic triaxial SJT-01..35 (static shear, N_L) against the measurements
sand: toyoura_calibrated_m_kr_over_fn_reversal
numerics:
  rule: bazant_oh_37
tests:
- name: SJT-01
  omega_deg: 0.0
  initial:
    p_kPa: 150.5
    e0: 0.939
  steps:
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 25.0
    q_static_kPa: 0.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-01.csv
- name: SJT-02
  omega_deg: 0.0
  initial:
    p_kPa: 149.6
    e0: 0.863
  steps:
  - kind: triaxial
    drainage: drained
    lateral: p
    until:
      q_kPa: 9.0
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 25.0
    q_static_kPa: 9.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-02.csv
- name: SJT-03
  omega_deg: 0.0
  initial:
    p_kPa: 150.6
    e0: 0.939
  steps:
  - kind: triaxial
    drainage: drained
    lateral: p
    until:
      q_kPa: 9.0
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 25.0
    q_static_kPa: 9.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-03.csv
- name: SJT-04
  omega_deg: 0.0
  initial:
    p_kPa: 150.1
    e0: 0.863
  steps:
  - kind: triaxial
    drainage: drained
    lateral: p
    until:
      q_kPa: 18.0
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 25.0
    q_static_kPa: 18.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-04.csv
- name: SJT-05
  omega_deg: 0.0
  initial:
    p_kPa: 149.8
    e0: 0.939
  steps:
  - kind: triaxial
    drainage: drained
    lateral: p
    until:
      q_kPa: 18.0
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 25.0
    q_static_kPa: 18.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-05.csv
- name: SJT-06
  omega_deg: 0.0
  initial:
    p_kPa: 150.9
    e0: 0.863
  steps:
  - kind: triaxial
    drainage: drained
    lateral: p
    until:
      q_kPa: 30.0
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 25.0
    q_static_kPa: 30.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-06.csv
- name: SJT-07
  omega_deg: 0.0
  initial:
    p_kPa: 150.5
    e0: 0.939
  steps:
  - kind: triaxial
    drainage: drained
    lateral: p
    until:
      q_kPa: 30.0
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 25.0
    q_static_kPa: 30.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-07.csv
- name: SJT-08
  omega_deg: 0.0
  initial:
    p_kPa: 150.0
    e0: 0.901
  steps:
  - kind: triaxial
    drainage: drained
    lateral: p
    until:
      q_kPa: 30.0
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 25.0
    q_static_kPa: 30.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-08.csv
- name: SJT-09
  omega_deg: 0.0
  initial:
    p_kPa: 150.6
    e0: 0.901
  steps:
  - kind: triaxial
    drainage: drained
    lateral: p
    until:
      q_kPa: 9.0
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 25.0
    q_static_kPa: 9.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-09.csv
- name: SJT-10
  omega_deg: 0.0
  initial:
    p_kPa: 151.4
    e0: 0.901
  steps:
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 25.0
    q_static_kPa: 0.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-10.csv
- name: SJT-11
  omega_deg: 0.0
  initial:
    p_kPa: 150.9
    e0: 0.901
  steps:
  - kind: triaxial
    drainage: drained
    lateral: p
    until:
      q_kPa: 18.0
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 25.0
    q_static_kPa: 18.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-11.csv
- name: SJT-12
  omega_deg: 0.0
  initial:
    p_kPa: 151.0
    e0: 0.939
  steps:
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 30.0
    q_static_kPa: 0.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-12.csv
- name: SJT-13
  omega_deg: 0.0
  initial:
    p_kPa: 150.9
    e0: 0.939
  steps:
  - kind: triaxial
    drainage: drained
    lateral: p
    until:
      q_kPa: 9.0
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 30.0
    q_static_kPa: 9.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-13.csv
- name: SJT-14
  omega_deg: 0.0
  initial:
    p_kPa: 132.8
    e0: 0.863
  steps:
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 30.0
    q_static_kPa: 0.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-14.csv
- name: SJT-15
  omega_deg: 0.0
  initial:
    p_kPa: 151.1
    e0: 0.901
  steps:
  - kind: triaxial
    drainage: drained
    lateral: p
    until:
      q_kPa: 9.0
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 30.0
    q_static_kPa: 9.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-15.csv
- name: SJT-16
  omega_deg: 0.0
  initial:
    p_kPa: 151.1
    e0: 0.901
  steps:
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 30.0
    q_static_kPa: 0.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-16.csv
- name: SJT-17
  omega_deg: 0.0
  initial:
    p_kPa: 150.9
    e0: 0.939
  steps:
  - kind: triaxial
    drainage: drained
    lateral: p
    until:
      q_kPa: 18.0
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 30.0
    q_static_kPa: 18.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-17.csv
- name: SJT-18
  omega_deg: 0.0
  initial:
    p_kPa: 137.7
    e0: 0.901
  steps:
  - kind: triaxial
    drainage: drained
    lateral: p
    until:
      q_kPa: 18.0
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 30.0
    q_static_kPa: 18.0
    first: extension
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-18.csv
- name: SJT-19
  omega_deg: 0.0
  initial:
    p_kPa: 150.6
    e0: 0.863
  steps:
  - kind: triaxial
    drainage: drained
    lateral: p
    until:
      q_kPa: 18.0
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 30.0
    q_static_kPa: 18.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-19.csv
- name: SJT-20
  omega_deg: 0.0
  initial:
    p_kPa: 150.7
    e0: 0.939
  steps:
  - kind: triaxial
    drainage: drained
    lateral: p
    until:
      q_kPa: 30.0
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 30.0
    q_static_kPa: 30.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-20.csv
- name: SJT-21
  omega_deg: 0.0
  initial:
    p_kPa: 151.2
    e0: 0.901
  steps:
  - kind: triaxial
    drainage: drained
    lateral: p
    until:
      q_kPa: 30.0
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 30.0
    q_static_kPa: 30.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-21.csv
- name: SJT-22
  omega_deg: 0.0
  initial:
    p_kPa: 151.5
    e0: 0.863
  steps:
  - kind: triaxial
    drainage: drained
    lateral: p
    until:
      q_kPa: 30.0
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 30.0
    q_static_kPa: 30.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-22.csv
- name: SJT-23
  omega_deg: 0.0
  initial:
    p_kPa: 150.5
    e0: 0.939
  steps:
  - kind: triaxial
    drainage: drained
    lateral: p
    until:
      q_kPa: 18.0
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 36.0
    q_static_kPa: 18.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-23.csv
- name: SJT-24
  omega_deg: 0.0
  initial:
    p_kPa: 151.3
    e0: 0.901
  steps:
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 36.0
    q_static_kPa: 0.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-24.csv
- name: SJT-25
  omega_deg: 0.0
  initial:
    p_kPa: 150.9
    e0: 0.863
  steps:
  - kind: triaxial
    drainage: drained
    lateral: p
    until:
      q_kPa: 12.0
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 36.0
    q_static_kPa: 12.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-25.csv
- name: SJT-26
  omega_deg: 0.0
  initial:
    p_kPa: 150.8
    e0: 0.863
  steps:
  - kind: triaxial
    drainage: drained
    lateral: p
    until:
      q_kPa: 18.0
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 36.0
    q_static_kPa: 18.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-26.csv
- name: SJT-27
  omega_deg: 0.0
  initial:
    p_kPa: 151.0
    e0: 0.939
  steps:
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 36.0
    q_static_kPa: 0.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-27.csv
- name: SJT-28
  omega_deg: 0.0
  initial:
    p_kPa: 151.2
    e0: 0.901
  steps:
  - kind: triaxial
    drainage: drained
    lateral: p
    until:
      q_kPa: 30.0
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 36.0
    q_static_kPa: 30.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-28.csv
- name: SJT-29
  omega_deg: 0.0
  initial:
    p_kPa: 151.4
    e0: 0.901
  steps:
  - kind: triaxial
    drainage: drained
    lateral: p
    until:
      q_kPa: 9.0
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 36.0
    q_static_kPa: 9.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-29.csv
- name: SJT-30
  omega_deg: 0.0
  initial:
    p_kPa: 151.6
    e0: 0.863
  steps:
  - kind: triaxial
    drainage: drained
    lateral: p
    until:
      q_kPa: 30.0
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 36.0
    q_static_kPa: 30.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-30.csv
- name: SJT-31
  omega_deg: 0.0
  initial:
    p_kPa: 149.8
    e0: 0.863
  steps:
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 36.0
    q_static_kPa: 0.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-31.csv
- name: SJT-32
  omega_deg: 0.0
  initial:
    p_kPa: 151.5
    e0: 0.863
  steps:
  - kind: triaxial
    drainage: drained
    lateral: p
    until:
      q_kPa: 36.0
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 36.0
    q_static_kPa: 36.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-32.csv
- name: SJT-33
  omega_deg: 0.0
  initial:
    p_kPa: 149.8
    e0: 0.939
  steps:
  - kind: triaxial
    drainage: drained
    lateral: p
    until:
      q_kPa: 9.0
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 36.0
    q_static_kPa: 9.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-33.csv
- name: SJT-34
  omega_deg: 0.0
  initial:
    p_kPa: 149.7
    e0: 0.901
  steps:
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 25.0
    q_static_kPa: 0.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-34.csv
- name: SJT-35
  omega_deg: 0.0
  initial:
    p_kPa: 151.5
    e0: 0.901
  steps:
  - kind: triaxial
    drainage: drained
    lateral: p
    until:
      q_kPa: 18.0
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 25.0
    q_static_kPa: 18.0
    first: compression
    onset:
      ru: 0.95
      eps_a_da: 0.05
      eps_a_sa: 0.05
    until:
      cycles: 200
      eps_a_da: 0.05
      eps_a_sa: 0.05
      liquefaction: true
  experiment:
    path: ../experiments/toyoura_fujian_cyclic/SJT-35.csv
