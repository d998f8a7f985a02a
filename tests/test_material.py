"""The material point: equilibrium at convergence, tangent, objectivity, a dense
sample through its peak, and step-size convergence."""

import numpy as np
import pytest

from granlab.micromech import Material
from granlab.parameters import FORMER_DEFAULT_HARDENING

from .conftest import HOSTUN
from .helpers import drained_triaxial


@pytest.mark.parametrize("nv_update", ["implicit", "lagged"])
def test_constraints_hold_at_every_increment(nv_update):
    """Along a plastic drained path, at every converged increment:
    (i) every contact force equals the statically localized stress, with N/V at the end of
    the increment (implicit, the default) or at its start (lagged),
    (ii) the contact displacements average to the imposed strain,
    (iii) every contact lies on or inside its yield surface |f_r - f_n alpha| <= m f_n (the open
    wedge), and some lie on it."""
    from granlab.micromech.material import Numerics
    hostun = Material.from_params(numerics=Numerics(nv_update=nv_update), **HOSTUN)
    out, states = drained_triaxial(hostun, 100.0, 0.6, 1e-3, 12, record_states=True)
    cp = hostun.coupling
    for prev, st in zip(states[:-1], states[1:]):
        NV = hostun.contacts_per_volume(st.e if nv_update == "implicit" else prev.e)
        c = 1.0 / (NV * hostun.params.d50_mm)
        f = np.concatenate([st.fn[:, None], st.fr], axis=1)
        f_loc = np.einsum("aij,j->ai", c * cp.L, st.sigma)
        # equilibrium tolerance 1e-9 of max |R| / mean f_n
        assert np.max(np.abs(f - f_loc)) <= 2e-9 * np.mean(prev.fn)
        eps = np.einsum("aij,aj->i", cp.G, st.dd_last)
        assert np.allclose(eps, st.deps_last, rtol=0, atol=1e-13)
        F = np.hypot(*(st.fr - st.fn[:, None] * st.al[:, :2]).T) / (hostun.params.m * st.fn)
        assert np.all(F <= 1.0 + 1e-9)
    assert np.any(np.isclose(F, 1.0, rtol=0, atol=1e-9))  # plastic contacts on the surface
    assert out[-1, 2] > 100.0  # it did shear
    assert abs(states[-1].e - states[0].e) > 1e-4  # and N/V changed along the path


def test_macro_tangent_matches_finite_differences(hostun):
    _, states = drained_triaxial(hostun, 100.0, 0.6, 1e-3, 3, record_states=True)
    st = states[-1]
    deps = np.array([1e-3, -4e-4, -4e-4, 0, 0, 0])
    _, _, D, info = hostun.update(st, deps)
    assert info.n_plastic > 0
    Dfd = np.zeros((6, 6))
    for j in range(6):
        h = 1e-7
        dp, dm = deps.copy(), deps.copy()
        dp[j] += h
        dm[j] -= h
        Dfd[:, j] = (hostun.update(st, dp)[0] - hostun.update(st, dm)[0]) / (2 * h)
    # central differences at h = 1e-7 with an equilibrium tolerance of 1e-9: 1e-4 relative
    assert np.allclose(D, Dfd, rtol=1e-4, atol=1e-4 * np.max(np.abs(D)))


def test_objectivity_axes():
    """a20 = 0: the same drained triaxial path along x1, x2 or x3 gives the same
    history (the Bazant-Oh rule has cubic symmetry: equal to round-off)."""
    mat = Material.from_params(**HOSTUN)
    ref = drained_triaxial(mat, 100.0, 0.6, 1e-3, 15, axis=0)
    for axis in (1, 2):
        got = drained_triaxial(mat, 100.0, 0.6, 1e-3, 15, axis=axis)
        assert np.allclose(got, ref, rtol=1e-8, atol=1e-9)


