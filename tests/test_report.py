"""granlab report: one self-contained HTML page per run (and a PDF on request), checked in a real
browser (headless Chromium, skipped where none is installed), and its bad-input handling."""

from __future__ import annotations

import base64
import json
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from granlab.cli import app

REPO = Path(__file__).resolve().parents[1]
TMD2 = REPO / "experiments" / "karlsruhe_fine_sand" / "TMD2.csv"
PNG = b"\x89PNG\r\n\x1a\n"
CHROMIUM = next((shutil.which(b) for b in ("chromium", "chromium-browser", "google-chrome") if shutil.which(b)),
                None)


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    """A small real run: a drained test against TMD2 and an undrained one."""
    base = tmp_path_factory.mktemp("report")
    cfg = base / "small.yaml"
    cfg.write_text(yaml.safe_dump({
        "title": "small programme <for the report>",
        "sand": "hostun",
        "numerics": {"rule": "bazant_oh_21", "d_eps": 0.002},
        "tests": [
            {"name": "drained_tc", "initial": {"p_kPa": 100, "e0": 0.8},
             "steps": [{"kind": "triaxial", "drainage": "drained", "until": {"eps_a": 0.01}}],
             "experiment": {"path": str(TMD2)}},
            {"name": "undrained_te", "initial": {"p_kPa": 100, "e0": 0.8},
             "steps": [{"kind": "triaxial", "drainage": "undrained", "direction": "extension",
                        "until": {"eps_a": -0.005}}]},
        ]}, sort_keys=False))
    out = base / "out"
    r = CliRunner().invoke(app, ["run", str(cfg), "--out", str(out)])
    assert r.exit_code == 0, r.output
    return out


@pytest.fixture(scope="module")
def report(run_dir, tmp_path_factory):
    dest = tmp_path_factory.mktemp("page")
    r = CliRunner().invoke(app, ["report", str(run_dir), "--out", str(dest / "rep"), "--pdf"])
    assert r.exit_code == 0, r.output
    return dest / "rep"


def _images(page: str) -> list[bytes]:
    return [base64.b64decode(m) for m in re.findall(r"<img src='data:image/png;base64,([A-Za-z0-9+/=]+)'", page)]


def test_report_holds_title_hash_table_figures_options_and_references(run_dir, report):
    import matplotlib.pyplot as plt

    from granlab.plot import load_experiments, load_results, programme_figures

    page = (report / "report.html").read_text(encoding="utf-8")
    summary = json.loads((run_dir / "summary.json").read_text())
    assert "<h1>small programme &lt;for the report&gt;</h1>" in page  # the title, escaped
    assert f"<code id='config-hash'>{summary['config_hash']}</code>" in page
    # the summary table: units in the headers, the NRMSE of q in percent, status and run time
    head = re.search(r"<table id='summary'><thead><tr>(.*?)</tr>", page).group(1)
    cols = re.findall(r"<th>(.*?)</th>", head)
    assert cols[:2] == ["test", "status"]
    assert all(c in ("test", "status") or c.endswith("]") for c in cols), cols
    assert "NRMSE q [%]" in cols and "run time [s]" in cols
    row = re.search(r"<tr><td>drained_tc</td>(.*?)</tr>", page).group(1)
    cells = re.findall(r"<td[^>]*>(.*?)</td>", row)
    assert cells[0] == "completed"
    assert cells[cols.index("NRMSE q [%]") - 1] == f"{100 * summary['tests'][0]['nrmse']['q_kPa']:.1f}"
    assert cells[cols.index("run time [s]") - 1] == f"{summary['tests'][0]['run_time_s']:.2f}"
    # every figure of granlab plot, embedded: the page stands alone
    summary_, data = load_results(run_dir)
    figs = programme_figures(summary_, data, load_experiments(summary_))
    names = list(figs)
    for f in figs.values():
        plt.close(f)
    imgs = _images(page)
    assert len(imgs) == len(names) == page.count("<img ") and all(b[:8] == PNG for b in imgs)
    assert [f"fig-{n}" for n in names] == re.findall(r"<figure id='(fig-[^']+)'>", page)
    assert not re.findall(r"(?:src|href)=['\"](?!data:)", page)  # nothing fetched from elsewhere
    # the references and the formulation options in force (from summary.json)
    for ref in summary["references"]:
        assert ref.replace("&", "&amp;").replace("'", "&#x27;") in page
    par = summary["config"]["sand"]["parameters"]
    assert f"<code>hardening_scale</code></td><td class='num'>{par['hardening_scale']}</td>" in page
    assert f"<code>dilatancy_form</code></td><td class='num'>{par['dilatancy_form']}</td>" in page
    assert "<code>kn0_N_per_mm</code></td><td class='num'>417</td><td>N/mm</td>" in page
    assert f"<code>rule</code></td><td class='num'>{summary['config']['numerics']['rule']}</td>" in page
    # the PDF: summary, options, and a page per figure
    pdf = (report / "report.pdf").read_bytes()
    assert pdf[:5] == b"%PDF-" and pdf.count(b"/Type /Page\n") + pdf.count(b"/Type /Page ") >= len(names) + 2


