"""Figures from results: pure functions (results -> matplotlib Figures); saving is the CLI's job.

The figures are ``matplotlib.figure.Figure`` objects on their own Agg canvas, not made through
pyplot: importing this module or drawing a figure neither chooses nor changes the user's
matplotlib backend.

Layout rules (the same for 1 to 25 tests):

- a simulation is a line, its measurement markers of the same colour (and a marker shape of
  its own), drawn above the lines and thinned to at most ``MAX_MARKERS`` points per curve,
  evenly spaced along the curve as drawn;
- drained and undrained tests, compression and extension, are in separate panels (one panel
  per group: ``test_group``);
- a group of up to ``MAX_OVERLAY`` tests shares one panel, with its legend outside the axes
  (right); a larger group becomes small multiples (one panel per test, shared axes);
- every axis has its unit; the NRMSE of each test (summary.json) is in its legend entry or
  panel title, as a percentage of the measured range.

Cyclic tests with an onset block (docs/cyclic.md): granlab.plot_cyclic's figures, with N and N_L
of granlab.cyclic (the CSV's N column, summary.json's N_L): CSR-N_L, and r_u, eps_a against N,
q-p' and q-eps_a, a panel per test beside its measurement. Other cyclic tests: r_u at the end
of each cycle and the double-amplitude axial strain per cycle against the number of cycles N,
with the number of cycles to liquefaction N_L marked and its criterion stated; the q-p' paths
and q-eps_a loops, one panel per test, with the measured test in a panel beside it where the
config names one.
"""

from __future__ import annotations

from pathlib import Path

import sys

import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.legend_handler import HandlerTuple
from matplotlib.lines import Line2D

from .experiments import load_experiment
from .micromech.critical_state import critical_void_ratio
from .parameters import default
from .results import load_run

LABELS = {
    "eps_a": "axial strain ε_a [%]", "eps_v": "volumetric strain ε_v [%] (compression +)",
    "q_kPa": "deviatoric stress q [kPa]", "p_kPa": "mean effective stress p' [kPa]", "e": "void ratio e [-]",
    "u_kPa": "excess pore pressure u [kPa]", "ru": "excess pore pressure ratio r_u = u/σ'_r0 [-]",
    "cycle": "number of cycles N [-]", "sigma_ratio": "stress ratio σ'_1/σ'_3 [-]",
    "eps_a_da": "double-amplitude axial strain ε_a,DA [%]",
}
PERCENT = {"eps_a", "eps_v", "eps_a_da"}
SHORT = {"q_kPa": "q", "sigma_ratio": "σ'1/σ'3", "eps_v": "ε_v", "e": "e", "p_kPa": "p'", "u_kPa": "u"}

MAX_OVERLAY = 8      # tests per panel; a larger group becomes small multiples
MAX_MARKERS = 40     # measured points drawn per curve, at most ...
MARKER_SPACING = 0.025  # ... and one per 2.5 % of the panel's extent along the curve
RU_LIQUEFIED = 0.95  # liquefaction criteria of the cyclic figures: r_u >= 0.95 ...
DA_LIQUEFIED = 0.05  # ... or double-amplitude axial strain >= 5 %
COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf",
          "#7f7f7f", "#bcbd22"]
MARKERS = ["o", "s", "^", "D", "v", "P", "X", "<", ">", "h"]
GROUP_ORDER = ["drained triaxial compression", "drained triaxial extension", "undrained triaxial compression",
               "undrained triaxial extension", "true triaxial", "oedometric", "isotropic", "general"]


# ------------------------------------------------------------------ figures without pyplot
def figure(**kw) -> Figure:
    """A Figure (``Figure`` keywords, figsize in inches) on its own Agg canvas, which pyplot does not
    manage: no backend is chosen, no window opens, and it is freed with its last reference."""
    fig = Figure(**kw)
    FigureCanvasAgg(fig)
    return fig


def subplots(nrows: int = 1, ncols: int = 1, figsize: tuple[float, float] | None = None,
             layout: str | None = "constrained", **kw):
    """(Figure, axes) like ``pyplot.subplots`` (figsize in inches), the figure made by ``figure``."""
    fig = figure(figsize=figsize, layout=layout)
    return fig, fig.subplots(nrows, ncols, **kw)


def release(fig) -> None:
    """Close a figure in pyplot where pyplot manages it (figures of ``subplots`` need nothing)."""
    plt = sys.modules.get("matplotlib.pyplot")
    if plt is not None:
        plt.close(fig)


# ------------------------------------------------------------------ loading
def load_results(result_dir: str | Path) -> tuple[dict, dict[str, pd.DataFrame]]:
    """(summary.json as a dict, test name -> its CSV as a DataFrame) of a folder written by granlab run,
    checked by :func:`granlab.results.load_run` (one-line ResultError where it is not one)."""
    return load_run(result_dir)


