"""The calibration checkpoint is plain JSON that cannot run code (docs/calibration.md, "Progress,
checkpoint, resume").

- A folder holding a checkpoint of the old pickle format, crafted to run code when unpickled, is
  refused on --resume (and without it) with a message that says how to rerun, and the code does
  not run: the marker file its payload would create never appears.  On the code before format 2
  (``pickle.load`` before any check) the payload ran, so this test failed there.
- A JSON checkpoint that is edited (a candidate changed, counts that disagree, wrong types, not
  JSON, too deep) is refused with one line naming the file; nothing is resumed from it.
- The rebuilt strategy is the uninterrupted one: the strategy replayed from the checkpoint asks
  the same next candidates, bit for bit, as the strategy that wrote it (the law behind the
  replay: cma's sampling is a function of its seeded ``randn`` and of the values told).
"""

from __future__ import annotations

import json
import os
import pickle
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from granlab.calibrate import engine as E
from granlab.calibrate.schema import load_calibration
from granlab.calibrate.session import calibrate
from granlab.cli import app

from .test_calibrate import TWO, make_case


class _Payload:
    """Unpickling this creates the file ``marker`` (as a hostile checkpoint would run any command)."""

    def __init__(self, marker: Path):
        self.marker = str(marker)

    def __reduce__(self):
        return (Path.touch, (Path(self.marker),))


@pytest.fixture(scope="module")
def case(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("ckpt")
    cal = make_case(tmp, TWO, optimizer={"budget": 12})
    calibrate(cal, tmp / "done", best_fit=False)
    return tmp, cal


@pytest.mark.parametrize("resume", [True, False])
def test_pickle_checkpoint_runs_no_code(case, tmp_path, resume):
    tmp, cal = case
    out = tmp_path / "out"
    out.mkdir()
    marker = tmp_path / "pwned"
    (out / "checkpoint.pkl").write_bytes(pickle.dumps({"format": 1, "state": _Payload(marker)}))
    args = ["calibrate", str(cal), "--out", str(out)] + (["--resume"] if resume else [])
    r = CliRunner().invoke(app, args)
    assert not marker.exists(), "the pickled payload ran"
    assert r.exit_code == 2, r.output
    lines = r.output.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in r.output
    assert "checkpoint.pkl" in lines[0] and "old pickle format" in lines[0] and "new --out" in lines[0]
    assert sorted(p.name for p in out.iterdir()) == ["checkpoint.pkl"]  # nothing written beside it


def test_checkpoint_is_plain_json(case):
    tmp, _ = case
    blob = json.loads((tmp / "done" / E.CHECKPOINT).read_text())
    assert blob["format"] == E.FORMAT == 2
    assert blob["evaluations"] == 12 and len(blob["told"]) == blob["generation"] == 2
    assert not (tmp / "done" / "checkpoint.pkl").exists()


def test_replayed_strategy_asks_what_the_original_would(case):
    """Two generations run and checkpointed; the strategy rebuilt from the file and the one kept in
    memory ask the same third generation, bit for bit."""
    tmp, cal = case
    problem = load_calibration(cal)
    state = E.new_state(problem)
    rng = np.random.default_rng(0)
    for _ in range(3):
        X = state.es.ask()
        F = [float(v) for v in rng.random(len(X))]
        state.es.tell(X, F)
        state.told.append(dict(restart=0, X=[[float(v) for v in x] for x in X], F=F))
        state.history.extend({"objective": f} for f in F)
        state.generations.append({"generation": len(state.told)})
        state.generation += 1
        state.evaluations += len(X)
    out = tmp / "replay"
    out.mkdir(exist_ok=True)
    E.save_checkpoint(problem, state, out)
    back = E.load_checkpoint(problem, out)
    a, b = state.es.ask(), back.es.ask()
    assert len(a) == len(b) and all(np.array_equal(x, y) for x, y in zip(a, b))
    assert back.es.sigma == state.es.sigma and np.array_equal(back.es.C, state.es.C)


def _edit(blob: dict, how: str) -> str | bytes:
    if how == "candidate":
        blob["told"][1]["X"][0][0] = 0.5 * blob["told"][1]["X"][0][0] + 0.25
    elif how == "out_of_cube":
        blob["told"][0]["X"][0][0] = 1.5
    elif how == "counts":
        blob["evaluations"] += 1
    elif how == "history_object":
        blob["history"][0]["objective"] = {"__reduce__": "os.system"}
    elif how == "format":
        blob["format"] = 1
    elif how == "restart":
        blob["restart"] = 99
    elif how == "random_state":
        blob["np_random_state"]["key"] = [1, 2, 3]
    elif how == "not_json":
        return b"\x80\x04\x95 not json"
    elif how == "deep":
        return "[" * 100000 + "]" * 100000
    elif how == "list":
        return "[]"
    return json.dumps(blob)


@pytest.mark.parametrize("how,needle", [
    ("candidate", "not those the strategy draws"), ("out_of_cube", "told[0]"), ("counts", "evaluations counted"),
    ("history_object", "history[0].objective"), ("format", "format 1"), ("restart", "restart 99"),
    ("random_state", "np_random_state"), ("not_json", "cannot be read as JSON"),
    ("deep", "cannot be read as JSON"), ("list", "not a checkpoint")])
def test_edited_checkpoint_refused(case, tmp_path, how, needle):
    tmp, cal = case
    out = tmp_path / "out"
    out.mkdir()
    blob = json.loads((tmp / "done" / E.CHECKPOINT).read_text())
    text = _edit(blob, how)
    (out / E.CHECKPOINT).write_bytes(text if isinstance(text, bytes) else text.encode())
    before = sorted(os.listdir(out))
    r = CliRunner().invoke(app, ["calibrate", str(cal), "--out", str(out), "--resume", "--budget", "24"])
    assert r.exit_code == 2, r.output
    lines = r.output.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in r.output, r.output
    assert "checkpoint.json" in lines[0] and needle in lines[0], lines[0]
    assert sorted(os.listdir(out)) == before


def test_checkpoint_not_a_regular_file(case, tmp_path):
    tmp, cal = case
    out = tmp_path / "out"
    (out / E.CHECKPOINT).mkdir(parents=True)
    r = CliRunner().invoke(app, ["calibrate", str(cal), "--out", str(out), "--resume"])
    assert r.exit_code == 2 and len(r.output.strip().splitlines()) == 1, r.output
