"""Fabric and anisotropy diagnostics (granlab.analysis.anisotropy, docs/model.md section 7).

Independent references: sampling theory (a derived standard error, checked against the spread
over seeds), closed forms of the stress-force-fabric relation (exact where the theory is exact,
O(a^2) elsewhere, with the order measured), and closed forms of the model's static
localization (its contact forces are the second-order field of the stress)."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
import yaml
from typer.testing import CliRunner

from granlab import config as C
from granlab.analysis import anisotropy as an
from granlab.cli import app
from granlab.driver.run import run_test
from granlab.micromech import Material
from granlab.micromech.directions import get_rule

from .conftest import HOSTUN

A_TRUE = np.array([[0.5, 0.1, 0.0], [0.1, -0.2, 0.05], [0.0, 0.05, -0.3]])  # deviatoric, general axes


def sample_normals(rng, a, N):
    """Rejection sampling from E(n) = (1 + a:nn)/4pi."""
    top = 1.0 + np.linalg.eigvalsh(a).max()
    out = np.empty((0, 3))
    while len(out) < N:
        v = rng.normal(size=(2 * N, 3))
        v /= np.linalg.norm(v, axis=1)[:, None]
        keep = rng.uniform(size=2 * N) * top < 1.0 + np.einsum("ai,ij,aj->a", v, a, v)
        out = np.concatenate([out, v[keep]])
    return out[:N]


def se_a_c(a, N):
    """Derived standard error of a_c from N samples: delta a_c = (3/2)(15/2) F:delta phi / a_c,
    so Var = (45/4 / a_c)^2 Var_E(n.a.n) / N, the variance taken under E(n) by a Lebedev rule
    (exact: the integrand is a polynomial of degree 6)."""
    R = get_rule("lebedev_23")
    E = R.w * (1.0 + np.einsum("ai,ij,aj->a", R.n, a, R.n))
    x = np.einsum("ai,ij,aj->a", R.n, a, R.n)
    var = E @ (x - E @ x) ** 2
    return 11.25 / an.magnitude(a) * np.sqrt(var / N)


def uniform_set(n):
    N = len(n)
    return an.ContactSet(n, np.full(N, 1.0 / N), np.ones(N), np.zeros((N, 3)), 1.0)


# ------------------------------------------------------------------ sampled contact sets
def test_sampled_a_c_within_derived_standard_error():
    N, seeds = 2000, 200
    se = se_a_c(A_TRUE, N)
    ac_true = an.magnitude(A_TRUE)
    est = np.array([an.analyse(uniform_set(sample_normals(np.random.default_rng(s), A_TRUE, N)))["a_c"]
                    for s in range(seeds)])
    # each estimate within 4 derived standard errors
    assert np.all(np.abs(est - ac_true) <= 4 * se), (np.abs(est - ac_true).max(), se)
    # the derived standard error is the measured spread: the sample SD of 200 estimates
    # has a relative standard error 1/sqrt(2 * 199) = 0.05; allow 4 of those
    assert abs(est.std(ddof=1) / se - 1.0) <= 4 * 0.05
    # and the mean is unbiased at first order: within 4 standard errors of the mean plus the
    # second-order bias of a magnitude estimator, (tr Cov)/(2 a_c) <= 5 se^2 / a_c
    assert abs(est.mean() - ac_true) <= 4 * se / np.sqrt(seeds) + 5 * se**2 / ac_true


def test_uniform_forces_sff_reproduces_stress():
    """All f_n equal, f_t = 0, branch l n: sigma = (N f l / V) phi exactly, so q/p = (2/5) a_c
    for ANY contact set (exact, round-off).  The SFF estimate adds a_n and a_d, which are the
    error of dividing out the fitted second-order density (zero in expectation): the mean of
    q/p_SFF - q/p over seeds is zero within 4 standard errors of the mean."""
    N, seeds = 2000, 200
    diffs = []
    for s in range(seeds):
        n = sample_normals(np.random.default_rng(1000 + s), A_TRUE, N)
        cs = uniform_set(n)
        sig = an.stress_from_contacts(cs.fn, cs.ft, n, n, volume_mm3=1.0)
        r = an.analyse(cs, sig)
        assert r["qp"] == pytest.approx(0.4 * r["a_c"], rel=0, abs=1e-12)
        assert r["a_n"] == pytest.approx(r["a_d"], abs=1e-12)  # both are the fit error here
        diffs.append(r["qp_sff"] - r["qp"])
    d = np.array(diffs)
    assert abs(d.mean()) <= 4 * d.std(ddof=1) / np.sqrt(seeds)


def quadrature_set(ac, bn, ct, rule="lebedev_23"):
    """An exact representation of E(n) = (1 + ac:nn)/4pi on a quadrature, with the second-order
    force fields f_n = 1 + bn:nn and f_t = ct n - (n.ct.n) n."""
    R = get_rule(rule)
    n, w = R.n, R.w
    wp = w * (1.0 + np.einsum("ai,ij,aj->a", n, ac, n))
    fn = 1.0 + np.einsum("ai,ij,aj->a", n, bn, n)
    v = n @ ct.T
    ft = v - np.einsum("ai,ai->a", n, v)[:, None] * n
    return an.ContactSet(n, wp, fn, ft, 1.0), wp


def _stress(cs, wp):
    f = cs.fn[:, None] * cs.n + cs.ft
    return an.sym(np.einsum("a,ai,aj->ij", wp, f, cs.n))


B_N = np.array([[0.6, 0.0, 0.1], [0.0, -0.4, 0.0], [0.1, 0.0, -0.2]])
C_T = np.array([[0.3, 0.05, 0.0], [0.05, -0.1, 0.0], [0.0, 0.0, -0.2]])


def test_quadrature_recovers_tensors_and_sff_exact_cases():
    cs, wp = quadrature_set(A_TRUE, B_N, C_T)
    r = an.analyse(cs, _stress(cs, wp))
    assert np.allclose(r["F"], A_TRUE, atol=1e-12)
    assert np.allclose(r["a_n_tensor"], B_N, atol=1e-12)
    assert np.allclose(r["a_t_tensor"], C_T, atol=1e-12)
    assert r["density_fit_error"] < 1e-12
    # exact cases (no products of anisotropies in the stress): fabric only; forces only.
    # Tensor form s/p = (2/5)(a^c + a^n + 3/2 a^t) for any tensors; the scalar form needs
    # proportional ones (B_N and C_T are not: the sum of magnitudes is larger)
    for ac, bn, ct in ((A_TRUE, 0 * B_N, 0 * C_T), (0 * A_TRUE, B_N, C_T), (0 * A_TRUE, B_N, 0.5 * B_N)):
        cs, wp = quadrature_set(ac, bn, ct)
        sig = _stress(cs, wp)
        r = an.analyse(cs, sig)
        assert np.allclose(r["sff_tensor"], an.dev(sig) / r["p_kPa"], atol=1e-12)
        if ct is not C_T:
            assert r["qp_sff"] == pytest.approx(r["qp"], abs=1e-12)
        else:
            assert r["qp_sff"] > r["qp"] + 1e-3


def test_sff_truncation_is_second_order():
    """All three anisotropies coaxial and scaled by eps: the SFF error is c2 eps^2 + c3 eps^3 + ...,
    so halving eps divides it by 4 (1 - O(eps)), and the departure from 4 halves with eps.
    (Measured ratios 3.47, 3.75, 3.88, 3.94 for eps = 0.2 ... 0.0125.)"""
    ax = np.diag([1.0, -0.5, -0.5])
    errs = []
    for eps in (0.1, 0.05, 0.025, 0.0125):
        cs, wp = quadrature_set(0.5 * eps * ax, eps * ax, 0.6 * eps * ax)
        r = an.analyse(cs, _stress(cs, wp))
        errs.append(abs(r["qp_sff"] - r["qp"]))
    ratios = np.array(errs[:-1]) / np.array(errs[1:])
    assert np.all(ratios < 4.0) and ratios[-1] == pytest.approx(4.0, rel=0.03)
    dep = 4.0 - ratios
    assert np.allclose(dep[1:] / dep[:-1], 0.5, atol=0.05)


def test_joint_invariants_closed_form():
    s = np.diag([2.0, -1.0, -1.0]) * 50.0
    F = np.diag([0.3, -0.15, -0.15])
    ji = an.joint_invariants(s, F)
    assert ji["K"] == pytest.approx(100 * 0.3 + 2 * 50 * 0.15)
    assert ji["K2"] == pytest.approx(100 * 0.09 - 2 * 50 * 0.0225)
    assert ji["K3"] == pytest.approx(1e4 * 0.3 - 2 * 2500 * 0.15)
    assert ji["K4"] == pytest.approx(1e4 * 0.09 + 2 * 2500 * 0.0225)
    assert ji["A_prime"] == pytest.approx(1.0)
    assert an.joint_invariants(s, -F)["A_prime"] == pytest.approx(-1.0)
    assert float(an.K_c(1000.0)) == pytest.approx(0.41 * 1000.0**0.894)


def test_strong_and_sliding_fractions():
    n = np.eye(3)[[0, 1, 2, 0]]
    fn = np.array([1.0, 2.0, 3.0, 6.0])  # mean 3: strong = {6}; 3 is not above the mean
    cs = an.ContactSet(n, np.ones(4), fn, np.zeros((4, 3)), sliding=np.array([True, False, False, True]))
    r = an.analyse(cs)
    assert r["strong_fraction"] == 0.25 and r["sliding_fraction"] == 0.5


# ------------------------------------------------------------------ the model
def _drained(a20, rule="bazant_oh_21", d_eps=2e-3, eps_a=0.03, e0=0.60, diagnostics=True):
    cfg = C.config_from_dict(dict(
        sand=yaml.safe_load((C.REPO_SANDS / "hostun.yaml").read_text()), fabric={"a20": a20},
        numerics={"rule": rule, "d_eps": d_eps},
        tests=[dict(name="t", initial={"p_kPa": 100, "e0": e0}, diagnostics=["anisotropy"] if diagnostics else [],
                    rose_at_eps_a=[0.0, 0.01],
                    steps=[{"kind": "triaxial", "drainage": "drained", "until": {"eps_a": eps_a}}])]))
    return run_test(cfg, cfg.tests[0])


def test_model_isotropic_zero_anisotropy():
    mat = Material.from_params(**HOSTUN)
    st = mat.initial_state([100.0] * 3 + [0.0] * 3, 0.7)
    d = an.model_diagnostics(mat, st)
    for k in ("a_c", "a_n", "a_t", "qp_sff", "qp", "K_kPa", "K2_kPa", "K3_kPa2", "K4_kPa2", "phi_K",
              "sliding_fraction"):
        assert abs(d[k]) < 1e-12, (k, d[k])
    assert d["psi"] == pytest.approx(0.7 - mat.critical_void_ratio(100.0))


def test_model_drained_sff_exact_without_inherent_fabric():
    """a20 = 0: static localization makes f = 3c sigma n exactly, a second-order field with
    a^n = a^t = s/p and a^c = 0, so (2/5)(a_n + 3/2 a_t) = q/p exactly; only the equilibrium
    tolerance (1e-9 of the mean f_n) and round-off separate them: margin 1e-8."""
    res = _drained(0.0)
    d = res.data
    assert res.completed and len(d) > 10
    assert np.max(np.abs(d["qp_sff"] - d["qp"])) < 1e-8
    assert np.max(np.abs(d["a_n"] - d["qp"])) < 1e-8 and np.max(np.abs(d["a_t"] - d["qp"])) < 1e-8
    assert np.max(np.abs(d["a_c"])) < 1e-12 and np.max(np.abs(d["K_kPa"])) < 1e-9
    assert np.allclose(d["qp"], d["eta"], atol=1e-12)  # compression: q > 0
    assert d["sliding_fraction"].iloc[-1] > 0 and d["sliding_fraction"].iloc[0] == 0
    assert [s["target"] for s in res.snapshots] == [0.0, 0.01]


def test_model_drained_sff_with_inherent_fabric_closed_form():
    """a20 = 0.2 (Cambria's value): F = diag(a, -a/2, -a/2), A = I/3 + 2F/15, the forces are
    f = c sigma A^-1 n, so with t = (s1/s3)(1 - x)/(1 + 2x), x = a/5:
        a_c = 1.5 a,   a_n = a_t = 3 (t - 1)/(t + 2),   q/p_SFF = 3x + 3 (t - 1)/(t + 2),
    against q/p = 3 (r - 1)/(r + 2), r = s1/s3.  The difference is the truncation of the
    cross terms a^c a^n (seed 002 Eq. 12): 3x^2/(1 + x) = 0.0046 at the isotropic start and
    below 0.02 along the test (measured 0.005-0.008 for dense Hostun to 3 %)."""
    a = 0.2
    d = _drained(a).data
    x = a / 5
    r = d["sigma_1_kPa"] / d["sigma_3_kPa"]
    t = r * (1 - x) / (1 + 2 * x)
    assert np.allclose(d["a_c"], 1.5 * a, atol=1e-12)
    assert np.allclose(d["a_n"], 3 * (t - 1) / (t + 2), atol=1e-8)
    assert np.allclose(d["qp_sff"], 3 * x + 3 * (t - 1) / (t + 2), atol=1e-8)
    assert d["qp_sff"].iloc[0] - d["qp"].iloc[0] == pytest.approx(3 * x**2 / (1 + x), abs=1e-9)
    assert np.max(np.abs(d["qp_sff"] - d["qp"])) < 0.02
    # K = s:F = a q for triaxial compression
    q = d["sigma_1_kPa"] - d["sigma_3_kPa"]
    assert np.allclose(d["K_kPa"], a * q, rtol=1e-9, atol=1e-9)


def test_diagnostics_do_not_change_the_stress_history():
    on, off = _drained(0.0), _drained(0.0, diagnostics=False)
    assert set(an.MODEL_COLUMNS).isdisjoint(off.data.columns) and not off.snapshots
    for col in off.data.columns:
        assert np.array_equal(on.data[col].to_numpy(), off.data[col].to_numpy()), col


def test_config_diagnostics_field():
    base = yaml.safe_load((C.REPO_SANDS / "hostun.yaml").read_text())
    t = dict(name="t", initial={"p_kPa": 100, "e0": 0.6}, steps=[{"kind": "isotropic", "p_kPa": 200}])
    cfg = C.config_from_dict(dict(sand=base, tests=[t]))
    assert cfg.tests[0].diagnostics == []
    cfg = C.config_from_dict(dict(sand=base, tests=[t | {"diagnostics": [{"kind": "anisotropy", "K_c_alpha": 0.5}]}]))
    assert cfg.tests[0].diagnostics[0].K_c_alpha == 0.5
    with pytest.raises(C.ConfigError, match=r"tests\[0\]\.diagnostics"):
        C.config_from_dict(dict(sand=base, tests=[t | {"diagnostics": ["fabric"]}]))
    with pytest.raises(C.ConfigError, match=r"rose_at_eps_a"):
        C.config_from_dict(dict(sand=base, tests=[t | {"rose_at_eps_a": [2.0]}]))


# ------------------------------------------------------------------ command line
@pytest.fixture
def contacts_csv(tmp_path):
    """A ring of particles: 40 contacts, particle k touches k+1 (mod 40): Z = 2."""
    rng = np.random.default_rng(7)
    n = sample_normals(rng, A_TRUE, 40)
    path = tmp_path / "contacts.csv"
    rows = ["nx,ny,nz,fn_kN,tx,ty,tz,bx,by,bz,p1,p2"]
    for k, v in enumerate(n):
        b = 2.0 * v  # branch 2 mm along n
        rows.append(",".join(f"{x:.12g}" for x in (*v, 1e-3, 0, 0, 0, *b)) + f",{k},{(k + 1) % 40}")
    path.write_text("\n".join(rows) + "\n")
    mapping = tmp_path / "map.yaml"
    mapping.write_text(yaml.safe_dump({
        "columns": {"n_x": "nx", "n_y": "ny", "n_z": "nz", "f_n": "fn_kN", "ft_x": "tx", "ft_y": "ty", "ft_z": "tz",
                    "l_x": "bx", "l_y": "by", "l_z": "bz", "id_1": "p1", "id_2": "p2"},
        "units": {"f_n": "kN", "ft_x": "kN", "ft_y": "kN", "ft_z": "kN"}}))
    return path, mapping, n


def test_cli_fabric(tmp_path, contacts_csv):
    path, mapping, n = contacts_csv
    out = tmp_path / "fab"
    r = CliRunner().invoke(app, ["fabric", str(path), "--columns", str(mapping), "--volume", "1000",
                                 "--friction", "0.5", "--by-network", "--out", str(out)])
    assert r.exit_code == 0, r.output
    assert "a_c contact-normal anisotropy" in r.output and "kPa" in r.output
    doc = json.loads((out / "fabric.json").read_text())
    allnet = doc["networks"]["all"]
    F = 7.5 * (np.einsum("ai,aj->ij", n, n) / len(n) - np.eye(3) / 3)
    assert allnet["a_c"] == pytest.approx(an.magnitude(F), rel=1e-9)
    # sigma = (1/V) sum f l n n with f = 1 N, l = 2 mm, V = 1000 mm^3: p = 40 * 2 / 3 kPa
    assert allnet["p_kPa"] == pytest.approx(40 * 2.0 / 1000 / 3 * 1e3, rel=1e-9)
    assert allnet["qp"] == pytest.approx(0.4 * allnet["a_c"], abs=1e-12)
    assert allnet["coordination"] == pytest.approx(2.0)
    assert allnet["sliding_fraction"] == 0.0
    assert set(doc["networks"]) == {"all", "strong", "weak"}
    assert pd.read_csv(out / "fabric.csv")["network"].tolist() == ["all", "strong", "weak"]


def test_cli_fabric_bad_input(tmp_path, contacts_csv):
    path, mapping, _ = contacts_csv
    runner = CliRunner()
    out = tmp_path / "nothing"
    # missing required column (no mapping: the file's names are not granlab quantities)
    r = runner.invoke(app, ["fabric", str(path), "--out", str(out)])
    assert r.exit_code == 2 and str(path) in r.output and "'n_x'" in r.output
    # a non-number, with row and column
    bad = tmp_path / "bad.csv"
    lines = path.read_text().splitlines()
    lines[3] = lines[3].replace(lines[3].split(",")[3], "abc", 1)
    bad.write_text("\n".join(lines) + "\n")
    r = runner.invoke(app, ["fabric", str(bad), "--columns", str(mapping), "--out", str(out)])
    assert r.exit_code == 2 and "row 4, column 'fn_kN': not a number" in r.output
    # a branch vector against the normal
    lines = path.read_text().splitlines()
    parts = lines[2].split(",")
    parts[7:10] = [str(-float(x)) for x in parts[7:10]]
    lines[2] = ",".join(parts)
    bad.write_text("\n".join(lines) + "\n")
    r = runner.invoke(app, ["fabric", str(bad), "--columns", str(mapping), "--out", str(out)])
    assert r.exit_code == 2 and "row 3" in r.output and "allowed: > 0" in r.output
    # an option out of range
    r = runner.invoke(app, ["fabric", str(path), "--columns", str(mapping), "--stress", "100,100"])
    assert r.exit_code == 2 and "--stress" in r.output and "allowed" in r.output
    r = runner.invoke(app, ["fabric", str(path), "--columns", str(mapping), "--friction", "-1"])
    assert r.exit_code == 2 and "--friction" in r.output
    assert not out.exists()


def test_cli_run_writes_fabric_figures(tmp_path):
    cfg = dict(title="fabric figures", sand="hostun", numerics={"rule": "bazant_oh_21", "d_eps": 0.002},
               tests=[dict(name="d", initial={"p_kPa": 100, "e0": 0.6}, diagnostics=["anisotropy"],
                           rose_at_eps_a=[0.0, 0.01],
                           steps=[{"kind": "triaxial", "drainage": "drained", "until": {"eps_a": 0.012}}])])
    p = tmp_path / "c.yaml"
    p.write_text(yaml.safe_dump(cfg))
    (tmp_path / "sands").mkdir()
    (tmp_path / "sands" / "hostun.yaml").write_text((C.REPO_SANDS / "hostun.yaml").read_text())
    r = CliRunner().invoke(app, ["run", str(p), "--out", str(tmp_path / "o")])
    assert r.exit_code == 0, r.output
    figs = {f.name for f in (tmp_path / "o" / "figures").iterdir()}
    assert {"d_rose.png", "d_rose_3d.png", "anisotropy_eps_a.png", "K_e_p_critical.png"} <= figs
    df = pd.read_csv(tmp_path / "o" / "d.csv", comment="#")
    assert {"a_c", "qp_sff", "K_kPa", "phi_K", "sliding_fraction"} <= set(df.columns)
