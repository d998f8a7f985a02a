"""The adaptive increments' local error estimate against the true local error of backward Euler.

The true local error of one increment of size h from a committed state is measured
independently of the estimate: the same increment taken in 64 backward-Euler sub-increments
(whose own error is 64 times smaller) gives the exact end to within 2 %, and the estimate's
quantity, the stress error for the strain taken, is |(sigma_h - sigma_fine) - D (eps_h - eps_fine)| / p.
With the ratios alpha^b, alpha^d implicit (bounds_tol 0) the integrator is plain backward
Euler, whose local error is (1/2) sigma'' h^2."""

import numpy as np
import pytest
import yaml

from granlab import config as C
from granlab.driver import run as R
from granlab.driver.control import solve_mixed

SUBSTEPS = 64


def _config(scale: str):
    sand = yaml.safe_load(open(C.REPO_SANDS / "hostun.yaml"))
    return C.config_from_dict({
        "sand": {**sand, "parameters": {**sand["parameters"], "hardening_scale": scale, "hardening_memory": "none"}},
        "numerics": {"bounds_update": "implicit", "bounds_tol": 0.0},
        "tests": [{"name": "dense_p100", "initial": {"p_kPa": 100.0, "e0": 0.60},
                   "steps": [{"kind": "triaxial", "until": {"eps_a": 0.03}}]}]})


def _probe(monkeypatch, scale: str, at: int, sizes):
    """At the solve of increment number `at` (a committed state with a last increment), the
    driver's estimate and the true local error for increments of each size (fractions of the
    last committed one)."""
    cfg = _config(scale)
    orig = R._StepRun._solve
    calls, out = [0], []

    def solve(self, q_old, h_try, last):
        calls[0] += 1
        if calls[0] == at:
            t = self.t
            assert self.prev is not None
            p = q_old["p_kPa"]

            def inc(h, state, sigma, D):
                r = self.kind.restriction(t.ctx, h)
                return R._Solution(*solve_mixed(t.mat, state, sigma, r, D, tol=1e-10))

            for f in sizes:
                h = f * self.prev[2]
                one = inc(h, t.state, t.ctx.sigma, t.D)
                st, sig, D, deps = t.state, t.ctx.sigma, t.D, np.zeros(6)
                for _ in range(SUBSTEPS):
                    s = inc(h / SUBSTEPS, st, sig, D)
                    st, sig, D, deps = s.state, s.sigma, s.D, deps + s.deps
                true = float(np.abs((one.sigma - sig) - t.D @ (one.deps - deps)).max()) / p
                old = R.local_error(one.sigma - t.ctx.sigma, one.deps, t.D, p)
                out.append((f, self._error(one, p, h), true, old))
        return orig(self, q_old, h_try, last)

    monkeypatch.setattr(R._StepRun, "_solve", solve)
    res = R.run_test(cfg, cfg.tests[0])
    assert res.status == "completed", res.reason
    assert len(out) == len(sizes)
    return out


@pytest.mark.parametrize("scale, at", [("m_kr_over_fn", 20), ("m_kr_over_fn", 60), ("kr_over_fn", 40)])
def test_estimate_is_the_true_local_error(monkeypatch, scale, at):
    for f, est, true, old in _probe(monkeypatch, scale, at, (0.25, 0.5, 1.0, 2.0)):
        assert 0.6 * true <= est <= 1.6 * true, (f, est, true)


def test_the_algorithmic_tangent_alone_is_first_order(monkeypatch):
    """Why the estimate predicts the forward step from the last increment: with the algorithmic
    tangent of the last increment as the forward step (the estimate before), the estimate of a
    small increment is far above its true error and falls only in proportion to h."""
    out = _probe(monkeypatch, "m_kr_over_fn", 20, (0.0625, 0.125))
    (f1, est1, true1, old1), (f2, est2, true2, old2) = out
    assert true2 / true1 > 3.0  # the true local error is second order: x4 per doubling
    assert est2 / est1 > 3.0
    assert old1 > 3.0 * true1 and old2 / old1 < 2.5
