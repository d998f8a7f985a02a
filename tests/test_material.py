"""The material point: equilibrium at convergence, tangent, objectivity, a dense
sample through its peak, and step-size convergence."""

import numpy as np
import pytest

from granlab.micromech import Material, Numerics

from .conftest import HOSTUN
from .helpers import drained_triaxial


def test_constraints_hold_at_every_increment(hostun):
    """Along a plastic drained path, at every converged increment:
    (i) every contact force equals the statically localized stress,
    (ii) the contact displacements average to the imposed strain."""
    out, states = drained_triaxial(hostun, 100.0, 0.6, 1e-3, 12, record_states=True)
    cp = hostun.coupling
    for prev, st in zip(states[:-1], states[1:]):
        NV = hostun.contacts_per_volume(prev.e)  # the increment used N/V at its start
        c = 1.0 / (NV * hostun.params.d50)
        f = np.concatenate([st.fn[:, None], st.fr], axis=1)
        f_loc = np.einsum("aij,j->ai", c * cp.L, st.sigma)
        # equilibrium tolerance 1e-9 of max |R| / mean f_n
        assert np.max(np.abs(f - f_loc)) <= 2e-9 * np.mean(prev.fn)
        eps = np.einsum("aij,aj->i", cp.G, st.dd_last)
        assert np.allclose(eps, st.deps_last, rtol=0, atol=1e-13)
    assert np.any([s.fn.size for s in states])
    assert out[-1, 2] > 100.0  # it did shear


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
    """Dense Hostun (Table 2, e0 = 0.55, p0 = 100 kPa), drained to 25 %: passes its peak
    and ends near the critical state (q/p and e nearly stationary)."""
    mat = Material.from_params(**HOSTUN)
    out = drained_triaxial(mat, 100.0, 0.55, 1e-3, 250)
    q, e, p = out[:, 2], out[:, 3], out[:, 1]
    ipk = int(np.argmax(q))
    assert 0 < ipk < len(q) - 50
    assert q[ipk] > 1.2 * q[-1]  # softening
    assert e[-1] > e[0]  # dilation
    # near critical state over the last 5 % of strain: q/p changes by < 1 %, e by < 0.01
    tail = slice(-50, None)
    eta = q / p
    assert np.ptp(eta[tail]) / eta[-1] < 0.01
    assert np.ptp(e[tail]) < 0.01
    ec = mat.critical_void_ratio(p[-1])
    assert abs(e[-1] - ec) < 0.03


@pytest.mark.slow
def test_step_size_convergence():
    """Halving the strain increment: dense Hostun, drained, to 10 %.

    Measured (this test prints them): errors of q and e against a reference at
    d_eps = 1.25e-4, at d_eps = 2e-3, 1e-3, 5e-4.  The scheme is first order in the
    increment (backward-Euler contact return, explicit critical-state bounds):
    observed order of q in L-infinity ~ 1 (0.8-1.2 accepted)."""
    mat = Material.from_params(**HOSTUN)
    eps_end = 0.10
    ref = drained_triaxial(mat, 100.0, 0.6, 1.25e-4, int(round(eps_end / 1.25e-4)))
    errs = []
    for d in (2e-3, 1e-3, 5e-4):
        out = drained_triaxial(mat, 100.0, 0.6, d, int(round(eps_end / d)))
        qi = np.interp(out[:, 0], ref[:, 0], ref[:, 2])
        ei = np.interp(out[:, 0], ref[:, 0], ref[:, 3])
        errs.append((np.max(np.abs(out[:, 2] - qi)) / np.max(ref[:, 2]), np.max(np.abs(out[:, 3] - ei))))
    errs = np.array(errs)
    order = np.log2(errs[:-1, 0] / errs[1:, 0])
    print("relative q errors", errs[:, 0], "e errors", errs[:, 1], "orders", order)
    assert np.all(errs[1:, 0] < errs[:-1, 0])
    assert np.all((order > 0.8) & (order < 1.2))
    # halving from 1e-3 to 5e-4 changes q by less than 2 % of peak and e by less than 0.005
    assert errs[1, 0] < 0.02 and errs[1, 1] < 0.005
