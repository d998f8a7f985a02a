"""Result files: per-test CSV (unit-bearing columns) and summary.json."""

from __future__ import annotations

import errno
import json
import math
import os
import shutil
import tempfile
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from . import __version__
from . import config as C
from .driver.run import Result
from .errors import EXIT_SIM_FAILED, GranlabError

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
    """A test's entry of summary.json: status, run time [s], increments, cutbacks, and the peak and final
    state (stresses [kPa], strains [-]); with a cyclic step's onset block, N_L, its criterion, the N of the
    flow instability and at the step's end, of the run and of its measurement (granlab.cyclic); NaN
    becomes None."""
    out = dict(name=res.name, status=res.status, reason=res.reason, run_time_s=round(res.run_time_s, 4),
               increments=res.meta.get("increments", 0), cutbacks=res.meta.get("cutbacks", 0))
    if res.notes:
        out["notes"] = list(res.notes)
    if len(res.rows) > 1:
        q = res.column("q_kPa")
        i = int(np.argmax(np.abs(q)))
        last = res.rows[-1]
        out.update(peak_q_kPa=float(q[i]), eps_a_at_peak=float(res.rows[i]["eps_a"]),
                   final_eps_a=float(last["eps_a"]), final_q_kPa=float(last["q_kPa"]),
                   final_p_kPa=float(last["p_kPa"]), final_eta=float(last["eta"]), final_e=float(last["e"]),
                   final_eps_v=float(last["eps_v"]))
        if "u_kPa" in res.columns:
            out["final_u_kPa"] = float(last["u_kPa"])
        if "cycle" in res.columns:
            out["cycles_started"] = int(max(r["cycle"] for r in res.rows))
        if res.meta.get("onset"):
            from .cyclic import summary as onset_summary

            out.update(onset_summary(res))
    return {k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in out.items()}


def write_csv(res: Result, path: Path) -> None:
    """Write a test's rows to path under comment lines (version, status, convention); numbers as %.10g."""
    header = [f"# granlab {__version__} | test {res.name} | status: {res.status}"]
    if not res.completed:
        header.append(f"# INCOMPLETE: {res.reason}")
    header.extend(f"# note: {n}" for n in res.notes)
    header.append(f"# {CONVENTION}")
    cols = list(res.columns)

    def cell(v) -> str:
        if isinstance(v, (bool, np.bool_)):
            return str(bool(v))
        if isinstance(v, (int, np.integer)):
            return str(int(v))
        v = float(v)
        return "" if v != v else FLOAT_FORMAT % v

    with open(path, "w") as fh:
        fh.write("\n".join(header) + "\n")
        fh.write(",".join(cols) + "\n")
        for r in res.rows:
            fh.write(",".join(cell(r.get(c, np.nan)) for c in cols) + "\n")


def write_summary(cfg: C.Config, results: list[Result], out: Path, extra: dict | None = None,
                  per_test: dict | None = None) -> dict:
    """Write out/summary.json (version, config hash, units, each test's summary plus its per_test entry,
    the canonical config, extra) and return it."""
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


# ------------------------------------------------------------------ output folders
class OutputError(GranlabError, ValueError):
    """An output folder that cannot be used; ``str(err)`` is one line."""


class DiskFullError(OutputError):
    """The disk (or the quota, or the file-size limit) ran out while a command wrote its folder: what
    it had written is taken away, the earlier complete folder stays.  Exit 1: the input was good."""

    exit_code = EXIT_SIM_FAILED


LOCK_NAME = ".granlab.lock"
STAGE_PREFIX = ".granlab-run-"
_FULL = (errno.ENOSPC, errno.EDQUOT, errno.EFBIG)


def _existing_part(out: Path) -> Path:
    anc = Path(out)
    while not anc.exists() and anc.parent != anc:
        anc = anc.parent
    return anc


def write_error(exc: OSError, out: Path, option: str = "--out") -> OutputError:
    """The one-line error of an OSError met while writing into ``out``: a full disk (DiskFullError, with
    the bytes free) or any other reason the folder cannot be written."""
    where = f" ({exc.filename})" if getattr(exc, "filename", None) else ""
    if exc.errno in _FULL:
        try:
            free = f"{shutil.disk_usage(_existing_part(out)).free} bytes free there"
        except OSError:
            free = "free space unknown"
        return DiskFullError(f"{option}: cannot write in {out}: {exc.strerror}{where}, {free}; nothing of this "
                             f"command was kept (an earlier complete folder is left as it was); allowed: a "
                             f"folder on a disk with room")
    return OutputError(f"{option}: cannot write in {out}: {exc.strerror or exc}{where}; allowed: a folder you may "
                       f"write in")


