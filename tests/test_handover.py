"""The compiled increment hands an increment to the general solver only where that solver cannot
solve it either (its located failure is wanted): it takes the same Newton and minimum-norm steps
and accepts the same stalls (granlab/micromech/increment.py)."""

import pytest

from benchmarks.bench import cfg
from granlab.driver.run import run_test
from granlab.micromech import material as MM


@pytest.mark.parametrize("rule", ["lebedev_15", "bazant_oh_37"])
def test_no_increment_the_general_solver_solves_is_handed_over(monkeypatch, rule):
    outcomes = []
    general = MM.solve_increment

    def recorded(*args, **kwargs):
        try:
            out = general(*args, **kwargs)
        except Exception:
            outcomes.append("failed")
            raise
        outcomes.append("solved")
        return out

    monkeypatch.setattr(MM, "solve_increment", recorded)
    # fixed increments of 1e-3 to 5 %: with lebedev_15 some increments fail and are cut back
    c = cfg(rule=rule, d_eps=1e-3, eps_end=0.05, step_control="fixed")
    res = run_test(c, c.tests[0])
    assert res.completed, res.reason
    assert "solved" not in outcomes
    if rule == "lebedev_15":
        assert outcomes  # the cut-back increments: the general solver gives their located failure
