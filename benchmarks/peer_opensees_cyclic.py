#!/usr/bin/env python3
"""granlab against OpenSees' SANISAND (ManzariDafalias) on the 35 undrained cyclic triaxial tests of Toyoura sand.

    pip install "granlab[peers]"        # openseespy (optional; neither CI nor the main install needs it)
    python benchmarks/peer_opensees_cyclic.py [--tests SJT-01,SJT-05] [--steps 100] [--cap 100]
    python benchmarks/peer_opensees_cyclic.py --speed [--repeats 5]

The peer table (default): for each test of configs/toyoura_cyclic.yaml (SJT-01..35), N_L of the measurement,
of granlab with the config's sand (the default law's Toyoura calibration), of granlab with the no-memory
Toyoura sand (configs/sands/toyoura_calibrated_m_kr_over_fn.yaml) and of OpenSees, each by the same
function, ``granlab.cyclic.onset`` (docs/cyclic.md: ru >= 0.95, double or single amplitude of eps_a >= 5 %,
else the flow instability), with the in-process run time of each [s]; then, per tool, the median ratio of
N_L to the measured and how many lie within a factor of 2 (a run without onset counts at its end, N_end).

The peer: OpenSees' ManzariDafalias (Dafalias & Manzari 2004, J. Eng. Mech. 130(6), Table 1, Toyoura sand:
``TOYOURA`` of benchmarks/peer_opensees.py) in one SSPbrickUP (u-p, unit cube, fluid bulk modulus 2.2e6 kPa,
permeability 1e-10, as the University of Washington one-element examples of Ghofrani & Arduino), transient
(Newmark 0.5/0.25, no damping, one period of 20 s: quasi-static), as each test ran: isotropic consolidation to
p' = sigma'_c with the pore pressure fixed at 0 (material stage 0, elastic), stage 1, the static shear q_s
drained at constant p' (axial and lateral loads ramped together), the drainage closed (every node's pore
pressure freed: no flow out of the element), then the axial load q_s + q_cyc sin(2 pi N) (compression
first; SJT-18 extension first, as its config) at constant cell pressure, until ru >= 0.95, a double or
single amplitude of eps_a of 5 %, the cycle cap, a step that does not converge (halved up to 3 times) or
a run-away (eps_a changes by 0.5 % in one step): the last two are where the element no longer carries the
load, the flow instability of a stress-controlled test (where no criterion is met first, N there counts
as the peer's N_L, "stop" in the table).
The void ratio after consolidation is the test's e0 (e_init found so; e0 = e_max - Dr (e_max - e_min) with
0.977/0.597, p' = sigma'_c, q_s, q_cyc from the sidecars of experiments/toyoura_fujian_cyclic/, as the
config). N is the sinusoidal command's, as granlab counts it (docs/cyclic.md, section 2): N = t / period,
which is the phase of q in each leg. ru = (u - u at the start of cycling) / p' there, u = p_total - p'.

--speed: one undrained cyclic test lasting some 20 cycles per tool, in process and as a whole process, at
equal accuracy of N_L and ru against each tool's own converged reference (much finer steps): the coarsest
setting of a ladder (coarse to fine) whose N_L lies within SPEED_TOL_N cycles and whose ru (against N, up to the onset) within
SPEED_TOL_RU of the reference; medians of --repeats interleaved runs; the ratio OpenSees / granlab.
granlab: SJT-27 with the no-memory sand, error_tol 2e-2 .. 2e-3 against 1e-5; OpenSees: SJT-08's state at
q_cyc = 15 kPa (``speed_setup``), 20, 40, 80 steps per cycle against 400.  In process: the run alone (the
config read before).  Whole process: this script with --child, a fresh interpreter that imports granlab
(the peer's child too, through benchmarks/peer_opensees.py), reads the config and runs the one test.
"""

from __future__ import annotations

import argparse
import functools
import math
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))
import granlab  # noqa: E402,F401  (before numpy: its BLAS single-threaded, as under the CLI)
from peer_opensees import TOYOURA, load_opensees  # noqa: E402

import numpy as np  # noqa: E402
import yaml  # noqa: E402

from granlab import config as C  # noqa: E402
from granlab import cyclic  # noqa: E402
from granlab.driver import run_test  # noqa: E402