def _check_names(out: Path, option: str) -> None:
    """Refuse a path with a name longer than the file system allows, before any call that would fail on it."""
    anc = _existing_part_names(out)
    try:
        limit = os.pathconf(anc, "PC_NAME_MAX")
    except (OSError, ValueError):
        limit = 255
    for part in Path(out).parts:
        if len(os.fsencode(part)) > limit:
            raise OutputError(f"{option}: the name {part[:24]}... in the path has {len(os.fsencode(part))} bytes; "
                              f"allowed: names of at most {limit} bytes")
    if len(os.fsencode(str(out))) > 4000:
        raise OutputError(f"{option}: the path has {len(os.fsencode(str(out)))} bytes; allowed: at most 4000")


def _existing_part_names(out: Path) -> Path:
    """The longest leading part of ``out`` that exists, looking only at names the system can take."""
    anc = Path(".") if not Path(out).is_absolute() else Path("/")
    for part in Path(out).parts[1 if Path(out).is_absolute() else 0:]:
        nxt = anc / part
        if len(os.fsencode(part)) > 255 or not os.path.isdir(nxt):
            break
        anc = nxt
    return anc


def check_out_dir(out: Path, option: str = "--out") -> None:
    """Refuse, before anything is written, an output folder that cannot be created or written:
    a name too long, an existing file, a path under a file, a folder the user may not write in."""
    out = Path(out)
    _check_names(out, option)
    if out.exists() and not out.is_dir():
        raise OutputError(f"{option}: {out} is a file, not a folder; allowed: a folder (new or existing)")
    anc = out
    while not anc.exists():
        if anc.parent == anc:
            break
        anc = anc.parent
    if anc.exists() and not anc.is_dir():
        raise OutputError(f"{option}: {out}: {anc} is a file, so no folder can be made under it; allowed: a path "
                          f"whose existing part is a folder")
    if anc.exists() and not os.access(anc, os.W_OK | os.X_OK):
        raise OutputError(f"{option}: {out}: no permission to write in {anc}; allowed: a folder you may write in")


def make_out_dir(out: Path, option: str = "--out") -> Path | None:
    """Create the output folder (and its parents); returns the topmost folder it created (None if it
    existed), so a refusal can take it away again.  One-line OutputError where it cannot."""
    out = Path(out)
    check_out_dir(out, option)
    top = None
    anc = out
    while not anc.exists():
        top = anc
        if anc.parent == anc:
            break
        anc = anc.parent
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"{option}: cannot create the folder {out} ({exc.strerror}); allowed: a folder you may "
                          f"write in") from None
    return top


def remove_if_empty(top: Path | None, out: Path) -> None:
    """Take away the folders make_out_dir created, where they hold nothing."""
    if top is None:
        return
    d = Path(out)
    top = Path(top)
    while True:
        try:
            d.rmdir()
        except OSError:
            return
        if d == top or d.parent == d:
            return
        d = d.parent


@contextmanager
def folder_lock(out: Path, option: str = "--out"):
    """Hold the lock of the folder ``out`` (created where missing) for the block: a second granlab command
    writing into the same folder meanwhile is refused with an OutputError.  Yields the topmost folder this
    call created (None where ``out`` existed); on an exception a folder this call created is taken away
    again where it holds nothing."""
    out = Path(out)
    top = make_out_dir(out, option)
    lock_path = out / LOCK_NAME
    try:
        fd = _lock(lock_path, out, option)
    except OSError as exc:
        remove_if_empty(top, out)
        raise write_error(exc, out, option) from None
    except BaseException:
        remove_if_empty(top, out)
        raise
    try:
        yield top
    except BaseException:
        _unlock(fd, lock_path)
        fd = None
        remove_if_empty(top, out)
        raise
    finally:
        if fd is not None:
            _unlock(fd, lock_path)


@contextmanager
def staged_output(out: Path, option: str = "--out", publish=None):
    """One folder holds one command's output.  Takes the lock of ``out`` (folder_lock), yields a fresh
    staging folder inside it and, when the block ends without an exception, moves the staged files into
    ``out`` by ``publish(stage, out)`` (default: a run's, :func:`_publish`: summary.json last, after the CSVs
    of tests of the previous run that this one did not write are removed; :func:`publish_files`: each
    staged file replaces its namesake).  On an exception nothing is published, an OSError (a full disk, a
    name too long) becomes a one-line OutputError, and a folder this call created is taken away again.
    The list ``warnings`` of the yielded object names leftovers of earlier runs that were kept."""
    out = Path(out)
    publish = publish or _publish
    with folder_lock(out, option):
        stage = None
        try:
            for old in out.glob(STAGE_PREFIX + "*"):  # left by a command that was killed (we hold the lock)
                shutil.rmtree(old, ignore_errors=True)
            stage = Path(tempfile.mkdtemp(prefix=STAGE_PREFIX, dir=out))
            run = StagedRun(stage, out)
            yield run
            run.warnings += publish(stage, out) or []
        except OSError as exc:
            raise write_error(exc, out, option) from None
        finally:
            if stage is not None and stage.exists():
                shutil.rmtree(stage, ignore_errors=True)


