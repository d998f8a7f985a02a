"""Figures from results: pure functions (results -> matplotlib Figures); saving is the CLI's job.

Simulations are lines, experiments markers of the same colour; one figure per
quantity with every test of the programme; units on every axis.
"""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from .experiments import load_experiment  # noqa: E402

LABELS = {
    "eps_a": "axial strain ε_a [%]", "eps_v": "volumetric strain ε_v [%] (compression +)",
    "q_kPa": "deviatoric stress q [kPa]", "p_kPa": "mean effective stress p' [kPa]", "e": "void ratio e [-]",
    "u_kPa": "excess pore pressure u [kPa]", "ru": "excess pore pressure ratio r_u = u/σ'_r0 [-]",
    "cycle": "number of cycles N [-]", "sigma_ratio": "stress ratio σ'_1/σ'_3 [-]",
}
PERCENT = {"eps_a", "eps_v"}


def load_results(result_dir: str | Path) -> tuple[dict, dict[str, pd.DataFrame]]:
    result_dir = Path(result_dir)
    summary = json.loads((result_dir / "summary.json").read_text())
    data = {t["name"]: pd.read_csv(result_dir / t["csv"], comment="#") for t in summary["tests"]}
    return summary, data


def load_experiments(summary: dict, extra: list[Path] | None = None) -> dict[str, pd.DataFrame]:
    exps = {}
    for t in summary["tests"]:
        if t.get("experiment"):
            m = t.get("experiment_mapping") or {}
            exps[t["name"]], _ = load_experiment(t["experiment"], m.get("columns"), m.get("units"), m.get("flip_sign"))
    for p in extra or []:
        exps[Path(p).stem], _ = load_experiment(p)
    return exps


def _scale(name, v):
    return np.asarray(v, float) * (100.0 if name in PERCENT else 1.0)


def _xy(ax, df, x, y, style, color, label):
    if x not in df or y not in df:
        return None
    kw = dict(color=color, label=label)
    if style == "line":
        (ln,) = ax.plot(_scale(x, df[x]), _scale(y, df[y]), "-", lw=1.4, **kw)
    else:
        (ln,) = ax.plot(_scale(x, df[x]), _scale(y, df[y]), "o", ms=2.5, mfc="none", alpha=0.6, **kw)
    return ln


def _figure(title, xlabel, ylabel):
    fig, ax = plt.subplots(figsize=(6.4, 4.6), constrained_layout=True)
    ax.set_title(title, fontsize=10)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    return fig, ax


def _is_cyclic(df):
    return "cycle" in df


def _half_cycles(q: np.ndarray) -> np.ndarray:
    """Continuous cycle count of a simulated cyclic test: half a cycle per reversal of q."""
    dq = np.diff(q)
    s = np.sign(dq)
    rev = np.concatenate([[0], np.cumsum((s[1:] * s[:-1]) < 0)])
    return np.concatenate([[0.0], rev / 2.0])


