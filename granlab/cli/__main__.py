"""``python -m granlab.cli``: the granlab command line."""

from . import app

app()
