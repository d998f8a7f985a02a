#!/usr/bin/env python3
"""granlab benchmarks: run time of the material point along a drained triaxial test.

    python benchmarks/bench.py [--repeats 3] [--quick]

Prints medians (and min/max) of wall time over repeats, measured in one run:
 (1) dense Hostun (e0 = 0.60, p0 = 100 kPa) drained triaxial to 20 % axial strain,
     37 directions, default numerics, in process;
 (2) the same with Bazant-Oh 21 and Lebedev-17 directions;
 (3) `granlab run configs/quickstart.yaml` as a whole process;
 (4) cost against the number of directions and against the number of increments
     (fixed increments), with the cost per (increment x direction), which is constant if
     the cost grows linearly.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from granlab import config as C  # noqa: E402
from granlab.driver import run_test  # noqa: E402

SAND = yaml.safe_load(open(ROOT / "configs" / "sands" / "hostun.yaml"))


def cfg(rule="bazant_oh_37", d_eps=None, eps_end=0.20, step_control=None):
    num = {"rule": rule}
    if d_eps is not None:
        num["d_eps"] = d_eps
    if step_control is not None:
        num["step_control"] = step_control
    return C.config_from_dict({"sand": SAND, "numerics": num, "tests": [{
        "name": "dense", "initial": {"p_kPa": 100, "e0": 0.60},
        "steps": [{"kind": "triaxial", "until": {"eps_a": eps_end}}]}]})


def timed(c, repeats):
    ts, res = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        res = run_test(c, c.tests[0])
        ts.append(time.perf_counter() - t0)
        if not res.completed:
            print(f"    FAILED: {res.reason}")
            break
    return ts, res


def line(label, ts, extra=""):
    print(f"{label:<44} median {statistics.median(ts):7.3f} s  (min {min(ts):.3f}, max {max(ts):.3f}, "
          f"n = {len(ts)}){extra}")


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--quick", action="store_true", help="5 % strain instead of 20 % in (4)")
    a = ap.parse_args(argv)
    default = C.NumericsConfig()
    print(f"defaults: rule {default.rule}, {default.step_control} increments (error_tol {default.error_tol}, "
          f"d_eps at most {default.d_eps}), equilibrium_tol {default.equilibrium_tol}")
    t0 = time.perf_counter()
    timed(cfg(eps_end=0.01), 1)  # warm-up: numba compiles on first use (cached on disk afterwards)
    print(f"(0) first call in this process (loads or compiles the kernels): {time.perf_counter() - t0:.2f} s")
    ts, res = timed(cfg(), a.repeats)
    n = res.meta["increments"]
    line("(1) Hostun dense, 20 %, bazant_oh_37", ts, f"  {n} increments, {1e3 * statistics.median(ts) / n:.2f} ms/increment")
    for rule in ("bazant_oh_21", "lebedev_17"):
        ts, _ = timed(cfg(rule), a.repeats)
        line(f"(2) same, {rule}", ts)
    ts = []
    for _ in range(a.repeats):
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "granlab.cli", "run", str(ROOT / "configs" / "quickstart.yaml"),
                        "--out", str(ROOT / "outputs" / "bench_quickstart")], check=True, capture_output=True)
        ts.append(time.perf_counter() - t0)
    line("(3) granlab run configs/quickstart.yaml", ts)
    end = 0.05 if a.quick else 0.20
    print(f"(4) cost, drained test to {end:.0%}, fixed increments (the same increments for every rule):")
    for rule in ("bazant_oh_21", "bazant_oh_33", "bazant_oh_37", "lebedev_15", "lebedev_17", "lebedev_19"):
        c = cfg(rule, d_eps=1e-3, eps_end=end, step_control="fixed")
        ts, res = timed(c, a.repeats)
        nd = len(__import__("granlab.micromech.directions", fromlist=["get_rule"]).get_rule(rule).w)
        ni = res.meta["increments"]
        line(f"    {rule:<14} N = {nd:3d}", ts, f"  {1e6 * statistics.median(ts) / (ni * nd):.1f} us per increment x direction")
    for d in (2e-3, 1e-3, 5e-4, 2.5e-4):
        ts, res = timed(cfg(d_eps=d, eps_end=end, step_control="fixed"), a.repeats)
        ni = res.meta["increments"]
        line(f"    d_eps = {d:.1e}, {ni:5d} increments", ts, f"  {1e3 * statistics.median(ts) / ni:.2f} ms per increment")


if __name__ == "__main__":
    main()
