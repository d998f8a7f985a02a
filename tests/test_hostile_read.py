"""Hostile input files, one case per row: every YAML or CSV file granlab reads is read safely
(granlab.reading).  Each case is refused up front with exit 2 and one line that names the file and
says what is allowed, no traceback, nothing written, well within the wall-time bound (a hang guard:
the refusals themselves take about a second).

Before granlab.reading, these cases failed so: a device file (/dev/zero) ended in a MemoryError
traceback; a named pipe without a writer blocked ``open`` for ever; 5000 nested lists gave a
RecursionError traceback; nested YAML aliases (the "billion laughs") a MemoryError or a traceback;
a column mapping in Latin-1, with ``columns`` as a list or ``units: 5`` a traceback; a file larger
than its limit was read whole (then refused for its NUL bytes, saying nothing of sizes); a sand file
holding no mapping was refused as a bad *config*, listing a config's keys.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from granlab import reading as R
from granlab.cli import app

from .test_bad_input import BASE  # the catalogue's config: 21 directions, drained compression to 2 %

REPO = Path(__file__).resolve().parents[1]
WALL_S = 30.0  # a hang guard: each case is refused within about a second (shared, noisy machines)



def laughs(levels: int = 9, indent: str = "", prefix: str = "") -> str:
    """YAML lines of nested aliases: level k repeats level k-1 nine times (9^levels values in all)."""
    lines = [f"{indent}{prefix}&l0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]"]
    lines += [f"{indent}{prefix}&l{k} [" + ", ".join([f"*l{k - 1}"] * 9) + "]" for k in range(1, levels)]
    return "\n".join(lines) + "\n"


@dataclass
class Case:
    """A file (text, bytes, or a special kind: 'fifo', 'folder', 'sparse:<bytes>', 'device:<path>'),
    the needles of the one line that refuses it, and more files in tmp_path ({tmp}: its path)."""

    content: str | bytes
    needles: list[str]
    files: dict = field(default_factory=dict)


def _make(path: Path, content: str | bytes) -> Path:
    if isinstance(content, bytes):
        path.write_bytes(content)
    elif content == "fifo":
        os.mkfifo(path)
    elif content == "folder":
        path.mkdir()
    elif content.startswith("sparse:"):
        with open(path, "wb") as fh:
            fh.truncate(int(content.split(":")[1]))  # a hole: no disk used
    elif content.startswith("device:"):
        return Path(content.split(":", 1)[1])
    else:
        path.write_text(content)
    return path


def _setup(tmp_path: Path, case: Case, name: str) -> Path:
    """The case's files in tmp_path; the path of the one under test."""
    def placed(content):
        return content.replace("{tmp}", str(tmp_path)) if isinstance(content, str) else content

    for fname, content in case.files.items():
        _make(tmp_path / fname, placed(content))
    return _make(tmp_path / name, placed(case.content))


