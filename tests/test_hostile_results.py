"""A result folder that is not what granlab run writes, one case per row, for ``granlab plot`` and
``granlab report``: each is refused before anything is drawn, with one line naming the file, the
field (or line and column) and what is allowed, exit 2, no traceback, and nothing new in the
folder (plot's figures folder is not left behind).

Each case edits a copy of one real run (the BASE config of tests/test_bad_input.py: 21
directions, drained compression to 2 %).  Before granlab.results, every CSV case here ended in a
KeyError or ValueError traceback (exit 1; plot left an empty figures folder), and a summary.json
naming ``../../../etc/passwd`` (or an absolute path, or a link leading outside) as a test's CSV
had that file read as one.  Wall-time bounds are hang guards only (the machines are shared).
"""

from __future__ import annotations

import json
import os
import random
import shutil
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import pandas as pd
import pytest
from typer.testing import CliRunner

from granlab.cli import app

from .test_bad_input import BASE  # the catalogue's config: 21 directions, drained compression to 2 %

WALL_S = 30.0


@pytest.fixture(scope="module")
def valid_run(tmp_path_factory) -> Path:
    """The folder of one real run of BASE."""
    base = tmp_path_factory.mktemp("hostile_results")
    (base / "base.yaml").write_text(BASE)
    res = CliRunner().invoke(app, ["run", str(base / "base.yaml"), "--out", str(base / "run")])
    assert res.exit_code == 0, res.output
    assert sorted(p.name for p in (base / "run").iterdir()) == ["summary.json", "t1.csv"]
    return base / "run"


# ------------------------------------------------------------------ edits of a copy of the run
def _csv(d: Path, edit: Callable[[list[str], list[list[str]]], tuple[list[str], list[list[str]]]]) -> None:
    """Rewrite d/t1.csv: edit(header, rows) -> (header, rows); the comment lines are kept."""
    lines = (d / "t1.csv").read_text().splitlines()
    comments = [ln for ln in lines if ln.startswith("#")]
    header, *rows = [ln.split(",") for ln in lines if not ln.startswith("#")]
    header, rows = edit(header, rows)
    (d / "t1.csv").write_text("\n".join(comments + [",".join(r) for r in [header] + rows]) + "\n")


def cell(column: str, row: int, value: str):
    """An edit setting the cell of column in data row ``row`` (from 1)."""
    def edit(h, rows):
        rows[row - 1][h.index(column)] = value
        return h, rows
    return lambda d: _csv(d, edit)


def drop(column: str):
    def edit(h, rows):
        j = h.index(column)
        return h[:j] + h[j + 1:], [r[:j] + r[j + 1:] for r in rows]
    return lambda d: _csv(d, edit)


def summary(change: Callable[[dict], object]):
    """An edit of summary.json: change(s) alters s in place or returns what replaces it."""
    def edit(d):
        s = json.loads((d / "summary.json").read_text())
        new = change(s)
        (d / "summary.json").write_text(json.dumps(s if new is None else new))
    return edit


def entry(**kw):
    """Set (value) or remove (None) keys of tests[0] of summary.json."""
    def change(s):
        for k, v in kw.items():
            if v is None:
                s["tests"][0].pop(k)
            else:
                s["tests"][0][k] = v
    return summary(change)


def _header_only(d):
    _csv(d, lambda h, rows: (h, []))


def _random_bytes(d):
    (d / "t1.csv").write_bytes(random.Random(0).randbytes(4096))


def _folder(d):
    (d / "t1.csv").unlink()
    (d / "t1.csv").mkdir()


def _link_outside(d):
    outside = d.parent / "elsewhere.csv"  # a valid CSV, but outside the result folder
    shutil.copy(d / "t1.csv", outside)
    (d / "t1.csv").unlink()
    (d / "t1.csv").symlink_to(outside)


def _link_loop(d):
    (d / "t1.csv").unlink()
    (d / "t1.csv").symlink_to("t1.csv")


def _fifo(d):
    (d / "t1.csv").unlink()
    os.mkfifo(d / "t1.csv")


def _undrained(s):
    s["config"]["tests"][0]["steps"][0]["drainage"] = "undrained"


def _json_nan(d):
    f = d / "summary.json"
    f.write_text(f.read_text().replace('"cutbacks": 0', '"cutbacks": NaN', 1))


