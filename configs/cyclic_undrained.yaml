# Undrained stress-controlled cyclic triaxial test on loose Hostun sand (e0 = 0.85 > e_c(100 kPa) = 0.78) to liquefaction:
# q reverses at +-25 kPa; the test ends at liquefaction (p < numerics.liquefaction_p_kPa),
# at 5 % double-amplitude axial strain (the sample flows in extension at its critical state),
# or after 50 cycles.
title: "Hostun sand, undrained cyclic triaxial to liquefaction"
sand: hostun
numerics: {rule: bazant_oh_37, liquefaction_p_kPa: 1.0}   # increments: adaptive (the defaults)
tests:
  - name: hostun_cyclic_e0.85_q25
    initial: {p_kPa: 100, e0: 0.85}
    steps:
      - kind: cyclic_triaxial
        drainage: undrained
        control: stress
        amplitude_q_kPa: 25
        until: {liquefaction: true, eps_a_da: 0.05, cycles: 50}
