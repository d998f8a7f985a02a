"""The CSR-N_L figure of a run's cyclic tests: the cyclic stress ratio CSR = q_cyc / (2 sigma'_c) against
N_L, the cycles to the onset of liquefaction (log N), measured against simulated, grouped by e0 (the
density) and the static shear q_s.  N_L is the run's and its measurement's from summary.json
(granlab.cyclic, docs/cyclic.md); a figure of ``granlab plot`` and ``granlab report``."""

from __future__ import annotations

import numpy as np

from .plot import COLORS, MARKERS, subplots

N_FLOOR = 0.01  # an N_L below this (a run that flows as soon as it cycles) is drawn at it, on the log axis


def _conditions(config_test: dict) -> tuple[float, float, float] | None:
    """(CSR, e0, q_s [kPa]) of a test of the canonical config: its first cyclic step with an onset block."""
    ini = config_test.get("initial") or {}
    p0 = ini.get("p_kPa")
    if p0 is None and ini.get("sigma_kPa"):
        p0 = float(np.mean(ini["sigma_kPa"]))
    for s in config_test.get("steps", []):
        if s.get("kind") == "cyclic_triaxial" and s.get("onset") is not None and s.get("amplitude_q_kPa"):
            return s["amplitude_q_kPa"] / (2.0 * p0), ini.get("e0"), s.get("q_static_kPa", 0.0)
    return None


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
