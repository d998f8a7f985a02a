# Dense and loose Hostun sand in drained triaxial compression, for the
# error-against-run-time study (granlab convergence configs/convergence_hostun.yaml).
# e_c(400 kPa) = 0.67 on the paper's critical state line: e0 = 0.722 at 400 kPa is
# looser than critical (contractive), e0 = 0.550 at 100 kPa far denser (dilative).
title: "Convergence study: dense and loose Hostun sand, drained triaxial compression"
sand: hostun              # configs/sands/hostun.yaml
tests:
  - name: hostun_dense_p100_e0.550
    initial: {p_kPa: 100, e0: 0.550}   # [kPa], [-]
    steps:
      - {kind: triaxial, drainage: drained, direction: compression, until: {eps_a: 0.20}}
  - name: hostun_loose_p400_e0.722
    initial: {p_kPa: 400, e0: 0.722}   # [kPa], [-]
    steps:
      - {kind: triaxial, drainage: drained, direction: compression, until: {eps_a: 0.20}}