CONFIG = ROOT / "configs" / "toyoura_cyclic.yaml"
RECORDS = ROOT / "experiments" / "toyoura_fujian_cyclic"
NO_MEMORY = ROOT / "configs" / "sands" / "toyoura_calibrated_m_kr_over_fn.yaml"
E_MAX, E_MIN = 0.977, 0.597  # Toyoura's, as the granlab configs (experiments/toyoura_cyclic_configs.py)
MD_ORDER = ("G0", "nu", "e_init", "Mc", "c", "lambda_c", "e0", "ksi", "P_atm", "m", "h0", "ch", "nb", "A0", "nd",
            "z_max", "cz", "Den")
FLUID_BULK_KPA, FLUID_DEN, PERM, ALPHA = 2.2e6, 1.0, 1e-10, 1.5e-9  # SSPbrickUP (the UW one-element examples)
PERIOD_S = 20.0  # one load cycle [s] (0.05 Hz, as the laboratory's)
CONSOLIDATION_STEPS, SHEAR_STEPS = 10, 20  # steps of the drained ramps
HALVINGS = 3  # a step that does not converge is halved up to this many times
RUNAWAY = 0.005  # a step whose eps_a changes by this much ends the test: the load is no longer carried
TOL_DISP, MAX_ITER = 1e-6, 50  # Newton: the norm of the increment of the displacements and pore pressures [m, kPa]
STEPS, CAP = 100, 100  # default steps per cycle and cycle cap of the peer
XYZ = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
SPEED_TEST = {"granlab": "SJT-27", "OpenSees": "SJT-08"}  # see --speed (docs/cyclic.md, "Against OpenSees")
SPEED_TOL_N, SPEED_TOL_RU = 0.1, 0.02  # equal accuracy: |N_L - N_L ref| [cycles], max |ru - ru ref| [-]


@dataclass
class Setup:
    """One test as the laboratory ran it: e0 [-], p0 = sigma'_c [kPa], q_s and q_cyc [kPa], the first
    half-cycle's sign (+1 compression), and the measurement's onset."""

    name: str
    e0: float
    p0_kPa: float
    q_static_kPa: float
    q_cyc_kPa: float
    first: float
    measured: cyclic.Onset


@dataclass
class PeerRun:
    """The peer's cycling: N, eps_a [-], q [kPa], p' [kPa], ru [-] from the start of cycling; how it ended."""

    N: list = field(default_factory=lambda: [0.0])
    eps_a: list = field(default_factory=list)
    q: list = field(default_factory=list)
    p: list = field(default_factory=list)
    ru: list = field(default_factory=lambda: [0.0])
    stop: str = ""
    time_s: float = 0.0

    def onset(self, s: Setup) -> cyclic.Onset:
        """N_L by granlab's function, on the peer's arrays."""
        return cyclic.onset(self.N, self.eps_a, self.q, self.ru, s.q_static_kPa)


def setups(names=None) -> list[Setup]:
    """The tests of configs/toyoura_cyclic.yaml from their sidecars (checked against the config's states)."""
    cfg = C.load_config(CONFIG)
    out = []
    for t in cfg.tests:
        if names and t.name not in names:
            continue
        m = yaml.safe_load((RECORDS / f"{t.name}.yaml").read_text())
        e0 = round(E_MAX - m["Dr_pct"] / 100.0 * (E_MAX - E_MIN), 4)
        step = t.steps[-1]
        assert abs(e0 - t.initial.e0) < 1e-9 and abs(m["sigma_c_kPa"] - t.initial.p_kPa) < 1e-9, t.name
        assert step.q_static_kPa == m["q_static_kPa"] and step.amplitude_q_kPa == m["q_cyclic_kPa"], t.name
        measured = cyclic.read_measured_onset(RECORDS / f"{t.name}.csv", m["q_static_kPa"])
        out.append(Setup(t.name, e0, float(m["sigma_c_kPa"]), float(m["q_static_kPa"]), float(m["q_cyclic_kPa"]),
                         step.first_sign(), measured))
    return out


