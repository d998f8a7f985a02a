"""One report per run: a self-contained HTML page (and, on request, a PDF) of a folder written
by ``granlab run``.

The page holds the config's title and hash, the summary table (status, NRMSE, run times; units
in the headers), every figure of ``granlab plot`` (PNG embedded as base64 data URIs, so the page
stands alone), the model's references and the formulation options in force (both from
summary.json: ``references`` and the canonical ``config``).

Pure functions build the parts; ``write_report`` is the one writer. The result folder is read
and checked by :func:`granlab.results.load_run` (the same checks as ``granlab plot``); bad input
raises a one-line ``ResultError`` or ``ReportError`` before anything is written.
"""

from __future__ import annotations

import base64
import html
import io
import math
import os
import re
from pathlib import Path

import numpy as np

from .errors import GranlabError

NRMSE_ORDER = ["q_kPa", "sigma_ratio", "eps_v", "e", "p_kPa", "u_kPa"]
NRMSE_NAMES = {"q_kPa": "q", "sigma_ratio": "σ'1/σ'3", "eps_v": "ε_v", "e": "e", "p_kPa": "p'", "u_kPa": "u"}
CAPTIONS = {
    "q_eps_a": "Deviatoric stress against axial strain; one panel per drainage and sense of loading.",
    "stress_ratio_eps_a": "Stress ratio σ'1/σ'3 against axial strain (measurements that publish only the ratio).",
    "eps_v_eps_a": "Volumetric strain against axial strain (drained tests; compression positive).",
    "e_eps_a": "Void ratio against axial strain (drained tests).",
    "q_p": "Effective stress paths.",
    "u_eps_a": "Excess pore pressure against axial strain (undrained tests).",
    "e_logp": "Void ratio against mean effective stress, with the critical state line of the sand (Eq. 7).",
    "paper_layout": "The layout of the paper's Figs. 2 and 3: q and e against axial strain.",
    "q_eps_a_per_test": "Deviatoric stress against axial strain, one panel per test (shared axes within a group).",
    "eps_v_eps_a_per_test": "Volumetric strain against axial strain, one panel per test.",
    "q_p_per_test": "Effective stress paths, one panel per test.",
    "u_eps_a_per_test": "Excess pore pressure against axial strain, one panel per test.",
    "cyclic_ru_N": "Excess pore pressure ratio at the end of each cycle against the number of cycles.",
    "cyclic_eps_da_N": "Double-amplitude axial strain of each cycle against the number of cycles.",
    "cyclic_q_p": "Effective stress paths of the cyclic tests (the measured test beside, where named).",
    "cyclic_q_eps_a": "Stress-strain loops of the cyclic tests (the measured test beside, where named).",
    "cyclic_overview": "Cyclic tests at a glance: loops, stress path, r_u and double amplitude against N.",
    "cyclic_csr_N_L": "Cyclic stress ratio CSR = q_cyc/(2σ'_c) against N_L, the cycles to the onset of liquefaction "
                      "(log), of the tests with an onset block: measured filled, simulated open, coloured by e0 "
                      "and marked by the static shear q_s; a run without onset as ▷ at the end of its step.",
}
_ONSET = ("One panel per test with an onset block, a row per e0 and static shear q_s, in order of CSR "
          "(one figure per e0, numbered _1, _2, ..., where the programme has more than six rows), from the "
          "start of cycling: simulated as a blue line, measured in grey, the onset N_L of each (summary.json, "
          "granlab.cyclic: N counted from the cyclic step's start) as a star, filled simulated, open measured")
_SYMLOG = ("; the strain axis is linear within the ±L % stated in the title, which holds the measured strains "
           "(the simulated where a figure has no measurement) "
           "up to a quarter cycle before the onset or the flow instability (below 0.4 % in the Toyoura records), "
           "and logarithmic beyond, where the run-away after the onset reaches 15 %.")
