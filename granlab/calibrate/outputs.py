"""Calibration outputs: history.csv, generations.csv, best_sand.yaml, best_sets.csv, the
convergence figure and the best fit against the experiments (granlab run files and figures)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from .. import __version__
from ..io import FLOAT_FORMAT
from .objective import OK, config_with, sand_with
from .schema import Problem, curves_of


def history_frame(problem: Problem, history: list[dict]) -> pd.DataFrame:
    """Every evaluation as a table: generation, restart, index, the parameter values (units of their
    names), the objective and its value per test [-], status, reason, eval_time_s [s]."""
    cols = ["generation", "restart", "index", *problem.names, "objective",
            *[f"objective_{t}" for t in problem.test_names], "status", "reason", "eval_time_s"]
    return pd.DataFrame(history, columns=cols)


def write_history(problem: Problem, history: list[dict], out: Path) -> Path:
    """Write out/history.csv (every evaluation, under a header line naming the units); return its path."""
    path = out / "history.csv"
    df = history_frame(problem, history)
    tmp = path.with_suffix(".csv.tmp")
    with open(tmp, "w") as fh:
        fh.write(f"# granlab {__version__} calibration {problem.path}: every evaluation; parameters in the units "
                 f"of their names; objective ({problem.spec.objective}) dimensionless; objective_<test> per test; "
                 f"eval_time_s wall time of the evaluation [s]\n")
        df.to_csv(fh, index=False, float_format=FLOAT_FORMAT)
    tmp.replace(path)
    return path


def write_generations(generations: list[dict], out: Path) -> Path:
    """Write out/generations.csv, one row per CMA-ES generation as given; return its path."""
    path = out / "generations.csv"
    pd.DataFrame(generations).to_csv(path, index=False, float_format=FLOAT_FORMAT)
    return path


def _unit(problem: Problem, row) -> np.ndarray:
    return np.array([p.to_unit(row[p.name]) for p in problem.params])


def best_sets(problem: Problem, history: list[dict]) -> pd.DataFrame:
    """The k best successful evaluations that lie at least min_distance apart (normalised distance
    |u_a - u_b| / sqrt(n), so 1 is the diagonal of the box); the best one first."""
    k, dmin = problem.spec.best_sets.k, problem.spec.best_sets.min_distance
    df = history_frame(problem, history)
    df = df[df["status"] == OK].sort_values("objective", kind="stable")
    n = len(problem.params)
    picked, units = [], []
    for _, row in df.iterrows():
        u = _unit(problem, row)
        d = [float(np.linalg.norm(u - v)) / math.sqrt(n) for v in units]
        if all(x > dmin for x in d):
            picked.append(row)
            units.append(u)
            if len(picked) >= k:
                break
    res = pd.DataFrame(picked, columns=df.columns).reset_index(drop=True)
    res.insert(0, "rank", np.arange(1, len(res) + 1))
    res["distance_to_best"] = [float(np.linalg.norm(u - units[0])) / math.sqrt(n) for u in units] if units else []
    return res.drop(columns=["reason"])


def best_row(problem: Problem, history: list[dict]) -> dict | None:
    """The successful evaluation of lowest objective (the first of equals); None when none succeeded."""
    ok = [h for h in history if h["status"] == OK]
    return min(ok, key=lambda h: h["objective"]) if ok else None


def write_best_sand(problem: Problem, row: dict, out: Path, state_line: str) -> Path:
    """The best set as a sand YAML of the same form as configs/sands/*.yaml (granlab run takes it as is)."""
    values = {p.name: float(row[p.name]) for p in problem.params}
    sand = sand_with(problem, values)
    start = ", ".join(f"{p.name} = {p.start:g}" for p in problem.params)
    best = ", ".join(f"{p.name} = {values[p.name]:.6g}" for p in problem.params)
    sand = dict(sand)
    sand["name"] = f"{sand.get('name', 'sand')} (calibrated)"
    sand["source"] = (f"granlab calibrate {problem.path}: CMA-ES from {problem.sand_path}, objective "
                      f"{problem.spec.objective} = {row['objective']:.6g} on {', '.join(problem.test_names)}")
    header = [
        f"# {sand['name']}: obtained by granlab {__version__} calibrate {problem.path}",
        f"# started from {problem.sand_path} ({start});",
        f"# freed: {', '.join(f'{p.name} in [{p.lower:g}, {p.upper:g}] ({p.scale})' for p in problem.params)};",
        f"# best: {best}; objective ({problem.spec.objective}, curves "
        f"{', '.join(f'{c}: {w:g}' for c, w in problem.spec.curves.items())}"
        + (f"; undrained {', '.join(f'{c}: {w:g}' for c, w in problem.spec.undrained_curves.items())}"
           if problem.spec.undrained_curves is not None else "")
        + (f"; cyclic {', '.join(f'{c}: {w:g}' for c, w in problem.spec.cyclic_curves.items())}"
           if problem.spec.cyclic_curves is not None else "")
        + (f"; test weights {', '.join(f'{t}: {w:g}' for t, w in problem.spec.test_weights.items())}"
           if problem.spec.test_weights is not None else "") + f") = {row['objective']:.6g}",
        f"# at generation {row['generation']}, candidate {row['index']}; {state_line}",
        f"# tests: {', '.join(problem.test_names)} (run config {problem.spec.run_config});",
        f"# numerics of the calibration: rule {problem.base.numerics.rule}, d_eps {problem.base.numerics.d_eps:g}",
    ]
    path = out / "best_sand.yaml"
    path.write_text("\n".join(header) + "\n" + yaml.safe_dump(sand, sort_keys=False, allow_unicode=True))
    return path


def convergence_figure(problem: Problem, generations: list[dict]):
    """The objective against the evaluations (best so far, median per generation; restarts dotted)."""
    from ..plot import subplots

    fig, ax = subplots(figsize=(6.4, 4.6))
    ax.set_title(problem.spec.title or f"calibration {problem.path}", fontsize=10)
    ax.set_xlabel("evaluations [-]")
    ax.set_ylabel(f"objective ({problem.spec.objective}) [-] (log scale)")
    ax.grid(alpha=0.3, which="both")
    g = pd.DataFrame(generations)
    if len(g):
        ax.semilogy(g["evaluations"], g["best_objective"], "-", lw=1.6, label="best so far")
        ax.semilogy(g["evaluations"], g["median_objective"], "o-", ms=3, lw=0.8, alpha=0.7,
                    label="median of the generation")
        for _, r in g[g["restart"].diff().fillna(0) > 0].iterrows():
            ax.axvline(r["evaluations"], color="0.5", ls=":", lw=1)
    ax.legend(fontsize=8)
    return fig


def write_best_fit(problem: Problem, row: dict, out: Path, pdf: bool = False) -> list[Path]:
    """Run the best set on every test at the calibration's numerics; write the granlab run files
    (CSV per test, summary.json with NRMSE) into out/best_fit and the programme figures with the
    experiments into out/best_fit/figures.  `granlab plot out/best_fit` redraws them."""
    from ..plot import programme_figures, save
    from ..programme import run_programme

    values = {p.name: float(row[p.name]) for p in problem.params}
    fit = out / "best_fit"
    fit.mkdir(parents=True, exist_ok=True)
    cfg = config_with(problem, values)
    # each test on its own curves (undrained_curves for the undrained tests where given); a cyclic test on none
    # (its summary entry has N_L run and measured; N_L and ru_N are not curves in eps_a)
    curves = {t.name: [] if t.name in problem.onsets else list(curves_of(problem.spec, t)) for t in cfg.tests}
    prog = run_programme(cfg, out=fit, curves=curves,
                         experiments=problem.experiments,
                         extra={"calibration": {"config": problem.path, "objective": row["objective"],
                                                "parameters": values}})
    data = {r.name: r.data for r in prog.results}
    return save(programme_figures(prog.summary, data, problem.experiments), fit / "figures", pdf=pdf)
