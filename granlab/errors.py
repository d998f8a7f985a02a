"""The base of granlab's own errors and the exit codes of the command line.

Every exception class of the package derives from :class:`GranlabError` (besides its other
base, e.g. ``ValueError``), so one handler in :mod:`granlab.cli` turns each into a one-line
refusal and an exit code.  This module imports nothing of granlab, so any module may use it.
"""

from __future__ import annotations

EXIT_OK = 0  # every test (or the calibration) completed
EXIT_SIM_FAILED = 1  # a simulation stopped early (its files are kept and marked)
EXIT_BAD_INPUT = 2  # bad input: nothing was run, nothing is left behind
EXIT_INTERRUPTED = 130  # calibrate interrupted (Ctrl-C): the checkpoint is kept


class GranlabError(Exception):
    """Base of the errors granlab raises on purpose; ``str(err)`` is the message for the user and
    ``exit_code`` the command line's exit code for it."""

    exit_code = EXIT_BAD_INPUT


class InputError(GranlabError, ValueError):
    """Bad input found by the command line itself (an option's value); ``str(err)`` is one line."""


class SimulationFailure(GranlabError, RuntimeError):
    """A simulation that cannot go on (a contact, an increment, the control, a test); the driver
    turns it into an incomplete result, and where one reaches the command line it exits 1."""

    exit_code = EXIT_SIM_FAILED
