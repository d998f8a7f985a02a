#!/usr/bin/env python3
"""Write the Karlsruhe fine sand run configs from the converted files' sidecars:

- configs/karlsruhe_undrained.yaml: the undrained triaxial tests TMU1-12 (TMU1-6 compression,
  TMU7-12 extension), p0 of the first measured row, e0 of the third-party transcription in
  ../shared/data/karlsruhe_fine_sand_wichtmann2016/undrained_initial_states.csv, each sheared
  to the largest axial strain measured;
- configs/karlsruhe_drained_all.yaml: the drained tests TMD1-25, p0 and e0 of the first
  measured row, to 20 % axial strain (as configs/karlsruhe_drained.yaml, the eight of the
  calibration);
- configs/karlsruhe_drained_undrained.yaml: both sets in one (a calibration on drained and
  undrained tests together).
The reserved TMU-MT-AP series is not used.

    python experiments/karlsruhe_configs.py
"""

from pathlib import Path

import pandas as pd
import yaml

ROOT = Path(__file__).resolve().parent.parent
HERE = ROOT / "experiments" / "karlsruhe_fine_sand"

HEADER_D = """\
# Karlsruhe fine sand, drained triaxial compression TMD1-25 against the measurements; p0 and e0
# from the first measured row; to 20 % axial strain.  configs/karlsruhe_drained.yaml holds the
# eight of these used for calibration.
# Written by experiments/karlsruhe_configs.py; sand: the calibration on TMD2, 5, 7, 10, 17, 20,
# 22, 25 (configs/sands/karlsruhe_fine_sand_calibrated.yaml, docs/calibration_karlsruhe.md).
"""

HEADER_DU = """\
# Karlsruhe fine sand, drained TMD1-25 and undrained TMU1-12 together (the two configs below in
# one): the run config of a calibration on drained and undrained tests (undrained_curves).
# Written by experiments/karlsruhe_configs.py.
"""

HEADER = """\
# Karlsruhe fine sand, undrained triaxial compression (TMU1-6) and extension (TMU7-12) against
# the measurements; p0 from the first measured row, e0 from a third-party transcription (see the
# experiment sidecars); each test sheared to the largest axial strain measured.
# Written by experiments/karlsruhe_configs.py; sand: the calibration on TMD2, 5, 7, 10, 17, 20,
# 22, 25 (configs/sands/karlsruhe_fine_sand_calibrated.yaml, docs/calibration_karlsruhe.md).
"""


def main():
    tests = []
    for i in range(1, 13):
        name = f"TMU{i}"
        meta = yaml.safe_load(open(HERE / f"{name}.yaml"))
        d = pd.read_csv(HERE / f"{name}.csv", comment="#")
        ext = meta["path"] == "triaxial_extension"
        end = float(d["eps_a"].min() if ext else d["eps_a"].max())
        tests.append({
            "name": name, "omega_deg": float(meta["omega_deg"]),
            "initial": {"p_kPa": round(float(meta["p0_kPa"]), 3), "e0": float(meta["e0"])},
            "steps": [{"kind": "triaxial", "drainage": "undrained",
                       "direction": "extension" if ext else "compression",
                       "until": {"eps_a": round(end, 4), "liquefaction": True}}],
            "experiment": {"path": f"../experiments/karlsruhe_fine_sand/{name}.csv"}})
    undrained = tests
    cfg = {"title": "Karlsruhe fine sand, undrained triaxial TMU1-12 against the measurements",
           "sand": "karlsruhe_fine_sand_calibrated",
           "numerics": {"rule": "bazant_oh_37"},
           "tests": tests}
    out = ROOT / "configs" / "karlsruhe_undrained.yaml"
    out.write_text(HEADER + yaml.safe_dump(cfg, sort_keys=False))
    print(f"wrote {out}")
    tests = []
    for i in range(1, 26):
        name = f"TMD{i}"
        meta = yaml.safe_load(open(HERE / f"{name}.yaml"))
        tests.append({
            "name": name, "omega_deg": float(meta["omega_deg"]),
            "initial": {"p_kPa": round(float(meta["p0_kPa"]), 3), "e0": round(float(meta["e0"]), 4)},
            "steps": [{"kind": "triaxial", "drainage": "drained", "direction": "compression",
                       "until": {"eps_a": 0.2}}],
            "experiment": {"path": f"../experiments/karlsruhe_fine_sand/{name}.csv"}})
    cfg = {"title": "Karlsruhe fine sand, drained triaxial TMD1-25 against the measurements",
           "sand": "karlsruhe_fine_sand_calibrated", "numerics": {"rule": "bazant_oh_37"}, "tests": tests}
    out = ROOT / "configs" / "karlsruhe_drained_all.yaml"
    out.write_text(HEADER_D + yaml.safe_dump(cfg, sort_keys=False))
    print(f"wrote {out}")
    cfg = {"title": "Karlsruhe fine sand, drained TMD1-25 and undrained TMU1-12 against the measurements",
           "sand": "karlsruhe_fine_sand_calibrated", "numerics": {"rule": "bazant_oh_37"},
           "tests": tests + undrained}
    out = ROOT / "configs" / "karlsruhe_drained_undrained.yaml"
    out.write_text(HEADER_DU + yaml.safe_dump(cfg, sort_keys=False))
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
