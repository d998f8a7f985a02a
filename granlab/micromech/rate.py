"""The rate problem of a material point at a committed state: which contacts load, which unload.

For a small enough increment from a committed state every contact strictly inside its yield
surface responds elastically, and every contact on its surface either loads (plastic, its
elastic trial leaving the surface) or unloads (elastic, its trial staying inside).  Each such
pattern makes the increment linear: the bordered system of the material Newton
(``homogenize``) with each contact's elastic or plastic tangent, and the step's six restrictions.
A pattern is *consistent* where its solution keeps the promise of every contact on the surface.

A quasi-static continuation of the path has a consistent pattern at every state it passes.
Where no pattern of the n contacts on their yield surface is consistent (2^n patterns, each
contact on its own), the path has none from that state: no solver and no increment size finds
one.  This happens where contacts past their bound soften while the static localization still
raises their force (a fold of the contacts' equilibrium, docs/robustness.md).

``patterns`` counts them, and refuses (None) wherever its count would not be a proof: too many
contacts on the surface to try each pattern, a contact on the cap or at the limit point of its
force-slip law (where loading no longer means a trial that leaves the surface), a pattern whose
system is singular (its solution not unique), a trial too close to the surface to tell.
"""

from __future__ import annotations

import itertools
from typing import NamedTuple

import numpy as np

from . import contact
from .contact import ContactFailure, integrate_with_tangent
from .homogenize import ON_SURFACE, Control, _GeneralIncrement
from .increment import c_of

MAX_CONTACTS = 12  # the contacts on their yield surface whose 2^n patterns are tried, at the most
PROBE = 1e-13  # [mm] the slip along the force's own direction that gives a contact's plastic tangent
TRIAL_TOL = 1e-6  # a trial closer to the surface than this (cosine of its angle with the normal) decides nothing
COND_MAX = 1e12  # a pattern's system worse conditioned than this has no unique solution


class Patterns(NamedTuple):
    """The rate problem's patterns at a state: contacts on their yield surface, patterns tried,
    consistent patterns."""

    on_surface: int
    tried: int
    consistent: int


def count_consistent(n: int, solve, trial) -> int | None:
    """The number of the 2^n patterns (a tuple of n booleans, True: contact i loads plastically)
    whose solution is consistent.  solve(pattern) returns the solution, or None where the
    pattern's system is singular; trial(solution) the n cosines of each contact's elastic trial
    with the normal of its surface (> 0: it leaves the surface).  None where a pattern is
    singular or a trial lies within TRIAL_TOL of the surface: the count would not be exact."""
    found = 0
    for pat in itertools.product((False, True), repeat=n):
        x = solve(pat)
        if x is None:
            return None
        cos = trial(x)
        if np.any(np.abs(cos) <= TRIAL_TOL):
            return None
        found += bool(np.all((cos > 0.0) == np.asarray(pat, bool)))
    return found


def _solve_equilibrated(J: np.ndarray, rhs: np.ndarray) -> np.ndarray | None:
    """x with J x = rhs, or None where J, its rows and then its columns scaled to a largest entry
    of 1 (its blocks are in different units), has a 1-norm condition number above COND_MAX."""
    import scipy.linalg  # here: the package does not import scipy.linalg (tests/test_blas_preload.py)

    r = 1.0 / np.maximum(np.abs(J).max(axis=1), 1e-300)
    A = J * r[:, None]
    c = 1.0 / np.maximum(np.abs(A).max(axis=0), 1e-300)
    A *= c[None, :]
    try:
        lu = scipy.linalg.lu_factor(A, check_finite=False)
    except (ValueError, np.linalg.LinAlgError):
        return None
    rcond = scipy.linalg.lapack.dgecon(lu[0], np.abs(A).sum(axis=0).max(), norm="1")[0]
    if not rcond * COND_MAX > 1.0:
        return None
    return c * scipy.linalg.lu_solve(lu, r * rhs, check_finite=False)


def on_surface(m: float, fn, fr, al) -> np.ndarray:
    """The indices of the contacts of a state on their yield surface (the open wedge)."""
    q = fr - fn[:, None] * al[:, :2]
    r = np.sqrt(np.einsum("ai,ai->a", q, q))
    return np.flatnonzero(r >= (1.0 - ON_SURFACE) * m * fn)


def patterns(material, state, control: Control) -> Patterns | None:
    """The consistent patterns of the rate problem of the step's restrictions ``control`` (M acting
    on d_sigma in kPa, as ``Material.update_mixed`` takes it) at the committed ``state`` of the
    material point; None where the count would not be a proof (the module's docstring)."""
    if material.params.cap.enabled:
        return None
    cp, pp = material.contact, material.packed
    fn, fr, al, f0 = state.fn, state.fr, state.al, state.fn0
    N = fn.size
    on = on_surface(cp.m, fn, fr, al)
    if on.size > MAX_CONTACTS:
        return None
    ab, ad = material.state_bounds(state)
    for i in on:
        den = contact.loading_denominator(pp, contact.state_vector(fn, fr, al, f0, int(i)), ab, ad)
        if den is None or den <= contact.LIMIT_POINT:
            return None
    try:
        Ke = integrate_with_tangent(cp, fn, fr, al, f0, np.zeros((N, 3)), ab, ad, pp)[4].copy()
        q = fr[on] - fn[on, None] * al[on, :2]
        r = np.linalg.norm(q, axis=1)
        probe = np.zeros((N, 3))
        probe[on, 1:] = PROBE * q / r[:, None]
        Kp = integrate_with_tangent(cp, fn, fr, al, f0, probe, ab, ad, pp)[4]
    except ContactFailure:
        return None
    a = al[on, :2]
    normal = np.column_stack([-np.einsum("ai,ai->a", a, q) / r - cp.m, q / r[:, None]])  # dF/df of each
    cm = material._coupling_model(state.e)
    s = _GeneralIncrement(material.coupling, cp, lambda ev: c_of(cm, ev), state.sigma, fn, fr, al, f0,
                          np.zeros(6), ab, ad, material.numerics.equilibrium_tol, control, pp)
    try:
        x0 = s.predict([np.zeros((N, 3))], np.zeros(6))
    except Exception:  # the committed state's own returns fail: nothing to decide
        return None
    n3 = s.n3
    rhs = np.zeros(s.J.shape[0])
    rhs[n3 + 6:] = control.b

    def solve(pat):
        K = Ke.copy()
        K[on[np.asarray(pat, bool)]] = Kp[on[np.asarray(pat, bool)]]
        s.linearize(x0._replace(contacts=x0.contacts._replace(K=K)))
        x = _solve_equilibrated(s.J, rhs)
        return None if x is None else x[:n3].reshape(N, 3)

    def trial(dd):
        kd = np.einsum("aij,aj->ai", Ke[on], dd[on])
        return np.einsum("ai,ai->a", normal, kd) / (np.linalg.norm(normal, axis=1) * np.linalg.norm(kd, axis=1)
                                                   + 1e-300)

    found = count_consistent(int(on.size), solve, trial)
    if found is None:
        return None
    return Patterns(int(on.size), 2 ** int(on.size), found)
