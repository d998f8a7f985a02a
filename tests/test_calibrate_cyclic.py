"""granlab calibrate on cyclic tests (docs/calibration.md, "Cyclic tests"): the objective's N_L and ru_N terms
against hand computations, the mixed objective with a monotonic test, synthetic recovery from cyclic
measurements made by the model itself, and the refusals of cyclic objectives that cannot be scored.

The synthetic tests use the no-memory Toyoura sand (configs/sands/toyoura_calibrated_m_kr_over_fn.yaml) on
loose samples (e0 = 0.93-0.95, p' = 100 kPa) under undrained cycles of q_cyc = 45-65 kPa, where it reaches its
onset (DA of 5 %) in 3.7-7.7 cycles at 21 directions (bazant_oh_21): a run takes 0.1-0.3 s.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from granlab import config as C
from granlab.calibrate import objective as OBJ
from granlab.calibrate.schema import load_calibration
from granlab.cyclic import run_cycling
from granlab.driver import run_test

from .test_calibrate import COLUMNS, NUMERICS, _test

SAND = "toyoura_calibrated_m_kr_over_fn"
TRUE = C.load_sand(C.REPO_SANDS / f"{SAND}.yaml").parameters.model_dump(by_alias=True)


def _cyclic_test(name, e0, amp, cycles=12):
    """An undrained stress-controlled cyclic test from p' = 100 kPa, with an onset block, to its onset (DA or SA of
    5 %, liquefaction) or its cycle cap."""
    step = {"kind": "cyclic_triaxial", "drainage": "undrained", "control": "stress", "amplitude_q_kPa": amp,
            "onset": {}, "until": {"cycles": cycles, "eps_a_da": 0.05, "eps_a_sa": 0.05, "liquefaction": True}}
    return {"name": name, "initial": {"p_kPa": 100.0, "e0": e0}, "steps": [step]}


def write_measurement(res, path: Path) -> None:
    """A run as a measured record: a cyclic one (a single cyclic step from the initial state) with N as the
    record's cycle column and r_u (granlab.cyclic.run_cycling), p_kPa and u_kPa as the bundled records have
    them; a monotonic one with the columns of test_calibrate."""
    if "onset" in res.meta:
        rec = run_cycling(res.rows, res.meta["onset"])
        assert len(rec["N"]) == len(res.data)  # one cyclic step from the initial state: every row is cycling
        df = pd.DataFrame({"eps_a": rec["eps_a"], "q_kPa": rec["q_kPa"], "p_kPa": res.data["p_kPa"],
                           "u_kPa": res.data["u_kPa"], "cycle": rec["N"], "ru": rec["ru"]})
    else:
        df = res.data[COLUMNS]
    df.to_csv(path, index=False, float_format="%.12g")


def make_cyclic_case(tmp: Path, params: dict, tests: list[dict], truth: dict | None = None,
                     optimizer: dict | None = None, **extra) -> Path:
    """Synthetic measurements of the given tests made with the sand's parameters (with ``truth`` replacing some),
    a run config naming them (with the bundled sand as it is) and a calibration config; its path."""
    sand = yaml.safe_load((C.REPO_SANDS / f"{SAND}.yaml").read_text())
    sand["parameters"].update(truth or {})
    cfg = C.config_from_dict({"title": "truth", "sand": sand, "numerics": NUMERICS, "tests": tests})
    for t in cfg.tests:
        res = run_test(cfg, t)
        assert res.completed, res.reason
        write_measurement(res, tmp / f"{t.name}.csv")
    run = {"title": "synthetic cyclic", "sand": SAND, "numerics": NUMERICS,
           "tests": [{**t, "experiment": {"path": f"{t['name']}.csv"}} for t in tests]}
    (tmp / "run.yaml").write_text(yaml.safe_dump(run, sort_keys=False))
    cal = {"title": "synthetic cyclic recovery", "run_config": "run.yaml", "parameters": params,
           "cyclic_curves": {"N_L": 1.0, "ru_N": 1.0},
           "optimizer": {"population": 6, "budget": 18, "seed": 3, **(optimizer or {})}, **extra}
    path = tmp / "cal.yaml"
    path.write_text(yaml.safe_dump(cal, sort_keys=False))
    return path


FAST = _cyclic_test("C2", 0.93, 65)  # N_L = 3.7 (DA of 5 %), about 110 increments
RECOVERY_TESTS = [_cyclic_test("C1", 0.93, 50), FAST, _cyclic_test("C3", 0.95, 45), _cyclic_test("C4", 0.94, 55)]
E_REF_H = {"e_ref": {"lower": 0.935, "upper": 0.965, "start": 0.96},
           "h": {"lower": 600.0, "upper": 2500.0, "scale": "log", "start": 2000.0}}


def _starting_at_the_sand(params: dict) -> dict:
    """Free parameters with their bounds, starting at the sand's own values (the truth of the synthetic cases)."""
    return {k: {kk: vv for kk, vv in v.items() if kk != "start"} for k, v in params.items()}