BIG_YAML = 3_200_000_000  # a sparse file: the message gives its size against the limit
CONFIG_CASES = {
    "dev_zero": Case("device:/dev/zero", ["is a character device, not a YAML config",
                                          "allowed: a regular file up to 2 MB"]),
    "fifo": Case("fifo", ["is a named pipe (FIFO), not a YAML config", "allowed: a regular file up to 2 MB"]),
    "folder": Case("folder", ["is a folder, not a YAML config", "allowed: a regular file up to 2 MB"]),
    "larger_than_limit": Case(f"sparse:{BIG_YAML}", ["YAML config is 3.2 GB", "allowed: a regular file up to 2 MB"]),
    "just_above_limit": Case(f"sparse:{R.YAML_MAX_BYTES + 1}", [f"is {R.YAML_MAX_BYTES + 1} bytes",
                                                                  "allowed: a regular file up to 2 MB"]),
    "nested_5000": Case("[" * 5000 + "]" * 5000, ["line 1, column 21", "nested more than 20 deep",
                                                   "allowed: mappings and lists nested up to 20 deep"]),
    "billion_laughs": Case(BASE + "x-laughs:\n" + laughs(indent="  ", prefix="- "),
                           ["more than 20000 keys and values once its aliases are expanded",
                            "allowed: up to 20000 keys and values, each alias counting those it repeats"]),
    "recursive_alias": Case(BASE.replace("title: bad-input case", "title: &t [a, *t]"),
                            ["alias *t repeats a node that holds it", "allowed: aliases of complete nodes only"]),
    "sand_passwd": Case(BASE.replace("sand: hostun", "sand: {tmp}/passwd"),
                        ["sand: ", "passwd: (top level): not a sand file: got str",
                         "allowed: a YAML mapping of keys (name, source, parameters, fabric"],
                        files={"passwd": "root:x:0:0:root:/root:/bin/bash\ndaemon:x:1:1:daemon:/usr/sbin\n"}),
    "sand_empty": Case(BASE.replace("sand: hostun", "sand: empty_sand.yaml"),
                       ["empty_sand.yaml: (top level): not a sand file: got an empty file",
                        "allowed: a YAML mapping of keys (name, source, parameters, fabric"],
                       files={"empty_sand.yaml": ""}),
    "sand_bomb": Case(BASE.replace("sand: hostun", "sand: bomb_sand.yaml"),
                      ["bomb_sand.yaml: more than 20000 keys and values", "allowed: up to 20000"],
                      files={"bomb_sand.yaml": "name: x\nparameters:\n  laughs:\n" + laughs(indent="    ", prefix="- ")}),
    "experiment_fifo": Case(BASE.replace("    initial:", "    experiment: {path: exp.csv}\n    initial:"),
                            ["tests[0].experiment", "exp.csv: is a named pipe (FIFO), not an experiment CSV",
                             "allowed: a regular file up to 200 MB"], files={"exp.csv": "fifo"}),
    "experiment_larger_than_limit": Case(
        BASE.replace("    initial:", "    experiment: {path: exp.csv}\n    initial:"),
        ["tests[0].experiment", "exp.csv: experiment CSV is", "allowed: a regular file up to 200 MB"],
        files={"exp.csv": f"sparse:{R.CSV_MAX_BYTES + 10**6}"}),
    "experiment_sidecar_bomb": Case(
        BASE.replace("    initial:", "    experiment: {path: exp.csv}\n    initial:"),
        ["tests[0].experiment", "exp.yaml: more than 20000 keys and values", "allowed: up to 20000"],
        files={"exp.csv": "eps_a,q_kPa\n0,0\n0.01,50\n0.02,80\n", "exp.yaml": "laughs:\n" + laughs(indent="  ", prefix="- ")}),
}


@pytest.fixture(autouse=True)
def _cwd_in_tmp(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)


def _granlab(args, cwd: Path):
    """The command line in a subprocess (the hang guard of cases that may block: a FIFO): (exit code,
    stdout, stderr, wall time); a run past WALL_S fails the test (and the process is killed)."""
    t0 = time.perf_counter()
    env = dict(os.environ, PYTHONWARNINGS="ignore")
    try:
        p = subprocess.run([sys.executable, "-m", "granlab.cli", *map(str, args)], cwd=cwd, capture_output=True,
                           text=True, timeout=WALL_S, env=env)
    except subprocess.TimeoutExpired:
        pytest.fail(f"granlab {' '.join(map(str, args))} still running after {WALL_S:.0f} s (blocked reading?)")
    return p.returncode, p.stdout, p.stderr, time.perf_counter() - t0


def _in_process(runner, args):
    t0 = time.perf_counter()
    res = runner.invoke(app, [str(a) for a in args])
    if res.exception is not None:
        assert isinstance(res.exception, SystemExit), repr(res.exception)
    return res.exit_code, res.stdout, res.stderr, time.perf_counter() - t0


def _assert_refused(result, named: Path | str, needles: list[str]) -> None:
    code, stdout, stderr, wall = result
    assert code == 2, stderr
    assert "Traceback" not in stderr, stderr
    assert stdout == "", stdout
    [line] = stderr.rstrip("\n").split("\n")
    assert line.startswith(str(named)), line
    assert "allowed: " in line, line
    for needle in needles:
        assert needle in line, f"{needle!r} not in {line!r}"
    assert wall < WALL_S


