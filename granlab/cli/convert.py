"""``granlab convert``: a config in canonical form."""

from __future__ import annotations

import sys
from pathlib import Path

import typer
import yaml

from .. import config as C
from ._common import load


def convert(config: Path = typer.Argument(..., help="YAML config to expand.")):
    """Print CONFIG in canonical form: the sand inlined and every default spelled out."""
    yaml.safe_dump(C.canonical(load(config)), sys.stdout, sort_keys=False)
