"""Each hardening scale of docs/hardening_scale.md pinned by an independent computation: one
contact sheared at constant normal force, its back-ratio against the closed-form solution of
d alpha / d slip = h_eff (alpha_b - alpha) (and of Chang & Hicher's hyperbola)."""

import math

import numpy as np
import pytest

from granlab.micromech import Material
from granlab.micromech.contact import (HARDENING_MEMORIES, HARDENING_SCALES, HMODE, MEMORY, ContactParams,
                                       integrate_with_tangent)

KN0, NE, KRR, FREF, M, D50 = 40.0, 0.3, 0.4, 2e-3, 0.01, 0.2
FN = 5e-3  # N, held constant (no normal flow: A_d = 0 and exp(-V r_ef) = 0)
AB = 0.5  # alpha_b


def _params(scale, h, memory="none"):
    # V = 1e5: exp(-V m) underflows to 0, so with A_d = 0 the plastic normal flow is exactly zero
    return ContactParams(kn0=KN0, ne=NE, krR=KRR, f_ref=FREF, f_floor=1e-4 * FREF, m=M, A_d=0.0, h=h,
                         V=1e5, X=0.0, l=D50, hardening=HARDENING_SCALES[scale], contractancy_limit=0.0, cap=False, n_cap=20.0,
                         rho_c=0.01, tol=1e-11, substeps=1, memory=HARDENING_MEMORIES[memory])


def _shear(scale, h, slip_total, n):
    """Shear one contact along s in n equal increments at d_n = 0; returns (plastic slip, alpha_s)
    after each increment."""
    p = _params(scale, h)
    fn, fr, al, f0 = np.array([FN]), np.zeros((1, 2)), np.zeros((1, 2)), np.array([2 * FN])
    kr = KRR * KN0 * (FN / FREF) ** NE
    dd = np.array([[0.0, slip_total / n, 0.0]])
    alphas = []
    for _ in range(n):
        fn, fr, al, f0, _, _ = integrate_with_tangent(p, fn, fr, al, f0, dd, AB, 0.0)
        assert fn[0] == pytest.approx(FN, rel=1e-12)
        alphas.append(al[0, 0])
    # plastic slip = total slip - elastic slip; elastic slip = f_r / k_r (k_r constant at constant f_n)
    total = slip_total / n * np.arange(1, n + 1)
    frs = FN * (np.array(alphas) + M)  # on the yield surface f_r = f_n (alpha + m)
    plastic = total - frs / kr
    return plastic, np.array(alphas), fr[0, 0]


def _h_eff(scale, h):
    kn = KN0 * (FN / FREF) ** NE
    return {"none": h, "kn_over_fn": h * kn / FN, "kr_over_fn": h * KRR * kn / FN,
            "m_kr_over_fn": h * M * KRR * kn / FN, "per_d50": h / D50,
            "sanisand_b0": h * math.sqrt(FREF / FN) / D50}[scale]


@pytest.mark.parametrize("scale,h", [("none", 300.0), ("kn_over_fn", 0.05), ("kr_over_fn", 0.1),
                                     ("m_kr_over_fn", 10.0), ("per_d50", 60.0), ("sanisand_b0", 90.0)])
def test_exponential_scales_against_closed_form(scale, h):
    """alpha(slip) = alpha_b (1 - exp(-h_eff slip)) from alpha = 0, with h_eff of the scale
    computed here from the inputs (k_n = k_n0 (f_n/f_ref)^n_e, k_r = k_rR k_n)."""
    he = _h_eff(scale, h)
    slip_total = 4.0 / he  # to 98 % of the bound
    n = 4000
    plastic, alpha, fr_end = _shear(scale, h, slip_total, n)
    assert fr_end == pytest.approx(FN * (alpha[-1] + M), rel=1e-9)  # on the yield surface
    on = plastic > 1e-3 / he  # once yielding has started (the first increments are elastic)
    exact = AB * (1.0 - np.exp(-he * plastic[on]))
    # backward Euler in n = 4000 increments of the slip: first-order error ~ h_eff dslip / 2 = 5e-4
    assert np.max(np.abs(alpha[on] - exact)) < 2e-3 * AB
    assert alpha[-1] > 0.95 * AB
    # and it is not another scale's solution: a factor 2 on h_eff is far outside that error
    wrong = AB * (1.0 - np.exp(-2 * he * plastic[on]))
    assert np.max(np.abs(alpha[on] - wrong)) > 0.1 * AB


