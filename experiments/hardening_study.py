#!/usr/bin/env python3
"""The hardening-scale study (docs/hardening_scale.md): every candidate h_eff of the contact
hardening dalpha = h_eff (alpha_b s - alpha) |d delta_r^p| scored on the same work.

    python experiments/hardening_study.py [--out docs/hardening_scale] [--workers N]
        [--budget 360] [--stages table2,undrained,karlsruhe,karlsruhe_mixed,pressure,other_sands,report]

Stages (each checkpointed under --out: a stage whose outputs exist is not redone; an
interrupted calibration continues with granlab calibrate --resume):

* table2: the paper's programmes configs/hostun_drained.yaml and configs/cambria_drained.yaml
  with Table 2 unchanged (only hardening_scale set): per test the peak, the strain at the
  onset of dilation, q(5 %)/q(20 %), q at 1 %, the largest contraction.
* undrained: Table 2's Hostun set unchanged (only hardening_scale set), undrained, at p0 = 100 kPa
  for a dense (e0 = 0.60, the quickstart's) and a loose (e0 = 0.85, configs/cyclic_undrained.yaml's)
  sample: monotonic compression to 5 % (the lowest p and where) and stress-controlled cycles of
  q = +-20 kPa (cyclic stress ratio q / (2 p0) = 0.1) to liquefaction or 20 cycles.
* karlsruhe: a CMA-ES calibration per hardening family on the protocol of
  configs/calibrate_karlsruhe.yaml (same eight tests, objective, nine free parameters, start,
  seed 2026, population 12), the same budget for every family, h bounds adapted to the scale;
  then experiments/karlsruhe_validation.py on the best set.  Candidates that differ from a
  family's reference only by a constant factor of h (k_r = k_rR k_n; d50 fixed) have the same
  calibration with h rescaled (same normalised box, so the same CMA-ES history); the study
  checks that by evaluating the rescaled best set on the eight tests.
* karlsruhe_mixed: the second protocol for three families (kn, knr, slip): the eight drained tests
  and one undrained test (TMU3, scored on q and p), the same budget and seed; the same validation.
* pressure: strain to peak of TMD16-25 and q(5 %)/q(20 %) of TMD1-5, measured and modelled (the
  families' calibrated sets, and the default law's committed calibrations, COMMITTED_KARLSRUHE).
* other_sands: for the candidates named by --other (default: the two best on Karlsruhe), a
  calibration on Toyoura (Verdugo & Ishihara 1996, VI_TMD1-6) and on Dobrany (CID1-3).
* report: results.md (tables) and figures in --out.

The reserved Karlsruhe TMU-MT-AP series is not used.  Seeds: CMA-ES seed 2026 everywhere.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
import granlab  # noqa: E402,F401  (before numpy: its BLAS single-threaded, as under the CLI)
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from granlab import config as C  # noqa: E402
from granlab.driver import run_test  # noqa: E402
from granlab.experiments import load_experiment  # noqa: E402

SEED = 2026
M_DEFAULT = 0.01

# name -> (equation, unit of h, family, factor): within a family h_eff = factor * h_ref-scale,
# so h = h_ref / factor gives the same model.  K_RR, M, D50 of the Karlsruhe protocol (fixed).
KFS_KRR, KFS_D50 = 0.26, 0.14
CANDIDATES = {
    "kn_over_fn": ("h_eff = h k_n / f_n", "-", "kn", 1.0),
    "kr_over_fn": ("h_eff = h k_r / f_n = h k_rR k_n / f_n", "-", "kn", KFS_KRR),
    "m_kr_over_fn": ("h_eff = h m k_r / f_n", "-", "kn", M_DEFAULT * KFS_KRR),
    "none": ("h_eff = h", "1/mm", "slip", 1.0),
    "per_d50": ("h_eff = h / d50", "-", "slip", 1.0 / KFS_D50),
    "chang_hicher": ("h_eff = h (k_r / f_n) |1 - alpha.s / alpha_b| / alpha_b", "-", "ch", 1.0),
    "sanisand_b0": ("h_eff = h (f_ref / f_n)^(1/2) / d50", "-", "sb0", 1.0),
    # with the reversal memory (hardening_memory: reversal): h_eff of the scale over the distance
    # w = <(alpha - alpha_in).s> travelled since the contact's last load reversal (SANISAND's whole form)
    "kn_over_fn+reversal": ("h_eff = h k_n / (f_n w)", "-", "knr", 1.0),
    "m_kr_over_fn+reversal": ("h_eff = h m k_r / (f_n w)", "-", "knr", M_DEFAULT * KFS_KRR),
    "sanisand_b0+reversal": ("h_eff = h (f_ref / f_n)^(1/2) / (d50 w)", "-", "sbr", 1.0),
}


def cand_params(cand: str) -> dict:
    """The sand parameters that make a candidate: its hardening scale, and its memory after '+'."""
    scale, _, memory = cand.partition("+")
    return {"hardening_scale": scale, "hardening_memory": memory or "none"}
# per family: the reference candidate and its h box (lower, upper, start) on the Karlsruhe protocol
FAMILIES = {
    # the protocol's start h = 0.1; box 1e4 wide as in configs/calibrate_karlsruhe.yaml (upper 20, not
    # 50, so that every rescaled member stays inside the schema's h <= 1e4)
    "kn": ("kn_over_fn", (0.002, 20.0, 0.1)),
    # h_eff of the protocol's start at p = 200 kPa (0.1 k_n/f_n ~ 1400 / mm); the box of issue 12
    "slip": ("none", (20.0, 1.0e4, 1400.0)),
    # same initial slope as the kn start along s: h k_rR = 0.1 alpha_b (alpha_b ~ 0.55)
    "ch": ("chang_hicher", (0.002, 20.0, 0.2)),
    # h_eff of the slip family's start at p = 200 kPa (f_n ~ 2 f_ref): 1400 / mm = h / (sqrt(2) d50)
    "sb0": ("sanisand_b0", (4.0, 2000.0, 280.0)),
    # the square-root law over the distance since the last reversal: the sb0 start at a distance
    # (alpha - alpha_in).s = 0.3 (about half the bound), h = 280 x 0.3; a box 500 wide as sb0's
    "sbr": ("sanisand_b0+reversal", (1.2, 600.0, 84.0)),
    # the ratio family over the distance: the kn start at a distance of 0.3, h = 0.1 x 0.3; kn's box
    "knr": ("kn_over_fn+reversal", (0.0006, 6.0, 0.03)),
}
KARLSRUHE_FREE = """\
  kn0_N_per_mm: {lower: 5.0, upper: 1000.0, scale: log}
  phi_c_deg: {lower: 26.0, upper: 38.0}
  e_ref: {lower: 0.90, upper: 1.30, start: 0.986}
  lambda: {lower: 0.005, upper: 0.5, scale: log, start: 0.0398}
  xi: {lower: 0.1, upper: 1.0, start: 0.5}
  n_b: {lower: 0.1, upper: 5.0}
  n_d: {lower: 0.2, upper: 8.0}
  A_d: {lower: 0.05, upper: 5.0, scale: log}
