"""experiments/karlsruhe_elastic.py, the first stage of the two-stage Karlsruhe calibration: its
measured unloading branch is the file's own (read here independently with the csv module), and
its score is the RMS of the recovered strain over the measured one at the end of the branch."""

import csv
import importlib.util
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
spec = importlib.util.spec_from_file_location("karlsruhe_elastic", ROOT / "experiments" / "karlsruhe_elastic.py")
KE = importlib.util.module_from_spec(spec)
spec.loader.exec_module(KE)


@pytest.mark.parametrize("name", ["OE1", "OE12"])
def test_the_unloading_branch_is_the_files_own(name):
    with open(ROOT / "experiments" / "karlsruhe_fine_sand" / f"{name}.csv") as f:
        rows = [(float(r["eps_a"]), float(r["sigma_1_kPa"]), float(r["e"])) for r in csv.DictReader(
            line for line in f if not line.startswith("#"))]
    s = [r[1] for r in rows]
    i = s.index(max(s))
    j = i + s[i:].index(min(s[i:]))
    want = [(r[1], rows[i][0] - r[0]) for r in rows[i:j + 1] if r[1] >= KE.UNLOAD_TO_KPA]
    meas, s_max, e_peak = KE.measured(name)
    assert s_max == max(s) and e_peak == rows[i][2]
    assert np.column_stack([meas["sigma_1_kPa"], meas["eps_rec"]]) == pytest.approx(np.array(want))
    assert meas["eps_rec"].iloc[0] == 0.0 and np.all(np.diff(meas["sigma_1_kPa"].to_numpy()) <= 0.0)


def test_the_score_is_zero_for_the_measurement_itself_and_grows_with_a_scaled_one():
    meas, _, _ = KE.measured("OE5")
    s, r = meas["sigma_1_kPa"].to_numpy(), meas["eps_rec"].to_numpy()
    assert KE.score((s, r), meas) == pytest.approx(0.0, abs=1e-12)
    # a simulation recovering 1.5 times the measured strain: RMS 0.5 r over max r
    want = 0.5 * np.sqrt(np.mean(r ** 2)) / r.max()
    assert KE.score((s, 1.5 * r), meas) == pytest.approx(want, rel=1e-9)
