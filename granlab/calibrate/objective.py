"""The objective: simulate every selected test with a candidate parameter set and
measure the distance of its curves to the measurements.

Per test t and curve c, NRMSE_tc is :func:`granlab.analysis.compare.nrmse_to_end`, the
metric of ``granlab run``: the simulation interpolated linearly in axial strain
at the N_tc measured points from its start up to the test's configured end (its
last value held beyond where it stopped), RMS of (simulation - measurement),
divided by the measured range of the whole curve.  With weights w_c:

* ``mean_nrmse`` (default): J = mean_t [ sum_c w_c NRMSE_tc / sum_c w_c ];
* ``paper``: J = sqrt( sum_t sum_c w_c sum_i ((y_sim,i - y_meas,i) / R_tc)^2 )
  = sqrt( sum_t sum_c w_c N_tc NRMSE_tc^2 ), the square root of the sum of the
  squared normalised differences over every measured point.

A candidate whose simulation fails (a test does not complete, a curve has no
common strain range, an exception) gets J = penalty + |u - u_start| (u the
normalised parameters), finite, so CMA-ES ranks it last and is drawn back to
the start; never NaN.
"""

from __future__ import annotations

import math
import time
import traceback

import numpy as np

from .. import config as C
from ..analysis.compare import configured_end, curve_errors
from ..driver import run_test
from .schema import Problem, curves_of

OK, FAILED = "ok", "failed"


def values_of(problem: Problem, u) -> dict[str, float]:
    """Normalised coordinates u in [0, 1]^n -> parameter values (YAML names)."""
    return {p.name: p.from_unit(x) for p, x in zip(problem.params, u)}


def start_unit(problem: Problem) -> np.ndarray:
    """The start values of the free parameters in normalised coordinates u in [0, 1]^n."""
    return np.array([p.to_unit(p.start) for p in problem.params])


def sand_with(problem: Problem, values: dict[str, float]) -> dict:
    """The starting sand (as written) with the free parameters replaced."""
    sand = {k: v for k, v in problem.sand_data.items()}
    sand["parameters"] = {**problem.sand_data["parameters"], **{k: float(v) for k, v in values.items()}}
    return sand


def config_with(problem: Problem, values: dict[str, float]) -> C.Config:
    """The base run config with the candidate's sand (ConfigError where a value is out of range)."""
    return problem.base.updated_copy(f"{problem.path} (candidate)", sand=sand_with(problem, values))


def combine(per_curve: dict[str, dict[str, tuple[float, int]]], weights: dict[str, float], form: str,
            test_weights: dict[str, dict[str, float]] | None = None) -> tuple[float, dict]:
    """(objective, per-test values) from test -> curve -> (NRMSE, N); test_weights: a test's own
    curve weights where they differ from `weights` (undrained_curves)."""
    per_test = {}
    tw = test_weights or {}
    if form == "mean_nrmse":
        for t, cv in per_curve.items():
            w = tw.get(t, weights)
            wsum = sum(w[c] for c in cv)
            per_test[t] = sum(w[c] * e for c, (e, _) in cv.items()) / wsum
        return float(np.mean(list(per_test.values()))), per_test
    if form == "paper":
        total = 0.0
        for t, cv in per_curve.items():
            w = tw.get(t, weights)
            s = sum(w[c] * n * e * e for c, (e, n) in cv.items())
            per_test[t] = math.sqrt(s)
            total += s
        return math.sqrt(total), per_test
    raise ValueError(f"unknown objective form {form!r}; allowed: mean_nrmse, paper")


def evaluate(problem: Problem, u) -> dict:
    """One candidate: a plain dict with objective, per_test, status, reason, time_s.  Never raises
    for a simulation problem."""
    t0 = time.perf_counter()
    u = np.asarray(u, float)
    spec = problem.spec
    weights = {c: w for c, w in spec.curves.items() if w > 0}
    test_weights: dict = {}
    per_curve: dict = {}
    reason = ""
    try:
        cfg = config_with(problem, values_of(problem, u))
        for test in cfg.tests:
            res = run_test(cfg, test)
            if not res.completed:
                reason = f"{test.name}: {res.status}: {res.reason}"
                break
            test_weights[test.name] = curves_of(spec, test)
            errs = curve_errors(res.data, problem.experiments[test.name], test_weights[test.name], configured_end(test),
                                res.completed)
            missing = [c for c, (e, _) in errs.items() if e is None or not math.isfinite(e)]
            if missing:
                reason = f"{test.name}: no common axial-strain range with the measurement for {', '.join(missing)}"
                break
            per_curve[test.name] = errs
    except C.ConfigError as exc:
        reason = f"invalid parameter set: {exc}"
    except Exception as exc:  # noqa: BLE001 - a candidate must not stop the calibration
        tb = traceback.extract_tb(exc.__traceback__)[-1]
        reason = f"{type(exc).__name__}: {exc} (at {tb.filename.rsplit('/', 1)[-1]}:{tb.lineno})"
    if not reason:
        obj, per_test = combine(per_curve, weights, spec.objective, test_weights)
        if math.isfinite(obj):
            return dict(objective=obj, per_test=per_test, status=OK, reason="", time_s=time.perf_counter() - t0)
        reason = f"objective not finite ({obj})"
    pen = float(spec.penalty + np.linalg.norm(u - start_unit(problem)))
    per_test = {t: combine({t: cv}, weights, spec.objective, test_weights)[0] for t, cv in per_curve.items()}
    return dict(objective=pen, per_test=per_test, status=FAILED, reason=reason.replace("\n", " "),
                time_s=time.perf_counter() - t0)