"""
CALIBRATION = ("TMD2", "TMD5", "TMD7", "TMD10", "TMD17", "TMD20", "TMD22", "TMD25")


def h_box(cand: str) -> tuple[float, float, float]:
    fam = CANDIDATES[cand][2]
    ref, (lo, hi, st) = FAMILIES[fam]
    f = CANDIDATES[cand][3] / CANDIDATES[ref][3]
    return lo / f, hi / f, st / f


def granlab_cmd() -> list[str]:
    return [sys.executable, "-m", "granlab.cli"]


def env() -> dict:
    e = dict(os.environ)
    e["PYTHONPATH"] = str(ROOT) + (os.pathsep + e["PYTHONPATH"] if e.get("PYTHONPATH") else "")
    return e


def log(msg: str) -> None:
    print(msg, flush=True)


# --------------------------------------------------------------------- helpers
def sand_dict(name_or_path, **params) -> dict:
    p = Path(name_or_path)
    if not p.suffix:
        p = C.REPO_SANDS / f"{name_or_path}.yaml"
    d = yaml.safe_load(p.read_text())
    d["parameters"] = {**d["parameters"], **params}
    return d


def run_config(cfg_path: Path, sand: dict, tests=None):
    """Run a config's tests with another sand; -> {name: (test, Result)}."""
    new = C.load_config(cfg_path).updated_copy(str(cfg_path), sand=sand, tests=tests)
    return new, {t.name: (t, run_test(new, t)) for t in new.tests}


def at(x, y, x0):
    x, y = np.asarray(x, float), np.asarray(y, float)
    if len(x) == 0 or x0 > x.max() + 1e-12:
        return float("nan")
    return float(np.interp(x0, x, y))


ETA_COMPRESSIBILITY = 1.0  # the stress ratio q/p at which the volumetric strains of two tests are compared


def curve_figures(d: pd.DataFrame) -> dict:
    """Figures of one drained compression curve (compression positive, eps in [-])."""
    ea, q, ev = d["eps_a"].to_numpy(float), d["q_kPa"].to_numpy(float), d["eps_v"].to_numpy(float)
    p = d["p_kPa"].to_numpy(float)
    i = int(np.argmax(q))
    j = int(np.argmax(ev))
    end = ea[-1]
    # the contracting branch (up to the largest contraction): eps_v at a given stress ratio, and the
    # stress ratio of the largest contraction (phase transformation)
    eta = q[: j + 1] / p[: j + 1]
    rising = bool(np.all(np.diff(eta) > 0))
    ev_eta = float(np.interp(ETA_COMPRESSIBILITY, eta, ev[: j + 1])) if rising and eta[-1] >= ETA_COMPRESSIBILITY \
        else float("nan")
    # softening: q at the end at least 5 % below the peak, peak before the end
    return dict(eps_peak=float(ea[i]), q_peak_kPa=float(q[i]), eps_dilation_onset=float(ea[j]),
                max_contraction=float(ev[j]), eta_max_contraction=float(eta[-1]), eps_v_at_eta1=ev_eta,
                q1_kPa=at(ea, q, 0.01), q5_over_q20=at(ea, q, 0.05) / at(ea, q, 0.20),
                softens=bool(q[-1] < 0.95 * q[i] and ea[i] < end - 1e-9), eps_end=float(end))


# --------------------------------------------------------------------- table 2
def stage_table2(out: Path) -> None:
    for cand in CANDIDATES:
        f = out / f"table2_{cand}.csv"
        if f.exists():
            continue
        rows = []
        for prog, sand_name in (("hostun_drained", "hostun"), ("cambria_drained", "cambria")):
            sand = sand_dict(sand_name, **cand_params(cand))
            cfg, res = run_config(ROOT / "configs" / f"{prog}.yaml", sand)
            for name, (t, r) in res.items():
                row = dict(programme=prog, test=name, omega_deg=t.omega_deg, p0_kPa=t.initial.p_kPa,
                           e0=t.initial.e0, status=r.status, reason=r.reason[:120])
                if len(r.data) > 1:
                    row.update(curve_figures(r.data))
                    r.data.to_csv(out / "runs" / f"table2_{cand}_{name}.csv.gz", index=False, float_format="%.6g")
                rows.append(row)
        pd.DataFrame(rows).to_csv(f, index=False, float_format="%.5g")
        log(f"table2: {cand} done")


