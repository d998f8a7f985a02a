"""Hostile values that used to run: void ratios no sand has, an unreachable solver tolerance, and the
empty cells of the CSVs.

- An initial e0 outside the sand's e_min, e_max widened by 0.2 (e_max - e_min) on each side (relative
  densities -20 % to 120 %), or, for a sand that states neither, below 0.35 (about the densest packing
  of equal spheres), is refused up front: exit 2, one line naming the file, tests[i].initial.e0 and the
  allowed range, no traceback, no numpy warning (e0 = 5e-324 used to overflow (e_c/e0)^n_b in the
  check of the initial stress ratio), nothing written.  Before this check, e0 = 0.30, 0.10, 0.01 and
  5e-324 ran on Hostun sand and exited 0 (at 0.01: q peaked at 13 479 kPa and e ended at 0.0012).
- equilibrium_tol (and contact_tol) below 1e-14 are refused on their own field: 1e-300 used to be
  blamed on tests[0].initial ("the model cannot start"), as round-off cannot meet it.
- The CSVs of the cheap bundled configs hold empty (NaN) cells only where the README's Outputs
  section says they are undefined by design: b at an isotropic stress, A_prime where the fabric F
  or the stress deviator s is zero.
"""

from __future__ import annotations

import csv
import math
import re
import subprocess
import sys
import warnings
from pathlib import Path

import pytest

from granlab.cli import app

REPO = Path(__file__).resolve().parents[1]
HOSTUN = "sand: hostun"  # states no e_min, e_max
TOYOURA = "sand: toyoura_calibrated_m_kr_over_fn_reversal"  # e_min = 0.597, e_max = 0.977 (its YAML names the source)
BASE = """title: hostile case
{sand}
numerics: {{rule: bazant_oh_21{numerics}}}
tests:
  - name: t1
    initial: {{p_kPa: 100, e0: {e0}}}
    steps:
      - {{kind: triaxial, drainage: drained, direction: compression, until: {{eps_a: 0.02}}}}
"""
UNSTATED = "allowed: [0.35, 1.660) (Hostun sand: no e_min, e_max stated"
# Toyoura: 0.597 - 0.2 (0.977 - 0.597) = 0.521, 0.977 + 0.076 = 1.053
STATED = "allowed: [0.521, 1.053] (Toyoura sand"


def config(tmp_path: Path, e0="0.60", sand=HOSTUN, numerics="") -> Path:
    path = tmp_path / "case.yaml"
    path.write_text(BASE.format(sand=sand, e0=e0, numerics=numerics))
    return path


def invoke(runner, args):
    """The command in process; the warnings it raises, every one recorded (none shown)."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        res = runner.invoke(app, [str(a) for a in args])
    return res, [str(w.message) for w in caught]


def assert_refused(runner, tmp_path, cfg: Path, needles: list[str], absent: tuple[str, ...] = ()):
    """check and run: exit 2, one line starting with the file and holding every needle, no traceback,
    no warning, nothing written."""
    before = sorted(p.name for p in tmp_path.iterdir())
    out = tmp_path / "out"
    for cmd in (["check", cfg], ["run", cfg, "--out", out]):
        res, caught = invoke(runner, cmd)
        assert res.exit_code == 2, (cmd[0], res.output)
        assert caught == [], caught
        assert "Traceback" not in res.output and "Warning" not in res.output, res.output
        assert res.stdout == ""
        [line] = res.stderr.rstrip("\n").split("\n")
        assert line.startswith(str(cfg)), line
        for needle in needles:
            assert needle in line, f"{needle!r} not in {line!r}"
        for word in absent:
            assert word not in line, line
        assert not out.exists()
        assert sorted(p.name for p in tmp_path.iterdir()) == before


@pytest.fixture(autouse=True)
def _cwd_in_tmp(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)


# ------------------------------------------------------------------ void ratios no sand has
@pytest.mark.parametrize("e0,shown", [("0.30", "0.3"), ("0.10", "0.1"), ("0.01", "0.01"),
                                      ("5e-324", "4.94066e-324")])
def test_e0_below_any_uniform_sand_is_refused_without_e_min(e0, shown, runner, tmp_path):
    assert_refused(runner, tmp_path, config(tmp_path, e0),
                   ["tests[0].initial.e0", f"e0 = {shown} is below 0.35", UNSTATED, "densest packing of equal spheres",
                    "state the sand's e_min and e_max"])


@pytest.mark.parametrize("e0,shown", [("0.30", "0.3"), ("0.10", "0.1"), ("0.01", "0.01"),
                                      ("5e-324", "4.94066e-324"), ("0.50", "0.5")])
def test_e0_below_the_sands_e_min_by_more_than_the_margin_is_refused(e0, shown, runner, tmp_path):
    """0.50 would pass the broad bound: the Toyoura sand's own e_min refuses it."""
    assert_refused(runner, tmp_path, config(tmp_path, e0, TOYOURA),
                   ["tests[0].initial.e0", f"e0 = {shown} is below 0.521", STATED,
                    "e_min = 0.597, e_max = 0.977", "relative densities -20 % to 120 %"])


def test_e0_above_the_sands_e_max_by_more_than_the_margin_is_refused(runner, tmp_path):
    """1.2 is below c0/c1 = 1.66 (the coordination bound): only e_max refuses it."""
    assert_refused(runner, tmp_path, config(tmp_path, "1.2", TOYOURA),
                   ["tests[0].initial.e0", "e0 = 1.2 is above 1.053", STATED])


