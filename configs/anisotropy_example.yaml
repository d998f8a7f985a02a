# Dense and loose Hostun sand, drained triaxial compression at p0 = 100 kPa, read through the
# fabric and anisotropy diagnostics of docs/anisotropy.md (docs/model.md section 7):
#   granlab run configs/anisotropy_example.yaml
# writes per-step a_c, a_n, a_t, q/p and its stress-force-fabric estimate, K, phi_K, psi, sliding
# and strong fractions in each CSV, and under figures/: rose diagrams at eps_a = 0, 1, 10 %,
# anisotropy against axial strain, K-e-p' against the seeds' critical-state references.
title: "Hostun drained, dense and loose: anisotropy diagnostics"
sand: hostun              # configs/sands/hostun.yaml (a20 = 0: no inherent fabric)
numerics:
  rule: bazant_oh_37      # the paper's 37 contact directions
  # increments: adaptive (the defaults)
tests:
  - name: hostun_dense_e060
    initial: {p_kPa: 100, e0: 0.60}
    diagnostics: [anisotropy]
    rose_at_eps_a: [0.0, 0.01, 0.1]
    steps:
      - {kind: triaxial, drainage: drained, direction: compression, until: {eps_a: 0.20}}
  - name: hostun_loose_e090
    initial: {p_kPa: 100, e0: 0.90}
    diagnostics: [anisotropy]
    rose_at_eps_a: [0.0, 0.01, 0.1]
    steps:
      - {kind: triaxial, drainage: drained, direction: compression, until: {eps_a: 0.20}}
