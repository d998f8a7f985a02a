#!/usr/bin/env python3
"""Fit e_c = e_ref exp[-lambda (p/100 kPa)^xi] (paper Eq. 7) to the end states of the
Karlsruhe drained tests TMD1-25 (mean e and p over eps_a >= 20 %), for the provisional
sand set configs/sands/karlsruhe_fine_sand.yaml.  Prints the fitted constants."""

from pathlib import Path

import numpy as np
from scipy.optimize import least_squares

from granlab.experiments import load_experiment

here = Path(__file__).resolve().parent / "karlsruhe_fine_sand"
pts = []
for i in range(1, 26):
    d, _ = load_experiment(here / f"TMD{i}.csv")
    tail = d[d["eps_a"] >= 0.20]
    pts.append((tail["p_kPa"].mean(), tail["e"].mean()))
p, e = np.array(pts).T


def res(x):
    return x[0] * np.exp(-x[1] * (p / 100.0) ** x[2]) - e


fit = least_squares(res, [1.0, 0.1, 0.5], bounds=([0.1, 1e-4, 0.01], [5, 10, 2]))
print(f"e_ref = {fit.x[0]:.4f}, lambda = {fit.x[1]:.4f}, xi = {fit.x[2]:.4f}, rms = {np.sqrt(np.mean(fit.fun**2)):.4f}")