def table2_summary(df: pd.DataFrame) -> dict:
    h = df[df.programme == "hostun_drained"]
    c = df[df.programme == "cambria_drained"]
    dense = h[(h.e0 <= 0.60 + 1e-9) & (h.p0_kPa <= 200 + 1e-9)]
    loose = h[(h.e0 >= 0.72) & (h.p0_kPa >= 400 - 1e-9)]
    s = dict(completed=f"{int((df.status == 'completed').sum())}/{len(df)}")
    s["hostun_dense_eps_peak"] = list(dense.eps_peak)
    s["hostun_dense_q_peak"] = list(dense.q_peak_kPa)
    s["hostun_dense_soften"] = int(dense.softens.sum())
    s["hostun_dense_n"] = len(dense)
    s["hostun_loose_q5_q20"] = list(loose.q5_over_q20)
    s["cambria_eps_peak"] = list(c.eps_peak)
    n_q1 = n_con = n_eta = n_eta_p = n_p = 0
    for p0, g in c.groupby("p0_kPa"):
        a, b = g[g.omega_deg == 0], g[g.omega_deg == 90]
        if len(a) and len(b):
            n_p += 1
            n_q1 += int(a.q1_kPa.iloc[0] > b.q1_kPa.iloc[0])
            n_con += int(a.max_contraction.iloc[0] < b.max_contraction.iloc[0])
            if "eps_v_at_eta1" in g and np.isfinite(a.eps_v_at_eta1.iloc[0]) and np.isfinite(b.eps_v_at_eta1.iloc[0]):
                n_eta_p += 1  # both contract up to q/p = 1
                n_eta += int(a.eps_v_at_eta1.iloc[0] < b.eps_v_at_eta1.iloc[0])
    s["cambria_q1_larger_at_0"] = f"{n_q1}/{n_p}"
    s["cambria_less_contraction_at_0"] = f"{n_con}/{n_p}"
    s["cambria_less_eps_v_at_eta1_at_0"] = f"{n_eta}/{n_eta_p}" if n_eta_p else "–"
    if "eta_max_contraction" in c:
        s["cambria_eta_max_contraction_0_90"] = [list(c[c.omega_deg == 0].eta_max_contraction),
                                                 list(c[c.omega_deg == 90].eta_max_contraction)]
    done = dict(
        dense=all(0.015 <= v <= 0.08 for v in dense.eps_peak) and s["hostun_dense_soften"] == len(dense),
        loose=all(0.5 <= v <= 0.9 for v in loose.q5_over_q20),
        cambria=all(0.015 <= v <= 0.08 for v in c.eps_peak),
        omega=n_q1 == n_p and n_con == n_p,
        complete=bool((df.status == "completed").all()))
    s["done_when"] = done
    return s


# --------------------------------------------------------------------- karlsruhe
MIXED_TEST = "TMU3"  # the undrained test of the second protocol (p0 = 300 kPa, e0 = 0.822: the middle of TMU1-6)
MIXED_FAMILIES = ("kn", "knr", "slip")


def write_calibration(out: Path, cand: str, budget: int, mixed: bool = False) -> Path:
    """The calibration config of a candidate on the protocol of configs/calibrate_karlsruhe.yaml;
    mixed: the second protocol, the eight drained tests and MIXED_TEST, the undrained test scored on
    q and p (undrained_curves)."""
    d = out / ("karlsruhe_mixed" if mixed else "karlsruhe") / cand
    d.mkdir(parents=True, exist_ok=True)
    lo, hi, st = h_box(cand)
    sand = sand_dict("karlsruhe_fine_sand", **cand_params(cand), h=st)
    sand["name"] = f"Karlsruhe fine sand (start of the study, hardening_scale {cand})"
    (d / "start_sand.yaml").write_text(yaml.safe_dump(sand, sort_keys=False))
    rel = os.path.relpath(ROOT / "configs" / ("karlsruhe_drained_undrained.yaml" if mixed else "karlsruhe_drained.yaml"), d)
    tests = list(CALIBRATION) + ([MIXED_TEST] if mixed else [])
    what = f"drained TMD tests and {MIXED_TEST}" if mixed else "drained TMD tests"
    text = (f"# hardening study: the protocol of configs/calibrate_karlsruhe.yaml{' with ' + MIXED_TEST if mixed else ''}, "
            f"hardening_scale {cand}\n"
            f"title: Karlsruhe fine sand, {what} (CMA-ES), hardening_scale {cand}\n"
            f"sand: start_sand.yaml\nrun_config: {rel}\n"
            f"tests: [{', '.join(tests)}]\nparameters:\n{KARLSRUHE_FREE}"
            f"  h: {{lower: {lo:.6g}, upper: {hi:.6g}, scale: log, start: {st:.6g}}}\n"
            "curves: {q_kPa: 1.0, eps_v: 1.0}\n"
            + ("undrained_curves: {q_kPa: 1.0, p_kPa: 1.0}\n" if mixed else "")
            + "objective: mean_nrmse\npenalty: 1000.0\n"
            f"optimizer: {{population: 12, sigma0: 0.25, budget: {budget}, seed: {SEED}, restarts: 1}}\n"
            "best_sets: {k: 5, min_distance: 0.1}\n")
    (d / "calibrate.yaml").write_text(text)
    return d


def calibrate(d: Path, cfg: Path, budget: int, workers: int) -> None:
    res = d / "calibration"
    if (res / "best_sand.yaml").exists() and (res / "history.csv").exists():
        n = len(pd.read_csv(res / "history.csv", comment="#"))
        if n >= budget:
            return
    cmd = granlab_cmd() + ["calibrate", str(cfg), "--out", str(res), "--workers", str(workers),
                           "--budget", str(budget)]
    if (res / "checkpoint.json").exists():
        cmd.append("--resume")
    log(" ".join(cmd))
    subprocess.run(cmd, check=False, env=env(), cwd=ROOT)


