# True-triaxial shearing at constant mean stress and constant b = (s2 - s3)/(s1 - s3),
# dense Hostun sand.  b = 0 is triaxial compression, b = 1 triaxial extension at constant p.
title: "Hostun sand, true triaxial at constant p = 200 kPa and b = 0 ... 1"
sand: hostun
numerics: {rule: bazant_oh_37}   # increments: adaptive (the defaults)
tests:
  - {name: b0.00, initial: {p_kPa: 200, e0: 0.60}, steps: [{kind: true_triaxial, b: 0.00, until: {eps_a: 0.10}}]}
  - {name: b0.25, initial: {p_kPa: 200, e0: 0.60}, steps: [{kind: true_triaxial, b: 0.25, until: {eps_a: 0.10}}]}
  - {name: b0.50, initial: {p_kPa: 200, e0: 0.60}, steps: [{kind: true_triaxial, b: 0.50, until: {eps_a: 0.10}}]}
  - {name: b0.75, initial: {p_kPa: 200, e0: 0.60}, steps: [{kind: true_triaxial, b: 0.75, until: {eps_a: 0.10}}]}
  - {name: b1.00, initial: {p_kPa: 200, e0: 0.60}, steps: [{kind: true_triaxial, b: 1.00, until: {eps_a: 0.10}}]}
