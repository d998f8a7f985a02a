"""Run one element test: initial state, then each step increment by increment.

The integrator reports, the driver decides: a failed increment is halved (up to
``max_cutbacks`` times) and the increment grows back after successes; a test
that still cannot proceed stops with a TestFailure naming the step, the strain,
the state and the reason, and the rows computed so far are kept.

Every step has a budget, so no test runs away: it stops INCOMPLETE (status
``failed``, with its reason) when it has used ``numerics.max_increments``
increments, when |eps_a| passes STRAIN_LIMIT, or when none of its ``until``
targets has come closer over STALL_INCREMENTS increments and STALL_EPS_A of
axial strain (a cyclic step without ``until.cycles``: over STALL_CYCLES cycles).
None of these touches a run that reaches its end condition.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from .. import config as C
from ..micromech import IncrementFailure, Material, MaterialError, Numerics
from ..micromech.voigt import eps_q_invariant, q_invariant
from . import paths as P
from .control import ControlFailure, solve_mixed

COMPLETED, LIQUEFIED, FAILED = "completed", "liquefied", "failed"


STRAIN_LIMIT = 0.5  # |eps_a| beyond which a step stops (50 %; until targets are bounded by it in the schema)
STALL_INCREMENTS = 500  # a step stops when no until target came closer over this many increments ...
STALL_EPS_A = 0.2  # ... and this much axial strain (both: a slow start or a softening dip is not a stall)
STALL_CYCLES = 50  # a cyclic step without until.cycles stops when no target came closer over this many cycles


def _num(v: float, unit: str = "", fixed: str = ".2f") -> str:
    """A number of a message: fixed decimals where that is short, else 4 significant digits."""
    if not np.isfinite(v) or abs(v) >= 1e6:
        return f"{v:.4g}{unit}"
    return f"{v:{fixed}}{unit}"


def reason_class(reason: str) -> str:
    """A failure reason with its location and numbers removed, for counting failures by kind:
    the test and step prefix, numbers as '#', the contact's direction and force, and the
    explanation of a limit point shortened."""
    import re

    r = re.sub(r"^[^:]*: failed: ", "", reason)
    r = re.sub(r"^step \d+ \([a-z_]+\) stopped at [^:]*: ", "", r)
    r = re.sub(r"[-+]?\d+(\.\d+)?(e[-+]?\d+)?", "#", r)
    r = re.sub(r" \(direction #, f_n = # N, also in # substeps\)", "", r)
    r = re.sub(r"; the contact is at a limit point.*", ": a contact at the limit point of its force-slip law", r)
    return r[:140]


class TestFailure(RuntimeError):
    def __init__(self, step: int, kind: str, q: dict, reason: str):
        self.step, self.kind, self.q, self.reason = step, kind, q, reason
        super().__init__(
            f"step {step + 1} ({kind}) stopped at eps_a = {_num(q['eps_a'], fixed='.5f')}, p = "
            f"{_num(q['p_kPa'], ' kPa')}, q = {_num(q['q_kPa'], ' kPa')}, e = {_num(q['e'], fixed='.4f')}: {reason}")


_UNIT = {"q_kPa": " kPa", "p_kPa": " kPa", "sigma_a_kPa": " kPa"}


def _targets_text(until, best: dict) -> str:
    """'until.q_kPa = 1e+04 kPa (closest 512.3 kPa)' for the targets of a step."""
    if until is None:
        return "no until"
    parts = []
    for k in ("eps_a", "eps_v", "q_kPa", "p_kPa", "eta", "sigma_a_kPa", "ru", "eps_a_da", "cycles"):
        tv = getattr(until, k, None)
        if tv is None:
            continue
        u = _UNIT.get(k, "")
        s = f"until.{k} = {tv:.6g}{u}"
        if k in best:
            s += f" (closest {best[k]:.6g}{u})"
        parts.append(s)
    if getattr(until, "liquefaction", False):
        parts.append("until.liquefaction")
    return "; ".join(parts)


@dataclass
class Result:
    """How one test ended and its rows (one dict per committed increment, the CSV's columns).
    ``data`` is the same table as a pandas DataFrame, built on first use (the run itself needs
    no pandas)."""

    name: str
    rows: list
    status: str
    reason: str = ""
    run_time_s: float = 0.0
    meta: dict = field(default_factory=dict)
    snapshots: list = field(default_factory=list)  # diagnostics: per-direction contact data at rose strains
    columns: tuple = ()  # the column names (from the rows where there are any)

    def __post_init__(self):
        if self.rows:
            self.columns = tuple(self.rows[0])

    @property
    def completed(self) -> bool:
        return self.status in (COMPLETED, LIQUEFIED)

    def column(self, name: str) -> np.ndarray:
        """One column as a float array."""
        return np.array([r.get(name, np.nan) for r in self.rows], dtype=float)

    @property
    def data(self):
        df = self.__dict__.get("_df")
        if df is None:
            import pandas as pd

            df = pd.DataFrame(self.rows, columns=list(self.columns))
            self.__dict__["_df"] = df
        return df


def build_material(cfg: C.Config, test: C.TestConfig) -> Material:
    """The material of a test: the config's sand parameters and effective fabric at the test's omega."""
    num = cfg.numerics
    numerics = Numerics(rule=num.rule, contact_tol=num.contact_tol, contact_substeps=num.contact_substeps,
                        equilibrium_tol=num.equilibrium_tol, nv_update=num.nv_update)
    return Material.from_sand(cfg.sand.parameters, cfg.effective_fabric, test.omega_deg, numerics)


def quantities(sigma, eps, e, ctx: P.Context) -> dict:
    p = (float(sigma[0]) + float(sigma[1]) + float(sigma[2])) / 3.0
    q = q_invariant(sigma)
    out = dict(eps_a=float(eps[0]), eps_r=float(0.5 * (eps[1] + eps[2])),
               eps_v=float(eps[0]) + float(eps[1]) + float(eps[2]),
               eps_q=eps_q_invariant(eps), sigma_1_kPa=float(sigma[0]), sigma_2_kPa=float(sigma[1]),
               sigma_3_kPa=float(sigma[2]), p_kPa=p, q_kPa=q, eta=q / p if p > 0 else np.nan, e=float(e),
               sigma_a_kPa=float(sigma[0]))
    if ctx.sr0 is not None:
        u = ctx.sr0 - 0.5 * (sigma[1] + sigma[2])
        out["u_kPa"] = float(u)
        out["ru"] = float(u / ctx.sr0)
    den = sigma[0] - sigma[2]
    out["b"] = float((sigma[1] - sigma[2]) / den) if abs(den) > 1e-9 * max(p, 1.0) else np.nan
    out["cycle"] = 1 + ctx.reversals // 2
    out["cycles"] = ctx.reversals // 2
    pts = ctx.cycle_eps_hist[-2:] + [float(eps[0])]
    out["eps_a_da"] = max(pts) - min(pts)
    return out


_CONTINUOUS = ("eps_a", "eps_v", "q_kPa", "p_kPa", "eta", "sigma_a_kPa", "ru")


def _crossed(target, v0, v_old, v_new) -> bool:
    side = np.sign(target - v0)
    if side == 0:
        return True
    return np.sign(target - v_new) != side


MIN_ADAPTIVE_FRACTION = 1e-4  # adaptive increments: the smallest, relative to d_eps (d_p_kPa)
ADAPTIVE_FIRST_FRACTION = 1e-2  # adaptive increments: the first of a step, relative to d_eps (d_p_kPa)
MAX_REJECTIONS = 12  # adaptive increments: retries of one increment with a smaller size
PLATEAU_SHRINK = 0.125  # adaptive: an error still above half the first at this fraction of the first size is a plateau
MAX_ROLLBACKS = 100  # rollbacks per step (branch jumps, dead ends)
ROLLBACK_DEPTH = 16  # committed increments kept to undo
MAX_ROLLBACK_STREAK = 5  # rollbacks in a row without getting past the furthest increment: 1, 2, 4, 8, 16 undone
ROLLBACK_SHRINK = 0.25  # a redone increment: this fraction of the undone one
ROLLBACK_HOLD = 8  # increments after a rollback during which the increment stays below the undone one


def local_error(dsig, deps, D_start, p_kPa) -> float:
    """Local error estimate of one backward-Euler increment, relative to p.

    Backward Euler takes the stress increment with the tangent at the end of the
    increment, forward Euler would take D_start d_eps; both are first order and their
    difference is twice the leading local error term, (1/2) d^2 sigma/d eps^2 h^2."""
    return 0.5 * float(np.max(np.abs(dsig - D_start @ deps))) / max(abs(p_kPa), 1.0)


class _StepDone(Exception):
    pass


class _Rollback(Exception):
    """The increment cannot be taken from the committed state: undo the last one."""

    def __init__(self, failure: "TestFailure"):
        super().__init__(str(failure))
        self.failure = failure


@dataclass
class _Snapshot:
    """What a committed increment changed, to undo it."""

    state: object
    D: np.ndarray
    ctx: dict
    n_rows: int
    n_snaps: int
    h: float  # the size of the increment taken from this snapshot
    n_inc: int


def _ctx_copy(ctx: P.Context) -> dict:
    return dict(sigma=ctx.sigma.copy(), eps=ctx.eps.copy(), e=ctx.e, ramp_done=ctx.ramp_done,
                cyc_sign=ctx.cyc_sign, reversals=ctx.reversals, cycle_eps_hist=list(ctx.cycle_eps_hist))


def run_test(cfg: C.Config, test: C.TestConfig, material: Material | None = None) -> Result:
    """Run one test of a config.  Never raises for a simulation problem: the
    Result says how the test ended."""
    t0 = time.perf_counter()
    num = cfg.numerics
    sig0 = test.initial.stress()
    stats = dict(increments=0, cutbacks=0, rejected=0, rollbacks=0)
    try:
        mat = material or build_material(cfg, test)
        state = mat.initial_state(sig0, test.initial.e0)
    except (MaterialError, ArithmeticError, np.linalg.LinAlgError) as exc:
        return Result(test.name, [], FAILED,
                      f"initial state (p = {_num(float(np.mean(sig0[:3])), ' kPa')}, e0 = {test.initial.e0:g}): "
                      f"{exc}", time.perf_counter() - t0, meta=stats, columns=("step", "eps_a", "p_kPa", "q_kPa", "e"))
    ctx = P.Context(sigma=sig0.copy(), eps=np.zeros(6), e=test.initial.e0)
    any_undrained = any(P.is_undrained(s) for s in test.steps)
    any_cyclic = any(isinstance(s, C.CyclicTriaxialStep) for s in test.steps)
    any_b = any(isinstance(s, C.TrueTriaxialStep) for s in test.steps)
    rows: list[dict] = []

    diag = test.diagnostics[0] if test.diagnostics else None
    rose, snaps = list(test.rose_at_eps_a), []
    if diag is not None:
        from ..analysis import anisotropy as _an

    def record(step_i, iters, resid, q):
        row = {"step": step_i + 1}
        for k in ("eps_a", "eps_r", "eps_v", "eps_q", "sigma_1_kPa", "sigma_2_kPa", "sigma_3_kPa",
                  "p_kPa", "q_kPa", "eta", "e"):
            row[k] = q[k]
        if any_undrained:
            row["u_kPa"] = q.get("u_kPa", 0.0)
        if any_b:
            row["b"] = q["b"]
        if any_cyclic:
            row["cycle"] = q["cycle"]
        row["iterations"] = iters
        row["residual"] = resid
        if diag is not None:
            row.update(_an.model_diagnostics(mat, state, diag.K_c_alpha, diag.K_c_zeta))
            while rose and abs(q["eps_a"]) >= rose[0] - 1e-9:
                snaps.append(dict(eps_a=q["eps_a"], target=rose.pop(0), **_an.rose_data(mat, state)))
        rows.append(row)

    record(-1, 0, 0.0, quantities(ctx.sigma, ctx.eps, ctx.e, ctx))
    rows[0]["step"] = 0
    status, reason = COMPLETED, ""
    try:
        try:
            _, _, D, _ = mat.update(state, np.zeros(6))
        except (IncrementFailure, MaterialError) as exc:
            raise TestFailure(0, test.steps[0].kind, quantities(ctx.sigma, ctx.eps, ctx.e, ctx),
                              f"the material cannot be evaluated at the initial state: {exc}") from None
        for si, step in enumerate(test.steps):
            kind = step.kind
            ctx.step_sigma0 = ctx.sigma.copy()
            ctx.step_eps0 = ctx.eps.copy()
            ctx.ramp_done = 0.0
            if P.is_undrained(step) and ctx.sr0 is None:
                ctx.sr0 = float(0.5 * (ctx.sigma[1] + ctx.sigma[2]))
            if isinstance(step, C.CyclicTriaxialStep):
                ctx.cyc_sign, ctx.reversals = 1.0, 0
                ctx.cycle_eps_hist = [float(ctx.eps[0])]
            q_start = quantities(ctx.sigma, ctx.eps, ctx.e, ctx)
            until = getattr(step, "until", None)
            if until is not None:
                for k in _CONTINUOUS:
                    tv = getattr(until, k)
                    if tv is not None and k in q_start and tv == q_start[k]:
                        raise TestFailure(si, kind, {**q_start}, f"until.{k} = {tv} is met at the step start")
                for k, msg in C.wrong_side(step, q_start, ("eps_a", "eps_v") if isinstance(step, C.OedometricStep)
                                           else ("eps_a",)):
                    raise TestFailure(si, kind, {**q_start}, f"until.{msg}")
            # targets watched for progress (the budget's stall check); cyclic steps move back and forth
            watch = [] if until is None or isinstance(step, C.CyclicTriaxialStep) else \
                [k for k in _CONTINUOUS if getattr(until, k) is not None and k in q_start]
            best = {k: q_start[k] for k in watch}  # the closest value to each target so far
            best_d = {k: abs(getattr(until, k) - q_start[k]) for k in watch}
            tol_d = {k: 1e-3 * max(best_d[k], 1e-12) for k in watch}
            progress_inc, progress_eps = 0, float(ctx.eps[0])
            # cyclic steps without a number of cycles: distances to the targets, cycle by cycle
            cyc_d: dict = {}
            if isinstance(step, C.CyclicTriaxialStep) and until.cycles is None:
                cyc_d = {k: abs(getattr(until, k) - q_start[k]) for k in _CONTINUOUS
                         if getattr(until, k) is not None and k in q_start}
                if until.eps_a_da is not None:
                    cyc_d["eps_a_da"] = until.eps_a_da
                if until.liquefaction:
                    cyc_d["liquefaction"] = q_start["p_kPa"] - num.liquefaction_p_kPa
            cyc_tol = {k: 1e-3 * max(v, 1e-12) for k, v in cyc_d.items()}
            best.update({k: q_start[k] for k in cyc_d if k in q_start})
            cyc_progress = 0  # the cycle in which a target last came closer
            h_nom = P.nominal_increment(step, num)
            adaptive = num.step_control == "adaptive" and P.drive_kind(step) != P.RAMP
            h_min = MIN_ADAPTIVE_FRACTION * h_nom
            # adaptive: the first increment of a step is small and grows (x2 at most per
            # increment) rather than starting at the largest and being rejected down
            h = h_nom * ADAPTIVE_FIRST_FRACTION if adaptive else h_nom
            err = 0.0
            n_inc = 0
            q_prev = None  # the quantities of the last committed increment, while still current
            history: list[_Snapshot] = []  # the last committed increments of the step, to undo
            rollbacks, streak, furthest = 0, 0, 0
            h_hold, hold_left = np.inf, 0  # after a rollback: increments stay below h_hold
            while True:
                try:
                    if n_inc >= num.max_increments:
                        raise TestFailure(si, kind, quantities(ctx.sigma, ctx.eps, ctx.e, ctx),
                                          f"used its budget of {num.max_increments} increments "
                                          f"(numerics.max_increments) before an end condition was met "
                                          f"({_targets_text(until, best)})")
                    if abs(ctx.eps[0]) > STRAIN_LIMIT + 1e-6:
                        raise TestFailure(si, kind, quantities(ctx.sigma, ctx.eps, ctx.e, ctx),
                                          f"|eps_a| passed the strain limit of {STRAIN_LIMIT:g} "
                                          f"({100 * STRAIN_LIMIT:g} %) before an end condition was met "
                                          f"({_targets_text(until, best)})")
                    q_old = q_prev if q_prev is not None else quantities(ctx.sigma, ctx.eps, ctx.e, ctx)
                    # the part of the step still to go, for targets reached exactly by size
                    h_try = min(h, h_hold) if hold_left > 0 else h
                    last = False
                    if P.drive_kind(step) == P.STRESS:
                        rem = abs(step.p_kPa - q_old["p_kPa"])
                        if rem <= h_try * (1 + 1e-9):
                            h_try, last = rem, True
                    elif P.drive_kind(step) == P.RAMP:
                        rem = 1.0 - ctx.ramp_done
                        if rem <= h_try * (1 + 1e-9):
                            h_try, last = rem, True
                    elif until is not None and until.eps_a is not None and not isinstance(step, C.CyclicTriaxialStep):
                        rem = abs(until.eps_a - q_old["eps_a"])
                        if rem <= h_try * (1 + 1e-9):
                            h_try = rem
                    cut = 0
                    rejected = 0
                    while True:
                        try:
                            r = P.restriction(step, ctx, h_try)
                            deps, sig, new, Dn, cinfo = solve_mixed(mat, state, ctx.sigma, r, D, tol=num.control_tol)
                        except ControlFailure as exc:
                            if exc.final:  # a model limit at the committed state: no cut-back passes it
                                raise TestFailure(si, kind, q_old, exc.reason) from None
                            cut += 1
                            stats["cutbacks"] += 1
                            if cut > num.max_cutbacks:
                                raise _Rollback(TestFailure(si, kind, q_old, f"{exc.reason} after {num.max_cutbacks} "
                                                            f"cut-backs (increment {h_try:.3g})")) from None
                            h_try *= 0.5
                            last = False
                            continue
                        if not adaptive:
                            break
                        err = local_error(sig - ctx.sigma, deps, D, q_old["p_kPa"])
                        if err <= num.error_tol:
                            break
                        if rejected == 0:
                            err_first, h_first = err, h_try
                        # an error that does not shrink with the increment is no truncation error:
                        # the solution found is not the continuation of the committed state (a jump
                        # to another branch of a softening increment), or the committed state itself
                        # was reached by such a jump: the last increment is undone and redone smaller
                        if h_try <= PLATEAU_SHRINK * h_first and err >= 0.5 * err_first:
                            raise _Rollback(TestFailure(
                                si, kind, q_old, f"the local error stays at {err:.2e} of p however small the "
                                f"increment (down to {h_try:.3g}): no continuous solution from this state"))
                        if h_try <= h_min or rejected >= MAX_REJECTIONS:
                            break
                        rejected += 1
                        stats["rejected"] += 1
                        h_try = max(h_min, h_try * max(0.2, 0.9 * (num.error_tol / err) ** 0.5))
                        last = False
                    q_new = quantities(sig, ctx.eps + deps, new.e, ctx)
                    # events: end conditions and cyclic reversals, landed by interpolation
                    events = []
                    if until is not None:
                        for k in _CONTINUOUS:
                            tv = getattr(until, k)
                            if tv is not None and k in q_new and _crossed(tv, q_start[k], q_old[k], q_new[k]):
                                events.append(("until", k, tv))
                    if isinstance(step, C.CyclicTriaxialStep):
                        key, amp = (("q_kPa", step.amplitude_q_kPa) if step.control == "stress"
                                    else ("eps_a", step.amplitude_eps_a))
                        tv = ctx.cyc_sign * amp
                        if (q_new[key] - tv) * ctx.cyc_sign >= 0:
                            events.append(("reverse", key, tv))
                    landed = False
                    if events:
                        ev, key, tv = events[0]
                        # land on the target by secant iterations on the increment size
                        h_a, v_a = 0.0, q_old[key]
                        h_b, v_b = h_try, q_new[key]
                        h_max = h_try
                        for _land in range(6):
                            if abs(v_b - tv) <= 1e-6 * max(abs(tv), 1.0) or v_b == v_a:
                                break
                            h_c = h_a + (tv - v_a) * (h_b - h_a) / (v_b - v_a)
                            h_c = float(np.clip(h_c, 1e-6 * h_max, h_max))
                            try:
                                r = P.restriction(step, ctx, h_c)
                                sol = solve_mixed(mat, state, ctx.sigma, r, D, tol=num.control_tol)
                            except ControlFailure:
                                break  # keep the best increment found so far
                            deps, sig, new, Dn, cinfo = sol
                            q_new = quantities(sig, ctx.eps + deps, new.e, ctx)
                            v_c = q_new[key]
                            h_try = h_c
                            if (v_c - tv) * (v_b - tv) > 0:
                                h_b, v_b = h_c, v_c
                            else:
                                h_a, v_a, h_b, v_b = h_b, v_b, h_c, v_c
                        landed = True
                    # commit
                    history.append(_Snapshot(state, D, _ctx_copy(ctx), len(rows), len(snaps), h_try, n_inc))
                    if len(history) > ROLLBACK_DEPTH:
                        history.pop(0)
                    hold_left = max(0, hold_left - 1)
                    state, D = new, Dn
                    ctx.sigma, ctx.eps, ctx.e = sig.copy(), ctx.eps + deps, new.e
                    if P.drive_kind(step) == P.RAMP:
                        ctx.ramp_done += h_try
                    n_inc += 1
                    stats["increments"] += 1
                    q_now = q_new  # the committed state is the one q_new was computed for
                    q_prev = q_now
                    record(si, cinfo.inner, cinfo.residual, q_now)
                    if adaptive:
                        # the error of backward Euler grows with the square of the increment
                        grow = 2.0 if err <= 0.0 else min(2.0, 0.9 * (num.error_tol / err) ** 0.5)
                        h = float(np.clip(h_try * grow, h_min, h_nom))
                    else:
                        h = min(h_nom, h * 1.5) if cut == 0 else h_try
                    if q_now["p_kPa"] < num.liquefaction_p_kPa:
                        if not P.is_undrained(step):
                            raise TestFailure(si, kind, q_now, f"p fell below numerics.liquefaction_p_kPa = "
                                              f"{num.liquefaction_p_kPa:g} kPa in a drained step: the sample is "
                                              f"unloaded to zero effective stress (not liquefaction, which needs an "
                                              f"undrained step) before an end condition was met "
                                              f"({_targets_text(until, best)})")
                        status, reason = LIQUEFIED, f"p fell below {num.liquefaction_p_kPa} kPa in step {si + 1}"
                        raise _StepDone
                    if last:
                        break
                    done = False
                    if landed:
                        ev, key, tv = events[0]
                        if ev == "reverse":
                            ctx.reversals += 1
                            q_prev = None  # the cycle counters change
                            ctx.cyc_sign *= -1.0
                            ctx.cycle_eps_hist.append(q_now["eps_a"])
                        else:
                            done = True
                    if until is not None:
                        if until.cycles is not None and ctx.reversals // 2 >= until.cycles:
                            done = True
                        if until.eps_a_da is not None and q_now["eps_a_da"] >= until.eps_a_da:
                            done = True
                    if done:
                        break
                    if cyc_d:
                        for k in cyc_d:
                            d = (until.eps_a_da - q_now["eps_a_da"] if k == "eps_a_da" else
                                 q_now["p_kPa"] - num.liquefaction_p_kPa if k == "liquefaction" else
                                 abs(getattr(until, k) - q_now[k]))
                            if d < cyc_d[k] - cyc_tol[k]:
                                cyc_d[k], cyc_progress = d, ctx.reversals // 2
                                if k in best:
                                    best[k] = q_now[k]
                        if ctx.reversals // 2 - cyc_progress >= STALL_CYCLES:
                            raise TestFailure(si, kind, q_now, f"its target stays out of reach: no progress toward "
                                              f"it over the last {STALL_CYCLES} cycles ({ctx.reversals // 2} cycles "
                                              f"done; {_targets_text(until, best)})")
                    if watch:
                        moved = False
                        for k in watch:
                            d = abs(getattr(until, k) - q_now[k])
                            if d < best_d[k] - tol_d[k]:
                                best_d[k], best[k], moved = d, q_now[k], True
                        if moved:
                            progress_inc, progress_eps = n_inc, float(ctx.eps[0])
                        elif n_inc - progress_inc >= STALL_INCREMENTS and \
                                abs(ctx.eps[0] - progress_eps) >= STALL_EPS_A:
                            raise TestFailure(si, kind, q_now, f"its target stays out of reach: no progress toward it "
                                              f"over the last {n_inc - progress_inc} increments and "
                                              f"{abs(ctx.eps[0] - progress_eps):.3g} of axial strain "
                                              f"({_targets_text(until, best)})")
                except _Rollback as rb:
                    if not history or rollbacks >= MAX_ROLLBACKS or streak >= MAX_ROLLBACK_STREAK:
                        raise rb.failure from None
                    # undo the last committed increment(s) and take them again in smaller ones;
                    # a failure met again before the furthest increment was passed undoes twice
                    # as many
                    if n_inc > furthest:
                        furthest, streak = n_inc, 0
                    for _ in range(min(2 ** streak, len(history))):
                        snap = history.pop()
                    streak += 1
                    rollbacks += 1
                    stats["rollbacks"] += 1
                    state, D, n_inc = snap.state, snap.D, snap.n_inc
                    for k, v in snap.ctx.items():
                        setattr(ctx, k, v)
                    del rows[snap.n_rows:]
                    del snaps[snap.n_snaps:]
                    q_prev = None
                    h = h_hold = max(h_min, ROLLBACK_SHRINK * snap.h)
                    hold_left = ROLLBACK_HOLD
    except _StepDone:
        pass
    except TestFailure as exc:
        status, reason = FAILED, str(exc)
    except (MaterialError, IncrementFailure) as exc:
        status, reason = FAILED, str(exc)
    except (ArithmeticError, np.linalg.LinAlgError) as exc:
        status, reason = FAILED, f"numerical failure ({type(exc).__name__}): {exc}"
    run_time = time.perf_counter() - t0
    return Result(test.name, rows, status, reason, run_time, meta=stats, snapshots=snaps)


def preflight(cfg: C.Config) -> list[tuple[int, str]]:
    """(test index, reason) for every test the model cannot start: its material cannot be built, the
    initial stress cannot be localised on the contacts, or the material cannot be evaluated there.
    ``granlab check`` and ``granlab run`` refuse these before anything runs (run_test would stop them
    at once)."""
    out = []
    for i, t in enumerate(cfg.tests):
        try:
            mat = build_material(cfg, t)
            state = mat.initial_state(t.initial.stress(), t.initial.e0)
            mat.update(state, np.zeros(6))
        except (MaterialError, IncrementFailure, ArithmeticError, np.linalg.LinAlgError) as exc:
            out.append((i, str(exc)))
    return out
