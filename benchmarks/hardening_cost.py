#!/usr/bin/env python3
"""The run time of the quickstart test under the hardening laws that the study weighs for the
default (docs/hardening_scale.md, "The default"): kn_over_fn (the default until 2026-12-19),
m_kr_over_fn, and both with the reversal memory (m_kr_over_fn+reversal: the default since).  Paper's Table 2 Hostun set, configs/quickstart.yaml's test and numerics;
medians of --repeats runs in one process after a warm-up run, the ratio to kn_over_fn.

    python benchmarks/hardening_cost.py [--repeats 5]
"""

from __future__ import annotations

import granlab  # noqa: F401  (first: it sets the BLAS threads before numpy is imported)

import argparse
import statistics
import sys
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from granlab import config as C  # noqa: E402
from granlab.driver import run_test  # noqa: E402

LAWS = {"kn_over_fn": {"hardening_scale": "kn_over_fn", "hardening_memory": "none"},
        "kn_over_fn+reversal": {"hardening_scale": "kn_over_fn", "hardening_memory": "reversal"},
        "m_kr_over_fn": {"hardening_scale": "m_kr_over_fn", "hardening_memory": "none"},
        "m_kr_over_fn+reversal": {"hardening_scale": "m_kr_over_fn", "hardening_memory": "reversal"}}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    a = ap.parse_args(argv)
    path = ROOT / "configs" / "quickstart.yaml"
    base = C.load_config(path)
    sand = yaml.safe_load(open(C.REPO_SANDS / "hostun.yaml"))
    med = {}
    print("| law | median [ms] | ratio | increments | rejected | status |\n|---|---|---|---|---|---|")
    for name, over in LAWS.items():
        cfg = base.updated_copy(str(path), sand={**sand, "parameters": {**sand["parameters"], **over}})
        run_test(cfg, cfg.tests[0])  # warm-up (compilation, caches)
        ts = []
        for _ in range(a.repeats):
            t0 = time.perf_counter()
            r = run_test(cfg, cfg.tests[0])
            ts.append(time.perf_counter() - t0)
        med[name] = statistics.median(ts)
        print(f"| {name} | {1e3 * med[name]:.1f} | {med[name] / med['kn_over_fn']:.2f} | "
              f"{r.meta['increments']} | {r.meta.get('rejected')} | {r.status} |", flush=True)


if __name__ == "__main__":
    main()
