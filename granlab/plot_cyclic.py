"""The CSR-N_L figure of a run's cyclic tests: the cyclic stress ratio CSR = q_cyc / (2 sigma'_c) against
N_L, the cycles to the onset of liquefaction (log N), measured against simulated, grouped by e0 (the
density) and the static shear q_s.  N_L is the run's and its measurement's from summary.json
(granlab.cyclic, docs/cyclic.md); a figure of ``granlab plot`` and ``granlab report``."""

from __future__ import annotations

import textwrap

import numpy as np

from matplotlib.legend_handler import HandlerTuple
from matplotlib.lines import Line2D
from matplotlib.ticker import LogLocator, NullFormatter

from .cyclic import DEFAULTS, FLOW_EPS_MEASURED, FLOW_EPS_RUN, onset
from .plot import COLORS, MARKERS, subplots, thin

N_FLOOR = 0.01  # an N_L below this (a run that flows as soon as it cycles) is drawn at it, on the log axis
N_TOL = 1e-9  # relative: summary.json's N_L against the CSV's N (written to 10 significant digits)


def _conditions(config_test: dict) -> tuple[float, float, float] | None:
    """(CSR, e0, q_s [kPa]) of a test of the canonical config: its first cyclic step with an onset block."""
    ini = config_test.get("initial") or {}
    p0 = ini.get("p_kPa")
    if p0 is None and ini.get("sigma_kPa"):
        p0 = float(np.mean(ini["sigma_kPa"]))
    st = _onset_step(config_test)
    if st is None or not st[1].get("amplitude_q_kPa") or not p0:
        return None
    return st[1]["amplitude_q_kPa"] / (2.0 * p0), ini.get("e0"), st[1].get("q_static_kPa", 0.0)


def _points(t: dict, suffix: str) -> tuple[float, bool] | None:
    """(N_L drawn, reached) of a test's summary entry (suffix '' for the run, '_measured'); a run that does
    not reach its onset is drawn at the end of its step (a run-out); None where there is neither."""
    n = t.get("N_L" + suffix)
    if n is not None:
        return max(float(n), N_FLOOR), True
    end = t.get("N_end" + suffix)
    return (max(float(end), N_FLOOR), False) if ("N_L" + suffix) in t and end is not None else None


def csr_nl_figure(title: str, summary: dict, names: list[str]):
    """The CSR-N_L Figure of the tests ``names`` that report N_L, or None where none does."""
    conf = {t["name"]: t for t in summary.get("config", {}).get("tests", [])}
    rows = []
    for t in summary.get("tests", []):
        c = _conditions(conf.get(t["name"], {})) if t["name"] in names and "N_L" in t else None
        if c is not None:
            rows.append((t, *c))
    if not rows:
        return None
    e0s = sorted({r[2] for r in rows})
    qss = sorted({r[3] for r in rows})
    fig, ax = subplots(figsize=(8.5, 5.5))
    for t, csr, e0, qs in rows:
        color, marker = COLORS[e0s.index(e0) % len(COLORS)], MARKERS[qss.index(qs) % len(MARKERS)]
        for suffix, filled in (("_measured", True), ("", False)):
            pt = _points(t, suffix)
            if pt is None:
                continue
            n, reached = pt
            ax.plot([n], [csr], marker=marker if reached else ">", ls="none", ms=7, color=color,
                    markerfacecolor=color if filled else "none", markeredgewidth=1.3)
    # the measured curve of each group, in order of CSR
    for e0 in e0s:
        for qs in qss:
            g = sorted((csr, t.get("N_L_measured")) for t, csr, e, q in rows if e == e0 and q == qs
                       and t.get("N_L_measured") is not None)
            if len(g) > 1:
                ax.plot([n for _, n in g], [c for c, _ in g], color=COLORS[e0s.index(e0) % len(COLORS)], lw=0.8,
                        alpha=0.6, marker=None)
    ax.set_xscale("log")
    ax.set_xlabel("N_L, cycles to the onset of liquefaction [-] (log)")
    ax.set_ylabel("CSR = q_cyc / (2 σ'_c) [-]")
    ax.grid(True, which="both", alpha=0.3)
    handles, labels = [], []
    for i, e0 in enumerate(e0s):
        handles.append(ax.plot([], [], ls="-", color=COLORS[i % len(COLORS)])[0])
        labels.append(f"e0 = {e0:g}")
    for i, qs in enumerate(qss):
        handles.append(ax.plot([], [], ls="none", marker=MARKERS[i % len(MARKERS)], color="k")[0])
        labels.append(f"q_s = {qs:g} kPa")
    handles += [ax.plot([], [], ls="none", marker="o", color="k")[0],
                ax.plot([], [], ls="none", marker="o", color="k", markerfacecolor="none")[0],
                ax.plot([], [], ls="none", marker=">", color="k", markerfacecolor="none")[0]]
    labels += ["measured (filled)", "simulated (open)", "no onset: at the step's end"]
    ax.legend(handles, labels, loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize=8, frameon=False)
    ax.set_title(f"{title}\nCSR–N_L (N_L below {N_FLOOR:g} drawn at {N_FLOOR:g}; docs/cyclic.md)", fontsize=9)
    return fig


