"""Simulated against measured curves on a common abscissa.

NRMSE of a quantity y (q, e, eps_v, p, u), the one metric of ``granlab run``,
``granlab calibrate`` and experiments/karlsruhe_validation.py:

* the measured points compared are those from the start of the simulation up to
  the test's configured end (the axial-strain target of its last step; without
  one, where a completed run ended, or the end of the measured curve for a run
  that stopped early), :func:`scoring_end`;
* the simulation is interpolated linearly in axial strain at each of them; beyond
  the last simulated point (a simulation that stopped early) its last value is
  held;
* NRMSE = sqrt(mean((y_sim - y_meas)^2)) / R, R = max(y_meas) - min(y_meas) over
  the whole measured curve.

So a run that stops early is scored on the same points, with the same
normalisation, as one that completes.  Extension tests use -eps_a as abscissa.
Cyclic tests are not compared this way (the curves are not single-valued in
eps_a).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

QUANTITIES = ("q_kPa", "sigma_ratio", "eps_v", "e", "p_kPa", "u_kPa")  # in the order of the summary


def compared_points(x_sim, x_exp, x_end=None) -> np.ndarray:
    """Mask of the measured points that are scored: from the start of the simulation
    (its smallest abscissa) up to x_end (the configured end, same sign convention as
    the abscissae; None: the end of the measured curve)."""
    x_sim, x_exp = np.asarray(x_sim, float), np.asarray(x_exp, float)
    m = x_exp >= np.min(x_sim)
    if x_end is not None:
        m &= x_exp <= x_end * (1.0 + 1e-9) + 1e-12
    return m


def nrmse_to_end(x_sim, y_sim, x_exp, y_exp, x_end=None) -> float | None:
    """The module's NRMSE (above) of one curve; None where fewer than two measured points
    are compared, the measured range is zero or there is no simulated point."""
    x_sim, y_sim = np.asarray(x_sim, float), np.asarray(y_sim, float)
    x_exp, y_exp = np.asarray(x_exp, float), np.asarray(y_exp, float)
    ok = np.isfinite(x_sim) & np.isfinite(y_sim)
    x_sim, y_sim = x_sim[ok], y_sim[ok]
    if len(x_sim) == 0 or len(x_exp) == 0:
        return None
    order = np.argsort(x_sim, kind="stable")
    x_sim, y_sim = x_sim[order], y_sim[order]
    m = compared_points(x_sim, x_exp, x_end)
    if m.sum() < 2:
        return None
    rng = float(np.ptp(y_exp))
    if rng <= 0:
        return None
    ys = np.interp(x_exp[m], x_sim, y_sim)  # np.interp holds the end values outside x_sim
    return float(np.sqrt(np.mean((ys - y_exp[m]) ** 2)) / rng)


def configured_end(test) -> float | None:
    """The axial-strain target of a test's last step (a granlab.config.TestConfig), or None."""
    steps = getattr(test, "steps", None) or []
    if not steps:
        return None
    until = getattr(steps[-1], "until", None)
    v = getattr(until, "eps_a", None) if until is not None else None
    return None if v is None else float(v)


def simulated_column(sim: pd.DataFrame, name: str) -> np.ndarray | None:
    """The simulated quantity ``name`` (sigma_ratio = sigma_1/sigma_3 derived), or None where the run lacks it."""
    if name in sim:
        return sim[name].to_numpy(float)
    if name == "sigma_ratio" and {"sigma_1_kPa", "sigma_3_kPa"} <= set(sim):
        return (sim["sigma_1_kPa"] / sim["sigma_3_kPa"]).to_numpy(float)
    return None


def abscissae(sim: pd.DataFrame, exp: pd.DataFrame, end: float | None = None):
    """(x_sim, x_exp, x_end): axial strain, negated for extension tests (the measured
    curve ends at eps_a < 0)."""
    sgn = -1.0 if exp["eps_a"].iloc[-1] < 0 else 1.0
    x_end = None if end is None else sgn * end
    return sgn * sim["eps_a"].to_numpy(float), sgn * exp["eps_a"].to_numpy(float), x_end


def scoring_end(sim: pd.DataFrame, end: float | None = None, completed: bool | None = None) -> float | None:
    """The axial strain up to which a simulation is scored: the test's configured end where it
    has one (an eps_a target of its last step); else, for a run that completed, where it ended
    (it reached its end condition there); else None (the end of the measured curve).  Without
    either argument: ``sim.attrs["eps_a_end"]`` where the driver records it, else the run is
    taken as completed (granlab run reports an incomplete test as such beside its score)."""
    if end is not None:
        return float(end)
    if completed is None:
        rec = sim.attrs.get("eps_a_end") if hasattr(sim, "attrs") else None
        if rec is not None:
            return float(rec)
        completed = True
    if completed and len(sim):
        return float(sim["eps_a"].iloc[-1])
    return None


def curve_errors(sim: pd.DataFrame, exp: pd.DataFrame, curves, end: float | None = None,
                 completed: bool | None = True) -> dict[str, tuple[float | None, int]]:
    """curve -> (NRMSE or None where it is undefined, number of measured points compared), scored
    up to :func:`scoring_end` (end: the test's configured end, :func:`configured_end`; completed:
    whether the run reached it)."""
    xs, xe, x_end = abscissae(sim, exp, scoring_end(sim, end, completed) if len(sim) else end)
    n = int(np.sum(compared_points(xs, xe, x_end))) if len(xs) else 0
    out = {}
    for c in curves:
        ys = simulated_column(sim, c)
        out[c] = (None, 0) if ys is None or not len(xs) else (nrmse_to_end(xs, ys, xe, exp[c].to_numpy(float), x_end), n)
    return out


def compared_quantities(exp: pd.DataFrame) -> list[str]:
    """The measured quantities granlab run scores: q (else sigma_1/sigma_3), eps_v (else e), p, u."""
    return [name for name in QUANTITIES if name in exp
            and not (name == "sigma_ratio" and "q_kPa" in exp) and not (name == "e" and "eps_v" in exp)]


def compare(sim: pd.DataFrame, exp: pd.DataFrame, cyclic: bool = False, end: float | None = None,
            completed: bool | None = None) -> dict:
    """NRMSE per quantity measured and simulated (:func:`compared_quantities`), scored up to
    :func:`scoring_end`; a quantity whose NRMSE is undefined is left out."""
    if cyclic or len(exp) < 2 or len(sim) < 1:
        return {}
    names = [c for c in compared_quantities(exp) if simulated_column(sim, c) is not None]
    return {c: v for c, (v, _) in curve_errors(sim, exp, names, end, completed).items() if v is not None}
