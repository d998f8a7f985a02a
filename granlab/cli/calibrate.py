"""``granlab calibrate``: sand parameters by CMA-ES against the experiments of a run config."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Optional

import typer

from ..errors import EXIT_SIM_FAILED, GranlabError, InputError
from ._common import echo_err, fail, made_out_dir


MAX_WORKERS = 256  # local processes; a cluster's workers come by --scheduler
MAX_BUDGET = 10_000_000
_ADDRESS = re.compile(r"^(?:(?:tcp|tls)://)?(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9_.-]+):(\d{1,5})$")


def _check_options(workers: int, budget: Optional[int], scheduler: Optional[str]) -> None:
    if not 1 <= workers <= MAX_WORKERS:
        raise InputError(f"--workers: {workers}; allowed: an integer in [1, {MAX_WORKERS}] (local processes; more "
                         f"workers by --scheduler)")
    if budget is not None and not 1 <= budget <= MAX_BUDGET:
        raise InputError(f"--budget: {budget}; allowed: an integer in [1, {MAX_BUDGET}] evaluations")
    if scheduler is not None:
        m = _ADDRESS.match(scheduler.strip())
        if m is None or not 1 <= int(m.group(2)) <= 65535:
            raise InputError(f"--scheduler: {scheduler!r} is not a scheduler address; allowed: [tcp:// or tls://]"
                             f"HOST:PORT with a port in [1, 65535], e.g. tcp://10.0.0.5:8786")
    if scheduler is not None and workers != 1:
        raise InputError("--scheduler and --workers: give one of them (the scheduler's workers evaluate)")
    if scheduler is not None:
        try:
            import distributed  # noqa: F401
        except ImportError:
            raise InputError("--scheduler: Dask distributed is not installed; allowed: pip install "
                             "'granlab[distributed]'") from None


def calibrate(
    config: Path = typer.Argument(..., help="Calibration YAML: sand, free parameters with bounds, run config and tests."),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="Output folder (default: outputs/<config name>)."),
    workers: int = typer.Option(1, "--workers", "-w", help="Local worker processes (1: in this process)."),
    scheduler: Optional[str] = typer.Option(None, "--scheduler",
                                            help="Dask distributed scheduler address, e.g. tcp://host:8786 "
                                                 "(needs granlab[distributed])."),
    resume: bool = typer.Option(False, "--resume", help="Continue from OUT/checkpoint.json."),
    budget: Optional[int] = typer.Option(None, "--budget", help="Evaluations in all (overrides optimizer.budget)."),
):
    """Identify sand parameters by CMA-ES against the experiments of a run config's tests.

    Writes best_sand.yaml, history.csv, generations.csv, best_sets.csv, convergence.png and
    best_fit/ (run files and figures) into OUT; a checkpoint after every generation. Exit code
    0 when done, 2 for bad input, 130 when interrupted (the checkpoint is kept)."""
    from ..calibrate.engine import CHECKPOINT, LEGACY_CHECKPOINT, old_checkpoint_error
    from ..calibrate.session import Interrupted, calibrate as run_calibration
    from ..io import check_out_dir

    _check_options(workers, budget, scheduler)
    out_dir = out if out is not None else Path("outputs") / config.stem
    check_out_dir(out_dir)
    if resume and not (out_dir / CHECKPOINT).exists() and (out_dir / LEGACY_CHECKPOINT).exists():
        raise old_checkpoint_error(out_dir)
    if resume and not (out_dir / CHECKPOINT).is_file():
        raise InputError(f"--resume: no checkpoint {out_dir / CHECKPOINT} to continue; allowed: the --out of an "
                         f"earlier calibration (or leave out --resume to start one)")
    with made_out_dir(out_dir, keep=(Interrupted,)):  # created up front, taken away again on a refusal
        try:
            res = run_calibration(config, out=out_dir, workers=workers, scheduler=scheduler, resume=resume,
                                  budget=budget, log=echo_err)
        except GranlabError:  # bad config or checkpoint; interrupted (exit 130, the checkpoint kept)
            raise
        except OSError as exc:
            if scheduler is not None:
                raise InputError(f"--scheduler: cannot reach {scheduler} ({exc})") from None
            raise InputError(f"--out: cannot write in {out_dir} ({exc.strerror or exc})") from None
        except (RuntimeError, ValueError) as exc:
            if scheduler is not None:
                raise InputError(f"--scheduler: cannot use {scheduler} ({exc})") from None
            raise
    if res.best is None:
        fail(f"no successful evaluation; see {res.out / 'history.csv'}", EXIT_SIM_FAILED)
    b = res.best
    typer.echo(f"best objective {b['objective']:.6g} ({res.problem.spec.objective}): "
               + ", ".join(f"{p} = {b[p]:.6g}" for p in res.problem.names))
    typer.echo(f"results in {res.out}/ (best_sand.yaml, history.csv, best_sets.csv, convergence.png, best_fit/)")