# ---------------------------------------------------------------------------------------------- the peer
def _build(ops, e_init: float, s: Setup) -> float:
    """The element, consolidated to p0 drained with the material elastic (stage 0); the void ratio then."""
    ops.wipe()
    ops.model("basic", "-ndm", 3, "-ndf", 4)
    for i, (x, y, z) in enumerate(XYZ, 1):
        ops.node(i, float(x), float(y), float(z))
        ops.fix(i, int(x == 0), int(y == 0), int(z == 0), 1)  # symmetry planes; pore pressure 0 (drained)
    md = dict(TOYOURA, e_init=e_init)
    ops.nDMaterial("ManzariDafalias", 1, *(md[k] for k in MD_ORDER))
    ops.element("SSPbrickUP", 1, *range(1, 9), 1, FLUID_BULK_KPA, FLUID_DEN, PERM, PERM, PERM, s.e0, ALPHA)
    ops.constraints("Plain")
    ops.numberer("Plain")
    ops.system("FullGeneral")
    ops.test("NormDispIncr", TOL_DISP, MAX_ITER)
    ops.algorithm("KrylovNewton")
    ops.integrator("Newmark", 0.5, 0.25)
    ops.analysis("Transient")
    ops.updateMaterialStage("-material", 1, "-stage", 0)
    _ramp(ops, 1, {"x": -s.p0_kPa, "y": -s.p0_kPa, "z": -s.p0_kPa}, CONSOLIDATION_STEPS, "consolidation")
    return float(ops.eleResponse(1, "state")[24])  # ManzariDafalias' state: ..., void ratio, ...


def _ramp(ops, tag: int, face_stress: dict, steps: int, what: str) -> None:
    """Ramp stresses on the faces x, y, z = 1 (tension positive [kPa]) over `steps` steps of 1 s, then hold
    them (time back to 0)."""
    ops.timeSeries("Linear", tag, "-factor", 1.0 / steps)
    ops.pattern("Plain", tag, tag)
    for i, (x, y, z) in enumerate(XYZ, 1):
        ops.load(i, face_stress.get("x", 0.0) / 4 * x, face_stress.get("y", 0.0) / 4 * y,
                 face_stress.get("z", 0.0) / 4 * z, 0.0)
    if ops.analyze(steps, 1.0) != 0:
        raise RuntimeError(f"OpenSees: the {what} did not converge")
    ops.loadConst("-time", 0.0)


def _stress(ops) -> tuple[float, float, float]:
    """eps_a (compression positive), q, p' [kPa] of the element."""
    s = ops.eleResponse(1, "stress")
    return -ops.nodeDisp(7, 3), -(s[2] - 0.5 * (s[0] + s[1])), -(s[0] + s[1] + s[2]) / 3.0


def opensees_cyclic(ops, s: Setup, steps: int = STEPS, cap: float = CAP) -> PeerRun:
    """One test in OpenSees (the module's docstring): `steps` steps per cycle, to the onset or `cap` cycles."""
    t0 = time.perf_counter()
    e_c = _build(ops, s.e0, s)
    ev = (s.e0 - e_c) / (1.0 + s.e0)  # the consolidation's volumetric strain, then e_init for e = e0 after it
    _build(ops, (s.e0 + ev) / (1.0 - ev), s)
    ops.updateMaterialStage("-material", 1, "-stage", 1)
    if s.q_static_kPa:  # drained at constant p': axial + 2/3 q_s, lateral - 1/3 q_s
        qs = s.q_static_kPa
        _ramp(ops, 2, {"x": qs / 3, "y": qs / 3, "z": -2 * qs / 3}, SHEAR_STEPS, "static shear")
    for i in range(1, 9):
        ops.remove("sp", i, 4)  # undrained
    ops.timeSeries("Trig", 3, 0.0, 1e12, PERIOD_S, "-factor", s.first * s.q_cyc_kPa)
    ops.pattern("Plain", 3, 3)
    for i, (x, y, z) in enumerate(XYZ, 1):
        if z == 1:
            ops.load(i, 0.0, 0.0, -0.25, 0.0)
    r = PeerRun()
    ea, q, p = _stress(ops)
    r.eps_a, r.q, r.p = [ea], [q], [p]
    total0, p0 = (s.p0_kPa - s.q_static_kPa / 3.0) + q / 3.0 - p, p  # u at the start [kPa], p' there
    dt = PERIOD_S / steps
    n_end = int(round(cap * steps))
    for k in range(1, n_end + 1):
        if not _advance(ops, dt):
            r.stop = f"no convergence at N = {ops.getTime() / PERIOD_S:.3f}"
            break
        ea, q, p = _stress(ops)
        r.N.append(k / steps)
        r.eps_a.append(ea)
        r.q.append(q)
        r.p.append(p)
        r.ru.append(((s.p0_kPa - s.q_static_kPa / 3.0) + q / 3.0 - p - total0) / p0)
        if r.ru[-1] >= 0.95 or abs(ea - r.eps_a[0]) >= 0.05 or _da(r) >= 0.05:
            r.stop = "onset"
            break
        if abs(ea - r.eps_a[-2]) >= RUNAWAY:
            r.stop = f"run-away at N = {r.N[-1]:.3f}"
            break
    else:
        r.stop = f"cap of {cap:g} cycles"
    r.time_s = time.perf_counter() - t0
    return r


