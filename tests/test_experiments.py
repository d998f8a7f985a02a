"""Experiment files: the converted data sets against the published originals, the
converter's reproducibility, bad files, users' own files, the NRMSE metric and
the figures of ``granlab plot``.

The originals are read here independently with the ``csv`` module from
``/work/shared/data`` (``Path(__file__).resolve().parents[2] / 'shared' / 'data'``);
tests that need them are skipped where that folder is missing.  The Karlsruhe
TMU-MT-AP series is reserved for blind validation: nothing of it is read here,
only its absence from ``experiments/`` is checked.  Everything written goes to
pytest's tmp_path; every simulated test is a handful of increments.
"""


from __future__ import annotations

import csv
import importlib.util
import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from typer.testing import CliRunner

from granlab.analysis.compare import compare, nrmse_to_end
from granlab.cli import app
from granlab.experiments import ExperimentError, load_experiment

REPO = Path(__file__).resolve().parents[1]
EXPERIMENTS = REPO / "experiments"
SHARED = Path(__file__).resolve().parents[2] / "shared" / "data"
TMD2 = EXPERIMENTS / "karlsruhe_fine_sand" / "TMD2.csv"
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
HOSTUN_CSL = {"e_ref": 1.20, "lambda": 0.43, "xi": 0.15, "p_ref_kPa": 100.0}   # configs/sands/hostun.yaml, paper Eq. 7


@pytest.fixture(autouse=True)
def _cwd_in_tmp(tmp_path, monkeypatch):
    # a forgotten --out can never write into the repository
    monkeypatch.chdir(tmp_path)


def _require_shared():
    if not SHARED.is_dir():
        pytest.skip(f"published data not found at {SHARED}")


# ============================================================ 1. round trip against the originals
def _read_original(path: Path, skip_lines: int = 0) -> tuple[list[str], list[list[float]], list[list[str]]]:
    """Header, numeric rows and the leading lines skipped; '#' lines and blank rows ignored."""
    with open(path, newline="") as fh:
        rows = [r for r in csv.reader(fh)]
    lead, rows = rows[:skip_lines], rows[skip_lines:]
    rows = [r for r in rows if r and r[0] != "" and not r[0].startswith("#")]
    return rows[0], [[float(t) for t in r] for r in rows[1:]], lead


def _comment_meta(path: Path) -> dict:
    meta = {}
    for line in path.read_text().splitlines():
        if line.startswith("# ") and ":" in line:
            k, v = line[2:].split(":", 1)
            meta[k.strip()] = v.strip()
    return meta


KARLSRUHE = "karlsruhe_fine_sand_wichtmann2016"
TMD_COLS = {"eps_a": ("eps1[%]", True), "eps_v": ("epsv[%]", True), "eps_r": ("eps3[%]", True),
            "e": ("e[-]", False), "q_kPa": ("q[kPa]", False), "p_kPa": ("p_eff[kPa]", False)}
TMU_COLS = {"eps_a": ("eps1[%]", True), "sigma_3_kPa": ("sigma3_eff[kPa]", False),
            "sigma_1_kPa": ("sigma1_eff[kPa]", False), "p_kPa": ("p_eff[kPa]", False), "q_kPa": ("q[kPa]", False)}
OE_COLS = {"eps_a": ("eps1[%]", True), "sigma_1_kPa": ("sigma1[kPa]", False), "e": ("e[-]", False)}
VI_COLS = {"eps_a": ("eps_a_pct", True), "sigma_ratio": ("sr", False), "eps_v": ("eps_v_pct", True)}
DOB_COLS = {"eps_a": (0, True), "sigma_3_kPa": (1, False), "q_kPa": (2, False), "eps_v": (3, True)}
CYC_COLS = {"eps_a": ("eps_a[%]", True), "q_kPa": ("q[kPa]", False), "p_kPa": ("p_eff[kPa]", False),
            "u_kPa": ("delta_u[kPa]", False), "ru": ("delta_u/p0[-]", False), "cycle": ("cycle[-]", False)}


