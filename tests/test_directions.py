"""Quadrature rules and fabric: checked against exact sphere averages."""

import math

import numpy as np
import pytest

from granlab.micromech import directions as D
from granlab.micromech import fabric as F

RULES = ["bazant_oh_21", "bazant_oh_33", "bazant_oh_37"] + [
    f"lebedev_{o}" for o in (5, 7, 9, 11, 15, 17, 19, 21, 23, 29, 31, 35)]


def _dfact(n: int) -> int:
    return 1 if n <= 0 else n * _dfact(n - 2)


def sphere_mean(a: int, b: int, c: int) -> float:
    """Exact average of x^a y^b z^c over the unit sphere."""
    if a % 2 or b % 2 or c % 2:
        return 0.0
    return _dfact(a - 1) * _dfact(b - 1) * _dfact(c - 1) / _dfact(a + b + c + 1)


@pytest.mark.parametrize("name", RULES)
def test_moments(name):
    r = D.get_rule(name)
    n, w = r.n, r.w
    assert np.all(w > 0)
    assert np.allclose(np.linalg.norm(n, axis=1), 1.0, atol=1e-12)
    # one direction of each antipodal pair
    dots = n @ n.T
    np.fill_diagonal(dots, 0.0)
    assert np.all(dots > -1 + 1e-9)
    # tolerance: the published Bazant-Oh tables carry 12 digits
    tol = 1e-10
    assert abs(w.sum() - 1) < 1e-14
    assert np.allclose(np.einsum("a,ai,aj->ij", w, n, n), np.eye(3) / 3, atol=tol)
    I = np.eye(3)
    exact4 = (np.einsum("ij,kl->ijkl", I, I) + np.einsum("ik,jl->ijkl", I, I) + np.einsum("il,jk->ijkl", I, I)) / 15
    assert np.allclose(np.einsum("a,ai,aj,ak,al->ijkl", w, n, n, n, n), exact4, atol=tol)
    # every even monomial up to the declared degree is exact
    for a in range(0, r.degree + 1, 2):
        for b in range(0, r.degree + 1 - a, 2):
            for c in range(0, r.degree + 1 - a - b, 2):
                got = np.sum(w * n[:, 0] ** a * n[:, 1] ** b * n[:, 2] ** c)
                assert got == pytest.approx(sphere_mean(a, b, c), abs=tol), (a, b, c)


def test_bazant_oh_37_is_not_exact_beyond_11():
    r = D.get_rule("bazant_oh_37")
    n, w = r.n, r.w
    worst = max(abs(np.sum(w * n[:, 0] ** a * n[:, 1] ** (12 - a)) - sphere_mean(a, 12 - a, 0)) for a in range(0, 13, 2))
    assert worst > 1e-6  # degree 12 is not integrated: the declared degree is sharp


def test_counts():
    assert D.get_rule("bazant_oh_37").count == 37
    assert D.get_rule("bazant_oh_21").count == 21
    assert D.get_rule("bazant_oh_33").count == 33
    assert D.get_rule("lebedev_15").count == 43
    assert D.get_rule("lebedev_17").count == 55


@pytest.mark.parametrize("order", [13, 25, 27])
def test_lebedev_negative_weights_refused(order):
    with pytest.raises(ValueError, match="non-positive weights"):
        D.lebedev(order)


def test_lebedev_below_degree_four_refused():
    with pytest.raises(ValueError, match="fourth moments"):
        D.lebedev(3)


def test_unknown_rule():
    with pytest.raises(ValueError):
        D.get_rule("bazant_oh_61")


@pytest.mark.parametrize("name", ["bazant_oh_21", "bazant_oh_37", "lebedev_17"])
def test_fabric_tensor(name, rng):
    r = D.get_rule(name)
    for _ in range(5):
        a20, a22, b22 = rng.uniform(-0.3, 0.3), rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1)
        omega = rng.uniform(0, 90)
        Fm = F.rotated_F(a20, a22, b22, omega)
        assert abs(np.trace(Fm)) < 1e-15
        wp = F.densities(r.w, r.n, Fm)
        # degree >= 4 rules: A = I/3 + 2F/15 exactly; sum of densities stays 1
        assert wp.sum() == pytest.approx(1.0, abs=1e-12)
        assert np.allclose(F.fabric_A(wp, r.n), np.eye(3) / 3 + 2 * Fm / 15, atol=1e-10)


def test_rotation_moves_deposition_axis():
    Fm = F.rotated_F(0.3, 0, 0, 90.0)
    assert Fm[1, 1] == pytest.approx(0.3)
    assert Fm[0, 0] == pytest.approx(-0.15)


def test_local_frames_orthonormal():
    r = D.get_rule("bazant_oh_37")
    Q = D.local_frames(r.n)
    for q, v in zip(Q, r.n):
        assert np.allclose(q @ q.T, np.eye(3), atol=1e-14)
        assert np.allclose(q[0], v)


def test_geometry():
    # N/V = 3 n_c / (pi d^3 (1+e)) with n_c = c0 - c1 e (the schema's defaults c0 = 13.28, c1 = 8:
    # tests/test_parameters.py)
    assert F.coordination_number(0.6, 13.28, 8.0) == pytest.approx(8.48)
    assert F.contacts_per_volume(0.6, 1.3, 13.28, 8.0) == pytest.approx(3 * 8.48 / (math.pi * 1.3**3 * 1.6))


@pytest.mark.parametrize("order", [6, 33, 200])
def test_lebedev_order_scipy_lacks_is_a_value_error(order):
    """Orders SciPy has no rule for (even orders, gaps such as 33, very high ones) are a ValueError
    naming the allowed orders, which config checking turns into one line; not scipy's
    NotImplementedError."""
    with pytest.raises(ValueError, match="allowed: an odd order >= 5"):
        D.get_rule(f"lebedev_{order}")