def rescaled_sand(best: Path, cand: str) -> dict:
    """A family's best sand with h rescaled for the equivalent candidate cand."""
    d = yaml.safe_load(best.read_text())
    ref = FAMILIES[CANDIDATES[cand][2]][0]
    d["parameters"]["h"] = float(d["parameters"]["h"]) * CANDIDATES[ref][3] / CANDIDATES[cand][3]
    d["parameters"].update(cand_params(cand))
    d["name"] = d["name"] + f", rescaled to hardening_scale {cand}"
    return d


def objective_of(sand: dict) -> float:
    from granlab.analysis.compare import compare, configured_end
    cfg, res = run_config(ROOT / "configs" / "karlsruhe_drained.yaml", sand, CALIBRATION)
    vals = []
    for name, (t, r) in res.items():
        if not r.completed:
            return float("nan")
        exp, _ = load_experiment(cfg.experiment_path(t))
        cm = compare(r.data, exp, end=configured_end(t))
        vals.append((cm["q_kPa"] + cm["eps_v"]) / 2)
    return float(np.mean(vals))


def stage_karlsruhe(out: Path, budget: int, workers: int) -> None:
    for fam, (ref, _) in FAMILIES.items():
        d = write_calibration(out, ref, budget)
        calibrate(d, d / "calibrate.yaml", budget, workers)
        best = d / "calibration" / "best_sand.yaml"
        if best.exists() and not (d / "validation" / "validation.csv").exists():
            subprocess.run([sys.executable, str(ROOT / "experiments" / "karlsruhe_validation.py"), str(best),
                            "--out", str(d / "validation"), "--workers", str(workers)], check=False, env=env(), cwd=ROOT)
    # equivalent members: same calibration with h rescaled, checked on the eight tests
    f = out / "karlsruhe" / "equivalence.json"
    eq = json.loads(f.read_text()) if f.exists() else {}
    for cand, (_, _, fam, _) in CANDIDATES.items():
        ref = FAMILIES[fam][0]
        best = out / "karlsruhe" / ref / "calibration" / "best_sand.yaml"
        if cand == ref or cand in eq or not best.exists():
            continue
        sand = rescaled_sand(best, cand)
        (out / "karlsruhe" / f"best_sand_{cand}.yaml").write_text(yaml.safe_dump(sand, sort_keys=False))
        eq[cand] = dict(reference=ref, h=sand["parameters"]["h"], objective=objective_of(sand),
                        objective_reference=objective_of(yaml.safe_load(best.read_text())))
        f.write_text(json.dumps(eq, indent=1))
        log(f"equivalence {cand} vs {ref}: {eq[cand]}")


# --------------------------------------------------------------------- undrained (Table 2)
UNDRAINED_STATES = {"dense": 0.60, "loose": 0.85}  # e0 of the Hostun samples at p0 = 100 kPa
UNDRAINED_P0, UNDRAINED_AMPLITUDE, UNDRAINED_CYCLES = 100.0, 20.0, 20


def stage_undrained(out: Path) -> None:
    f = out / "undrained.csv"
    old = pd.read_csv(f) if f.exists() else None
    rows = [] if old is None else old.to_dict("records")
    have = set() if old is None else set(old.candidate)
    for cand in CANDIDATES:
        if cand in have:
            continue
        sand = sand_dict("hostun", **cand_params(cand))
        for state, e0 in UNDRAINED_STATES.items():
            ini = {"p_kPa": UNDRAINED_P0, "e0": e0}
            mono = {"name": "monotonic", "initial": ini, "steps": [
                {"kind": "triaxial", "drainage": "undrained", "until": {"eps_a": 0.05, "liquefaction": True}}]}
            cyc = {"name": "cyclic", "initial": ini, "steps": [
                {"kind": "cyclic_triaxial", "drainage": "undrained", "control": "stress",
                 "amplitude_q_kPa": UNDRAINED_AMPLITUDE,
                 "until": {"cycles": UNDRAINED_CYCLES, "liquefaction": True}}]}
            cfg = C.config_from_dict({"sand": sand, "tests": [mono, cyc]})
            rm, rc = (run_test(cfg, t) for t in cfg.tests)
            dm, dc = rm.data, rc.data
            i = int(np.argmin(dm["p_kPa"].to_numpy(float)))
            rows.append(dict(candidate=cand, state=state, e0=e0, monotonic_status=rm.status,
                             p_min_over_p0=float(dm["p_kPa"].iloc[i]) / UNDRAINED_P0,
                             eps_a_at_p_min=float(dm["eps_a"].iloc[i]),
                             q_end_kPa=float(dm["q_kPa"].iloc[-1]), eps_a_end=float(dm["eps_a"].iloc[-1]),
                             cyclic_status=rc.status, cycles=int(dc["cycle"].max()),
                             p_end_cyclic_over_p0=float(dc["p_kPa"].iloc[-1]) / UNDRAINED_P0,
                             reason=(rm.reason + " | " + rc.reason)[:160]))
        pd.DataFrame(rows).to_csv(f, index=False, float_format="%.5g")
        log(f"undrained: {cand} done")


def stage_karlsruhe_mixed(out: Path, budget: int, workers: int) -> None:
    """The second protocol: the eight drained tests and one undrained (MIXED_TEST), per family of
    MIXED_FAMILIES, the same budget and seed; then the same validation."""
    for fam in MIXED_FAMILIES:
        ref = FAMILIES[fam][0]
        d = write_calibration(out, ref, budget, mixed=True)
        calibrate(d, d / "calibrate.yaml", budget, workers)
        best = d / "calibration" / "best_sand.yaml"
        if best.exists() and not (d / "validation" / "validation.csv").exists():
            subprocess.run([sys.executable, str(ROOT / "experiments" / "karlsruhe_validation.py"), str(best),
                            "--out", str(d / "validation"), "--workers", str(workers)], check=False, env=env(), cwd=ROOT)