def test_objectivity_fabric_rotation():
    """a20 != 0: omega = 90 deg (fabric rotated onto x2, load on x1) equals the
    unrotated fabric loaded along x2."""
    kw = {**HOSTUN, "a20": 0.3}
    rotated = drained_triaxial(Material.from_params(omega=90.0, **kw), 100.0, 0.6, 1e-3, 15, axis=0)
    along_x2 = drained_triaxial(Material.from_params(omega=0.0, **kw), 100.0, 0.6, 1e-3, 15, axis=1)
    assert np.allclose(rotated, along_x2, rtol=1e-8, atol=1e-9)
    parallel = drained_triaxial(Material.from_params(omega=0.0, **kw), 100.0, 0.6, 1e-3, 15, axis=0)
    assert not np.allclose(parallel[:, 2], rotated[:, 2], rtol=1e-3)  # anisotropy matters


@pytest.mark.slow
def test_dense_hostun_through_peak_to_critical_state():
    """Dense Hostun (Table 2, e0 = 0.55, p0 = 100 kPa), drained to 30 %: passes its peak
    and ends near the critical state (q/p and e nearly stationary)."""
    mat = Material.from_params(**HOSTUN)
    out = drained_triaxial(mat, 100.0, 0.55, 2.5e-4, 1200)
    q, e, p = out[:, 2], out[:, 3], out[:, 1]
    ipk = int(np.argmax(q))
    assert 0 < ipk < len(q) - 50
    assert q[ipk] > 1.2 * q[-1]  # softening
    assert e[-1] > e[0]  # dilation
    # approach to the critical state: over the last 5 % of strain, q changes at less
    # than a tenth of the rate it had on the softening branch (peak to 10 %); e
    # approaches more slowly (measured with the default law, which peaks at 2.3 %: q at 6 %
    # and e at 9 % of their softening-branch rates at 30 %; at 25 % q was still at 11 %)
    ea = out[:, 0]
    soft = (ea >= ea[ipk]) & (ea <= 0.10)
    tail = ea >= ea[-1] - 0.05
    rate = lambda y, m: abs(y[m][-1] - y[m][0]) / (ea[m][-1] - ea[m][0])  # noqa: E731
    assert rate(q, tail) < 0.1 * rate(q, soft)
    assert rate(e, tail) < 0.2 * rate(e, soft)
    ec = mat.critical_void_ratio(p[-1])
    assert abs(e[-1] - ec) < 0.03
    # halving the increment (2.5e-4 -> 1.25e-4) changes q by less than 1 % of the peak and e
    # by less than 1e-3 beyond 1 % strain (first-order scheme; with the default law the
    # change from 1e-3 to 5e-4 is 2.4 %, see test_step_size_convergence)
    half = drained_triaxial(mat, 100.0, 0.55, 1.25e-4, 2400)
    m = out[:, 0] >= 0.01
    qh = np.interp(out[m, 0], half[:, 0], half[:, 2])
    eh = np.interp(out[m, 0], half[:, 0], half[:, 3])
    assert np.max(np.abs(q[m] - qh)) < 0.01 * q[ipk]
    assert np.max(np.abs(e[m] - eh)) < 1e-3