def load_experiments(summary: dict, extra: list[Path] | None = None) -> dict[str, pd.DataFrame]:
    """name -> measurement in granlab units: the experiment each test of the run names (with its mapping),
    and the extra files by file stem (granlab plot --experiments)."""
    exps = {}
    for t in summary["tests"]:
        if t.get("experiment"):
            m = t.get("experiment_mapping") or {}
            exps[t["name"]], _ = load_experiment(t["experiment"], m.get("columns"), m.get("units"), m.get("flip_sign"))
    for p in extra or []:
        exps[Path(p).stem], _ = load_experiment(p)
    return exps


# ------------------------------------------------------------------ pure helpers
def _scale(name, v):
    return np.asarray(v, float) * (100.0 if name in PERCENT else 1.0)


def thin(x, y, n: int = MAX_MARKERS, ranges: tuple[float, float] | None = None,
         spacing: float = MARKER_SPACING) -> np.ndarray:
    """Indices of at most n points evenly spaced along the curve (x, y) as drawn.

    The arc length is measured with each coordinate divided by its range: ``ranges`` (the
    extent of the panel's axes, so that a short curve in a large panel gets few markers, one
    per ``spacing`` of the panel) or, without it, the curve's own extent (n points). Points
    thus cluster neither where a measurement is dense in time nor where one axis is
    stretched. The first and the last point are always kept; the indices are sorted and
    unique."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = np.flatnonzero(np.isfinite(x) & np.isfinite(y))
    if len(ok) <= 2:
        return ok
    xs, ys = x[ok], y[ok]
    rx, ry = ranges if ranges is not None else (np.ptp(xs), np.ptp(ys))
    rx, ry = rx or 1.0, ry or 1.0
    s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(xs) / rx, np.diff(ys) / ry))])
    if s[-1] == 0.0:
        return ok[[0, -1]]
    m = n if ranges is None else int(np.clip(np.ceil(s[-1] / spacing) + 1, 2, n))
    if len(ok) <= m:
        return ok
    idx = np.unique(np.searchsorted(s, np.linspace(0.0, s[-1], m)).clip(0, len(ok) - 1))
    idx = np.unique(np.concatenate([[0], idx, [len(ok) - 1]]))
    return ok[idx]


def panel_ranges(frames, x: str, y: str, xlog: bool = False) -> tuple[float, float]:
    """Extent (x, y) of the curves of a panel as drawn (percent for strains, log10 for a log x)."""
    xs, ys = [], []
    for d in frames:
        if d is None or x not in d or y not in d:
            continue
        xv, yv = _scale(x, d[x]), _scale(y, d[y])
        if xlog:
            xv = np.log10(np.where(xv > 0, xv, np.nan))
        xs.append(xv[np.isfinite(xv)])
        ys.append(yv[np.isfinite(yv)])
    xs = np.concatenate(xs) if xs else np.zeros(1)
    ys = np.concatenate(ys) if ys else np.zeros(1)
    return float(np.ptp(xs)) if len(xs) else 0.0, float(np.ptp(ys)) if len(ys) else 0.0


def test_config(summary: dict, name: str) -> dict:
    """The config of test ``name`` as recorded in summary.json ({} where it is not there)."""
    for t in summary.get("config", {}).get("tests", []) or []:
        if t.get("name") == name:
            return t
    return {}


def test_group(summary: dict, name: str, df: pd.DataFrame) -> str:
    """The panel a test belongs to: 'drained triaxial compression', 'undrained triaxial
    extension', 'true triaxial', 'oedometric', 'isotropic', 'general' or 'cyclic'."""
    steps = test_config(summary, name).get("steps") or []
    for s in reversed(steps):
        k = s.get("kind")
        if k == "cyclic_triaxial":
            return "cyclic"
        if k == "triaxial":
            return f"{s.get('drainage', 'drained')} triaxial {s.get('direction', 'compression')}"
        if k == "true_triaxial":
            return "true triaxial"
        if k in ("oedometric", "general"):
            return k
    if steps:
        return "isotropic"
    # no config: from the data
    if "cycle" in df:
        return "cyclic"
    drain = "undrained" if "u_kPa" in df else "drained"
    ea = df["eps_a"].to_numpy() if "eps_a" in df and len(df) else np.zeros(1)
    return f"{drain} triaxial {'extension' if ea[-1] < 0 else 'compression'}"


def nrmse_text(test_summary: dict, keys) -> str:
    """'q 12 %, p' 8.5 %' for the NRMSE of the given quantities ('' where none)."""
    e = test_summary.get("nrmse") or {}
    parts = []
    for k in keys:
        v = e.get(k)
        if v is None or not np.isfinite(v):
            continue
        pct = 100.0 * v
        parts.append(f"{SHORT.get(k, k)} {pct:.1f} %" if pct < 10 else f"{SHORT.get(k, k)} {pct:.0f} %")
    return ", ".join(parts)


def _tsum(summary: dict, name: str) -> dict:
    return next((t for t in summary.get("tests", []) if t["name"] == name), {})


# ------------------------------------------------------------------ cyclic quantities
def _cyclic_step(summary: dict, name: str) -> dict:
    for i, s in enumerate(test_config(summary, name).get("steps") or []):
        if s.get("kind") == "cyclic_triaxial":
            return dict(s, _index=i)
    return {}


