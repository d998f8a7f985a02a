# One drained triaxial compression test on dense Hostun sand (runs in seconds):
#   granlab run configs/quickstart.yaml
title: "Quickstart: dense Hostun sand, drained triaxial compression at p0 = 100 kPa"
sand: hostun              # configs/sands/hostun.yaml
numerics:
  rule: bazant_oh_37      # the paper's 37 contact directions
  # increments: adaptive, local error <= 5e-3 of p, at most 0.5 % strain (the defaults;
  # see docs/performance.md, "Error against run time")
tests:
  - name: hostun_dense_p100
    omega_deg: 0          # load along the deposition direction [deg]
    initial: {p_kPa: 100, e0: 0.60}   # consolidated state at the start of shearing
    steps:
      - kind: triaxial
        drainage: drained
        direction: compression
        until: {eps_a: 0.20}
