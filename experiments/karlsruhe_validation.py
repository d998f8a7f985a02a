#!/usr/bin/env python3
"""Karlsruhe fine sand with one parameter set: the eight calibration tests, the other 17
drained tests and the undrained TMU1-12, each against its measurement.

    python experiments/karlsruhe_validation.py SAND.yaml [--out DIR] [--workers N]

Per test: NRMSE of q and eps_v (drained) or of q and p' (undrained) against axial strain
(granlab.programme, the runner and metric of granlab run and calibrate: RMS of simulation minus
measurement at the measured strains up to the test's configured end, a simulation that stopped
early counting with its last value, divided by the measured range of the whole curve), and the
mean of the two.  Per group: the medians.  Writes DIR/validation.csv and DIR/validation.md; prints the table.
The reserved TMU-MT-AP series is not used.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
import granlab  # noqa: E402,F401  (before numpy: its BLAS single-threaded, as under the CLI)
import pandas as pd  # noqa: E402

from granlab import config as C  # noqa: E402
from granlab.programme import run_programme  # noqa: E402

CALIBRATION = ("TMD2", "TMD5", "TMD7", "TMD10", "TMD17", "TMD20", "TMD22", "TMD25")
CONFIGS = (ROOT / "configs" / "karlsruhe_drained_all.yaml", ROOT / "configs" / "karlsruhe_undrained.yaml")


def group(name: str) -> str:
    if name in CALIBRATION:
        return "drained, calibration (8)"
    if name.startswith("TMD"):
        return "drained, predicted (17)"
    return "undrained TC, predicted (TMU1-6)" if int(name[3:]) <= 6 else "undrained TE, predicted (TMU7-12)"


def _one(args):
    cfg_path, sand_path, name = args
    sand = C.load_sand(Path(sand_path)).model_dump(mode="json", by_alias=True)
    cfg = C.load_config(cfg_path).updated_copy(str(cfg_path), sand=sand, tests=[name])
    t0 = time.perf_counter()
    prog = run_programme(cfg)
    res, cm = prog.results[0], prog.scores[name]["nrmse"]
    second = "eps_v" if name.startswith("TMD") else "p_kPa"
    q, s = cm.get("q_kPa"), cm.get(second)
    return dict(test=name, group=group(name), status=res.status, nrmse_q=q,
                **{f"nrmse_{second.replace('_kPa', '')}": s},
                nrmse_mean=(q + s) / 2 if q is not None and s is not None else None,
                eps_a_end=float(res.data["eps_a"].iloc[-1]), time_s=time.perf_counter() - t0,
                reason=res.reason)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sand", type=Path)
    ap.add_argument("--out", type=Path, default=ROOT / "outputs" / "karlsruhe_validation")
    ap.add_argument("--workers", type=int, default=1)
    a = ap.parse_args(argv)
    jobs = []
    for cfg_path in CONFIGS:
        for t in C.load_config(cfg_path).tests:
            jobs.append((str(cfg_path), str(a.sand.resolve()), t.name))
    t0 = time.perf_counter()
    if a.workers > 1:
        with ProcessPoolExecutor(a.workers) as ex:
            rows = list(ex.map(_one, jobs))
    else:
        rows = [_one(j) for j in jobs]
    wall = time.perf_counter() - t0
    df = pd.DataFrame(rows)
    a.out.mkdir(parents=True, exist_ok=True)
    df.to_csv(a.out / "validation.csv", index=False, float_format="%.5g")
    lines = [f"sand: {a.sand}", "", "| group | tests | failed | median NRMSE q | median NRMSE eps_v / p' |",
             "|---|---|---|---|---|"]
    order = ["drained, calibration (8)", "drained, predicted (17)", "undrained TC, predicted (TMU1-6)",
             "undrained TE, predicted (TMU7-12)"]
    for g in order:
        d = df[df["group"] == g]
        if d.empty:
            continue
        second = d["nrmse_eps_v"] if g.startswith("drained") else d["nrmse_p"]
        ok = d["status"].isin(["completed", "liquefied"])
        med = lambda s: f"{100 * statistics.median(s.dropna()):.1f} %" if s.notna().any() else "-"  # noqa: E731
        lines.append(f"| {g} | {len(d)} | {int((~ok).sum())} | {med(d['nrmse_q'])} | {med(second)} |")
    lines += ["", "| test | group | status | NRMSE q | NRMSE eps_v | NRMSE p' |", "|---|---|---|---|---|---|"]
    pct = lambda v: "-" if pd.isna(v) else f"{100 * v:.1f} %"  # noqa: E731
    for _, r in df.iterrows():
        lines.append(f"| {r['test']} | {r['group']} | {r['status']} | {pct(r['nrmse_q'])} | "
                     f"{pct(r.get('nrmse_eps_v'))} | {pct(r.get('nrmse_p'))} |")
    lines += ["", f"{len(df)} simulations in {wall:.1f} s wall time ({a.workers} worker(s))"]
    (a.out / "validation.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
