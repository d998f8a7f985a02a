"""Hostile command-line options, one case per row: each is refused where it is typed, before any
config runs or any folder is made: exit 2, one line naming the option and what it allows, no
traceback, nothing written.  Then a small valid study, to show the checks let a good one through.

Commands run in process (typer's CliRunner) in pytest's tmp_path, which is also the working
directory.  Before these checks, ``convergence --repeats 0`` ended in a StatisticsError traceback
and left an empty folder, ``--repeats 1000000`` ran on, ``--target nan`` and ``--target -1`` exited
0, ``--d-eps 0`` was reported as ``<config>: numerics.d_eps`` once the study had started, and an
``--out`` that cannot be made ended in a traceback from mkdir.
"""

from __future__ import annotations

import os
import time
from pathlib import Path

import pandas as pd
import pytest

from granlab.cli import app

from .test_bad_input import BASE as BAD_INPUT_BASE

WALL_S = 30.0  # a hang guard only: each refusal comes before anything runs

BASE = BAD_INPUT_BASE.replace("eps_a: 0.02}", "eps_a: 0.002}")  # the catalogue's config, to 0.2 %
D_EPS = "(0, 0.05] [-] (the range of numerics.d_eps)"
RULES = "allowed: bazant_oh_21|33|37 or lebedev_<order>"

# option values -> what the one line must hold (the option, and what it allows)
REFUSED = {
    "repeats_0": (["--repeats", "0"], ["--repeats: 0", "allowed: 1 to 20"]),
    "repeats_negative": (["--repeats", "-1"], ["--repeats: -1", "allowed: 1 to 20"]),
    "repeats_1e6": (["--repeats", "1000000"], ["--repeats: 1000000", "allowed: 1 to 20"]),
    "target_nan": (["--target", "nan"], ["--target: nan is not a finite number", "allowed: (0, 1) [-]"]),
    "target_inf": (["--target", "1e400"], ["--target: inf is not a finite number", "allowed: (0, 1) [-]"]),
    "target_negative": (["--target", "-1"], ["--target: -1 is out of range", "allowed: (0, 1) [-]"]),
    "target_1": (["--target", "1"], ["--target: 1 is out of range", "allowed: (0, 1) [-]"]),
    "d_eps_0": (["--d-eps", "0"], ["--d-eps: 0 is out of range", f"allowed: {D_EPS}"]),
    "d_eps_nan_second": (["--d-eps", "1e-3", "--d-eps", "nan"], ["--d-eps: nan is not a finite", f"allowed: {D_EPS}"]),
    "d_eps_too_large": (["--d-eps", "0.1"], ["--d-eps: 0.1 is out of range", f"allowed: {D_EPS}"]),
    "error_tol_0": (["--error-tol", "0"], ["--error-tol: 0 is out of range",
                                           "allowed: (0, 0.1] [-] (the range of numerics.error_tol)"]),
    "reference_d_eps_0": (["--reference-d-eps", "0"], ["--reference-d-eps: 0 is out of range", "allowed: (0, 0.025]",
                                                       "twice it", "numerics.d_eps allows (0, 0.05]"]),
    "reference_d_eps_twice_too_large": (["--reference-d-eps", "0.03"], ["--reference-d-eps: 0.03 is out of range",
                                                                        "allowed: (0, 0.025]"]),
    "reference_rule_unknown": (["--reference-rule", "nope"], ["--reference-rule: unknown direction rule 'nope'",
                                                              RULES]),
    "rule_unknown": (["--rule", "nope"], ["--rule: unknown direction rule 'nope'", RULES]),
    "rule_lebedev_order_missing": (["--rule", "lebedev_6"], ["--rule: Lebedev order 6 is not one that SciPy provides",
                                                             "allowed: an odd order >= 5"]),
    # in range, but more increments than the config's budget: named by the option, not '<config>'
    "d_eps_over_budget": (["--d-eps", "1e-7"], ["case.yaml: --d-eps 1e-07: numerics.d_eps", "max_increments = 5000",
                                                "allowed: d_eps >= 4e-07"]),
    "reference_d_eps_over_budget": (["--reference-d-eps", "1e-7"], ["case.yaml: --reference-d-eps 1e-07: "
                                                                    "numerics.d_eps", "allowed: d_eps >= 4e-07"]),
}


def _out_cases():
    cases = {"out_existing_file": ("afile", "--out: afile is a file, not a folder"),
             "out_under_a_file": ("afile/sub", "--out: afile/sub: afile is a file, so no folder can be made")}
    if Path("/proc").is_dir():
        cases["out_unwritable"] = ("/proc/granlab_cannot_write_here", "--out: cannot create the folder")
    if os.geteuid() != 0:
        cases["out_read_only_folder"] = ("ro/out", "--out: ro/out: no permission to write in ro")
    return cases


OUT_CASES = _out_cases()


@pytest.fixture(autouse=True)
def _cwd_in_tmp(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)


def _tree(root: Path) -> list[str]:
    return sorted(str(p.relative_to(root)) for p in root.rglob("*"))


def _refused(runner, tmp_path, args, needles):
    """Run ``convergence case.yaml ARGS``: exit 2, one line holding every needle, nothing written."""
    cfg = tmp_path / "case.yaml"
    cfg.write_text(BASE)
    (tmp_path / "afile").write_text("not a folder\n")
    (tmp_path / "ro").mkdir()
    (tmp_path / "ro").chmod(0o555)
    before = _tree(tmp_path)
    t0 = time.perf_counter()
    res = runner.invoke(app, ["convergence", "case.yaml", *args])
    wall = time.perf_counter() - t0
    (tmp_path / "ro").chmod(0o755)
    assert res.exit_code == 2, res.output
    assert "Traceback" not in res.output and res.stdout == "", res.output  # nothing ran: no progress lines
    assert res.exception is None or isinstance(res.exception, SystemExit), repr(res.exception)
    [line] = res.stderr.rstrip("\n").split("\n")
    for needle in needles:
        assert needle in line, f"{needle!r} not in {line!r}"
    assert _tree(tmp_path) == before  # no output folder, not even outputs/ (the default --out)
    assert wall < WALL_S


