"""What the commands share: the one error handler, a refusal, loading a config, output folders."""

from __future__ import annotations

import functools
from contextlib import contextmanager
from pathlib import Path
from typing import NoReturn

import typer

from .. import config as C
from ..errors import EXIT_BAD_INPUT, GranlabError, InputError


def fail(msg: str, code: int = EXIT_BAD_INPUT) -> NoReturn:
    """Print msg on stderr and exit with code (default 2, bad input)."""
    typer.echo(msg, err=True)
    raise typer.Exit(code)


def handled(command):
    """The one error handler of the command line: a GranlabError leaving ``command`` is printed
    (its one-line message) and ends the run with its exit code (granlab.errors)."""

    @functools.wraps(command)
    def wrapper(*args, **kwargs):
        try:
            return command(*args, **kwargs)
        except GranlabError as exc:
            fail(str(exc), exc.exit_code)

    return wrapper


def echo_err(msg: str) -> None:
    """A line on stderr (progress, warnings, the reason a test stopped)."""
    typer.echo(msg, err=True)


def load(path: Path, probe: bool = False) -> C.Config:
    """The config (ConfigError: one line per problem).  probe: also start the model on every
    test's initial state, so that a test that would stop at once is refused here."""
    cfg = C.load_config(path)
    if probe:
        from ..driver.run import preflight

        bad = preflight(cfg)
        if bad:
            lines = []
            for i, why in bad:
                ini = cfg.tests[i].initial
                p = float(sum(ini.stress()[:3]) / 3)
                lines.append(f"{path}: tests[{i}].initial: the model cannot start from p = {p:.4g} kPa, e0 = "
                             f"{ini.e0:g}: {why}; allowed: an initial state the contacts can carry (a larger "
                             f"stress, a smaller stress ratio)")
            raise InputError("\n".join(lines))
    return cfg


@contextmanager
def made_out_dir(out: Path, on_any_error: bool = False, keep: tuple[type[BaseException], ...] = ()):
    """Create the output folder up front (OutputError where it cannot be) and take what this made
    away again, where empty, on a refusal (a GranlabError other than those of ``keep``, or a
    non-zero exit; with on_any_error, on any exception)."""
    from ..io import make_out_dir, remove_if_empty

    top = make_out_dir(out)
    try:
        yield
    except keep:
        raise
    except typer.Exit as exc:
        if exc.exit_code != 0:
            remove_if_empty(top, out)
        raise
    except GranlabError:
        remove_if_empty(top, out)
        raise
    except BaseException:
        if on_any_error:
            remove_if_empty(top, out)
        raise