def publish_files(stage: Path, out: Path) -> list[str]:
    """Move every staged file (or folder) into ``out``, each replacing its namesake there; nothing else in
    ``out`` is touched."""
    for src in sorted(stage.iterdir()):
        dst = out / src.name
        if src.is_dir() and dst.is_dir():
            shutil.rmtree(dst)
        os.replace(src, dst)
    return []


class StagedRun:
    """A run's staging folder and final output folder, and ``warnings``: the leftovers of earlier runs
    that publishing kept."""

    def __init__(self, stage: Path, out: Path):
        self.stage, self.out, self.warnings = stage, out, []


def _lock(lock_path: Path, out: Path, option: str) -> int:
    import fcntl

    for _ in range(5):
        fd = os.open(lock_path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            try:
                owner = os.read(fd, 100).decode(errors="replace").strip()
            except OSError:
                owner = ""
            os.close(fd)
            raise OutputError(f"{option}: {out} is in use by another granlab command"
                              f"{f' (pid {owner})' if owner.isdigit() else ''}; allowed: wait for it to end, or "
                              f"choose another --out") from None
        # the lock file may have been removed by the run that held it, between our open and lock
        try:
            same = os.stat(lock_path).st_ino == os.fstat(fd).st_ino
        except FileNotFoundError:
            same = False
        if same:
            try:
                os.ftruncate(fd, 0)
                os.write(fd, str(os.getpid()).encode())
            except OSError:  # a full disk: no lock left behind
                _unlock(fd, lock_path)
                raise
            return fd
        os.close(fd)
    raise OutputError(f"{option}: {out}: cannot take the lock {lock_path}; allowed: a folder no other run uses")


def _unlock(fd: int, lock_path: Path) -> None:
    try:
        lock_path.unlink()
    except OSError:
        pass
    os.close(fd)


def _publish(stage: Path, out: Path) -> list[str]:
    """Move the staged run into ``out``; returns warnings about what of earlier runs stays there."""
    old_summary = out / "summary.json"
    old_csvs: set[str] = set()
    if old_summary.is_file():
        try:
            old = json.loads(old_summary.read_text())
            old_csvs = {t.get("csv") for t in old.get("tests", []) if isinstance(t, dict) and t.get("csv")}
        except (OSError, ValueError, AttributeError):
            old_csvs = set()
        old_summary.unlink()  # while files move, the folder holds no summary: no mix is ever complete
    new = sorted(p.name for p in stage.iterdir())
    for name in new:
        if name == "summary.json":
            continue
        src, dst = stage / name, out / name
        if src.is_dir() and dst.is_dir():
            shutil.rmtree(dst)
        os.replace(src, dst)
    for name in sorted(old_csvs - set(new)):
        if "/" not in name and name.endswith(".csv"):
            (out / name).unlink(missing_ok=True)
    if (out / "figures").is_dir() and "figures" not in new and old_csvs:
        shutil.rmtree(out / "figures", ignore_errors=True)  # the figures of the run this one replaces
    if "summary.json" in new:
        os.replace(stage / "summary.json", out / "summary.json")
    left = sorted(p.name + ("/" if p.is_dir() else "") for p in out.iterdir()
                  if not p.name.startswith(".") and p.name not in new)
    if left:
        return [f"{out}: not written by this run, kept: {', '.join(left)}"]
    return []


# ------------------------------------------------------------------ tables
def _cell(v, fmt: str) -> str:
    width = int("".join(ch for ch in fmt.split(".")[0] if ch.isdigit()) or 0)
    return format(v, fmt) if isinstance(v, (int, float)) else "-".rjust(width)


def results_table(rows: list[dict]) -> list[str]:
    """The lines of the table granlab run prints: one row per test (rows: :func:`summarize` with the
    test's summary entry), with NRMSE columns and their definition where a test has a measurement, and
    N_L with its criterion (run, and measured) where a test has a cyclic onset block."""
    with_exp = any("nrmse" in r for r in rows)
    with_nl = any("N_L" in r for r in rows)
    with_nl_exp = any("N_L_measured" in r for r in rows)
    head = f"{'test':<24} {'status':<10} {'q_peak_kPa':>11} {'eps_a@peak':>10} {'q/p_end':>8} {'e_end':>7} {'time_s':>7}"
    if with_exp:
        head += f" {'NRMSE_q':>8} {'NRMSE_v':>8}"
    if with_nl:
        head += f" {'N_L':>7} {'onset':<16}"
    if with_nl_exp:
        head += f" {'N_L_exp':>7} {'onset_exp':<16}"
    head = head.rstrip()
    lines = [head, "-" * len(head)]
    for r in rows:
        line = (f"{r['name']:<24} {r['status']:<10} {_cell(r.get('peak_q_kPa'), '11.1f')} "
                f"{_cell(r.get('eps_a_at_peak'), '10.4f')} {_cell(r.get('final_eta'), '8.3f')} "
                f"{_cell(r.get('final_e'), '7.4f')} {_cell(r.get('run_time_s'), '7.2f')}")
        if with_exp:
            e = r.get("nrmse", {})
            qv = e.get("q_kPa", e.get("sigma_ratio"))
            vv = e.get("eps_v", e.get("e", e.get("u_kPa")))
            line += f" {_cell(qv, '8.3f')} {_cell(vv, '8.3f')}"
        for suffix, on in (("", with_nl), ("_measured", with_nl_exp)):
            if on:
                crit = r.get("N_L_criterion" + suffix) or ("not reached" if "N_L" + suffix in r else "")
                line += f" {_cell(r.get('N_L' + suffix), '7.2f')} {crit:<16}"
        lines.append(line.rstrip())
    if with_exp:
        lines.append("NRMSE: RMS of (simulation at the measured axial strains - measurement) up to the test's "
                     "configured end (the last simulated value held after an early stop), divided by the measured "
                     "range of the whole curve (q or sigma_1/sigma_3; eps_v, e or u)")
    if with_nl:
        lines.append("N_L: cycles from the start of cycling to the first of ru = du/p'0, the double amplitude (DA) "
                     "or the single amplitude (SA) of eps_a reaching its threshold, else to the flow instability "
                     "(q falls under stress control); 'not reached': none within the step (docs/cyclic.md)")
    return lines


# (key, label, unit) of the fabric table and of fabric.csv, in order
FABRIC_ROWS = [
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


def json_clean(v):
    """v with arrays as lists, numpy scalars as Python numbers and non-finite floats as None (JSON)."""
    if isinstance(v, np.ndarray):
        return [json_clean(x) for x in v.tolist()]
    if isinstance(v, list):
        return [json_clean(x) for x in v]
    if isinstance(v, (float, np.floating)):
        return None if not math.isfinite(float(v)) else float(v)
    if isinstance(v, (np.integer,)):
        return int(v)
    return v


def _finite(v) -> bool:
    return isinstance(v, (int, float)) and math.isfinite(v)


def write_fabric(out: Path, results: dict[str, dict], file: str, stress_kPa, stress_source: str | None,
                 friction: float | None, void_ratio: float | None, kc_alpha: float, kc_zeta: float) -> None:
    """fabric.json (the inputs, units, conventions and every measure per network) and fabric.csv
    (one row per network, the columns of FABRIC_ROWS) of ``granlab fabric``."""
    from .analysis import anisotropy

    doc = dict(file=file, stress_kPa=json_clean(stress_kPa) if stress_kPa is not None else None,
               stress_source=stress_source, friction=friction, void_ratio=void_ratio,
               K_c=dict(alpha=kc_alpha, zeta=kc_zeta, p_unit="kPa"), units={k: u for k, _, u in FABRIC_ROWS},
               conventions=anisotropy.__doc__.split("\n\n")[0],
               networks={n: {k: json_clean(v) for k, v in r.items()} for n, r in results.items()})
    (out / "fabric.json").write_text(json.dumps(doc, indent=2, allow_nan=False))
    keys = [k for k, _, _ in FABRIC_ROWS]
    with open(out / "fabric.csv", "w") as fh:
        fh.write("network," + ",".join(keys) + "\n")
        for n, r in results.items():
            fh.write(n + "," + ",".join(f"{r[k]:.10g}" if _finite(r.get(k)) else "" for k in keys) + "\n")


def fabric_table(results: dict[str, dict]) -> list[str]:
    """The lines of the table granlab fabric prints: a row per measure given for any network, a
    column per network, the unit last."""
    names = list(results)
    head = f"{'quantity':<44}" + "".join(f"{n:>12}" for n in names) + f"  {'unit':<6}"
    lines = [head, "-" * len(head)]
    for k, label, unit in FABRIC_ROWS:
        vals = [results[n].get(k) for n in names]
        if not any(_finite(v) for v in vals):
            continue
        lines.append(f"{label:<44}" + "".join(f"{v:>12.4g}" if _finite(v) else f"{'-':>12}" for v in vals)
                     + f"  {unit:<6}")
    return lines
