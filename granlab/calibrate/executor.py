"""One interface for evaluating a generation: in-process, local processes, or a Dask cluster.

``map(items)`` evaluates ``evaluate(problem, item)`` for each item and returns the
results in submission order, whatever order they finish in, so histories are
deterministic.  The problem is sent to each worker once (process initializer,
or a Dask scatter), not with every candidate.
"""

from __future__ import annotations

import multiprocessing as mp
import os
from concurrent.futures import ProcessPoolExecutor

from .objective import evaluate
from .schema import Problem

_BLAS_VARS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


class Executor:
    """Evaluates candidates; ``workers`` says how many run at once."""

    workers = 1
    label = "executor"

    def map(self, items: list) -> list[dict]:  # pragma: no cover - interface
        """The evaluation of each candidate (unit-cube vectors), in the order given."""
        raise NotImplementedError

    def close(self, cancel: bool = False) -> None:
        """Release the workers; cancel: drop evaluations not yet started."""
        pass

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, tb):
        self.close(cancel=exc_type is not None)


class SerialExecutor(Executor):
    """--workers 1: in this process, one after the other."""

    def __init__(self, problem: Problem):
        self.problem = problem
        self.label = "1 worker (in-process)"

    def map(self, items):
        """Each candidate evaluated here, one after the other."""
        return [evaluate(self.problem, x) for x in items]


_WORKER_PROBLEM: Problem | None = None


def _init_worker(problem: Problem) -> None:
    global _WORKER_PROBLEM
    for v in _BLAS_VARS:
        os.environ.setdefault(v, "1")
    _WORKER_PROBLEM = problem


def _evaluate_in_worker(u):
    return evaluate(_WORKER_PROBLEM, u)


class ProcessExecutor(Executor):
    """--workers N (N > 1): a pool of N local processes (spawned, so each imports granlab afresh and
    runs a single-threaded BLAS)."""

    def __init__(self, problem: Problem, workers: int):
        for v in _BLAS_VARS:  # inherited by the spawned children before numpy loads there
            os.environ.setdefault(v, "1")
        self.workers = workers
        self.label = f"{workers} local worker processes"
        self.pool = ProcessPoolExecutor(max_workers=workers, mp_context=mp.get_context("spawn"),
                                        initializer=_init_worker, initargs=(problem,))

    def map(self, items):
        """Each candidate evaluated in a worker process; results in the order given."""
        futures = [self.pool.submit(_evaluate_in_worker, x) for x in items]
        return [f.result() for f in futures]

    def close(self, cancel=False):
        """Shut the pool down, waiting for running evaluations unless cancel."""
        self.pool.shutdown(wait=not cancel, cancel_futures=cancel)


CONNECT_TIMEOUT_S = 8  # an unreachable scheduler is reported within about this (one line, exit 2)


class DaskExecutor(Executor):
    """--scheduler ADDR: the workers of a Dask distributed scheduler (optional extra
    ``granlab[distributed]``).  Dask's nanny starts worker processes with single-threaded BLAS."""

    def __init__(self, problem: Problem, address: str):
        try:
            from distributed import Client
        except ImportError:
            raise RuntimeError("--scheduler needs Dask distributed: pip install 'granlab[distributed]'") from None
        self.client = Client(address, set_as_default=False, timeout=CONNECT_TIMEOUT_S)
        info = self.client.scheduler_info()
        self.workers = max(1, sum(w.get("nthreads", 1) for w in info.get("workers", {}).values()))
        self.label = f"Dask scheduler {address} ({self.workers} worker threads)"
        [self._problem] = self.client.scatter([problem], broadcast=True, hash=False)

    def map(self, items):
        """Each candidate submitted to the scheduler; results in the order given."""
        futures = [self.client.submit(evaluate, self._problem, x, pure=False) for x in items]
        return self.client.gather(futures)  # a list in submission order

    def close(self, cancel=False):
        """Disconnect from the scheduler (its workers keep running)."""
        self.client.close()


def make_executor(problem: Problem, workers: int = 1, scheduler: str | None = None) -> Executor:
    """The executor asked for: a Dask scheduler's workers (scheduler address), local processes (workers > 1)
    or this process."""
    if scheduler:
        return DaskExecutor(problem, scheduler)
    if workers <= 1:
        return SerialExecutor(problem)
    return ProcessExecutor(problem, workers)