# ------------------------------------------------------------------ per-test figures of the onset
MAX_COLS = 4   # panels in a row: the tests of one (e0, q_s) group, in order of CSR (wrapped beyond)
MAX_ROWS = 6   # rows in a figure; a larger programme gets one figure (page) per e0, split beyond
LINEAR_STRAIN = (0.1, 0.2, 0.5, 1.0, 2.0, 5.0)  # [%] the linear part of the symlog strain axis: the first that
# holds every pre-onset strain of the page (the run-away beyond it is on the log part)
SIM, MEAS = COLORS[0], "0.2"  # simulation: a line of this colour; measurement: grey markers or a grey line
MEAS_MARKERS = 150  # measured points drawn per curve against N, at most (granlab.plot.thin)
QUANTITIES = {  # figure name -> (what is drawn, x label, y label)
    "cyclic_onset_ru_N": ("r_u", "number of cycles N [-] (log)", "r_u = Δu/p'0 [-]"),
    "cyclic_onset_eps_a_N": ("eps_a", "number of cycles N [-] (log)", "ε_a − ε_a,0 [%]"),
    "cyclic_onset_q_p": ("q_p", "mean effective stress p' [kPa]", "deviatoric stress q [kPa]"),
    "cyclic_onset_q_eps_a": ("q_eps_a", "ε_a − ε_a,0 [%]", "deviatoric stress q [kPa]"),
}


def _onset_step(config_test: dict) -> tuple[int, dict] | None:
    """(step number as in the CSV's step column, the step) of a test's first cyclic step with an onset block."""
    for j, s in enumerate(config_test.get("steps", [])):
        if s.get("kind") == "cyclic_triaxial" and s.get("onset") is not None:
            return j + 1, s
    return None


def _with_p(c: dict | None, p) -> dict | None:
    """A cycling of granlab.cyclic with p' [kPa] (p: the same rows) and eps_a from the start of cycling."""
    if c is None:
        return None
    return dict(c, p_kPa=np.asarray(p, float), deps=c["eps_a"] - c["eps_a"][0])


def run_cycling(df, step: int) -> dict | None:
    """The cycling of a run's CSV (with granlab run's N column) from the state its step ``step`` started at:
    granlab.cyclic.run_cycling's N, eps_a, q_kPa, ru, with p_kPa and deps = eps_a - eps_a at the start."""
    from .cyclic import run_cycling as cycling

    if "N" not in df or "step" not in df:
        return None
    rows = df.to_dict("records")
    idx = np.flatnonzero(df["step"].to_numpy() == step)
    c = cycling(rows, {"step": step})
    return None if c is None else _with_p(c, df["p_kPa"].to_numpy(float)[max(idx[0] - 1, 0):idx[-1] + 1])


def measured_cycling(df) -> dict | None:
    """The cycling of a measured record (granlab.cyclic.measured_cycling, with p_kPa and deps); None where it
    has no cycle, eps_a and q_kPa."""
    from .cyclic import cycling_start, measured_cycling as cycling

    if df is None or not all(c in df for c in ("cycle", "eps_a", "q_kPa")):
        return None
    p = df["p_kPa"].to_numpy(float) if "p_kPa" in df else np.full(len(df), np.nan)
    return _with_p(cycling(df), p[cycling_start(df["cycle"].to_numpy(float)):])


