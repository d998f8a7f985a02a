"""A result folder read back, checked as strictly as a config: what ``granlab plot`` and
``granlab report`` draw from (summary.json and the CSV of each test it names).

``load_run`` refuses, with one line naming the file, the field (or the line and column) and
what is allowed, anything that is not what ``granlab run`` writes in the parts the figures and
the report read: a summary.json that is not a JSON mapping or whose entries have other types;
a test's CSV path that leaves the folder (``..``, an absolute path, a link leading outside);
a CSV that is missing, not a regular file, larger than ``granlab.reading.CSV_MAX_BYTES``, not
UTF-8 text, without data rows, without a column the figures draw, with a cell that is not a
finite number (of magnitude up to ``MAX_ABS``), or with an initial p_kPa not above 0.  Empty
cells (``granlab.io.write_csv`` writes NaN so) are read as NaN in any column but ``FILLED``.
Nothing is written here.
"""

from __future__ import annotations

import csv
import io
import json
import math
import re
from array import array
from pathlib import Path
from typing import TYPE_CHECKING, Callable, NamedTuple

import numpy as np

from .errors import GranlabError
from .reading import CSV_MAX_BYTES, read_text

if TYPE_CHECKING:
    import pandas as pd

MAX_SUMMARY_BYTES = 20_000_000  # summary.json (25 tests with their canonical config: about 0.1 MB)
MAX_ABS = 1e15  # the largest magnitude of a number in a result CSV (matplotlib's axes overflow near 1e308)
ABS_TEXT = "1e15"
REQUIRED = ("eps_a", "p_kPa", "q_kPa")  # present, a number in every row: what every figure is drawn against
DRAWN = ("eps_v", "sigma_1_kPa", "sigma_2_kPa", "sigma_3_kPa", "e")  # present (cells may be empty)
FILLED = REQUIRED + ("u_kPa",)  # a number in every row where present (r_u of a cyclic test is u over its first u)
NAME = re.compile(r"^[A-Za-z0-9_.\-]{1,100}$")  # a test name, as granlab.config's TestConfig.name
NUMBERS = ("run_time_s", "increments", "cutbacks", "peak_q_kPa", "eps_a_at_peak", "final_eps_a", "final_q_kPa",
           "final_p_kPa", "final_eta", "final_e", "final_eps_v", "final_u_kPa", "cycles_started")
SUMMARY = "the summary.json granlab run writes"


class ResultError(GranlabError, ValueError):
    """A result folder that is not one ``granlab run`` writes; ``str(err)`` is one line."""


# ------------------------------------------------------------------ JSON values
def _show(v) -> str:
    """A JSON value as a message shows it (short)."""
    if v is None:
        return "null"
    if isinstance(v, dict):
        return "a mapping"
    if isinstance(v, list):
        return "a list"
    if isinstance(v, bool):
        return f"a boolean ({str(v).lower()})"
    r = repr(v)
    return ("text " if isinstance(v, str) else "") + (r if len(r) <= 40 else r[:37] + "...")


