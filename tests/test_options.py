"""Every model choice of docs/model_choices.md is an option; each is exercised here with a
non-default value against an independent expectation."""

import numpy as np
import pytest

from granlab.micromech import Material

from .conftest import HOSTUN
from .helpers import drained_triaxial


@pytest.mark.parametrize("co", [(13.28, 8.0), (10.0, 5.0)])
def test_coordination_option_sets_the_bulk_modulus(co):
    """Isotropic compression eps_v (k_n constant): p_end = r p0 + r K0 eps_v with
    K0 = (N/V) l^2 k_n / 9, N/V = 3 n_c / (pi d^3 (1 + e)), n_c = c0 - c1 e and
    r = (N/V)(e_end) / (N/V)(e0) (tests/test_elastic.py), computed here from c0, c1 alone."""
    e0, ev, p0 = 0.6, 3e-6, 100.0
    d = np.array([ev / 3] * 3 + [0, 0, 0])
    mat = Material.from_params(**{**HOSTUN, "ne": 0.0, "coordination": {"c0": co[0], "c1": co[1]}})
    st = mat.initial_state([p0] * 3 + [0.0] * 3, e0)
    sig, _, _, _ = mat.update(st, d)
    nv = lambda e: 3 * (co[0] - co[1] * e) / (np.pi * HOSTUN["d50_mm"] ** 3 * (1 + e))  # noqa: E731
    r = nv(e0 - (1 + e0) * ev) / nv(e0)
    K0 = nv(e0) * HOSTUN["d50_mm"] ** 2 * HOSTUN["kn0_N_per_mm"] / 9 * 1e3  # kPa
    assert np.mean(sig[:3]) == pytest.approx(r * p0 + r * K0 * ev, rel=1e-9)


def test_hardening_scale_none_is_much_softer():
    """Without the k_n/f_n scale the Table 2 set hardly mobilises shear strength
    (measured: q ~ 25 kPa at 2 % instead of a peak near 350 kPa; the scales: docs/model.md
    section 4.3)."""
    plain = {**HOSTUN, "hardening_memory": "none"}
    scaled = drained_triaxial(Material.from_params(**{**plain, "hardening_scale": "kn_over_fn"}), 100.0, 0.6, 1e-3, 20)
    raw = drained_triaxial(Material.from_params(**{**plain, "hardening_scale": "none"}), 100.0, 0.6, 1e-3, 20)
    assert raw[-1, 2] < 0.2 * scaled[:, 2].max()
    assert raw[-1, 2] > 0


def test_dilatancy_form_paper_does_not_let_dense_sand_dilate():
    """As printed, alpha_c^d = alpha_c^c (e_c/e)^n_d lies above the bound for dense sand,
    so a dense sample keeps contracting (the reason for the default)."""
    default = drained_triaxial(Material.from_params(**HOSTUN), 100.0, 0.6, 1e-3, 30)
    paper = drained_triaxial(Material.from_params(**{**HOSTUN, "dilatancy_form": "paper"}), 100.0, 0.6, 1e-3, 30)
    assert default[-1, 3] > 0.6  # e grows: dilation
    assert paper[-1, 3] < 0.6  # e falls: contraction


def test_cap_yields_in_isotropic_compression():
    """With the cap (OCR = 2) isotropic compression is elastic up to twice the initial
    contact forces, i.e. p = 2 p0 (static localization: f_n proportional to p), then the
    contacts compact plastically and the sample becomes several times more compressible."""
    import yaml

    from granlab import config as C
    from granlab.driver import run_test

    sand = yaml.safe_load(open(C.REPO_SANDS / "hostun.yaml"))
    sand["parameters"]["cap"] = {"enabled": True, "ocr": 2.0, "rho_c": 0.01}
    cfg = C.config_from_dict({"sand": sand, "numerics": {"d_p_kPa": 10},
                              "tests": [{"name": "iso", "initial": {"p_kPa": 100, "e0": 0.7},
                                         "steps": [{"kind": "isotropic", "p_kPa": 400}]}]})
    res = run_test(cfg, cfg.tests[0])
    assert res.status == "completed", res.reason
    p, e = res.data["p_kPa"].to_numpy(), res.data["e"].to_numpy()
    slope = -np.diff(e) / np.diff(p)
    pre, post = slope[p[1:] <= 195], slope[p[:-1] >= 210]
    assert np.ptp(pre) / pre.mean() < 0.05  # elastic: nearly constant
    assert post.mean() > 3 * pre.mean()
    # the yield point sits at p = OCR p0 = 200 kPa: the first increment that is more than twice
    # as compressible as the elastic ones starts within 1 % of it (measured: at 200.35 kPa)
    first = int(np.flatnonzero(slope > 2 * pre.mean())[0])
    assert p[first] == pytest.approx(2.0 * 100.0, rel=0.01)