CAPTIONS |= {
    "cyclic_onset_ru_N": "Excess pore pressure ratio r_u = Δu/p'0 against the number of cycles N (log axis; N "
                         "below 0.01 drawn at 0.01). " + _ONSET + " and a vertical line (dotted simulated, "
                         "dash-dot measured).",
    "cyclic_onset_eps_a_N": "Axial strain since the start of cycling against N (log axis; N below 0.01 drawn at "
                            "0.01). " + _ONSET + " and a vertical line (dotted simulated, dash-dot measured)"
                            + _SYMLOG,
    "cyclic_onset_q_p": "Effective stress paths q-p'. " + _ONSET + "; the measurement is drawn above the "
                        "simulation, whose many loops would hide it.",
    "cyclic_onset_q_eps_a": "Stress-strain loops q against the axial strain since the start of cycling. " + _ONSET
                            + "; the measurement above the simulation" + _SYMLOG,
}


def caption(name: str) -> str:
    """The caption of a figure: CAPTIONS[name], or of its name without a page number (cyclic_onset_ru_N_2)."""
    return CAPTIONS.get(name) or CAPTIONS.get(re.sub(r"_\d+$", "", name), "")


class ReportError(GranlabError, ValueError):
    """One line naming the path and the problem."""


# ------------------------------------------------------------------ input checks
# ------------------------------------------------------------------ parts (pure)
def _fmt(v, fmt):
    if v is None or (isinstance(v, float) and not np.isfinite(v)):
        return "–"
    return format(v, fmt)


def nrmse_keys(summary: dict) -> list[str]:
    """The quantities with an NRMSE in any test of the run, in the report's column order."""
    have = {k for t in summary.get("tests", []) for k in (t.get("nrmse") or {})}
    return [k for k in NRMSE_ORDER if k in have] + sorted(have - set(NRMSE_ORDER))


def summary_table(summary: dict, data: dict | None = None) -> tuple[list[str], list[list[str]]]:
    """(headers with units, rows of strings): one row per test."""
    keys = nrmse_keys(summary)
    cyclic = {}
    if data:
        from .plot import cyclic_series, test_group

        for n, d in data.items():
            if test_group(summary, n, d) == "cyclic":
                s = cyclic_series(summary, n, d)
                cyclic[n] = "–" if s["N_L"] is None else f"{s['N_L']:.3g} ({s['criterion']})"
    head = (["test", "status"] + [f"NRMSE {NRMSE_NAMES.get(k, k)} [%]" for k in keys]
            + ["peak q [kPa]", "ε_a at peak [%]", "final p' [kPa]", "final e [-]"]
            + (["cycles to liquefaction N_L [-]"] if cyclic else [])
            + ["run time [s]", "increments [-]", "cut-backs [-]"])
    rows = []
    for t in summary.get("tests", []):
        e = t.get("nrmse") or {}
        status = t.get("status", "?") + (f": {t['reason']}" if t.get("reason") else "")
        ea = t.get("eps_a_at_peak")
        rows.append([t["name"], status] + [_fmt(None if e.get(k) is None else 100 * e[k], ".1f") for k in keys]
                    + [_fmt(t.get("peak_q_kPa"), ".1f"), _fmt(None if ea is None else 100 * ea, ".2f"),
                       _fmt(t.get("final_p_kPa"), ".1f"), _fmt(t.get("final_e"), ".4f")]
                    + ([cyclic.get(t["name"], "–")] if cyclic else [])
                    + [_fmt(t.get("run_time_s"), ".2f"), str(t.get("increments", "–")), str(t.get("cutbacks", "–"))])
    return head, rows


def _unit(key: str) -> str:
    for suf, u in (("_N_per_mm", "N/mm"), ("_kPa", "kPa"), ("_deg", "deg"), ("_mm", "mm"), ("_s", "s")):
        if key.endswith(suf):
            return u
    return "-"


def _flat(prefix: str, v) -> list[tuple[str, str, str]]:
    if isinstance(v, dict):
        return [r for k, vv in v.items() for r in _flat(f"{prefix}.{k}" if prefix else k, vv)]
    if isinstance(v, bool) or isinstance(v, str) or v is None:
        return [(prefix, str(v), "")]
    if isinstance(v, (list, tuple)):
        return [(prefix, ", ".join(str(x) for x in v), "")]
    return [(prefix, format(v, ".6g"), _unit(prefix.split(".")[-1]))]


