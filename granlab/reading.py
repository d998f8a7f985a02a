"""Reading input files safely: every YAML or CSV file granlab reads passes here.

A file is refused before it is opened where it is not a regular file (a folder, a named pipe, a
device, a socket: reading one may block for ever or never end) or is larger than the limit of its
kind, and refused after reading where its text is not UTF-8 or holds a NUL byte.  YAML is read with
PyYAML's safe loader, refusing a key given twice in a mapping, nesting deeper than YAML_MAX_DEPTH
and more than YAML_MAX_NODES values once its aliases are expanded (nested aliases, the "billion
laughs"); both are counted while the file is composed, so a hostile file is refused within about a
second, before anything is built from it.  Every refusal is one line naming the file and what is
allowed, raised as the caller's error class (a granlab.errors.GranlabError).
"""

from __future__ import annotations

import os
import stat
from pathlib import Path
from typing import Any

import yaml

from .errors import GranlabError

# Limits of what granlab reads (each refusal names the limit it met)
YAML_MAX_BYTES = 2_000_000  # a config, sand, calibration, column mapping or sidecar (the largest config is 10 kB)
CSV_MAX_BYTES = 200_000_000  # an experiment or contact CSV (a million contacts of 12 columns)
YAML_MAX_DEPTH = 20  # nested mappings and lists (a config needs 6)
YAML_MAX_NODES = 20_000  # values of a YAML file once its aliases are expanded (the largest config has ~1000)

