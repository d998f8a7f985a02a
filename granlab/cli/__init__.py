"""The granlab command line: one typer app, one module per command (parse, call, report).

Every command runs under one error handler (:func:`granlab.cli._common.handled`): a
:class:`granlab.errors.GranlabError` is printed as its one-line message and ends the run with
the exit codes of :mod:`granlab.errors` (0 ok, 1 a simulation stopped early, 2 bad input).
Heavy imports (the driver, pandas, matplotlib) happen inside the commands, so ``--help`` is quick.
"""

from __future__ import annotations

import typer

from .. import __version__
from . import calibrate, check, convergence, convert, fabric, plot, report, run
from ._common import handled

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    help="granlab: element tests with the CH micromechanical sand model (SANISAND-type contact law).\n\n"
         "Stresses in kPa, strains dimensionless, compression positive.",
)


def _version(value: bool):
    if value:
        typer.echo(f"granlab {__version__}")
        raise typer.Exit()


@app.callback()
def main(version: bool = typer.Option(False, "--version", callback=_version, is_eager=True,
                                      help="Print the version and exit.")):
    """granlab command line."""


for _command in (run.run, plot.plot, report.report, convergence.convergence, check.check, convert.convert,
                 calibrate.calibrate, fabric.fabric):
    app.command(name=_command.__name__)(handled(_command))