def _listing(tmp_path: Path) -> list[str]:
    return sorted(str(p.relative_to(tmp_path)) for p in tmp_path.rglob("*"))


@pytest.mark.parametrize("name", list(CONFIG_CASES), ids=list(CONFIG_CASES))
def test_config_read_safely(name, tmp_path, runner):
    """check and run refuse the file (or the sand or experiment it names) in one line, exit 2, and
    write nothing."""
    case = CONFIG_CASES[name]
    cfg = _setup(tmp_path, case, "case.yaml")
    blocking = case.content == "fifo" or "fifo" in case.files.values()
    before = _listing(tmp_path)
    out = tmp_path / "out"
    for cmd in (["check", cfg], ["run", cfg, "--out", out]):
        result = _granlab(cmd, tmp_path) if blocking else _in_process(runner, cmd)
        _assert_refused(result, cfg, case.needles)
        assert not out.exists()
        assert _listing(tmp_path) == before


# ------------------------------------------------------------------------- granlab fabric
CONTACTS = "n_x,n_y,n_z,f_n,ft_x,ft_y,ft_z\n" + "".join(f"{x},{y},{z},1,0,0,0\n" for x, y, z in
                                                        [(1, 0, 0), (0, 1, 0), (0, 0, 1), (0.6, 0.8, 0)])
MAPPING_CASES = {  # the --columns file
    "latin1": Case("columns: {n_x: n_x}\n# caf\xe9\n".encode("latin-1"),
                   ["not UTF-8 text: byte 0xe9 at line 2, column 6", "allowed: a UTF-8 text file"]),
    "columns_as_list": Case("columns: [n_x, n_y, n_z]\n",
                            ["columns: got list", "allowed: a mapping of quantity: column name"]),
    "units_5": Case("units: 5\n", ["units: got int", "allowed: a mapping of quantity: unit (forces N, kN, mN"]),
    "unit_as_list": Case("units: {f_n: [kN]}\n", ["units.f_n: got list, not text", "allowed: a mapping of"]),
    "flip_sign_as_text": Case("flip_sign: f_n\n", ["flip_sign: got str", "allowed: a list of quantities"]),
    "bomb_in_flip_sign": Case("flip_sign:\n" + laughs(indent="  ", prefix="- "),
                              ["more than 20000 keys and values once its aliases are expanded",
                               "allowed: up to 20000"]),
    "nested_5000": Case("columns: " + "[" * 5000 + "]" * 5000 + "\n", ["nested more than 20 deep", "allowed:"]),
    "fifo": Case("fifo", ["is a named pipe (FIFO), not a YAML column mapping", "allowed: a regular file"]),
    "empty": Case("", ["(top level): not a column mapping: got an empty file",
                       "allowed: a YAML mapping with keys columns, units, flip_sign"]),
}
CONTACT_CASES = {  # the contact CSV itself
    "dev_zero": Case("device:/dev/zero", ["is a character device, not a contact CSV",
                                          "allowed: a regular file up to 200 MB"]),
    "fifo": Case("fifo", ["is a named pipe (FIFO), not a contact CSV", "allowed: a regular file up to 200 MB"]),
    "larger_than_limit": Case(f"sparse:{BIG_YAML}", ["contact CSV is 3.2 GB", "allowed: a regular file up to 200 MB"]),
    "latin1": Case(CONTACTS.replace("n_x", "n_\xe9").encode("latin-1"), ["not UTF-8 text: byte 0xe9 at line 1",
                                                                          "allowed: a UTF-8 text file"]),
}


def _bomb_in_column() -> str:
    """A mapping whose column n_x is the last level of nested aliases (its anchors under other keys)."""
    body = laughs(indent="  ", prefix="").splitlines()
    lines = [f"  k{i}: {ln.strip()}" for i, ln in enumerate(body[:-1])] + [f"  n_x: {body[-1].strip()}"]
    return "columns:\n" + "\n".join(lines) + "\n"


