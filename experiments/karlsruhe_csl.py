#!/usr/bin/env python3
"""Fit e_c = e_ref exp[-lambda (p/p_ref)^xi] (paper Eq. 7, p_ref = 100 kPa, the sands' default) to the end states of
Karlsruhe drained tests (mean e and p over eps_a >= 20 %).  Prints the fitted constants.

    python experiments/karlsruhe_csl.py                 # TMD1-25: the provisional set
    python experiments/karlsruhe_csl.py TMD2 TMD5 ...   # only these (a calibration's own tests)
"""

import sys
from pathlib import Path

import granlab  # noqa: F401  (before numpy: its BLAS single-threaded, as under the CLI)
import numpy as np
from scipy.optimize import least_squares

from granlab.experiments import load_experiment
from granlab.micromech.critical_state import critical_void_ratio
from granlab.parameters import default

here = Path(__file__).resolve().parent / "karlsruhe_fine_sand"
pts = []
names = sys.argv[1:] or [f"TMD{i}" for i in range(1, 26)]
for name in names:
    d, _ = load_experiment(here / f"{name}.csv")
    tail = d[d["eps_a"] >= 0.20]
    pts.append((tail["p_kPa"].mean(), tail["e"].mean()))
p, e = np.array(pts).T


def res(x):
    return critical_void_ratio(p, x[0], x[1], x[2], default("p_ref_kPa")) - e


fit = least_squares(res, [1.0, 0.1, 0.5], bounds=([0.1, 1e-4, 0.01], [5, 10, 2]))
print(f"{len(names)} tests: e_ref = {fit.x[0]:.4f}, lambda = {fit.x[1]:.4f}, xi = {fit.x[2]:.4f}, rms = {np.sqrt(np.mean(fit.fun**2)):.4f}")
