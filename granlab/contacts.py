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

from pathlib import Path

import numpy as np

from .analysis.anisotropy import ContactSet
from .experiments import column_floats, read_csv_rows
from .errors import GranlabError
from .reading import read_yaml

KIND = {"n_x": "-", "n_y": "-", "n_z": "-", "f_n": "force", "ft_x": "force", "ft_y": "force", "ft_z": "force",
        "l_x": "length", "l_y": "length", "l_z": "length", "id_1": "id", "id_2": "id"}
REQUIRED = ("n_x", "n_y", "n_z", "f_n", "ft_x", "ft_y", "ft_z")
UNITS = {"force": {"N": 1.0, "kN": 1e3, "mN": 1e-3}, "length": {"mm": 1.0, "m": 1e3, "um": 1e-3},
         "-": {"-": 1.0}, "id": {"-": 1.0}}
DEFAULT_UNIT = {"force": "N", "length": "mm", "-": "-", "id": "-"}


class ContactFileError(GranlabError, ValueError):
    """One line naming the file (and row, column or field)."""


def load_mapping(path: str | Path) -> dict:
    """A contact-file mapping (YAML with columns, units, flip_sign), read safely (granlab.reading) and
    checked for its keys and their types."""
    path = Path(path)
    data = read_yaml(path, "YAML column mapping", ContactFileError)
    if not isinstance(data, dict):
        got = "an empty file" if data is None else type(data).__name__
        raise ContactFileError(f"{path}: (top level): not a column mapping: got {got}; allowed: a YAML mapping "
                               f"with keys columns, units, flip_sign")
    bad = set(data) - {"columns", "units", "flip_sign"}
    if bad:
        raise ContactFileError(f"{path}: unknown key {sorted(bad, key=str)[0]!r}; allowed: columns, units, flip_sign")
    _mapping_parts(data, str(path))
    return data


_PART_TYPES = {  # key of a mapping: (its type, what it holds); every value inside is text
    "columns": (dict, "a mapping of quantity: column name (quote a name that reads as a number)"),
    "units": (dict, "a mapping of quantity: unit (forces N, kN, mN; lengths mm, m, um)"),
    "flip_sign": (list, "a list of quantities"),
}


def _checked_part(mapping: dict, key: str, src: str):
    """mapping[key] (None where absent), refused where it is not of the form _PART_TYPES gives."""
    value = mapping.get(key)
    if value is None:
        return None
    kind, allowed = _PART_TYPES[key]
    if not isinstance(value, kind):
        raise ContactFileError(f"{src}: {key}: got {type(value).__name__}; allowed: {allowed}")
    for k, v in (value.items() if kind is dict else enumerate(value)):
        if not isinstance(v, str):
            where = f"{key}.{k}" if kind is dict else f"{key}[{k}]"
            raise ContactFileError(f"{src}: {where}: got {type(v).__name__}, not text; allowed: {allowed}")
    return value


def _mapping_parts(mapping: dict, src: str) -> tuple[dict | None, dict, set]:
    """(columns, units, flip_sign) of a mapping, their types checked and every quantity named checked
    against KIND."""
    columns = _checked_part(mapping, "columns", src) or None
    units = dict(_checked_part(mapping, "units", src) or {})
    flips = set(_checked_part(mapping, "flip_sign", src) or [])
    for q in list(columns or {}) + list(units) + list(flips):
        if q not in KIND:
            raise ContactFileError(f"{src}: unknown quantity {q!r}; allowed: {', '.join(KIND)}")
    return columns, units, flips


def _column_map(path: Path, header: list[str], columns: dict | None) -> dict:
    """quantity -> column: the mapping's columns, or the header's granlab names; the required ones checked."""
    cmap = dict(columns) if columns else {h: h for h in header if h in KIND}
    for q in REQUIRED:
        if q not in cmap:
            raise ContactFileError(f"{path}: missing column for {q!r}; required: {', '.join(REQUIRED)} "
                                   f"(columns are: {', '.join(header)})")
    return cmap


def _column_ids(path: Path, rows: list, lines: list[int], j: int, col: str) -> np.ndarray:
    """Column j of the data rows as particle ids (text, none empty)."""
    v = np.empty(len(rows) - 1, dtype=object)
    for i, r in enumerate(rows[1:]):
        tok = r[j].strip() if j < len(r) else ""
        if not tok:
            raise ContactFileError(f"{path}: row {lines[i + 1]}, column {col!r}: empty particle id")
        v[i] = tok
    return v