def _advance(ops, dt: float, depth: int = 0) -> bool:
    """One step of dt, halved (recursively, up to HALVINGS times) where it does not converge (a failed step
    leaves the committed state)."""
    if ops.analyze(1, dt) == 0:
        return True
    if depth >= HALVINGS:
        return False
    return _advance(ops, dt / 2, depth + 1) and _advance(ops, dt / 2, depth + 1)


def _da(r: PeerRun) -> float:
    """The double amplitude of eps_a over the last cycle (as granlab.cyclic.double_amplitude's last row)."""
    N = r.N[-1]
    j = int(np.searchsorted(np.asarray(r.N), N - 1.0, side="left"))
    return float(np.ptp(r.eps_a[j:]))


# ---------------------------------------------------------------------------------------------- granlab
def granlab_cfg(sand: Path | None = None, numerics: dict | None = None, names=None):
    """configs/toyoura_cyclic.yaml, with another sand and numerics where given."""
    cfg = C.load_config(CONFIG)
    return cfg.updated_copy(sand=None if sand is None else yaml.safe_load(sand.read_text()), numerics=numerics,
                            tests=names)


def granlab_run(cfg, name: str) -> tuple[cyclic.Onset | None, float, np.ndarray, np.ndarray]:
    """One test in process: its onset, run time [s], and N, ru of its cyclic step."""
    test = next(t for t in cfg.tests if t.name == name)
    res = run_test(cfg, test)
    spec = res.meta.get("onset")
    got = cyclic.run_onset(res.rows, spec) if spec and res.rows else None
    k = spec["step"]
    idx = [i for i, row in enumerate(res.rows) if row["step"] == k]
    sel = res.rows[idx[0] - 1:idx[-1] + 1] if idx else []
    N = np.array([0.0] + [row["N"] for row in sel[1:]])
    u = np.array([row["u_kPa"] for row in sel])
    ru = (u - u[0]) / sel[0]["p_kPa"] if sel else np.array([0.0])
    return got, res.run_time_s, N, ru


# ---------------------------------------------------------------------------------------------- the table
def n_or_end(o: cyclic.Onset | None) -> float:
    """N_L, or N at the end where there is no onset (the run's end counts, as a cap does)."""
    return float("nan") if o is None else (o.N_L if o.N_L is not None else o.N_end)


def fmt(o: cyclic.Onset | None, stalled: bool = False) -> str:
    """'N_L criterion', 'N_end stop' (the peer's load no longer carried: no onset, no convergence) or '>N_end'
    (no onset)."""
    if o is None:
        return "-"
    if o.N_L is None:
        return f"{o.N_end:.2f} stop" if stalled else f">{o.N_end:.2f}"
    short = {"ru>=0.95": "ru", "DA>=5%": "DA", "SA>=5%": "SA", cyclic.FLOW: "flow"}[o.criterion]
    return f"{o.N_L:.2f} {short}"


def score(pairs) -> str:
    """Median ratio to the measured, and the count within a factor of 2, of (simulated, measured) pairs."""
    r = [a / b for a, b in pairs if math.isfinite(a) and b > 0]
    if not r:
        return "no ratio"
    r0 = [max(x, 1e-3) for x in r]
    return (f"median ratio {statistics.median(r0):.3g}, within a factor of 2: "
            f"{sum(0.5 <= x <= 2.0 for x in r0)} of {len(r0)}")