# converted file -> (original, column map {quantity: (original column, percent?)}, lines before the header)
ROUND_TRIP = {
    "karlsruhe_fine_sand/TMD1": (f"{KARLSRUHE}/csv/TMD/TMD1.csv", TMD_COLS, 0),
    "karlsruhe_fine_sand/TMD22": (f"{KARLSRUHE}/csv/TMD/TMD22.csv", TMD_COLS, 0),
    "karlsruhe_fine_sand/TMU1": (f"{KARLSRUHE}/csv/TMU/TMU1.csv", TMU_COLS, 0),
    "karlsruhe_fine_sand/TMU8": (f"{KARLSRUHE}/csv/TMU/TMU8.csv", TMU_COLS, 0),
    "karlsruhe_fine_sand/OE3": (f"{KARLSRUHE}/csv/OE/OE3.csv", OE_COLS, 0),
    "toyoura_verdugo_ishihara1996/VI_TMD1": (
        "toyoura_verdugo_ishihara1996_drained_wang2026/transcribed_from_ladruno/wang34_Tokyo_TMD1.csv", VI_COLS, 0),
    "dobrany_sand/CID2": ("dobrany_sand_soilmodels/csv/CID-REC-2.csv", DOB_COLS, 1),
    "toyoura_fujian_cyclic/SJT-01": ("toyoura_fujian_cyclic_undrained_kugeo/csv/SJT-01.csv", CYC_COLS, 0),
    "toyoura_fujian_cyclic/ZNF-01": ("toyoura_fujian_cyclic_undrained_kugeo/csv/ZNF-01.csv", CYC_COLS, 0),
}


def _undrained_e0(test: str) -> float:
    with open(SHARED / KARLSRUHE / "undrained_initial_states.csv", newline="") as fh:
        for r in csv.DictReader(fh):
            if r["test"] == test:
                return float(r["e0"])
    raise KeyError(test)