@pytest.mark.parametrize("sand,e0", [
    (TOYOURA, "0.58"),   # D_r = 104 %: denser than e_min, as a consolidated sample can be
    (TOYOURA, "0.996"),  # D_r = -5 %: the measured VI_TMD6 (configs/toyoura_drained.yaml)
    (TOYOURA, "0.53"),   # D_r = 118 %, within the margin
    (HOSTUN, "0.35"),    # the robustness sweep's clipped e0
    (HOSTUN, "0.502"),   # configs/hostun_drained.yaml, the paper's densest
], ids=["toyoura_dr104", "toyoura_dr-5", "toyoura_dr118", "hostun_0.35", "hostun_0.502"])
def test_dense_but_legitimate_e0_is_accepted(sand, e0, runner, tmp_path):
    res, caught = invoke(runner, ["check", config(tmp_path, e0, sand)])
    assert res.exit_code == 0 and ": OK" in res.stdout, res.output
    assert caught == []


def test_tiny_e0_leaks_no_warning_from_the_command_line(tmp_path):
    """The reported case as a user runs it: a fresh interpreter shows numpy's RuntimeWarning if one
    is raised (in process, the first one at a line would hide the others)."""
    cfg = config(tmp_path, "5e-324")
    res = subprocess.run([sys.executable, "-m", "granlab.cli", "check", str(cfg)], capture_output=True,
                         text=True, timeout=60, cwd=tmp_path)
    assert res.returncode == 2, res.stderr
    assert res.stdout == ""
    [line] = res.stderr.splitlines()
    assert "tests[0].initial.e0" in line and "RuntimeWarning" not in res.stderr


@pytest.mark.parametrize("sand_lines,needles", [
    ("e_min: 0.6", ["sand: give both e_min and e_max or neither"]),
    ("e_min: 0.9\n  e_max: 0.6", ["sand: e_min = 0.9 is not below e_max = 0.6", "allowed: e_min < e_max"]),
    ("e_min: 0\n  e_max: 0.9", ["sand.e_min", "range (0, 5]"]),
], ids=["e_min_alone", "e_min_above_e_max", "e_min_zero"])
def test_index_void_ratios_of_an_inline_sand_are_checked(sand_lines, needles, runner, tmp_path):
    hostun = (REPO / "configs" / "sands" / "hostun.yaml").read_text()
    body = "\n".join("  " + ln for ln in hostun.splitlines() if ln and not ln.startswith("#"))
    sand = f"sand:\n{body}\n  {sand_lines}"
    assert_refused(runner, tmp_path, config(tmp_path, "0.60", sand), needles)


# ------------------------------------------------------------------ tolerances round-off cannot meet
@pytest.mark.parametrize("key,top", [("equilibrium_tol", "0.001"), ("contact_tol", "1e-06")])
def test_tolerance_below_round_off_is_blamed_on_its_field(key, top, runner, tmp_path):
    """1e-300 used to reach the model: 'tests[0].initial: the model cannot start' (equilibrium_tol)
    or a step that stopped after 12 cut-backs (contact_tol)."""
    assert_refused(runner, tmp_path, config(tmp_path, numerics=f", {key}: 1.0e-300"),
                   [f"numerics.{key}: 1e-300 is below 1e-14", f"allowed: [1e-14, {top}]"], absent=("tests[0]",))


def test_tolerance_at_its_bound_runs(runner, tmp_path):
    cfg = config(tmp_path, numerics=", equilibrium_tol: 1.0e-14, contact_tol: 1.0e-14")
    res, caught = invoke(runner, ["run", cfg, "--out", tmp_path / "out"])
    assert res.exit_code == 0, res.output
    assert caught == []


# ------------------------------------------------------------------ empty cells of the CSVs
def _empty_by_design(col: str, row: dict) -> bool:
    """Whether a cell's quantity is undefined in its row (README, Outputs): b = (s2 - s3)/(s1 - s3) at
    s1 = s3; A' = n^F:n^S where F (magnitude a_c) or s (q/p) is zero."""
    f = {k: float(v) for k, v in row.items() if v not in ("", None) and re.fullmatch(r"[-+0-9.eE]+", v)}
    if col == "b":
        return abs(f["sigma_1_kPa"] - f["sigma_3_kPa"]) <= 1e-9 * max(f["p_kPa"], 1.0)
    if col == "A_prime":
        return abs(f["a_c"]) <= 1e-10 or f["qp"] <= 1e-10
    return False


def test_readme_names_the_columns_that_may_be_empty():
    text = (REPO / "README.md").read_text()
    sentence = text[text.index("A cell is empty (NaN) only where"):][:600]
    for col in ("`b`", "`A_prime`"):
        assert col in sentence, sentence


CHEAP = ["quickstart", "true_triaxial_b_series", "cyclic_undrained",
         pytest.param("anisotropy_example", marks=pytest.mark.slow),  # 6 s with its figures
         pytest.param("hostun_drained", marks=pytest.mark.slow)]


@pytest.mark.parametrize("name", CHEAP)
def test_bundled_csvs_are_empty_only_where_undefined(name, runner, tmp_path):
    out = tmp_path / "out"
    res, _ = invoke(runner, ["run", REPO / "configs" / f"{name}.yaml", "--out", out])
    assert res.exit_code == 0, res.output
    csvs = sorted(out.glob("*.csv"))
    assert csvs
    for path in csvs:
        rows = list(csv.DictReader(ln for ln in path.read_text().splitlines() if not ln.startswith("#")))
        assert rows
        for k, row in enumerate(rows):
            for col, v in row.items():
                empty = v == "" or (v.lower() == "nan")
                assert empty == _empty_by_design(col, row), (path.name, k, col, v)
                if not empty and col != "step":
                    assert math.isfinite(float(v)), (path.name, k, col, v)
