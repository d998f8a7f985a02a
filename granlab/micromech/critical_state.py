"""The critical state of the model as plain functions of the sand's numbers: the critical void
ratio (paper Eq. 7) and the bounding and dilatancy ratios of the contacts (paper Eq. 6).

Each equation is written here once; the material, the config checks, the figures and the
experiment scripts call these functions (scalars or numpy arrays).
"""

from __future__ import annotations

import numpy as np


def critical_void_ratio(p_kPa, e_ref, lam, xi, p_ref_kPa):
    """e_c = e_ref exp(-lambda (p/p_ref)^xi), paper Eq. 7 (p [kPa] clipped at 0)."""
    return e_ref * np.exp(-lam * (np.maximum(p_kPa, 0.0) / p_ref_kPa) ** xi)


def bounding_ratios(e, e_c, phi_c_deg, m, n_b, n_d, dilatancy_form):
    """(alpha_c^b, alpha_c^d) of paper Eq. 6 at void ratio e and critical void ratio e_c:
    alpha_c^c (e_c/e)^n_b and alpha_c^c (e/e_c)^n_d ("e_over_ec") or alpha_c^c (e_c/e)^n_d
    ("paper"), with alpha_c^c = tan(phi_c) - m."""
    acc = np.tan(np.radians(phi_c_deg)) - m
    ad = acc * ((e / e_c) ** n_d if dilatancy_form == "e_over_ec" else (e_c / e) ** n_d)
    return acc * (e_c / e) ** n_b, ad