@pytest.mark.slow
@pytest.mark.parametrize("law,steps,dq_max", [
    (FORMER_DEFAULT_HARDENING, (1e-3, 5e-4, 2.5e-4), 5e-3),
    # the default law hardens over a few per cent, with a stiff start after each contact's
    # reversal: measured orders 0.86 / 0.71 (q / e) at 1e-3 to 2.5e-4, 0.90 / 0.78 at 5e-4 to
    # 1.25e-4, 0.92 / 0.84 at 2.5e-4 to 6.25e-5, tending to 1; q differs by 0.68 % of its peak
    # and e by 2.0e-4 from 2.5e-4 to 1.25e-4
    ({}, (2.5e-4, 1.25e-4, 6.25e-5), 1e-2),
], ids=["kn_over_fn", "default"])
def test_step_size_convergence(law, steps, dq_max):
    """Halving the strain increment: dense Hostun (e0 = 0.6, p0 = 100 kPa), drained to 10 %.

    The order comes from successive differences, which needs no reference solution:
    for a scheme of order k, |y(d) - y(d/2)| / |y(d/2) - y(d/4)| -> 2^k.  Over eps_a >= 1 %
    (with kn_over_fn the first 1 % holds the sharp peak near 0.2 %).  Measured (2026-12-14,
    kn_over_fn): against a reference at d_eps = 6.25e-5 the L-inf errors of q were 0.33 %,
    0.15 %, 0.066 % of the peak at d_eps = 1e-3, 5e-4, 2.5e-4, and of e 2.5e-4, 1.1e-4, 4.8e-5:
    first order (1.1-1.2), as expected of the backward-Euler contact return with the
    critical-state bounds taken at the start of each increment.  (An increment of 2e-3 jumps
    across that peak in one step and can land on another solution of the softening increment:
    4 % error.)"""
    mat = Material.from_params(**HOSTUN, **law)
    eps_end = 0.10
    d0, d1, d2 = steps
    runs = {d: drained_triaxial(mat, 100.0, 0.6, d, int(round(eps_end / d))) for d in steps}
    grid = runs[d0][:, 0]
    m = grid >= 0.01

    def at(d, col):
        return np.interp(grid[m], runs[d][:, 0], runs[d][:, col])

    qpk = runs[d2][:, 2].max()
    dq = [np.max(np.abs(at(d0, 2) - at(d1, 2))) / qpk, np.max(np.abs(at(d1, 2) - at(d2, 2))) / qpk]
    de = [np.max(np.abs(at(d0, 3) - at(d1, 3))), np.max(np.abs(at(d1, 3) - at(d2, 3)))]
    order_q, order_e = np.log2(dq[0] / dq[1]), np.log2(de[0] / de[1])
    print("successive differences q", dq, "e", de, "orders", order_q, order_e)
    # first order: the ratio of successive differences is 2 (order 0.8-1.4 accepted)
    assert 0.8 < order_q < 1.4 and 0.8 < order_e < 1.4
    # the first halving changes q by less than dq_max of the peak and e by less than 5e-4
    assert dq[0] < dq_max and de[0] < 5e-4


@pytest.mark.parametrize("steps", [
    [{"kind": "triaxial", "until": {"eps_a": 0.05}}],
    [{"kind": "triaxial", "drainage": "undrained", "until": {"eps_a": 0.03}}],
    [{"kind": "true_triaxial", "b": 0.5, "until": {"eps_a": 0.03}}],
])
def test_compiled_increment_equals_the_general_solver(steps):
    """The compiled increment (granlab.micromech.increment) is the general solver's algorithm
    step by step: the same test through either, at fixed increments, gives the same rows.
    The two evaluate the same residual with different rounding, so their iterates may differ
    in the last digits; observed: 1e-16 in strains and e, 1e-12 kPa in stresses.  Bounds:
    1e-12 on strains and e, 1e-9 of p (the equilibrium tolerance) on stresses."""
    import dataclasses

    import yaml

    from granlab import config as C
    from granlab.driver import run_test
    from granlab.driver.run import build_material

    sand = yaml.safe_load(open(C.REPO_SANDS / "hostun.yaml"))
    # fixed increments: the rows of both are at the same strains by construction (adaptive sizes
    # would follow the last digits of each path's error estimate and move the rows apart)
    cfg = C.config_from_dict({"sand": sand, "numerics": {"step_control": "fixed", "d_eps": 1e-3},
                              "tests": [{"name": "t", "initial": {"p_kPa": 100, "e0": 0.6}, "steps": steps}]})
    out = []
    for compiled in (True, False):
        m = build_material(cfg, cfg.tests[0])
        m = Material.from_sand(m.params, m.fabric, m.omega, dataclasses.replace(m.numerics, compiled=compiled))
        res = run_test(cfg, cfg.tests[0], material=m)
        assert res.status == "completed", res.reason
        out.append(res)
    a, b = out
    assert len(a.rows) == len(b.rows)
    p_max = np.max(np.abs(b.column("p_kPa")))
    for col, atol in (("eps_a", 1e-12), ("eps_v", 1e-12), ("e", 1e-12), ("q_kPa", 1e-9 * p_max),
                      ("p_kPa", 1e-9 * p_max)):
        x, y = a.column(col), b.column(col)
        assert np.max(np.abs(x - y)) <= atol, (col, np.max(np.abs(x - y)))