# --------------------------------------------------------------------- pressure
def measured_figures(path: Path) -> dict:
    exp, _ = load_experiment(path)
    exp = exp[exp.eps_a <= 0.21]  # to 20 % (a point just beyond it for the interpolation at 20 %)
    return curve_figures(exp)


# the default law's calibrations of configs/calibrate_karlsruhe.yaml (docs/calibration_karlsruhe.md)
COMMITTED_KARLSRUHE = {"default, 2400 evaluations": "karlsruhe_fine_sand_calibrated_nine_free.yaml",
                       "default, k_rR and n_e free, 2400": "karlsruhe_fine_sand_calibrated_krR_ne.yaml",
                       "default, k_rR and n_e free, wide boxes, 2400 (the headline)":
                           "karlsruhe_fine_sand_calibrated.yaml",
                       "default, with TMU3, k_rR and n_e free, 2400": "karlsruhe_fine_sand_calibrated_mixed_krR_ne.yaml"}


def stage_pressure(out: Path) -> None:
    f = out / "pressure.csv"
    old = pd.read_csv(f) if f.exists() else None
    rows = [] if old is None else old.to_dict("records")
    have = set() if old is None else set(old.model)
    tests = [f"TMD{i}" for i in list(range(1, 6)) + list(range(16, 26))]
    cfg_all = ROOT / "configs" / "karlsruhe_drained_all.yaml"
    cfg = C.load_config(cfg_all)
    for t in cfg.tests:
        if t.name in tests and "measured" not in have:
            m = measured_figures(cfg.experiment_path(t))
            rows.append(dict(model="measured", test=t.name, p0_kPa=t.initial.p_kPa, e0=t.initial.e0, **m))
    # the families' 360-evaluation sets, then the default law's committed calibrations (2400 evaluations)
    sets = [(ref, out / "karlsruhe" / ref / "calibration" / "best_sand.yaml") for ref, _ in FAMILIES.values()]
    sets += [(name, ROOT / "configs" / "sands" / f) for name, f in COMMITTED_KARLSRUHE.items()]
    for ref, best in sets:
        if not best.exists() or ref in have:
            continue
        _, res = run_config(cfg_all, yaml.safe_load(best.read_text()), tests)
        for name, (t, r) in res.items():
            row = dict(model=ref, test=name, p0_kPa=t.initial.p_kPa, e0=t.initial.e0, status=r.status)
            if len(r.data) > 1:
                row.update(curve_figures(r.data))
            rows.append(row)
    pd.DataFrame(rows).to_csv(f, index=False, float_format="%.5g")


# --------------------------------------------------------------------- other sands
OTHER = {
    # name: (run config, tests, curves, start sand overrides)
    "toyoura": ("toyoura_drained.yaml", [f"VI_TMD{i}" for i in range(1, 7)], "{sigma_ratio: 1.0, eps_v: 1.0}",
                dict(d50_mm=0.2)),
    "dobrany": ("dobrany_drained.yaml", ["CID1", "CID2", "CID3"], "{q_kPa: 1.0, eps_v: 1.0}",
                dict(d50_mm=0.4641)),
}
OTHER_FREE = """\
  kn0_N_per_mm: {{lower: 5.0, upper: 2000.0, scale: log, start: {kn0:.6g}}}
  phi_c_deg: {{lower: 26.0, upper: 40.0}}
  e_ref: {{lower: {elo:.4g}, upper: {ehi:.4g}, start: {est:.4g}}}
  lambda: {{lower: 0.005, upper: 0.5, scale: log}}
  xi: {{lower: 0.1, upper: 1.0}}
  n_b: {{lower: 0.1, upper: 5.0}}
  n_d: {{lower: 0.2, upper: 8.0}}
  A_d: {{lower: 0.05, upper: 5.0, scale: log}}
"""


def stage_other(out: Path, cands: list[str], budget: int, workers: int) -> None:
    for sand_key, (rc, tests, curves, over) in OTHER.items():
        for cand in cands:
            d = out / sand_key / cand
            d.mkdir(parents=True, exist_ok=True)
            best_k = out / "karlsruhe" / FAMILIES[CANDIDATES[cand][2]][0] / "calibration" / "best_sand.yaml"
            src = rescaled_sand(best_k, cand) if FAMILIES[CANDIDATES[cand][2]][0] != cand else yaml.safe_load(best_k.read_text())
            p = src["parameters"]
            # start: the candidate's Karlsruhe set, k_n0 scaled by d50 (same elastic moduli)
            kn0 = p["kn0_N_per_mm"] * over["d50_mm"] / KFS_D50
            e0s = [t.initial.e0 for t in C.load_config(ROOT / "configs" / rc).tests]
            est = max(e0s) + 0.05
            lo, hi, st = h_box(cand)
            if CANDIDATES[cand][2] == "slip":  # h per mm: scale the start with 1 / d50
                st = p["h"] * KFS_D50 / over["d50_mm"] if cand == "none" else p["h"]
            else:
                st = p["h"]
            st = min(max(st, lo * 1.01), hi / 1.01)
            sand = {"name": f"{sand_key} (start of the study, hardening_scale {cand})",
                    "source": f"Karlsruhe calibration of the hardening study, k_n0 scaled by d50",
                    "parameters": {**p, **over, "kn0_N_per_mm": kn0, "e_ref": est},
                    "fabric": src.get("fabric", {"a20": 0.0, "a22": 0.0, "b22": 0.0})}
            (d / "start_sand.yaml").write_text(yaml.safe_dump(sand, sort_keys=False))
            text = (f"# hardening study: {sand_key} drained tests, hardening_scale {cand}\n"
                    f"title: {sand_key} drained (CMA-ES), hardening_scale {cand}\n"
                    f"sand: start_sand.yaml\nrun_config: {os.path.relpath(ROOT / 'configs' / rc, d)}\n"
                    f"tests: [{', '.join(tests)}]\nparameters:\n"
                    + OTHER_FREE.format(kn0=kn0, elo=max(e0s) - 0.05, ehi=max(e0s) + 0.6, est=est)
                    + f"  h: {{lower: {lo:.6g}, upper: {hi:.6g}, scale: log, start: {st:.6g}}}\n"
                    f"curves: {curves}\nobjective: mean_nrmse\npenalty: 1000.0\n"
                    f"optimizer: {{population: 12, sigma0: 0.25, budget: {budget}, seed: {SEED}, restarts: 1}}\n"
                    "best_sets: {k: 5, min_distance: 0.1}\n")
            (d / "calibrate.yaml").write_text(text)
            calibrate(d, d / "calibrate.yaml", budget, workers)


