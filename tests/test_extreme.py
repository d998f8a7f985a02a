"""Stiff and extreme cases (issue 5, part): each ends with a correct result, checked by an
invariant or a finer run, or with a typed, located error; never a NaN, never a hang."""

import copy

import numpy as np
import pytest
import yaml

from granlab import config as C
from granlab.driver import run_test

HOSTUN = yaml.safe_load(open(C.REPO_SANDS / "hostun.yaml"))
CAMBRIA = yaml.safe_load(open(C.REPO_SANDS / "cambria.yaml"))
TC5 = [{"kind": "triaxial", "until": {"eps_a": 0.05}}]


def run(sand=HOSTUN, initial=None, steps=TC5, numerics=None, fabric=None, **par):
    s = copy.deepcopy(sand)
    s["parameters"].update(par)
    data = {"sand": s, "numerics": numerics or {"d_eps": 1e-3},
            "tests": [{"name": "x", "initial": initial or {"p_kPa": 100, "e0": 0.6}, "steps": steps}]}
    if fabric:
        data["fabric"] = fabric
    cfg = C.config_from_dict(data)
    res = run_test(cfg, cfg.tests[0])
    num = res.data.drop(columns=[c for c in ("b",) if c in res.data]).to_numpy(float)
    assert np.all(np.isfinite(num)), "NaN or inf in the results"
    return res


def drained_invariants(d, s3):
    assert np.allclose(d["sigma_3_kPa"], s3, rtol=1e-5)
    assert np.allclose(np.diff(d["q_kPa"]), 3 * np.diff(d["p_kPa"]), atol=1e-5 * s3 * 3)


@pytest.mark.slow
@pytest.mark.parametrize("case", ["ne_0.95", "p0_10MPa", "e0_0.45", "a20_+0.6", "a20_-0.6", "cambria"])
def test_completes_with_invariants(case):
    kw = {"ne_0.95": dict(ne=0.95), "p0_10MPa": dict(initial={"p_kPa": 10000, "e0": 0.6}),
          "e0_0.45": dict(initial={"p_kPa": 100, "e0": 0.45}), "a20_+0.6": dict(fabric={"a20": 0.6}),
          "a20_-0.6": dict(fabric={"a20": -0.6}),
          "cambria": dict(sand=CAMBRIA, initial={"p_kPa": 100, "e0": 0.535})}[case]
    res = run(**kw)
    assert res.status == "completed", res.reason
    p0 = (kw.get("initial") or {"p_kPa": 100})["p_kPa"]
    drained_invariants(res.data, p0)
    assert res.data["q_kPa"].max() > 0.5 * p0  # it sheared


@pytest.mark.slow
def test_user_asks_one_percent_increments():
    """d_eps = 1 % (cut back where the material needs it): the end state agrees with a run
    at 1e-3 within the first-order error of the larger increment.  The scheme is first order
    with 0.33 % error in q at d_eps = 1e-3 (test_step_size_convergence), so about ten times
    that at 1e-2: 5 % of q allowed (measured 3.7 %).  e is off by more than that estimate
    (measured 0.0078 against ~0.0025 expected): the first 1 % increment jumps over the peak
    at 0.2 % and lands on another solution of the softening increment (see the note on
    2e-3 increments in test_step_size_convergence); 0.01 allowed, and the gap is an open
    point of adaptive increments."""
    big = run(numerics={"d_eps": 0.01})
    small = run(numerics={"d_eps": 0.001})
    assert big.status == small.status == "completed"
    qb, qs = big.data["q_kPa"].iloc[-1], small.data["q_kPa"].iloc[-1]
    assert abs(qb - qs) < 0.05 * qs
    assert abs(big.data["e"].iloc[-1] - small.data["e"].iloc[-1]) < 0.01


@pytest.mark.slow
@pytest.mark.parametrize("case", ["kn0_x0.001", "p0_1kPa"])
def test_failures_are_typed_and_located(case):
    """Cases the solver does not get through yet must stop with the step, strain, state and
    reason, keeping the finite rows computed so far."""
    kw = {"kn0_x0.001": dict(kn0_N_per_mm=0.417), "p0_1kPa": dict(initial={"p_kPa": 1, "e0": 0.6})}[case]
    res = run(**kw)
    if res.status == "failed":
        assert res.reason.startswith("step 1 (triaxial) stopped at eps_a = ")
        assert "p = " in res.reason and "e = " in res.reason
        assert len(res.data) >= 2
    else:  # once the solver copes, the drained invariants must hold
        drained_invariants(res.data, (kw.get("initial") or {"p_kPa": 100})["p_kPa"])


@pytest.mark.slow
def test_loose_undrained_static_liquefaction():
    """Hostun e0 = 0.95 (far looser than e_c(200 kPa) = 0.72) sheared undrained: p falls
    below the 1 kPa threshold and the test ends 'liquefied', isochoric to the end."""
    res = run(initial={"p_kPa": 200, "e0": 0.95}, numerics={"d_eps": 5e-4},
              steps=[{"kind": "triaxial", "drainage": "undrained", "until": {"eps_a": 0.2, "liquefaction": True}}])
    assert res.status == "liquefied", res.reason
    d = res.data
    assert d["p_kPa"].iloc[-1] < 1.0
    assert np.max(np.abs(d["eps_v"])) < 1e-12
    assert d["u_kPa"].iloc[-1] > 0.99 * 200
