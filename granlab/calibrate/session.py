"""A calibration from config file to output folder: what ``granlab calibrate`` does, callable from Python."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from ..errors import EXIT_INTERRUPTED, GranlabError
from . import engine as E
from . import outputs as O
from .executor import make_executor
from ..io import folder_lock
from .schema import Problem, load_calibration


class Interrupted(GranlabError):
    """Ctrl-C: the checkpoint of the last complete generation is on disk."""

    exit_code = EXIT_INTERRUPTED

    def __init__(self, message: str, state: E.State | None):
        super().__init__(message)
        self.state = state


@dataclass
class Outcome:
    """The result of a calibration: its problem, final state, best evaluation (None where none
    succeeded) and output folder."""
    problem: Problem
    state: E.State
    best: dict | None
    out: Path


def write_outputs(problem: Problem, state: E.State, out: Path, final: bool) -> None:
    """Write the history, generations, best sets and best sand into out; final: also convergence.png."""
    O.write_history(problem, state.history, out)
    O.write_generations(state.generations, out)
    best = O.best_row(problem, state.history)
    if best is None:
        return
    O.best_sets(problem, state.history).to_csv(out / "best_sets.csv", index=False, float_format=O.FLOAT_FORMAT)
    line = (f"{state.evaluations} evaluations in {state.generation} generations"
            + (f", {state.stop_reason}" if state.stop_reason else ", not finished"))
    O.write_best_sand(problem, best, out, line)
    if final:
        fig = O.convergence_figure(problem, state.generations)
        fig.savefig(out / "convergence.png", dpi=130)


def calibrate(config: str | Path, out: str | Path | None = None, workers: int = 1, scheduler: str | None = None,
              resume: bool = False, budget: int | None = None, log: Callable[[str], None] = lambda s: None,
              on_generation: Callable[[E.State], None] | None = None, best_fit: bool = True) -> Outcome:
    """Raises ConfigError / CheckpointError for bad input, OutputError where another granlab command
    writes into ``out`` (its lock is held for the whole calibration), Interrupted on Ctrl-C."""
    config = Path(config)
    problem = load_calibration(config)
    out = Path(out) if out is not None else Path("outputs") / config.stem
    with folder_lock(out):  # one calibration a folder: a second one into it is refused
        if resume:
            state = E.load_checkpoint(problem, out)
            log(f"resuming {out / E.CHECKPOINT}: {state.evaluations} evaluations in {state.generation} generations")
        else:
            if (out / E.LEGACY_CHECKPOINT).exists() and not (out / E.CHECKPOINT).exists():
                raise E.old_checkpoint_error(out)
            if (out / E.CHECKPOINT).exists():
                raise E.CheckpointError(f"{out / E.CHECKPOINT}: a calibration checkpoint is already there; pass --resume "
                                        f"to continue it, or choose another --out")
            state = E.new_state(problem)
        opt = problem.spec.optimizer

        def each_generation(st: E.State) -> None:
            write_outputs(problem, st, out, final=False)
            if on_generation is not None:
                on_generation(st)

        with make_executor(problem, workers=workers, scheduler=scheduler) as ex:
            log(f"calibrating {', '.join(problem.names)} on {len(problem.test_names)} test(s) "
                f"({', '.join(problem.test_names)}) with {ex.label}; population {E.population(problem, state.restart)}, "
                f"budget {budget or opt.budget} evaluations, seed {opt.seed}")
            try:
                state = E.run(problem, state, ex, out, budget=budget, log=log, on_generation=each_generation)
            except KeyboardInterrupt:
                try:
                    saved = E.load_checkpoint(problem, out)
                except E.CheckpointError:
                    saved = None
                if saved is not None:
                    write_outputs(problem, saved, out, final=False)
                    msg = (f"interrupted: the checkpoint {out / E.CHECKPOINT} holds {saved.generation} complete "
                           f"generation(s) ({saved.evaluations} evaluations); continue with --resume")
                else:
                    msg = "interrupted before the first generation completed: no checkpoint written"
                raise Interrupted(msg, saved) from None
        log(f"stopped: {state.stop_reason}")
        write_outputs(problem, state, out, final=True)
        best = O.best_row(problem, state.history)
        if best is not None and best_fit:
            O.write_best_fit(problem, best, out)
        return Outcome(problem, state, best, out)
