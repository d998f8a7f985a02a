# Undrained stress-controlled cyclic triaxial test on loose Hostun sand (e0 = 0.85 > e_c(100 kPa) = 0.78) to liquefaction:
# q reverses at +-7 kPa (a cyclic stress ratio q/(2 p0) of 0.035: with the paper's Table 2 set
# and the default hardening law this loose sample liquefies in the 6th cycle, and within the
# first cycle at 0.1; docs/hardening_scale.md, section 1b); the test ends at liquefaction
# (p < numerics.liquefaction_p_kPa),
# at 5 % double-amplitude axial strain (the sample flows in extension at its critical state),
# or after 50 cycles.
title: "Hostun sand, undrained cyclic triaxial to liquefaction"
sand: hostun
numerics: {rule: bazant_oh_37, liquefaction_p_kPa: 1.0}   # increments: adaptive (the defaults)
tests:
  - name: hostun_cyclic_e0.85_q7
    initial: {p_kPa: 100, e0: 0.85}
    steps:
      - kind: cyclic_triaxial
        drainage: undrained
        control: stress
        amplitude_q_kPa: 7
        until: {liquefaction: true, eps_a_da: 0.05, cycles: 50}
