#!/usr/bin/env python3
"""granlab against OpenSees' SANISAND (ManzariDafalias) single-element drained triaxial test.

    pip install "granlab[peers]"        # openseespy (optional; neither CI nor the main install needs it)
    python benchmarks/peer_opensees.py [--repeats 5]

Both tools run a drained triaxial compression to 20 % axial strain at p0 = 100 kPa in this
process, interleaved, and each is compared with its own converged reference (OpenSees at
20 000 steps; granlab at fixed increments of 6.25e-5): the maximum error of q relative to
max |q_ref|.  Printed: the in-process median times, the errors and the ratio OpenSees /
granlab (> 1: granlab faster), (a) at each tool's defaults (granlab: adaptive increments;
OpenSees: 2000 steps of KrylovNewton on one SSPbrick) and (b) at equal accuracy (the cheapest
setting of each with a max error of q at most 0.5 %, from a short ladder of settings).

The two tools do not model the same sand: OpenSees runs Dafalias & Manzari's (2004)
Toyoura set (dense, e = 0.735), granlab the paper's dense Hostun set (e0 = 0.60).  What is
compared is the cost of one element test of each model at a stated accuracy.

openseespy 3.7.1.2 on Python 3.11 ships a liblapack that does not find its own libblas;
preloading openseespylinux/lib/libblas.so.3 (RTLD_GLOBAL) before loading the module makes it
work, which is what ``load_opensees`` does.
"""

from __future__ import annotations

import argparse
import ctypes
import importlib.util
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))
import granlab  # noqa: E402,F401  (before numpy: its BLAS single-threaded, as under the CLI)
import numpy as np  # noqa: E402

# Dafalias & Manzari (2004), Toyoura sand; kPa
TOYOURA = dict(G0=125.0, nu=0.05, e_init=0.735, Mc=1.25, c=0.712, lambda_c=0.019, e0=0.934, ksi=0.7,
               P_atm=101.3, m=0.01, h0=7.05, ch=0.968, nb=1.1, A0=0.704, nd=3.5, z_max=4.0, cz=600.0, Den=1.42)
P0_KPA = 100.0
# ManzariDafalias numerics: tangent type, Jacobian type, integration scheme, tol_F, tol_R
MD_OPTIONS: tuple = ()
EPS_END = 0.20


def load_opensees():
    """The openseespy module, or None where it is not installed."""
    spec = importlib.util.find_spec("openseespylinux")  # located, not imported: its __init__ fails
    if spec is None or not spec.submodule_search_locations:
        return None
    d = Path(list(spec.submodule_search_locations)[0])
    blas = d / "lib" / "libblas.so.3"
    if blas.exists():
        ctypes.CDLL(str(blas), mode=ctypes.RTLD_GLOBAL)
    spec = importlib.util.spec_from_file_location("opensees", d / "opensees.so")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def opensees_test(ops, steps: int):
    """One SSPbrick (1 x 1 x 1), isotropic consolidation to p0 (elastic stage), then drained
    compression to EPS_END under constant lateral stress, in `steps` displacement steps.
    Returns (eps_a, q_kPa) arrays, compression positive."""
    ops.wipe()
    ops.model("basic", "-ndm", 3, "-ndf", 3)
    xyz = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
    for i, (x, y, z) in enumerate(xyz, 1):
        ops.node(i, float(x), float(y), float(z))
        ops.fix(i, int(x == 0), int(y == 0), int(z == 0))
    t = TOYOURA
    ops.nDMaterial("ManzariDafalias", 1, t["G0"], t["nu"], t["e_init"], t["Mc"], t["c"], t["lambda_c"], t["e0"],
                   t["ksi"], t["P_atm"], t["m"], t["h0"], t["ch"], t["nb"], t["A0"], t["nd"], t["z_max"],
                   t["cz"], t["Den"], *MD_OPTIONS)
    ops.element("SSPbrick", 1, 1, 2, 3, 4, 5, 6, 7, 8, 1)
    # confinement: p0 on the faces x = 1, y = 1, z = 1 (a quarter per node), tension positive
    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    f = -P0_KPA / 4.0
    for i, (x, y, z) in enumerate(xyz, 1):
        ops.load(i, f * x, f * y, f * z)
    ops.constraints("Plain")
    ops.numberer("Plain")
    ops.system("FullGeneral")
    ops.test("NormDispIncr", 1e-6, 100)
    ops.algorithm("KrylovNewton")
    ops.integrator("LoadControl", 0.05)
    ops.analysis("Static")
    ops.updateMaterialStage("-material", 1, "-stage", 0)
    if ops.analyze(20) != 0:
        raise RuntimeError("consolidation failed")
    ops.updateMaterialStage("-material", 1, "-stage", 1)
    ops.analyze(1)
    ops.loadConst("-time", 0.0)
    # shear: the top face goes down, the axial load follows; the lateral loads stay
    ops.timeSeries("Linear", 2)
    ops.pattern("Plain", 2, 2)
    for i, (x, y, z) in enumerate(xyz, 1):
        if z == 1:
            ops.load(i, 0.0, 0.0, -1.0)
    dz = EPS_END / steps
    ops.integrator("DisplacementControl", 7, 3, -dz)
    ops.analysis("Static")
    z0 = ops.nodeDisp(7, 3)
    eps, q = [0.0], [0.0]
    for _ in range(steps):
        if ops.analyze(1) != 0:
            raise RuntimeError(f"OpenSees step failed at eps_a = {eps[-1]:.4f}")
        s = ops.eleResponse(1, "stress")
        eps.append(-(ops.nodeDisp(7, 3) - z0))
        q.append(-(s[2] - 0.5 * (s[0] + s[1])))
    return np.array(eps), np.array(q)