def programme_figures(summary: dict, data: dict[str, pd.DataFrame], exps: dict[str, pd.DataFrame]) -> dict:
    """name -> Figure for every figure the programme needs."""
    figs = {}
    title = summary.get("config", {}).get("title") or "granlab"
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    mono = {n: d for n, d in data.items() if not _is_cyclic(d)}
    cyc = {n: d for n, d in data.items() if _is_cyclic(d)}
    # experiments that belong to no test of the run (granlab plot --experiments)
    loose = {n: e for n, e in exps.items() if n not in data}

    def each(names):
        for i, n in enumerate(names):
            yield n, colors[i % len(colors)]

    if mono:
        specs = [("q_eps_a", "eps_a", "q_kPa"), ("eps_v_eps_a", "eps_a", "eps_v"), ("e_eps_a", "eps_a", "e"),
                 ("q_p", "p_kPa", "q_kPa")]
        if any("u_kPa" in d for d in mono.values()):
            specs.append(("u_eps_a", "eps_a", "u_kPa"))
        for fname, x, y in specs:
            fig, ax = _figure(title, LABELS[x], LABELS[y])
            for n, c in each(mono):
                _xy(ax, mono[n], x, y, "line", c, n)
                if n in exps:
                    ye = y
                    if y == "q_kPa" and "q_kPa" not in exps[n] and "sigma_ratio" in exps[n] and "sigma_3_kPa" not in exps[n]:
                        continue
                    _xy(ax, exps[n], x, ye, "marker", c, f"{n} (measured)")
            for k, (n, e) in enumerate(loose.items()):
                if "cycle" not in e:
                    _xy(ax, e, x, y, "marker", "0.3", f"{n} (measured)")
            ax.legend(fontsize=7, ncol=2)
            figs[fname] = fig
        # e - log p with the critical state line of the sand
        fig, ax = _figure(title, LABELS["p_kPa"] + " (log scale)", LABELS["e"])
        ax.set_xscale("log")
        pmin, pmax = np.inf, 0.0
        for n, c in each(mono):
            d = mono[n]
            ax.plot(d["p_kPa"], d["e"], "-", color=c, label=n)
            pmin, pmax = min(pmin, d["p_kPa"].min()), max(pmax, d["p_kPa"].max())
            if n in exps and {"p_kPa", "e"} <= set(exps[n]):
                ax.plot(exps[n]["p_kPa"], exps[n]["e"], "o", ms=2.5, mfc="none", alpha=0.6, color=c)
        sp = summary.get("config", {}).get("sand", {}).get("parameters", {})
        if sp and pmax > 0:
            pp = np.geomspace(max(pmin, 1.0) / 2, pmax * 2, 100)
            ec = sp["e_ref"] * np.exp(-sp["lambda"] * (pp / sp.get("p_ref_kPa", 100.0)) ** sp["xi"])
            ax.plot(pp, ec, "k--", lw=1, label="critical state line (Eq. 7)")
        ax.legend(fontsize=7, ncol=2)
        figs["e_logp"] = fig
        # the paper's layout: q and e against axial strain side by side
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
        fig.suptitle(title, fontsize=10)
        for n, c in each(mono):
            _xy(a1, mono[n], "eps_a", "q_kPa", "line", c, n)
            _xy(a2, mono[n], "eps_a", "e", "line", c, n)
            if n in exps:
                _xy(a1, exps[n], "eps_a", "q_kPa", "marker", c, None)
                _xy(a2, exps[n], "eps_a", "e", "marker", c, None)
        a1.set_xlabel(LABELS["eps_a"]), a1.set_ylabel(LABELS["q_kPa"]), a1.set_title("(a) deviatoric stress", fontsize=9)
        a2.set_xlabel(LABELS["eps_a"]), a2.set_ylabel(LABELS["e"]), a2.set_title("(b) void ratio", fontsize=9)
        for a in (a1, a2):
            a.grid(alpha=0.3)
        a1.legend(fontsize=7)
        figs["paper_layout"] = fig
    if cyc:
        for fname, x, y in (("cyclic_q_eps_a", "eps_a", "q_kPa"), ("cyclic_q_p", "p_kPa", "q_kPa")):
            fig, ax = _figure(title, LABELS[x], LABELS[y])
            for n, c in each(cyc):
                _xy(ax, cyc[n], x, y, "line", c, n)
                if n in exps:
                    _xy(ax, exps[n], x, y, "marker", c, f"{n} (measured)")
            for n, e in loose.items():
                if "cycle" in e:
                    _xy(ax, e, x, y, "marker", "0.3", f"{n} (measured)")
            ax.legend(fontsize=7)
            figs[fname] = fig
        fig, ax = _figure(title, LABELS["cycle"], LABELS["ru"])
        for n, c in each(cyc):
            d = cyc[n]
            if "u_kPa" in d:
                s0 = 0.5 * (d["sigma_2_kPa"].iloc[0] + d["sigma_3_kPa"].iloc[0])
                ax.plot(_half_cycles(d["q_kPa"].to_numpy()), d["u_kPa"] / s0, "-", color=c, label=n)
            if n in exps and {"cycle", "ru"} <= set(exps[n]):
                ax.plot(exps[n]["cycle"], exps[n]["ru"], "o", ms=2, mfc="none", alpha=0.6, color=c)
        ax.legend(fontsize=7)
        figs["cyclic_ru_N"] = fig
    return figs


def save(figs: dict, out: Path, pdf: bool = False) -> list[Path]:
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, fig in figs.items():
        p = out / f"{name}.png"
        fig.savefig(p, dpi=130)
        paths.append(p)
        if pdf:
            fig.savefig(out / f"{name}.pdf")
            paths.append(out / f"{name}.pdf")
        plt.close(fig)
    return paths
