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
    # the reference checked against itself at twice its increment: smaller than any setting
    assert ref["self_check_2x_d_eps"]["err_q_max"] < tri["err_q_max"].min()
    assert "fastest setting" in r.output
    rep = (out / "report.md").read_text()
    assert "### small" in rep and "adaptive 0.01" in rep
