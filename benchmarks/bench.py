#!/usr/bin/env python3
"""granlab benchmarks: run time of the material point along a drained triaxial test.

    python benchmarks/bench.py [--repeats 3] [--quick] [--accuracy]

Prints medians (and min/max) of wall time over repeats, measured in one run:
 (1) dense Hostun (e0 = 0.60, p0 = 100 kPa) drained triaxial to 20 % axial strain,
     37 directions, default numerics and hardening law, in process; then the same under
     kn_over_fn without memory, the law of (1) before the default changed (2026-12-19), so
     that figures of the solver from before and after compare on the same physics;
 (2) the same with Bazant-Oh 21 and Lebedev-17 directions;
 (3) `granlab run configs/quickstart.yaml` as a whole process (wall time), with the
     ahead-of-time kernels (the default) and with GRANLAB_KERNELS=jit, alternating;
 (4) cost against the number of directions and against the number of increments
     (fixed increments), with the cost per (increment x direction), which is constant if
     the cost grows linearly, and each rule's cost per direction relative to bazant_oh_37;
 (5) with --accuracy: the time-integration error of (1) against the same rule at fixed
     increments of 6.25e-5 (RMS and max of q relative to max |q_ref|, of e relative to the
     range of e_ref), the figures of the convergence table of docs/performance.md.
Every line gives wall-clock medians and, in brackets, the CPU time of the process (less
sensitive to other load on a shared machine); (1) also runs the general (uncompiled)
increment solver in the same process, for the ratio.
"""

from __future__ import annotations

import argparse
import os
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
from granlab.parameters import FORMER_DEFAULT_HARDENING  # noqa: E402

SAND = yaml.safe_load(open(ROOT / "configs" / "sands" / "hostun.yaml"))


FORMER_LAW = FORMER_DEFAULT_HARDENING  # the hardening law of (1) until 2026-12-19


def cfg(rule="bazant_oh_37", d_eps=None, eps_end=0.20, step_control=None, law=None, **numerics):
    num = {"rule": rule, **numerics}
    sand = SAND if law is None else {**SAND, "parameters": {**SAND["parameters"], **law}}
    if d_eps is not None:
        num["d_eps"] = d_eps
    if step_control is not None:
        num["step_control"] = step_control
    return C.config_from_dict({"sand": sand, "numerics": num, "tests": [{
        "name": "dense", "initial": {"p_kPa": 100, "e0": 0.60},
        "steps": [{"kind": "triaxial", "until": {"eps_a": eps_end}}]}]})


CPU: list[float] = []  # CPU times of the last timed() call


def timed(c, repeats, material=None):
    ts, res = [], None
    CPU.clear()
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        res = run_test(c, c.tests[0], material=material)
        ts.append(time.perf_counter() - t0)
        CPU.append(time.process_time() - c0)
        if not res.completed:
            print(f"    FAILED: {res.reason}")
            break
    return ts, res


def line(label, ts, extra=""):
    cpu = f" [cpu {statistics.median(CPU):.3f}]" if CPU and len(CPU) == len(ts) else ""
    print(f"{label:<44} median {statistics.median(ts):7.3f} s{cpu}  (min {min(ts):.3f}, max {max(ts):.3f}, "
          f"n = {len(ts)}){extra}")


def general_solver(c):
    """The material of config c's first test with the compiled increment switched off."""
    import dataclasses

    from granlab.driver.run import build_material
    from granlab.micromech import Material
    m = build_material(c, c.tests[0])
    return Material.from_sand(m.params, m.fabric, m.omega, dataclasses.replace(m.numerics, compiled=False))


