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
    from ..results import check_folder, load_run

    check_folder(result_dir)
    fig_dir = out or result_dir / "figures"
    # the folder is made first (an --out that cannot be is named before the results are read) and
    # taken away again where a check of the results (granlab.results) refuses them
    with made_out_dir(fig_dir, on_any_error=True):
        summary, data = load_run(result_dir)
        from ..plot import load_experiments, programme_figures, save  # matplotlib: once the results are read

        exps = load_experiments(summary, experiments)
        try:
            paths = save(programme_figures(summary, data, exps), fig_dir, pdf=pdf)
        except OSError as exc:
            raise InputError(f"--out: cannot write the figures into {fig_dir} ({exc.strerror or exc})") from None
    for p in paths:
        typer.echo(str(p))
