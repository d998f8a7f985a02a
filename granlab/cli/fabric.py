"""``granlab fabric``: fabric and anisotropy measures of a DEM contact list (docs/anisotropy.md)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Optional

import numpy as np
import typer

from ..analysis import anisotropy as an
from ..errors import InputError


MAX_STRESS_KPA = 1e6
BOUNDS = {  # option: (lower bound, exclusive; upper bound; unit)
    "--volume": (1e-12, 1e30, "mm^3"), "--friction": (0.0, 10.0, "-"), "--void-ratio": (0.0, 5.0, "-"),
    "--kc-alpha": (0.0, 1e6, "K_c in kPa at p' = 1 kPa"), "--kc-zeta": (0.0, 5.0, "-")}


def _parse_stress(text: str) -> np.ndarray:
    try:
        v = [float(t) for t in text.replace(" ", "").split(",") if t]
    except ValueError:
        raise InputError(f"--stress: {text!r} is not a list of numbers; allowed: S11,S22,S33[,S23,S13,S12] "
                         f"in kPa") from None
    if len(v) not in (3, 6) or not all(math.isfinite(x) and abs(x) <= MAX_STRESS_KPA for x in v):
        raise InputError(f"--stress: {text!r} has {len(v)} values; allowed: 3 (principal) or 6 (Voigt 11,22,33,"
                         f"23,13,12) values in kPa, each in [-{MAX_STRESS_KPA:g}, {MAX_STRESS_KPA:g}], compression "
                         f"positive")
    sig = an.voigt_to_tensor(np.array(v))
    if not np.trace(sig) > 0:
        raise InputError(f"--stress: {text!r} has p' = {np.trace(sig) / 3:.4g} kPa; allowed: p' > 0 "
                         "(compression positive)")
    return sig


def _check_options(volume, friction, void_ratio, kc_alpha, kc_zeta) -> None:
    for option, v in (("--volume", volume), ("--friction", friction), ("--void-ratio", void_ratio),
                      ("--kc-alpha", kc_alpha), ("--kc-zeta", kc_zeta)):
        low, top, unit = BOUNDS[option]
        if v is not None and not (math.isfinite(v) and low < v <= top):
            raise InputError(f"{option}: {v:g}; allowed: ({low:g}, {top:g}] ({unit})")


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
    from ..contacts import load_contacts, load_mapping
    from ..io import check_out_dir, fabric_table, publish_files, staged_output, write_fabric

    out = out or Path("outputs") / f"{contacts.stem}_fabric"
    _check_options(volume, friction, void_ratio, kc_alpha, kc_zeta)
    sig = _parse_stress(stress) if stress is not None else None
    check_out_dir(out)
    # written into a staging folder and moved into place whole; a refusal leaves nothing new
    with staged_output(out, publish=publish_files) as staged:
        mapping = load_mapping(columns) if columns is not None else None
        cs, extra = load_contacts(contacts, mapping, source=str(columns) if columns else None)
        stress_source = "given (--stress)" if sig is not None else None
        if sig is None and volume is not None:
            if extra["branch"] is None:
                raise InputError(f"{contacts}: --volume needs the branch vector columns l_x, l_y, l_z")
            sig = an.stress_from_contacts(cs.fn, cs.ft, cs.n, extra["branch"], volume)
            stress_source = "from the contacts, sigma_ij = (1/V) sum f_i l_j"
            if not np.trace(sig) > 0:
                raise InputError(f"{contacts}: the stress from the contacts has p' = {np.trace(sig) / 3:.4g} kPa; "
                                 f"allowed: p' > 0")
        try:
            results = an.analyse_networks(cs, sig, extra["ids"], friction, void_ratio, by_network, kc_alpha, kc_zeta)
        except an.AnisotropyError as exc:
            raise InputError(f"{contacts}: {exc}") from None
        write_fabric(staged.stage, results, str(contacts), sig, stress_source, friction, void_ratio, kc_alpha,
                     kc_zeta)
    typer.echo(f"{contacts}: {cs.fn.size} contacts; stress {stress_source or 'not given (no K, q/p)'}")
    for line in fabric_table(results):
        typer.echo(line)
    typer.echo(f"results in {out}/")
