# Fujian sand, undrained cyclic triaxial SJF-01..03 (SJTU, GDS; Fujian standard sand, Dr 10/30 %) and
# ZNF-01..04 (CSU; Fujian sand with 10-25 % clay fines, Dr 55-60 %) against the measurements.
# UNCALIBRATED: no Fujian sand has been calibrated (no drained test of it is bundled); these run with the
# Toyoura sand of configs/toyoura_cyclic.yaml and Toyoura's e_max/e_min, so they compare a Toyoura model
# with Fujian records (the procedure, the onset and its measurement, not the sand).
# Written by experiments/toyoura_cyclic_configs.py from the sidecars of experiments/toyoura_fujian_cyclic/
# (raw source: ../shared/data/toyoura_fujian_cyclic_undrained_kugeo/, ku-geo/flow-liquefaction-prediction, MIT).
# Initial state of each test (docs/cyclic.md): isotropic p' = sigma'_c of the record (sigma_c_kPa), e0 from
# Dr with e_max/e_min = 0.977/0.597 (e0 = e_max - Dr (e_max - e_min), taken after consolidation: Dr 10/20/30 %
# -> e0 0.939/0.901/0.863); the static shear q_s applied drained at constant p' (triaxial, lateral: p, until
# q_kPa: q_s), as the laboratory did (the records start cycling with du = 0 and p' = sigma'_c +- 1 kPa);
# then undrained stress-controlled cycles of +-q_cyc about q_s, compression first, to the onset (DA or SA
# of 5 %, liquefaction) or 200 cycles.  N_L (onset block: ru >= 0.95, DA >= 5 %, SA >= 5 %, else the flow
# instability) is reported for the run and its record in summary.json and the printed table.
title: 'Fujian sand (UNCALIBRATED: the Toyoura sand), undrained cyclic triaxial SJF-01..03, ZNF-01..04 against the
  measurements'
sand: toyoura_calibrated_m_kr_over_fn_reversal
numerics:
  rule: bazant_oh_37
tests:
- name: SJF-01
  omega_deg: 0.0
  initial:
    p_kPa: 100.9
    e0: 0.939
  steps:
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 15.0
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
    path: ../experiments/toyoura_fujian_cyclic/SJF-01.csv
- name: SJF-02
  omega_deg: 0.0
  initial:
    p_kPa: 100.3
    e0: 0.863
  steps:
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 15.0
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
    path: ../experiments/toyoura_fujian_cyclic/SJF-02.csv
- name: SJF-03
  omega_deg: 0.0
  initial:
    p_kPa: 150.1
    e0: 0.863
  steps:
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 35.0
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
    path: ../experiments/toyoura_fujian_cyclic/SJF-03.csv
- name: ZNF-01
  omega_deg: 0.0
  initial:
    p_kPa: 101.5
    e0: 0.749
  steps:
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 20.3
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
    path: ../experiments/toyoura_fujian_cyclic/ZNF-01.csv
- name: ZNF-02
  omega_deg: 0.0
  initial:
    p_kPa: 93.4
    e0: 0.749
  steps:
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 18.7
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
    path: ../experiments/toyoura_fujian_cyclic/ZNF-02.csv
- name: ZNF-03
  omega_deg: 0.0
  initial:
    p_kPa: 101.9
    e0: 0.749
  steps:
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 40.8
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
    path: ../experiments/toyoura_fujian_cyclic/ZNF-03.csv
- name: ZNF-04
  omega_deg: 0.0
  initial:
    p_kPa: 97.0
    e0: 0.768
  steps:
  - kind: cyclic_triaxial
    drainage: undrained
    control: stress
    amplitude_q_kPa: 29.1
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
    path: ../experiments/toyoura_fujian_cyclic/ZNF-04.csv