def table(ops, names, steps, cap) -> None:
    """The peer table (the module's docstring) printed, one row per test, and the scores."""
    ss = setups(names)
    cfg_d, cfg_n = granlab_cfg(names=[s.name for s in ss]), granlab_cfg(NO_MEMORY, names=[s.name for s in ss])
    granlab_run(cfg_d, ss[0].name)  # load the kernels
    print(f"OpenSees ManzariDafalias (Dafalias & Manzari 2004 Toyoura), one SSPbrickUP, {steps} steps per cycle, "
          f"cap {cap:g} cycles; N_L and its criterion ('stop': N where the peer stopped carrying the load, '>N': "
          f"no onset by N); run times in process [s]")
    print(f"{'test':<7}{'e0':>6}{'qs kPa':>7}{'qc kPa':>7} {'measured':>11} {'granlab':>11}{'t s':>7} "
          f"{'no-memory':>11}{'t s':>7} {'OpenSees':>11}{'t s':>7}  OpenSees stop")
    rows = []
    for s in ss:
        g, tg, _, _ = granlab_run(cfg_d, s.name)
        n, tn, _, _ = granlab_run(cfg_n, s.name)
        r = opensees_cyclic(ops, s, steps, cap)
        o = r.onset(s)
        rows.append((s, g, n, o))
        print(f"{s.name:<7}{s.e0:>6.3f}{s.q_static_kPa:>7g}{s.q_cyc_kPa:>7g} {fmt(s.measured):>11} {fmt(g):>11}"
              f"{tg:>7.2f} {fmt(n):>11}{tn:>7.2f} {fmt(o, not r.stop.startswith('cap')):>11}{r.time_s:>7.2f}  "
              f"{r.stop}", flush=True)
    for label, col in (("granlab (default sand)", 1), ("granlab (no-memory sand)", 2), ("OpenSees", 3)):
        for sub, keep in (("all", lambda s: True), ("q_s = 0", lambda s: s.q_static_kPa == 0)):
            pairs = [(n_or_end(row[col]), row[0].measured.N_L) for row in rows if keep(row[0])]
            print(f"{label:<26} {sub:<8} ({len(pairs)} tests): {score(pairs)}")


# ---------------------------------------------------------------------------------------------- --speed
G_LADDER = (2e-2, 1e-2, 5e-3, 2e-3)  # granlab: numerics.error_tol (5e-3 the default)
G_REF = 1e-5
O_LADDER = (20, 40, 80)  # OpenSees: steps per cycle
O_REF = 400


@functools.lru_cache(maxsize=None)
def speed_setup(tool: str) -> Setup:
    """The test of each tool lasting the nearest to 20 cycles to a converged onset: granlab (no-memory sand)
    SJT-27 as it ran (N_L 23.7, DA); OpenSees SJT-08's state (e0 0.901, p' 150.0 kPa, q_s 30 kPa) at q_cyc = 15
    kPa (N_L 13.2, SA; its own SJT tests end within 8 cycles, and at q_cyc = 14 kPa it stops at N = 14.2
    without convergence)."""
    s = setups([SPEED_TEST[tool]])[0]
    return s if tool == "granlab" else Setup(s.name, s.e0, s.p0_kPa, s.q_static_kPa, 15.0, s.first, s.measured)


@functools.lru_cache(maxsize=None)
def speed_cfg(error_tol: float):
    """granlab's config of its speed test at an error_tol (read once: the timed runs exclude the reading)."""
    return granlab_cfg(NO_MEMORY, {"error_tol": error_tol}, [SPEED_TEST["granlab"]])


def one(tool: str, setting, ops=None):
    """One run of a tool's speed test: (N_L or N at its end, N array, ru array, the run's own time [s])."""
    s = speed_setup(tool)
    if tool == "granlab":
        o, t, N, ru = granlab_run(speed_cfg(setting), s.name)
        return n_or_end(o), N, ru, t
    r = opensees_cyclic(ops, s, setting, 40)
    return n_or_end(r.onset(s)), np.asarray(r.N), np.asarray(r.ru), r.time_s


def errors(got, ref) -> tuple[float, float]:
    """|N_L - N_L ref| [cycles] and max |ru - ru ref| [-] at the reference's N up to the earlier N_L."""
    (n, N, ru, _), (n0, N0, ru0, _) = got, ref
    grid = N0[N0 <= min(n, n0)]
    return abs(n - n0), float(np.max(np.abs(np.interp(grid, np.maximum.accumulate(N), ru) - np.interp(grid, N0, ru0))))


