# Dobrany sand, drained triaxial compression CID1-3 (SoilModels.com datasets), initial states from
# the sidecars, sheared to 20 % (measured to 22-26 %).
# The sand: its calibration with hardening_scale m_kr_over_fn without memory, the best fit of the
# three calibrated (docs/hardening_scale.md, section 4; also configs/sands/dobrany_calibrated_none.yaml
# and dobrany_calibrated_m_kr_over_fn_reversal.yaml, the default law's).
title: Dobrany sand, drained triaxial CID1-3 against the measurements
sand: dobrany_calibrated_m_kr_over_fn
numerics:
  rule: bazant_oh_37
tests:
- name: CID1
  omega_deg: 0.0
  initial:
    p_kPa: 50.0
    e0: 0.5242
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.2
  experiment:
    path: ../experiments/dobrany_sand/CID1.csv
- name: CID2
  omega_deg: 0.0
  initial:
    p_kPa: 100.0
    e0: 0.5453
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.2
  experiment:
    path: ../experiments/dobrany_sand/CID2.csv
- name: CID3
  omega_deg: 0.0
  initial:
    p_kPa: 200.0
    e0: 0.5877
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.2
  experiment:
    path: ../experiments/dobrany_sand/CID3.csv