@pytest.mark.parametrize("name", list(REFUSED), ids=list(REFUSED))
def test_option_refused_where_typed(name, tmp_path, runner):
    args, needles = REFUSED[name]
    _refused(runner, tmp_path, args, needles)


@pytest.mark.parametrize("name", list(OUT_CASES), ids=list(OUT_CASES))
def test_out_that_cannot_be_made_is_refused_first(name, tmp_path, runner):
    """An --out that cannot be made is refused before anything runs (it was a traceback from mkdir)."""
    out, needle = OUT_CASES[name]
    _refused(runner, tmp_path, ["--out", out], [needle, "allowed:"])


def test_default_sweep_over_the_budget_names_its_option(tmp_path, runner):
    """Settings not typed (the default sweep) are checked too, and the line says it is the default."""
    cfg = tmp_path / "case.yaml"
    cfg.write_text(BASE.replace("{rule: bazant_oh_21}", "{rule: bazant_oh_21, max_increments: 50}")
                   .replace("eps_a: 0.002", "eps_a: 0.02"))
    res = runner.invoke(app, ["convergence", "case.yaml"])
    assert res.exit_code == 2, res.output
    [line] = res.stderr.rstrip("\n").split("\n")
    assert line.startswith("case.yaml: --d-eps 0.00025 (its default): numerics.d_eps: ") and \
        "allowed: d_eps >= 0.0004" in line, line
    assert _tree(tmp_path) == ["case.yaml"]


def test_small_valid_study_runs(tmp_path, runner):
    """The checks let a valid study through: its files, one row per setting of the sweep."""
    (tmp_path / "case.yaml").write_text(BASE)
    res = runner.invoke(app, ["convergence", "case.yaml", "--out", "conv", "--d-eps", "1e-3", "--d-eps", "5e-4",
                              "--error-tol", "1e-2", "--rule", "bazant_oh_21", "--reference-rule", "bazant_oh_21",
                              "--reference-d-eps", "1e-4", "--repeats", "2", "--target", "0.5"])
    assert res.exit_code == 0, res.output
    df = pd.read_csv(tmp_path / "conv" / "convergence.csv")
    assert sorted(df.loc[df["step_control"] == "fixed", "d_eps"].unique()) == [5e-4, 1e-3]
    assert set(df["status"]) == {"completed"}
    assert {"reference.json", "report.md", "work_precision_t1.png"} <= {p.name for p in (tmp_path / "conv").iterdir()}
    assert "t1: rule bazant_oh_21" in res.stdout


def test_a_reference_that_stops_is_one_line_and_leaves_no_folder(tmp_path, runner, monkeypatch):
    """A reference run that stops (forced here) ends the study with one line and exit 1, and the
    output folder, made for the study, is taken away again (it was a RuntimeError traceback)."""
    from granlab.analysis import convergence as conv
    from granlab.driver.run import Result

    monkeypatch.setattr(conv, "run_test", lambda cfg, test: Result(test.name, [], "failed", "step 1: stopped here"))
    (tmp_path / "case.yaml").write_text(BASE)
    res = runner.invoke(app, ["convergence", "case.yaml", "--out", "conv"])
    assert res.exit_code == 1, res.output
    assert "Traceback" not in res.output
    [line] = res.stderr.rstrip("\n").split("\n")
    assert line == "t1: the reference (lebedev_23, d_eps 6.25e-05) did not complete: step 1: stopped here", line
    assert _tree(tmp_path) == ["case.yaml"]


# ------------------------------------------------------------------ granlab fabric
FABRIC_BAD = {
    "friction_huge": (["--friction", "1e300"], "--friction: 1e+300; allowed: (0, 10]"),
    "void_ratio_huge": (["--void-ratio", "1e300"], "--void-ratio: 1e+300; allowed: (0, 5]"),
    "volume_tiny": (["--volume", "1e-300"], "--volume: 1e-300; allowed: (1e-12, 1e+30] (mm^3)"),
    "kc_zeta_huge": (["--kc-zeta", "1e300"], "--kc-zeta: 1e+300; allowed: (0, 5]"),
    "kc_alpha_nan": (["--kc-alpha", "nan"], "--kc-alpha: nan; allowed: (0, 1e+06]"),
    "stress_huge": (["--stress", "1e308,1e308,1e308"], "each in [-1e+06, 1e+06]"),
}


@pytest.mark.parametrize("name", sorted(FABRIC_BAD))
def test_fabric_option_refused_before_anything(name, tmp_path, monkeypatch, runner):
    """Each fabric option out of its range: one line naming it and its range, exit 2, no warning, and no
    folder made (the options are checked before the contacts are read or --out is touched)."""
    monkeypatch.chdir(tmp_path)
    args, needle = FABRIC_BAD[name]
    (tmp_path / "c.csv").write_text("n_x,n_y,n_z,f_n\n1,0,0,1\n")
    before = sorted(p.name for p in tmp_path.rglob("*"))
    r = runner.invoke(app, ["fabric", "c.csv", "--out", "o", *args])
    lines = r.output.strip().splitlines()
    assert r.exit_code == 2 and len(lines) == 1 and needle in lines[0], r.output
    assert "Warning" not in r.output and "Traceback" not in r.output
    assert sorted(p.name for p in tmp_path.rglob("*")) == before