def timed(fn):
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def child(tool: str, setting: str) -> None:
    """--child: one speed run in this process, for the whole-process timing."""
    ops = load_opensees() if tool == "OpenSees" else None
    if ops is not None:
        ops.logFile(str(Path(tempfile.gettempdir()) / "opensees_cyclic.log"), "-noEcho")
    n, _, _, _ = one(tool, float(setting) if tool == "granlab" else int(setting), ops)
    print(f"{tool} N_L {n:.3f}")


def speed(ops, repeats: int) -> int:
    """The speed benchmark (the module's docstring): ladders against references, then interleaved medians."""
    one("granlab", 5e-3)  # load the kernels
    ladders = {"granlab": (G_LADDER, G_REF), "OpenSees": (O_LADDER, O_REF)}
    chosen = {}
    for tool, (ladder, ref_setting) in ladders.items():
        ref = one(tool, ref_setting, ops)
        s = speed_setup(tool)
        unit = "error_tol" if tool == "granlab" else "steps per cycle"
        print(f"{tool}: {s.name} (e0 {s.e0}, p' {s.p0_kPa} kPa, q_s {s.q_static_kPa:g} kPa, "
              f"q_cyc {s.q_cyc_kPa:g} kPa); "
              f"reference ({unit} {ref_setting:g}): N_L {ref[0]:.3f}")
        for setting in ladder:
            got = one(tool, setting, ops)
            t = got[3]
            dn, dru = errors(got, ref)
            ok = dn <= SPEED_TOL_N and dru <= SPEED_TOL_RU
            print(f"  {unit} {setting:<8g} N_L {got[0]:8.3f}  error of N_L {dn:.3f} cycles, of ru {dru:.4f}  "
                  f"{t:.3f} s{'  (within tolerance)' if ok else ''}")
            if ok and tool not in chosen:
                chosen[tool] = setting  # the coarsest within tolerance (the ladders go from coarse to fine)
    if len(chosen) < 2:
        print("a tool has no setting within the tolerance: no ratio")
        return 0
    script = str(Path(__file__).resolve())
    t_in = {k: [] for k in chosen}
    t_pr = {k: [] for k in chosen}
    for _ in range(repeats):  # interleaved
        for tool, setting in chosen.items():
            t_in[tool].append(timed(lambda: one(tool, setting, ops)))
            t_pr[tool].append(timed(lambda: subprocess.run([sys.executable, script, "--child", tool, str(setting)],
                                                           check=True, capture_output=True)))
    med = {k: (statistics.median(t_in[k]), statistics.median(t_pr[k])) for k in chosen}
    print(f"at equal accuracy (|error of N_L| <= {SPEED_TOL_N} cycle, max |error of ru| <= {SPEED_TOL_RU}), medians of "
          f"{repeats} interleaved runs:")
    for tool, setting in chosen.items():
        print(f"  {tool:<9} ({'error_tol' if tool == 'granlab' else 'steps per cycle'} {setting:g}): in process "
              f"{med[tool][0]:.3f} s, whole process {med[tool][1]:.3f} s")
    print(f"ratio OpenSees / granlab: in process {med['OpenSees'][0] / med['granlab'][0]:.2f}, "
          f"whole process {med['OpenSees'][1] / med['granlab'][1]:.2f}")
    return 0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--tests", default="", help="comma-separated test names (default: all 35)")
    ap.add_argument("--steps", type=int, default=STEPS, help="the peer's steps per cycle")
    ap.add_argument("--cap", type=float, default=CAP, help="the peer's cycle cap")
    ap.add_argument("--speed", action="store_true", help="the speed benchmark instead of the table")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--child", nargs=2, metavar=("TOOL", "SETTING"), help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    if a.child:
        return child(*a.child)
    ops = load_opensees()
    if ops is None:
        print("openseespy is not installed (pip install 'granlab[peers]'): nothing to compare")
        return 0
    ops.logFile(str(Path(tempfile.gettempdir()) / "opensees_cyclic.log"), "-noEcho")  # its warnings, off the terminal
    names = [n for n in a.tests.split(",") if n] or None
    if a.speed:
        return speed(ops, a.repeats)
    table(ops, names, a.steps, a.cap)
    return 0


if __name__ == "__main__":
    sys.exit(main())