@pytest.mark.parametrize("name", list(ROUND_TRIP))
def test_converted_file_equals_the_published_original(name):
    _require_shared()
    orig_rel, cols, skip = ROUND_TRIP[name]
    orig_path = SHARED / orig_rel
    header, rows, lead = _read_original(orig_path, skip)
    data, meta = load_experiment(EXPERIMENTS / f"{name}.csv")

    expected_cols = set(cols) | ({"u_kPa"} if name.endswith(("TMU1", "TMU8")) else set())
    assert set(data.columns) == expected_cols
    assert len(data) == len(rows) > 10
    assert meta["original"].startswith(orig_rel)
    assert meta["reserved"] is False

    def col(c):
        j = c if isinstance(c, int) else header.index(c)
        return np.array([r[j] for r in rows])

    n = len(rows)
    spots = [0, n // 2, n - 1]
    for q, (c, percent) in cols.items():
        want = col(c) / 100.0 if percent else col(c)
        got = data[q].to_numpy()
        np.testing.assert_allclose(got[spots], want[spots], rtol=1e-12, atol=0, err_msg=f"{name}: {q} (spot rows)")
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=0, err_msg=f"{name}: {q} (all rows)")

    if "u[kPa]" in header:  # TMU: excess pore pressure over the back pressure (u of the first row)
        u = col("u[kPa]")
        got = data["u_kPa"].to_numpy()
        assert got[0] == 0.0
        # tolerance relative to the pore pressure itself: the difference is exact in the decimal digits
        np.testing.assert_allclose(got, u - u[0], rtol=1e-12, atol=1e-12 * abs(u[0]))
        assert abs(got[n // 2]) > 1.0  # the test did build up pore pressure: the offset is not a no-op

    # the sidecar's initial state against the first row of the original
    if "e[-]" in header:
        assert meta["e0"] == pytest.approx(rows[0][header.index("e[-]")], rel=1e-12)
    if "p_eff[kPa]" in header:
        assert meta["p0_kPa"] == pytest.approx(rows[0][header.index("p_eff[kPa]")], rel=1e-12)
    if name.startswith("karlsruhe_fine_sand/TMU"):
        assert meta["e0"] == pytest.approx(_undrained_e0(Path(name).name), rel=1e-12)
        assert meta["drainage"] == "undrained"
        assert meta["path"] == ("triaxial_compression" if name.endswith("TMU1") else "triaxial_extension")
    if name.startswith("karlsruhe_fine_sand/OE"):
        assert meta["p0_kPa"] is None and meta["path"] == "oedometric"
    if name.startswith("toyoura_verdugo"):
        cm = _comment_meta(orig_path)
        assert rows[0][header.index("sr")] == 1.0  # isotropic start: p0 = sigma_3
        assert meta["e0"] == pytest.approx(float(cm["e0"]), rel=1e-12)
        assert meta["p0_kPa"] == pytest.approx(float(cm["sigma3_kPa"]), rel=1e-12)
    if name.startswith("dobrany"):
        assert lead[0][0].startswith("initial void ratio")
        assert meta["e0"] == pytest.approx(float(lead[0][1]), rel=1e-12)
        assert meta["p0_kPa"] == pytest.approx(rows[0][1], rel=1e-12)
    if name.startswith("toyoura_fujian"):
        assert meta["e0"] is None and meta["path"] == "cyclic_triaxial"


def test_reserved_series_is_not_converted():
    # the blind-validation series must never reach experiments/ (its originals are not read here)
    offenders = [p for p in EXPERIMENTS.rglob("*")
                 if any(s in p.name.upper() for s in ("TMU-MT", "TMU-AP", "TMU_MT", "TMU_AP", "TMUMT", "TMUAP"))]
    assert offenders == []
    for side in EXPERIMENTS.rglob("*.yaml"):
        meta = yaml.safe_load(side.read_text())
        assert "TMU-MT" not in str(meta.get("original", "")) and "TMU-AP" not in str(meta.get("original", ""))
        assert meta.get("reserved") is False
    # what is there: 25 TMD, 12 TMU, 12 OE
    names = sorted(p.stem for p in (EXPERIMENTS / "karlsruhe_fine_sand").glob("*.csv"))
    assert len([n for n in names if n.startswith("TMU")]) == 12
    assert set(n for n in names if n.startswith("TMU")) == {f"TMU{i}" for i in range(1, 13)}


# ============================================================ 2. the converter is reproducible
def _import_converter():
    spec = importlib.util.spec_from_file_location("granlab_experiments_convert", EXPERIMENTS / "convert.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def converted(tmp_path_factory):
    _require_shared()
    out = tmp_path_factory.mktemp("converted")
    _import_converter().main(["--data", str(SHARED), "--out", str(out)])
    return out


@pytest.mark.parametrize("rel", ["karlsruhe_fine_sand/TMD7.csv", "karlsruhe_fine_sand/TMD7.yaml",
                                 "dobrany_sand/CID1.csv", "dobrany_sand/CID1.yaml"])
def test_converter_reproduces_committed_files(converted, rel):
    assert (converted / rel).read_bytes() == (EXPERIMENTS / rel).read_bytes()


def test_converter_writes_exactly_the_committed_set(converted):
    written = sorted(p.relative_to(converted).as_posix() for p in converted.rglob("*") if p.is_file())
    committed = sorted(p.relative_to(EXPERIMENTS).as_posix() for p in EXPERIMENTS.rglob("*")
                       if p.is_file() and p.suffix in (".csv", ".yaml") or p.name == "SOURCE.md")
    assert written == committed
    assert not any("TMU-MT" in w or "TMU-AP" in w for w in written)
    differing = [w for w in written if (converted / w).read_bytes() != (EXPERIMENTS / w).read_bytes()]
    assert differing == []


# ============================================================ 3. bad experiment files
def _write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


def _one_line(exc: pytest.ExceptionInfo, path: Path) -> str:
    msg = str(exc.value)
    assert "\n" not in msg
    assert str(path) in msg
    return msg


def test_missing_column_names_file_and_column(tmp_path):
    f = _write(tmp_path / "a.csv", "Axial,Deviator\n0,0\n0.1,50\n")
    with pytest.raises(ExperimentError) as exc:
        load_experiment(f, columns={"eps_a": "Axial", "q_kPa": "Deviatoric stress"})
    msg = _one_line(exc, f)
    assert "missing column" in msg and "'Deviatoric stress'" in msg and "q_kPa" in msg


def test_unknown_unit_names_file_column_and_unit(tmp_path):
    f = _write(tmp_path / "b.csv", "eps_a,q_kPa\n0,0\n0.001,50\n")
    with pytest.raises(ExperimentError) as exc:
        load_experiment(f, units={"q_kPa": "bar"})
    msg = _one_line(exc, f)
    assert "'bar'" in msg and "q_kPa" in msg and "unknown unit" in msg


def test_non_numeric_cell_names_file_row_and_column(tmp_path):
    f = _write(tmp_path / "c.csv", "eps_a,q_kPa,eps_v\n0,0,0\n0.001,12.x,0.0001\n0.002,60,0.0002\n")
    with pytest.raises(ExperimentError) as exc:
        load_experiment(f)
    msg = _one_line(exc, f)
    assert "row 3" in msg and "'q_kPa'" in msg and "12.x" in msg


def test_non_numeric_cell_in_mapped_column(tmp_path):
    f = _write(tmp_path / "c2.csv", "Axial strain,Deviator\n0,0\n0.1,-\n")
    with pytest.raises(ExperimentError) as exc:
        load_experiment(f, columns={"eps_a": "Axial strain", "q_kPa": "Deviator"})
    msg = _one_line(exc, f)
    assert "row 3" in msg and "'Deviator'" in msg


def test_empty_file(tmp_path):
    f = _write(tmp_path / "d.csv", "")
    with pytest.raises(ExperimentError) as exc:
        load_experiment(f)
    assert "empty" in _one_line(exc, f)


def test_header_only_file(tmp_path):
    f = _write(tmp_path / "e.csv", "eps_a,q_kPa\n")
    with pytest.raises(ExperimentError) as exc:
        load_experiment(f)
    assert "no data rows" in _one_line(exc, f)


def test_foreign_column_without_mapping(tmp_path):
    f = _write(tmp_path / "f.csv", "eps_a,Deviator stress\n0,0\n0.001,50\n")
    with pytest.raises(ExperimentError) as exc:
        load_experiment(f)
    msg = _one_line(exc, f)
    assert "'Deviator stress'" in msg and "not a granlab quantity" in msg


def test_missing_file(tmp_path):
    f = tmp_path / "nope.csv"
    with pytest.raises(ExperimentError) as exc:
        load_experiment(f)
    assert "not found" in _one_line(exc, f)


def test_row_number_is_the_line_of_the_file_with_comments(tmp_path):
    f = _write(tmp_path / "g.csv", "# exported by the lab\n# units: -, kPa\neps_a,q_kPa\n0,0\n\n0.001,abc\n")
    with pytest.raises(ExperimentError) as exc:
        load_experiment(f)
    msg = _one_line(exc, f)
    assert "'q_kPa'" in msg and "row 6" in msg  # 'abc' is on line 6 of the file


def test_bad_sidecar_yaml_is_an_experiment_error(tmp_path):
    f = _write(tmp_path / "h.csv", "eps_a,q_kPa\n0,0\n0.001,50\n")
    side = _write(tmp_path / "h.yaml", "e0: [0.8,\n")
    with pytest.raises(ExperimentError) as exc:
        load_experiment(f)
    msg = str(exc.value)
    assert "\n" not in msg and str(side) in msg and "YAML" in msg
    _write(side, "- just\n- a list\n")  # valid YAML, but not a mapping of test conditions
    with pytest.raises(ExperimentError) as exc:
        load_experiment(f)
    assert str(side) in str(exc.value) and "\n" not in str(exc.value)


TINY_DRAINED = {"kind": "triaxial", "drainage": "drained", "until": {"eps_a": 0.002}}


def test_cli_run_refuses_bad_experiment_file(tmp_path):
    (tmp_path / "lab").mkdir()
    bad = _write(tmp_path / "lab" / "bad.csv", "eps_a,q_kPa\n0,0\n0.001,abc\n")
    cfg = tmp_path / "bad.yaml"
    cfg.write_text(yaml.safe_dump({
        "sand": "hostun", "numerics": {"d_eps": 0.001},
        "tests": [{"name": "t1", "initial": {"p_kPa": 100, "e0": 0.7}, "steps": [TINY_DRAINED],
                   "experiment": {"path": "lab/bad.csv"}}]}))
    before = sorted(p.name for p in tmp_path.iterdir())
    res = CliRunner().invoke(app, ["run", str(cfg), "--out", str(tmp_path / "out")])
    assert res.exit_code == 2, res.output
    lines = res.output.rstrip("\n").split("\n")
    assert len(lines) == 1, res.output
    assert str(bad) in lines[0] and "row 3" in lines[0] and "'q_kPa'" in lines[0]
    assert not (tmp_path / "out").exists()
    # nor the default output folder (the working directory is tmp_path)
    res = CliRunner().invoke(app, ["run", str(cfg)])
    assert res.exit_code == 2
    assert sorted(p.name for p in tmp_path.iterdir()) == before


# ============================================================ 4. users' own files
USER_CSV = """Time (s),Axial strain (%),q (MPa),Vol strain (%)
0,-0.0,-0.0,0.0
10,-0.25,-0.0512,-0.05
20,-1.5,-0.2345,0.125
30,-12.75,-0.30125,2.5
"""
USER_COLUMNS = {"eps_a": "Axial strain (%)", "q_kPa": "q (MPa)", "eps_v": "Vol strain (%)"}
USER_UNITS = {"eps_a": "percent", "q_kPa": "MPa", "eps_v": "percent"}
USER_EXPECTED = {  # granlab convention: compression positive, fractions, kPa (worked out by hand)
    "eps_a": [0.0, 0.0025, 0.015, 0.1275],
    "q_kPa": [0.0, 51.2, 234.5, 301.25],
    "eps_v": [0.0, 0.0005, -0.00125, -0.025],
}


def test_user_file_with_mapping_units_and_sign_flip(tmp_path):
    f = _write(tmp_path / "plaxis.csv", USER_CSV)
    data, meta = load_experiment(f, columns=USER_COLUMNS, units=USER_UNITS, flip_sign=["eps_a", "q_kPa", "eps_v"])
    assert meta == {}
    assert set(data.columns) == set(USER_EXPECTED)  # the unmapped Time column is ignored
    for q, want in USER_EXPECTED.items():
        np.testing.assert_allclose(data[q].to_numpy(), want, rtol=1e-12, atol=0, err_msg=q)


def test_user_file_units_alone(tmp_path):
    # a convention-named file in percent and Pa
    f = _write(tmp_path / "pa.csv", "eps_a,q_kPa\n0,0\n0.5,125000\n2,250500\n")
    data, _ = load_experiment(f, units={"eps_a": "%", "q_kPa": "Pa"})
    np.testing.assert_allclose(data["eps_a"], [0.0, 0.005, 0.02], rtol=1e-12, atol=0)
    np.testing.assert_allclose(data["q_kPa"], [0.0, 125.0, 250.5], rtol=1e-12, atol=0)


def test_user_file_through_a_config(tmp_path):
    from granlab import config as C

    (tmp_path / "lab").mkdir()
    _write(tmp_path / "lab" / "plaxis.csv", USER_CSV)
    cfg_path = tmp_path / "cfg.yaml"
    cfg_path.write_text(yaml.safe_dump({
        "sand": "hostun",
        "tests": [{"name": "t1", "initial": {"p_kPa": 100, "e0": 0.7}, "steps": [TINY_DRAINED],
                   "experiment": {"path": "lab/plaxis.csv", "columns": USER_COLUMNS, "units": USER_UNITS,
                                  "flip_sign": ["eps_a", "q_kPa", "eps_v"]}}]}))
    cfg = C.load_config(cfg_path)
    t = cfg.tests[0]
    path = cfg.experiment_path(t)
    assert path.resolve() == (tmp_path / "lab" / "plaxis.csv").resolve()
    data, _ = load_experiment(path, t.experiment.columns, t.experiment.units, t.experiment.flip_sign)
    np.testing.assert_allclose(data["q_kPa"], USER_EXPECTED["q_kPa"], rtol=1e-12, atol=0)


# ============================================================ 5. metrics
def test_nrmse_constant_offset_is_offset_over_range():
    x = np.linspace(0.0, 0.1, 41)
    meas = 50.0 + 3000.0 * x - 8000.0 * x ** 2        # spans R = max - min on these points
    R = meas.max() - meas.min()
    c = 7.5
    assert nrmse_to_end(x, meas + c, x, meas) == pytest.approx(c / R, rel=1e-12)
    # the simulation on a finer, unsorted grid of the same piecewise-linear curve: same answer
    xs = np.linspace(0.0, 0.1, 161)
    ys = np.interp(xs, x, meas) + c
    perm = np.random.default_rng(3).permutation(len(xs))
    assert nrmse_to_end(xs[perm], ys[perm], x, meas) == pytest.approx(c / R, rel=1e-12)
    assert nrmse_to_end(x, meas, x, meas) == 0.0


def test_nrmse_scores_up_to_the_end_and_holds_the_last_value():
    x = np.linspace(0.0, 0.2, 21)                      # measured to 20 %
    meas = 100.0 * x
    meas[x > 0.15 + 1e-12] = 1e6                       # points beyond the configured end must not count
    R = meas.max() - meas.min()                        # the range of the whole measured curve
    xs = np.linspace(0.0, 0.1, 11)                     # simulated to 10 % only: 10 held beyond
    inside = x <= 0.15 + 1e-12
    held = np.minimum(100.0 * x[inside], 10.0)
    want = math.sqrt(np.mean((held + 2.0 - meas[inside]) ** 2)) / R
    assert nrmse_to_end(xs, 100.0 * xs + 2.0, x, meas, 0.15) == pytest.approx(want, rel=1e-12)


def test_nrmse_undefined_cases():
    x = np.linspace(0, 1, 5)
    assert nrmse_to_end(x, x, x, np.ones(5)) is None              # no measured range
    assert nrmse_to_end(x + 2.0, x, x, x) is None                 # no measured point after the simulation's start
    assert nrmse_to_end(x, x, x, x, 0.1) is None                  # a single measured point up to the end
    assert nrmse_to_end(np.array([]), np.array([]), x, x) is None  # no simulated point


def _sim(eps_a, **cols):
    return pd.DataFrame({"eps_a": eps_a, **cols})


def test_compare_skips_what_the_experiment_lacks():
    x = np.linspace(0.0, 0.05, 26)
    sim = _sim(x, q_kPa=1000 * x + 4.0, eps_v=0.1 * x, e=0.8 - 0.1 * x, p_kPa=100 + 333 * x,
               sigma_1_kPa=100 + 1000 * x, sigma_3_kPa=np.full_like(x, 100.0))
    exp = pd.DataFrame({"eps_a": x, "q_kPa": 1000 * x})
    out = compare(sim, exp)
    assert set(out) == {"q_kPa"}
    assert out["q_kPa"] == pytest.approx(4.0 / 50.0, rel=1e-12)
    # eps_v present: e is not compared; sigma_ratio only without q, from sigma_1/sigma_3 of the simulation
    exp = pd.DataFrame({"eps_a": x, "sigma_ratio": 1 + 10 * x, "eps_v": 0.1 * x, "e": 0.8 - 0.1 * x})
    out = compare(sim, exp)
    assert set(out) == {"sigma_ratio", "eps_v"}
    assert out["sigma_ratio"] == pytest.approx(0.0, abs=1e-12) and out["eps_v"] == pytest.approx(0.0, abs=1e-12)
    # a quantity the simulation lacks is skipped too
    exp = pd.DataFrame({"eps_a": x, "u_kPa": 10 * x})
    assert compare(sim, exp) == {}


def test_compare_extension_uses_minus_eps_a():
    x = -np.linspace(0.0, 0.05, 26)
    sim = _sim(x, q_kPa=1000 * x - 3.0)
    exp = pd.DataFrame({"eps_a": x, "q_kPa": 1000 * x})
    assert compare(sim, exp)["q_kPa"] == pytest.approx(3.0 / 50.0, rel=1e-12)


def test_compare_returns_empty_for_cyclic():
    x = np.linspace(0.0, 0.01, 11)
    sim = _sim(x, q_kPa=x, p_kPa=100 - x, u_kPa=x)
    exp = pd.DataFrame({"eps_a": x, "q_kPa": 2 * x, "p_kPa": 100 - 3 * x, "u_kPa": x + 1})
    assert compare(sim, exp, cyclic=False) != {}
    assert compare(sim, exp, cyclic=True) == {}


# ============================================================ 6. plotting a monotonic programme
MONO_FIGURES = ["q_eps_a", "eps_v_eps_a", "e_eps_a", "q_p", "e_logp", "u_eps_a", "paper_layout"]


def _is_png(p: Path) -> bool:
    b = p.read_bytes()
    return len(b) > 1000 and b[:8] == PNG_SIGNATURE


@pytest.fixture(scope="module")
def mono_run(tmp_path_factory):
    base = tmp_path_factory.mktemp("mono")
    cfg = base / "mono.yaml"
    cfg.write_text(yaml.safe_dump({
        "title": "tiny programme",
        "sand": "hostun",
        "numerics": {"rule": "bazant_oh_21", "d_eps": 0.001},
        "tests": [
            {"name": "drained_tc", "initial": {"p_kPa": 100, "e0": 0.8},
             "steps": [{"kind": "triaxial", "drainage": "drained", "until": {"eps_a": 0.01}}],
             "experiment": {"path": str(TMD2)}},
            {"name": "undrained_tc", "initial": {"p_kPa": 100, "e0": 0.8},
             "steps": [{"kind": "triaxial", "drainage": "undrained", "until": {"eps_a": 0.005}}]},
        ]}, sort_keys=False))
    out, figs = base / "out", base / "figs"
    runner = CliRunner()
    res_run = runner.invoke(app, ["run", str(cfg), "--out", str(out)])
    res_plot = runner.invoke(app, ["plot", str(out), "--out", str(figs)])
    return dict(out=out, figs=figs, run=res_run, plot=res_plot)


def test_plot_writes_every_monotonic_figure(mono_run):
    assert mono_run["run"].exit_code == 0, mono_run["run"].output
    assert mono_run["plot"].exit_code == 0, mono_run["plot"].output
    figs = mono_run["figs"]
    for name in MONO_FIGURES:
        assert _is_png(figs / f"{name}.png"), name
    assert not list(figs.glob("cyclic_*"))
    assert sorted(p.name for p in figs.iterdir()) == sorted(f"{n}.png" for n in MONO_FIGURES)


def _line(target, label):
    """The one line labelled label in an Axes, or in all the axes of a Figure."""
    axes = target.axes if isinstance(target.axes, list) else [target]
    lines = [ln for ax in axes for ln in ax.get_lines()]
    found = [ln for ln in lines if ln.get_label() == label]
    assert len(found) == 1, [ln.get_label() for ln in lines]
    return found[0]


def _assert_thinned(mk, xs, ys):
    """The markers are measured points, in order, first and last included, at most MAX_MARKERS."""
    from granlab.plot import MAX_MARKERS

    xs, ys = np.asarray(xs, float), np.asarray(ys, float)
    mx, my = np.asarray(mk.get_xdata(), float), np.asarray(mk.get_ydata(), float)
    assert 2 <= len(mx) <= MAX_MARKERS
    idx, start = [], 0
    for a, b in zip(mx, my):  # each marker a measured row after the previous one (rows may repeat)
        idx.append(start + int(np.flatnonzero((xs[start:] == a) & (ys[start:] == b))[0]))
        start = idx[-1] + 1
    assert idx[0] == 0 and (xs[idx[-1]], ys[idx[-1]]) == (xs[-1], ys[-1])


def test_plotted_data_equal_the_csv_data(mono_run):
    import matplotlib.pyplot as plt

    from granlab.plot import load_experiments, load_results, programme_figures

    out = mono_run["out"]
    summary, data = load_results(out)
    exps = load_experiments(summary)
    assert set(exps) == {"drained_tc"}
    figs = programme_figures(summary, data, exps)
    try:
        assert set(MONO_FIGURES) <= set(figs)
        sim = pd.read_csv(out / "drained_tc.csv", comment="#")
        meas = pd.read_csv(TMD2)
        fig = figs["q_eps_a"]
        ax = fig.axes[0]  # drained and undrained tests in separate panels
        assert ax.get_title() == "drained triaxial compression"
        assert fig.axes[1].get_title() == "undrained triaxial compression"
        ln = _line(ax, "drained_tc")
        assert ln.get_linestyle() == "-"
        assert np.allclose(ln.get_xdata(), 100 * sim["eps_a"]) and np.allclose(ln.get_ydata(), sim["q_kPa"])
        mk = _line(ax, "drained_tc (measured)")
        assert mk.get_linestyle() == "None" and mk.get_marker() == "o"
        assert len(meas) > 100
        _assert_thinned(mk, 100 * meas["eps_a"], meas["q_kPa"])
        assert mk.get_color() == ln.get_color() and mk.get_zorder() > ln.get_zorder()
        un = pd.read_csv(out / "undrained_tc.csv", comment="#")
        ln = _line(fig.axes[1], "undrained_tc")
        assert np.allclose(ln.get_xdata(), 100 * un["eps_a"]) and np.allclose(ln.get_ydata(), un["q_kPa"])
        assert "ε_a [%]" in ax.get_xlabel() and "[kPa]" in ax.get_ylabel()
        # the NRMSE of q (summary.json) in the legend entry of the measured test
        nq = summary["tests"][0]["nrmse"]["q_kPa"]
        texts = [t.get_text() for t in ax.get_legend().get_texts()]
        assert any(t.startswith("drained_tc (q ") and f"{100 * nq:.0f} %" in t for t in texts), texts

        fig = figs["eps_v_eps_a"]  # drained tests only
        assert np.allclose(_line(fig, "drained_tc").get_ydata(), 100 * sim["eps_v"])
        _assert_thinned(_line(fig, "drained_tc (measured)"), 100 * meas["eps_a"], 100 * meas["eps_v"])
        assert not [ln for a in fig.axes for ln in a.get_lines() if ln.get_label() == "undrained_tc"]

        fig = figs["u_eps_a"]
        assert np.allclose(_line(fig, "undrained_tc").get_ydata(), un["u_kPa"])

        ax = figs["e_logp"].axes[0]
        assert ax.get_xscale() == "log"
        ln = _line(ax, "drained_tc")
        assert np.allclose(ln.get_xdata(), sim["p_kPa"]) and np.allclose(ln.get_ydata(), sim["e"])
        csl = _line(ax, "critical state line (Eq. 7)")
        assert csl.get_linestyle() == "--"
        p = np.asarray(csl.get_xdata(), float)
        ec = HOSTUN_CSL["e_ref"] * np.exp(-HOSTUN_CSL["lambda"] * (p / HOSTUN_CSL["p_ref_kPa"]) ** HOSTUN_CSL["xi"])
        assert len(p) > 10 and np.allclose(csl.get_ydata(), ec, rtol=1e-12)
        assert p.min() < sim["p_kPa"].min() and p.max() > sim["p_kPa"].max()
        # at p = 100 kPa Eq. 7 gives 1.20 exp(-0.43)
        assert np.interp(100.0, p, ec) == pytest.approx(1.20 * math.exp(-0.43), rel=1e-3)
    finally:
        for f in figs.values():
            plt.close(f)


def test_run_summary_reports_nrmse(mono_run):
    out = mono_run["out"]
    summary = json.loads((out / "summary.json").read_text())
    t0 = summary["tests"][0]
    assert t0["name"] == "drained_tc"
    assert Path(t0["experiment"]) == TMD2.resolve()
    e = t0["nrmse"]
    assert {"q_kPa", "eps_v"} <= set(e)
    assert all(math.isfinite(v) and v >= 0 for v in e.values())
    assert "e" not in e  # eps_v measured: e is not compared twice
    assert "nrmse" not in summary["tests"][1]
    # an independent NRMSE of q from the written CSV and the experiment file
    sim = pd.read_csv(out / "drained_tc.csv", comment="#")
    meas = pd.read_csv(TMD2)
    xs, ys = sim["eps_a"].to_numpy(), sim["q_kPa"].to_numpy()
    m = (meas["eps_a"] >= xs.min()) & (meas["eps_a"] <= xs.max())
    xm, ym = meas["eps_a"][m].to_numpy(), meas["q_kPa"][m].to_numpy()
    # normalised by the measured range of the whole curve (granlab.analysis.compare)
    want = np.sqrt(np.mean((np.interp(xm, xs, ys) - ym) ** 2)) / np.ptp(meas["q_kPa"].to_numpy())
    assert e["q_kPa"] == pytest.approx(want, rel=1e-6)
    assert m.sum() >= 2 and m.sum() < len(meas)  # the simulation stops at 1 %: only part of TMD2 counts


def test_plot_overlays_extra_experiment_files(mono_run):
    import matplotlib.pyplot as plt

    from granlab.plot import load_experiments, load_results, programme_figures

    summary, data = load_results(mono_run["out"])
    tmd5 = EXPERIMENTS / "karlsruhe_fine_sand" / "TMD5.csv"
    figs = programme_figures(summary, data, load_experiments(summary, [tmd5]))
    try:
        mk = _line(figs["q_eps_a"], "TMD5 (measured)")  # only in the drained compression panel
        assert mk.axes.get_title() == "drained triaxial compression"
        meas = pd.read_csv(tmd5)
        _assert_thinned(mk, 100 * meas["eps_a"], meas["q_kPa"])
    finally:
        for f in figs.values():
            plt.close(f)


def test_run_table_columns_stay_aligned(mono_run):
    lines = mono_run["run"].output.splitlines()
    head, rows = lines[0], [ln for ln in lines if ln.startswith(("drained_tc ", "undrained_tc "))]
    assert len(rows) == 2
    assert all(len(r) == len(head) for r in rows), [head] + rows


# ============================================================ 7. plotting a cyclic programme
def test_cyclic_run_and_plot(tmp_path):
    cfg = tmp_path / "cyc.yaml"
    cfg.write_text(yaml.safe_dump({
        "sand": "hostun", "numerics": {"d_eps": 0.0002},
        "tests": [{"name": "cyc", "initial": {"e0": 0.60, "p_kPa": 100},
                   "steps": [{"kind": "cyclic_triaxial", "drainage": "undrained", "control": "stress",
                              "amplitude_q_kPa": 20, "until": {"cycles": 2}}]}]}))
    out, figs = tmp_path / "out", tmp_path / "figs"
    runner = CliRunner()
    res = runner.invoke(app, ["run", str(cfg), "--out", str(out)])
    assert res.exit_code == 0, res.output
    res = runner.invoke(app, ["plot", str(out), "--out", str(figs)])
    assert res.exit_code == 0, res.output
    names = ["cyclic_q_eps_a", "cyclic_q_p", "cyclic_ru_N", "cyclic_eps_da_N", "cyclic_overview"]
    for n in names:
        assert _is_png(figs / f"{n}.png"), n
    assert sorted(p.name for p in figs.iterdir()) == sorted(f"{n}.png" for n in names)

    import matplotlib.pyplot as plt

    from granlab.plot import load_experiments, load_results, programme_figures

    summary, data = load_results(out)
    figs_ = programme_figures(summary, data, load_experiments(summary))
    try:
        sim = pd.read_csv(out / "cyc.csv", comment="#")
        assert np.max(np.abs(sim["q_kPa"])) == pytest.approx(20.0, rel=1e-3)
        ln = _line(figs_["cyclic_q_p"].axes[0], "cyc")
        assert np.allclose(ln.get_xdata(), sim["p_kPa"]) and np.allclose(ln.get_ydata(), sim["q_kPa"])
        # r_u at the end of each cycle: N = cumulative |dq| / (4 x 20 kPa); cycle k ends where N = k
        ln = _line(figs_["cyclic_ru_N"].axes[0], "cyc")
        n = np.concatenate([[0.0], np.cumsum(np.abs(np.diff(sim["q_kPa"])))]) / 80.0
        ru = sim["u_kPa"].to_numpy() / 100.0  # r_u = u / sigma'_r0, sigma'_r0 = 100 kPa
        assert n[-1] == pytest.approx(1.75, abs=0.01)  # the driver's 2 cycles end at the second extension peak
        assert list(ln.get_xdata()) == [1.0]
        for k, r in zip(ln.get_xdata(), ln.get_ydata()):
            i = int(np.flatnonzero(n >= k)[0])  # the rows around N = k
            lo, hi = sorted((ru[i - 1], ru[i]))
            assert lo - 1e-12 <= r <= hi + 1e-12
        trace = _line(figs_["cyclic_ru_N"].axes[0], "_cyc trace")  # the whole r_u history, faint
        assert np.allclose(trace.get_ydata(), ru) and np.allclose(trace.get_xdata(), n)
    finally:
        for f in figs_.values():
            plt.close(f)