def _read_columns(path: Path, src: str, rows: list, lines: list[int], cmap: dict, units: dict,
                  flips: set) -> dict[str, np.ndarray]:
    """quantity -> values of the data rows in granlab units (N, mm), signs flipped where asked."""
    header = [h.strip() for h in rows[0]]
    vals = {}
    for q, col in cmap.items():
        if col not in header:
            raise ContactFileError(f"{path}: missing column {col!r} (for {q}); columns are: {', '.join(header)}")
        kind = KIND[q]
        unit = units.get(q, DEFAULT_UNIT[kind])
        if unit not in UNITS[kind]:
            raise ContactFileError(f"{src}: units.{q}: unknown unit {unit!r}; allowed: {', '.join(UNITS[kind])}")
        j = header.index(col)
        if kind == "id":
            vals[q] = _column_ids(path, rows, lines, j, col)
        else:
            v = column_floats(path, rows, lines, j, col, ContactFileError)
            vals[q] = v * UNITS[kind][unit] * (-1.0 if q in flips else 1.0)
    return vals


def _unit_normals(path: Path, vals: dict, cmap: dict, lines: list[int]) -> np.ndarray:
    """The contact normals (N, 3), normalised; a zero normal is refused with its row."""
    n = np.stack([vals["n_x"], vals["n_y"], vals["n_z"]], axis=1)
    norm = np.linalg.norm(n, axis=1)
    if np.min(norm) <= 1e-12:
        i = int(np.argmin(norm))
        raise ContactFileError(f"{path}: row {lines[i + 1]}, columns {cmap['n_x']!r}, {cmap['n_y']!r}, {cmap['n_z']!r}: "
                               "zero contact normal; allowed: |n| > 0 (normalised on reading)")
    return n / norm[:, None]


def _branch_vectors(path: Path, src: str, vals: dict, cmap: dict, lines: list[int], n: np.ndarray):
    """The branch vectors (N, 3) [mm], each with l . n > 0, or None where the file has none."""
    if all(k in vals for k in ("l_x", "l_y", "l_z")):
        branch = np.stack([vals["l_x"], vals["l_y"], vals["l_z"]], axis=1)
        ln = np.einsum("ai,ai->a", branch, n)
        if np.min(ln) <= 0:
            i = int(np.argmin(ln))
            raise ContactFileError(f"{path}: row {lines[i + 1]}, columns {cmap['l_x']!r}, {cmap['l_y']!r}, "
                                   f"{cmap['l_z']!r}: branch vector . normal = {ln[i]:.6g} mm; allowed: > 0 "
                                   "(n and the branch vector both from particle 1 to particle 2)")
        return branch
    if any(k in vals for k in ("l_x", "l_y", "l_z")):
        raise ContactFileError(f"{src}: give all three branch-vector components l_x, l_y, l_z or none")
    return None


def load_contacts(path: str | Path, mapping: dict | None = None, source: str | None = None) -> tuple[ContactSet, dict]:
    """Read a contact CSV into a ContactSet (weights 1/N).  Returns (contacts, extras) with
    extras: branch (N, 3) [mm] or None, ids (N, 2) or None, rows (file line numbers)."""
    path = Path(path)
    src = source or str(path)
    columns, units, flips = _mapping_parts(mapping or {}, src)
    if not path.exists():
        raise ContactFileError(f"{path}: contact file not found")
    rows, lines = read_csv_rows(path, ContactFileError, "contact CSV")
    if len(rows) < 2:
        raise ContactFileError(f"{path}: needs a header line and at least one contact row")
    cmap = _column_map(path, [h.strip() for h in rows[0]], columns)
    vals = _read_columns(path, src, rows, lines, cmap, units, flips)
    n = _unit_normals(path, vals, cmap, lines)
    fn = vals["f_n"]
    if np.min(fn) < 0:
        i = int(np.argmin(fn))
        raise ContactFileError(f"{path}: row {lines[i + 1]}, column {cmap['f_n']!r}: f_n = {fn[i]:.6g} N is negative; "
                               "allowed: f_n >= 0 (compression positive; use flip_sign for tension-positive files)")
    ft = np.stack([vals["ft_x"], vals["ft_y"], vals["ft_z"]], axis=1)
    ft = ft - np.einsum("ai,ai->a", ft, n)[:, None] * n  # onto the contact plane
    branch = _branch_vectors(path, src, vals, cmap, lines, n)
    ids = np.stack([vals["id_1"], vals["id_2"]], axis=1) if "id_1" in vals and "id_2" in vals else None
    N = n.shape[0]
    lengths = None if branch is None else np.linalg.norm(branch, axis=1)
    cs = ContactSet(n, np.full(N, 1.0 / N), fn, ft, lengths)
    return cs, dict(branch=branch, ids=ids, rows=lines[1:])
