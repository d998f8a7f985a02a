"""``granlab convert``: a config in canonical form."""

from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path
from typing import Optional

import typer
import yaml

from .. import config as C
from ..errors import EXIT_SIM_FAILED
from ..io import check_out_dir, write_error
from ._common import fail, load


def _write_atomic(path: Path, text: str) -> None:
    """Write text to path by a temporary file beside it and os.replace: the earlier file or the new one,
    never half of one."""
    check_out_dir(path.parent, "--out")
    if not path.parent.is_dir():
        fail(f"--out: {path}: the folder {path.parent} does not exist; allowed: a file in an existing folder")
    if path.is_dir():
        fail(f"--out: {path} is a folder; allowed: a file path")
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        umask = os.umask(0)
        os.umask(umask)
        os.fchmod(fd, 0o666 & ~umask)  # as open() would create it, not mkstemp's 0600
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def convert(config: Path = typer.Argument(..., help="YAML config to expand."),
            out: Optional[Path] = typer.Option(None, "--out", "-o",
                                               help="Write the canonical config to this file (default: stdout).")):
    """Print CONFIG in canonical form: the sand inlined and every default spelled out."""
    text = yaml.safe_dump(C.canonical(load(config)), sort_keys=False)
    if out is not None:
        try:
            _write_atomic(out, text)
        except OSError as exc:
            raise write_error(exc, out.parent, "--out") from None
        return
    try:
        sys.stdout.write(text)
        sys.stdout.flush()
    except OSError as exc:  # a full disk or a closed pipe under stdout
        try:
            sys.stdout = open(os.devnull, "w")  # the interpreter's own flush at exit must not fail again
        except OSError:
            pass
        fail(f"stdout: cannot write the canonical config of {config}: {exc.strerror or exc}", EXIT_SIM_FAILED)
