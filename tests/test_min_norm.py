"""The minimum-norm direction of the general increment solver with the well-conditioned contacts
condensed out (homogenize._reduced_min_norm), checked on bordered systems of the solver's shape."""

import numpy as np

from granlab.micromech.homogenize import _direction, _reduced_min_norm


def _bordered(rng, N, singular=()):
    """[[blockdiag(K_a), -L], [G^T, 0]] (3N + 6) with random K_a (exactly singular for the
    contacts in `singular`), L (3N x 6), G (6 x 3N)."""
    K = rng.normal(size=(N, 3, 3)) + 4.0 * np.eye(3)
    for a in singular:
        u = rng.normal(size=3)
        K[a] = np.outer(u, rng.normal(size=3))  # rank 1
    n3 = 3 * N
    J = np.zeros((n3 + 6, n3 + 6))
    for a in range(N):
        J[3 * a:3 * a + 3, 3 * a:3 * a + 3] = K[a]
    J[:n3, n3:] = -rng.normal(size=(n3, 6))
    J[n3:, :n3] = rng.normal(size=(6, n3))
    return J, K


def test_equals_the_solution_of_a_regular_system(rng):
    J, K = _bordered(rng, 20)
    rhs = rng.normal(size=J.shape[0])
    x = _reduced_min_norm(J, rhs, K)
    assert np.allclose(x, np.linalg.solve(J, rhs), rtol=1e-9, atol=1e-11)
    R = rng.normal(size=(J.shape[0], 6))  # several right-hand sides, as the tangent has
    assert np.allclose(_reduced_min_norm(J, R, K), np.linalg.solve(J, R), rtol=1e-9, atol=1e-11)


def test_solves_a_consistent_singular_system(rng):
    """Eight exactly singular contacts: eight null slips against six kinematic rows leave the
    bordered system rank-deficient (as many contacts sliding at a zero plastic modulus do).
    A consistent right-hand side is solved as well as by the full minimum-norm solve, and the
    undetermined slips stay of the size of the full solve's."""
    J, K = _bordered(rng, 20, singular=range(8))
    assert np.linalg.matrix_rank(J) < J.shape[0]
    rhs = J @ rng.normal(size=J.shape[0])
    x = _reduced_min_norm(J, rhs, K)
    full = _direction(J, rhs, "min-norm")
    assert np.linalg.norm(J @ full - rhs) <= 1e-9 * np.linalg.norm(rhs)
    assert np.linalg.norm(J @ x - rhs) <= 1e-9 * np.linalg.norm(rhs)
    assert np.linalg.norm(x) <= 10.0 * np.linalg.norm(full)


def test_leaves_mostly_ill_conditioned_systems_to_the_full_solve(rng):
    J, K = _bordered(rng, 6, singular=(0, 1, 2, 3))
    assert _reduced_min_norm(J, rng.normal(size=J.shape[0]), K) is None
