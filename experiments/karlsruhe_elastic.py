#!/usr/bin/env python3
"""The contact stiffness of Karlsruhe fine sand from the unloading branches of its oedometric
tests (OE1-12 of Wichtmann & Triantafyllidis 2016), the first stage of a two-stage calibration.

Why: the eight drained triaxial tests of the calibration cannot tell the elastic stiffness
(docs/calibration_karlsruhe.md, "a ridge toward rigid contacts": at fixed h k_n0 the plastic slip
is the same), yet an undrained test turns every plastic contraction into a fall of p through it.
The unloading of an oedometric test from 407 kPa is mostly elastic and measures it.

What: for each OE test, the model is loaded oedometrically from an isotropic p0 = P0_KPA to the
test's largest sigma_1 (407 kPa) and unloaded to UNLOAD_TO_KPA, with e0 chosen so that e at the
largest sigma_1 is the measured one; the score of a test is the RMS, over the measured unloading
points with sigma_1 >= UNLOAD_TO_KPA, of the strain recovered since the largest sigma_1,
model against measurement, divided by the measured recovered strain at UNLOAD_TO_KPA.  k_n0 and
n_e minimise the mean score (scipy least_squares in (log k_n0, n_e)); the other parameters are
the sand's.  Writes OUT/elastic_fit.md and OUT/elastic_fit.csv (the measured and simulated
unloading curves at the optimum) and prints the table.

    python experiments/karlsruhe_elastic.py configs/sands/karlsruhe_fine_sand_calibrated.yaml \
        --tests OE1 OE5 OE9 OE12 --out docs/calibration_karlsruhe/oe_elastic/stage_one
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
import granlab  # noqa: E402,F401  (before numpy: its BLAS single-threaded, as under the CLI)
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from scipy.optimize import least_squares  # noqa: E402

from granlab import config as C  # noqa: E402
from granlab.driver import run_test  # noqa: E402

HERE = ROOT / "experiments" / "karlsruhe_fine_sand"
P0_KPA = 5.0  # the model's isotropic start [kPa] (the measurements start at sigma_1 = 0)
UNLOAD_TO_KPA = 10.0  # the unloading branch is scored down to this sigma_1 [kPa]


def measured(name: str) -> tuple[pd.DataFrame, float, float]:
    """(the unloading branch from the largest sigma_1 down to UNLOAD_TO_KPA, with eps_rec = the
    strain recovered since the peak; the largest sigma_1 [kPa]; e there)."""
    d = pd.read_csv(HERE / f"{name}.csv", comment="#")
    i = int(d["sigma_1_kPa"].idxmax())
    j = int(d["sigma_1_kPa"].iloc[i:].idxmin())
    u = d.iloc[i:j + 1].copy()
    u = u[u["sigma_1_kPa"] >= UNLOAD_TO_KPA]
    u["eps_rec"] = float(d["eps_a"].iloc[i]) - u["eps_a"]
    return u, float(d["sigma_1_kPa"].iloc[i]), float(d["e"].iloc[i])


def simulate(sand: dict, name: str, e_peak: float, s_max: float):
    """The model's oedometric loading to s_max and unloading to UNLOAD_TO_KPA: (sigma_1 [kPa],
    strain recovered since s_max) of the unloading rows, and the run's status."""
    def run(e0):
        cfg = C.config_from_dict({"sand": sand, "tests": [{"name": name, "initial": {"p_kPa": P0_KPA, "e0": e0},
                                  "steps": [{"kind": "oedometric", "direction": "loading",
                                             "until": {"sigma_a_kPa": s_max}},
                                            {"kind": "oedometric", "direction": "unloading",
                                             "until": {"sigma_a_kPa": UNLOAD_TO_KPA}}]}]})
        return run_test(cfg, cfg.tests[0])
    e0 = e_peak
    for _ in range(3):  # e0 such that e at s_max is the measured one (the loading compacts)
        res = run(e0)
        d = res.data
        load = d[d["step"] == 1]
        if not len(load):
            break
        e0 += e_peak - float(load["e"].iloc[-1])
    d = res.data
    un = d[d["step"] == 2]
    load = d[d["step"] == 1]
    if not len(un) or not len(load):
        return None, res.status
    eps_peak = float(load["eps_a"].iloc[-1])
    return (un["sigma_1_kPa"].to_numpy(), eps_peak - un["eps_a"].to_numpy()), res.status