def onset_tests(summary: dict, data: dict, exps: dict) -> list[dict]:
    """The tests of the run with an onset block and an N_L entry in summary.json, in the order of the
    figures (e0, q_s, CSR): name, csr, e0, qs, sim and meas (cyclings, meas None without a measurement),
    N_L, criterion, N_end and the same of the measurement (suffix _m; None where there is none)."""
    conf = {t["name"]: t for t in summary.get("config", {}).get("tests", [])}
    out = []
    for t in summary.get("tests", []):
        n = t["name"]
        st, cond = _onset_step(conf.get(n, {})), _conditions(conf.get(n, {}))
        if n not in data or "N_L" not in t or st is None or cond is None:
            continue
        sim = run_cycling(data[n], st[0])
        if sim is None:
            continue
        meas, th = measured_cycling(exps.get(n)), dict(DEFAULTS, **(st[1].get("onset") or {}))
        d = dict(name=n, csr=cond[0], e0=cond[1], qs=cond[2], sim=sim, meas=meas)
        for sfx, c, tol in (("", sim, FLOW_EPS_RUN), ("_m", meas, FLOW_EPS_MEASURED)):
            key = "" if not sfx else "_measured"
            d |= {"N_L" + sfx: t.get("N_L" + key), "criterion" + sfx: t.get("N_L_criterion" + key),
                  "N_end" + sfx: t.get("N_end" + key), "N_flow" + sfx: t.get("N_flow" + key)}
            d["row" + sfx] = None if c is None else onset_row(c, d["N_L" + sfx], d["criterion" + sfx], cond[2], th, tol)
        out.append(d)
    return sorted(out, key=lambda d: (d["e0"], d["qs"], d["csr"], d["name"]))


def onset_row(c: dict, n_l, criterion, q_static: float, thresholds: dict, eps_tol: float) -> int | None:
    """The row of a cycling at its onset N_L (None where N_L is): among the rows at N = N_L (N holds where q
    falls), the first whose prefix gives granlab.cyclic.onset's N_L and criterion (each criterion looks back
    only), by bisection."""
    if n_l is None:
        return None
    N, tol = c["N"], N_TOL * max(1.0, abs(n_l))
    lo, hi = int(np.searchsorted(N, n_l - tol, side="left")), int(np.searchsorted(N, n_l + tol, side="right")) - 1
    lo = min(lo, len(N) - 1)
    while lo < hi:
        mid = (lo + hi) // 2
        k = mid + 1
        got = onset(N[:k], c["eps_a"][:k], c["q_kPa"][:k], None if c["ru"] is None else c["ru"][:k], q_static,
                    thresholds, eps_tol)
        hit = got.N_L is not None and abs(got.N_L - n_l) <= tol and got.criterion == criterion
        lo, hi = (lo, mid) if hit else (mid + 1, hi)
    return lo


def _pages(tests: list[dict]) -> list[list[list[dict]]]:
    """Pages of rows of tests: a row per (e0, q_s) group (wrapped at MAX_COLS); one page where the rows fit
    MAX_ROWS, else one page per e0, split every MAX_ROWS rows."""
    rows = []
    for t in tests:
        if rows and (rows[-1][0]["e0"], rows[-1][0]["qs"]) == (t["e0"], t["qs"]) and len(rows[-1]) < MAX_COLS:
            rows[-1].append(t)
        else:
            rows.append([t])
    if len(rows) <= MAX_ROWS:
        return [rows]
    pages = []
    for e0 in sorted({r[0]["e0"] for r in rows}):
        mine = [r for r in rows if r[0]["e0"] == e0]
        pages += [mine[i:i + MAX_ROWS] for i in range(0, len(mine), MAX_ROWS)]
    return pages


def _fmt_n(v) -> str:
    return "–" if v is None else f"{v:.2g}" if v < 1 else f"{v:.1f}"


def _before(c: dict, n_l, n_flow) -> np.ndarray:
    """The strains [%] of a cycling up to a quarter cycle before its onset or its flow instability, the earlier
    (the run-away, which may precede r_u = 0.95 by a few samples, left out); all rows where it has neither."""
    ends = [n for n in (n_l, n_flow) if n is not None]
    return 100.0 * np.abs(c["deps"][c["N"] < min(ends) - 0.25] if ends else c["deps"])