def formulation(summary: dict) -> dict[str, list[tuple[str, str, str]]]:
    """Sections of (option, value, unit) in force, from the canonical config of summary.json:
    the formulation options (named choices of docs/model_choices.md), the sand's constants,
    the inherent fabric and the numerics."""
    cfg = summary.get("config") or {}
    sand = cfg.get("sand") or {}
    par = dict(sand.get("parameters") or {})
    options = {k: par.pop(k) for k in ("hardening_scale", "dilatancy_form", "cap", "coordination", "p_ref_kPa")
               if k in par}
    fabric = cfg.get("fabric") or sand.get("fabric") or {}
    out = {"formulation options": _flat("", options),
           f"sand constants: {sand.get('name', '?')}": _flat("", par),
           "inherent fabric" + ("" if cfg.get("fabric") else " (the sand's)"): _flat("", fabric),
           "numerics": _flat("", cfg.get("numerics") or {})}
    return out


def figure_pngs(figs: dict, dpi: int = 100) -> dict[str, bytes]:
    """name -> PNG bytes (dpi: pixels per inch); closes the figures pyplot manages."""
    from .plot import release

    out = {}
    for name, fig in figs.items():
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=dpi)
        out[name] = buf.getvalue()
        release(fig)
    return out


CSS = """body{font-family:system-ui,sans-serif;margin:2em auto;max-width:1500px;padding:0 1em;color:#222}
h1{font-size:1.4em}h2{font-size:1.15em;margin-top:2em;border-bottom:1px solid #ccc}
table{border-collapse:collapse;font-size:.85em;margin:.5em 0}th,td{border:1px solid #ccc;padding:.2em .5em}
th{background:#f2f2f2}td.num{text-align:right;font-variant-numeric:tabular-nums}
figure{margin:1.5em 0}figure img{max-width:100%;height:auto;border:1px solid #eee}
figcaption{font-size:.9em;color:#444}.meta{font-size:.9em;color:#444}code{font-size:.95em}"""


def html_page(summary: dict, pngs: dict[str, bytes], data: dict | None = None, source: str = "") -> str:
    """The whole page as a string; images as data URIs."""
    esc = html.escape
    cfg = summary.get("config") or {}
    title = cfg.get("title") or "granlab run"
    head, rows = summary_table(summary, data)
    p = [f"<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'><title>{esc(title)}</title>"
         f"<style>{CSS}</style></head><body>",
         f"<h1>{esc(title)}</h1>",
         "<p class='meta'>config hash <code id='config-hash'>" + esc(str(summary.get("config_hash", "?")))
         + "</code> · granlab " + esc(str(summary.get("granlab_version", "?")))
         + (f" · results <code>{esc(source)}</code>" if source else "") + "</p>",
         "<p class='meta'>" + esc(summary.get("convention", "")) + "; units: "
         + esc(", ".join(f"{k} {v}" for k, v in (summary.get("units") or {}).items())) + "</p>",
         "<h2>Summary</h2><table id='summary'><thead><tr>" + "".join(f"<th>{esc(h)}</th>" for h in head)
         + "</tr></thead><tbody>"]
    for r in rows:
        p.append("<tr>" + "".join(f"<td>{esc(c)}</td>" if i < 2 else f"<td class='num'>{esc(c)}</td>"
                                  for i, c in enumerate(r)) + "</tr>")
    total = sum(t.get("run_time_s") or 0.0 for t in summary.get("tests", []))
    p.append(f"</tbody></table><p class='meta'>{len(rows)} test(s), total run time {total:.2f} s."
             + (" NRMSE: RMS of (simulation at the measured axial strains − measurement) over the common strain "
                "range, divided by the measured range of the quantity, in percent." if nrmse_keys(summary) else "")
             + "</p>")
    p.append("<h2>Figures</h2>")
    for name, png in pngs.items():
        b64 = base64.b64encode(png).decode("ascii")
        p.append(f"<figure id='fig-{esc(name)}'><img src='data:image/png;base64,{b64}' alt='{esc(name)}'>"
                 f"<figcaption><b>{esc(name)}</b>: {esc(caption(name))}</figcaption></figure>")
    p.append("<h2>Formulation options in force</h2>")
    for sec, items in formulation(summary).items():
        p.append(f"<h3>{esc(sec)}</h3><table><thead><tr><th>option</th><th>value</th><th>unit</th></tr></thead>"
                 "<tbody>" + "".join(f"<tr><td><code>{esc(k)}</code></td><td class='num'>{esc(v)}</td>"
                                     f"<td>{esc(u)}</td></tr>" for k, v, u in items) + "</tbody></table>")
    sand = (cfg.get("sand") or {}).get("source")
    if sand:
        p.append(f"<p class='meta'>sand constants from: {esc(sand)}</p>")
    p.append("<h2>References</h2><ol id='references'>"
             + "".join(f"<li>{esc(r)}</li>" for r in summary.get("references", [])) + "</ol>")
    p.append("</body></html>\n")
    return "\n".join(p)


