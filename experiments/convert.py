#!/usr/bin/env python3
"""Convert the published data sets of ../shared/data into granlab's experiment convention.

    python experiments/convert.py [--data ../shared/data] [--out experiments]

Every number comes from the source CSV files (themselves lossless copies of the
published files, see each SOURCE.md); the only operations are column selection,
unit conversion (percent -> fraction) and, where stated, a sign or an offset
(excess pore pressure = pore pressure - its first value).  Nothing is smoothed,
resampled or edited by hand.  The Karlsruhe TMU-MT-AP series is reserved for
blind validation and is NOT converted.

Convention of the written files (see experiments/README.md): compression
positive, strains dimensionless, stresses in kPa (effective), one CSV per test
with unit-bearing column names and a sidecar <test>.yaml with the test
conditions, the source and the citation.
"""

from __future__ import annotations

import argparse
import csv
import shutil
from decimal import Decimal
from pathlib import Path

import yaml

RESERVED = ("TMU-MT", "TMU-AP")


def _num(tok: str) -> Decimal:
    # exact decimal arithmetic: the written numbers are the published digits, shifted
    float(tok)  # refuse anything that is not a number
    return Decimal(tok.strip())


def read_csv(path: Path, skip: int = 0):
    with open(path, newline="") as fh:
        rows = [r for r in csv.reader(fh) if r and not r[0].startswith("#")]
    return rows[skip], [[_num(t) for t in r] for r in rows[skip + 1:]]


