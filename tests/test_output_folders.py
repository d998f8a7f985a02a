"""Output folders under hostile conditions: one writer a folder, a full disk, a name too long
(README, "Bad input, budgets and output folders").

- A second command into a folder that a calibration holds is refused, and two calibrations
  started together into one --out end with exactly one refused (each trial two processes).
- A full disk (a small tmpfs; skipped where this process may not mount one) under `run --out`,
  fresh and over an earlier complete run, and `convert` to a full stdout (/dev/full) or a full
  folder: one line naming the path and the bytes free, exit 1, no traceback, and either the
  earlier complete folder or nothing: no lock, no staging folder, no partial file.
- A name longer than the file system allows: a one-line refusal, exit 2, before anything is made.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from granlab.calibrate.session import calibrate
from granlab.cli import app
from granlab.io import LOCK_NAME, OutputError, folder_lock

from .test_bad_input import BASE
from .test_calibrate import TWO, make_case

LONG = "x" * 300


def _one_line(r, code: int) -> str:
    out = (r.output if hasattr(r, "output") else r.stdout + r.stderr).strip()
    assert (r.exit_code if hasattr(r, "exit_code") else r.returncode) == code, out
    lines = out.splitlines()
    assert len(lines) == 1 and "Traceback" not in out, out
    return lines[0]


def test_calibration_holds_its_folder(tmp_path):
    cal = make_case(tmp_path, TWO, optimizer={"budget": 6})
    out = tmp_path / "cal"
    with folder_lock(out):  # another granlab command writing there
        with pytest.raises(OutputError, match="in use by another granlab command"):
            calibrate(cal, out, best_fit=False)
    assert sorted(os.listdir(out)) == []  # the refused one wrote nothing
    calibrate(cal, out, best_fit=False)   # once free, it runs
    assert not (out / LOCK_NAME).exists()


@pytest.mark.slow
def test_two_calibrations_into_one_folder(tmp_path):
    """Two processes started together: one runs to exit 0, the other is refused with exit 2 (3 trials;
    `python benchmarks/concurrent_calibrations.py` runs 10)."""
    cal = make_case(tmp_path, TWO, optimizer={"budget": 12})
    exe = [sys.executable, "-m", "granlab.cli"]
    for trial in range(3):
        out = tmp_path / f"out{trial}"
        procs = [subprocess.Popen(exe + ["calibrate", str(cal), "--out", str(out)], cwd=tmp_path,
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for _ in range(2)]
        codes = sorted(p.wait(timeout=300) for p in procs)
        errs = [p.stderr.read() for p in procs]
        assert codes == [0, 2], (codes, errs)
        assert any("in use by another granlab command" in e or "checkpoint is already there" in e for e in errs)
        assert (out / "checkpoint.json").is_file() and not (out / LOCK_NAME).exists()


# ------------------------------------------------------------------ a full disk
@pytest.fixture
def small_disk(tmp_path):
    """A 64 KiB tmpfs at tmp_path/disk (root only; skipped elsewhere)."""
    d = tmp_path / "disk"
    d.mkdir()
    if shutil.which("mount") is None or os.geteuid() != 0:
        pytest.skip("mounting a tmpfs needs root")
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", str(d)], capture_output=True)
    if r.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {r.stderr.decode().strip()}")
    try:
        yield d
    finally:
        if subprocess.run(["umount", str(d)], capture_output=True).returncode != 0:
            subprocess.run(["umount", "-l", str(d)], capture_output=True)


def _fill(d: Path, leave: int) -> None:
    free = shutil.disk_usage(d).free
    (d / "filler").write_bytes(b"\0" * max(free - leave, 0))


def _config(tmp_path: Path) -> Path:
    cfg = tmp_path / "c.yaml"
    cfg.write_text(BASE)
    return cfg


@pytest.mark.parametrize("leave", [0, 8192])
def test_full_disk_fresh_run(tmp_path, small_disk, leave):
    cfg = _config(tmp_path)
    _fill(small_disk, leave)
    r = CliRunner().invoke(app, ["run", str(cfg), "--out", str(small_disk / "r")])
    line = _one_line(r, 1)
    assert line.startswith("--out: cannot write in") and "bytes free" in line and "No space left" in line
    assert sorted(os.listdir(small_disk)) == ["filler"]  # nothing of the run, no lock


def test_full_disk_over_a_complete_run(tmp_path, small_disk):
    cfg = _config(tmp_path)
    out = small_disk / "r"
    assert CliRunner().invoke(app, ["run", str(cfg), "--out", str(out)]).exit_code == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    _fill(small_disk, 0)
    r = CliRunner().invoke(app, ["run", str(cfg), "--out", str(out)])
    assert "bytes free" in _one_line(r, 1)
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before  # the earlier complete folder, as it was


def test_full_disk_convert(tmp_path, small_disk):
    cfg = _config(tmp_path)
    _fill(small_disk, 0)
    r = CliRunner().invoke(app, ["convert", str(cfg), "--out", str(small_disk / "c.yaml")])
    assert "bytes free" in _one_line(r, 1)
    assert sorted(os.listdir(small_disk)) == ["filler"]


def test_convert_to_a_full_stdout(tmp_path):
    cfg = _config(tmp_path)
    with open("/dev/full", "w") as full:
        r = subprocess.run([sys.executable, "-m", "granlab.cli", "convert", str(cfg)], stdout=full,
                           stderr=subprocess.PIPE, text=True, timeout=60)
    assert r.returncode == 1, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("stdout: cannot write") and "No space left" in lines[0], r.stderr


# ------------------------------------------------------------------ names too long
@pytest.mark.parametrize("args", [["run", "{cfg}", "--out", "{long}"], ["convert", "{cfg}", "--out", "{long}/c.yaml"],
                                  ["calibrate", "{cal}", "--out", "{long}"]])
def test_name_too_long(tmp_path, args):
    cfg = _config(tmp_path)
    cal = tmp_path / "cal.yaml"
    cal.write_text(yaml.safe_dump({"title": "x"}))
    before = sorted(os.listdir(tmp_path))
    argv = [a.format(cfg=cfg, cal=cal, long=tmp_path / LONG) for a in args]
    r = CliRunner().invoke(app, argv)
    line = _one_line(r, 2)
    assert line.startswith("--out: the name xxxx") and "300 bytes" in line and "at most 255" in line, line
    assert sorted(os.listdir(tmp_path)) == before


def test_full_disk_fabric(tmp_path, small_disk):
    """fabric writes fabric.json and fabric.csv into a staging folder and moves them whole: on a full disk
    neither a partial fabric.json nor a lock is left."""
    rows = ["n_x,n_y,n_z,f_n,ft_x,ft_y,ft_z"] + [f"{x},{y},{z},1,0,0,0"
                                                 for x, y, z in ((1, 0, 0), (0, 1, 0), (0, 0, 1), (0.6, 0.8, 0))]
    (tmp_path / "c.csv").write_text("\n".join(rows) + "\n")
    assert CliRunner().invoke(app, ["fabric", str(tmp_path / "c.csv"), "--out", str(tmp_path / "ok")]).exit_code == 0
    _fill(small_disk, 2048)
    r = CliRunner().invoke(app, ["fabric", str(tmp_path / "c.csv"), "--out", str(small_disk / "f")])
    assert "bytes free" in _one_line(r, 1)
    assert sorted(os.listdir(small_disk)) == ["filler"]


@pytest.fixture(scope="module")
def run_folder(tmp_path_factory):
    d = tmp_path_factory.mktemp("run")
    cfg = d / "c.yaml"
    cfg.write_text(BASE)
    assert CliRunner().invoke(app, ["run", str(cfg), "--out", str(d / "r")]).exit_code == 0
    return d / "r"


@pytest.mark.parametrize("command", ["plot", "report"])
def test_plot_and_report_refused_while_the_folder_is_written(run_folder, command):
    """plot (into RESULT_DIR/figures) and report (into RESULT_DIR) hold the run folder's lock: while
    another granlab command holds it, they are refused and change nothing."""
    before = sorted(str(p.relative_to(run_folder)) for p in run_folder.rglob("*"))
    with folder_lock(run_folder):
        r = CliRunner().invoke(app, [command, str(run_folder)])
    assert "in use by another granlab command" in _one_line(r, 2)
    assert sorted(str(p.relative_to(run_folder)) for p in run_folder.rglob("*")) == before


@pytest.mark.parametrize("command", ["plot", "report"])
def test_plot_and_report_name_too_long(run_folder, tmp_path, command):
    r = CliRunner().invoke(app, [command, str(run_folder), "--out", str(tmp_path / LONG)])
    assert "300 bytes" in _one_line(r, 2)
    assert list(tmp_path.iterdir()) == []


def test_full_disk_report(run_folder, small_disk):
    _fill(small_disk, 4096)
    r = CliRunner().invoke(app, ["report", str(run_folder), "--out", str(small_disk / "rep")])
    assert "bytes free" in _one_line(r, 1)
    assert sorted(os.listdir(small_disk)) == ["filler"]