def write_pdf(summary: dict, pngs: dict[str, bytes], path: Path, data: dict | None = None) -> None:
    """A PDF: the summary and the options on the first pages, then one figure per page."""
    import matplotlib.image as mpimg
    from matplotlib.backends.backend_pdf import PdfPages
    from matplotlib.figure import Figure

    cfg = summary.get("config") or {}
    head, rows = summary_table(summary, data)
    with PdfPages(path) as pdf:
        fig = Figure(figsize=(11.69, 8.27))
        fig.text(0.03, 0.95, cfg.get("title") or "granlab run", fontsize=13, weight="bold")
        fig.text(0.03, 0.92, f"config hash {summary.get('config_hash', '?')} · granlab "
                             f"{summary.get('granlab_version', '?')}", fontsize=8)
        ax = fig.add_axes([0.03, 0.05, 0.94, 0.84])
        ax.axis("off")
        tb = ax.table(cellText=rows, colLabels=head, loc="upper center", cellLoc="center")
        tb.auto_set_font_size(False)
        tb.set_fontsize(6)
        pdf.savefig(fig)
        lines = []
        for sec, items in formulation(summary).items():
            lines.append(f"{sec}:")
            lines += [f"    {k} = {v} {u}".rstrip() for k, v, u in items]
        lines.append("references:")
        lines += [f"    [{i + 1}] {r}" for i, r in enumerate(summary.get("references", []))]
        for start in range(0, len(lines), 70):
            fig = Figure(figsize=(8.27, 11.69))
            fig.text(0.05, 0.97, "\n".join(lines[start:start + 70]), fontsize=6.5, va="top", family="monospace",
                     wrap=True)
            pdf.savefig(fig)
        for name, png in pngs.items():
            img = mpimg.imread(io.BytesIO(png), format="png")
            h, w = img.shape[:2]
            text = f"{name}: {caption(name)}"
            top = 0.15 + 0.15 * math.ceil(len(text) / 170)  # inches for the caption: 170 characters of 8 pt a line
            fig = Figure(figsize=(11.69, 11.69 * h / w + top))
            ax = fig.add_axes([0, 0, 1, 1 - top / (11.69 * h / w + top)])
            ax.imshow(img)
            ax.axis("off")
            fig.text(0.01, 0.995, text, fontsize=8, va="top", wrap=True)
            pdf.savefig(fig)


# ------------------------------------------------------------------ the writer
def write_report(result_dir: str | Path, out: str | Path | None = None, pdf: bool = False,
                 dpi: int = 100) -> list[Path]:
    """Write report.html (and report.pdf) into out (default: result_dir). Every check and every
    figure comes before the first byte is written."""
    from .experiments import ExperimentError
    from .io import check_out_dir, publish_files, staged_output
    from .results import load_run

    result_dir = Path(result_dir)
    out = Path(out) if out is not None else result_dir
    check_out_dir(out)
    summary, data = load_run(result_dir)
    from .plot import load_experiments, programme_figures  # matplotlib: once the results are read

    try:
        exps = load_experiments(summary)
    except ExperimentError as exc:
        raise ReportError(str(exc)) from None
    pngs = figure_pngs(programme_figures(summary, data, exps), dpi=dpi)
    page = html_page(summary, pngs, data, source=str(result_dir))
    names = ["report.html"] + (["report.pdf"] if pdf else [])
    # locked, written into a staging folder and moved into place: the earlier report or the new one
    with staged_output(out, publish=publish_files) as staged:
        (staged.stage / "report.html").write_text(page, encoding="utf-8")
        if pdf:
            write_pdf(summary, pngs, staged.stage / "report.pdf", data)
    paths = [out / n for n in names]
    return paths
