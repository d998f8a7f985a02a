"""The SANISAND-type contact law of the paper (Eqs. 2-7), vectorised over contacts.

Units: force N, displacement mm.  Compression positive (f_n > 0 presses the
particles together, delta_n > 0 brings them closer).  Local frame (n, s, t):
``fn`` is the normal force, ``fr`` (..., 2) the tangential force in (s, t),
``al`` (..., 2) the back-ratio alpha, ``fn0`` the cap size (unused when the cap
is off).

One implementation of the equations (`_phi` for the normal law, `_yield`, `_normal_flow`,
`_hardening`, `_cap_hardening`) serves both returns (open wedge, cap) and the consistent
tangent: the tangent
is obtained by complex-step differentiation of the very same integration
(every operation below is complex-analytic on the path taken; all branch
decisions are made on real parts), so it is the exact algorithmic tangent of
the scheme to round-off.

Integration of one displacement increment from a committed state: an implicit
(backward Euler) elastic-predictor / plastic-corrector return.  The contact law
is stiff in displacement space: the yield surface is tiny (m = 0.01) and the
back-ratio relaxes to its bound over a slip of ~1/h_eff (~1e-4 mm for Hostun),
far below a typical increment, so explicit substepping is limited by stability
(a trial with Sloan's modified Euler needed ~150 substeps per increment).
The return is reduced to a few unknowns: the tangential flow is radial in the
(s, t) plane, so the end direction s = unit(f_r^trial - f_n alpha) and the
multiplier follow in closed form from (f_n, alpha) on the open wedge (with the cap the
multiplier is an unknown, so the return is defined at the cap tip); the normal force obeys
the exact closed form of the power law on its elastic part.  The remaining
equations (normal law, hardening, cap) are solved by Newton per contact.
Every loop is bounded; failures are reported, never hidden.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

COMPLEX_STEP = 1e-30


@dataclass(frozen=True)
class ContactParams:
    kn0: float  # N/mm, normal stiffness at f_ref
    ne: float  # exponent of the normal stiffness law
    krR: float  # k_r / k_n
    f_ref: float  # N, reference force
    f_floor: float  # N, floor force for the stiffness law
    m: float  # yield surface opening
    A_d: float  # dilatancy constant
    h: float  # hardening constant
    V: float  # flow-rule exponent
    X: float  # flow-rule constant
    l: float  # mm, branch length
    h_scaled: bool = True  # h_eff = h k_n / f_n (model.md choice) or h_eff = h [1/mm]
    cap: bool = False
    n_cap: float = 20.0  # cap shape exponent n
    rho_c: float = 0.01  # cap hardening: df_n0 = f_n0 <ddelta_n^p> / (rho_c l)
    tol: float = 1e-11  # tolerance of the local (per-contact) Newton (scaled residual)
    substeps: int = 1  # equal sub-increments of one displacement increment
    max_iter: int = 60


class ContactFailure(RuntimeError):
    """The contact integration could not proceed (reason in the message)."""


def _re(x):
    return np.real(x)


def _norm2(z):
    """Complex-analytic Euclidean norm of the last axis (length 2)."""
    return np.sqrt(z[..., 0] * z[..., 0] + z[..., 1] * z[..., 1])


def _dot2(a, b):
    return a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1]


def normal_stiffness(p: ContactParams, fn):
    """k_n = k_n0 (f_n / f_ref)^n_e with f_n floored at f_floor."""
    f = np.where(_re(fn) > p.f_floor, fn, p.f_floor)
    return p.kn0 * (f / p.f_ref) ** p.ne


def _phi(p: ContactParams, f):
    """Normal 'potential': d(phi)/df = 1/k_n(f); linear below the floor."""
    c = (1.0 - p.ne) * p.kn0 * p.f_ref ** (-p.ne)
    k_floor = p.kn0 * (p.f_floor / p.f_ref) ** p.ne
    phi_floor = p.f_floor ** (1.0 - p.ne) / c
    above = _re(f) >= p.f_floor
    fa = np.where(above, f, p.f_floor)
    return np.where(above, fa ** (1.0 - p.ne) / c, phi_floor + (f - p.f_floor) / k_floor)


def _phi_inv(p: ContactParams, y):
    c = (1.0 - p.ne) * p.kn0 * p.f_ref ** (-p.ne)
    k_floor = p.kn0 * (p.f_floor / p.f_ref) ** p.ne
    phi_floor = p.f_floor ** (1.0 - p.ne) / c
    above = _re(y) >= phi_floor
    ya = np.where(above, y, phi_floor)
    return np.where(above, (c * ya) ** (1.0 / (1.0 - p.ne)), p.f_floor + k_floor * (y - phi_floor))


def _cap_g(p: ContactParams, fn, fn0):
    """Cap factor g = 1 - (f_n/f_n0)^n and its derivatives (1 without the cap)."""
    if not p.cap:
        one = np.ones_like(fn)
        return one, 0.0 * fn, 0.0 * fn
    ratio = (fn / fn0) ** p.n_cap
    return 1.0 - ratio, -p.n_cap * ratio / fn, p.n_cap * ratio / fn0


def _yield(p: ContactParams, fn, fr, al, fn0):
    """F = |f_r - f_n alpha|^2 - m^2 f_n^2 g (paper Eq. 3, vector form), and its scale."""
    z = fr - fn[..., None] * al
    g, _, _ = _cap_g(p, fn, fn0)
    scale = (p.m * _re(fn)) ** 2
    return _dot2(z, z) - (p.m * fn) ** 2 * g, scale


def _radius(p: ContactParams, fn, fn0):
    """Yield-surface radius r_s in eta-space: m sqrt(g)."""
    g, _, _ = _cap_g(p, fn, fn0)
    g = np.where(_re(g) > 1e-12, g, 1e-12)
    return p.m * np.sqrt(g)


def _secant(p: ContactParams, fn_a, fn):
    """Secant normal stiffness between fn_a and fn on the elastic law."""
    dphi = _phi(p, fn) - _phi(p, fn_a)
    small = np.abs(_re(dphi)) <= 1e-13 * p.f_ref / p.kn0
    return np.where(small, normal_stiffness(p, fn_a), (fn - fn_a) / np.where(small, 1.0, dphi)), dphi


def _normal_flow(p: ContactParams, al, qv, r_ef, ad):
    """Plastic normal displacement per unit multiplier (paper Eq. 4), with
    qv = r_ef s = (f_r - f_n alpha)/f_n:  D r_ef + exp(-V r_ef), D = A_d (ad - alpha.s)."""
    return p.A_d * (ad * r_ef - _dot2(al, qv)) + np.exp(-p.V * r_ef)


def _hardening(p: ContactParams, fn, al, qv, r_ef, ab):
    """d alpha per unit multiplier (paper Eq. 5): h_eff r_ef (ab s - alpha)."""
    kn = normal_stiffness(p, fn)
    h_eff = p.h * kn / fn if p.h_scaled else p.h + 0.0 * fn
    return h_eff[..., None] * (ab * qv - r_ef[..., None] * al)


def _cap_hardening(p: ContactParams, f0, Rn):
    """d f_n0 per unit multiplier: f_n0 <R_n> / (rho_c l)."""
    return f0 * np.where(_re(Rn) > 0, Rn, 0.0) / (p.rho_c * p.l)


def _trial_z(p: ContactParams, fn_a, fr_a, f0_a, dr, fn, al):
    """Elastic secant stiffnesses and the trial tangential force relative to f_n alpha."""
    ksec, dphi = _secant(p, fn_a, fn)
    kr = p.krR * ksec
    eta_a = fr_a / fn_a[..., None]
    expo_X = p.X * np.exp(-p.V * _radius(p, fn_a, f0_a))
    ztr = fr_a + kr[..., None] * (dr - expo_X[..., None] * eta_a) - fn[..., None] * al
    return ztr, kr, dphi


def _return_map(p: ContactParams, fn_a, fr_a, al_a, f0_a, dn, dr, fn, al, f0, ab, ad):
    """Open wedge.  Given trial unknowns (fn, alpha), the derived end state and the
    residuals of the backward-Euler return: the tangential flow is radial, so
    s = unit(z_trial) and the multiplier follows from |z| = m f_n in closed form."""
    ztr, kr, dphi = _trial_z(p, fn_a, fr_a, f0_a, dr, fn, al)
    rho = _norm2(ztr)
    rho_s = np.where(_re(rho) > 0, rho, 1.0)
    s = ztr / rho_s[..., None]
    rs = _radius(p, fn, f0)
    lam = (rho - rs * fn) / (kr * rs)
    qv = rs[..., None] * s
    Rn = _normal_flow(p, al, qv, rs, ad)
    E1 = (dphi - (dn - lam * Rn)) * (normal_stiffness(p, fn_a) / fn_a)
    E2 = al - al_a - lam[..., None] * _hardening(p, fn, al, qv, rs, ab)
    fr = fn[..., None] * (al + qv)
    return np.stack([E1, E2[..., 0], E2[..., 1]], axis=-1), fr, lam


def _return_map_cap(p: ContactParams, fn_a, fr_a, al_a, f0_a, dn, dr, fn, al, f0, lam, ab, ad):
    """Capped surface.  Unknowns (fn, alpha, fn0, multiplier); the tangential flow is
    still radial, z = z_trial / (1 + k_r lam / f_n), which stays defined at the cap
    tip (z -> 0, pure compaction)."""
    ztr, kr, dphi = _trial_z(p, fn_a, fr_a, f0_a, dr, fn, al)
    z = ztr / (1.0 + kr * lam / fn)[..., None]
    qv = z / fn[..., None]
    r_ef = _norm2(qv)
    Rn = _normal_flow(p, al, qv, r_ef, ad)
    g, _, _ = _cap_g(p, fn, f0)
    E1 = (dphi - (dn - lam * Rn)) * (normal_stiffness(p, fn_a) / fn_a)
    E2 = al - al_a - lam[..., None] * _hardening(p, fn, al, qv, r_ef, ab)
    E3 = (f0 - f0_a - lam * _cap_hardening(p, f0, Rn)) / f0_a
    E4 = (_dot2(z, z) - (p.m * fn) ** 2 * g) / (p.m * fn_a) ** 2
    fr = fn[..., None] * al + z
    return np.stack([E1, E2[..., 0], E2[..., 1], E3, E4], axis=-1), fr, lam


def _integrate_once(p: ContactParams, fn, fr, al, fn0, dn, dr, ab, ad, info):
    # elastic trial (exact for the power law along the increment)
    fn_t = _phi_inv(p, _phi(p, fn) + dn)
    ksec, _ = _secant(p, fn, fn_t)
    fr_t = fr + (p.krR * ksec)[..., None] * dr
    F_t, S_t = _yield(p, fn_t, fr_t, al, fn0)
    F_t = _re(F_t)[0] / np.maximum(S_t[0], 1e-300) * p.m * np.maximum(_re(fn_t)[0], p.f_floor)
    openc = _re(fn)[0] <= p.f_floor
    plastic = (F_t > 1e-12 * p.m * np.maximum(_re(fn_t)[0], p.f_floor)) & ~openc
    info.n_open = int(np.count_nonzero(openc))
    info.n_plastic = int(np.count_nonzero(plastic))
    idx = np.nonzero(plastic)[0]
    if idx.size == 0:
        return fn_t, fr_t, al, fn0
    sub = lambda a: a[:, idx]  # noqa: E731
    fa, fra, ala, f0a, dna, dra = map(sub, (fn, fr, al, fn0, dn, dr))
    args = (p, fa, fra, ala, f0a, dna, dra)
    # start the return from the trial normal force, or from the committed one
    # where the trial opens the contact (plastic dilation may keep it closed)
    fn_start = np.where(_re(fn_t[:, idx]) > 0.5 * _re(fa), fn_t[:, idx], fa)
    nu = 5 if p.cap else 3
    lam_scale = 1e-3 * p.f_ref / p.kn0 / p.m  # a typical multiplier [mm]

    def evalmap(a, v):
        if p.cap:
            return _return_map_cap(*a, v[..., 0], v[..., 1:3], v[..., 3], v[..., 4], ab, ad)
        return _return_map(*a, v[..., 0], v[..., 1:3], a[4], ab, ad)

    cols = [fn_start[..., None], ala]
    if p.cap:
        cols += [f0a[..., None], np.zeros_like(fn_start)[..., None]]
    v = np.concatenate(cols, axis=-1)
    real_args = (p,) + tuple(_re(a[:1]) for a in (fa, fra, ala, f0a, dna, dra))
    scales = np.array([1e-3 * p.f_ref, 1e-3, 1e-3, 1e-3 * p.f_ref, lam_scale][:nu])
    extra = 0
    prev = np.inf
    fa_r = _re(fa[0])

    def cres(E, collapsed):
        return np.where(collapsed, 0.0, np.max(np.abs(_re(E[0])), axis=-1))

    E, _, _ = evalmap(args, v)
    for it in range(p.max_iter):
        # a return driven to f_n -> 0 is a contact pulled open: no plastic state
        # exists; it is handed back as the elastic trial (see below)
        collapsed = _re(v[0, :, 0]) < 1e-6 * fa_r
        rc = cres(E, collapsed)
        res = float(np.max(rc))
        # converged, or stalled at the round-off floor just above the tolerance
        stalled = res <= 1e3 * p.tol and res >= 0.5 * prev
        prev = res
        if res <= p.tol or stalled:
            # the complex-step parts converge with the same contraction: one
            # more iteration after the real part has converged settles them
            extra += 1
            if extra >= 2:
                break
        # finite-difference Jacobian on the real part of the first row: it sets the
        # rate of convergence only, the converged state solves E = 0 exactly
        v0 = _re(v[0])
        E0 = _re(E[0])
        # all nu perturbations in one batched evaluation (leading axis k)
        hk = 1e-7 * np.maximum(np.abs(v0), scales[None, :])  # (P, nu)
        vk = np.repeat(v0[None], nu, axis=0)
        ar = np.arange(nu)
        vk[ar, :, ar] += hk.T
        Ek, _, _ = evalmap(real_args, vk)
        Jm = np.transpose((_re(Ek) - E0[None]) / hk.T[:, :, None], (1, 2, 0))
        Jm[collapsed] = np.eye(nu)
        try:
            dv = np.linalg.solve(Jm[None].astype(E.dtype), -E[..., None])[..., 0]
        except np.linalg.LinAlgError:
            raise ContactFailure("singular local Jacobian in the contact return") from None
        dv[:, collapsed] = 0.0
        # damp steps that would take a normal force (or cap) below a fifth of itself
        step = np.ones(idx.size)
        for k in ((0, 3) if p.cap else (0,)):
            cur, d = _re(v[0, :, k]), _re(dv[0, :, k])
            step = np.minimum(step, np.where(cur + d <= 0.2 * cur, 0.8 * cur / np.maximum(-d, 1e-300), 1.0))
        # backtracking per contact: keep a step only where the residual does not grow
        for _ls in range(6):
            vt = v + step[None, :, None] * dv
            Et, _, _ = evalmap(args, vt)
            worse = (cres(Et, collapsed) > np.maximum(rc, 10 * p.tol)) & ~collapsed
            if not np.any(worse) or _ls == 5:
                break
            step = np.where(worse, 0.5 * step, step)
        v, E = vt, Et
    E, fr_u, lam = evalmap(args, v)
    fn_u, al_u = v[..., 0], v[..., 1:3]
    f0_u = v[..., 3] if p.cap else f0a
    # contacts pulled open, or whose return lands on a negative multiplier, keep
    # the elastic trial (with the floor stiffness of the normal law in tension)
    keep_trial = collapsed | (_re(lam[0]) < 0)
    info.n_plastic -= int(np.count_nonzero(keep_trial))
    kt = keep_trial[None, :]
    fn_u = np.where(kt, fn_t[:, idx], fn_u)
    fr_u = np.where(kt[..., None], fr_t[:, idx], fr_u)
    al_u = np.where(kt[..., None], ala, al_u)
    f0_u = np.where(kt, f0a, f0_u)
    fn_o, fr_o, al_o, f0_o = fn_t.copy(), fr_t.copy(), al.copy(), fn0.copy()
    fn_o[:, idx], fr_o[:, idx], al_o[:, idx], f0_o[:, idx] = fn_u, fr_u, al_u, f0_u
    return fn_o, fr_o, al_o, f0_o


@dataclass
class ContactInfo:
    n_plastic: int = 0
    n_open: int = 0
    substeps: int = 0


def integrate(p: ContactParams, fn, fr, al, fn0, dd, ab: float, ad: float):
    """Integrate the displacement increment ``dd`` (B, N, 3) in local (n, s, t)
    components from the committed state (arrays with a leading batch axis B;
    decisions follow the first batch row).  Returns (fn, fr, al, fn0, info)."""
    info = ContactInfo()
    n = max(1, int(p.substeps))
    dn, dr = dd[..., 0] / n, dd[..., 1:3] / n
    for _ in range(n):
        fn, fr, al, fn0 = _integrate_once(p, fn, fr, al, fn0, dn, dr, ab, ad, info)
        info.substeps += 1
    return fn, fr, al, fn0, info


def integrate_with_tangent(p: ContactParams, fn, fr, al, fn0, dd, ab: float, ad: float):
    """Integrate real arrays (N, ...) and return the new state and the algorithmic
    tangent K (N, 3, 3) = d f_local / d delta_local by complex-step differentiation."""
    N = fn.shape[0]
    h = COMPLEX_STEP
    B = 4
    ddb = np.array(np.broadcast_to(dd, (B, N, 3)), dtype=complex)
    for k in range(3):
        ddb[k + 1, :, k] += 1j * h
    rep = lambda a: np.array(np.broadcast_to(a, (B,) + a.shape), dtype=complex)  # noqa: E731
    fnb, frb, alb, f0b, info = integrate(p, rep(fn), rep(fr), rep(al), rep(fn0), ddb, ab, ad)
    K = np.empty((N, 3, 3))
    for k in range(3):
        K[:, 0, k] = fnb[k + 1].imag / h
        K[:, 1:3, k] = frb[k + 1].imag / h
    return fnb[0].real, frb[0].real, alb[0].real, f0b[0].real, K, info
