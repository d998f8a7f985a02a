"""``granlab fabric``: fabric and anisotropy measures of a DEM contact list (docs/model.md section 7)."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Optional

import numpy as np
import typer

from .analysis import anisotropy as an
from .contacts import ContactFileError, load_contacts, load_mapping

EXIT_BAD_INPUT = 2

# (key, label, unit) of the summary table, in order
ROWS = [
    ("contacts", "contacts N_c", "-"), ("weight_fraction", "fraction of all contacts", "-"),
    ("coordination", "coordination number Z = 2 N_c / N_p", "-"),
    ("a_c", "a_c contact-normal anisotropy", "-"), ("a_d", "a_d branch-length anisotropy", "-"),
    ("a_n", "a_n normal-force anisotropy", "-"), ("a_t", "a_t tangential-force anisotropy", "-"),
    ("qp_sff", "q/p SFF (2/5)(a_c+a_d+a_n+1.5a_t)", "-"), ("qp", "q/p of the stress", "-"),
    ("p_kPa", "p' mean stress", "kPa"), ("q_kPa", "q deviatoric stress", "kPa"),
    ("density_fit_error", "fit check |a| of sum omega nn (0: exact)", "-"),
    ("f0_N", "f0 mean normal force (density divided out)", "N"), ("d0_mm", "d0 mean branch length", "mm"),
    ("K_kPa", "K = s:F", "kPa"), ("K2_kPa", "K2 = tr(sFF)", "kPa"), ("K3_kPa2", "K3 = tr(ssF)", "kPa^2"),
    ("K4_kPa2", "K4 = tr(ssFF)", "kPa^2"), ("A_prime", "A' = n^F:n^S", "-"), ("K_c_kPa", "K_c reference", "kPa"),
    ("phi_K", "phi_K = K/K_c", "-"), ("psi", "psi = e - e_c (seed e_c)", "-"),
    ("sliding_fraction", "sliding fraction |f_t| >= mu f_n", "-"), ("strong_fraction", "strong fraction f_n > mean", "-"),
]


def _fail(msg: str):
    typer.echo(msg, err=True)
    raise typer.Exit(EXIT_BAD_INPUT)


def _parse_stress(text: str) -> np.ndarray:
    try:
        v = [float(t) for t in text.replace(" ", "").split(",") if t]
    except ValueError:
        _fail(f"--stress: {text!r} is not a list of numbers; allowed: S11,S22,S33[,S23,S13,S12] in kPa")
    if len(v) not in (3, 6) or not all(math.isfinite(x) for x in v):
        _fail(f"--stress: {text!r} has {len(v)} values; allowed: 3 (principal) or 6 (Voigt 11,22,33,23,13,12) "
              "finite values in kPa, compression positive")
    sig = an.voigt_to_tensor(np.array(v))
    if not np.trace(sig) > 0:
        _fail(f"--stress: {text!r} has p' = {np.trace(sig) / 3:.4g} kPa; allowed: p' > 0 (compression positive)")
    return sig


def _clean(v):
    if isinstance(v, np.ndarray):
        return [_clean(x) for x in v.tolist()]
    if isinstance(v, list):
        return [_clean(x) for x in v]
    if isinstance(v, (float, np.floating)):
        return None if not math.isfinite(float(v)) else float(v)
    if isinstance(v, (np.integer,)):
        return int(v)
    return v


def fabric(
    contacts: Path = typer.Argument(..., help="DEM contact list (CSV): normal, f_n, f_t vector, branch vector, ids."),
    stress: Optional[str] = typer.Option(None, "--stress", help="Stress S11,S22,S33[,S23,S13,S12] [kPa] to compare "
                                         "with and to sign against (default: from the contacts with --volume)."),
    volume: Optional[float] = typer.Option(None, "--volume", help="Sample volume [mm^3]: stress from the contacts, "
                                           "sigma_ij = (1/V) sum f_i l_j (needs branch vectors)."),
    columns: Optional[Path] = typer.Option(None, "--columns", help="Column mapping YAML (columns, units, flip_sign)."),
    friction: Optional[float] = typer.Option(None, "--friction", help="Contact friction coefficient mu [-] for the "
                                             "sliding fraction."),
    void_ratio: Optional[float] = typer.Option(None, "--void-ratio", help="Void ratio e [-] for psi = e - e_c "
                                               "(e_c = 0.663 - 0.008 p'/p_a of the seed DEM)."),
    kc_alpha: float = typer.Option(an.KC_ALPHA, help="K_c = alpha p'^zeta (p' in kPa): alpha (seed 001 Eq. 10)."),
    kc_zeta: float = typer.Option(an.KC_ZETA, help="K_c = alpha p'^zeta (p' in kPa): zeta (seed 001 Eq. 10)."),
    by_network: bool = typer.Option(False, "--by-network", help="Also the strong (f_n > mean) and weak sub-networks."),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="Output folder (default: outputs/<file>_fabric)."),
):
    """Fabric, anisotropy (a_c, a_d, a_n, a_t), stress-force-fabric estimate, joint invariants K...,
    coordination number, sliding and strong fractions of a DEM contact list.

    Prints a table (units in the last column) and writes fabric.json and fabric.csv.
    Exit code 2 for bad input (nothing is written)."""
    from .io import OutputError, make_out_dir, remove_if_empty

    out = out or Path("outputs") / f"{contacts.stem}_fabric"
    try:
        top = make_out_dir(out)  # created up front, taken away again on a refusal
    except OutputError as exc:
        _fail(str(exc))
    try:
        _fabric(contacts, stress, volume, columns, friction, void_ratio, kc_alpha, kc_zeta, by_network, out)
    except typer.Exit as exc:
        if exc.exit_code != 0:
            remove_if_empty(top, out)
        raise
    except BaseException:
        remove_if_empty(top, out)
        raise


def _fabric(contacts, stress, volume, columns, friction, void_ratio, kc_alpha, kc_zeta, by_network, out):
    if volume is not None and not (math.isfinite(volume) and volume > 0):
        _fail(f"--volume: {volume} mm^3; allowed: > 0")
    if friction is not None and not (math.isfinite(friction) and friction > 0):
        _fail(f"--friction: {friction}; allowed: mu > 0")
    if void_ratio is not None and not (math.isfinite(void_ratio) and void_ratio > 0):
        _fail(f"--void-ratio: {void_ratio}; allowed: e > 0")
    if not (math.isfinite(kc_alpha) and math.isfinite(kc_zeta) and kc_alpha > 0 and kc_zeta > 0):
        _fail(f"--kc-alpha/--kc-zeta: {kc_alpha}, {kc_zeta}; allowed: both > 0")
    sig = _parse_stress(stress) if stress is not None else None
    try:
        mapping = load_mapping(columns) if columns is not None else None
        cs, extra = load_contacts(contacts, mapping, source=str(columns) if columns else None)
    except ContactFileError as exc:
        _fail(str(exc))
    stress_source = "given (--stress)" if sig is not None else None
    if sig is None and volume is not None:
        if extra["branch"] is None:
            _fail(f"{contacts}: --volume needs the branch vector columns l_x, l_y, l_z")
        sig = an.stress_from_contacts(cs.fn, cs.ft, cs.n, extra["branch"], volume)
        stress_source = "from the contacts, sigma_ij = (1/V) sum f_i l_j"
        if not np.trace(sig) > 0:
            _fail(f"{contacts}: the stress from the contacts has p' = {np.trace(sig) / 3:.4g} kPa; allowed: p' > 0")
    if friction is not None:
        cs = an.ContactSet(cs.n, cs.w, cs.fn, cs.ft, cs.l,
                           sliding=np.linalg.norm(cs.ft, axis=1) >= friction * cs.fn * (1.0 - 1e-6))
    nets = {"all": np.ones(cs.fn.size, dtype=bool)}
    if by_network:
        strong = an.strong_mask(cs.fn, cs.w)
        nets |= {"strong": strong, "weak": ~strong}
    results = {}
    for name, mask in nets.items():
        sub = cs.subset(mask)
        if sub.fn.size == 0:
            results[name] = {"contacts": 0}
            continue
        try:
            r = an.analyse(sub, sig, kc_alpha=kc_alpha, kc_zeta=kc_zeta)
        except an.AnisotropyError as exc:
            _fail(f"{contacts}: {name} network: {exc}")
        r["contacts"] = int(sub.fn.size)
        r["weight_fraction"] = float(mask.mean())
        if void_ratio is not None and "p_kPa" in r:
            r["psi"] = float(void_ratio - an.e_c_seed(r["p_kPa"]))
        if name == "all" and extra["ids"] is not None:
            r["coordination"] = 2.0 * cs.fn.size / len(set(extra["ids"].ravel().tolist()))
        if name != "all":
            r.pop("strong_fraction", None)
        results[name] = r
    doc = dict(file=str(contacts), stress_kPa=_clean(sig) if sig is not None else None, stress_source=stress_source,
               friction=friction, void_ratio=void_ratio, K_c=dict(alpha=kc_alpha, zeta=kc_zeta, p_unit="kPa"),
               units={k: u for k, _, u in ROWS}, conventions=an.__doc__.split("\n\n")[0],
               networks={n: {k: _clean(v) for k, v in r.items()} for n, r in results.items()})
    (out / "fabric.json").write_text(json.dumps(doc, indent=2, allow_nan=False))
    keys = [k for k, _, _ in ROWS]
    with open(out / "fabric.csv", "w") as fh:
        fh.write("network," + ",".join(keys) + "\n")
        for n, r in results.items():
            fh.write(n + "," + ",".join("" if not isinstance(r.get(k), (int, float)) or not math.isfinite(r[k])
                                        else f"{r[k]:.10g}" for k in keys) + "\n")
    names = list(results)
    typer.echo(f"{contacts}: {cs.fn.size} contacts; stress {stress_source or 'not given (no K, q/p)'}")
    head = f"{'quantity':<44}" + "".join(f"{n:>12}" for n in names) + f"  {'unit':<6}"
    typer.echo(head)
    typer.echo("-" * len(head))
    for k, label, unit in ROWS:
        vals = [results[n].get(k) for n in names]
        if all(not isinstance(v, (int, float)) or (isinstance(v, float) and not math.isfinite(v)) for v in vals):
            continue
        cells = "".join(f"{v:>12.4g}" if isinstance(v, (int, float)) and math.isfinite(v) else f"{'-':>12}"
                        for v in vals)
        typer.echo(f"{label:<44}{cells}  {unit:<6}")
    typer.echo(f"results in {out}/")