def accuracy(res, ref):
    """RMS and max errors of q (relative to max |q_ref|) and e (relative to the range of e_ref)
    of res against ref, at ref's strains, in %."""
    import numpy as np
    r_eps, s_eps = ref.column("eps_a"), res.column("eps_a")
    out = []
    for name, scale in (("q_kPa", np.max(np.abs(ref.column("q_kPa")))), ("e", np.ptp(ref.column("e")))):
        d = np.interp(r_eps, s_eps, res.column(name)) - ref.column(name)
        out += [100 * np.sqrt(np.mean(d ** 2)) / scale, 100 * np.max(np.abs(d)) / scale]
    return out


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--quick", action="store_true", help="5 %% strain instead of 20 %% in (4)")
    ap.add_argument("--accuracy", action="store_true", help="(5): error of (1) against a fine reference")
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
    fast = statistics.median(ts)
    ts_f, res_f = timed(cfg(law=FORMER_LAW), a.repeats)
    n_f = res_f.meta["increments"]
    line("    the same, kn_over_fn (the former default)", ts_f,
         f"  {n_f} increments, {1e3 * statistics.median(ts_f) / n_f:.2f} ms/increment, ratio {fast / statistics.median(ts_f):.2f}")
    ts_g, _ = timed(cfg(), a.repeats, material=general_solver(cfg()))
    line("    the same, general increment solver", ts_g, f"  ratio {statistics.median(ts_g) / fast:.2f}")
    res_default = res
    for rule in ("bazant_oh_21", "lebedev_17"):
        ts, _ = timed(cfg(rule), a.repeats)
        line(f"(2) same, {rule}", ts)
    whole = {"auto": [], "jit": []}  # the ahead-of-time kernels (default) and numba's JIT, alternating
    for _ in range(max(a.repeats, 5)):
        for mode, ts in whole.items():
            t0 = time.perf_counter()
            subprocess.run([sys.executable, "-m", "granlab.cli", "run", str(ROOT / "configs" / "quickstart.yaml"),
                            "--out", str(ROOT / "outputs" / "bench_quickstart")], check=True, capture_output=True,
                           env=dict(os.environ, GRANLAB_KERNELS=mode))
            ts.append(time.perf_counter() - t0)
    CPU.clear()
    line("(3) granlab run configs/quickstart.yaml", whole["auto"])
    line("    the same, GRANLAB_KERNELS=jit (numba)", whole["jit"],
         f"  ratio {statistics.median(whole['jit']) / statistics.median(whole['auto']):.2f}")
    end = 0.05 if a.quick else 0.20
    print(f"(4) cost, drained test to {end:.0%}, fixed increments (the same increments for every rule):")
    per_dir = {}
    for rule in ("bazant_oh_37", "bazant_oh_21", "bazant_oh_33", "lebedev_15", "lebedev_17", "lebedev_19",
                 "lebedev_31"):
        c = cfg(rule, d_eps=1e-3, eps_end=end, step_control="fixed")
        ts, res = timed(c, a.repeats)
        nd = len(__import__("granlab.micromech.directions", fromlist=["get_rule"]).get_rule(rule).w)
        ni = res.meta["increments"]
        per_dir[rule] = statistics.median(ts) / (ni * nd)
        line(f"    {rule:<14} N = {nd:3d}", ts, f"  {1e6 * per_dir[rule]:.1f} us per increment x direction, "
             f"{per_dir[rule] / per_dir['bazant_oh_37']:.2f} x bazant_oh_37's")
    for d in (2e-3, 1e-3, 5e-4, 2.5e-4):
        ts, res = timed(cfg(d_eps=d, eps_end=end, step_control="fixed"), a.repeats)
        ni = res.meta["increments"]
        line(f"    d_eps = {d:.1e}, {ni:5d} increments", ts, f"  {1e3 * statistics.median(ts) / ni:.2f} ms per increment")
    if a.accuracy:
        ref = run_test(*(lambda c: (c, c.tests[0]))(cfg(d_eps=6.25e-5, step_control="fixed")))
        q_rms, q_max, e_rms, e_max = accuracy(res_default, ref)
        print(f"(5) time-integration error of (1) against fixed 6.25e-5 ({ref.meta['increments']} increments): "
              f"q RMS {q_rms:.2f} %, max {q_max:.2f} %; e RMS {e_rms:.2f} %, max {e_max:.2f} %")


if __name__ == "__main__":
    main()
