"""The comparison metric (granlab.analysis.compare.nrmse_to_end), the one of granlab run,
granlab calibrate and experiments/karlsruhe_validation.py: measured points up to the test's
configured end, the simulation's last value held where it stopped, normalised by the measured
range of the whole curve."""

import math

import numpy as np
import pandas as pd
import pytest

from granlab.analysis import compare as CM
from granlab.calibrate import objective as OBJ

X = np.array([0.0, 0.05, 0.10, 0.15, 0.20, 0.25])
Y = np.array([0.0, 50.0, 80.0, 90.0, 100.0, 100.0])


def test_pinned_against_a_hand_computed_value():
    """Simulation stopped at 10 %: (0, 40, 60); configured end 20 %.  Compared points
    x = 0 ... 0.20 (five), simulation there 0, 40, 60, 60, 60 (held), errors 0, -10, -20,
    -30, -40: RMS = sqrt(3000 / 5) = 24.4949 kPa; measured range of the whole curve 100 kPa."""
    xs, ys = np.array([0.0, 0.05, 0.10]), np.array([0.0, 40.0, 60.0])
    assert CM.nrmse_to_end(xs, ys, X, Y, 0.20) == pytest.approx(math.sqrt(600.0) / 100.0, rel=1e-12)
    # without an end: the whole measured curve (six points, the last error -40 again)
    assert CM.nrmse_to_end(xs, ys, X, Y) == pytest.approx(math.sqrt(4600.0 / 6) / 100.0, rel=1e-12)


def test_an_early_stop_cannot_score_better_than_a_completed_run():
    """A simulation exact up to where it stops (0.5 %) against one that completes 5 % off
    everywhere: the early stop must score worse (scored on its common range only, it would get 0)."""
    x = np.linspace(0.0, 0.25, 126)
    meas = 600.0 * (1.0 - np.exp(-x / 0.02)) + 20.0
    xs = np.linspace(0.0, 0.20, 401)
    done = 1.05 * (600.0 * (1.0 - np.exp(-xs / 0.02)) + 20.0)
    early = xs <= 0.005
    y_early = 600.0 * (1.0 - np.exp(-xs[early] / 0.02)) + 20.0
    s_done = CM.nrmse_to_end(xs, done, x, meas, 0.20)
    s_early = CM.nrmse_to_end(xs[early], y_early, x, meas, 0.20)
    assert s_early > s_done > 0
    # the same simulation truncated anywhere scores no better than when it completes, for a
    # simulation that matches the measurement
    exact = 600.0 * (1.0 - np.exp(-xs / 0.02)) + 20.0
    for cut in (0.001, 0.01, 0.05, 0.1, 0.15):
        k = xs <= cut
        assert CM.nrmse_to_end(xs[k], exact[k], x, meas, 0.20) > CM.nrmse_to_end(xs, exact, x, meas, 0.20)


def test_compare_takes_the_end_explicitly_or_from_the_simulation_and_flips_extension():
    sim = pd.DataFrame({"eps_a": [0.0, 0.05, 0.10], "q_kPa": [0.0, 40.0, 60.0]})
    exp = pd.DataFrame({"eps_a": X, "q_kPa": Y})
    want = math.sqrt(600.0) / 100.0
    assert CM.compare(sim, exp, end=0.20)["q_kPa"] == pytest.approx(want, rel=1e-12)
    sim.attrs["eps_a_end"] = 0.20
    assert CM.compare(sim, exp)["q_kPa"] == pytest.approx(want, rel=1e-12)
    # extension: abscissa -eps_a, the end negative as configured
    ext_sim = pd.DataFrame({"eps_a": [0.0, -0.05, -0.10], "q_kPa": [0.0, -40.0, -60.0]})
    ext_exp = pd.DataFrame({"eps_a": -X, "q_kPa": -Y})
    assert CM.compare(ext_sim, ext_exp, end=-0.20)["q_kPa"] == pytest.approx(want, rel=1e-12)
    assert CM.compare(sim.iloc[:0], exp) == {}


def test_calibrate_scores_with_the_same_function():
    sim = pd.DataFrame({"eps_a": [0.0, 0.05, 0.10], "q_kPa": [0.0, 40.0, 60.0], "eps_v": [0.0, 0.0, 0.0]})
    exp = pd.DataFrame({"eps_a": X, "q_kPa": Y, "eps_v": 0.001 * X})
    errs = OBJ.curve_errors(sim, exp, ["q_kPa", "eps_v"], end=0.20)
    cm = CM.compare(sim, exp, end=0.20)
    assert errs["q_kPa"] == (pytest.approx(cm["q_kPa"], rel=1e-15), 5)
    assert errs["eps_v"][0] == pytest.approx(cm["eps_v"], rel=1e-15)


def test_configured_end_is_the_last_steps_axial_strain_target():
    from pathlib import Path

    from granlab import config as C
    cfg = C.load_config(Path(__file__).resolve().parent.parent / "configs" / "karlsruhe_undrained.yaml")
    ends = {t.name: CM.configured_end(t) for t in cfg.tests}
    assert ends["TMU11"] == pytest.approx(-0.2074)
    assert all(v is not None for v in ends.values())
    sim = pd.DataFrame({"eps_a": [0.0, 0.01, 0.02]})
    assert CM.scoring_end(sim, -0.2074, True) == -0.2074       # the configured end wins
    assert CM.scoring_end(sim, None, True) == 0.02             # no strain target: where a completed run ended
    assert CM.scoring_end(sim, None, False) is None            # ... and the whole measured curve for an early stop