def test_chang_hicher_hyperbola_against_closed_form():
    """d alpha/d slip = (k_p / f_n) (1 - alpha/alpha_b)^2, k_p = h k_r: from alpha = 0,
    1/u = 1 + k_p slip / (f_n alpha_b), u = 1 - alpha/alpha_b (the hyperbola
    alpha = k_p alpha_b slip / (f_n alpha_b + k_p slip) of Chang & Hicher 2005)."""
    h = 0.2
    kp = h * KRR * KN0 * (FN / FREF) ** NE
    c = kp / (FN * AB)
    slip_total = 40.0 / c  # u = 1/41 at the end
    plastic, alpha, _ = _shear("chang_hicher", h, slip_total, 8000)
    on = plastic > 1e-3 / c
    exact = AB * (1.0 - 1.0 / (1.0 + c * plastic[on]))
    assert np.max(np.abs(alpha[on] - exact)) < 3e-3 * AB
    # the exponential law with the same initial slope is a different curve
    expo = AB * (1.0 - np.exp(-c * plastic[on]))
    assert np.max(np.abs(alpha[on] - expo)) > 0.1 * AB


def test_chang_hicher_softens_back_to_a_lower_bound():
    """Above the bound (alpha > alpha_b, a sand dilating past its peak) the rate is
    -(k_p/f_n)(alpha/alpha_b - 1)^2: alpha falls towards alpha_b, never away from it."""
    p = _params("chang_hicher", 0.2)
    fn, fr, al, f0 = np.array([FN]), np.array([[FN * (0.7 + M), 0.0]]), np.array([[0.7, 0.0]]), np.array([2 * FN])
    dd = np.array([[0.0, 1e-5, 0.0]])
    prev = 0.7
    for _ in range(200):
        fn, fr, al, f0, _, _ = integrate_with_tangent(p, fn, fr, al, f0, dd, AB, 0.0)
        assert AB < al[0, 0] <= prev + 1e-15
        prev = al[0, 0]
    assert prev < 0.69


def test_every_scale_is_a_config_option_and_packed_code():
    """The packed slot holds the integer code; 0 and 1 keep the former flag's meaning."""
    assert HARDENING_SCALES["none"] == 0 and HARDENING_SCALES["kn_over_fn"] == 1
    assert len(set(HARDENING_SCALES.values())) == len(HARDENING_SCALES)
    from granlab import config as C
    allowed = C.SandParameters.model_fields["hardening_scale"].annotation.__args__
    assert set(allowed) == set(HARDENING_SCALES)
    from .conftest import HOSTUN as base
    for name, code in HARDENING_SCALES.items():
        mat = Material.from_params(**base, hardening_scale=name)
        assert mat.packed[HMODE] == float(code)
    with pytest.raises(ValueError, match="hardening_scale"):
        Material.from_params(**base, hardening_scale="kn_over_f")


@pytest.mark.parametrize("memory", ["none", "reversal"])
def test_equivalent_scales_give_the_same_material_point(memory):
    """kr_over_fn with h / k_rR and m_kr_over_fn with h / (m k_rR) are kn_over_fn with h; per_d50
    with h d50 is none with h (the study calibrates each family once); with or without the
    reversal memory, which divides every scale by the same distance."""
    from .conftest import HOSTUN as base
    from .helpers import drained_triaxial
    HOSTUN = {**base, "hardening_memory": memory}
    ref = drained_triaxial(Material.from_params(**{**HOSTUN, "hardening_scale": "kn_over_fn"}), 100.0, 0.6, 2e-3, 10)
    h, krR, m, d50 = HOSTUN["h"], HOSTUN["krR"], HOSTUN.get("m", 0.01), HOSTUN["d50_mm"]
    for scale, hh in (("kr_over_fn", h / krR), ("m_kr_over_fn", h / (m * krR))):
        other = drained_triaxial(Material.from_params(**{**HOSTUN, "hardening_scale": scale, "h": hh}), 100.0, 0.6, 2e-3, 10)
        np.testing.assert_allclose(other, ref, rtol=1e-9, atol=1e-9)
    a = drained_triaxial(Material.from_params(**{**HOSTUN, "hardening_scale": "none", "h": 500.0}), 100.0, 0.6, 2e-3, 10)
    b = drained_triaxial(Material.from_params(**{**HOSTUN, "hardening_scale": "per_d50", "h": 500.0 * d50}), 100.0, 0.6, 2e-3, 10)
    np.testing.assert_allclose(b, a, rtol=1e-9, atol=1e-9)
    assert np.max(np.abs(a[:, 2] - ref[:, 2])) > 0.05 * np.max(ref[:, 2])  # the two families differ


