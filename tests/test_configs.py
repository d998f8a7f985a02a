"""Every bundled config runs to completion and its summary is sane (paper section 6)."""

from pathlib import Path

import numpy as np
import pytest

from granlab import config as C
from granlab.driver import run_test
from granlab.io import summarize

CONFIGS = Path(__file__).resolve().parent.parent / "configs"


def run_all(name):
    cfg = C.load_config(CONFIGS / name)
    out = {}
    for t in cfg.tests:
        res = run_test(cfg, t)
        assert res.completed, f"{t.name}: {res.reason}"
        assert np.all(np.isfinite(res.data.drop(columns=[c for c in ("b",) if c in res.data]).to_numpy(float)))
        out[t.name] = (res, summarize(res))
    return out


def test_quickstart():
    out = run_all("quickstart.yaml")
    (res, s), = out.values()
    assert s["peak_q_kPa"] > s["final_q_kPa"]  # dense: peak then softening
    assert s["final_eps_v"] < 0  # and dilation


@pytest.mark.slow
def test_hostun_programme():
    out = run_all("hostun_drained.yaml")
    dense = out["hostun_p100_e0.550"][1]
    assert dense["peak_q_kPa"] > 1.15 * dense["final_q_kPa"] and dense["final_eps_v"] < 0
    for loose in ("hostun_p400_e0.722", "hostun_p800_e0.722"):
        res, s = out[loose]
        q = res.data["q_kPa"].to_numpy()
        assert s["final_eps_v"] > 0  # contracts
        assert q[-1] >= 0.98 * q.max()  # hardens to the end
    for res, s in out.values():  # all approach constant q and e
        d = res.data
        tail = d[d["eps_a"] >= d["eps_a"].iloc[-1] - 0.02]
        assert np.ptp(tail["q_kPa"]) < 0.05 * abs(s["final_q_kPa"])
        assert np.ptp(tail["e"]) < 0.01


@pytest.mark.slow
def test_cambria_programme():
    out = run_all("cambria_drained.yaml")
    for p in (50, 100, 200, 400):
        r0, s0 = out[f"cambria_p{p}_w0"]
        r90, s90 = out[f"cambria_p{p}_w90"]
        # loading parallel to deposition is stiffer in q ...
        q0 = np.interp(0.01, r0.data["eps_a"], r0.data["q_kPa"])
        q90 = np.interp(0.01, r90.data["eps_a"], r90.data["q_kPa"])
        assert q0 > q90
        # ... and more dilative
        assert s0["final_eps_v"] < s90["final_eps_v"]
        assert s0["final_e"] > s90["final_e"]


@pytest.mark.slow
def test_b_series():
    out = run_all("true_triaxial_b_series.yaml")
    etas = [out[f"b{b:.2f}"][1]["final_eta"] for b in (0.0, 0.25, 0.5, 0.75, 1.0)]
    # the mobilised stress ratio falls from compression (b = 0) to b = 1
    assert etas[0] > etas[-1]
    for name, (res, s) in out.items():
        assert np.allclose(res.data["p_kPa"], 200.0, atol=0.01)


@pytest.mark.slow
def test_cyclic_to_liquefaction():
    out = run_all("cyclic_undrained.yaml")
    (res, s), = out.values()
    d = res.data
    assert d["u_kPa"].max() > 0.5 * 100  # pore pressure builds up
    # reversals land on the amplitude; where the sample starts to flow, the last
    # landing can keep an overshoot of a few tenths of a kPa
    amp = 7.0  # configs/cyclic_undrained.yaml
    assert np.max(np.abs(d["q_kPa"])) <= amp * 1.01
    assert np.sum(np.isclose(np.abs(d["q_kPa"]), amp, rtol=1e-5)) >= 10  # five cycles and more
    assert s["final_p_kPa"] < 0.5 * 100


@pytest.mark.slow
def test_karlsruhe_programmes_run_and_plot(tmp_path):
    """The Karlsruhe programmes (provisional sand set) run, report NRMSE against the
    measurements, and granlab plot lays the measured curves over the simulated ones."""
    import json

    import pandas as pd
    from typer.testing import CliRunner

    from granlab.cli import app
    from granlab.plot import load_experiments, load_results, programme_figures

    runner = CliRunner()
    for name in ("karlsruhe_drained", "karlsruhe_undrained"):
        out = tmp_path / name
        r = runner.invoke(app, ["run", str(CONFIGS / f"{name}.yaml"), "--out", str(out)])
        assert r.exit_code == 0, r.output
        summary = json.loads((out / "summary.json").read_text())
        for t in summary["tests"]:
            assert t["status"] in ("completed", "liquefied")
            assert all(np.isfinite(v) and v >= 0 for v in t["nrmse"].values()) and "q_kPa" in t["nrmse"]
        r = runner.invoke(app, ["plot", str(out), "--out", str(tmp_path / f"{name}_fig")])
        assert r.exit_code == 0, r.output
        assert (tmp_path / f"{name}_fig" / "q_eps_a.png").stat().st_size > 10_000
        summary, data = load_results(out)
        figs = programme_figures(summary, data, load_experiments(summary))
        ax = figs["q_eps_a"].axes[0]
        first = summary["tests"][0]
        meas = pd.read_csv(first["experiment"])
        mk = [ln for ln in ax.lines if ln.get_label() == f"{first['name']} (measured)"][0]
        # thinned to a readable density: a subset of the measured points, first and last kept
        xs, ys, mx, my = 100 * meas["eps_a"].to_numpy(), meas["q_kPa"].to_numpy(), mk.get_xdata(), mk.get_ydata()
        idx, start = [], 0
        for a, b in zip(mx, my):  # each marker a measured row after the previous one (rows may repeat)
            idx.append(start + int(np.flatnonzero((xs[start:] == a) & (ys[start:] == b))[0]))
            start = idx[-1] + 1
        assert idx[0] == 0 and (xs[idx[-1]], ys[idx[-1]]) == (xs[-1], ys[-1])
