"""The granlab command line: one typer app, one module per command (parse, call, report).

Every command runs under one error handler (:func:`granlab.cli._common.handled`): a
:class:`granlab.errors.GranlabError` is printed as its one-line message and ends the run with
the exit codes of :mod:`granlab.errors` (0 ok, 1 a simulation stopped early, 2 bad input).
Heavy imports (the driver, pandas, matplotlib) happen inside the commands, so ``--help`` is quick.
"""

from __future__ import annotations

import sys

import typer
from typer.core import TyperGroup

from .. import __version__
from . import calibrate, check, convergence, convert, fabric, plot, report, run
from ._common import handled

# click's exceptions as the installed typer raises them (recent typers carry their own copy of click)
_ClickException = next(c for c in typer.BadParameter.__mro__ if c.__name__ == "ClickException")
_NoArgsIsHelp = getattr(sys.modules[_ClickException.__module__], "NoArgsIsHelpError", ())


class _OneLineErrors(TyperGroup):
    """The app's group: a usage error (a missing argument, a value of the wrong type, an unknown option)
    is one line on stderr, naming the command and the option, with exit code 2, as granlab's own refusals
    are; help and everything else as typer does it."""

    def main(self, *args, standalone_mode: bool = True, **kwargs):
        if not standalone_mode:
            return super().main(*args, standalone_mode=False, **kwargs)
        try:
            rv = super().main(*args, standalone_mode=False, **kwargs)
        except _NoArgsIsHelp as exc:
            exc.show()
            sys.exit(exc.exit_code)
        except _ClickException as exc:
            ctx = getattr(exc, "ctx", None)
            where = f"{ctx.command_path}: " if ctx is not None else ""
            hint = f"; allowed: see {ctx.command_path} --help" if ctx is not None else ""
            typer.echo(f"{where}{exc.format_message().rstrip('.')}{hint}", err=True)
            sys.exit(exc.exit_code)
        except typer.Abort:
            typer.echo("Aborted!", err=True)
            sys.exit(1)
        sys.exit(rv if isinstance(rv, int) else 0)


app = typer.Typer(
    cls=_OneLineErrors,
    rich_markup_mode=None,  # help as plain text: units in brackets ([kPa]) are not taken for markup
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