def cycle_count(df: pd.DataFrame, step: dict | None = None) -> np.ndarray:
    """Continuous number of load cycles N at every row of a cyclic test.

    N counts cycles of a load that starts at q = 0: N = 1 when q is back at 0 after its first
    compression and extension peaks. Stress control: N = cumulative |dq| / (4 amplitude_q);
    strain control: N = cumulative |d eps_a| / (4 amplitude_eps_a) (amplitudes from the cyclic
    step; without one, the largest |q| or |eps_a| of the test). Rows before the cyclic step
    have N = 0. (The CSV's ``cycle`` column counts from extension peak to extension peak: its
    cycle k ends at N = k - 0.25.) A measured file with a ``cycle`` column keeps its own.

    Where the CSV has the ``N`` column of ``granlab run`` (docs/cyclic.md, section 2: the phase of
    the sinusoidal command, the N of ``granlab.cyclic``), N is that column on the cyclic step's rows,
    0 before them and held after them; the count above is for CSVs without it."""
    step = dict(step or {})
    on = np.ones(len(df), bool)
    if "step" in df and step.get("_index") is not None:  # rows of the cyclic step (CSV step = index + 1)
        on = df["step"].to_numpy() == step["_index"] + 1
        if "N" in df:
            return np.maximum.accumulate(np.where(on, df["N"].to_numpy(float), 0.0))
    strain = step.get("control") == "strain"
    v = df["eps_a" if strain else "q_kPa"].to_numpy(float)
    amp = step.get("amplitude_eps_a" if strain else "amplitude_q_kPa") or np.nanmax(np.abs(v)) or 1.0
    dv = np.abs(np.diff(v, prepend=v[0]))
    dv[~on] = 0.0
    return np.cumsum(dv) / (4.0 * amp)


def ru_of(df: pd.DataFrame) -> np.ndarray:
    """r_u = u / sigma'_r0 at every row; sigma'_r0 = sigma'_r + u at the first row with u."""
    if "ru" in df:
        return df["ru"].to_numpy(float)
    u = df["u_kPa"].to_numpy(float)
    sr = 0.5 * (df["sigma_2_kPa"].to_numpy(float) + df["sigma_3_kPa"].to_numpy(float))
    i = int(np.flatnonzero(np.isfinite(u))[0])
    return u / (sr[i] + u[i])


