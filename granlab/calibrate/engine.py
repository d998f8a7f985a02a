"""CMA-ES (the ``cma`` package, ask/tell) on the normalised parameters, with IPOP
restarts, a checkpoint after every generation and resume from it.

The optimiser sees u in [0, 1]^n (``cma``'s ``bounds`` option); u maps to the
parameter linearly or logarithmically (:class:`~granlab.calibrate.schema.Parameter`).
Its normal samples come from a seeded :class:`numpy.random.Generator` that lives
inside the pickled strategy, so a resumed run draws exactly what an
uninterrupted one would.  Termination is the budget (checked before each
generation, so the last generation may pass it by up to a population) or
``cma``'s own stop conditions (tol_fun, tol_x, ...) once the restarts are used.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import pickle
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import cma
import numpy as np

from .. import __version__
from .. import config as C
from .executor import Executor
from .objective import FAILED, start_unit, values_of
from .schema import Problem
from ..errors import GranlabError

CHECKPOINT = "checkpoint.pkl"
FORMAT = 1


class CheckpointError(GranlabError, ValueError):
    """A checkpoint that cannot be resumed (one line)."""


class _Randn:
    """N(0, 1) samples for cma (its ``randn`` option) from a seeded Generator; pickled with the strategy."""

    def __init__(self, seed):
        self.rng = np.random.default_rng(seed)

    def __call__(self, *shape):
        return self.rng.standard_normal(shape)


@dataclass
class State:
    """Where a calibration stands: the CMA-ES strategy, restart and generation counts, every evaluation and
    generation so far, the elapsed time [s] and, once finished, why it stopped (pickled in the checkpoint)."""
    es: cma.CMAEvolutionStrategy
    restart: int = 0
    generation: int = 0          # generations completed, all restarts together
    evaluations: int = 0
    history: list = field(default_factory=list)       # one dict per evaluation
    generations: list = field(default_factory=list)   # one dict per generation
    elapsed_s: float = 0.0
    finished: bool = False
    stop_reason: str = ""
    np_random_state: tuple | None = None


def problem_key(problem: Problem) -> str:
    """What a checkpoint must match to be resumed: everything but the budget."""
    spec = problem.spec.model_dump(mode="json")
    spec["optimizer"].pop("budget")
    text = json.dumps([spec, C.config_hash(problem.base), problem.sand_data], sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def population(problem: Problem, restart: int = 0) -> int:
    """Candidates per generation: the configured population (default 4 + 3 ln n for n free parameters),
    doubled at each IPOP restart."""
    n = len(problem.params)
    base = problem.spec.optimizer.population or int(4 + 3 * math.log(n))
    return base * 2 ** restart


def new_strategy(problem: Problem, restart: int) -> cma.CMAEvolutionStrategy:
    """A CMA-ES strategy on the unit cube of the free parameters: from the configured start at restart 0,
    from a seeded random point at later restarts; its random numbers from the seed alone."""
    opt = problem.spec.optimizer
    n = len(problem.params)
    if restart == 0:
        x0 = start_unit(problem)
    else:  # IPOP: a fresh start point drawn from the seed and the restart number
        x0 = np.random.default_rng([opt.seed, restart]).uniform(0.1, 0.9, n)
    opts = {"bounds": [0.0, 1.0], "popsize": population(problem, restart), "randn": _Randn([opt.seed, restart, 7]),
            "tolfun": opt.tol_fun, "tolx": opt.tol_x, "verbose": -9, "verb_log": 0, "verb_disp": 0,
            "seed": np.nan}  # nan: cma leaves the global NumPy generator alone
    return cma.CMAEvolutionStrategy(list(x0), opt.sigma0, opts)


def new_state(problem: Problem) -> State:
    """The state of a calibration that has not started."""
    return State(es=new_strategy(problem, 0))


def save_checkpoint(problem: Problem, state: State, out: Path) -> Path:
    """Atomic: written to a temporary file beside it, then os.replace."""
    path = out / CHECKPOINT
    tmp = out / (CHECKPOINT + ".tmp")
    state.np_random_state = np.random.get_state()
    blob = dict(format=FORMAT, granlab_version=__version__, key=problem_key(problem), state=state)
    with open(tmp, "wb") as fh:
        pickle.dump(blob, fh, protocol=pickle.HIGHEST_PROTOCOL)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)
    return path


def load_checkpoint(problem: Problem, out: Path) -> State:
    """The state saved in out/checkpoint.pkl, refused where it was written for another calibration (only
    the budget may change)."""
    path = out / CHECKPOINT
    if not path.is_file():
        raise CheckpointError(f"{path}: no checkpoint to resume (run without --resume first)")
    try:
        with open(path, "rb") as fh:
            blob = pickle.load(fh)
    except Exception as exc:  # noqa: BLE001 - any unreadable file is the same problem for the user
        raise CheckpointError(f"{path}: cannot read the checkpoint ({type(exc).__name__}: {exc})") from None
    if not isinstance(blob, dict) or blob.get("format") != FORMAT:
        raise CheckpointError(f"{path}: not a granlab calibration checkpoint of format {FORMAT}")
    if blob["key"] != problem_key(problem):
        raise CheckpointError(f"{path}: written for a different calibration (config, sand, tests or numerics "
                              f"changed; only --budget may change on --resume)")
    state = blob["state"]
    if state.np_random_state is not None:
        np.random.set_state(state.np_random_state)
    return state


def _row(problem: Problem, state: State, index: int, u, res: dict) -> dict:
    row = {"generation": state.generation + 1, "restart": state.restart, "index": index}
    row.update(values_of(problem, u))
    row["objective"] = res["objective"]
    for t in problem.test_names:
        row[f"objective_{t}"] = res["per_test"].get(t, math.nan)
    row["status"] = res["status"]
    row["reason"] = res["reason"]
    row["eval_time_s"] = res["time_s"]
    return row


def failure_summary(history: list[dict], top: int = 3) -> str:
    """'k of n evaluations failed (x %)' and the most common reasons."""
    n = len(history)
    failed = [h for h in history if h["status"] == FAILED]
    if not n:
        return "no evaluations"
    text = f"{len(failed)} of {n} evaluations failed ({100 * len(failed) / n:.1f} %)"
    from ..driver.run import reason_class

    counts: dict[str, int] = {}
    for h in failed:
        k = reason_class(str(h.get("reason", "")))
        counts[k] = counts.get(k, 0) + 1
    if counts:
        text += "; most common: " + "; ".join(f"{c} x {k}" for k, c in sorted(counts.items(), key=lambda kv: -kv[1])[:top])
    return text


def _fmt_s(s: float) -> str:
    if not math.isfinite(s):
        return "?"
    if s < 120:
        return f"{s:.0f} s"
    if s < 7200:
        return f"{s / 60:.1f} min"
    return f"{s / 3600:.1f} h"


def run(problem: Problem, state: State, executor: Executor, out: Path, budget: int | None = None,
        log: Callable[[str], None] = lambda s: None, on_generation: Callable[[State], None] | None = None) -> State:
    """Run generations until the budget or the stop conditions; checkpoint after each one.

    A KeyboardInterrupt (or any exception) during a generation propagates; the
    checkpoint on disk is then that of the last complete generation."""
    opt = problem.spec.optimizer
    budget = budget or opt.budget
    t_session = time.perf_counter()
    evals_session = 0
    elapsed0 = state.elapsed_s
    if state.finished and state.stop_reason.startswith("budget") and state.evaluations < budget:
        state.finished, state.stop_reason = False, ""
    while not state.finished:
        if state.evaluations >= budget:
            state.finished, state.stop_reason = True, f"budget of {budget} evaluations reached"
            break
        stop = state.es.stop()
        if stop:
            if state.restart < opt.restarts:
                state.restart += 1
                state.es = new_strategy(problem, state.restart)
                log(f"restart {state.restart} of {opt.restarts} after {', '.join(stop)}: "
                    f"population {population(problem, state.restart)}")
                continue
            state.finished, state.stop_reason = True, "converged: " + ", ".join(f"{k}={v}" for k, v in stop.items())
            break
        X = state.es.ask()
        results = executor.map([np.asarray(x, float) for x in X])
        F = [float(r["objective"]) for r in results]
        state.es.tell(X, F)
        rows = [_row(problem, state, i, x, r) for i, (x, r) in enumerate(zip(X, results))]
        for r in rows:
            if r["status"] == FAILED:
                log(f"generation {r['generation']} candidate {r['index']}: simulation failed, objective "
                    f"{r['objective']:.6g} (penalty): {r['reason']}")
        n_failed = sum(r["status"] == FAILED for r in rows)
        state.history.extend(rows)
        state.generation += 1
        state.evaluations += len(rows)
        evals_session += len(rows)
        best_so_far = min(h["objective"] for h in state.history)
        state.elapsed_s = elapsed0 + (time.perf_counter() - t_session)
        state.generations.append(dict(generation=state.generation, restart=state.restart,
                                      evaluations=state.evaluations, best_objective=best_so_far,
                                      generation_best_objective=min(F), median_objective=float(np.median(F)),
                                      sigma=float(state.es.sigma), failed=n_failed, elapsed_s=state.elapsed_s))
        save_checkpoint(problem, state, out)
        rate = (time.perf_counter() - t_session) / evals_session
        remaining = rate * max(budget - state.evaluations, 0)
        log(f"generation {state.generation:4d}  evaluations {state.evaluations}/{budget}  "
            f"best objective {best_so_far:.5g}  median {np.median(F):.5g}  "
            f"failed {n_failed}/{len(rows)}  "
            f"elapsed {_fmt_s(state.elapsed_s)}  remaining <= {_fmt_s(remaining)}")
        if on_generation is not None:
            on_generation(state)
    save_checkpoint(problem, state, out)
    log("failures: " + failure_summary(state.history))
    return state
