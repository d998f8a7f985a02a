"""Experiment CSV files: granlab's convention and users' own files (column mapping,
unit conversion, sign flips).  Errors name the file, the row and the column."""

from __future__ import annotations

import csv
import io
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .errors import GranlabError
from .reading import CSV_MAX_BYTES, YAML_MAX_BYTES, read_text, read_yaml
from .reading import safe_load_unique, yaml_where  # noqa: F401 - where other modules found them

if TYPE_CHECKING:  # pandas only where a measurement is read
    import pandas as pd


QUANTITIES = {
    # name: kind of unit
    "eps_a": "strain", "eps_r": "strain", "eps_v": "strain", "eps_q": "strain",
    "e": "ratio", "eta": "ratio", "sigma_ratio": "ratio", "ru": "ratio", "cycle": "ratio",
    "q_kPa": "stress", "p_kPa": "stress", "u_kPa": "stress", "sigma_1_kPa": "stress", "sigma_3_kPa": "stress",
}
UNITS = {"strain": {"-": 1.0, "percent": 0.01, "%": 0.01},
         "stress": {"kPa": 1.0, "MPa": 1000.0, "Pa": 0.001},
         "ratio": {"-": 1.0}}


class ExperimentError(GranlabError, ValueError):
    """One line naming the file (and row and column where it applies)."""


def read_csv_rows(path: Path, error: type[Exception], what: str = "CSV file") -> tuple[list[list[str]], list[int]]:
    """The rows of a CSV file that are neither blank nor comments ('#'), and their line numbers in
    the file; a file that cannot be read as CSV (granlab.reading's checks: a regular UTF-8 text file of
    at most CSV_MAX_BYTES) raises ``error`` naming it."""
    rd = csv.reader(io.StringIO(read_text(path, what, CSV_MAX_BYTES, error), newline=""))
    rows, lines = [], []
    try:
        for r in rd:
            if r and any(t.strip() for t in r) and not r[0].lstrip().startswith("#"):
                rows.append(r)
                lines.append(rd.line_num)
    except csv.Error as exc:
        raise error(f"{path}: line {rd.line_num}: cannot read as CSV ({exc}); allowed: comma-separated "
                    f"values") from None
    return rows, lines


def column_floats(path: Path, rows: list[list[str]], lines: list[int], j: int, col: str,
                  error: type[Exception]) -> np.ndarray:
    """Column j (named col) of the data rows ``rows[1:]`` as finite floats; a cell that is not one
    raises ``error`` naming the file, its line and the column."""
    vals = np.empty(len(rows) - 1)
    for i, r in enumerate(rows[1:]):
        tok = r[j].strip() if j < len(r) else ""
        try:
            vals[i] = float(tok)
        except ValueError:
            raise error(f"{path}: row {lines[i + 1]}, column {col!r}: not a number ({tok!r})") from None
        if not np.isfinite(vals[i]):
            raise error(f"{path}: row {lines[i + 1]}, column {col!r}: not a finite number ({tok!r})")
    return vals


def load_experiment(path: str | Path, columns: dict | None = None, units: dict | None = None,
                    flip_sign: list | None = None) -> tuple[pd.DataFrame, dict]:
    """Read an experiment CSV into granlab quantities.  Returns (data, metadata)."""
    path = Path(path)
    if not path.exists():
        raise ExperimentError(f"{path}: experiment file not found")
    rows, lines = read_csv_rows(path, ExperimentError, "experiment CSV")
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
        vals = column_floats(path, rows, lines, j, col, ExperimentError)
        vals *= table[unit]
        if q in flips:
            vals = -vals
        out[q] = vals
    meta = {}
    side = path.with_suffix(".yaml")
    if side.exists():
        meta = read_yaml(side, "YAML sidecar", ExperimentError, YAML_MAX_BYTES) or {}
        if not isinstance(meta, dict):
            raise ExperimentError(f"{side}: sidecar must be a YAML mapping of test conditions")
    import pandas as pd  # only where a measurement is read

    return pd.DataFrame(out), meta


BACKSTEP_FRACTION = 0.01  # monotonic tests: eps_a may fall back by at most this fraction of its range (noise)


def check_monotonic(df: pd.DataFrame, path, sign: float) -> None:
    """The measurement of a monotonic test must advance in eps_a in the test's direction (sign +1:
    compression, -1: extension).  Repeated eps_a (a logger faster than the strain) is kept: each point is
    compared where it was measured.  A fall-back by more than BACKSTEP_FRACTION of the range (an unsorted
    file, or a loading reversal) is refused, and so is a file without any strain range."""
    x = sign * df["eps_a"].to_numpy(float)
    rng = float(np.ptp(x))
    if rng <= 0:
        raise ExperimentError(f"{path}: eps_a is the same ({x[0] * sign:g}) in every row: no strain range to "
                              f"compare over; allowed: a curve advancing in eps_a")
    back = np.maximum.accumulate(x) - x
    i = int(np.argmax(back))
    if back[i] > BACKSTEP_FRACTION * rng:
        j = int(np.argmax(x[:i + 1]))
        way = "compression (eps_a increasing)" if sign > 0 else "extension (eps_a decreasing)"
        raise ExperimentError(
            f"{path}: eps_a is not in order: data row {i + 1} has eps_a = {sign * x[i]:.6g} after {sign * x[j]:.6g} "
            f"in data row {j + 1} (a step back of {back[i]:.3g}, {100 * back[i] / rng:.1f} % of the range); allowed "
            f"for a monotonic {way} test: rows in loading order, steps back of at most "
            f"{100 * BACKSTEP_FRACTION:g} % of the range (noise); repeated eps_a is kept")


def nrmse_gaps(sim: pd.DataFrame, exp: pd.DataFrame, got: dict, cyclic: bool = False) -> dict:
    """Why a measured quantity has no NRMSE (quantity -> reason), for each one the comparison left out,
    so that no NRMSE is dropped silently."""
    if cyclic:
        return {"all": "cyclic test: the curves are not single-valued in eps_a, so they are not compared"}
    out = {}
    sgn = -1.0 if exp["eps_a"].iloc[-1] < 0 else 1.0
    xs, xe = sgn * sim["eps_a"].to_numpy(float), sgn * exp["eps_a"].to_numpy(float)
    lo, hi = max(np.nanmin(xs), np.nanmin(xe)), min(np.nanmax(xs), np.nanmax(xe))
    m = (xe >= lo) & (xe <= hi)
    simulated = set(sim.columns) | ({"sigma_ratio"} if {"sigma_1_kPa", "sigma_3_kPa"} <= set(sim) else set())
    for name in ("q_kPa", "sigma_ratio", "eps_v", "e", "p_kPa", "u_kPa"):
        if name not in exp or name in got:
            continue
        if (name == "sigma_ratio" and "q_kPa" in exp) or (name == "e" and "eps_v" in exp):
            continue
        y = exp[name].to_numpy(float)
        if name not in simulated:
            out[name] = "not simulated by this test"
        elif float(np.ptp(y)) <= 0 or (m.sum() >= 2 and float(np.ptp(y[m])) <= 0):
            out[name] = f"the measured {name} is constant ({y[0]:.6g}): no range to normalise by"
        elif m.sum() < 2:
            out[name] = (f"fewer than two measured points in the common axial-strain range (simulated "
                         f"{sgn * np.nanmin(xs):.4g} to {sgn * np.nanmax(xs):.4g}, measured {sgn * np.nanmin(xe):.4g} "
                         f"to {sgn * np.nanmax(xe):.4g})")
        else:
            out[name] = "not compared (too few measured points in the compared strain range)"
    return out