@dataclass
class Case:
    edit: Callable[[Path], None]
    file: str  # the line starts with RESULT_DIR/file
    needles: list[str]  # each in the line ({dir}: the result folder)


ALLOWED_CELL = "allowed: a finite number"
REFUSED = {
    # the test's CSV
    "header_only": Case(_header_only, "t1.csv", ["no data rows", "allowed: at least one row of numbers"]),
    "no_q_column": Case(drop("q_kPa"), "t1.csv", ["no column q_kPa", "allowed: a header with eps_a, p_kPa, q_kPa"]),
    "no_eps_a_column": Case(drop("eps_a"), "t1.csv", ["no column eps_a", "allowed: a header with eps_a"]),
    "no_p_column": Case(drop("p_kPa"), "t1.csv", ["no column p_kPa", "allowed: a header with"]),
    "abc_in_q": Case(cell("q_kPa", 3, "abc"), "t1.csv",
                     ["line 6 (data row 3), column q_kPa", "'abc' is not a number", ALLOWED_CELL]),
    "random_bytes": Case(_random_bytes, "t1.csv", ["not UTF-8 text", "allowed: a UTF-8 text file"]),
    "nan_text_in_e": Case(cell("e", 2, "nan"), "t1.csv",
                          ["data row 2), column e", "'nan' is not a finite number", ALLOWED_CELL]),
    "inf_text_in_eta": Case(cell("eta", 4, "inf"), "t1.csv",
                            ["data row 4), column eta", "'inf' is not a finite number", ALLOWED_CELL]),
    "empty_q": Case(cell("q_kPa", 5, ""), "t1.csv",
                    ["data row 5), column q_kPa", "an empty cell", "in any column but eps_a, p_kPa, q_kPa"]),
    "1e308_in_q": Case(cell("q_kPa", 5, "1e308"), "t1.csv",
                       ["column q_kPa", "beyond ±1e15", "up to 1e15 in magnitude"]),
    "initial_p_zero": Case(cell("p_kPa", 1, "0"), "t1.csv",
                           ["data row 1, the initial state), column p_kPa", "got 0", "allowed: above 0 kPa"]),
    "short_row": Case(lambda d: _csv(d, lambda h, rows: (h, rows[:3] + [rows[3][:5]] + rows[4:])), "t1.csv",
                      ["line 7: 5 cells", "allowed: 14, one per column of the header"]),
    "csv_missing": Case(lambda d: (d / "t1.csv").unlink(), "t1.csv",
                        ["no such file", "summary.json: tests[0].csv", "allowed: the CSV granlab run wrote"]),
    "csv_is_a_folder": Case(_folder, "t1.csv", ["is a folder", "allowed: a regular file"]),
    "csv_is_a_fifo": Case(_fifo, "t1.csv", ["is a named pipe", "allowed: a regular file"]),
    # summary.json
    "summary_not_json": Case(lambda d: (d / "summary.json").write_text("{not json"), "summary.json",
                             ["not JSON", "line 1, column 2", "allowed: the summary.json granlab run writes"]),
    "summary_not_a_mapping": Case(summary(lambda s: [1, 2]), "summary.json",
                                  ["got a list at the top", "allowed: a mapping"]),
    "tests_not_a_list": Case(summary(lambda s: {**s, "tests": "t1.csv"}), "summary.json",
                             ["tests: got text 't1.csv'", "allowed: a list of at least one test"]),
    "tests_empty": Case(summary(lambda s: {**s, "tests": []}), "summary.json",
                        ["tests: got a list (empty)", "allowed: a list of at least one test"]),
    "entry_without_csv": Case(entry(csv=None), "summary.json",
                              ["tests[0]: no 'csv'", "allowed: a mapping with name"]),
    "entry_without_name": Case(entry(name=None), "summary.json",
                               ["tests[0]: no 'name'", "allowed: a mapping with name"]),
    "entry_not_a_mapping": Case(summary(lambda s: {**s, "tests": ["t1.csv"]}), "summary.json",
                                ["tests[0]: got text 't1.csv'", "allowed: a mapping with name and csv"]),
    "csv_dotdot_passwd": Case(entry(csv="../../../etc/passwd"), "summary.json",
                              ["tests[0].csv", "'../../../etc/passwd' leads outside the result folder",
                               "allowed: a CSV file inside the result folder"]),
    "csv_absolute": Case(entry(csv="/etc/passwd"), "summary.json",
                         ["tests[0].csv", "'/etc/passwd' leads outside", "allowed: a CSV file inside"]),
    "csv_link_outside": Case(_link_outside, "summary.json",
                             ["tests[0].csv", "'t1.csv' leads outside", "allowed: a CSV file inside"]),
    "csv_link_loop": Case(_link_loop, "summary.json", ["tests[0].csv", "cannot be followed",
                                                      "allowed: a CSV file inside"]),
    "csv_not_text": Case(entry(csv=7), "summary.json", ["tests[0].csv: got 7", "allowed: text"]),
    "name_not_a_test_name": Case(entry(name="$t1"), "summary.json",
                                 ["tests[0].name: got text '$t1'", "allowed: a test name"]),
    "nrmse_text": Case(entry(nrmse={"q_kPa": "low"}), "summary.json",
                       ["tests[0].nrmse.q_kPa: got text 'low'", "allowed: null, or a finite number"]),
    "nan_in_summary": Case(_json_nan, "summary.json",
                           ["tests[0].cutbacks: got nan", "allowed: null, or a finite number"]),
    "config_null": Case(summary(lambda s: {**s, "config": None}), "summary.json",
                        ["config: got null", "allowed: a mapping"]),
    "undrained_without_u": Case(summary(_undrained), "t1.csv",
                                ["no column u_kPa", "undrained test t1", "allowed: the columns granlab run writes"]),
}