_NOT_A_FILE = ((stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a named pipe (FIFO)"),
               (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket"))


def size_text(n: int) -> str:
    """A size in bytes as one reads it: '512 bytes', '3.2 kB', '3.2 GB' (decimal units)."""
    if n < 1000:
        return f"{n} bytes"
    for unit in ("kB", "MB", "GB", "TB"):
        n /= 1000
        if n < 1000 or unit == "TB":
            return f"{n:.3g} {unit}" if n < 1000 else f"{n:.0f} {unit}"


def _check_stat(path: Path, st: os.stat_result, what: str, max_bytes: int, error: type[Exception]) -> None:
    """Refuse what is not a regular file, or a file larger than max_bytes."""
    allowed = f"allowed: a regular file up to {size_text(max_bytes)}"
    if not stat.S_ISREG(st.st_mode):
        kind = next((name for test, name in _NOT_A_FILE if test(st.st_mode)), "a special file")
        article = "an" if what[:1].lower() in "aeiou" else "a"
        raise error(f"{path}: is {kind}, not {article} {what}; {allowed}")
    if st.st_size > max_bytes:
        size = size_text(st.st_size)
        size = f"{st.st_size} bytes" if size == size_text(max_bytes) else size  # just above the limit
        raise error(f"{path}: {what} is {size}; {allowed}")


def read_bytes(path: str | Path, what: str, max_bytes: int, error: type[Exception]) -> bytes:
    """The bytes of a regular file of at most max_bytes (``error`` naming the file otherwise).  The file
    is checked before it is opened, opened without blocking and checked again, so that a named pipe
    swapped in meanwhile is refused too, and at most max_bytes + 1 bytes are read (a file growing as
    it is read, or a /proc file whose size reads 0)."""
    path = Path(path)
    try:
        _check_stat(path, os.stat(path), what, max_bytes, error)
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
        with os.fdopen(fd, "rb") as fh:
            _check_stat(path, os.fstat(fd), what, max_bytes, error)
            raw = fh.read(max_bytes + 1)
    except OSError as exc:
        raise error(f"{path}: cannot read {what} ({exc.strerror or exc})") from None
    if len(raw) > max_bytes:
        raise error(f"{path}: {what} is larger than {size_text(max_bytes)}; allowed: a regular file up to "
                    f"{size_text(max_bytes)}")
    return raw


def line_col(text: str, pos: int) -> str:
    """'line L, column C' of a position in a text (both from 1)."""
    line = text.count("\n", 0, pos) + 1
    col = pos - (text.rfind("\n", 0, pos) + 1) + 1
    return f"line {line}, column {col}"


def read_text(path: str | Path, what: str, max_bytes: int, error: type[Exception]) -> str:
    """The UTF-8 text of a file (read_bytes' checks), refused with its position where it is not UTF-8
    or holds a NUL byte; a byte-order mark is dropped."""
    raw = read_bytes(path, what, max_bytes, error)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        before = raw[:exc.start].decode("utf-8", errors="replace")
        raise error(f"{path}: not UTF-8 text: byte 0x{raw[exc.start]:02x} at {line_col(before, len(before))} "
                    f"(byte {exc.start}); allowed: a UTF-8 text file") from None
    nul = text.find("\x00")
    if nul >= 0:
        raise error(f"{path}: holds a NUL byte at {line_col(text, nul)} (a binary file?); allowed: a UTF-8 "
                    f"text file")
    return text.removeprefix("\ufeff")


# ------------------------------------------------------------------------------------------ YAML
class YAMLLimitError(GranlabError, yaml.YAMLError):
    """A YAML file beyond a limit of the loader: ``problem`` what, ``allowed`` the limit, ``problem_mark``
    where."""

    def __init__(self, problem: str, allowed: str, mark):
        super().__init__(problem)
        self.problem, self.allowed, self.problem_mark = problem, allowed, mark


def yaml_where(exc: yaml.YAMLError) -> str:
    """' at line L, column C' of a YAML parse error ('' where the parser gives no mark)."""
    mark = getattr(exc, "problem_mark", None)
    return f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""


class _SafeLoader(yaml.SafeLoader):
    """PyYAML's safe loader, refusing a key given twice in one mapping (PyYAML keeps the last silently),
    nesting deeper than YAML_MAX_DEPTH and more than YAML_MAX_NODES values, aliases expanded.

    While composing it keeps the current depth, the count of values so far (an alias adds the values of
    the node it repeats) and, per anchor, the size and height of its node; an alias of a node not yet
    complete (a node holding itself) is refused, as it nests for ever."""

    def __init__(self, stream):
        super().__init__(stream)
        self._depth = self._deepest = self._nodes = 0
        self._anchored: dict[str, tuple[int, int]] = {}  # anchor -> (values, height) of its node

    def _count(self, nodes: int, deepest: int, mark) -> None:
        self._nodes += nodes
        self._deepest = max(self._deepest, deepest)
        if self._deepest > YAML_MAX_DEPTH:
            raise YAMLLimitError(f"mappings and lists nested more than {YAML_MAX_DEPTH} deep",
                                 f"mappings and lists nested up to {YAML_MAX_DEPTH} deep", mark)
        if self._nodes > YAML_MAX_NODES:
            raise YAMLLimitError(f"more than {YAML_MAX_NODES} keys and values once its aliases are expanded "
                                 f"(nested aliases?)", f"up to {YAML_MAX_NODES} keys and values, each alias "
                                 f"counting those it repeats", mark)

    def compose_node(self, parent, index):
        event = self.peek_event()
        if isinstance(event, yaml.AliasEvent):
            if event.anchor in self.anchors and event.anchor not in self._anchored:
                raise YAMLLimitError(f"alias *{event.anchor} repeats a node that holds it (nesting for ever)",
                                     "aliases of complete nodes only", event.start_mark)
            nodes, height = self._anchored.get(event.anchor, (0, 0))  # an undefined alias: PyYAML's error
            self._count(nodes, self._depth + height, event.start_mark)
            return super().compose_node(parent, index)
        level = int(isinstance(event, (yaml.SequenceStartEvent, yaml.MappingStartEvent)))  # a scalar: 0
        nodes0, deepest0 = self._nodes, self._deepest
        self._depth += level
        self._deepest = self._depth
        self._count(1, self._depth, event.start_mark)
        node = super().compose_node(parent, index)
        if getattr(event, "anchor", None):
            self._anchored[event.anchor] = (self._nodes - nodes0, self._deepest - self._depth + level)
        self._depth -= level
        self._deepest = max(self._deepest, deepest0)
        return node


def _mapping_unique(loader, node, deep=False):
    seen = {}
    for key_node, _ in node.value:
        if key_node.tag == "tag:yaml.org,2002:merge" or not isinstance(key_node, yaml.ScalarNode):
            continue
        key = loader.construct_object(key_node, deep=deep)
        if key in seen:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {key!r} (first given at line {seen[key] + 1}); allowed: each key once "
                            f"in a mapping", key_node.start_mark)
        seen[key] = key_node.start_mark.line
    return loader.construct_mapping(node, deep=deep)


_SafeLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _mapping_unique)


def safe_load_unique(text: str) -> Any:
    """yaml.safe_load that refuses duplicate keys, deep nesting and alias bombs (a yaml.YAMLError with the
    line; YAMLLimitError for the limits)."""
    return yaml.load(text, Loader=_SafeLoader)  # noqa: S506 - a SafeLoader subclass


def read_yaml(path: str | Path, what: str, error: type[Exception], max_bytes: int = YAML_MAX_BYTES) -> Any:
    """The data of a YAML file, read safely (read_text's checks, safe_load_unique's limits); ``error``
    with one line naming the file, the line and column and what is allowed."""
    text = read_text(path, what, max_bytes, error)
    try:
        return safe_load_unique(text)
    except YAMLLimitError as exc:
        raise error(f"{path}: {exc.problem}{yaml_where(exc)}; allowed: {exc.allowed}") from None
    except yaml.YAMLError as exc:
        problem = getattr(exc, "problem", None) or "invalid syntax"
        if isinstance(exc, yaml.reader.ReaderError):
            problem = f"character {exc.character!r} is not allowed at {line_col(text, exc.position)}"
        raise error(f"{path}: not valid YAML{yaml_where(exc)}: {problem}") from None
