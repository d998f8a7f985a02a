title: quickstart, kn_over_fn without memory (the default until 2026-12-19)
sand:
  name: Hostun sand
  source: 'seed paper, Table 2 (k_n0 ... h) and Table 1 (d50); m, V, X: Taiebat &
    Dafalias (2008)'
  parameters:
    kn0_N_per_mm: 417
    ne: 0.04
    krR: 0.26
    phi_c_deg: 31.3
    e_ref: 1.2
    lambda: 0.43
    xi: 0.15
    n_b: 1.31
    n_d: 2.58
    A_d: 0.66
    h: 5.34
    d50_mm: 1.3
    m: 0.01
    V: 1000
    X: 0
    p_ref_kPa: 100
    hardening_scale: kn_over_fn
    hardening_memory: none
  fabric:
    a20: 0.0
    a22: 0.0
    b22: 0.0
numerics:
  rule: bazant_oh_37
tests:
- name: hostun_dense_p100
  omega_deg: 0
  initial:
    p_kPa: 100
    e0: 0.6
  steps:
  - kind: triaxial
    drainage: drained
    direction: compression
    until:
      eps_a: 0.2
