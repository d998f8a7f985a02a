"""Experiment CSV files: granlab's convention and users' own files (column mapping,
unit conversion, sign flips).  Errors name the file, the row and the column."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pandas as pd
import yaml


def yaml_where(exc: yaml.YAMLError) -> str:
    """' at line L, column C' of a YAML parse error ('' where the parser gives no mark)."""
    mark = getattr(exc, "problem_mark", None)
    return f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""

QUANTITIES = {
    # name: kind of unit
    "eps_a": "strain", "eps_r": "strain", "eps_v": "strain", "eps_q": "strain",
    "e": "ratio", "eta": "ratio", "sigma_ratio": "ratio", "ru": "ratio", "cycle": "ratio",
    "q_kPa": "stress", "p_kPa": "stress", "u_kPa": "stress", "sigma_1_kPa": "stress", "sigma_3_kPa": "stress",
}
UNITS = {"strain": {"-": 1.0, "percent": 0.01, "%": 0.01},
         "stress": {"kPa": 1.0, "MPa": 1000.0, "Pa": 0.001},
         "ratio": {"-": 1.0}}


class ExperimentError(ValueError):
    """One line naming the file (and row and column where it applies)."""


def load_experiment(path: str | Path, columns: dict | None = None, units: dict | None = None,
                    flip_sign: list | None = None) -> tuple[pd.DataFrame, dict]:
    """Read an experiment CSV into granlab quantities.  Returns (data, metadata)."""
    path = Path(path)
    if not path.is_file():
        raise ExperimentError(f"{path}: experiment file not found")
    try:
        with open(path, newline="") as fh:
            rd = csv.reader(fh)
            rows, lines = [], []  # kept rows and their line numbers in the file
            for r in rd:
                if r and any(t.strip() for t in r) and not r[0].lstrip().startswith("#"):
                    rows.append(r)
                    lines.append(rd.line_num)
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise ExperimentError(f"{path}: cannot read as CSV ({exc})") from None
    if not rows:
        raise ExperimentError(f"{path}: empty file (no header line)")
    header = [h.strip() for h in rows[0]]
    if len(rows) < 2:
        raise ExperimentError(f"{path}: no data rows after the header")
    mapping = dict(columns) if columns else {h: h for h in header if h in QUANTITIES}
    units = dict(units or {})
    flips = set(flip_sign or [])
    for q in list(mapping) + list(units) + list(flips):
        if q not in QUANTITIES:
            raise ExperimentError(f"{path}: unknown quantity {q!r}; allowed: {', '.join(QUANTITIES)}")
    if not columns:
        unknown = [h for h in header if h not in QUANTITIES]
        if unknown:
            raise ExperimentError(f"{path}: column {unknown[0]!r} is not a granlab quantity; allowed: "
                                  f"{', '.join(QUANTITIES)} (or map your columns in the config)")
    if "eps_a" not in mapping:
        raise ExperimentError(f"{path}: missing column eps_a (axial strain), needed as abscissa")
    out = {}
    for q, col in mapping.items():
        if col not in header:
            raise ExperimentError(f"{path}: missing column {col!r} (for {q}); columns are: {', '.join(header)}")
        j = header.index(col)
        unit = units.get(q, "-" if QUANTITIES[q] != "stress" else "kPa")
        table = UNITS[QUANTITIES[q]]
        if unit not in table:
            raise ExperimentError(f"{path}: column {col!r}: unknown unit {unit!r} for {q}; allowed: {', '.join(table)}")
        vals = np.empty(len(rows) - 1)
        for i, r in enumerate(rows[1:]):
            tok = r[j].strip() if j < len(r) else ""
            try:
                vals[i] = float(tok)
            except ValueError:
                raise ExperimentError(f"{path}: row {lines[i + 1]}, column {col!r}: not a number ({tok!r})") from None
            if not np.isfinite(vals[i]):
                raise ExperimentError(f"{path}: row {lines[i + 1]}, column {col!r}: not a finite number ({tok!r})")
        vals *= table[unit]
        if q in flips:
            vals = -vals
        out[q] = vals
    meta = {}
    side = path.with_suffix(".yaml")
    if side.is_file():
        try:
            meta = yaml.safe_load(side.read_text()) or {}
        except yaml.YAMLError as exc:
            raise ExperimentError(f"{side}: sidecar is not valid YAML{yaml_where(exc)}") from None
        if not isinstance(meta, dict):
            raise ExperimentError(f"{side}: sidecar must be a YAML mapping of test conditions")
    return pd.DataFrame(out), meta
