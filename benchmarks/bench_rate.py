#!/usr/bin/env python3
"""The rate problem at a committed state on its own: wall time per call of `rate.patterns`, the
enumeration of the 2^n patterns of loading and unloading of the n contacts on their yield surface
that the driver runs at a solver stop (the proof of a model limit) and after an exhausted cut-back
(the rate start).

    python benchmarks/bench_rate.py [--repeats 5]

The states: the dense drained compression at 400 kPa of the robustness sweep's Karlsruhe set 198
(``robustness_sweep.py``, seed 2026, `kn_over_fn`), marched in solved increments growing from
2e-6 of axial strain until MAX_CONTACTS contacts are on their surface or 60 increments.  For each
number of contacts on the surface it prints the median (min, max) over repeats of the time of
one call at the last state with that number, and the patterns tried.  The project root is on the
path after PYTHONPATH, so that `PYTHONPATH=OTHER_TREE python benchmarks/bench_rate.py` times
another checkout's code on the same states.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

sys.path.append(str(Path(__file__).resolve().parent))
sys.path.append(str(Path(__file__).resolve().parent.parent))

import granlab  # noqa: E402,F401  (before numpy: its single-threaded BLAS)
import numpy as np  # noqa: E402

import robustness_sweep as rs  # noqa: E402
from granlab import config as C  # noqa: E402
from granlab.driver import run as R  # noqa: E402
from granlab.driver.control import Restriction, as_control, solve_mixed  # noqa: E402
from granlab.micromech import rate  # noqa: E402

SET, P0 = 198, 400.0


def states():
    """(material, [(state, sigma)] at each distinct number of contacts on the surface)."""
    par = next(p for d, i, p in rs.design(1024, "kn_over_fn", 2026) if d == "karlsruhe" and i == SET)
    e0 = rs._paths(rs.critical_void_ratio(par))["drained_dense_p400"][0]["e0"]
    cfg = C.config_from_dict({"sand": {"name": f"karlsruhe-{SET}", "source": "robustness sweep", "parameters": par},
                              "tests": [{"name": "dense", "initial": {"p_kPa": P0, "e0": e0},
                                         "steps": [{"kind": "triaxial", "drainage": "drained",
                                                    "until": {"eps_a": 0.2}}]}]})
    mat = R.build_material(cfg, cfg.tests[0])
    sig = np.array(cfg.tests[0].initial.stress(), float)
    state = mat.initial_state(sig, e0)
    M, N = np.eye(6), np.zeros((6, 6))
    M[0, 0], N[0, 0] = 0.0, 1.0
    D, by_n = np.eye(6) * 1e5, {}
    for k in range(60):
        b = np.zeros(6)
        b[0] = 2e-6 * 1.15 ** k
        b[1], b[2] = P0 - sig[1], P0 - sig[2]
        _, sig, state, D, _ = solve_mixed(mat, state, sig, Restriction(M, N, b), D)
        n = rate.on_surface(mat.contact.m, state.fn, state.fr, state.al).size
        if 0 < n <= rate.MAX_CONTACTS:
            by_n[n] = (state, sig.copy())
        if n >= rate.MAX_CONTACTS:
            break
    return mat, by_n


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    a = ap.parse_args(argv)
    mat, by_n = states()
    rate_b = np.zeros(6)
    rate_b[0] = 1e-6
    M, N = np.eye(6), np.zeros((6, 6))
    M[0, 0], N[0, 0] = 0.0, 1.0
    print(f"rate.patterns at the states of Karlsruhe set {SET}'s dense drained test (wall time per call)")
    print(f"{'on surface':>10} {'patterns':>9} {'consistent':>10} {'median [ms]':>12} {'min':>8} {'max':>8}")
    for n in sorted(by_n):
        state, sig = by_n[n]
        control = as_control(Restriction(M, N, rate_b), sig, 1e-6)
        times, found = [], None
        for _ in range(a.repeats):
            t0 = time.perf_counter()
            found = rate.patterns(mat, state, control)
            times.append(time.perf_counter() - t0)
        tried = "-" if found is None else found.tried
        cons = "refused" if found is None else found.consistent
        print(f"{n:>10} {tried:>9} {cons:>10} {1e3 * statistics.median(times):>12.2f} "
              f"{1e3 * min(times):>8.2f} {1e3 * max(times):>8.2f}")


if __name__ == "__main__":
    main()
