#!/usr/bin/env python3
"""The bounding and dilatancy ratios lagged or implicit (numerics.bounds_update) on the quickstart test.

    python benchmarks/bounds_update.py

Three schemes: ``lagged`` (the ratios of the start of each increment), ``implicit`` (those of
its end, settled at the default numerics.bounds_tol, a fraction of their change over the
increment) and the fixed point (``implicit`` with bounds_tol = 0).  Prints, measured in one run:
 (1) the largest gap in q of lagged and of implicit against the fixed point at fixed increments
     of 2e-3 ... 6.25e-5, relative to max q;
 (2) the error in q of each scheme (RMS and max, relative to max q) at the adaptive defaults
     and at fixed increments of 5e-4 and 2e-3, against the fixed point at fixed 6.25e-5;
 (3) the increments, the solves of the increment and the CPU time of the adaptive default run
     of each scheme on the quickstart test and on the test of benchmarks/bench.py (1), 9 runs
     alternating: medians, and the median of the ratios of runs taken side by side.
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


def run(numerics: dict, config=CONFIG):
    """(q on GRID, increments, solves, CPU seconds) of the quickstart test (or another config's
    first test) with these numerics added to the config's."""
    cfg = (C.load_config(config) if isinstance(config, Path) else config).updated_copy(numerics=numerics)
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


SCHEMES = {"lagged": {"bounds_update": "lagged"}, "implicit": {"bounds_update": "implicit"},
           "fixed point": {"bounds_update": "implicit", "bounds_tol": 0.0}}


def main():
    print("(1) largest gap in q against the fixed point, relative to max q, at fixed increments")
    for d in (2e-3, 1e-3, 5e-4, 2.5e-4, 6.25e-5):
        q = {k: run({"step_control": "fixed", "d_eps": d, **v})[0] for k, v in SCHEMES.items()}
        fp = q["fixed point"]
        print(f"    d_eps {d:.3g}: " + ", ".join(f"{k} {np.max(np.abs(q[k] - fp)) / np.max(np.abs(fp)):.2e}"
                                              for k in ("lagged", "implicit")))
        ref = fp
    print("(2) error in q against the fixed point at fixed 6.25e-5 (RMS / max, relative to max q)")
    scale = np.max(np.abs(ref))
    for label, num in (("adaptive (defaults)", {}), ("fixed 5e-4", {"step_control": "fixed", "d_eps": 5e-4}),
                       ("fixed 2e-3", {"step_control": "fixed", "d_eps": 2e-3})):
        cells = []
        for mode, v in SCHEMES.items():
            q = run({**num, **v})[0]
            cells.append(f"{mode} {np.sqrt(np.mean((q - ref) ** 2)) / scale:.1e} / {np.max(np.abs(q - ref)) / scale:.1e}")
        print(f"    {label}: " + ", ".join(cells))
    sys.path.insert(0, str(ROOT / "benchmarks"))
    import bench

    for label, config in (("quickstart", CONFIG), ("bench.py (1)", bench.cfg())):
        print(f"(3) {label}, adaptive defaults: increments, solves, CPU time (9 runs, alternating)")
        cpu = {k: [] for k in SCHEMES}
        counts = {}
        for _ in range(9):
            for mode, v in SCHEMES.items():
                _, n, s, t = run(v, config)
                cpu[mode].append(t)
                counts[mode] = (n, s)
        for mode, ts in cpu.items():
            ratio = statistics.median(a / b for a, b in zip(ts, cpu["lagged"]))
            print(f"    {mode}: {counts[mode][0]} increments, {counts[mode][1]} solves, "
                  f"{statistics.median(ts) * 1e3:.1f} ms CPU ({min(ts) * 1e3:.1f}-{max(ts) * 1e3:.1f}), "
                  f"{ratio:.2f} of lagged")


if __name__ == "__main__":
    main()
