"""``granlab plot``: the figures of a run folder, with the experiments its tests name."""

from __future__ import annotations

from contextlib import nullcontext
from pathlib import Path
from typing import Optional

import typer

def plot(
    result_dir: Path = typer.Argument(..., help="Folder written by granlab run (summary.json and CSVs)."),
    experiments: Optional[list[Path]] = typer.Option(None, "--experiments", "-e",
                                                     help="More experiment CSVs to overlay (granlab convention)."),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="Figure folder (default: RESULT_DIR/figures)."),
    pdf: bool = typer.Option(False, "--pdf", help="Also write PDF files."),
):
    """Plot the results of RESULT_DIR with the experiments its tests name (markers)."""
    from ..io import check_out_dir, folder_lock, publish_files, staged_output
    from ..results import check_folder, load_run

    check_folder(result_dir)
    fig_dir = out or result_dir / "figures"
    check_out_dir(fig_dir)  # an --out that cannot be is named before the results are read
    # the run's folder locked while figures go into it (a run there meanwhile would replace them); the
    # figure folder made first (a folder that cannot be made is named before anything is read), the
    # figures staged and moved into place whole: a refusal or a full disk leaves the earlier ones
    inside = fig_dir.resolve() != result_dir.resolve() and fig_dir.resolve().is_relative_to(result_dir.resolve())
    with folder_lock(result_dir) if inside else nullcontext():
        with staged_output(fig_dir, publish=publish_files) as staged:
            summary, data = load_run(result_dir)
            from ..plot import load_experiments, programme_figures, save  # matplotlib: once the results are read

            exps = load_experiments(summary, experiments)
            written = save(programme_figures(summary, data, exps), staged.stage, pdf=pdf)
    for p in written:
        typer.echo(str(fig_dir / p.name))