# --------------------------------------------------------------------- report
def pct(v):
    return "–" if v is None or (isinstance(v, float) and not math.isfinite(v)) else f"{100 * v:.1f} %"


def eta_pt(s: dict) -> str:
    """The range of the stress ratio at the largest contraction of the Cambria tests, ω = 0° / 90°."""
    v = s.get("cambria_eta_max_contraction_0_90")
    if not v:
        return "–"
    return " / ".join(f"{min(x):.2f}–{max(x):.2f}" for x in v)


def stage_report(out: Path, cands_other: list[str]) -> None:
    lines = ["# Hardening-scale study: results", "",
             "Written by `python experiments/hardening_study.py` (see docs/hardening_scale.md).", ""]
    lines += ["## Table 2 programmes, parameters unchanged", "",
              "| candidate | h_eff | completed | Hostun dense peak ε_a | Hostun dense softens | Hostun loose q(5 %)/q(20 %) "
              "| Cambria peak ε_a | Cambria ω=0° larger q(1 %) | ω=0° smaller largest contraction "
              "| ω=0° smaller ε_v at q/p = 1 | q/p at the largest contraction, ω = 0° / 90° |",
              "|---|---|---|---|---|---|---|---|---|---|---|"]
    summ = {}
    for cand, (eq, unit, fam, _) in CANDIDATES.items():
        f = out / f"table2_{cand}.csv"
        if not f.exists():
            continue
        s = table2_summary(pd.read_csv(f))
        summ[cand] = s
        rng = lambda v: f"{100 * min(v):.2f}–{100 * max(v):.2f} %" if v else "–"  # noqa: E731
        rr = lambda v: f"{min(v):.2f}–{max(v):.2f}" if v else "–"  # noqa: E731
        lines.append(f"| `{cand}` | {eq.replace('|', chr(92) + '|')} | {s['completed']} | {rng(s['hostun_dense_eps_peak'])} | "
                     f"{s['hostun_dense_soften']}/{s['hostun_dense_n']} | {rr(s['hostun_loose_q5_q20'])} | "
                     f"{rng(s['cambria_eps_peak'])} | {s['cambria_q1_larger_at_0']} | {s['cambria_less_contraction_at_0']} | "
                     f"{s['cambria_less_eps_v_at_eta1_at_0']} | {eta_pt(s)} |")
    (out / "table2_summary.json").write_text(json.dumps(summ, indent=1, default=str))
    lines += ["", "Per test: `table2_<candidate>.csv` (peak strain and q_peak, strain at the onset of dilation = "
              "strain at the largest contraction, q at 1 %, q(5 %)/q(20 %)).", ""]
    lines += ["## Karlsruhe: calibration (same budget, seed 2026) and prediction", "",
              "| candidate | family | h (best) | objective (8 tests) | evaluations | failed | 8 calibration q / ε_v "
              "| 17 unseen drained q / ε_v | TMU1–6 q / p′ | TMU7–12 q / p′ |", "|---|---|---|---|---|---|---|---|---|---|"]
    eqv = out / "karlsruhe" / "equivalence.json"
    eqv = json.loads(eqv.read_text()) if eqv.exists() else {}
    for cand, (_, _, fam, _) in CANDIDATES.items():
        ref = FAMILIES[fam][0]
        d = out / "karlsruhe" / ref
        if not (d / "calibration" / "history.csv").exists():
            continue
        hist = pd.read_csv(d / "calibration" / "history.csv", comment="#")
        ok = hist[hist.status == "ok"]
        b = ok.loc[ok.objective.idxmin()] if len(ok) else None
        h = b["h"] if b is not None else float("nan")
        if cand != ref:
            h = eqv.get(cand, {}).get("h", h * CANDIDATES[ref][3] / CANDIDATES[cand][3])
        meds = {}
        vf = d / "validation" / "validation.csv"
        if vf.exists():
            v = pd.read_csv(vf)
            for g in v.group.unique():
                sub = v[v.group == g]
                second = sub["nrmse_eps_v"] if g.startswith("drained") else sub["nrmse_p"]
                meds[g] = f"{pct(sub.nrmse_q.median())} / {pct(second.median())}"
        lines.append(f"| `{cand}` | {fam}{'' if cand == ref else ' (= ' + ref + ', h rescaled)'} | {h:.4g} | "
                     f"{b['objective'] if b is not None else float('nan'):.4f} | {len(hist)} | "
                     f"{int((hist.status != 'ok').sum())} | {meds.get('drained, calibration (8)', '–')} | "
                     f"{meds.get('drained, predicted (17)', '–')} | {meds.get('undrained TC, predicted (TMU1-6)', '–')} | "
                     f"{meds.get('undrained TE, predicted (TMU7-12)', '–')} |")
    if eqv:
        lines += ["", "Equivalence check (objective on the eight tests of the rescaled best set against its family's):", ""]
        for cand, e in eqv.items():
            lines.append(f"- `{cand}` (h = {e['h']:.6g}): {e['objective']:.10f} against `{e['reference']}` "
                         f"{e['objective_reference']:.10f}")
    mixed_rows = []
    for fam in MIXED_FAMILIES:
        ref = FAMILIES[fam][0]
        d = out / "karlsruhe_mixed" / ref
        hf, vf = d / "calibration" / "history.csv", d / "validation" / "validation.csv"
        if not (hf.exists() and vf.exists()):
            continue
        hist = pd.read_csv(hf, comment="#")
        ok = hist[hist.status == "ok"]
        b = ok.loc[ok.objective.idxmin()]
        v = pd.read_csv(vf)
        dr = v[v.group == "drained, predicted (17)"]
        tc = v[v.group == "undrained TC, predicted (TMU1-6)"]
        tc5 = tc[tc.test != MIXED_TEST]
        te = v[v.group == "undrained TE, predicted (TMU7-12)"]
        fit = v[v.test == MIXED_TEST].iloc[0]
        mixed_rows.append(f"| `{ref}` | {fam} | {b['h']:.4g} | {b['objective']:.4f} | {len(hist)} | "
                          f"{int((hist.status != 'ok').sum())} | {pct(fit.nrmse_q)} / {pct(fit.nrmse_p)} | "
                          f"{pct(dr.nrmse_q.median())} / {pct(dr.nrmse_eps_v.median())} | "
                          f"{pct(tc5.nrmse_q.median())} / {pct(tc5.nrmse_p.median())} | "
                          f"{pct(tc.nrmse_q.median())} / {pct(tc.nrmse_p.median())} | "
                          f"{pct(te.nrmse_q.median())} / {pct(te.nrmse_p.median())} |")
    if mixed_rows:
        lines += ["", f"## Karlsruhe, second protocol: the eight drained tests and {MIXED_TEST} (q and p)", "",
                  "| candidate | family | h (best) | objective (9 tests) | evaluations | failed "
                  f"| {MIXED_TEST} fitted q / p′ | 17 unseen drained q / ε_v | TMU1–6 without {MIXED_TEST} q / p′ "
                  "| TMU1–6 q / p′ | TMU7–12 q / p′ |", "|---|---|---|---|---|---|---|---|---|---|---|"] + mixed_rows
    pf = out / "pressure.csv"
    if pf.exists():
        p = pd.read_csv(pf)
        models = [m for m in p.model.unique() if m != "measured"] + ["measured"]  # the measurement last
        lines += ["", "## Pressure dependence (Karlsruhe, calibrated sets)", "",
                  "Strain to peak of the dense TMD16–25 and q(5 %)/q(20 %) of the loose TMD1–5 (measured to 20 %):", "",
                  "| test | p0 [kPa] | e0 | " + " | ".join(models) + " |",
                  "|---|---|---|" + "---|" * len(models)]
        for t in p.test.unique():
            g = p[p.test == t]
            key = "q5_over_q20" if int(t[3:]) <= 5 else "eps_peak"
            cells = []
            for mname in models:
                r = g[g.model == mname]
                v = r[key].iloc[0] if len(r) and key in r and pd.notna(r[key].iloc[0]) else float("nan")
                cells.append(f"{v:.2f}" if key == "q5_over_q20" else pct(v))
            lines.append(f"| {t} ({'q5/q20' if key == 'q5_over_q20' else 'ε_peak'}) | {g.p0_kPa.iloc[0]:.0f} | "
                         f"{g.e0.iloc[0]:.3f} | " + " | ".join(cells) + " |")
    uf = out / "undrained.csv"
    if uf.exists():
        u = pd.read_csv(uf)
        lines += ["", "## Undrained, Table 2's Hostun set unchanged (p0 = 100 kPa)", "",
                  f"Monotonic compression to 5 %: the lowest p / p0 (and its ε_a); cycles of q = ±{UNDRAINED_AMPLITUDE:g} kPa "
                  f"to liquefaction or {UNDRAINED_CYCLES} cycles: the cycles started and p / p0 at the end.", "",
                  "| candidate | " + " | ".join(f"{s} (e0 = {e:.2f}): lowest p/p0 monotonic | cycles | p/p0 after"
                                                for s, e in UNDRAINED_STATES.items()) + " |",
                  "|---|" + "---|---|---|" * len(UNDRAINED_STATES)]
        for cand in CANDIDATES:
            g = u[u.candidate == cand]
            if g.empty:
                continue
            cells = []
            for state in UNDRAINED_STATES:
                r = g[g.state == state].iloc[0]
                liq = (" (liquefied)" if r.cyclic_status == "liquefied" else
                       " (flows in extension: its strength there is below the amplitude)"
                       if "strain limit" in str(r.reason) else "")
                cells.append(f"{r.p_min_over_p0:.2f} at {100 * r.eps_a_at_p_min:.2f} % | {int(r.cycles)}{liq} | "
                             f"{r.p_end_cyclic_over_p0:.2f}")
            lines.append(f"| `{cand}` | " + " | ".join(cells) + " |")
    lines += ["", "## Other sands (calibrated)", "", "| sand | candidate | objective | evaluations | failed | best h |",
              "|---|---|---|---|---|---|"]
    for sand_key in OTHER:
        # every candidate calibrated on the sand so far (those of --other first)
        for cand in list(dict.fromkeys(list(cands_other) + list(CANDIDATES))):
            hf = out / sand_key / cand / "calibration" / "history.csv"
            if hf.exists():
                hist = pd.read_csv(hf, comment="#")
                ok = hist[hist.status == "ok"]
                b = ok.loc[ok.objective.idxmin()] if len(ok) else None
                lines.append(f"| {sand_key} | `{cand}` | {b['objective']:.4f} | {len(hist)} | "
                             f"{int((hist.status != 'ok').sum())} | {b['h']:.4g} |" if b is not None else
                             f"| {sand_key} | `{cand}` | – | {len(hist)} | {len(hist)} | – |")
    (out / "results.md").write_text("\n".join(lines) + "\n")
    figures(out)
    print("\n".join(lines))