def _finite(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


class Rule(NamedTuple):
    """What a JSON value may be: ok(value), in words; null: also null; each: the rule of each
    element of a list or each value of a mapping."""

    ok: Callable
    what: str
    null: bool = False
    each: "Rule | None" = None


TEXT = Rule(lambda v: isinstance(v, str), "text")
NUMBER = Rule(_finite, "a finite number")
POSITIVE = Rule(lambda v: _finite(v) and v > 0, "a finite number above 0")
MAPPING = Rule(lambda v: isinstance(v, dict), "a mapping")


def _list_of(r: Rule) -> Rule:
    return Rule(lambda v: isinstance(v, list), f"a list, each {r.what}", each=r)


def _mapping_of(r: Rule) -> Rule:
    return Rule(lambda v: isinstance(v, dict), f"a mapping, each value {r.what}", each=r)


def _null(r: Rule) -> Rule:
    return r._replace(null=True, what=f"null, or {r.what}")


def _want(f: Path, where: str, v, rule: Rule) -> None:
    """ResultError naming f and where unless v satisfies rule (and its elements their rule)."""
    if v is None and rule.null:
        return
    if not rule.ok(v):
        raise ResultError(f"{f}: {where}: got {_show(v)}; allowed: {rule.what}")
    if rule.each is not None:
        items = v.items() if isinstance(v, dict) else enumerate(v)
        for k, x in items:
            _want(f, f"{where}.{k}" if isinstance(v, dict) else f"{where}[{k}]", x, rule.each)


def _check(f: Path, where: str, d: dict, rules: dict) -> None:
    """Each key of ``rules`` that ``d`` holds satisfies its rule (absent keys are fine)."""
    for key, rule in rules.items():
        if key in d:
            _want(f, where + key, d[key], rule)


def _check_summary(f: Path, s) -> None:
    """The types of the parts of summary.json that the figures and the report read."""
    if not isinstance(s, dict):
        raise ResultError(f"{f}: got {_show(s)} at the top; allowed: a mapping ({SUMMARY})")
    if "tests" not in s:
        raise ResultError(f"{f}: no 'tests'; allowed: {SUMMARY}, with a list of the tests run")
    if not isinstance(s["tests"], list) or not s["tests"]:
        raise ResultError(f"{f}: tests: got {_show(s['tests'])}{' (empty)' if s['tests'] == [] else ''}; "
                          f"allowed: a list of at least one test, each a mapping with name and csv")
    _check(f, "", s, {"config": MAPPING, "units": _null(MAPPING), "references": _list_of(TEXT),
                      "convention": TEXT})
    seen = {}
    for i, t in enumerate(s["tests"]):
        where = f"tests[{i}]"
        if not isinstance(t, dict):
            raise ResultError(f"{f}: {where}: got {_show(t)}; allowed: a mapping with name and csv")
        for key in ("name", "csv"):
            if key not in t:
                raise ResultError(f"{f}: {where}: no {key!r}; allowed: a mapping with name (the test's name) and "
                                  f"csv (its CSV file in the result folder)")
        name = t["name"]
        if not isinstance(name, str) or not NAME.match(name):
            raise ResultError(f"{f}: {where}.name: got {_show(name)}; allowed: a test name (letters, digits, "
                              f"_ . -; 1 to 100 characters)")
        if name in seen:
            raise ResultError(f"{f}: {where}.name: {name!r} is also tests[{seen[name]}].name; allowed: a name "
                              f"per test")
        seen[name] = i
        _check(f, where + ".", t, {"csv": TEXT, "status": TEXT, "reason": _null(TEXT), "experiment": _null(TEXT),
                                   "nrmse": _null(_mapping_of(_null(NUMBER))), "experiment_mapping": _null(MAPPING),
                                   "notes": _list_of(TEXT)} | {k: _null(NUMBER) for k in NUMBERS})
        _check(f, where + ".experiment_mapping.", t.get("experiment_mapping") or {},
               {"columns": _null(_mapping_of(TEXT)), "units": _null(_mapping_of(TEXT)),
                "flip_sign": _null(_list_of(TEXT))})
    cfg = s.get("config") or {}
    _check(f, "config.", cfg, {"title": _null(TEXT), "sand": MAPPING, "fabric": _null(MAPPING),
                               "numerics": _null(MAPPING), "tests": _null(_list_of(MAPPING))})
    for i, t in enumerate(cfg.get("tests") or []):
        _check(f, f"config.tests[{i}].", t, {"steps": _null(_list_of(MAPPING))})
        for j, st in enumerate(t.get("steps") or []):
            _check(f, f"config.tests[{i}].steps[{j}].", st,
                   {k: _null(TEXT) for k in ("kind", "drainage", "direction", "control")}
                   | {k: _null(POSITIVE) for k in ("amplitude_q_kPa", "amplitude_eps_a")})
    sand = cfg.get("sand") or {}
    _check(f, "config.sand.", sand, {"parameters": _null(MAPPING), "name": TEXT, "source": _null(TEXT)})
    par = sand.get("parameters") or {}
    if par:  # the critical state line of the e-log p' figure
        for key in ("e_ref", "lambda", "xi"):
            if key not in par:
                raise ResultError(f"{f}: config.sand.parameters: no {key!r}; allowed: the sand's constants "
                                  f"(e_ref, lambda, xi, ...)")
        _check(f, "config.sand.parameters.", par, {"e_ref": NUMBER, "lambda": NUMBER, "xi": NUMBER,
                                                   "p_ref_kPa": POSITIVE})


# ------------------------------------------------------------------ files
def _csv_path(root: Path, f: Path, i: int, csv_name: str) -> Path:
    """The path of tests[i].csv, refused where it leaves the result folder (also through a link)."""
    where = f"{f}: tests[{i}].csv"
    allowed = f"allowed: a CSV file inside the result folder {root}"
    if not csv_name or "\x00" in csv_name:
        raise ResultError(f"{where}: got {_show(csv_name)}; {allowed}")
    p = root / csv_name
    try:
        inside = p.resolve().is_relative_to(root.resolve())
    except (OSError, RuntimeError) as exc:  # a loop of links
        raise ResultError(f"{where}: {_show(csv_name)} cannot be followed ({exc}); {allowed}") from None
    if Path(csv_name).is_absolute() or ".." in Path(csv_name).parts or not inside:
        raise ResultError(f"{where}: {_show(csv_name)} leads outside the result folder; {allowed}")
    if not csv_name.endswith(".csv"):
        raise ResultError(f"{where}: got {_show(csv_name)}; {allowed} (a name ending in .csv)")
    return p


def _cell_error(p: Path, line: int, row: int, col: str, tok: str, why: str) -> ResultError:
    """The one line on a cell that is not a number (tok: the cell; why: what is wrong with it)."""
    return ResultError(f"{p}: line {line} (data row {row}), column {col}: {_show(tok) if tok else 'an empty cell'} "
                       f"{why}; allowed: a finite number up to {ABS_TEXT} in magnitude (an empty cell, no value, "
                       f"in any column but {', '.join(FILLED)})")


def read_result_csv(p: Path) -> pd.DataFrame:
    """A test's CSV as written by granlab.io.write_csv: '#' comment lines, a header, rows of numbers
    (an empty cell is NaN); columns of whole numbers become integers (as pandas reads them)."""
    text = read_text(p, "result CSV", CSV_MAX_BYTES, ResultError)
    reader = csv.reader(io.StringIO(text, newline=""))
    header, cols, whole = None, [], []
    try:
        for r in reader:
            if not r or (len(r) == 1 and not r[0].strip()) or r[0].lstrip().startswith("#"):
                continue  # a blank line or a comment
            if header is None:
                header = [h.strip() for h in r]
                _check_header(p, reader.line_num, header)
                cols = [array("d") for _ in header]
                whole = [True] * len(header)
                filled = [h in FILLED for h in header]
                j_p = header.index("p_kPa")
                continue
            if len(r) != len(header):
                raise ResultError(f"{p}: line {reader.line_num}: {len(r)} cells; allowed: {len(header)}, one per "
                                  f"column of the header")
            row, line = len(cols[0]) + 1, reader.line_num
            for j, tok in enumerate(r):
                tok = tok.strip()
                if not tok:
                    if filled[j]:
                        raise _cell_error(p, line, row, header[j], tok, "(no value)")
                    cols[j].append(math.nan)
                    whole[j] = False
                    continue
                try:
                    v = float(tok)
                except ValueError:
                    raise _cell_error(p, line, row, header[j], tok, "is not a number") from None
                if not abs(v) <= MAX_ABS:
                    why = "is not a finite number" if not math.isfinite(v) else f"is beyond ±{ABS_TEXT}"
                    raise _cell_error(p, line, row, header[j], tok, why)
                if j == j_p and row == 1 and not v > 0:
                    raise ResultError(f"{p}: line {line} (data row 1, the initial state), column p_kPa: "
                                      f"got {tok}; allowed: above 0 kPa")
                cols[j].append(v)
                whole[j] = whole[j] and v.is_integer() and tok.lstrip("+-").isdigit()
    except csv.Error as exc:
        raise ResultError(f"{p}: line {reader.line_num}: not CSV ({exc}); allowed: the CSV granlab run "
                          f"writes") from None
    if header is None:
        raise ResultError(f"{p}: no header line; allowed: a header and rows of numbers, as granlab run writes")
    if not len(cols[0]):
        raise ResultError(f"{p}: no data rows after the header; allowed: at least one row of numbers")
    import pandas as pd  # only for a table that passed (a refusal stays well within a second)

    return pd.DataFrame({h: np.asarray(c, dtype=np.int64 if w else float) for h, c, w in zip(header, cols, whole)})


def _check_header(p: Path, line: int, header: list[str]) -> None:
    """Names unique and not empty; REQUIRED and DRAWN among them."""
    for j, h in enumerate(header):
        if not h or h in header[:j]:
            what = "empty" if not h else f"{h!r} again"
            raise ResultError(f"{p}: line {line}: header cell {j + 1} is {what}; allowed: a name per column, "
                              f"each once")
    missing = [c for c in REQUIRED + DRAWN if c not in header]
    if missing:
        raise ResultError(f"{p}: line {line}: no column {', '.join(missing)}; allowed: a header with "
                          f"{', '.join(REQUIRED + DRAWN)} (the columns granlab run writes for every test)")


# ------------------------------------------------------------------ the folder
def check_folder(result_dir: str | Path) -> Path:
    """The path of summary.json; ResultError unless result_dir is a folder holding one."""
    result_dir = Path(result_dir)
    if not result_dir.is_dir():
        what = "not a folder" if result_dir.exists() else "no such folder"
        raise ResultError(f"{result_dir}: {what}; allowed: a folder written by granlab run")
    f = result_dir / "summary.json"
    if not f.exists() and not f.is_symlink():
        raise ResultError(f"{result_dir}: no summary.json (not a folder written by granlab run); allowed: a "
                          f"folder written by granlab run")
    return f


def load_run(result_dir: str | Path) -> tuple[dict, dict[str, pd.DataFrame]]:
    """(summary.json as a dict, test name -> its CSV as a DataFrame) of a folder written by granlab
    run, every part checked (see the module's docstring; files are read by granlab.reading);
    ResultError with one line otherwise."""
    root = Path(result_dir)
    f = check_folder(root)
    text = read_text(f, "summary.json", MAX_SUMMARY_BYTES, ResultError)
    try:
        summary = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ResultError(f"{f}: not JSON: {exc.msg} at line {exc.lineno}, column {exc.colno}; allowed: "
                          f"{SUMMARY}") from None
    except (ValueError, RecursionError) as exc:
        raise ResultError(f"{f}: not JSON ({str(exc)[:100]}); allowed: {SUMMARY}") from None
    _check_summary(f, summary)
    data = {}
    for i, t in enumerate(summary["tests"]):
        p = _csv_path(root, f, i, t["csv"])
        if not p.exists():
            raise ResultError(f"{p}: no such file (named by {f}: tests[{i}].csv, of test {t['name']}); allowed: "
                              f"the CSV granlab run wrote for the test")
        data[t["name"]] = read_result_csv(p)
    from .plot import test_group  # last: matplotlib is imported only for a folder that passed the rest

    for t in summary["tests"]:
        if test_group(summary, t["name"], data[t["name"]]).startswith("undrained") and "u_kPa" not in data[t["name"]]:
            raise ResultError(f"{root / t['csv']}: no column u_kPa (the excess pore pressure of the undrained test "
                              f"{t['name']}); allowed: the columns granlab run writes for an undrained test")
    return summary, data
