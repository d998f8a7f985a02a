# Toyoura sand, drained triaxial compression (Verdugo & Ishihara 1996, digitised; sigma_1'/sigma_3'
# and eps_v against eps_a), initial states from the sidecars, sheared to 25 % (measured to 26-32 %).
# The sand: its calibration with the default hardening law (m_kr_over_fn with the reversal memory;
# docs/hardening_scale.md, section 4; also configs/sands/toyoura_calibrated_m_kr_over_fn.yaml, _none.yaml).
title: Toyoura sand, drained triaxial (Verdugo & Ishihara 1996) against the measurements
sand: toyoura_calibrated_m_kr_over_fn_reversal
numerics:
  rule: bazant_oh_37
tests:
- name: VI_TMD1
  omega_deg: 0.0
  initial:
    p_kPa: 500.0
    e0: 0.81
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.25
  experiment:
    path: ../experiments/toyoura_verdugo_ishihara1996/VI_TMD1.csv
- name: VI_TMD2
  omega_deg: 0.0
  initial:
    p_kPa: 500.0
    e0: 0.886
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.25
  experiment:
    path: ../experiments/toyoura_verdugo_ishihara1996/VI_TMD2.csv
- name: VI_TMD3
  omega_deg: 0.0
  initial:
    p_kPa: 500.0
    e0: 0.96
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.25
  experiment:
    path: ../experiments/toyoura_verdugo_ishihara1996/VI_TMD3.csv
- name: VI_TMD4
  omega_deg: 0.0
  initial:
    p_kPa: 100.0
    e0: 0.831
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.25
  experiment:
    path: ../experiments/toyoura_verdugo_ishihara1996/VI_TMD4.csv
- name: VI_TMD5
  omega_deg: 0.0
  initial:
    p_kPa: 100.0
    e0: 0.917
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.25
  experiment:
    path: ../experiments/toyoura_verdugo_ishihara1996/VI_TMD5.csv
- name: VI_TMD6
  omega_deg: 0.0
  initial:
    p_kPa: 100.0
    e0: 0.996
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.25
  experiment:
    path: ../experiments/toyoura_verdugo_ishihara1996/VI_TMD6.csv