def _tree(root: Path) -> list[str]:
    return sorted(str(p.relative_to(root)) for p in root.rglob("*"))


@pytest.fixture
def runner():
    return CliRunner()


@pytest.mark.parametrize("command", ["plot", "plot --out", "report"])
@pytest.mark.parametrize("name", list(REFUSED), ids=list(REFUSED))
def test_refused_before_anything_is_drawn(name, command, valid_run, tmp_path, runner):
    """plot --out: into new folders (new/figures), which are taken away again."""
    case = REFUSED[name]
    if case.edit is _fifo and not hasattr(os, "mkfifo"):
        pytest.skip("no named pipes here")
    d = tmp_path / "run"
    shutil.copytree(valid_run, d)
    case.edit(d)
    before = _tree(tmp_path)

    t0 = time.perf_counter()
    out = ["--out", str(tmp_path / "new" / "figures")] if command == "plot --out" else []
    res = runner.invoke(app, [command.split()[0], str(d)] + out)
    wall = time.perf_counter() - t0

    assert res.exit_code == 2, res.output
    assert res.exception is None or isinstance(res.exception, SystemExit), repr(res.exception)
    assert "Traceback" not in res.output and res.stdout == ""
    [line] = res.stderr.rstrip("\n").split("\n")
    assert line.startswith(str(d / case.file) + ":"), line
    for needle in case.needles:
        assert needle.replace("{dir}", str(d)) in line, f"{needle!r} not in {line!r}"
    assert _tree(tmp_path) == before  # nothing new: no figures folder, no report.html
    assert wall < WALL_S


@pytest.mark.parametrize("command", ["plot", "report"])
def test_a_valid_folder_still_plots_and_reports(command, valid_run, tmp_path, runner):
    """The run as written, and with an empty cell in a column that may be empty (b, A_prime, eta
    where p = 0: granlab.io.write_csv writes NaN as an empty cell)."""
    d = tmp_path / "run"
    shutil.copytree(valid_run, d)
    cell("eta", 2, "")(d)
    res = runner.invoke(app, [command, str(d)])
    assert res.exit_code == 0, res.output
    made = d / ("figures/q_eps_a.png" if command == "plot" else "report.html")
    assert made.is_file() and made.stat().st_size > 1000


def test_loaded_csv_equals_what_pandas_reads(valid_run):
    """load_run gives plot and report the same table pandas read before (values and dtypes: the
    whole-number columns step and iterations stay integers), and an empty cell as NaN."""
    from granlab.results import load_run

    summary_, data = load_run(valid_run)
    assert [t["name"] for t in summary_["tests"]] == ["t1"]
    ref = pd.read_csv(valid_run / "t1.csv", comment="#")
    pd.testing.assert_frame_equal(data["t1"], ref)
    assert data["t1"]["step"].dtype.kind == "i"