def figures(out: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    runs = out / "runs"
    for prog, tests in (("hostun", ["hostun_dense_p100", "hostun_loose_p400"]), ("cambria", None)):
        fig, axs = plt.subplots(1, 2, figsize=(11, 4.2))
        for k, cand in enumerate(CANDIDATES):
            f = out / f"table2_{cand}.csv"
            if not f.exists():
                continue
            df = pd.read_csv(f)
            df = df[df.programme == f"{prog}_drained"]
            pick = df.iloc[[0]] if prog == "hostun" else df[(df.p0_kPa == df.p0_kPa.min())]
            for _, r in pick.iterrows():
                rf = runs / f"table2_{cand}_{r.test}.csv.gz"
                if not rf.exists():
                    continue
                d = pd.read_csv(rf)
                ls = "-" if r.omega_deg == 0 else "--"
                lab = f"{cand}" + (f", ω={r.omega_deg:.0f}°" if prog == "cambria" else "")
                axs[0].plot(100 * d.eps_a, d.q_kPa, ls, color=f"C{k}", label=lab)
                axs[1].plot(100 * d.eps_a, 100 * d.eps_v, ls, color=f"C{k}")
        axs[0].set_xlabel("axial strain ε_a [%]"); axs[0].set_ylabel("q [kPa]")
        axs[1].set_xlabel("axial strain ε_a [%]"); axs[1].set_ylabel("volumetric strain ε_v [%] (compression +)")
        axs[0].legend(fontsize=7)
        what = "first test of configs/hostun_drained.yaml" if prog == "hostun" else "configs/cambria_drained.yaml at its lowest p0"
        fig.suptitle(f"{prog.capitalize()}, Table 2 unchanged, per hardening scale ({what})", fontsize=9)
        fig.tight_layout()
        fig.savefig(out / f"table2_{prog}.png", dpi=110)
        plt.close(fig)
    pf = out / "pressure.csv"
    if pf.exists():
        p = pd.read_csv(pf)
        fig, axs = plt.subplots(1, 2, figsize=(11, 4.2))
        for k, mname in enumerate(p.model.unique()):
            g = p[p.model == mname]
            d = g[g.test.str[3:].astype(int) >= 16]
            lo = g[g.test.str[3:].astype(int) <= 5]
            mk = "ks" if mname == "measured" else f"C{k}o"
            axs[0].plot(d.p0_kPa, 100 * d.eps_peak, mk, label=mname, alpha=0.8)
            axs[1].plot(lo.p0_kPa, lo.q5_over_q20, mk, label=mname, alpha=0.8)
        axs[0].set_xscale("log"); axs[1].set_xscale("log")
        axs[0].set_xlabel("p0 [kPa]"); axs[0].set_ylabel("strain to peak of TMD16–25 [%]")
        axs[1].set_xlabel("p0 [kPa]"); axs[1].set_ylabel("q(5 %)/q(20 %) of TMD1–5 [-]")
        axs[0].legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(out / "pressure_dependence.png", dpi=110)
        plt.close(fig)


def best_two(out: Path) -> list[str]:
    """The two families with the lowest mean of the unseen-drained and TMU1-6 medians."""
    scores = []
    for fam, (ref, _) in FAMILIES.items():
        vf = out / "karlsruhe" / ref / "validation" / "validation.csv"
        if vf.exists():
            v = pd.read_csv(vf)
            a = v[v.group == "drained, predicted (17)"]
            b = v[v.group == "undrained TC, predicted (TMU1-6)"]
            s = np.mean([a.nrmse_q.median(), a.nrmse_eps_v.median(), b.nrmse_q.median(), b.nrmse_p.median()])
            scores.append((s, ref))
    return [r for _, r in sorted(scores)[:2]]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "hardening_scale")
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--budget", type=int, default=360, help="evaluations per Karlsruhe calibration")
    ap.add_argument("--other-budget", type=int, default=144, help="evaluations per Toyoura / Dobrany calibration")
    ap.add_argument("--other", default="", help="candidates for Toyoura and Dobrany (default: the best two)")
    ap.add_argument("--stages", default="table2,undrained,karlsruhe,karlsruhe_mixed,pressure,other_sands,report")
    a = ap.parse_args(argv)
    out = a.out.resolve()
    (out / "runs").mkdir(parents=True, exist_ok=True)
    stages = a.stages.split(",")
    if "table2" in stages:
        stage_table2(out)
    if "undrained" in stages:
        stage_undrained(out)
    if "karlsruhe" in stages:
        stage_karlsruhe(out, a.budget, a.workers)
    if "karlsruhe_mixed" in stages:
        stage_karlsruhe_mixed(out, a.budget, a.workers)
    if "pressure" in stages:
        stage_pressure(out)
    others = [c for c in a.other.split(",") if c] or best_two(out)
    if "other_sands" in stages:
        stage_other(out, others, a.other_budget, a.workers)
    if "report" in stages:
        stage_report(out, others)


if __name__ == "__main__":
    main()