def at_cycle_ends(N: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(k, v at N = k) for every completed cycle k = 1, 2, ... (linear in N between rows)."""
    N, v = np.asarray(N, float), np.asarray(v, float)
    k = np.arange(1, int(np.floor(N.max() + 1e-9)) + 1, dtype=float)
    if not len(k):
        return k, k
    # N is non-decreasing; rows at the same N: np.interp takes the last
    return k, np.interp(k, N, v)


def double_amplitude(N: np.ndarray, eps_a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(k, max - min of eps_a over the rows with k-1 <= N <= k) for every cycle k started,
    the last one possibly incomplete."""
    N, ea = np.asarray(N, float), np.asarray(eps_a, float)
    k = np.arange(1, int(np.ceil(N.max() - 1e-9)) + 1, dtype=float)
    da = np.array([np.ptp(ea[(N >= kk - 1) & (N <= kk)]) for kk in k])
    return k, da


def running_double_amplitude(N: np.ndarray, eps_a: np.ndarray) -> np.ndarray:
    """At every row: max - min of eps_a over the last cycle (rows with N_i - 1 <= N <= N_i)."""
    N, ea = np.asarray(N, float), np.asarray(eps_a, float)
    lo = np.searchsorted(N, N - 1.0, side="left")
    return np.array([np.ptp(ea[a:i + 1]) for i, a in enumerate(lo)])


def cycles_to_liquefaction(N, ru, eps_a, ru_crit: float = RU_LIQUEFIED,
                           da_crit: float = DA_LIQUEFIED) -> tuple[float | None, str]:
    """(N_L, criterion): the first N where r_u >= ru_crit or the double-amplitude axial strain
    of the last cycle >= da_crit (linear between rows); (None, '') when neither is reached."""
    N = np.asarray(N, float)
    found = []
    for vals, crit, text in ((None if ru is None else np.asarray(ru, float), ru_crit, f"r_u ≥ {ru_crit:g}"),
                             (running_double_amplitude(N, eps_a), da_crit, f"ε_a,DA ≥ {100 * da_crit:g} %")):
        if vals is None:
            continue
        hit = np.flatnonzero(vals >= crit)
        if not len(hit):
            continue
        i = int(hit[0])
        if i == 0 or vals[i] == vals[i - 1]:
            found.append((float(N[i]), text))
        else:
            f = (crit - vals[i - 1]) / (vals[i] - vals[i - 1])
            found.append((float(N[i - 1] + f * (N[i] - N[i - 1])), text))
    if not found:
        return None, ""
    return min(found)


# ------------------------------------------------------------------ drawing
def _line(ax, df, x, y, color, label, **kw):
    return ax.plot(_scale(x, df[x]), _scale(y, df[y]), "-", color=color, lw=1.5, zorder=2, label=label, **kw)[0]


def _markers(ax, df, x, y, color, marker, label, ranges=None, xlog=False):
    xs, ys = _scale(x, df[x]), _scale(y, df[y])
    i = thin(np.log10(np.where(xs > 0, xs, np.nan)) if xlog else xs, ys, MAX_MARKERS, ranges)
    return ax.plot(xs[i], ys[i], linestyle="None", marker=marker, ms=4.5, mfc="white", mec=color, mew=1.1,
                   color=color, zorder=3, label=label)[0]


def _has(df, *cols):
    return df is not None and all(c in df and df[c].notna().any() for c in cols)


def _panel_layout(groups: dict[str, list[str]], max_overlay: int):
    """Rows of panels: [(title, [test names], group, small_multiple)]."""
    overlay = [(g, ns, g, False) for g, ns in groups.items() if len(ns) <= max_overlay]
    rows = []
    while overlay:
        rows.append(overlay[:3])
        overlay = overlay[3:]
    for g, ns in groups.items():
        if len(ns) > max_overlay:
            cols = 5 if len(ns) > 16 else 4 if len(ns) > 9 else 3 if len(ns) > 4 else len(ns)
            singles = [(n, [n], g, True) for n in ns]
            rows += [singles[i:i + cols] for i in range(0, len(singles), cols)]
    return rows


def _grid(rows, title):
    small = any(p[3] for r in rows for p in r)
    ncols = max(len(r) for r in rows)
    if small:
        w, h = 2.6, 2.2
    else:
        w, h = 5.6, 3.7  # 4 in for the axes, the rest for the legend on the right
    fig, axes = subplots(len(rows), ncols, figsize=(w * ncols + 0.4, h * len(rows) + 0.6), squeeze=False,
                             layout="constrained")
    fig.suptitle(title, fontsize=10)
    out = []
    for i, r in enumerate(rows):
        for j in range(ncols):
            ax = axes[i][j]
            if j < len(r):
                out.append((ax, r[j]))
            else:
                ax.set_visible(False)
    # small multiples: shared axes within each group
    first = {}
    for ax, (_, _, g, sm) in out:
        if sm:
            if g in first:
                ax.sharex(first[g])
                ax.sharey(first[g])
            else:
                first[g] = ax
    return fig, out


def _legend_right(ax, handles, labels, title=None):
    if not handles:
        return None
    return ax.legend(handles, labels, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0,
                     fontsize=7, title=title, title_fontsize=7, frameon=False,
                     handler_map={tuple: HandlerTuple(ndivide=None)})


def _style_legend(fig):
    """The figure legend of small multiples: what lines and markers mean."""
    h = [Line2D([], [], color="0.3", lw=1.5), Line2D([], [], ls="None", marker="o", mfc="white", mec="0.3")]
    fig.legend(h, ["simulation", "measured"], loc="outside lower center", ncol=2, fontsize=8, frameon=False)


def _label(ax, x, y, xlog=False):
    ax.set_xlabel(LABELS[x] + (" (log scale)" if xlog else ""), fontsize=8)
    ax.set_ylabel(LABELS[y], fontsize=8)
    ax.tick_params(labelsize=7)
    ax.grid(alpha=0.3)


def _quantity_figure(title, summary, data, exps, groups, x, y, nkeys, loose=None, max_overlay=MAX_OVERLAY,
                     xlog=False, extra=None, ysim=None):
    """One figure of y against x, one panel per group (or per test in large groups).

    ysim: function df -> Series for the simulated y where the CSV has no such column."""
    rows = _panel_layout(groups, max_overlay)
    fig, panels = _grid(rows, title)
    small = False
    ysim_ = (lambda d: d.assign(**{y: ysim(d)})) if ysim is not None else (lambda d: d)
    # the extent of each panel (of each group, where the panels of a group share their axes)
    extent = {}
    for ax, (ptitle, names, g, sm) in panels:
        ns = groups[g] if sm else names
        frames = [ysim_(data[n]) for n in ns] + [exps.get(n) for n in ns]
        if not sm:
            frames += [e for e in (loose or {}).values() if _loose_fits(e, g)]
        extent[id(ax)] = panel_ranges(frames, x, y, xlog)
    for ax, (ptitle, names, g, sm) in panels:
        small |= sm
        rg = extent[id(ax)]
        handles, labels = [], []
        for n in names:
            i = groups[g].index(n)
            c, mk = COLORS[i % len(COLORS)], MARKERS[i % len(MARKERS)]
            ln = _line(ax, ysim_(data[n]), x, y, c, n)
            hs = [ln]
            e = exps.get(n)
            if e is not None and _has(e, x, y):
                hs.append(_markers(ax, e, x, y, c, mk, f"{n} (measured)", rg, xlog))
            txt = nrmse_text(_tsum(summary, n), nkeys)
            if sm:
                ax.set_title(n + (f"\nNRMSE {txt}" if txt else ""), fontsize=8)
            handles.append(tuple(hs) if len(hs) > 1 else hs[0])
            labels.append(n + (f" ({txt})" if txt else "") if len(hs) > 1 else n)
        for k, (ln_, e) in enumerate((loose or {}).items()):
            if _has(e, x, y) and not sm and _loose_fits(e, g):
                handles.append(_markers(ax, e, x, y, "0.35", MARKERS[-1 - k % 3], f"{ln_} (measured)", rg, xlog))
                labels.append(f"{ln_} (measured)")
        if extra is not None:
            extra(ax, handles, labels)
        if xlog:
            ax.set_xscale("log")
        _label(ax, x, y, xlog)
        if not sm:
            ax.set_title(ptitle, fontsize=9)
            has_exp = any(isinstance(h, tuple) for h in handles)
            _legend_right(ax, handles, labels,
                          "line: simulation, markers: measured\n(NRMSE of the measured range)" if has_exp else None)
    if small:
        _style_legend(fig)
    return fig


def _loose_fits(e, group):
    """An extra experiment (granlab plot --experiments) goes into panels of its sense of loading."""
    if "eps_a" not in e or not len(e):
        return True
    if "triaxial" not in group or group == "true triaxial":
        return True
    ext = float(np.nanmin(e["eps_a"])) < -abs(float(np.nanmax(e["eps_a"])))
    undrained = _has(e, "u_kPa") and float(np.nanmax(np.abs(e["u_kPa"]))) > 0
    return ("extension" in group) == ext and group.startswith("undrained") == undrained


def _ratio(d):
    return d["sigma_1_kPa"] / d["sigma_3_kPa"]


def programme_figures(summary: dict, data: dict[str, pd.DataFrame], exps: dict[str, pd.DataFrame],
                      max_overlay: int = MAX_OVERLAY) -> dict:
    """name -> Figure for every figure the programme needs."""
    figs = {}
    title = summary.get("config", {}).get("title") or "granlab"
    grp = {n: test_group(summary, n, d) for n, d in data.items()}
    groups = {g: [n for n in data if grp[n] == g] for g in GROUP_ORDER + sorted(set(grp.values()) - set(GROUP_ORDER))
              if any(grp[n] == g for n in data) and g != "cyclic"}
    cyc = [n for n in data if grp[n] == "cyclic"]
    # experiments that belong to no test of the run (granlab plot --experiments)
    loose = {n: e for n, e in exps.items() if n not in data}
    loose_mono = {n: e for n, e in loose.items() if "cycle" not in e}

    def sel(pred):
        return {g: ns for g, ns in groups.items() if pred(g, ns)}

    drained = sel(lambda g, ns: not g.startswith("undrained"))
    undrained = sel(lambda g, ns: g.startswith("undrained") or any("u_kPa" in data[n] for n in ns))
    if groups:
        figs["q_eps_a"] = _quantity_figure(title, summary, data, exps, groups, "eps_a", "q_kPa",
                                           ("q_kPa", "sigma_ratio"), loose_mono, max_overlay)
        if any(_has(e, "sigma_ratio") and not _has(e, "q_kPa") for e in exps.values()):
            figs["stress_ratio_eps_a"] = _quantity_figure(title, summary, data, exps, groups, "eps_a",
                                                          "sigma_ratio", ("sigma_ratio",), loose_mono,
                                                          max_overlay, ysim=_ratio)
        if drained:
            figs["eps_v_eps_a"] = _quantity_figure(title, summary, data, exps, drained, "eps_a", "eps_v",
                                                   ("eps_v",), loose_mono, max_overlay)
            figs["e_eps_a"] = _quantity_figure(title, summary, data, exps, drained, "eps_a", "e", ("e",),
                                               loose_mono, max_overlay)
        figs["q_p"] = _quantity_figure(title, summary, data, exps, groups, "p_kPa", "q_kPa", ("q_kPa", "p_kPa"),
                                       loose_mono, max_overlay)
        if undrained:
            figs["u_eps_a"] = _quantity_figure(title, summary, data, exps, undrained, "eps_a", "u_kPa",
                                               ("u_kPa",), loose_mono, max_overlay)
        figs["e_logp"] = _quantity_figure(title, summary, data, exps, groups, "p_kPa", "e", ("e",), loose_mono,
                                          max_overlay, xlog=True, extra=_csl_drawer(summary, data))
        if drained:
            figs["paper_layout"] = _paper_layout(title, summary, data, exps, drained)
        # with measurements: each test and its measurement alone in a panel (small multiples)
        if any(n in exps for n in data) and any(1 < len(ns) <= max_overlay for ns in groups.values()):
            for fname in ("q_eps_a", "eps_v_eps_a", "q_p", "u_eps_a"):
                x, y, keys, gs = {"q_eps_a": ("eps_a", "q_kPa", ("q_kPa", "sigma_ratio"), groups),
                                  "eps_v_eps_a": ("eps_a", "eps_v", ("eps_v",), drained),
                                  "q_p": ("p_kPa", "q_kPa", ("q_kPa", "p_kPa"), groups),
                                  "u_eps_a": ("eps_a", "u_kPa", ("u_kPa",), undrained)}[fname]
                if gs:
                    figs[f"{fname}_per_test"] = _quantity_figure(title, summary, data, exps, gs, x, y, keys,
                                                                 None, max_overlay=1)
    if cyc:
        figs.update(cyclic_figures(title, summary, {n: data[n] for n in cyc}, exps,
                                   {n: e for n, e in loose.items() if "cycle" in e}))
    return figs


def _csl_drawer(summary, data):
    sp = summary.get("config", {}).get("sand", {}).get("parameters", {})
    ps = [d["p_kPa"].to_numpy(float) for d in data.values() if "p_kPa" in d and len(d)]
    if not sp or not ps:
        return None
    pmin = max(min(float(np.nanmin(p)) for p in ps), 1.0)
    pmax = max(float(np.nanmax(p)) for p in ps)

    def draw(ax, handles, labels):
        pp = np.geomspace(pmin / 2, pmax * 2, 100)
        ec = critical_void_ratio(pp, sp["e_ref"], sp["lambda"], sp["xi"], sp.get("p_ref_kPa", default("p_ref_kPa")))
        handles.append(ax.plot(pp, ec, "k--", lw=1, zorder=1, label="critical state line (Eq. 7)")[0])
        labels.append("critical state line (Eq. 7)")
    return draw


def _paper_layout(title, summary, data, exps, groups):
    """The layout of the paper's Figs. 2 and 3: q and e against eps_a side by side, one row per
    drained group, one legend per row outside the axes."""
    n_rows = len(groups)
    fig, axes = subplots(n_rows, 2, figsize=(10.5, 3.6 * n_rows + 0.5), squeeze=False, layout="constrained")
    fig.suptitle(title, fontsize=10)
    for r, (g, names) in enumerate(groups.items()):
        a1, a2 = axes[r]
        handles, labels = [], []
        frames = [data[n] for n in names] + [exps.get(n) for n in names]
        rq, re_ = panel_ranges(frames, "eps_a", "q_kPa"), panel_ranges(frames, "eps_a", "e")
        for i, n in enumerate(names):
            c, mk = COLORS[i % len(COLORS)], MARKERS[i % len(MARKERS)]
            hs = [_line(a1, data[n], "eps_a", "q_kPa", c, n)]
            _line(a2, data[n], "eps_a", "e", c, n)
            e = exps.get(n)
            if e is not None:
                if _has(e, "eps_a", "q_kPa"):
                    hs.append(_markers(a1, e, "eps_a", "q_kPa", c, mk, f"{n} (measured)", rq))
                if _has(e, "eps_a", "e"):
                    _markers(a2, e, "eps_a", "e", c, mk, f"{n} (measured)", re_)
            txt = nrmse_text(_tsum(summary, n), ("q_kPa", "sigma_ratio", "eps_v", "e"))
            handles.append(tuple(hs) if len(hs) > 1 else hs[0])
            labels.append(n + (f" ({txt})" if txt and len(hs) > 1 else ""))
        for a, y, lab in ((a1, "q_kPa", "(a) deviatoric stress"), (a2, "e", "(b) void ratio")):
            _label(a, "eps_a", y)
            a.set_title(f"{lab}: {g}", fontsize=9)
        has_exp = any(isinstance(h, tuple) for h in handles)
        _legend_right(a2, handles, labels, "line: simulation, markers: measured\n(NRMSE)" if has_exp else None)
    return fig


# ------------------------------------------------------------------ cyclic figures
def cyclic_series(summary: dict, name: str, df: pd.DataFrame, measured: bool = False) -> dict:
    """N, r_u, eps_a at every row; r_u at the end of each cycle; double amplitude per cycle;
    N_L and its criterion (see ``cycle_count`` for N): a run's of a test with an onset block from
    summary.json (granlab.cyclic), else by ``cycles_to_liquefaction``."""
    if measured and "cycle" in df:
        N = df["cycle"].to_numpy(float)
    else:
        N = cycle_count(df, _cyclic_step(summary, name))
    ru = ru_of(df) if ("ru" in df or "u_kPa" in df) else None
    ea = df["eps_a"].to_numpy(float)
    k_ru, ru_end = at_cycle_ends(N, ru) if ru is not None else (np.array([]), np.array([]))
    k_da, da = double_amplitude(N, ea)
    t = _tsum(summary, name)
    if not measured and "N_L" in t:
        n_l, crit = t["N_L"], t.get("N_L_criterion") or ""
    else:
        n_l, crit = cycles_to_liquefaction(N, ru, ea)
    return dict(N=N, ru=ru, eps_a=ea, k_ru=k_ru, ru_end=ru_end, k_da=k_da, da=da, N_L=n_l, criterion=crit)


CRITERION = (f"N_L: first of r_u ≥ {RU_LIQUEFIED:g} or ε_a,DA ≥ {100 * DA_LIQUEFIED:g} % "
             "(double amplitude within one cycle)")


def _mark_nl(ax, s, c, name, handles, labels, ls=":"):
    if s["N_L"] is None:
        labels.append(f"{name}: no liquefaction by N = {s['N'].max():.1f}")
        handles.append(Line2D([], [], color=c, ls=ls, lw=1))
    else:
        handles.append(ax.axvline(s["N_L"], color=c, ls=ls, lw=1.2, zorder=1, label=f"_{name} N_L"))
        labels.append(f"{name}: N_L = {s['N_L']:.1f} ({s['criterion']})")


def cyclic_figures(title: str, summary: dict, data: dict[str, pd.DataFrame], exps: dict[str, pd.DataFrame],
                   loose: dict[str, pd.DataFrame] | None = None) -> dict:
    """name -> Figure of the cyclic tests: those with an onset block (summary.json has their N_L) by
    granlab.plot_cyclic (CSR-N_L, and r_u, eps_a against N, q-p', q-eps_a per test beside the measurement);
    the others here: r_u and double amplitude against N, q-p' paths and q-eps_a loops beside their
    measured tests, and an overview row per test (up to 4 tests); loose: measured cyclic files of no test
    (granlab plot --experiments), drawn in the figures of the others."""
    from .plot_cyclic import csr_nl_figure, onset_figures

    figs = onset_figures(title, summary, data, exps)
    csr = csr_nl_figure(title, summary, list(data))
    if csr is not None:
        figs["cyclic_csr_N_L"] = csr
    with_onset = {t["name"] for t in summary.get("tests", []) if "N_L" in t}
    names = [n for n in data if n not in with_onset]
    if not names:
        return figs
    series = {n: cyclic_series(summary, n, data[n]) for n in names}
    mseries = {n: cyclic_series(summary, n, exps[n], measured=True) for n in names
               if n in exps and _has(exps[n], "eps_a")}
    loose_series = {n: cyclic_series(summary, n, e, measured=True) for n, e in (loose or {}).items()}
    mseries.update(loose_series)
    measured = {n: mseries[n] for n in names if n in mseries}
    for fname, key_k, key_v, ylab, thr in (("cyclic_ru_N", "k_ru", "ru_end", "ru", RU_LIQUEFIED),
                                           ("cyclic_eps_da_N", "k_da", "da", "eps_a_da", DA_LIQUEFIED)):
        figs[fname] = _cyclic_against_n(title, series, measured, loose_series, key_k, key_v, ylab, thr)
    for fname, x in (("cyclic_q_p", "p_kPa"), ("cyclic_q_eps_a", "eps_a")):
        figs[fname] = _cyclic_paths(title, {n: data[n] for n in names}, exps, measured, x)
    if len(names) <= 4:
        figs["cyclic_overview"] = _cyclic_overview(title, {n: data[n] for n in names}, series, measured)
    return figs


def _cyclic_against_n(title, series, measured, loose_series, key_k, key_v, ylab, thr):
    """r_u at the end of each cycle (ylab 'ru') or the double amplitude per cycle ('eps_a_da')
    against N, every test in one panel with its N_L, the criterion thr as a line."""
    fig, ax = subplots(figsize=(8.6, 4.0), layout="constrained")
    fig.suptitle(title, fontsize=10)
    handles, labels = [], []
    for i, (n, s) in enumerate(series.items()):
        c, mk = COLORS[i % len(COLORS)], MARKERS[i % len(MARKERS)]
        if ylab == "ru":
            if s["ru"] is None:
                continue
            ax.plot(s["N"], s["ru"], "-", color=c, lw=0.6, alpha=0.35, zorder=1, label=f"_{n} trace")
        ln = ax.plot(s[key_k], _scale(ylab, s[key_v]), "-", marker=mk, ms=4, color=c, lw=1.5, zorder=2,
                     label=n)[0]
        hs = [ln]
        if n in measured:
            m = measured[n]
            if len(m[key_k]):
                hs.append(ax.plot(m[key_k], _scale(ylab, m[key_v]), ls="None", marker=mk, ms=5, mfc="white",
                                  mec=c, mew=1.1, color=c, zorder=3, label=f"{n} (measured)")[0])
        handles.append(tuple(hs) if len(hs) > 1 else ln)
        labels.append(n + (" (line: simulation, markers: measured)" if len(hs) > 1 else ""))
        _mark_nl(ax, s, c, n, handles, labels)
        if n in measured:
            _mark_nl(ax, measured[n], c, f"{n} measured", handles, labels, ls="-.")
    for n, m in loose_series.items():
        if len(m[key_k]):
            handles.append(ax.plot(m[key_k], _scale(ylab, m[key_v]), ls="None", marker="x", color="0.35",
                                   label=f"{n} (measured)")[0])
            labels.append(f"{n} (measured)")
    handles.append(ax.axhline(_scale(ylab, thr), color="k", ls="--", lw=0.8, zorder=1, label="_criterion"))
    labels.append(f"criterion: {'r_u' if ylab == 'ru' else 'ε_a,DA'} = "
                  f"{thr:g}" + ("" if ylab == "ru" else f" ({100 * thr:g} %)"))
    ax.set_xlim(left=0)
    if ylab == "ru":
        ax.set_ylim(min(0.0, ax.get_ylim()[0]), max(1.05, ax.get_ylim()[1]))
    else:
        ax.set_ylim(bottom=0)
    _label(ax, "cycle", ylab)
    ax.set_title(("r_u at the end of each cycle (q back at 0); faint: r_u during the cycles"
                  if ylab == "ru" else "double-amplitude axial strain of each cycle") + "\n" + CRITERION, fontsize=8)
    _legend_right(ax, handles, labels)
    return fig


def _cyclic_paths(title, data, exps, measured, x):
    """q against x (p_kPa: stress paths, eps_a: loops), one row per test, its measured test beside it."""
    names = list(data)
    ncols = 2 if measured else 1
    fig, axes = subplots(len(names), ncols, figsize=(4.6 * ncols + 0.4, 3.4 * len(names) + 0.5),
                         squeeze=False, layout="constrained")
    fig.suptitle(title, fontsize=10)
    for i, n in enumerate(names):
        c = COLORS[i % len(COLORS)]
        a = axes[i][0]
        a.plot(_scale(x, data[n][x]), data[n]["q_kPa"], "-", color=c, lw=1.0, label=n)
        a.set_title(f"{n}: simulation", fontsize=9)
        _label(a, x, "q_kPa")
        if ncols == 2:
            b = axes[i][1]
            if n in measured:
                e = exps[n]
                b.plot(_scale(x, e[x]), e["q_kPa"], "-", color=c, lw=0.8, label=f"{n} (measured)")
                b.set_title(f"{n}: measured", fontsize=9)
                _label(b, x, "q_kPa")
                b.sharex(a)
                b.sharey(a)
            else:
                b.set_visible(False)
    return fig


def _cyclic_overview(title, data, series, measured):
    """One row per test (gallery): q-eps_a loops, stress path, r_u and double amplitude against N."""
    names = list(data)
    fig, axes = subplots(len(names), 4, figsize=(16, 3.4 * len(names) + 0.5), squeeze=False,
                         layout="constrained")
    fig.suptitle(title, fontsize=10)
    for i, n in enumerate(names):
        c, s, d = COLORS[i % len(COLORS)], series[n], data[n]
        a = axes[i]
        a[0].plot(_scale("eps_a", d["eps_a"]), d["q_kPa"], "-", color=c, lw=1.0)
        _label(a[0], "eps_a", "q_kPa")
        a[0].set_title(f"{n}: q-ε_a loops", fontsize=9)
        a[1].plot(d["p_kPa"], d["q_kPa"], "-", color=c, lw=1.0)
        _label(a[1], "p_kPa", "q_kPa")
        a[1].set_title("effective stress path", fontsize=9)
        for ax, kk, vv, y, thr in ((a[2], "k_ru", "ru_end", "ru", RU_LIQUEFIED),
                                   (a[3], "k_da", "da", "eps_a_da", DA_LIQUEFIED)):
            if y == "ru" and s["ru"] is not None:
                ax.plot(s["N"], s["ru"], "-", color=c, lw=0.6, alpha=0.35)
            ax.plot(s[kk], _scale(y, s[vv]), "-o", color=c, ms=3.5, lw=1.4, label="simulation")
            if n in measured and len(measured[n][kk]):
                ax.plot(measured[n][kk], _scale(y, measured[n][vv]), ls="None", marker="s", ms=4.5, mfc="white",
                        mec=c, color=c, zorder=3, label="measured")
            ax.axhline(_scale(y, thr), color="k", ls="--", lw=0.8)
            if s["N_L"] is not None:
                ax.axvline(s["N_L"], color=c, ls=":", lw=1.2)
            ax.set_xlim(left=0)
            ax.set_ylim(bottom=0)
            _label(ax, "cycle", y)
        nl = (f"N_L = {s['N_L']:.1f} ({s['criterion']})" if s["N_L"] is not None
              else f"no liquefaction by N = {s['N'].max():.1f}")
        mtxt = "; squares: measured" if n in measured else ""
        a[2].set_title(f"r_u at the end of each cycle{mtxt}\n{nl}", fontsize=8)
        a[3].set_title(f"double amplitude per cycle{mtxt}\ncriteria: r_u ≥ {RU_LIQUEFIED:g} or "
                       f"ε_a,DA ≥ {100 * DA_LIQUEFIED:g} %", fontsize=8)
    return fig


def save(figs: dict, out: Path, pdf: bool = False, dpi: int = 130) -> list[Path]:
    """Write each figure as out/NAME.png (dpi: pixels per inch), and as NAME.pdf with pdf; returns the
    paths written."""
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, fig in figs.items():
        p = out / f"{name}.png"
        fig.savefig(p, dpi=dpi)
        paths.append(p)
        if pdf:
            fig.savefig(out / f"{name}.pdf")
            paths.append(out / f"{name}.pdf")
        release(fig)
    return paths
