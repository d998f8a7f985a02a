"""``granlab check``: validate a config without running it."""

from __future__ import annotations

from pathlib import Path

import typer

from ._common import load


def check(config: Path = typer.Argument(..., help="YAML config to validate.")):
    """Validate CONFIG without running it: schema, physics, the reach of every end condition, the
    increment budgets, the experiments, and the model's start on each initial state.  Exit code 2
    with one line per problem for everything granlab run would refuse or stop at once."""
    cfg = load(config, probe=True)
    typer.echo(f"{config}: OK: sand '{cfg.sand.name}', {len(cfg.tests)} test(s), rule {cfg.numerics.rule}")