def linear_strain(page: list[list[dict]]) -> float:
    """The linear part [%] of a page's symlog strain axes: the first LINEAR_STRAIN that holds the strains of
    every measurement before its onset and its flow instability (the run-away), or of every simulation where
    the page has no measurement (a simulation that ratchets further is drawn on the log part)."""
    which = (("meas", "N_L_m", "N_flow_m"),) if any(t["meas"] is not None for r in page for t in r) else (
        ("sim", "N_L", "N_flow"),)
    big = max((float(np.nanmax(_before(t[c], t[n_l], t[n_f]), initial=0.0)) for row in page for t in row
               for c, n_l, n_f in which if t[c] is not None), default=0.0)
    return next((v for v in LINEAR_STRAIN if v >= big), LINEAR_STRAIN[-1])


def _xy(what: str, c: dict):
    """(x, y) of a cycling as a panel of ``what`` draws it (N below N_FLOOR at N_FLOOR, on the log axis)."""
    n = np.maximum(c["N"], N_FLOOR)
    return {"r_u": (n, c["ru"]), "eps_a": (n, 100.0 * c["deps"]), "q_p": (c["p_kPa"], c["q_kPa"]),
            "q_eps_a": (100.0 * c["deps"], c["q_kPa"])}[what]


def _draw(ax, what: str, t: dict, ranges) -> None:
    """One test in a panel: the simulation as a line, the measurement as grey markers (against N) or a dark grey
    line above it (paths: many simulated loops would hide it), the state at each onset N_L as a star
    (simulated filled, measured open) and, against N, a vertical line at N_L (dotted: simulated, dash-dot:
    measured; gid 'N_L' and 'N_L_measured')."""
    against_n = what in ("r_u", "eps_a")
    for c, n_l, i, color, gid, filled in ((t["meas"], t["N_L_m"], t["row_m"], MEAS, "N_L_measured", False),
                                          (t["sim"], t["N_L"], t["row"], SIM, "N_L", True)):
        if c is None:
            continue
        x, y = _xy(what, c)
        if y is None:
            continue
        if c is t["sim"]:
            ax.plot(x, y, "-", color=color, lw=1.1 if against_n else 0.8, zorder=2, gid="simulated")
        elif against_n:
            k = thin(np.log10(np.where(x > 0, x, np.nan)), y, MEAS_MARKERS, ranges, spacing=0.006)
            ax.plot(x[k], y[k], ls="none", marker="o", ms=2.4, mfc="white", mec=color, mew=0.6, zorder=3,
                    gid="measured")
        else:
            ax.plot(x, y, "-", color=color, lw=0.6, alpha=0.8, zorder=3, gid="measured")
        if i is not None:
            ax.plot([x[i]], [y[i]], ls="none", marker="*", ms=9, color=color, mfc=color if filled else "white",
                    mew=1.0, zorder=4, gid=gid + "_state")
            if against_n:
                ax.axvline(max(n_l, N_FLOOR), color=color, ls=":" if filled else "-.", lw=1.0, zorder=1, gid=gid)


def _panel_title(t: dict) -> str:
    meas = "" if t["meas"] is None and t["N_L_m"] is None else (
        f" · measured {_fmt_n(t['N_L_m'])}" + (f" ({t['criterion_m']})" if t["criterion_m"] else ""))
    sim = (f"{_fmt_n(t['N_L'])} ({t['criterion']})" if t["N_L"] is not None
           else f"not reached by N = {_fmt_n(t['N_end'])}")
    return f"{t['name']}: q_s {t['qs']:g} kPa, CSR {t['csr']:.3f}\nN_L {sim}{meas}"