# ------------------------------------------------------------------ the N_L and ru_N terms by hand
def test_log_nl_error_by_hand():
    """E = |log10(N_L,sim / N_L,meas)|: sim 2, measured 4 -> log10 2 = 0.30103, the same for 8 against 4 (a factor
    of 2 either way); an N_L of 0 (a run that flows at once) counts at 0.01 cycle: against 1, log10 100 = 2."""
    assert OBJ.log_nl_error(2.0, 4.0) == pytest.approx(0.30102999566, rel=1e-10)
    assert OBJ.log_nl_error(8.0, 4.0) == pytest.approx(0.30102999566, rel=1e-10)
    assert OBJ.log_nl_error(0.0, 1.0) == pytest.approx(2.0, rel=1e-12)
    assert OBJ.log_nl_error(4.0, 4.0) == 0.0


def test_a_run_at_its_cap_counts_at_the_cap_and_ru_n_by_hand(tmp_path):
    """A dense sample (e0 = 0.80) under +-20 kPa reaches no onset in its 3 cycles: its N_L counts at its cap,
    N_end = 2.75, so against a measured N_L of 5.5 its error is log10(5.5 / 2.75) = log10 2.  ru_N against a
    record of the run's own r_u + 0.05 at the run's own N, with a measured N_L of 2: 0.05 over the measured range of r_u
    before the onset, computed here with NumPy from the CSV."""
    from granlab.cyclic import Onset

    cfg = C.config_from_dict({"sand": yaml.safe_load((C.REPO_SANDS / f"{SAND}.yaml").read_text()),
                              "numerics": NUMERICS, "tests": [_cyclic_test("D", 0.80, 20.0, cycles=3)]})
    res = run_test(cfg, cfg.tests[0])
    assert res.completed, res.reason
    write_measurement(res, tmp_path / "D.csv")
    exp = pd.read_csv(tmp_path / "D.csv")
    exp["ru"] += 0.05
    errs = OBJ.cyclic_errors(res, exp, Onset(N_L=2.0, criterion="DA>=5%", N_flow=None, N_end=3.0),
                             {"N_L": 1.0, "ru_N": 1.0})
    assert errs["N_L"] == (pytest.approx(math.log10(2.75 / 2.0), rel=1e-12), 1)  # its cap N_end = 2.75 against 2
    before = exp[exp["cycle"] < 2.0]
    assert errs["ru_N"][1] == len(before) > 10
    assert errs["ru_N"][0] == pytest.approx(0.05 / np.ptp(before["ru"]), rel=1e-9)
    capped = OBJ.cyclic_errors(res, exp, Onset(5.5, "DA>=5%", None, 6.0), {"N_L": 1.0})
    assert capped == {"N_L": (pytest.approx(math.log10(2.0), rel=1e-12), 1)}
    assert exp["cycle"].iloc[-1] == pytest.approx(2.75, abs=1e-9)  # the cap: cycles 3 ends at N = 3 - 1/4


def test_a_record_made_by_the_model_scores_zero_at_its_parameters(tmp_path):
    """The synthetic record of C2 scored at the parameters that made it: N_L and ru_N both zero (to the 12
    digits of the CSV), though the run's N holds over its last 26 rows, where it flows at N = N_L (so ru_N
    compares the rows before the onset only); at e_ref 0.3 % lower both are clearly not."""
    cal = make_cyclic_case(tmp_path, _starting_at_the_sand(E_REF_H), [FAST])
    prob = load_calibration(cal)
    at = OBJ.evaluate(prob, OBJ.start_unit(prob))
    assert at["status"] == OBJ.OK and at["objective"] < 1e-10
    p = prob.params[0]
    off = OBJ.evaluate(prob, [p.to_unit(0.997 * TRUE["e_ref"]), prob.params[1].to_unit(TRUE["h"])])
    assert off["status"] == OBJ.OK and off["objective"] > 0.01


