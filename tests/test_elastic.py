"""Isotropic elastic limit: closed-form moduli of the CH model under the static hypothesis.

Derivation (isotropic fabric, A = I/3, uniform contact stiffness k_n, k_r; n_e = 0 so
k_n does not depend on the force; increments inside the elastic range).  Static
localization gives each contact f = 3 (V/(N l)) sigma n, so the contact displacement
is d = 3 V/(N l) [ (n.sigma.n)/k_n n + (sigma n - (n.sigma.n) n)/k_r ].  The kinematic
best fit eps = (3/l) sum_a w_a sym(n (x) d) with the sphere moments
sum w n_i n_j = delta_ij/3 and sum w n_i n_j n_k n_l = (dd + dd + dd)/15 gives

    eps = 9 V/(N l^2) [ (tr(sigma) I + 2 sigma)/(15 k_n) + sigma/(3 k_r) - (tr(sigma) I + 2 sigma)/(15 k_r) ].

Its trace gives the bulk modulus and its deviatoric part the shear modulus:

    K = (N/V) l^2 k_n / 9,
    G = (N/V) l^2 * 5 k_n k_r / (6 (2 k_r + 3 k_n)).

(k_r = k_n gives nu = 0; k_r = 4.09 k_n, Cambria's set, gives nu = -0.217.)

N/V at the end of the increment (the default, ``nv_update: implicit``): sigma = (N/V) l
sum w' n (x) f, so a volumetric strain also changes the number of contacts that carry the
forces: with e_end = e - (1 + e) eps_v and N/V = 3 n_c / (pi d^3 (1 + e)), n_c = c0 - c1 e,

    d ln(N/V) / d eps_v = 1 + (1 + e) c1 / n_c,

and the tangent gains sigma (x) (1, 1, 1, 0, 0, 0) times that factor (the contact part is
unchanged).  For a finite isotropic compression eps_v of an isotropic sample with k_n
constant, every normal contact displacement is l eps_v / 3 and p = (N/V) l f_n / 3, so

    p_end = r p0 + r K0 eps_v,   r = (N/V)(e_end) / (N/V)(e0),   K0 = (N/V)(e0) l^2 k_n / 9.
"""

import numpy as np
import pytest

from granlab.micromech import Material

from .conftest import HOSTUN


def closed_form(mat: Material, e: float, kn: float, kr: float):
    NV = mat.contacts_per_volume(e)
    l = mat.params.d50_mm
    K = NV * l**2 * kn / 9 * 1e3  # MPa -> kPa
    G = NV * l**2 * 5 * kn * kr / (6 * (2 * kr + 3 * kn)) * 1e3
    return K, G


@pytest.mark.parametrize("krR", [0.26, 1.0, 4.09])
@pytest.mark.parametrize("rule", ["bazant_oh_37", "bazant_oh_21", "lebedev_17"])
def test_isotropic_elastic_moduli(krR, rule):
    from granlab.micromech import Numerics

    mat = Material.from_params(numerics=Numerics(rule=rule), **{**HOSTUN, "ne": 0.0, "krR": krR})
    e0 = 0.65
    st = mat.initial_state([150.0, 150.0, 150.0, 0, 0, 0], e0)
    K, G = closed_form(mat, e0, 417.0, 417.0 * krR)
    # a deviatoric strain far inside the elastic range (|eta| << m)
    deps = np.array([1e-8, -0.5e-8, -0.5e-8, 0.3e-8, -0.2e-8, 0.1e-8])
    sig, st2, D, info = mat.update(st, deps)
    assert info.n_plastic == 0
    Dexp = np.zeros((6, 6))
    Dexp[:3, :3] = K - 2 * G / 3
    Dexp[:3, :3] += np.eye(3) * 2 * G
    Dexp[3:, 3:] = np.eye(3) * 2 * G  # tensor shear strains: sigma_23 = 2 G eps_23
    # N/V at the end of the increment: + sigma_end (x) 1 d ln(N/V)(e_end) / d eps_v
    c0, c1 = mat.params.coordination.c0, mat.params.coordination.c1
    e1 = e0 - (1 + e0) * np.sum(deps[:3])
    Dexp[:, :3] += sig[:, None] * (1 + e0) * (1 / (1 + e1) + c1 / (c0 - c1 * e1))
    # the rules integrate degree 4 exactly; the only error is the solver's (1e-9) and round-off
    assert np.allclose(D, Dexp, rtol=1e-8, atol=1e-8 * K)
    assert np.allclose(sig - 150.0 * np.array([1, 1, 1, 0, 0, 0]), Dexp @ deps, rtol=1e-6, atol=1e-9)


def test_isotropic_compression_bulk_modulus():
    mat = Material.from_params(**{**HOSTUN, "ne": 0.0})
    e0 = 0.6
    st = mat.initial_state([100.0] * 3 + [0.0] * 3, e0)
    K, _ = closed_form(mat, e0, 417.0, 417.0 * 0.26)
    deps = np.array([1e-4, 1e-4, 1e-4, 0, 0, 0])
    sig, st2, D, info = mat.update(st, deps)
    # isotropic compression of an isotropic sample never loads a contact tangentially
    assert info.n_plastic == 0
    r = mat.contacts_per_volume(e0 - (1 + e0) * 3e-4) / mat.contacts_per_volume(e0)
    assert np.mean(sig[:3]) == pytest.approx(r * 100.0 + r * K * 3e-4, rel=1e-9)
    assert np.allclose(sig[3:], 0.0, atol=1e-9)
    assert np.ptp(sig[:3]) < 1e-9
