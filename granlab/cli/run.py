"""``granlab run``: every test of a config, one CSV each, summary.json and a table."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from ..errors import EXIT_SIM_FAILED, InputError
from ._common import echo_err, load


def run(
    config: Path = typer.Argument(..., help="YAML config: sand, numerics and tests."),
    out: Optional[Path] = typer.Option(None, "--out", "-o",
                                       help="Output folder (default: outputs/<config name>)."),
    test: Optional[list[str]] = typer.Option(None, "--test", "-t", help="Run only these tests (repeatable)."),
):
    """Run every test of CONFIG; write one CSV per test and summary.json, print a table.

    Exit code 0 when every test completed, 1 when a test stopped early (its CSV is
    kept and marked INCOMPLETE), 2 for bad input (nothing is written).  The run is
    written into a staging folder inside OUT and moved into place when it is done;
    a second run into the same OUT at the same time is refused."""
    from ..io import check_out_dir, results_table, staged_output, summarize
    from ..programme import run_programme

    cfg = load(config, probe=True)
    tests = cfg.tests
    if test:
        names = {t.name for t in tests}
        unknown = [t if t.strip() else repr(t) for t in test if t not in names]
        if unknown:
            raise InputError(f"{config}: --test: unknown test(s) {', '.join(unknown)}; allowed: "
                             f"{', '.join(sorted(names))}")
        tests = [t for t in tests if t.name in test]
    out = out or Path("outputs") / config.stem
    check_out_dir(out)
    with staged_output(out) as staged:
        prog = run_programme(cfg, tests, staged.stage, log=echo_err)
        if any(t.diagnostics for t in tests):  # fabric figures of tests with diagnostics on
            from ..plot import save
            from ..plot_fabric import run_figures

            save(run_figures(cfg, prog.results), staged.stage / "figures")
    for w in staged.warnings:
        echo_err(f"warning: {w}")
    for line in results_table([summarize(r) | prog.scores.get(r.name, {}) for r in prog.results]):
        typer.echo(line)
    typer.echo(f"results in {out}/")
    if not prog.completed:
        raise typer.Exit(EXIT_SIM_FAILED)
