#!/usr/bin/env python3
"""The bounding and dilatancy ratios lagged or implicit (numerics.bounds_update) on the quickstart test.

    python benchmarks/bounds_update.py

Prints, measured in one run:
 (1) the largest gap in q between the two schemes at fixed increments of 2e-3 ... 6.25e-5,
     relative to max q (both converge to one curve);
 (2) the error in q of each scheme (RMS and max, relative to max q) at the adaptive defaults
     and at fixed increments of 5e-4 and 2e-3, against the implicit solution at fixed 6.25e-5;
 (3) the increments, the solves of the increment (an implicit increment solves 2-4 times)
     and the CPU time of the adaptive default run of each (medians of 3).
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import granlab  # noqa: E402,F401  (before numpy's BLAS starts its threads)
import numpy as np  # noqa: E402

from granlab import config as C  # noqa: E402
from granlab.driver import run_test  # noqa: E402
from granlab.micromech import material as MAT  # noqa: E402

GRID = np.linspace(0.002, 0.2, 200)
CONFIG = ROOT / "configs" / "quickstart.yaml"


def run(numerics: dict):
    """(q on GRID, increments, solves, CPU seconds) of the quickstart test with these numerics."""
    cfg = C.load_config(CONFIG).updated_copy(numerics=numerics)
    solves = [0]
    solve = MAT.Material._solve

    def counted(self, *a):
        solves[0] += 1
        return solve(self, *a)

    MAT.Material._solve = counted
    try:
        t0 = time.process_time()
        res = run_test(cfg, cfg.tests[0])
        cpu = time.process_time() - t0
    finally:
        MAT.Material._solve = solve
    assert res.status == "completed", res.reason
    return np.interp(GRID, res.data["eps_a"], res.data["q_kPa"]), len(res.data) - 1, solves[0], cpu


def main():
    print("(1) largest gap in q, lagged against implicit, relative to max q, at fixed increments")
    for d in (2e-3, 1e-3, 5e-4, 2.5e-4, 6.25e-5):
        ql = run({"step_control": "fixed", "d_eps": d, "bounds_update": "lagged"})[0]
        qi = run({"step_control": "fixed", "d_eps": d, "bounds_update": "implicit"})[0]
        print(f"    d_eps {d:.3g}: {np.max(np.abs(ql - qi)) / np.max(np.abs(qi)):.2e}")
        if d == 6.25e-5:
            ref = qi
    print("(2) error in q against the implicit solution at fixed 6.25e-5 (RMS / max, relative to max q)")
    scale = np.max(np.abs(ref))
    for label, num in (("adaptive (defaults)", {}), ("fixed 5e-4", {"step_control": "fixed", "d_eps": 5e-4}),
                       ("fixed 2e-3", {"step_control": "fixed", "d_eps": 2e-3})):
        cells = []
        for mode in ("lagged", "implicit"):
            q = run({**num, "bounds_update": mode})[0]
            cells.append(f"{mode} {np.sqrt(np.mean((q - ref) ** 2)) / scale:.1e} / {np.max(np.abs(q - ref)) / scale:.1e}")
        print(f"    {label}: " + ", ".join(cells))
    print("(3) adaptive defaults: increments, solves, CPU time (median of 3, alternating)")
    cpu = {"lagged": [], "implicit": []}
    counts = {}
    for _ in range(3):
        for mode in cpu:
            _, n, s, t = run({"bounds_update": mode})
            cpu[mode].append(t)
            counts[mode] = (n, s)
    for mode, ts in cpu.items():
        print(f"    {mode}: {counts[mode][0]} increments, {counts[mode][1]} solves, "
              f"{statistics.median(ts) * 1e3:.0f} ms CPU ({min(ts) * 1e3:.0f}-{max(ts) * 1e3:.0f})")
    print(f"    ratio implicit / lagged: {statistics.median(cpu['implicit']) / statistics.median(cpu['lagged']):.2f}")


if __name__ == "__main__":
    main()
