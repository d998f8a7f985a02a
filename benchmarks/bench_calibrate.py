#!/usr/bin/env python3
"""granlab calibrate benchmark: evaluations per second with 1 and 2 workers.

    python benchmarks/bench_calibrate.py [--config CAL.yaml] [--batch 8] [--repeats 3] [--workers 1 2]

Evaluates one fixed batch of candidates (seeded, uniform in the normalised box) through the
executor of each worker count, --repeats times, and prints the median (min, max) of
evaluations per second and of seconds per evaluation.  The worker pool is started (and warmed
with one evaluation per worker) before the clock starts; its start-up time is printed
separately.  Default config: configs/calibrate_karlsruhe.yaml (eight drained TMD tests to
eps_a = 20 %, 37 directions, the default adaptive increments), so one evaluation is eight
simulations.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

# single-threaded BLAS in this process too (the in-process evaluations of --workers 1), as
# granlab/__init__.py sets it when it is imported before numpy
for _v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from granlab.calibrate.executor import make_executor  # noqa: E402
from granlab.calibrate.schema import load_calibration  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default=str(ROOT / "configs" / "calibrate_karlsruhe.yaml"))
    ap.add_argument("--batch", type=int, default=8, help="candidates per timed batch (a generation)")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--seed", type=int, default=12)
    a = ap.parse_args()
    prob = load_calibration(a.config)
    # candidates near the start (sigma 0.15 in normalised units), as CMA-ES draws them early on
    rng = np.random.default_rng(a.seed)
    u0 = np.array([p.to_unit(p.start) for p in prob.params])
    batch = [np.clip(u0 + 0.15 * rng.standard_normal(len(u0)), 0, 1) for _ in range(a.batch)]
    print(f"config {a.config}: {len(prob.test_names)} test(s), rule {prob.base.numerics.rule}, "
          f"d_eps {prob.base.numerics.d_eps:g}; batch of {a.batch} candidates, {a.repeats} repeats")
    rates = {}
    for w in a.workers:
        t0 = time.perf_counter()
        with make_executor(prob, workers=w) as ex:
            ex.map(batch[:w])  # warm-up: starts (and imports in) every worker
            start = time.perf_counter() - t0
            times, failed = [], 0
            for _ in range(a.repeats):
                t1 = time.perf_counter()
                res = ex.map(batch)
                times.append(time.perf_counter() - t1)
                failed = sum(r["status"] != "ok" for r in res)
        eps = [a.batch / t for t in times]
        rates[w] = statistics.median(eps)
        print(f"workers {w}: {statistics.median(eps):.3f} evaluations/s (min {min(eps):.3f}, max {max(eps):.3f}); "
              f"{statistics.median(times) / a.batch:.3f} s per evaluation; start-up {start:.2f} s; "
              f"{failed} of {a.batch} candidates failed (penalty)")
    if 1 in rates and len(rates) > 1:
        for w, r in rates.items():
            if w != 1:
                print(f"speed-up {w} workers / 1 worker: {r / rates[1]:.2f}")


if __name__ == "__main__":
    main()