# ------------------------------------------------------------------ mixed with a monotonic test
@pytest.mark.parametrize("form", ["mean_nrmse", "paper"])
def test_mixed_objective_is_the_weighted_mean_of_its_parts(tmp_path, form):
    """A drained monotonic test M1 (curves q_kPa, eps_v) and a cyclic test C2 (cyclic_curves N_L: 1, ru_N: 3),
    measured with h = 800 and scored at the sand's h = 1222.5, with test_weights M1: 2, C2: 1.  Each part is
    computed here: M1's NRMSEs by granlab.analysis.compare as granlab run scores them; C2's N_L error from the
    N_L of the run and of the record (granlab.cyclic, checked against the raw records in test_cyclic.py), its
    ru_N with np.interp at the measured N before the measured onset.  mean_nrmse: J = (2 J_M1 + J_C2) / 3 with
    J_t the weighted mean of a test's errors; paper: J = sqrt(2 S_M1 + S_C2), S_t the weighted sum of squared
    normalised differences (the N_L error one point)."""
    from granlab.analysis.compare import configured_end, curve_errors
    from granlab.cyclic import read_measured_onset, run_onset

    cal = make_cyclic_case(tmp_path, _starting_at_the_sand(E_REF_H), [_test("M1", 100.0, 0.80), FAST],
                           truth={"h": 800.0}, cyclic_curves={"N_L": 1.0, "ru_N": 3.0},
                           test_weights={"M1": 2.0, "C2": 1.0}, objective=form)
    prob = load_calibration(cal)
    got = OBJ.evaluate(prob, OBJ.start_unit(prob))
    assert got["status"] == OBJ.OK, got["reason"]
    m1, c2 = prob.base.tests
    r = run_test(prob.base, m1)
    e = curve_errors(r.data, pd.read_csv(tmp_path / "M1.csv"), ["q_kPa", "eps_v"], configured_end(m1), r.completed)
    r = run_test(prob.base, c2)
    n_sim = run_onset(r.rows, r.meta["onset"]).N_L
    n_meas = read_measured_onset(tmp_path / "C2.csv", 0.0).N_L
    e_nl = abs(math.log10(n_sim / n_meas))
    exp = pd.read_csv(tmp_path / "C2.csv")
    before = exp[exp["cycle"] < n_meas]
    sim = r.data
    N, ru = sim["N"].fillna(0.0).to_numpy(), ((sim["u_kPa"] - sim["u_kPa"].iloc[0]) / sim["p_kPa"].iloc[0]).to_numpy()
    d = (np.interp(before["cycle"], N, ru) - before["ru"]) / np.ptp(before["ru"])
    e_ru = math.sqrt(np.mean(d ** 2))
    assert e_nl > 0.01 and e_ru > 0.01  # h matters to both
    if form == "mean_nrmse":
        parts = {"M1": (e["q_kPa"][0] + e["eps_v"][0]) / 2, "C2": (e_nl + 3 * e_ru) / 4}
        want = (2 * parts["M1"] + parts["C2"]) / 3
    else:
        s = {"M1": e["q_kPa"][1] * e["q_kPa"][0] ** 2 + e["eps_v"][1] * e["eps_v"][0] ** 2,
             "C2": e_nl ** 2 + 3 * np.sum(d ** 2)}
        parts = {t: math.sqrt(v) for t, v in s.items()}
        want = math.sqrt(2 * s["M1"] + s["C2"])
    assert got["per_test"] == pytest.approx(parts, rel=1e-9)
    assert got["objective"] == pytest.approx(want, rel=1e-9)


# ------------------------------------------------------------------ refused up front
def _drop_onset(tmp: Path) -> None:
    run = yaml.safe_load((tmp / "run.yaml").read_text())
    del run["tests"][0]["steps"][0]["onset"]
    (tmp / "run.yaml").write_text(yaml.safe_dump(run, sort_keys=False))


def _drop_ru(tmp: Path) -> None:
    pd.read_csv(tmp / "C2.csv").drop(columns=["ru", "u_kPa"]).to_csv(tmp / "C2.csv", index=False)