def score(sim, meas: pd.DataFrame) -> float:
    s, rec = sim
    order = np.argsort(s)
    r = np.interp(meas["sigma_1_kPa"].to_numpy(), s[order], rec[order])
    return float(np.sqrt(np.mean((r - meas["eps_rec"].to_numpy()) ** 2)) / float(meas["eps_rec"].max()))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sand", type=Path)
    ap.add_argument("--tests", nargs="+", default=["OE1", "OE5", "OE9", "OE12"])
    ap.add_argument("--out", type=Path, default=ROOT / "outputs" / "karlsruhe_elastic")
    a = ap.parse_args(argv)
    base = C.load_sand(a.sand).model_dump(mode="json", by_alias=True)
    data = {n: measured(n) for n in a.tests}
    t0 = time.perf_counter()
    n_eval = [0]

    def sand_of(x):
        s = {**base, "parameters": {**base["parameters"], "kn0_N_per_mm": math.exp(x[0]), "ne": float(x[1])}}
        return s

    def residuals(x):
        n_eval[0] += 1
        out = []
        for n, (meas, s_max, e_pk) in data.items():
            sim, status = simulate(sand_of(x), n, e_pk, s_max)
            out.append(score(sim, meas) if sim is not None else 10.0)
        return np.array(out)

    p = base["parameters"]
    x0 = np.array([math.log(p["kn0_N_per_mm"]), p["ne"]])
    r0 = residuals(x0)
    fit = least_squares(residuals, x0, bounds=([math.log(1.0), 0.0], [math.log(1e4), 0.95]), diff_step=1e-2,
                        xtol=1e-3, ftol=1e-4, max_nfev=40)
    x = fit.x
    r = residuals(x)
    rows = []
    for n, (meas, s_max, e_pk) in data.items():
        for label, xx in (("start", x0), ("fit", x)):
            sim, _ = simulate(sand_of(xx), n, e_pk, s_max)
            s, rec = sim
            order = np.argsort(s)
            for sm, em in zip(meas["sigma_1_kPa"], meas["eps_rec"]):
                rows.append(dict(test=n, set=label, sigma_1_kPa=sm, eps_rec_measured=em,
                                 eps_rec_model=float(np.interp(sm, s[order], rec[order]))))
    a.out.mkdir(parents=True, exist_ok=True)
    pd.DataFrame(rows).to_csv(a.out / "elastic_fit.csv", index=False, float_format="%.6g")
    lines = [f"sand: {a.sand}; tests: {', '.join(a.tests)}; {n_eval[0]} evaluations, "
             f"{time.perf_counter() - t0:.0f} s", "",
             "| | k_n0 [N/mm] | n_e [-] | " + " | ".join(f"{n} score" for n in a.tests) + " | mean |",
             "|---|---|---|" + "---|" * len(a.tests) + "---|"]
    for label, xx, rr in (("start (the sand's)", x0, r0), ("fit", x, r)):
        lines.append(f"| {label} | {math.exp(xx[0]):.4g} | {xx[1]:.4g} | "
                     + " | ".join(f"{100 * v:.1f} %" for v in rr) + f" | {100 * float(np.mean(rr)):.1f} % |")
    lines += ["", "score: RMS of the strain recovered on unloading (model against measurement, at the measured "
              f"sigma_1 >= {UNLOAD_TO_KPA:g} kPa) over the measured recovered strain at {UNLOAD_TO_KPA:g} kPa"]
    (a.out / "elastic_fit.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
