#!/usr/bin/env python3
"""Two calibrations started together into one --out, N trials: how many end with one refused.

    python benchmarks/concurrent_calibrations.py [--trials 10]

Each trial starts two `granlab calibrate` processes at once on a small synthetic problem (the
provisional Karlsruhe sand's own drained compression to 3 % as the "experiment", phi_c and e_ref
free, 21 directions, budget 12) into one fresh folder, and records their exit codes.  The
target: in every trial one exits 0 and the other is refused with exit 2 ("in use by another
granlab command" or "a calibration checkpoint is already there"), and the folder holds one
complete calibration and no lock.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

import granlab  # noqa: F401  (before numpy: single-threaded BLAS, as under the CLI)
import yaml

from granlab import config as C
from granlab.driver import run_test


def make_problem(tmp: Path) -> Path:
    test = {"name": "S1", "initial": {"p_kPa": 100.0, "e0": 0.80},
            "steps": [{"kind": "triaxial", "drainage": "drained", "direction": "compression", "until": {"eps_a": 0.03}}]}
    run = {"title": "synthetic", "sand": "karlsruhe_fine_sand", "numerics": {"rule": "bazant_oh_21", "d_eps": 0.002},
           "tests": [test]}
    (tmp / "truth.yaml").write_text(yaml.safe_dump(run, sort_keys=False))
    cfg = C.load_config(tmp / "truth.yaml")
    res = run_test(cfg, cfg.tests[0])
    res.data[["eps_a", "eps_v", "q_kPa", "p_kPa", "e"]].to_csv(tmp / "S1.csv", index=False, float_format="%.12g")
    test["experiment"] = {"path": "S1.csv"}
    (tmp / "run.yaml").write_text(yaml.safe_dump(run, sort_keys=False))
    cal = {"title": "concurrency", "sand": "karlsruhe_fine_sand", "run_config": "run.yaml",
           "parameters": {"phi_c_deg": {"lower": 25.0, "upper": 40.0, "start": 36.0},
                          "e_ref": {"lower": 0.85, "upper": 1.15, "start": 1.08}},
           "optimizer": {"population": 6, "budget": 12, "seed": 3}}
    (tmp / "cal.yaml").write_text(yaml.safe_dump(cal, sort_keys=False))
    return tmp / "cal.yaml"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=10)
    args = ap.parse_args()
    ok = 0
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        cal = make_problem(tmp)
        for trial in range(args.trials):
            out = tmp / f"out{trial}"
            procs = [subprocess.Popen([sys.executable, "-m", "granlab.cli", "calibrate", str(cal), "--out", str(out)],
                                      cwd=tmp, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
                     for _ in range(2)]
            codes = [p.wait() for p in procs]
            errs = [p.stderr.read().strip().splitlines() for p in procs]
            refused = [e[-1] for c, e in zip(codes, errs) if c == 2 and e]
            good = (sorted(codes) == [0, 2] and (out / "checkpoint.json").is_file()
                    and not (out / ".granlab.lock").exists())
            ok += good
            print(f"trial {trial + 1:2d}: exit codes {codes}; refused: {refused[0] if refused else '-'}")
    print(f"{ok} of {args.trials} trials: one calibration ran, the other was refused")
    return 0 if ok == args.trials else 1


if __name__ == "__main__":
    sys.exit(main())
