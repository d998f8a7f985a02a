"""The figures of cyclic tests with an onset block (granlab.plot_cyclic, docs/cyclic.md section 6): r_u and
eps_a against N, q-p' and q-eps_a, one panel per test beside its measurement, with N and N_L the run's
(the CSV's N column, summary.json's N_L of granlab.cyclic), in ``granlab plot`` and ``granlab report``.
Drawn from a real run of three Toyoura tests of configs/toyoura_cyclic.yaml (q_s 0, 9 and 18 kPa)."""

from __future__ import annotations

import csv
import html
import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from typer.testing import CliRunner

from granlab import plot as P
from granlab import plot_cyclic as PC
from granlab.cli import app
from granlab.report import caption, write_report
from granlab.results import load_run

REPO = Path(__file__).resolve().parents[1]
NAMES = ["SJT-01", "SJT-02", "SJT-05"]  # e0 0.939 q_s 0; e0 0.863 q_s 9; e0 0.939 q_s 18
ONSET = ["cyclic_onset_ru_N", "cyclic_onset_eps_a_N", "cyclic_onset_q_p", "cyclic_onset_q_eps_a"]
OLD = ["cyclic_ru_N", "cyclic_eps_da_N", "cyclic_q_p", "cyclic_q_eps_a", "cyclic_overview"]


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory) -> Path:
    """granlab run on three tests of configs/toyoura_cyclic.yaml (their measurements by absolute path)."""
    src = REPO / "configs" / "toyoura_cyclic.yaml"
    cfg = yaml.safe_load(src.read_text())
    cfg["tests"] = [t for t in cfg["tests"] if t["name"] in NAMES]
    for t in cfg["tests"]:
        t["experiment"]["path"] = str((src.parent / t["experiment"]["path"]).resolve())
    d = tmp_path_factory.mktemp("cyc")
    (d / "c.yaml").write_text(yaml.safe_dump(cfg))
    r = CliRunner().invoke(app, ["run", str(d / "c.yaml"), "--out", str(d / "o")])
    assert r.exit_code == 0, r.output
    return d / "o"


@pytest.fixture(scope="module")
def drawn(run_dir):
    """(summary, data, exps, figures) of the run."""
    summary, data = load_run(run_dir)
    exps = P.load_experiments(summary)
    return summary, data, exps, P.programme_figures(summary, data, exps)


def _panels(fig) -> dict:
    """test name -> its panel (the first word of the panel title)."""
    return {ax.get_title().split(":")[0]: ax for ax in fig.axes if ax.get_visible() and ax.get_title()}


def _gid(ax, gid):
    return [ln for ln in ax.get_lines() if ln.get_gid() == gid]


def _tsum(summary, name):
    return next(t for t in summary["tests"] if t["name"] == name)


def _csv_rows(run_dir: Path, name: str, step: int) -> pd.DataFrame:
    """The rows of the cyclic step (the CSV's step column) with the row before it, read with the csv module."""
    with open(run_dir / f"{name}.csv", newline="") as fh:
        rows = [r for r in csv.DictReader(x for x in fh if not x.startswith("#"))]
    idx = [i for i, r in enumerate(rows) if int(r["step"]) == step]
    return pd.DataFrame(rows[idx[0] - 1:idx[-1] + 1]).astype(float)


def test_a_cyclic_programme_gets_the_onset_figures_one_panel_per_test(drawn):
    """The four onset figures and CSR-N_L, and none of the older cyclic figures (every test has an onset
    block); each figure a panel per test, titled by its name, its q_s and its N_L (sim and measured)."""
    summary, data, exps, figs = drawn
    assert set(ONSET) | {"cyclic_csr_N_L"} <= set(figs) and not set(OLD) & set(figs)
    for name in ONSET:
        panels = _panels(figs[name])
        assert sorted(panels) == sorted(NAMES), name
        t = _tsum(summary, "SJT-05")
        assert f"N_L {PC._fmt_n(t['N_L'])} ({t['N_L_criterion']})" in panels["SJT-05"].get_title()
        assert f"measured {PC._fmt_n(t['N_L_measured'])}" in panels["SJT-05"].get_title()
        assert "q_s 18 kPa" in panels["SJT-05"].get_title()
    # a row per (e0, q_s), in order of e0: SJT-02 (0.863) first, then SJT-01 and SJT-05 (0.939; q_s 0, 18)
    rows = [ax.get_subplotspec().rowspan.start for ax in (_panels(figs["cyclic_onset_ru_N"])[n] for n in
                                                          ("SJT-02", "SJT-01", "SJT-05"))]
    assert rows == [0, 1, 2]