def test_report_default_out_is_the_result_folder(run_dir):
    r = CliRunner().invoke(app, ["report", str(run_dir)])
    assert r.exit_code == 0, r.output
    assert r.output.strip() == str(run_dir / "report.html")
    assert (run_dir / "report.html").stat().st_size > 10_000
    (run_dir / "report.html").unlink()


def test_report_bad_input_one_line_exit_2_nothing_written(run_dir, tmp_path):
    runner = CliRunner()
    empty = tmp_path / "empty"
    empty.mkdir()
    r = runner.invoke(app, ["report", str(empty)])
    assert r.exit_code == 2
    assert len(r.output.strip().splitlines()) == 1 and "no summary.json" in r.output
    assert list(empty.iterdir()) == []
    # an --out that cannot be created (under a file)
    blocker = tmp_path / "a_file"
    blocker.write_text("x")
    before = sorted(p.name for p in run_dir.iterdir())
    r = runner.invoke(app, ["report", str(run_dir), "--out", str(blocker / "sub")])
    assert r.exit_code == 2
    line = r.output.strip()
    assert len(line.splitlines()) == 1 and line.startswith("--out: ") and "no folder can be made under it; allowed:" in line
    assert sorted(p.name for p in run_dir.iterdir()) == before and blocker.read_text() == "x"
    # a summary.json that is not one
    bad = tmp_path / "bad"
    bad.mkdir()
    (bad / "summary.json").write_text("{not json")
    r = runner.invoke(app, ["report", str(bad)])
    assert r.exit_code == 2 and len(r.output.strip().splitlines()) == 1 and "summary.json" in r.output
    assert sorted(p.name for p in bad.iterdir()) == ["summary.json"]


PROBE = ("<script>window.addEventListener('load', function () {"
         "var r = []; document.querySelectorAll('img').forEach(function (i) {"
         "r.push(i.complete && i.naturalWidth > 0 ? i.naturalWidth : 0); });"
         "var p = document.createElement('pre'); p.id = 'img-probe'; p.textContent = JSON.stringify(r);"
         "document.body.appendChild(p); });</script>")


def _chromium(tmp_path, *args):
    cmd = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
           "--disable-background-networking", "--disable-component-update", "--disable-sync",
           "--disable-dev-shm-usage", f"--user-data-dir={tmp_path / 'profile'}", *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=180)


@pytest.mark.skipif(CHROMIUM is None, reason="no headless Chromium installed (Debian package chromium)")
def test_report_renders_in_headless_chromium_with_every_image_loaded(report, tmp_path):
    import matplotlib.image as mpimg

    page = (report / "report.html").read_text(encoding="utf-8")
    n_img = page.count("<img ")
    assert n_img >= 5
    # the page as written, plus a probe that writes each image's natural width into the DOM
    probe = tmp_path / "probe.html"
    probe.write_text(page.replace("</body>", PROBE + "</body>"), encoding="utf-8")
    r = _chromium(tmp_path, "--virtual-time-budget=10000", "--dump-dom", probe.as_uri())
    assert r.returncode == 0, r.stderr[-2000:]
    m = re.search(r'<pre id="img-probe">(\[.*?\])</pre>', r.stdout)
    assert m, r.stdout[-2000:]
    widths = json.loads(m.group(1))
    assert len(widths) == n_img and all(w > 0 for w in widths), widths
    # the widths are those of the embedded PNGs (decoded by the browser, not placeholders)
    want = [int.from_bytes(b[16:20], "big") for b in _images(page)]
    assert widths == want
    # a screenshot of the report itself: written, and not a blank page
    shot = tmp_path / "report.png"
    r = _chromium(tmp_path, "--window-size=1400,3000", f"--screenshot={shot}", (report / "report.html").as_uri())
    assert r.returncode == 0 and shot.is_file(), r.stderr[-2000:]
    img = mpimg.imread(shot)
    assert img.shape[0] == 3000 and img.shape[1] == 1400
    assert float(np.std(img[..., :3])) > 0.05  # text, tables and figures, not a uniform page
