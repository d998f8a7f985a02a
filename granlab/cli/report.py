"""``granlab report``: one self-contained HTML page of a run folder."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer


def report(
    result_dir: Path = typer.Argument(..., help="Folder written by granlab run (summary.json and CSVs)."),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="Folder for report.html (default: RESULT_DIR)."),
    pdf: bool = typer.Option(False, "--pdf", help="Also write report.pdf."),
):
    """One self-contained HTML page of RESULT_DIR: summary table, NRMSE, every figure, options, references."""
    from ..report import write_report

    for p in write_report(result_dir, out, pdf=pdf):
        typer.echo(str(p))