def max_error(eps, q, eps_ref, q_ref) -> float:
    """max |q - q_ref| / max |q_ref| at the reference's strains, in %."""
    return 100.0 * float(np.max(np.abs(np.interp(eps_ref, eps, q) - q_ref)) / np.max(np.abs(q_ref)))


def median_time(fn, repeats):
    ts, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts), out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=5)
    a = ap.parse_args(argv)
    ops = load_opensees()
    if ops is None:
        print("openseespy is not installed (pip install 'granlab[peers]'): nothing to compare")
        return
    from bench import cfg  # the benchmark test of benchmarks/bench.py (1)
    from granlab.driver import run_test

    def granlab(num):
        c = cfg(eps_end=EPS_END, **num)
        res = run_test(c, c.tests[0])
        return res.column("eps_a"), res.column("q_kPa")

    granlab({"d_eps": 5e-3})  # compile / load the kernels
    g_ref = granlab({"d_eps": 6.25e-5, "step_control": "fixed"})
    o_ref = opensees_test(ops, 20000)
    rows = []
    g_settings = [("adaptive, error_tol 5e-3 (default)", {}),
                  ("adaptive, error_tol 1e-2", {"error_tol": 1e-2}),
                  ("adaptive, error_tol 3e-3", {"error_tol": 3e-3}),
                  ("adaptive, error_tol 1e-3", {"error_tol": 1e-3}),
                  ("adaptive, error_tol 3e-4", {"error_tol": 3e-4}),
                  ("fixed 2.5e-4", {"d_eps": 2.5e-4, "step_control": "fixed"}),
                  ("fixed 1.25e-4", {"d_eps": 1.25e-4, "step_control": "fixed"})]
    o_settings = [(f"{n} steps{' (default)' if n == 2000 else ''}", n) for n in (250, 500, 1000, 2000, 4000)]
    g_res, o_res = [], []
    for label, num in g_settings:  # interleaved with OpenSees' ladder where both have a rung
        t, (e, q) = median_time(lambda: granlab(num), a.repeats)
        g_res.append((label, t, max_error(e, q, *g_ref)))
    for label, n in o_settings:
        t, (e, q) = median_time(lambda: opensees_test(ops, n), a.repeats)
        o_res.append((label, t, max_error(e, q, *o_ref)))
    print(f"medians of {a.repeats}, in process; max error of q against each tool's own converged reference")
    for tool, res in (("granlab", g_res), ("OpenSees", o_res)):
        for label, t, err in res:
            print(f"  {tool:<9} {label:<36} {t:8.4f} s   max error {err:6.2f} %")
    g_def, o_def = g_res[0], [r for r in o_res if "default" in r[0]][0]
    rows.append(("(a) defaults", g_def, o_def))
    g_eq = min((r for r in g_res if r[2] <= 0.5), key=lambda r: r[1], default=None)
    o_eq = min((r for r in o_res if r[2] <= 0.5), key=lambda r: r[1], default=None)
    if g_eq and o_eq:
        rows.append(("(b) max error of q <= 0.5 %", g_eq, o_eq))
    for name, g, o in rows:
        print(f"{name}: granlab {g[0]} {g[1]:.4f} s ({g[2]:.2f} %), OpenSees {o[0]} {o[1]:.4f} s ({o[2]:.2f} %): "
              f"ratio OpenSees/granlab {o[1] / g[1]:.2f}")


if __name__ == "__main__":
    main()