def test_m_kr_over_fn_gives_the_paper_hostun_dense_test_a_sand_like_peak():
    """docs/hardening_scale.md: Table 2 unchanged with hardening_scale m_kr_over_fn, the dense
    Hostun test of configs/hostun_drained.yaml (p0 = 100 kPa, e0 = 0.55) peaks inside the
    issue's 1.5-8 % and softens by at least 5 % (kn_over_fn: at 0.18 %)."""
    import yaml

    from granlab import config as C
    from granlab.driver import run_test

    sand = yaml.safe_load(open(C.REPO_SANDS / "hostun.yaml"))
    peaks = {}
    for scale in ("m_kr_over_fn", "kn_over_fn"):
        sand["parameters"].update(hardening_scale=scale, hardening_memory="none")
        cfg = C.config_from_dict({"sand": sand, "tests": [{
            "name": "dense", "initial": {"p_kPa": 100, "e0": 0.55},
            "steps": [{"kind": "triaxial", "drainage": "drained", "direction": "compression",
                       "until": {"eps_a": 0.25}}]}]})
        res = run_test(cfg, cfg.tests[0])
        assert res.status == "completed", res.reason
        q, ea = res.data["q_kPa"].to_numpy(), res.data["eps_a"].to_numpy()
        i = int(np.argmax(q))
        peaks[scale] = ea[i]
        if scale == "m_kr_over_fn":
            assert 0.015 <= ea[i] <= 0.08
            assert q[-1] < 0.95 * q[i]
    assert peaks["kn_over_fn"] < 0.005


@pytest.mark.slow
def test_the_default_law_gives_the_paper_programmes_sand_like_curves():
    """Issue criteria for the paper's Table 2 programmes at the defaults (h as printed, the
    default hardening law): `configs/hostun_drained.yaml` and `configs/cambria_drained.yaml`
    complete; the dense Hostun tests (e0 <= 0.60, p0 <= 200 kPa) peak at 1.5-8 % and soften;
    the loose ones (e0 = 0.722, p0 >= 400 kPa) have 0.5 <= q(5 %)/q(20 %) <= 0.9; every Cambria
    test peaks at 1.5-8 %; at each pressure Cambria at omega = 0 deg has the larger q at 1 %
    (Karlsruhe's dense tests peak at 5.9-8.5 %, its loose q(5 %)/q(20 %) = 0.76-0.79).
    Measured: dense peaks 2.2 % and 4.8 %, loose ratios 0.60-0.81, Cambria peaks 1.8-2.8 %."""
    from granlab import config as C
    from granlab.driver import run_test

    res = {}
    for name in ("hostun_drained", "cambria_drained"):
        cfg = C.load_config(C.REPO_SANDS.parent / f"{name}.yaml")
        for t in cfg.tests:
            r = run_test(cfg, t)
            assert r.status == "completed", (t.name, r.reason)
            res[t.name] = (t, r.data)
    for name, (t, d) in res.items():
        q, ea = d["q_kPa"].to_numpy(), d["eps_a"].to_numpy()
        i = int(np.argmax(q))
        p0, e0 = t.initial.p_kPa, t.initial.e0
        if name.startswith("hostun") and e0 <= 0.60 and p0 <= 200:
            assert 0.015 <= ea[i] <= 0.08 and q[-1] < 0.95 * q[i], name
        if name.startswith("hostun") and e0 == pytest.approx(0.722) and p0 >= 400:
            ratio = np.interp(0.05, ea, q) / np.interp(0.20, ea, q)
            assert 0.5 <= ratio <= 0.9, (name, ratio)
        if name.startswith("cambria"):
            assert 0.015 <= ea[i] <= 0.08, name
    for p in (50, 100, 200, 400):
        q1 = {w: np.interp(0.01, res[f"cambria_p{p}_w{w}"][1]["eps_a"], res[f"cambria_p{p}_w{w}"][1]["q_kPa"])
              for w in (0, 90)}
        assert q1[0] > q1[90], p


def _shear_path(scale, h, slips, al0, memory="none"):
    """One contact at constant f_n sheared by the displacement increments `slips` along s
    (signed); returns (f_r along s, alpha along s, alpha_in along s) after each."""
    p = _params(scale, h, memory)
    fn, fr, al, f0 = np.array([FN]), np.zeros((1, 2)), np.array([al0], dtype=float), np.array([2 * FN])
    out = []
    for ds in slips:
        fn, fr, al, f0, _, _ = integrate_with_tangent(p, fn, fr, al, f0, np.array([[0.0, ds, 0.0]]), AB, 0.0)
        assert fn[0] == pytest.approx(FN, rel=1e-12)
        out.append((fr[0, 0], al[0, 0], al[0, 2] if al.shape[1] > 2 else np.nan))
    return np.array(out)