@pytest.mark.parametrize("test, extra, edit, pattern", [
    (FAST, {}, _drop_onset, r"cal\.yaml: cyclic_curves: test 'C2' has no onset block in its cyclic_triaxial step "
                            r"\(.*run\.yaml: tests\[0\]\.steps\[0\]\.onset\); allowed: .*onset: \{\}"),
    (FAST, {"cyclic_curves": {"ru_N": 1.0}}, _drop_ru,
     r"cal\.yaml: cyclic_curves\.ru_N: the experiment of test 'C2' has no ru; allowed: a record with cycle, eps_a, "
     r"q_kPa, ru \(ru, or u_kPa and p_kPa"),
    (FAST, {"cyclic_curves": None}, None, r"cal\.yaml: cyclic_curves: not given, and test 'C2' is cyclic; allowed: "
                                          r"cyclic_curves with weights of N_L, ru_N"),
    (_cyclic_test("C2", 0.93, 50, cycles=2), {}, None,
     r"cal\.yaml: cyclic_curves: the experiment of test 'C2' reaches no onset \(ru>=0\.95, DA>=5%, SA>=5%, flow "
     r"instability\) in its 1\.75 cycles; allowed: a record that reaches its onset"),
    (FAST, {"cyclic_curves": {"N_L": 1.0, "q_kPa": 1.0}}, None,
     r"cal\.yaml: cyclic_curves\.q_kPa: unknown curve; allowed: N_L, ru_N$"),
    (FAST, {"curves": {"N_L": 1.0}}, None,
     r"cal\.yaml: curves\.N_L: unknown curve; allowed: q_kPa, sigma_ratio, eps_v, e, p_kPa, u_kPa \(N_L, ru_N go "
     r"in cyclic_curves\)"),
    (FAST, {"cyclic_curves": {"N_L": -1.0, "ru_N": 1.0}}, None, r"cal\.yaml: cyclic_curves\.N_L: weight -1; allowed: \[0, inf\)"),
    (FAST, {"test_weights": {"C9": 1.0}}, None, r"cal\.yaml: test_weights\.C9: unknown test \(not fitted\); allowed: C2$"),
    (FAST, {"test_weights": {"C2": 0.0}}, None,
     r"cal\.yaml: test_weights: every fitted test has weight zero; allowed: at least one weight > 0$"),
])
def test_cyclic_objectives_that_cannot_be_scored_are_refused(tmp_path, runner, test, extra, edit, pattern):
    """Each refusal is one line naming the calibration file and the field (the run config's onset field where the
    onset block is missing), from load_calibration and from granlab calibrate (exit 2, nothing written)."""
    from granlab.cli import app

    cal = make_cyclic_case(tmp_path, E_REF_H, [test])
    data = yaml.safe_load(cal.read_text())
    data.update(extra)
    data = {k: v for k, v in data.items() if v is not None}
    cal.write_text(yaml.safe_dump(data, sort_keys=False))
    if edit is not None:
        edit(tmp_path)
    with pytest.raises(C.ConfigError) as err:
        load_calibration(cal)
    msg = str(err.value)
    assert len(msg.splitlines()) == 1 and msg.startswith(str(cal)), msg
    assert re.search(pattern, msg), msg
    r = runner.invoke(app, ["calibrate", str(cal), "--out", str(tmp_path / "o")])
    assert r.exit_code == 2 and len(r.output.strip().splitlines()) == 1 and re.search(pattern, r.output.strip())
    assert not (tmp_path / "o" / "history.csv").exists()


# ------------------------------------------------------------------ synthetic recovery
@pytest.mark.slow
def test_cyclic_calibration_recovers_a_known_set(tmp_path, runner):
    """granlab calibrate with cyclic_curves {N_L: 1, ru_N: 1} on four synthetic cyclic tests made by the model
    with the sand's own e_ref = 0.9495 and h = 1222.5 (N_L 3.7-7.7 cycles), from (0.96, 2000), 90 evaluations:
    each free parameter within 5 % of its box (normalised coordinates; h on a log scale).  Measured: e_ref
    2.7 % and h 0.6 % of their boxes off at this seed (3.5 % and 0.3 % at seed 1); 60 evaluations leave e_ref
    5.1 % off, so the budget is what the tolerance needs, not more.  50-75 s."""
    from granlab.cli import app

    cal = make_cyclic_case(tmp_path, E_REF_H, RECOVERY_TESTS, optimizer={"budget": 90})
    r = runner.invoke(app, ["calibrate", str(cal), "--out", str(tmp_path / "out")])
    assert r.exit_code == 0, r.output
    prob = load_calibration(cal)
    assert set(prob.onsets) == {"C1", "C2", "C3", "C4"}
    assert all(2.0 < o.N_L < 10.0 for o in prob.onsets.values())
    best = C.load_sand(tmp_path / "out" / "best_sand.yaml").parameters.model_dump(by_alias=True)
    for p in prob.params:
        assert abs(p.to_unit(best[p.name]) - p.to_unit(TRUE[p.name])) < 0.05, (p.name, best[p.name], TRUE[p.name])
        assert abs(p.to_unit(p.start) - p.to_unit(TRUE[p.name])) > 0.2  # the start was away from the set
    h = pd.read_csv(tmp_path / "out" / "history.csv", comment="#")
    assert {"objective_C1", "objective_C4"} <= set(h) and (h["status"] == "ok").all()
    summ = json.loads((tmp_path / "out" / "best_fit" / "summary.json").read_text())
    assert all(t["N_L"] is not None and t["N_L_measured"] is not None for t in summ["tests"])