def test_n_on_the_x_axis_is_the_csvs_n(run_dir, drawn):
    """Against N, the simulated line is the CSV's N column on the cyclic step's rows (from the row before
    it, at N = 0), drawn at N_FLOOR below it, and r_u = (u - u at the start) / p' at the start."""
    summary, data, exps, figs = drawn
    for name, step in (("SJT-01", 1), ("SJT-05", 2)):
        rows = _csv_rows(run_dir, name, step)
        n = rows["N"].to_numpy(copy=True)
        n[0] = 0.0
        ax = _panels(figs["cyclic_onset_ru_N"])[name]
        ln = _gid(ax, "simulated")[0]
        assert np.array_equal(ln.get_xdata(), np.maximum(n, PC.N_FLOOR))
        ru = (rows["u_kPa"] - rows["u_kPa"].iloc[0]) / rows["p_kPa"].iloc[0]
        assert np.allclose(ln.get_ydata(), ru)
        assert ax.get_xscale() == "log"
        eps = _gid(_panels(figs["cyclic_onset_eps_a_N"])[name], "simulated")[0]
        assert np.allclose(eps.get_ydata(), 100 * (rows["eps_a"] - rows["eps_a"].iloc[0]))


def test_the_onset_marker_sits_at_summarys_n_l(drawn):
    """The vertical line of each onset (gid N_L, N_L_measured) is at summary.json's N_L, and the star at the
    state of the onset row: where the criterion is r_u >= 0.95, a star at r_u >= 0.95 (the first row at
    N_L is not it where N holds while q falls). The report's table reads the same N_L (plot.cyclic_series)."""
    summary, data, exps, figs = drawn
    for name in NAMES:
        t = _tsum(summary, name)
        ax = _panels(figs["cyclic_onset_ru_N"])[name]
        for gid, key in (("N_L", "N_L"), ("N_L_measured", "N_L_measured")):
            (v,) = _gid(ax, gid)
            assert list(v.get_xdata()) == [max(t[key], PC.N_FLOOR)] * 2
            (star,) = _gid(ax, gid + "_state")
            assert star.get_xdata()[0] == pytest.approx(max(t[key], PC.N_FLOOR), rel=1e-9)
            crit = t["N_L_criterion" + key[3:]]
            if crit == "ru>=0.95":
                assert star.get_ydata()[0] >= 0.95, (name, gid)
        s = P.cyclic_series(summary, name, data[name])
        assert (s["N_L"], s["criterion"]) == (t["N_L"], t["N_L_criterion"])


def test_the_strain_axis_is_linear_over_the_measured_cycles_before_the_onset(run_dir, drawn):
    """q-eps_a and eps_a-N: a symlog strain axis whose linear part is the first of LINEAR_STRAIN that holds
    every measured |eps_a - eps_a at the start of cycling| up to a quarter cycle before the onset or the flow
    instability (computed here from the records), and the run-away after the onset lies beyond it."""
    summary, data, exps, figs = drawn
    big, runaway = 0.0, 0.0
    for name in NAMES:
        t = _tsum(summary, name)
        m = pd.read_csv(t["experiment"])
        start = max([i for i in range(1, len(m)) if m["cycle"][i] < m["cycle"][i - 1]], default=0)
        m = m.iloc[start:]
        d = 100 * (m["eps_a"] - m["eps_a"].iloc[0]).abs()
        end = min(v for v in (t["N_L_measured"], t["N_flow_measured"]) if v is not None)
        big = max(big, float(d[m["cycle"] < end - 0.25].max()))
        runaway = max(runaway, float(d.max()))
    want = next(v for v in PC.LINEAR_STRAIN if v >= big)
    assert big < want < runaway
    ax = figs["cyclic_onset_q_eps_a"].axes[0]
    assert ax.get_xscale() == "symlog" and ax.xaxis.get_transform().linthresh == want
    ax = figs["cyclic_onset_eps_a_N"].axes[0]
    assert ax.get_yscale() == "symlog" and ax.yaxis.get_transform().linthresh == want
    assert f"linear within ±{want:g} %" in figs["cyclic_onset_q_eps_a"].get_suptitle()


