"""DEM contact lists (CSV): one row per contact, columns mapped to granlab quantities.

Quantities (granlab names, used as column names when no mapping is given):

    n_x, n_y, n_z       contact normal (normalised on reading)          required
    f_n                 normal force, compression positive [N]          required
    ft_x, ft_y, ft_z    tangential force vector, global [N]             required (projected onto the
                                                                         contact plane)
    l_x, l_y, l_z       branch vector [mm]                              optional (a_d, stress from contacts)
    id_1, id_2          ids of the two particles                         optional (coordination number)

Sense: n, the branch vector and the force f = f_n n + f_t are those of particle 1 -> particle 2
(the force particle 1 exerts on particle 2), so sigma_ij = (1/V) sum f_i l_j is compression
positive; flipping n, l and f_t together changes nothing, and each row must have l . n > 0.
A mapping file (YAML) has the keys of an experiment mapping: ``columns`` (quantity -> column),
``units`` (quantity -> unit: forces N, kN, mN; lengths mm, m, um) and ``flip_sign``
(quantities whose sign is flipped).  Errors are one line naming the file, row and column.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import yaml

from .analysis.anisotropy import ContactSet
from .experiments import yaml_where
from .errors import GranlabError

KIND = {"n_x": "-", "n_y": "-", "n_z": "-", "f_n": "force", "ft_x": "force", "ft_y": "force", "ft_z": "force",
        "l_x": "length", "l_y": "length", "l_z": "length", "id_1": "id", "id_2": "id"}
REQUIRED = ("n_x", "n_y", "n_z", "f_n", "ft_x", "ft_y", "ft_z")
UNITS = {"force": {"N": 1.0, "kN": 1e3, "mN": 1e-3}, "length": {"mm": 1.0, "m": 1e3, "um": 1e-3},
         "-": {"-": 1.0}, "id": {"-": 1.0}}
DEFAULT_UNIT = {"force": "N", "length": "mm", "-": "-", "id": "-"}


class ContactFileError(GranlabError, ValueError):
    """One line naming the file (and row, column or field)."""


def load_mapping(path: str | Path) -> dict:
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except OSError as exc:
        raise ContactFileError(f"{path}: cannot read mapping file ({exc.strerror})") from None
    except yaml.YAMLError as exc:
        raise ContactFileError(f"{path}: mapping is not valid YAML{yaml_where(exc)}") from None
    if not isinstance(data, dict):
        raise ContactFileError(f"{path}: mapping must be a YAML mapping with keys columns, units, flip_sign")
    bad = set(data) - {"columns", "units", "flip_sign"}
    if bad:
        raise ContactFileError(f"{path}: unknown key {sorted(bad)[0]!r}; allowed: columns, units, flip_sign")
    return data


def load_contacts(path: str | Path, mapping: dict | None = None, source: str | None = None) -> tuple[ContactSet, dict]:
    """Read a contact CSV into a ContactSet (weights 1/N).  Returns (contacts, extras) with
    extras: branch (N, 3) [mm] or None, ids (N, 2) or None, rows (file line numbers)."""
    path = Path(path)
    mapping = mapping or {}
    src = source or str(path)
    columns = mapping.get("columns") or None
    units = dict(mapping.get("units") or {})
    flips = set(mapping.get("flip_sign") or [])
    for q in list(columns or {}) + list(units) + list(flips):
        if q not in KIND:
            raise ContactFileError(f"{src}: unknown quantity {q!r}; allowed: {', '.join(KIND)}")
    if not path.is_file():
        raise ContactFileError(f"{path}: contact file not found")
    try:
        with open(path, newline="") as fh:
            rd = csv.reader(fh)
            rows, lines = [], []
            for r in rd:
                if r and any(t.strip() for t in r) and not r[0].lstrip().startswith("#"):
                    rows.append(r)
                    lines.append(rd.line_num)
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise ContactFileError(f"{path}: cannot read as CSV ({exc})") from None
    if len(rows) < 2:
        raise ContactFileError(f"{path}: needs a header line and at least one contact row")
    header = [h.strip() for h in rows[0]]
    cmap = dict(columns) if columns else {h: h for h in header if h in KIND}
    for q in REQUIRED:
        if q not in cmap:
            raise ContactFileError(f"{path}: missing column for {q!r}; required: {', '.join(REQUIRED)} "
                                   f"(columns are: {', '.join(header)})")
    vals = {}
    for q, col in cmap.items():
        if col not in header:
            raise ContactFileError(f"{path}: missing column {col!r} (for {q}); columns are: {', '.join(header)}")
        kind = KIND[q]
        unit = units.get(q, DEFAULT_UNIT[kind])
        if unit not in UNITS[kind]:
            raise ContactFileError(f"{src}: units.{q}: unknown unit {unit!r}; allowed: {', '.join(UNITS[kind])}")
        j = header.index(col)
        v = np.empty(len(rows) - 1, dtype=object if kind == "id" else float)
        for i, r in enumerate(rows[1:]):
            tok = r[j].strip() if j < len(r) else ""
            if kind == "id":
                if not tok:
                    raise ContactFileError(f"{path}: row {lines[i + 1]}, column {col!r}: empty particle id")
                v[i] = tok
                continue
            try:
                x = float(tok)
            except ValueError:
                raise ContactFileError(f"{path}: row {lines[i + 1]}, column {col!r}: not a number ({tok!r})") from None
            if not np.isfinite(x):
                raise ContactFileError(f"{path}: row {lines[i + 1]}, column {col!r}: not a finite number ({tok!r})")
            v[i] = x
        if kind != "id":
            v = v * UNITS[kind][unit] * (-1.0 if q in flips else 1.0)
        vals[q] = v
    n = np.stack([vals["n_x"], vals["n_y"], vals["n_z"]], axis=1)
    norm = np.linalg.norm(n, axis=1)
    if np.min(norm) <= 1e-12:
        i = int(np.argmin(norm))
        raise ContactFileError(f"{path}: row {lines[i + 1]}, columns {cmap['n_x']!r}, {cmap['n_y']!r}, {cmap['n_z']!r}: "
                               "zero contact normal; allowed: |n| > 0 (normalised on reading)")
    n = n / norm[:, None]
    fn = vals["f_n"]
    if np.min(fn) < 0:
        i = int(np.argmin(fn))
        raise ContactFileError(f"{path}: row {lines[i + 1]}, column {cmap['f_n']!r}: f_n = {fn[i]:.6g} N is negative; "
                               "allowed: f_n >= 0 (compression positive; use flip_sign for tension-positive files)")
    ft = np.stack([vals["ft_x"], vals["ft_y"], vals["ft_z"]], axis=1)
    ft = ft - np.einsum("ai,ai->a", ft, n)[:, None] * n  # onto the contact plane
    branch = None
    if all(k in vals for k in ("l_x", "l_y", "l_z")):
        branch = np.stack([vals["l_x"], vals["l_y"], vals["l_z"]], axis=1)
        ln = np.einsum("ai,ai->a", branch, n)
        if np.min(ln) <= 0:
            i = int(np.argmin(ln))
            raise ContactFileError(f"{path}: row {lines[i + 1]}, columns {cmap['l_x']!r}, {cmap['l_y']!r}, "
                                   f"{cmap['l_z']!r}: branch vector . normal = {ln[i]:.6g} mm; allowed: > 0 "
                                   "(n and the branch vector both from particle 1 to particle 2)")
    elif any(k in vals for k in ("l_x", "l_y", "l_z")):
        raise ContactFileError(f"{src}: give all three branch-vector components l_x, l_y, l_z or none")
    ids = None
    if "id_1" in vals and "id_2" in vals:
        ids = np.stack([vals["id_1"], vals["id_2"]], axis=1)
    N = n.shape[0]
    lengths = None if branch is None else np.linalg.norm(branch, axis=1)
    cs = ContactSet(n, np.full(N, 1.0 / N), fn, ft, lengths)
    return cs, dict(branch=branch, ids=ids, rows=lines[1:])