MAPPING_CASES["bomb_in_column"] = Case(_bomb_in_column(), ["more than 20000 keys and values", "allowed: up to 20000"])


@pytest.mark.parametrize("name", list(MAPPING_CASES), ids=list(MAPPING_CASES))
def test_fabric_columns_read_safely(name, tmp_path, runner):
    case = MAPPING_CASES[name]
    contacts = _make(tmp_path / "contacts.csv", CONTACTS)
    mapping = _setup(tmp_path, case, "map.yaml")
    before = _listing(tmp_path)
    cmd = ["fabric", contacts, "--columns", mapping, "--out", tmp_path / "out"]
    result = _granlab(cmd, tmp_path) if case.content == "fifo" else _in_process(runner, cmd)
    _assert_refused(result, mapping, case.needles)
    assert _listing(tmp_path) == before


@pytest.mark.parametrize("name", list(CONTACT_CASES), ids=list(CONTACT_CASES))
def test_fabric_contacts_read_safely(name, tmp_path, runner):
    case = CONTACT_CASES[name]
    contacts = _setup(tmp_path, case, "contacts.csv")
    before = _listing(tmp_path)
    cmd = ["fabric", contacts, "--out", tmp_path / "out"]
    result = _granlab(cmd, tmp_path) if case.content == "fifo" else _in_process(runner, cmd)
    _assert_refused(result, contacts, case.needles)
    assert _listing(tmp_path) == before


# ------------------------------------------------------------------ legitimate input still loads
def test_shipped_yaml_files_are_within_the_limits():
    """Every YAML file of the repository loads under the limits (the largest has ~1100 keys and values,
    nested 6 deep), so the limits refuse only what no config needs."""
    files = [p for p in REPO.rglob("*.yaml") if ".venv" not in p.parts and "outputs" not in p.parts]
    assert len(files) > 20
    for p in files:
        R.read_yaml(p, "YAML file", ValueError)


ALIASES = """title: anchors, aliases and a merge key
sand: hostun
numerics: {rule: bazant_oh_21}
tests:
  - name: t1
    initial: {p_kPa: 100, e0: 0.60}
    steps:
      - &drained {kind: triaxial, drainage: drained, direction: compression, until: {eps_a: 0.01}}
      - {<<: *drained, until: {eps_a: 0.02}}
  - name: t2
    initial: {p_kPa: 200, e0: 0.60}
    steps: [*drained]
"""


def test_aliases_and_depth_within_the_limits_load(tmp_path, runner):
    """Anchors, aliases and merge keys within the limits load as before (check: OK), and so do nesting
    of exactly YAML_MAX_DEPTH (one level more is refused) and a config behind a symbolic link."""
    cfg = tmp_path / "aliases.yaml"
    cfg.write_text(ALIASES)
    code, stdout, stderr, _ = _in_process(runner, ["check", cfg])
    assert code == 0 and ": OK" in stdout, stderr
    data = R.read_yaml(cfg, "YAML config", ValueError)
    assert data["tests"][0]["steps"][1]["until"] == {"eps_a": 0.02}
    assert data["tests"][1]["steps"][0] == data["tests"][0]["steps"][0]
    deepest = "[" * R.YAML_MAX_DEPTH + "1" + "]" * R.YAML_MAX_DEPTH
    assert R.safe_load_unique(deepest) is not None
    with pytest.raises(R.YAMLLimitError):
        R.safe_load_unique("[" + deepest + "]")
    link = tmp_path / "link.yaml"
    link.symlink_to(cfg)
    code, stdout, stderr, _ = _in_process(runner, ["check", link])
    assert code == 0 and ": OK" in stdout, stderr


def test_size_text():
    assert [R.size_text(n) for n in (999, 1000, 2_000_000, 3_200_000_000)] == ["999 bytes", "1 kB", "2 MB", "3.2 GB"]