def test_a_large_programme_gets_one_figure_per_e0(drawn, monkeypatch):
    """More rows than MAX_ROWS: a page per e0 (split every MAX_ROWS rows), named _1, _2, ...; the report's
    caption of a page is its figure's."""
    summary, data, exps, _ = drawn
    monkeypatch.setattr(PC, "MAX_ROWS", 1)
    figs = PC.onset_figures("t", summary, data, exps)
    assert sorted(figs) == sorted(f"{n}_{k}" for n in ONSET for k in (1, 2, 3))
    assert [sorted(_panels(figs[f"cyclic_onset_q_p_{k}"])) for k in (1, 2, 3)] == [["SJT-02"], ["SJT-01"],
                                                                                  ["SJT-05"]]
    assert caption("cyclic_onset_q_p_2") == caption("cyclic_onset_q_p") != ""


def test_no_cyclic_figures_for_monotonic_tests():
    """A drained triaxial test draws no cyclic figure, and onset_figures draws nothing for it."""
    ea = np.linspace(0, 0.1, 50)
    df = pd.DataFrame({"step": 1, "eps_a": ea, "eps_v": 0.1 * ea, "q_kPa": 300 * ea / (0.01 + ea),
                       "p_kPa": 100 + 100 * ea / (0.01 + ea), "e": 0.7 - 0.1 * ea, "sigma_1_kPa": 100.0,
                       "sigma_2_kPa": 100.0, "sigma_3_kPa": 100.0})
    summary = {"config": {"title": "m", "tests": [{"name": "d", "steps": [{"kind": "triaxial"}]}]},
               "tests": [{"name": "d", "status": "completed"}]}
    figs = P.programme_figures(summary, {"d": df}, {})
    assert figs and not [n for n in figs if n.startswith("cyclic")]
    assert PC.onset_figures("m", summary, {"d": df}, {}) == {}


def test_a_test_without_an_onset_block_keeps_the_older_figures(drawn):
    """Beside the onset tests, a cyclic test without an onset block (no N column, no N_L in summary) is
    drawn in the older figures alone, with their own N and N_L; the onset tests only in theirs."""
    summary, data, exps, _ = drawn
    N = np.linspace(0.0, 3.0, 121)
    q = 20 * (2 / np.pi) * np.arcsin(np.sin(2 * np.pi * N))
    df = pd.DataFrame({"step": 1, "eps_a": 1e-4 * np.sin(2 * np.pi * N), "q_kPa": q, "p_kPa": 100 - 10 * N,
                       "u_kPa": 10 * N, "sigma_1_kPa": 100 - 10 * N + q, "sigma_2_kPa": 100 - 10 * N,
                       "sigma_3_kPa": 100 - 10 * N, "e": 0.8, "eps_v": 0.0})
    step = {"kind": "cyclic_triaxial", "drainage": "undrained", "control": "stress", "amplitude_q_kPa": 20.0}
    mixed = json.loads(json.dumps(summary))
    mixed["config"]["tests"].append({"name": "plain", "steps": [step]})
    mixed["tests"].append({"name": "plain", "status": "completed"})
    figs = P.programme_figures(mixed, {**data, "plain": df}, exps)
    assert set(OLD) | set(ONSET) <= set(figs)
    drawn_old = {ln.get_label() for ln in figs["cyclic_ru_N"].axes[0].get_lines()}
    assert "plain" in drawn_old and not drawn_old & set(NAMES)
    assert sorted(_panels(figs["cyclic_onset_ru_N"])) == sorted(NAMES)


def test_report_includes_the_onset_figures_with_captions(run_dir, tmp_path):
    """granlab report: every onset figure and CSR-N_L in the page, each with its caption."""
    (page,) = write_report(run_dir, tmp_path / "r")
    text = page.read_text()
    for name in ONSET + ["cyclic_csr_N_L"]:
        assert f"id='fig-{name}'" in text
        assert caption(name) and f"<b>{name}</b>: {html.escape(caption(name))}</figcaption>" in text
