"""Mixed control: six linear restrictions per increment,

    M . d_sigma + N . d_eps = b        (Voigt, stress in kPa, tensor-shear strains)

solved for the strain increment.  A material with ``update_mixed(state, control,
d_eps_guess)`` (granlab's) solves the restriction inside its own Newton, together with
the contact equilibrium; any other object with
``update(state, d_eps) -> (sigma_kPa, state, D_kPa, info)`` is driven by an outer Newton
on the restriction residual with its tangent D.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..micromech.homogenize import Control, IncrementFailure


@dataclass(frozen=True)
class Restriction:
    M: np.ndarray  # (6, 6)
    N: np.ndarray  # (6, 6)
    b: np.ndarray  # (6,)

    @property
    def stress_rows(self) -> np.ndarray:
        return np.any(self.M != 0, axis=1)


class ControlFailure(RuntimeError):
    def __init__(self, reason: str):
        super().__init__(reason)
        self.reason = reason


@dataclass
class ControlInfo:
    outer: int
    inner: int
    residual: float  # material equilibrium residual (max |R| / mean f_n)
    control_residual: float  # restriction residual (scaled)


def _solve6(J: np.ndarray, rhs: np.ndarray, stress_rows: np.ndarray) -> np.ndarray:
    """Minimum-norm solution of the 6 x 6 system with the stress rows scaled by one common
    stiffness.  At a critical state the tangent has (near-)zero stiffness in some shear
    directions, and a stress-controlled shear component leaves its strain undetermined:
    the minimum-norm solution keeps it at zero (the symmetric branch) instead of
    amplifying round-off.  (Scaling each row by its own maximum would hide exactly that
    near-zero row from the singular-value cut.)"""
    kmax = float(np.max(np.abs(J[stress_rows]))) if np.any(stress_rows) else 1.0
    rw = np.where(stress_rows, 1.0 / max(kmax, 1e-300), 1.0)
    y = np.linalg.lstsq(J * rw[:, None], rhs * rw, rcond=1e-9)[0]
    return y


def solve_mixed(material, state, sigma_kPa: np.ndarray, r: Restriction, D_guess: np.ndarray,
                tol: float = 1e-8, max_iter: int = 12):
    """Find d_eps with M d_sigma + N d_eps = b.  Returns
    (d_eps, sigma_kPa, new_state, D, ControlInfo).  Raises ControlFailure."""
    p = max(abs(float(np.mean(sigma_kPa[:3]))), 1.0)
    srow = r.stress_rows
    # restriction residuals are scaled to relative stress (by p) and to strain
    scale = np.where(srow, p, 1e-3)
    deps = _solve6(r.M @ D_guess + r.N, r.b, srow)
    if hasattr(material, "update_mixed"):
        # the restriction joins the material's own Newton: one solve per increment
        try:
            deps, sig, new, D, info = material.update_mixed(state, Control(r.M, r.N, r.b, scale, tol), deps)
        except IncrementFailure as exc:
            raise ControlFailure(f"material point: {exc.reason}") from None
        res = r.M @ (sig - sigma_kPa) + r.N @ deps - r.b
        return deps, sig, new, D, ControlInfo(1, info.iterations, info.residual,
                                              float(np.max(np.abs(res) / scale)))
    inner = 0
    prev = np.inf
    base = None  # last evaluated strain increment, for backtracking
    delta = None
    size = max(float(np.max(np.abs(deps))), 1e-12)
    for it in range(1, max_iter + 1):
        for _bt in range(6):
            try:
                sig, new, D, info = material.update(state, deps)
                break
            except IncrementFailure as exc:
                if base is None:
                    raise ControlFailure(f"material point: {exc.reason}") from None
                # the material could not follow the Newton correction: shorten it
                delta = 0.5 * delta
                deps = base + delta
        else:
            raise ControlFailure("material point failed along the mixed-control correction")
        inner += info.iterations
        res = r.M @ (sig - sigma_kPa) + r.N @ deps - r.b
        cres = float(np.max(np.abs(res) / scale))
        if cres <= tol:
            return deps, sig, new, D, ControlInfo(it, inner, info.residual, cres)
        if it > 4 and cres > 0.5 * prev:
            raise ControlFailure(f"mixed control stalled (residual {cres:.2e})")
        prev = cres
        delta = -_solve6(r.M @ D + r.N, res, srow)
        # trust region: a correction is never larger than a few increments
        dmax = float(np.max(np.abs(delta)))
        if dmax > 4.0 * size:
            delta *= 4.0 * size / dmax
        base = deps
        deps = deps + delta
    raise ControlFailure(f"mixed control did not converge in {max_iter} iterations (residual {cres:.2e})")
