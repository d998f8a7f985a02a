"""Result files: per-test CSV (unit-bearing columns) and summary.json."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from . import __version__
from . import config as C
from .driver.run import Result

CONVENTION = ("compression positive; strains dimensionless (0.01 = 1 %), totals from the test start; "
              "axis 1 = axial; q = sigma_1 - (sigma_2 + sigma_3)/2 direction-signed sqrt(3 J2) "
              "(negative in extension)")

REFERENCES = [
    "Seed paper: An anisotropic micromechanical model for granular materials: development and validation "
    "of a novel contact law (CH model with a SANISAND-type contact law).",
    "Chang, C.S. & Hicher, P.-Y. (2005). An elasto-plastic model for granular materials with microstructural "
    "consideration. Int. J. Solids Struct. 42, 4258-4277.",
    "Dafalias, Y.F. & Manzari, M.T. (2004). Simple plasticity sand model accounting for fabric change effects. "
    "J. Eng. Mech. 130(6), 622-634.",
    "Taiebat, M. & Dafalias, Y.F. (2008). SANISAND: Simple anisotropic sand plasticity model. "
    "Int. J. Numer. Anal. Methods Geomech. 32, 915-948.",
    "Bazant, Z.P. & Oh, B.H. (1986). Efficient numerical integration on the surface of a sphere. "
    "ZAMM 66(1), 37-49.",
]

FLOAT_FORMAT = "%.10g"


def summarize(res: Result) -> dict:
    df = res.data
    out = dict(name=res.name, status=res.status, reason=res.reason, run_time_s=round(res.run_time_s, 4),
               increments=res.meta.get("increments", 0), cutbacks=res.meta.get("cutbacks", 0))
    if len(df) > 1:
        i = int(np.argmax(np.abs(df["q_kPa"].to_numpy())))
        last = df.iloc[-1]
        out.update(peak_q_kPa=float(df["q_kPa"].iloc[i]), eps_a_at_peak=float(df["eps_a"].iloc[i]),
                   final_eps_a=float(last["eps_a"]), final_q_kPa=float(last["q_kPa"]),
                   final_p_kPa=float(last["p_kPa"]), final_eta=float(last["eta"]), final_e=float(last["e"]),
                   final_eps_v=float(last["eps_v"]))
        if "u_kPa" in df:
            out["final_u_kPa"] = float(last["u_kPa"])
        if "cycle" in df:
            out["cycles_started"] = int(df["cycle"].max())
    return {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in out.items()}


def write_csv(res: Result, path: Path) -> None:
    header = [f"# granlab {__version__} | test {res.name} | status: {res.status}"]
    if not res.completed:
        header.append(f"# INCOMPLETE: {res.reason}")
    header.append(f"# {CONVENTION}")
    with open(path, "w") as fh:
        fh.write("\n".join(header) + "\n")
        res.data.to_csv(fh, index=False, float_format=FLOAT_FORMAT)


def write_summary(cfg: C.Config, results: list[Result], out: Path, extra: dict | None = None,
                  per_test: dict | None = None) -> dict:
    summary = dict(
        granlab_version=__version__,
        config_hash=C.config_hash(cfg),
        convention=CONVENTION,
        units=dict(stress="kPa", strain="-", angle="deg"),
        references=REFERENCES,
        tests=[summarize(r) | {"csv": f"{r.name}.csv"} | (per_test or {}).get(r.name, {}) for r in results],
        config=C.canonical(cfg),
    )
    if extra:
        summary.update(extra)
    (out / "summary.json").write_text(json.dumps(summary, indent=2, allow_nan=False))
    return summary
