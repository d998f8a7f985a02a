"""The contact law on its own: elastic closed form, yield consistency, tangent,
plane isotropy of the vector form."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from granlab.micromech import Material
from granlab.micromech import contact as C

from .conftest import CAMBRIA, HOSTUN


def _params(**kw):
    return Material.from_params(**{**HOSTUN, **kw}).contact


def _state(n=1, fn=0.1, eta=(0.0, 0.0), al=(0.0, 0.0)):
    fn = np.full(n, fn)
    fr = np.tile(np.array(eta) * fn[0], (n, 1))
    return fn, fr, np.tile(np.array(al, dtype=float), (n, 1)), np.full(n, np.inf)


def _integrate(p, fn, fr, al, f0, dd, ab=0.8, ad=0.3):
    return C.integrate_with_tangent(p, fn, fr, al, f0, dd, ab, ad)


def test_elastic_normal_law_matches_ode():
    """n_e = 0.85 (Cambria): the closed form equals a tight ODE integration of
    df/d(delta) = k_n0 (f / f_ref)^n_e (tolerance: the ODE solver's rtol 1e-11)."""
    mat = Material.from_params(**CAMBRIA)
    p = mat.contact
    fn, fr, al, f0 = _state(fn=0.05)
    for dn in (2e-3, -1e-3):
        dd = np.array([[dn, 0.0, 0.0]])
        out = _integrate(p, fn, fr, al, f0, dd)
        sol = solve_ivp(lambda t, f: p.kn0 * (f / p.f_ref) ** p.ne, (0, dn), [0.05], rtol=1e-12, atol=1e-15)
        assert out[0][0] == pytest.approx(sol.y[0, -1], rel=1e-9)
        # tangent = k_n at the end force
        assert out[4][0, 0, 0] == pytest.approx(p.kn0 * (out[0][0] / p.f_ref) ** p.ne, rel=1e-6)


def test_plastic_state_on_yield_surface():
    p = _params()
    fn, fr, al, f0 = _state(n=3)
    dd = np.array([[1e-4, 2e-4, 0.0], [0.0, 1e-3, -5e-4], [-2e-5, 3e-3, 1e-3]])
    fn2, fr2, al2, _, K, info = _integrate(p, fn, fr, al, f0, dd)
    assert info.n_plastic == 3
    z = fr2 - fn2[:, None] * al2
    # the return solves the yield condition to the local tolerance (1e-11 scaled)
    assert np.allclose(np.linalg.norm(z, axis=1), p.m * fn2, rtol=1e-8)
    # back-ratio moves towards the bound along the slip direction
    s = z / np.linalg.norm(z, axis=1, keepdims=True)
    assert np.all(np.einsum("ai,ai->a", al2, s) > 0)


@pytest.mark.parametrize("kind", ["elastic", "plastic", "unloading"])
def test_tangent_matches_finite_differences(kind):
    p = _params()
    if kind == "elastic":
        fn, fr, al, f0 = _state(fn=0.1)
        dd = np.array([[1e-5, 1e-8, -2e-9]])
    elif kind == "plastic":
        fn, fr, al, f0 = _state(fn=0.1)
        dd = np.array([[2e-4, 6e-4, 3e-4]])
    else:  # on the yield surface, unloading in shear
        fn, fr, al, f0 = _state(fn=0.1)
        out = _integrate(p, fn, fr, al, f0, np.array([[0.0, 5e-4, 0.0]]))
        fn, fr, al, f0 = out[0], out[1], out[2], out[3]
        dd = np.array([[1e-5, -2e-6, 0.0]])
    fn2, fr2, _, _, K, _ = _integrate(p, fn, fr, al, f0, dd)
    Kfd = np.zeros((3, 3))
    for k in range(3):
        h = 1e-7 * max(np.max(np.abs(dd)), 1e-6)
        dp, dm = dd.copy(), dd.copy()
        dp[0, k] += h
        dm[0, k] -= h
        op, om = _integrate(p, fn, fr, al, f0, dp), _integrate(p, fn, fr, al, f0, dm)
        Kfd[0, k] = (op[0][0] - om[0][0]) / (2 * h)
        Kfd[1:, k] = (op[1][0] - om[1][0]) / (2 * h)
    # central differences with h ~ 1e-7 |dd|: truncation and round-off ~ 1e-6 relative
    assert np.allclose(K[0], Kfd, rtol=1e-5, atol=1e-5 * np.max(np.abs(Kfd)))


def test_vector_form_is_isotropic_in_the_contact_plane(rng):
    """Rotating the tangential force, back-ratio and slip by the same angle in the
    (s, t) plane rotates the result: the vector law has no preferred direction."""
    p = _params()
    fn, fr, al, f0 = _state(n=1, fn=0.12, eta=(0.1, 0.05), al=(0.095, 0.047))
    dd = np.array([[1e-4, 4e-4, -1e-4]])
    ref = _integrate(p, fn, fr, al, f0, dd)
    for th in rng.uniform(0, 2 * np.pi, 3):
        R = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
        ddr = dd.copy()
        ddr[0, 1:] = R @ dd[0, 1:]
        out = _integrate(p, fn, fr @ R.T, al @ R.T, f0, ddr)
        assert out[0][0] == pytest.approx(ref[0][0], rel=1e-10)
        assert np.allclose(out[1][0], R @ ref[1][0], rtol=1e-9, atol=1e-14)
        assert np.allclose(out[2][0], R @ ref[2][0], rtol=1e-9, atol=1e-14)


@pytest.mark.parametrize("law,counts", [
    (("kn_over_fn", "none"), (1, 2, 4, 8, 64)),
    # the default: hardening over the distance since the reversal, which starts at the floor
    # 0.01 m (stiff), so first order shows from 8 substeps on (measured: error ratios 0.66, 1.09,
    # 1.39, 1.62, 1.79, 1.86 from 1 to 64 substeps against 1024)
    (("m_kr_over_fn", "reversal"), (8, 16, 32, 64, 1024)),
])
def test_substeps_converge_to_the_same_state(law, counts):
    """Sub-dividing one increment (contact_substeps) converges at first order to the
    same end state: the backward-Euler return is consistent."""
    mat = Material.from_params(**HOSTUN, hardening_scale=law[0], hardening_memory=law[1])
    fn, fr, al, f0 = _state(fn=0.1)
    if law[1] == "reversal":
        al = np.zeros((1, 4))  # (alpha, alpha_in): a contact at a reversal
    dd = np.array([[1e-4, 1e-3, 0.0]])
    vals = []
    for n in counts:
        p = C.ContactParams(**{**mat.contact.__dict__, "substeps": n})
        vals.append(_integrate(p, fn, fr, al, f0, dd)[0][0])
    err = [abs(v - vals[-1]) for v in vals[:-1]]
    assert err[0] > err[1] > err[2] > err[3]
    assert err[2] / err[3] == pytest.approx(2.0, rel=0.3)  # first order


def test_packed_vector_has_the_kernel_length():
    """The kernel reads the packed parameters as a tuple of fixed length N_PACKED, unchecked:
    every slot of the layout is packed, no more."""
    pp = _params().packed()
    assert pp.shape == (C.N_PACKED,)
    assert C.MEMORY == C.N_PACKED - 1
    assert pp[C.FLOWLIM] == _params().contractancy_limit
    assert pp[C.MEMORY] == _params().memory == 1  # the reversal memory, the default
    assert _params(hardening_memory="none").packed()[C.MEMORY] == 0
