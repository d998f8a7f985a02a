"""``granlab plot``: the figures of a run folder, with the experiments its tests name."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from ..errors import InputError
from ._common import made_out_dir


def plot(
    result_dir: Path = typer.Argument(..., help="Folder written by granlab run (summary.json and CSVs)."),
    experiments: Optional[list[Path]] = typer.Option(None, "--experiments", "-e",
                                                     help="More experiment CSVs to overlay (granlab convention)."),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="Figure folder (default: RESULT_DIR/figures)."),
    pdf: bool = typer.Option(False, "--pdf", help="Also write PDF files."),
):
    """Plot the results of RESULT_DIR with the experiments its tests name (markers)."""
    from ..plot import load_experiments, load_results, programme_figures, save

    if not (result_dir / "summary.json").is_file():
        raise InputError(f"{result_dir}: no summary.json (not a folder written by granlab run)")
    fig_dir = out or result_dir / "figures"
    with made_out_dir(fig_dir):
        try:
            summary, data = load_results(result_dir)
        except (KeyError, TypeError, ValueError, OSError) as exc:
            raise InputError(f"{result_dir / 'summary.json'}: not a summary written by granlab run "
                             f"({type(exc).__name__}: {exc}); allowed: the folder of a granlab run") from None
        exps = load_experiments(summary, experiments)
        try:
            paths = save(programme_figures(summary, data, exps), fig_dir, pdf=pdf)
        except OSError as exc:
            raise InputError(f"--out: cannot write the figures into {fig_dir} ({exc.strerror or exc})") from None
    for p in paths:
        typer.echo(str(p))
