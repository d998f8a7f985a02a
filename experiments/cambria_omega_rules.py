"""Cambria's omega claims under several direction rules: is the difference between omega = 0 and
90 deg a property of the model or of the 37-direction rule's discretisation of the fabric?

    python experiments/cambria_omega_rules.py [--rules bazant_oh_37 lebedev_17 ...] [--p 100 ...]

For each rule and each p0 [kPa] it runs the paper's Cambria set (configs/sands/cambria.yaml,
e0 = 0.535, drained compression to eps_a = 6 %) at omega = 0 and 90 deg, and prints the largest
contraction (the largest eps_v [%]), their ratio (0 deg over 90 deg), q at eps_a = 1 % [kPa] and
the stress ratio q/p where the largest contraction is reached (phase transformation)."""

import argparse

import granlab  # noqa: F401  (before numpy: the BLAS single-threaded, as under the CLI)
import numpy as np
import yaml

from granlab import config as C
from granlab.driver import run_test


def omega_pair(rule: str, p_kPa: float) -> list[tuple[float, float, float]]:
    """(largest eps_v [-], q at eps_a = 1 % [kPa], q/p at the largest eps_v) at omega = 0 and 90 deg."""
    sand = yaml.safe_load(open(C.REPO_SANDS / "cambria.yaml"))
    out = []
    for omega in (0.0, 90.0):
        cfg = C.config_from_dict({"sand": sand, "numerics": {"rule": rule},
                                  "tests": [{"name": f"w{omega:.0f}", "omega_deg": omega,
                                             "initial": {"p_kPa": p_kPa, "e0": 0.535},
                                             "steps": [{"kind": "triaxial", "until": {"eps_a": 0.06}}]}]})
        res = run_test(cfg, cfg.tests[0])
        if not res.completed:
            raise SystemExit(f"{rule}, p0 = {p_kPa:g} kPa, omega = {omega:g} deg: {res.reason}")
        d = res.data
        i = int(np.argmax(d["eps_v"].to_numpy()))
        out.append((float(d["eps_v"].iloc[i]), float(np.interp(0.01, d["eps_a"], d["q_kPa"])),
                    float(d["eta"].iloc[i])))
    return out


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rules", nargs="+", default=["bazant_oh_33", "bazant_oh_37", "lebedev_17", "lebedev_23",
                                                   "lebedev_31", "lebedev_35"])
    ap.add_argument("--p", nargs="+", type=float, default=[100.0], help="p0 [kPa]")
    a = ap.parse_args(argv)
    print("| rule | directions | p0 [kPa] | largest contraction, 0 / 90 deg [%] | ratio | q(1 %), 0 / 90 deg [kPa] "
          "| q/p there, 0 / 90 deg |")
    print("|---|---|---|---|---|---|---|")
    from granlab.micromech.directions import get_rule
    for rule in a.rules:
        for p in a.p:
            (c0, q0, e0), (c9, q9, e9) = omega_pair(rule, p)
            print(f"| {rule} | {len(get_rule(rule).w)} | {p:g} | {100 * c0:.4f} / {100 * c9:.4f} | {c0 / c9:.4f} | "
                  f"{q0:.1f} / {q9:.1f} | {e0:.3f} / {e9:.3f} |", flush=True)


if __name__ == "__main__":
    main()
