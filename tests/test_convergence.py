"""granlab convergence: the study's outputs and the error behaviour it must show."""

import json

import numpy as np
import pandas as pd
import yaml
from typer.testing import CliRunner

from granlab import config as C
from granlab.cli import app


def test_convergence_command(tmp_path):
    cfg = tmp_path / "c.yaml"
    sand = yaml.safe_load(open(C.REPO_SANDS / "hostun.yaml"))
    cfg.write_text(yaml.safe_dump({"sand": sand, "tests": [
        {"name": "small", "initial": {"p_kPa": 100, "e0": 0.6},
         "steps": [{"kind": "triaxial", "until": {"eps_a": 0.02}}]}]}))
    out = tmp_path / "conv"
    r = CliRunner().invoke(app, ["convergence", str(cfg), "--out", str(out), "--d-eps", "2e-3", "--d-eps", "1e-3",
                                 "--d-eps", "5e-4", "--error-tol", "1e-2", "--error-tol", "1e-3",
                                 "--rule", "bazant_oh_37", "--reference-rule", "bazant_oh_37",
                                 "--reference-d-eps", "2.5e-5", "--target", "0.02"])
    assert r.exit_code == 0, r.output
    df = pd.read_csv(out / "convergence.csv")
    assert set(df.columns) >= {"test", "rule", "d_eps", "equilibrium_tol", "time_s", "err_q_rms", "err_q_max",
                               "err_e_rms", "err_e_max", "status"}
    fixed = (df["step_control"] == "fixed") & (df["equilibrium_tol"] == 1e-9)
    tri = df[fixed & (df["rule"] == "bazant_oh_37")].sort_values("d_eps")
    # same rule as the reference: only the time-integration error is left, and it
    # shrinks with the increment (first order: about halves)
    rms = tri["err_q_rms"].to_numpy()
    assert np.all(np.diff(rms) > 0)
    assert 1.3 < rms[1] / rms[0] < 3.5
    # the tolerance sweep at the default increment: 1e-6 vs 1e-9 differ by far less than
    # the discretisation error
    base = C.NumericsConfig()
    same = (df["rule"] == base.rule) & (df["step_control"] == base.step_control) & (df["d_eps"] == base.d_eps)
    if base.step_control == "adaptive":
        same &= df["error_tol"] == base.error_tol
    tol = df[same]
    assert len(tol) == 2 and np.ptp(tol["err_q_max"]) < 0.1 * tol["err_q_max"].max()
    # adaptive increments: a tighter error tolerance gives a smaller error with more increments
    # (errors of 0.2-0.5 %: the reference's increment is small enough to resolve them; at
    # 1.25e-4 its own error was of the same size)
    ad = df[(df["step_control"] == "adaptive") & (df["equilibrium_tol"] == 1e-9)].sort_values("error_tol")
    assert ad["err_q_rms"].iloc[0] < ad["err_q_rms"].iloc[1]
    assert ad["increments"].iloc[0] > ad["increments"].iloc[1]
    # the reference rule is the swept rule: both error measures coincide
    assert np.allclose(df["int_err_q_max"], df["err_q_max"])
    assert (out / "work_precision_small.png").stat().st_size > 5000
    ref = json.loads((out / "reference.json").read_text())["small"]
    # the fine run is off the extrapolated reference by less than any setting is
    assert ref["extrapolated"] and ref["fine_run_error"]["err_q_max"] < tri["err_q_max"].min()
    assert "fastest setting" in r.output
    rep = (out / "report.md").read_text()
    assert "### small" in rep and "adaptive 0.01" in rep


def test_richardson_reference_removes_a_first_order_error():
    """y(d) = y* + c d (a first-order scheme's leading error) at d and 2 d: the extrapolation
    2 y(d) - y(2 d) gives y* at the fine run's strains, and the fine run alone beyond the
    coarse run's last strain."""
    from types import SimpleNamespace

    from granlab.analysis.convergence import extrapolated

    d = 1e-3
    x = np.arange(0.0, 0.05 + d / 2, d)
    exact = {"q_kPa": 100.0 + 3000.0 * x, "e": 0.6 - 0.5 * x}

    def run_at(step, xs):
        return SimpleNamespace(data=pd.DataFrame({"eps_a": xs, **{k: np.interp(xs, x, v) + 7.0 * step * (1 + 9 * (k == "q_kPa"))
                                                                  for k, v in exact.items()}}))

    fine, coarse = run_at(d, x), run_at(2 * d, x[:-10:2])
    ref = extrapolated(fine, coarse).data
    inside = x <= x[:-10:2][-1]
    for k, v in exact.items():
        assert np.allclose(ref[k][inside], v[inside], rtol=0, atol=1e-9)
        assert np.allclose(ref[k][~inside], fine.data[k][~inside], rtol=0, atol=0)