def write(out: Path, name: str, columns: list[str], rows: list[list[float]], meta: dict) -> None:
    out.mkdir(parents=True, exist_ok=True)
    with open(out / f"{name}.csv", "w", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(columns)
        for r in rows:
            w.writerow([_fmt(v) for v in r])
    meta = {"name": name, **meta, "columns": columns}
    (out / f"{name}.yaml").write_text(yaml.safe_dump(meta, sort_keys=False, allow_unicode=True))


def pct(v: Decimal) -> Decimal:
    return v.scaleb(-2)


def _fmt(v) -> str:
    if isinstance(v, Decimal):
        t = format(v.normalize(), "f") if abs(v.adjusted()) < 12 else str(v)
        return "0" if t in ("-0", "0") else t
    return repr(float(v))


KARLSRUHE_CITE = ("Wichtmann T., Triantafyllidis T. (2016). An experimental database for the development, "
                  "calibration and verification of constitutive models for sand with focus to cyclic loading: "
                  "Part I - tests with monotonic loading and stress cycles. Acta Geotechnica 11(4):739-761. "
                  "doi:10.1007/s11440-015-0402-z")


def karlsruhe(src: Path, out: Path) -> int:
    n = 0
    base = src / "karlsruhe_fine_sand_wichtmann2016"
    dest = out / "karlsruhe_fine_sand"
    for i in range(1, 26):
        hdr, rows = read_csv(base / "csv" / "TMD" / f"TMD{i}.csv")
        assert hdr[:7] == ["eps1[%]", "epsv[%]", "eps3[%]", "epsq[%]", "e[-]", "q[kPa]", "p_eff[kPa]"], hdr
        data = [[pct(r[0]), pct(r[1]), pct(r[2]), r[4], r[5], r[6]] for r in rows]
        write(dest, f"TMD{i}", ["eps_a", "eps_v", "eps_r", "e", "q_kPa", "p_kPa"], data, dict(
            material="Karlsruhe fine sand (d50 = 0.14 mm, Cu = 1.5, Gs = 2.65, e_max = 1.054, e_min = 0.677)",
            drainage="drained", path="triaxial_compression", omega_deg=0.0,
            p0_kPa=float(rows[0][6]), e0=float(rows[0][4]),
            original=f"karlsruhe_fine_sand_wichtmann2016/csv/TMD/TMD{i}.csv (byte copy: original/TMD/TMD{i}.dat)",
            conversion="strains / 100 (percent to fraction); eps3 -> eps_r; columns epsq, eta dropped (derived)",
            source="Karlsruhe fine sand database (Wichtmann & Triantafyllidis), KIT/Ruhr-Univ. Bochum",
            citation=KARLSRUHE_CITE, reserved=False))
        n += 1
    e0s = {}
    with open(base / "undrained_initial_states.csv") as fh:
        for r in csv.DictReader(fh):
            e0s[r["test"]] = (float(r["e0"]), r["path"], float(r["p0_nominal_kPa"]))
    for i in range(1, 13):
        hdr, rows = read_csv(base / "csv" / "TMU" / f"TMU{i}.csv")
        assert hdr == ["eps1[%]", "u[kPa]", "sigma3[kPa]", "sigma3_eff[kPa]", "sigma1[kPa]", "sigma1_eff[kPa]",
                       "p_eff[kPa]", "q[kPa]"], hdr
        u0 = rows[0][1]
        data = [[pct(r[0]), r[1] - u0, r[5], r[3], r[6], r[7]] for r in rows]
        e0, path, p0n = e0s[f"TMU{i}"]
        write(dest, f"TMU{i}", ["eps_a", "u_kPa", "sigma_1_kPa", "sigma_3_kPa", "p_kPa", "q_kPa"], data, dict(
            material="Karlsruhe fine sand", drainage="undrained",
            path="triaxial_compression" if path == "TC" else "triaxial_extension", omega_deg=0.0,
            p0_kPa=float(rows[0][6]), p0_nominal_kPa=p0n, e0=e0,
            e0_source="undrained_initial_states.csv (third-party transcription, +-0.0005 at best, possibly +-0.01)",
            original=f"karlsruhe_fine_sand_wichtmann2016/csv/TMU/TMU{i}.csv (byte copy: original/TMU/TMU{i}.dat)",
            conversion=("eps1 / 100; u_kPa = u - u(first row) (excess over the back pressure); sigma_1/3 effective; "
                        "total stresses dropped"),
            source="Karlsruhe fine sand database (Wichtmann & Triantafyllidis), KIT/Ruhr-Univ. Bochum",
            citation=KARLSRUHE_CITE, reserved=False))
        n += 1
    for i in range(1, 13):
        hdr, rows = read_csv(base / "csv" / "OE" / f"OE{i}.csv")
        assert hdr == ["sigma1[kPa]", "eps1[%]", "e[-]"], hdr
        data = [[pct(r[1]), r[0], r[2]] for r in rows]
        write(dest, f"OE{i}", ["eps_a", "sigma_1_kPa", "e"], data, dict(
            material="Karlsruhe fine sand", drainage="drained", path="oedometric", omega_deg=0.0,
            e0=float(rows[0][2]), p0_kPa=None,
            original=f"karlsruhe_fine_sand_wichtmann2016/csv/OE/OE{i}.csv (byte copy: original/OE/OE{i}.dat)",
            conversion="eps1 / 100", source="Karlsruhe fine sand database (Wichtmann & Triantafyllidis)",
            citation=KARLSRUHE_CITE, reserved=False))
        n += 1
    shutil.copy(base / "SOURCE.md", dest / "SOURCE.md")
    return n


def toyoura_vi(src: Path, out: Path) -> int:
    base = src / "toyoura_verdugo_ishihara1996_drained_wang2026" / "transcribed_from_ladruno"
    dest = out / "toyoura_verdugo_ishihara1996"
    n = 0
    for i in range(1, 7):
        f = base / f"wang34_Tokyo_TMD{i}.csv"
        meta = {}
        for line in f.read_text().splitlines():
            if line.startswith("# ") and ":" in line:
                k, v = line[2:].split(":", 1)
                meta[k.strip()] = v.strip()
        hdr, rows = read_csv(f)
        assert hdr == ["eps_a_pct", "sr", "eps_v_pct"], hdr
        data = [[pct(r[0]), r[1], pct(r[2])] for r in rows]
        s3 = float(meta["sigma3_kPa"])
        write(dest, f"VI_TMD{i}", ["eps_a", "sigma_ratio", "eps_v"], data, dict(
            material="Toyoura sand (Gs 2.65, e_max 0.977, e_min 0.597)", drainage="drained",
            path="triaxial_compression", omega_deg=0.0, sigma_3_kPa=s3, p0_kPa=s3, e0=float(meta["e0"]),
            original=f"toyoura_verdugo_ishihara1996_drained_wang2026/transcribed_from_ladruno/{f.name}",
            conversion="strains / 100; sigma_ratio = sigma_1'/sigma_3' as given (absolute stresses not in the files)",
            source="digitised figures (Wang 2026 database, CC-BY-4.0)",
            citation=("Verdugo R., Ishihara K. (1996). The steady state of sandy soils. Soils and Foundations "
                      "36(2):81-91; Wang H. (2026) Sand Triaxial Test Database, 4TU.ResearchData, "
                      "doi:10.4121/086847a6-ba39-4d66-973b-6b93028c7ad8"), reserved=False))
        n += 1
    shutil.copy(base.parent / "SOURCE.md", dest / "SOURCE.md")
    return n


def dobrany(src: Path, out: Path) -> int:
    base = src / "dobrany_sand_soilmodels"
    dest = out / "dobrany_sand"
    n = 0
    for i in (1, 2, 3):
        f = base / "csv" / f"CID-REC-{i}.csv"
        with open(f, newline="") as fh:
            allrows = list(csv.reader(fh))
        e0 = float(allrows[0][1])
        hdr = allrows[1]
        assert hdr[0].startswith("epax") and hdr[2].startswith("q") and hdr[3].startswith("epv"), hdr
        rows = [[_num(t) for t in r[:4]] for r in allrows[2:] if r and r[0] != ""]
        data = [[pct(r[0]), r[1], r[2], pct(r[3])] for r in rows]
        write(dest, f"CID{i}", ["eps_a", "sigma_3_kPa", "q_kPa", "eps_v"], data, dict(
            material="Dobrany sand (SW, Gs 2.65)", drainage="drained", path="triaxial_compression",
            omega_deg=0.0, e0=e0, p0_kPa=float(rows[0][1]), sigma_3_kPa=float(rows[0][1]),
            original=f"dobrany_sand_soilmodels/csv/CID-REC-{i}.csv (sheet of original/SoilModels-labProtocol-Sand.xlsx)",
            conversion="strains / 100; sigrad' -> sigma_3_kPa (nominal, held constant)",
            source="SoilModels.com sand and clay standard datasets (D. Masin)",
            citation="SoilModels.com, sand and clay standard datasets; via Masi & Einav (2024) CMAME 420:116698",
            reserved=False))
        n += 1
    shutil.copy(base / "SOURCE.md", dest / "SOURCE.md")
    return n


def cyclic(src: Path, out: Path) -> int:
    base = src / "toyoura_fujian_cyclic_undrained_kugeo"
    dest = out / "toyoura_fujian_cyclic"
    with open(base / "tests_meta.csv") as fh:
        metas = {r["id"]: r for r in csv.DictReader(fh)}
    n = 0
    for tid, m in sorted(metas.items()):
        hdr, rows = read_csv(base / "csv" / f"{tid}.csv")
        assert hdr == ["q[kPa]", "delta_u[kPa]", "p_eff[kPa]", "eps_a[%]", "delta_u/p0[-]", "cycle[-]"], hdr
        data = [[pct(r[3]), r[0], r[2], r[1], r[4], r[5]] for r in rows]
        write(dest, tid, ["eps_a", "q_kPa", "p_kPa", "u_kPa", "ru", "cycle"], data, dict(
            material=m["material"] + (f" with {m['CC']} % clay fines" if m.get("CC") else ""),
            drainage="undrained", path="cyclic_triaxial", omega_deg=0.0, e0=None,
            Dr_pct=float(m["Dr"]), q_static_kPa=float(m["qs"]), q_cyclic_kPa=float(m["q_cyc"]),
            CSR=float(m["CSR"]), sigma_c_kPa=float(m["sigma_c"]), p0_kPa=float(rows[0][2]),
            n_cycles_to_liquefaction=float(m["n_cycles_to_liquefaction"]),
            original=f"toyoura_fujian_cyclic_undrained_kugeo/csv/{tid}.csv (from original/liquefaction_dataset.npz)",
            conversion="eps_a / 100 (sign convention of the source not stated); cycle = 1/80 per sample",
            source="ku-geo/flow-liquefaction-prediction (MIT, Earth and Resource System Lab, Kyoto University)",
            citation="Real-Time Prediction of the Flow-Liquefaction Instability Point in Cyclic Triaxial Tests "
                     "(ku-geo; citation to be added by the authors)", reserved=False))
        n += 1
    shutil.copy(base / "SOURCE.md", dest / "SOURCE.md")
    return n


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    here = Path(__file__).resolve().parent
    ap.add_argument("--data", type=Path, default=here.parent.parent / "shared" / "data")
    ap.add_argument("--out", type=Path, default=here)
    a = ap.parse_args(argv)
    total = karlsruhe(a.data, a.out) + toyoura_vi(a.data, a.out) + dobrany(a.data, a.out) + cyclic(a.data, a.out)
    print(f"wrote {total} experiments into {a.out}")


if __name__ == "__main__":
    main()