def _distance_law(w, c):
    """b x plastic slip of d w / d slip = b (c - w) / w from w = 0 (w: the distance travelled
    by the back-ratio since the last reversal, c: the bound's distance from alpha_in):
    b slip = -w - c ln(1 - w / c)."""
    return -w - c * np.log1p(-w / c)


@pytest.mark.parametrize("scale,h", [("sanisand_b0", 30.0), ("m_kr_over_fn", 30.0)])
def test_reversal_memory_against_closed_form_loading_and_after_a_reversal(scale, h):
    """With the reversal memory h_eff = b / ((alpha - alpha_in).s), b the scale's own h_eff
    (computed here: h (f_ref/f_n)^(1/2) / d50, h m k_r / f_n), at constant f_n:
    d(alpha.s)/d slip = b (alpha_b - alpha.s) / (alpha.s - alpha_in.s).  From alpha = alpha_in = 0,
    b slip = -x - alpha_b ln(1 - x/alpha_b) (x = alpha.s); after the slip reverses at x1,
    alpha_in = x1 and along the new direction w = x1 - x obeys the same law with the bound at
    c = alpha_b + x1 from alpha_in.  The plastic slip is the total slip less f_r / k_r's change."""
    b = _h_eff(scale, h)
    kr = KRR * KN0 * (FN / FREF) ** NE
    n = 4000
    fwd = 0.25 / b  # to x1 ~ 0.7 alpha_b
    steps = [fwd / n] * n + [-fwd / n] * (3 * n)
    res = _shear_path(scale, h, steps, np.zeros(4), "reversal")
    fr, x, xin = res.T
    slip = np.cumsum(steps)
    # loading: alpha_in stays at 0
    load = slip[:n]
    plastic = load - fr[:n] / kr
    on = plastic > 1e-3 / b
    assert np.all(xin[:n] == 0.0)
    assert np.max(np.abs(b * plastic[on] - _distance_law(x[:n][on], AB))) < 2e-2 * np.max(b * plastic[on])
    x1 = x[n - 1]
    assert 0.5 * AB < x1 < 0.9 * AB
    # the reversal: alpha_in = x1 from the first plastic increment in the new direction
    back = slice(n, 4 * n)
    w = x1 - x[back]
    plastic_b = (slip[n - 1] - slip[back]) - (fr[n - 1] - fr[back]) / kr
    on = plastic_b > 1e-3 / b
    assert np.allclose(xin[back][on], x1, rtol=0, atol=1e-15)
    c = AB + x1
    exact = _distance_law(w[on], c)
    assert np.max(np.abs(b * plastic_b[on] - exact)) < 2e-2 * np.max(b * plastic_b[on])
    assert x[-1] < -0.5 * AB  # on its way to the opposite bound
    # without the memory (the same b at unit distance) the response is another curve
    res0 = _shear_path(scale, h, [fwd / n] * n, np.zeros(2))
    assert np.max(np.abs(res0[:, 1] - x[:n])) > 0.05 * AB


def test_reversal_memory_states_carry_alpha_in_across_a_strain_reversal():
    """With the reversal memory the material point carries (alpha, alpha_in) per contact, alpha_in =
    alpha at the start (without it, alpha alone).  Sheared at constant volume and reversed:
    at every increment, a contact whose alpha_in moves moves it to its alpha of the committed
    state the increment started from (SANISAND's reversal: alpha_in := alpha), exactly, and
    some do after the strain reverses."""
    from .conftest import HOSTUN
    mat = Material.from_params(**{**HOSTUN, "hardening_memory": "reversal"})
    assert mat.packed[MEMORY] == 1.0
    sig0 = np.array([100.0, 100.0, 100.0, 0.0, 0.0, 0.0])
    st = mat.initial_state(sig0, 0.6)
    N = st.fn.size
    assert st.al.shape == (N, 4)
    np.testing.assert_array_equal(st.al[:, 2:], st.al[:, :2])
    assert Material.from_params(**HOSTUN, hardening_memory="none").initial_state(sig0, 0.6).al.shape == (N, 2)
    de = 2e-5 * np.array([1.0, -0.5, -0.5, 0.0, 0.0, 0.0])
    q, moved_after = [], 0
    for k in range(200):
        prev = st
        sig, st, _, _ = mat.update(st, de if k < 60 else -de)
        q.append(sig[0] - sig[1])
        moved = np.any(st.al[:, 2:] != prev.al[:, 2:], axis=1)
        np.testing.assert_array_equal(st.al[moved, 2:], prev.al[moved, :2])
        if k >= 60:
            moved_after += int(np.count_nonzero(moved))
    assert moved_after > 0
    assert q[59] > 0 > q[-1]  # loaded in compression, then into extension
