"""Simulated against measured curves on a common abscissa.

NRMSE of a quantity y (q, e, eps_v, p, u):  the simulation is interpolated
linearly in axial strain at every measured point whose axial strain lies in the
range covered by both curves; NRMSE = sqrt(mean((y_sim - y_meas)^2)) divided by
the measured range max(y_meas) - min(y_meas) over those points.  Extension tests
use -eps_a as abscissa.  Cyclic tests are not compared this way (the curves are
not single-valued in eps_a).
"""

from __future__ import annotations

import numpy as np
import pandas as pd


def nrmse(x_sim, y_sim, x_exp, y_exp) -> float | None:
    x_sim, y_sim = np.asarray(x_sim, float), np.asarray(y_sim, float)
    x_exp, y_exp = np.asarray(x_exp, float), np.asarray(y_exp, float)
    order = np.argsort(x_sim, kind="stable")
    x_sim, y_sim = x_sim[order], y_sim[order]
    lo, hi = max(x_sim.min(), x_exp.min()), min(x_sim.max(), x_exp.max())
    m = (x_exp >= lo) & (x_exp <= hi)
    if m.sum() < 2:
        return None
    rng = float(np.ptp(y_exp[m]))
    if rng <= 0:
        return None
    ys = np.interp(x_exp[m], x_sim, y_sim)
    return float(np.sqrt(np.mean((ys - y_exp[m]) ** 2)) / rng)


def simulated_column(sim: pd.DataFrame, name: str) -> np.ndarray | None:
    if name in sim:
        return sim[name].to_numpy(float)
    if name == "sigma_ratio" and {"sigma_1_kPa", "sigma_3_kPa"} <= set(sim):
        return (sim["sigma_1_kPa"] / sim["sigma_3_kPa"]).to_numpy(float)
    return None


def compare(sim: pd.DataFrame, exp: pd.DataFrame, cyclic: bool = False) -> dict:
    """NRMSE per quantity measured and simulated (q or sigma_ratio; eps_v or e; p, u)."""
    if cyclic or len(exp) < 2:
        return {}
    sgn = -1.0 if exp["eps_a"].iloc[-1] < 0 else 1.0
    xs, xe = sgn * sim["eps_a"].to_numpy(float), sgn * exp["eps_a"].to_numpy(float)
    out = {}
    for name in ("q_kPa", "sigma_ratio", "eps_v", "e", "p_kPa", "u_kPa"):
        if name == "sigma_ratio" and "q_kPa" in exp:
            continue
        if name == "e" and "eps_v" in exp:
            continue
        if name not in exp:
            continue
        ys = simulated_column(sim, name)
        if ys is None:
            continue
        v = nrmse(xs, ys, xe, exp[name].to_numpy(float))
        if v is not None:
            out[name] = v
    return out
