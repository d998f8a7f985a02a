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

Where exactly one pattern is consistent its solution is the path's tangent, with the right
contacts loading: the driver starts an increment there when the material Newton, started from
the last increment, fails at every cut-back (``run._StepRun._rate_started``).  For that use the
contacts may be taken by their groups of equal normal force (``grouped``), which finds the
symmetric solutions only and proves nothing where it finds none.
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
GROUP_TOL = 1e-9  # contacts whose normal forces agree to this fraction of the largest form a group


class Patterns(NamedTuple):
    """The rate problem's patterns at a state: contacts on their yield surface, patterns tried,
    consistent patterns, and where exactly one is, its solution per the restrictions' b: the
    contacts' displacements (N, 3) [mm] and the strain (6,)."""

    on_surface: int
    tried: int
    consistent: int
    dd: np.ndarray | None = None
    deps: np.ndarray | None = None
    complete: bool = True  # every pattern of the contacts tried (else: only those of their groups)


def consistent_solutions(n: int, solve, trial) -> list | None:
    """The solutions of the 2^n patterns (a tuple of n booleans, True: contact i loads plastically)
    that are consistent.  solve(pattern) returns the solution, or None where the pattern's system
    is singular; trial(solution) the n cosines of each contact's elastic trial with the normal of
    its surface (> 0: it leaves the surface; NaN: the pattern is not consistent whatever its
    bits).  None where a pattern is singular or a trial lies within TRIAL_TOL of the surface: the
    list would not be exact."""
    found = []
    for pat in itertools.product((False, True), repeat=n):
        x = solve(pat)
        if x is None:
            return None
        cos = trial(x)
        if np.any(np.isnan(cos)):  # a unit of contacts with trials of both signs: not this pattern
            continue
        if np.any(np.abs(cos) <= TRIAL_TOL):
            return None
        if np.all((cos > 0.0) == np.asarray(pat, bool)):
            found.append(x)
    return found


def count_consistent(n: int, solve, trial) -> int | None:
    """The number of ``consistent_solutions``, None where it is."""
    found = consistent_solutions(n, solve, trial)
    return None if found is None else len(found)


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


def _groups(fn: np.ndarray, on: np.ndarray) -> list[np.ndarray]:
    """The contacts on the surface in groups of equal normal force (to GROUP_TOL): the orbits of the
    direction rule under the symmetry of the loading, whose contacts share their state."""
    groups: dict[int, list[int]] = {}
    scale = float(np.max(fn[on])) if on.size else 1.0
    for i in on:
        groups.setdefault(int(round(float(fn[i]) / (GROUP_TOL * scale))), []).append(int(i))
    return [np.array(g) for g in groups.values()]


def patterns(material, state, control: Control, grouped: bool = False) -> Patterns | None:
    """The consistent patterns of the rate problem of the step's restrictions ``control`` (M acting
    on d_sigma in kPa, as ``Material.update_mixed`` takes it) at the committed ``state`` of the
    material point; None where the count would not be a proof (the module's docstring).

    grouped: where more than MAX_CONTACTS contacts are on the surface, the patterns of their groups
    of equal normal force instead (each group loading or unloading whole, ``complete`` False): its
    consistent patterns are solutions, but a count of 0 proves nothing (a solution may break the
    symmetry of a group)."""
    if material.params.cap.enabled:
        return None
    cp, pp = material.contact, material.packed
    fn, fr, al, f0 = state.fn, state.fr, state.al, state.fn0
    N = fn.size
    on = on_surface(cp.m, fn, fr, al)
    units = [np.array([i]) for i in on]
    if on.size > MAX_CONTACTS:
        units = _groups(fn, on) if grouped else units
        if len(units) > MAX_CONTACTS:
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

    pos = {int(i): k for k, i in enumerate(on)}  # contact -> its row in normal
    unit_rows = [np.array([pos[int(i)] for i in u]) for u in units]

    def solve(pat):
        K = Ke.copy()
        for u, b in zip(units, pat):
            if b:
                K[u] = Kp[u]
        s.linearize(x0._replace(contacts=x0.contacts._replace(K=K)))
        return _solve_equilibrated(s.J, rhs)

    def trial(x):
        """Each unit's cosine: the one of its contacts closest to the surface, with the sign they
        share (NaN for a unit whose contacts disagree in sign: no bit of it is consistent)."""
        dd = x[:n3].reshape(N, 3)
        kd = np.einsum("aij,aj->ai", Ke[on], dd[on])
        cos = np.einsum("ai,ai->a", normal, kd) / (np.linalg.norm(normal, axis=1) * np.linalg.norm(kd, axis=1)
                                                  + 1e-300)
        out = np.empty(len(units))
        for k, rows in enumerate(unit_rows):
            c = cos[rows]
            out[k] = c[np.argmin(np.abs(c))] if np.all(c > 0) or np.all(c < 0) else np.nan
        return out

    found = consistent_solutions(len(units), solve, trial)
    if found is None:
        return None
    out = Patterns(int(on.size), 2 ** len(units), len(found), complete=len(units) == on.size)
    if len(found) == 1:
        out = out._replace(dd=found[0][:n3].reshape(N, 3).copy(), deps=found[0][n3 + 6:].copy())
    return out
