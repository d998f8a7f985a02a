"""Numerical error against run time (work-precision) for the tests of a config.

For each test: a reference solution (a fine increment, a high-order Lebedev rule, a tight
equilibrium tolerance), checked by a second reference at twice the increment (the
difference of the two is reported: a first-order scheme's reference error is about that
difference), then a sweep over increment size x direction rule, and over the equilibrium
tolerance at the default rule.  Errors of a setting, at its own output increments against
the reference interpolated in axial strain:

    q:  RMS and max of |q - q_ref| / max|q_ref|
    e:  RMS and max of |e - e_ref| / (max e_ref - min e_ref)   (e itself hardly varies)

Run time: median of ``repeats`` runs.  Failed settings are kept (status, no error).
"""

from __future__ import annotations

import statistics
import time
from dataclasses import dataclass

import numpy as np
import pandas as pd

from .. import config as C
from ..driver import run_test


@dataclass(frozen=True)
class Sweep:
    d_eps: tuple[float, ...] = (2e-3, 1e-3, 5e-4, 2.5e-4)
    rules: tuple[str, ...] = ("bazant_oh_21", "bazant_oh_33", "bazant_oh_37", "lebedev_17")
    tolerances: tuple[float, ...] = (1e-6, 1e-9)
    reference_rule: str = "lebedev_23"
    reference_d_eps: float = 6.25e-5
    repeats: int = 1


def _with_numerics(cfg: C.Config, test: C.TestConfig, **num) -> tuple[C.Config, C.TestConfig]:
    data = C.canonical(cfg)
    data["numerics"].update(num)
    data["tests"] = [t for t in data["tests"] if t["name"] == test.name]
    new = C.config_from_dict(data)
    return new, new.tests[0]


def _run(cfg, test, repeats, **num):
    c, t = _with_numerics(cfg, test, **num)
    times, res = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        res = run_test(c, t)
        times.append(time.perf_counter() - t0)
        if not res.completed:
            break
    return res, statistics.median(times)


def errors(res, ref) -> dict:
    x, xr = res.data["eps_a"].to_numpy(), ref.data["eps_a"].to_numpy()
    sgn = -1.0 if xr[-1] < 0 else 1.0
    order = np.argsort(sgn * xr, kind="stable")
    out = {}
    for col, norm in (("q", np.max(np.abs(ref.data["q_kPa"]))), ("e", np.ptp(ref.data["e"]))):
        name = "q_kPa" if col == "q" else "e"
        yr = ref.data[name].to_numpy()[order]
        yi = np.interp(sgn * x, sgn * xr[order], yr)
        d = np.abs(res.data[name].to_numpy() - yi) / max(norm, 1e-300)
        out[f"err_{col}_rms"] = float(np.sqrt(np.mean(d**2)))
        out[f"err_{col}_max"] = float(np.max(d))
    return out


def study(cfg: C.Config, sweep: Sweep, log=print) -> tuple[pd.DataFrame, dict]:
    rows, refs = [], {}
    for test in cfg.tests:
        log(f"{test.name}: reference ({sweep.reference_rule}, d_eps {sweep.reference_d_eps:g})")
        ref, t_ref = _run(cfg, test, 1, rule=sweep.reference_rule, d_eps=sweep.reference_d_eps,
                          equilibrium_tol=1e-11, control_tol=1e-9)
        if not ref.completed:
            raise RuntimeError(f"{test.name}: the reference did not complete: {ref.reason}")
        ref2, _ = _run(cfg, test, 1, rule=sweep.reference_rule, d_eps=2 * sweep.reference_d_eps,
                       equilibrium_tol=1e-11, control_tol=1e-9)
        check = errors(ref2, ref) if ref2.completed else {}
        refs[test.name] = dict(rule=sweep.reference_rule, d_eps=sweep.reference_d_eps, time_s=t_ref,
                               self_check_2x_d_eps=check)
        settings = [(r, d, cfg.numerics.equilibrium_tol) for r in sweep.rules for d in sweep.d_eps]
        settings += [(cfg.numerics.rule, cfg.numerics.d_eps, tol) for tol in sweep.tolerances
                     if tol != cfg.numerics.equilibrium_tol]
        for rule, d, tol in settings:
            res, t = _run(cfg, test, sweep.repeats, rule=rule, d_eps=d, equilibrium_tol=tol)
            row = dict(test=test.name, rule=rule, d_eps=d, equilibrium_tol=tol, time_s=t,
                       increments=res.meta.get("increments", 0), status=res.status)
            if res.completed:
                row.update(errors(res, ref))
            rows.append(row)
            log(f"  {rule:<14} d_eps {d:<8g} tol {tol:<7g} {t:7.2f} s  "
                + (f"q max {row['err_q_max']:.2e}  e max {row['err_e_max']:.2e}" if res.completed else res.status))
    return pd.DataFrame(rows), refs


def fastest_under(df: pd.DataFrame, target: float) -> pd.DataFrame:
    """Per test, the fastest completed setting whose q and e max errors are <= target."""
    ok = df[(df["status"].isin(["completed", "liquefied"])) & (df["err_q_max"] <= target) & (df["err_e_max"] <= target)]
    return ok.sort_values("time_s").groupby("test", sort=False).head(1)


def work_precision_figure(df: pd.DataFrame, test: str):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.6), constrained_layout=True)
    d = df[df["test"] == test]
    for rule, g in d.groupby("rule", sort=False):
        g = g.sort_values("time_s")
        ok = g[g["err_q_max"].notna()] if "err_q_max" in g else g.iloc[0:0]
        (ln,) = ax.loglog(ok["time_s"], ok["err_q_max"], "o-", label=rule)
        bad = g[g["status"] == "failed"]
        if len(bad):
            ax.plot(bad["time_s"], np.full(len(bad), np.nanmax(d.get("err_q_max", pd.Series([1.0])))), "x",
                    color=ln.get_color(), ms=9, label=f"{rule} (failed)")
    ax.set_xlabel("run time [s] (median)")
    ax.set_ylabel("max |q - q_ref| / max|q_ref| [-]")
    ax.set_title(f"work-precision: {test}", fontsize=10)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    return fig