def _page_figure(title: str, fname: str, page: list[list[dict]]):
    """One page of one quantity: a panel per test, shared axes."""
    what, xlabel, ylabel = QUANTITIES[fname]
    ncols = max(len(r) for r in page)
    fig, axes = subplots(len(page), ncols, figsize=(3.3 * ncols + 0.4, 2.45 * len(page) + 1.0), squeeze=False,
                         sharex=True, sharey=True)
    lin, note = linear_strain(page), ""
    cyclings = [c for r in page for t in r for c in (t["sim"], t["meas"]) if c is not None]
    ranges = None
    if what in ("r_u", "eps_a"):  # the extent as drawn (log N), for the spacing of the measured markers
        xs = np.concatenate([np.log10(c["N"][c["N"] > 0]) for c in cyclings] or [np.zeros(1)])
        ys = np.concatenate([_xy(what, c)[1] for c in cyclings if _xy(what, c)[1] is not None] or [np.zeros(1)])
        ranges = (float(np.ptp(xs)), float(np.nanmax(ys) - np.nanmin(ys)))
    for i, row in enumerate(page):
        for j in range(ncols):
            ax = axes[i][j]
            if j >= len(row):
                ax.set_visible(False)
                continue
            _draw(ax, what, row[j], ranges)
            ax.set_title(_panel_title(row[j]), fontsize=7)
            lowest = i + 1 == len(page) or j >= len(page[i + 1])  # the lowest panel of its column
            ax.tick_params(labelsize=7, labelbottom=lowest, labelleft=j == 0)
            ax.grid(True, alpha=0.25)
            if lowest:
                ax.set_xlabel(xlabel, fontsize=7)
            if j == 0:
                ax.set_ylabel(ylabel, fontsize=7)
    ax0 = axes[0][0]
    if what in ("r_u", "eps_a"):
        ax0.set_xscale("log")
        ax0.xaxis.set_minor_locator(LogLocator(subs=(2.0, 5.0)))  # few minor ticks: each costs in every panel
        ax0.xaxis.set_minor_formatter(NullFormatter())
        n_max = max(float(np.nanmax(c["N"])) for c in cyclings)
        ax0.set_xlim(N_FLOOR / 2.0, max(1.3 * n_max, 1.0))  # what is drawn at the floor stays inside
    if what == "r_u":
        lo = min((float(np.nanmin(c["ru"])) for c in cyclings if c["ru"] is not None), default=0.0)
        ax0.set_ylim(min(-0.05, lo - 0.02), 1.1)
    if what in ("eps_a", "q_eps_a"):
        (ax0.set_yscale if what == "eps_a" else ax0.set_xscale)("symlog", linthresh=lin, linscale=1.5)
        top = max(float(np.nanmax(np.abs(100.0 * c["deps"]))) for c in cyclings)
        ticks = [0.5 * lin, lin] + [v for v in (2.0, 10.0, 50.0) if 3.0 * lin <= v <= 1.05 * top]
        ticks = sorted({0.0} | {s * v for v in ticks for s in (1, -1)})
        (ax0.set_yticks if what == "eps_a" else ax0.set_xticks)(ticks, [f"{v:g}" for v in ticks])
        note = f"; ε_a axis linear within ±{lin:g} %, logarithmic beyond"
    e0s = sorted({t["e0"] for r in page for t in r})
    text = (f"e0 = {', '.join(f'{e:g}' for e in e0s)}: one panel per test, a row per e0 and static shear q_s, in "
            f"order of CSR = q_cyc/(2σ'_c); from the start of cycling{note}")
    width = int(fig.get_figwidth() / 0.075)  # characters of 9 pt on a line
    fig.suptitle("\n".join(textwrap.wrap(title, width) + textwrap.wrap(text, width)), fontsize=9)
    meas = ([Line2D([], [], ls="none", marker="o", ms=4, mfc="white", mec=MEAS)] if what in ("r_u", "eps_a")
            else [Line2D([], [], color=MEAS, lw=0.8, alpha=0.8)])
    handles = [Line2D([], [], color=SIM, lw=1.2)] + meas + [
        Line2D([], [], ls="none", marker="*", ms=9, color=SIM),
        Line2D([], [], ls="none", marker="*", ms=9, color=MEAS, mfc="white")]
    labels = ["simulated", "measured", "simulated onset N_L", "measured onset N_L"]
    if what in ("r_u", "eps_a"):
        handles[2:] = [(handles[2], Line2D([], [], color=SIM, ls=":")), (handles[3], Line2D([], [], color=MEAS,
                                                                                              ls="-."))]
    fig.legend(handles, labels, loc="outside lower center", ncol=4, fontsize=8, frameon=False,
               handler_map={tuple: HandlerTuple(ndivide=None)})
    return fig


def onset_figures(title: str, summary: dict, data: dict, exps: dict) -> dict:
    """name -> Figure of the tests with an onset block (``onset_tests``): r_u and eps_a against N, q-p' and
    q-eps_a, each test beside its measurement and its onset N_L (summary.json), a figure per QUANTITIES entry
    and page (``_pages``; names with _1, _2, ... where there are several pages); {} where there is none."""
    tests = onset_tests(summary, data, exps)
    if not tests:
        return {}
    pages = _pages(tests)
    figs = {}
    for fname in QUANTITIES:
        for k, page in enumerate(pages):
            figs[fname + (f"_{k + 1}" if len(pages) > 1 else "")] = _page_figure(title, fname, page)
    return figs
