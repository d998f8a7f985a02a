"""Numerical error against run time (work-precision) for the tests of a config.

For each test: a reference solution (a fine increment, a high-order Lebedev rule, a tight
equilibrium tolerance) and a second one at twice the increment, combined by Richardson
extrapolation for a first-order scheme, y_ref = 2 y(d) - y(2d), which removes the leading
error term (the fine run alone is as far from the converged curve as it is from the run at
twice its increment, up to 0.4-0.7 % of q at a peak: as much as the errors of the settings
it is meant to measure); the difference of the fine run from the extrapolation is reported
as its own error.  Then a sweep over direction rule x (fixed increment sizes, and adaptive
increments at several error tolerances), and over the equilibrium tolerance at the
config's own numerics.  Errors of a setting, at its own output increments against
the reference interpolated in axial strain:

    q:  RMS and max of |q - q_ref| / max|q_ref|
    e:  RMS and max of |e - e_ref| / (max e_ref - min e_ref)   (e itself hardly varies)

Each setting is also compared with a reference of its own direction rule (same fine
increment and tolerances): columns ``int_err_*`` are then the time-integration and solver
error alone, without the error of the direction rule.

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
from ..errors import SimulationFailure


@dataclass(frozen=True)
class Sweep:
    """The settings a study sweeps: fixed d_eps [-], adaptive error tolerances [-], direction rules and
    equilibrium tolerances [-], and the reference (rule, d_eps [-]); repeats: timed runs per setting."""

    d_eps: tuple[float, ...] = (2e-3, 1e-3, 5e-4, 2.5e-4)  # fixed increments
    error_tols: tuple[float, ...] = (3e-2, 1e-2, 5e-3, 2e-3, 1e-3)  # adaptive increments
    adaptive_d_eps: float | None = None  # the largest adaptive increment (None: the config's d_eps)
    rules: tuple[str, ...] = ("bazant_oh_21", "bazant_oh_33", "bazant_oh_37", "lebedev_17")
    tolerances: tuple[float, ...] = (1e-6, 1e-9)
    reference_rule: str = "lebedev_23"
    reference_d_eps: float = 6.25e-5
    repeats: int = 1

    def __post_init__(self):
        if self.repeats < 1:  # a median of no runs
            raise ValueError(f"repeats: {self.repeats}; allowed: 1 or more")


def _with_numerics(cfg: C.Config, test: C.TestConfig, **num) -> tuple[C.Config, C.TestConfig]:
    new = cfg.updated_copy(numerics=num, tests=[test.name])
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
    """err_q_rms, err_q_max, err_e_rms, err_e_max [-] of a run against a reference interpolated in eps_a:
    |q - q_ref| / max|q_ref| and |e - e_ref| / (max e_ref - min e_ref)."""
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


class _Curve:
    """The columns of a reference curve that `errors` reads (eps_a, q_kPa, e)."""

    def __init__(self, data: pd.DataFrame):
        self.data = data


def extrapolated(fine, coarse) -> _Curve:
    """Richardson extrapolation of two runs of a first-order scheme at increments d (fine) and
    2 d (coarse): 2 y(d) - y(2 d) for q and e at the fine run's axial strains, over the strain
    range the coarse run covers (the fine run alone beyond it)."""
    x, xc = fine.data["eps_a"].to_numpy(), coarse.data["eps_a"].to_numpy()
    sgn = -1.0 if x[-1] < 0 else 1.0
    order = np.argsort(sgn * xc, kind="stable")
    inside = sgn * x <= sgn * xc[order][-1]
    out = {"eps_a": x}
    for name in ("q_kPa", "e"):
        y = fine.data[name].to_numpy()
        yc = np.interp(sgn * x, sgn * xc[order], coarse.data[name].to_numpy()[order])
        out[name] = np.where(inside, 2.0 * y - yc, y)
    return _Curve(pd.DataFrame(out))


def _reference(cfg, test, d_eps: float, tight: dict):
    """(Richardson-extrapolated reference, the fine run, its run time [s], the fine run's error
    against the extrapolation) for the numerics ``tight`` at d_eps and 2 d_eps; (None, ...) where
    the fine run fails; the fine run itself where the coarse one fails."""
    fine, t = _run(cfg, test, 1, d_eps=d_eps, **tight)
    if not fine.completed:
        return None, fine, t, {}
    coarse, _ = _run(cfg, test, 1, d_eps=2 * d_eps, **tight)
    if not coarse.completed:
        return fine, fine, t, {}
    ref = extrapolated(fine, coarse)
    return ref, fine, t, errors(fine, ref)


def study(cfg: C.Config, sweep: Sweep, log=print) -> tuple[pd.DataFrame, dict]:
    """Run the sweep on every test of cfg: (one row per test and setting with its errors, run time [s] and
    increments; test name -> its reference (rule, d_eps, time_s [s] of the fine run, whether it was extrapolated,
    the fine run's error against it))."""
    rows, refs = [], {}
    for test in cfg.tests:
        log(f"{test.name}: reference ({sweep.reference_rule}, d_eps {sweep.reference_d_eps:g} and twice it, "
            "extrapolated)")
        tight = dict(rule=sweep.reference_rule, step_control="fixed", equilibrium_tol=1e-11, control_tol=1e-9)
        ref, fine, t_ref, check = _reference(cfg, test, sweep.reference_d_eps, tight)
        if ref is None:
            raise SimulationFailure(f"{test.name}: the reference ({sweep.reference_rule}, d_eps "
                                    f"{sweep.reference_d_eps:g}) did not complete: {fine.reason}")
        refs[test.name] = dict(rule=sweep.reference_rule, d_eps=sweep.reference_d_eps, time_s=t_ref,
                               extrapolated=ref is not fine, fine_run_error=check)
        # per rule, a reference of the same rule: the error of a setting against it is the
        # time-integration (and solver) error alone, without the direction-rule error
        same = {}
        for r in dict.fromkeys(sweep.rules + (cfg.numerics.rule,)):
            rr = ref if r == sweep.reference_rule else _reference(cfg, test, sweep.reference_d_eps,
                                                                   {**tight, "rule": r})[0]
            if rr is not None:
                same[r] = rr
        etol = cfg.numerics.equilibrium_tol
        settings = [(r, "fixed", d, None, etol) for r in sweep.rules for d in sweep.d_eps]
        cap = sweep.adaptive_d_eps or cfg.numerics.d_eps
        settings += [(r, "adaptive", cap, t, etol) for r in sweep.rules for t in sweep.error_tols]
        base = cfg.numerics
        # the config's own numerics at each solver tolerance (and at its own)
        settings += [(base.rule, base.step_control, base.d_eps,
                      base.error_tol if base.step_control == "adaptive" else None, tol)
                     for tol in dict.fromkeys((etol,) + tuple(sweep.tolerances))]
        settings = list(dict.fromkeys(settings))
        for rule, mode, d, et, tol in settings:
            num = dict(rule=rule, step_control=mode, d_eps=d, equilibrium_tol=tol)
            if et is not None:
                num["error_tol"] = et
            res, t = _run(cfg, test, sweep.repeats, **num)
            row = dict(test=test.name, rule=rule, step_control=mode, d_eps=d, error_tol=et, equilibrium_tol=tol,
                       time_s=t, increments=res.meta.get("increments", 0), status=res.status)
            if res.completed:
                row.update(errors(res, ref))
                if rule in same:
                    row.update({f"int_{k}": v for k, v in errors(res, same[rule]).items()})
            rows.append(row)
            step = f"d_eps {d:<8g}" if mode == "fixed" else f"adaptive {et:<5g}"
            log(f"  {rule:<14} {step} tol {tol:<7g} {t:7.2f} s  {row['increments']:5d} increments  "
                + (f"q max {row['err_q_max']:.2e}  e max {row['err_e_max']:.2e}  (time integration: q "
                   f"{row.get('int_err_q_max', np.nan):.2e}, e {row.get('int_err_e_max', np.nan):.2e})"
                   if res.completed else res.status))
    return pd.DataFrame(rows), refs


def fastest_under(df: pd.DataFrame, target: float, prefix: str = "", by: tuple[str, ...] = ("test",)) -> pd.DataFrame:
    """Per test (or per ``by`` group), the fastest completed setting whose q and e max errors
    are <= target; prefix "int_" takes the time-integration errors (same-rule reference)."""
    q, e = f"{prefix}err_q_max", f"{prefix}err_e_max"
    if q not in df:
        return df.iloc[0:0]
    ok = df[(df["status"].isin(["completed", "liquefied"])) & (df[q] <= target) & (df[e] <= target)]
    return ok.sort_values("time_s").groupby(list(by), sort=False).head(1)


def work_precision_figure(df: pd.DataFrame, test: str):
    """Error against run time (log-log), a line per direction rule and step control:
    (a) against the reference rule (direction-rule and time-integration error together),
    (b) against each rule's own fine reference (time-integration error alone)."""
    from ..plot import subplots

    panels = [("err_q_max", "(a) against the reference rule")]
    if "int_err_q_max" in df:
        panels.append(("int_err_q_max", "(b) against the same rule's fine reference"))
    fig, axes = subplots(1, len(panels), figsize=(6.0 * len(panels), 4.6), squeeze=False)
    d = df[df["test"] == test]
    d = d[d["equilibrium_tol"] == d["equilibrium_tol"].mode().iloc[0]]
    for ax, (col, title) in zip(axes[0], panels):
        colors = {}
        for (rule, mode), g in d.groupby(["rule", "step_control"], sort=False):
            g = g.sort_values("time_s")
            ok = g[g[col].notna()] if col in g else g.iloc[0:0]
            kw = {"color": colors[rule]} if rule in colors else {}
            (ln,) = ax.loglog(ok["time_s"], ok[col], "o-" if mode == "adaptive" else "s--",
                              label=f"{rule}, {mode}", **kw)
            colors[rule] = ln.get_color()
            bad = g[g["status"] == "failed"]
            if len(bad):
                ax.plot(bad["time_s"], np.full(len(bad), np.nanmax(d.get(col, pd.Series([1.0])))), "x",
                        color=ln.get_color(), ms=9, label=f"{rule}, {mode} (failed)")
        ax.set_xlabel("run time [s] (median)")
        ax.set_ylabel("max |q - q_ref| / max|q_ref| [-]")
        ax.set_title(title, fontsize=10)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
    fig.suptitle(f"work-precision: {test} (adaptive: error_tol; fixed: d_eps)", fontsize=10)
    return fig


def report_markdown(df: pd.DataFrame, refs: dict, target: float, reference_rule: str) -> str:
    """A Markdown report of a study: per test, the reference and its self-check, then one
    row per setting (run time, increments, errors against the rule's own reference and
    against the reference rule), and the fastest settings under ``target``."""
    pct = lambda v: "-" if pd.isna(v) else f"{100 * v:.2f}"  # noqa: E731
    out = []
    for test, d in df.groupby("test", sort=False):
        ref = refs.get(test, {})
        chk = ref.get("fine_run_error", {})
        how = ("extrapolated (Richardson, first order) from fixed d_eps = {d} and twice it" if ref.get("extrapolated")
               else "fixed d_eps = {d} (the run at twice it failed: not extrapolated)").format(d=ref.get("d_eps"))
        out += [f"### {test}", "",
                f"Reference: {ref.get('rule')}, {how}, tolerances 1e-11 / 1e-9 "
                f"({ref.get('time_s', float('nan')):.1f} s for the fine run); the fine run alone is "
                f"{pct(chk.get('err_q_max'))} % (q, max) and {pct(chk.get('err_e_max'))} % (e, max) off the reference.", "",
                "| rule | increments | equilibrium tol | run time [s] | steps | q rms [%] | q max [%] | e rms [%] | "
                f"e max [%] | q max vs {reference_rule} [%] | e max vs {reference_rule} [%] |",
                "|---|---|---|---|---|---|---|---|---|---|---|"]
        for _, r in d.iterrows():
            step = (f"fixed {r['d_eps']:g}" if r["step_control"] == "fixed"
                    else f"adaptive {r['error_tol']:g} (max {r['d_eps']:g})")
            out.append(f"| {r['rule']} | {step} | {r['equilibrium_tol']:g} | {r['time_s']:.3f} | {int(r['increments'])} | "
                       f"{pct(r.get('int_err_q_rms'))} | {pct(r.get('int_err_q_max'))} | {pct(r.get('int_err_e_rms'))} | "
                       f"{pct(r.get('int_err_e_max'))} | {pct(r.get('err_q_max'))} | {pct(r.get('err_e_max'))} |"
                       if r["status"] in ("completed", "liquefied") else
                       f"| {r['rule']} | {step} | {r['equilibrium_tol']:g} | {r['time_s']:.3f} | {int(r['increments'])} | "
                       f"{r['status']} | | | | | |")
        out.append("")
        best = fastest_under(d, target, "int_", ("test", "rule"))
        for _, r in best.iterrows():
            step = (f"fixed d_eps {r['d_eps']:g}" if r["step_control"] == "fixed"
                    else f"adaptive, error_tol {r['error_tol']:g}")
            out.append(f"- fastest with time-integration errors <= {100 * target:g} %, {r['rule']}: {step}, "
                       f"{r['time_s']:.3f} s")
        out.append("")
    return "\n".join(out)
