#!/usr/bin/env python3
"""The compiled increment on its own: CPU time per call of `increment.solve_fast` on the calls
of case (1) of bench.py (dense Hostun drained to 20 %, 37 directions, default numerics).

    python benchmarks/bench_kernel.py [--repeats 7]

Runs the test once recording every call's arguments, then replays those calls: medians (min,
max) of the CPU time per call over repeats, and the whole test's CPU time for comparison.
Measured on this 2-core machine (medians of 7, the code before and after issue 13's kernel
work back to back, three times): 213-217 -> 98-101 us per call; the whole test 67-69 -> 49-50 ms
of CPU (results bit-identical).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import granlab  # noqa: E402,F401  (before numpy: its BLAS single-threaded, as under the CLI)
import numpy as np  # noqa: E402

import bench  # noqa: E402
from granlab.driver import run_test  # noqa: E402
from granlab.micromech import material  # noqa: E402


def _copy(a):
    """A copy of an argument, read-only where it was (the same compiled specialization)."""
    if not isinstance(a, np.ndarray):
        return a
    b = a.copy()
    b.flags.writeable = a.flags.writeable
    return b


def record(c):
    """The argument lists of every compiled increment of config c's first test (copies)."""
    calls, orig = [], material.solve_fast

    def rec(*args):
        calls.append([_copy(a) for a in args])
        return orig(*args)

    material.solve_fast = rec
    try:
        run_test(c, c.tests[0])
    finally:
        material.solve_fast = orig
    return calls


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=7)
    a = ap.parse_args(argv)
    c = bench.cfg()
    run_test(c, c.tests[0])  # loads or compiles the kernels
    calls = record(c)
    per_call = []
    for rep in range(a.repeats + 1):  # the first pass warms up
        args = [[_copy(x) for x in cl] for cl in calls]
        t0 = time.process_time()
        for cl in args:
            material.solve_fast(*cl)
        if rep:
            per_call.append((time.process_time() - t0) / len(calls))
    test = []
    for _ in range(a.repeats):
        t0 = time.process_time()
        run_test(c, c.tests[0])
        test.append(time.process_time() - t0)
    us = [1e6 * t for t in per_call]
    print(f"solve_fast: {len(calls)} calls per test, median {statistics.median(us):.1f} us per call of CPU "
          f"(min {min(us):.1f}, max {max(us):.1f}, n = {a.repeats})")
    ms = [1e3 * t for t in test]
    print(f"the whole test: median {statistics.median(ms):.1f} ms of CPU (min {min(ms):.1f}, max {max(ms):.1f})")


if __name__ == "__main__":
    main()
