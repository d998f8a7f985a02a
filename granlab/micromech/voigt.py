"""Voigt conventions, written once.

Order (11, 22, 33, 23, 13, 12); strains carry tensor (not engineering) shear
components; compression positive for stress and strain (soil mechanics).
"""

from __future__ import annotations

import math

import numpy as np

SQRT_3_2, SQRT_2_3 = math.sqrt(1.5), math.sqrt(2.0 / 3.0)


def to_tensor(v: np.ndarray) -> np.ndarray:
    """The symmetric 3x3 tensor of a Voigt vector (tensor shear components)."""
    v = np.asarray(v)
    return np.array([[v[0], v[5], v[4]], [v[5], v[1], v[3]], [v[4], v[3], v[2]]])


def to_voigt(t: np.ndarray) -> np.ndarray:
    """The Voigt vector (11, 22, 33, 23, 13, 12) of a symmetric 3x3 tensor."""
    t = np.asarray(t)
    return np.array([t[0, 0], t[1, 1], t[2, 2], t[1, 2], t[0, 2], t[0, 1]])


def deviatoric_norm(v: np.ndarray) -> float:
    """sqrt(s:s) of the deviator of a Voigt tensor (plain floats: called per increment)."""
    a, b, c, d, e, f = (v.tolist() if isinstance(v, np.ndarray) else [float(x) for x in v])[:6]
    m = (a + b + c) / 3.0
    return math.sqrt((a - m) ** 2 + (b - m) ** 2 + (c - m) ** 2 + 2.0 * (d * d + e * e + f * f))


def q_invariant(sig: np.ndarray) -> float:
    """q = sqrt(3/2 s:s), signed by sigma_11 - (sigma_22 + sigma_33)/2 (negative in
    triaxial extension; equals sigma_a - sigma_r for triaxial states)."""
    q = SQRT_3_2 * deviatoric_norm(sig)
    return q if float(sig[0]) - 0.5 * (float(sig[1]) + float(sig[2])) >= 0 else -q


def eps_q_invariant(eps: np.ndarray) -> float:
    """eps_q = sqrt(2/3 e:e), signed like q (equals 2/3 (eps_a - eps_r) in triaxial)."""
    g = SQRT_2_3 * deviatoric_norm(eps)
    return g if float(eps[0]) - 0.5 * (float(eps[1]) + float(eps[2])) >= 0 else -g
