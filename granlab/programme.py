"""A programme: run the tests of a config, write one CSV per test, score each test that names a
measurement (:mod:`granlab.analysis.compare`), write summary.json.  What ``granlab run``, the
best fit of ``granlab calibrate`` and experiments/karlsruhe_validation.py do."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from . import config as C
from .driver.run import Result


@dataclass
class Programme:
    """The results of a programme: per test, its Result and (with a measurement) its summary entry."""

    results: list[Result] = field(default_factory=list)
    scores: dict[str, dict] = field(default_factory=dict)  # test name -> experiment, mapping, nrmse (, nrmse_missing)
    summary: dict | None = None  # summary.json as written (None without an output folder)

    @property
    def completed(self) -> bool:
        """Whether every test ran to its end."""
        return all(r.completed for r in self.results)


def score(cfg: C.Config, test: C.TestConfig, res: Result, curves=None, exp=None,
          log: Callable[[str], None] | None = None) -> dict:
    """The summary entry of a test with a measurement: its path and mapping, the NRMSE per curve.
    curves None: every quantity measured (the reason for each without an NRMSE under
    ``nrmse_missing``, and a warning in log); else only these curves.  exp: the measurement
    (default: read from the test's experiment entry)."""
    from .analysis.compare import compare, configured_end, curve_errors  # pandas: only with a measurement
    from .experiments import load_experiment, nrmse_gaps

    ex = test.experiment
    path = cfg.experiment_path(test)
    if exp is None:
        exp, _ = load_experiment(path, ex.columns, ex.units, ex.flip_sign)
    entry = {"experiment": str(path.resolve()), "experiment_mapping": ex.model_dump()}
    if curves is not None:
        errs = curve_errors(res.data, exp, curves, configured_end(test), res.completed)
        return entry | {"nrmse": {c: e for c, (e, _) in errs.items() if e is not None}}
    cyclic = any(s.kind == "cyclic_triaxial" for s in test.steps)
    got = compare(res.data, exp, cyclic=cyclic, end=configured_end(test), completed=res.completed)
    entry["nrmse"] = got
    gaps = nrmse_gaps(res.data, exp, got, cyclic=cyclic) if len(res.data) else {}
    if gaps:
        entry["nrmse_missing"] = gaps
        for q, why in gaps.items():
            if log is not None:
                log(f"warning: {test.name}: no NRMSE of {q}: {why}")
    return entry


def run_programme(cfg: C.Config, tests: list[C.TestConfig] | None = None, out: Path | None = None, *,
                  curves=None, experiments: dict | None = None, extra: dict | None = None,
                  log: Callable[[str], None] | None = None) -> Programme:
    """Run ``tests`` (default: all of cfg) in order; with ``out``, write <test>.csv for each and
    summary.json (``extra`` added to it).  curves, experiments: see :func:`score` (curves: also a
    mapping test name -> curves; experiments: test name -> measurement).  log gets a line per test that stopped early and per warning."""
    from .driver import run_test
    from .io import write_csv, write_summary

    prog = Programme()
    for t in cfg.tests if tests is None else tests:
        res = run_test(cfg, t)
        if out is not None:
            write_csv(res, out / f"{t.name}.csv")
        prog.results.append(res)
        if log is not None:
            if not res.completed:
                log(f"{t.name}: {res.reason}")
            for n in res.notes if res.completed else ():  # a stop's reason says it already
                log(f"{t.name}: {n}")
        if t.experiment is not None:
            tc = curves.get(t.name) if isinstance(curves, dict) else curves
            prog.scores[t.name] = score(cfg, t, res, tc, (experiments or {}).get(t.name), log)
    if out is not None:
        prog.summary = write_summary(cfg, prog.results, out, per_test=prog.scores, extra=extra)
    return prog
