"""The figure functions of granlab.plot on synthetic programmes (no model run): panels per
drainage and sense of loading, legends outside the axes, thinned markers, small multiples,
NRMSE in the legends, and the cyclic quantities (r_u at the end of each cycle, double
amplitude, cycles to liquefaction), including a measured cyclic test beside its simulation."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest

from granlab import plot as P

REPO = Path(__file__).resolve().parents[1]
SJT01 = REPO / "experiments" / "toyoura_fujian_cyclic" / "SJT-01.csv"
SAND = {"parameters": {"e_ref": 0.98, "lambda": 0.02, "xi": 0.48, "p_ref_kPa": 100.0}}


def _tx(name, drainage, direction):
    return {"name": name, "steps": [{"kind": "triaxial", "drainage": drainage, "direction": direction}]}


def _undrained(sign, p0, n=200):
    ea = sign * np.linspace(0.0, 0.08, n)
    q = sign * 3000 * np.abs(ea) ** 0.8 * p0 / 100
    p = p0 + 0.5 * np.abs(q)
    return pd.DataFrame({"step": 1, "eps_a": ea, "eps_v": 0.0, "q_kPa": q, "p_kPa": p, "e": 0.8,
                         "u_kPa": p0 - p + np.abs(q) / 3, "sigma_1_kPa": p + 2 * q / 3, "sigma_2_kPa": p - q / 3,
                         "sigma_3_kPa": p - q / 3})


def _measured(df, n=5000):
    """A dense 'measurement' near the simulation (5000 rows, as a lab logger writes them)."""
    t = np.linspace(0.0, 1.0, n)
    s = np.linspace(0.0, 1.0, len(df))
    return pd.DataFrame({c: np.interp(t, s, df[c].to_numpy(float)) * (0.9 if c == "q_kPa" else 1.0)
                         for c in ("eps_a", "q_kPa", "p_kPa", "u_kPa")})


@pytest.fixture(scope="module")
def twelve():
    """TMU-like: six undrained compression and six undrained extension tests, each measured."""
    names = [f"T{i}" for i in range(1, 13)]
    cfg_tests, data, exps, tests = [], {}, {}, []
    for i, n in enumerate(names):
        comp = i < 6
        cfg_tests.append(_tx(n, "undrained", "compression" if comp else "extension"))
        data[n] = _undrained(1 if comp else -1, 100 + 50 * (i % 6))
        exps[n] = _measured(data[n])
        tests.append({"name": n, "status": "completed", "nrmse": {"q_kPa": 0.01 * (i + 1), "p_kPa": 0.5,
                                                                  "u_kPa": 0.2}})
    summary = {"config": {"title": "twelve undrained", "tests": cfg_tests, "sand": SAND}, "tests": tests}
    figs = P.programme_figures(summary, data, exps)
    yield summary, data, exps, figs
    for f in figs.values():
        plt.close(f)


def _visible_axes(fig):
    return [a for a in fig.axes if a.get_visible()]


def _legends(fig):
    return [a.get_legend() for a in fig.axes if a.get_legend() is not None] + list(fig.legends)


def _assert_no_legend_over_axes(fig):
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    legs = _legends(fig)
    assert legs
    for leg in legs:
        lb = leg.get_window_extent(r)
        for ax in _visible_axes(fig):
            ab = ax.get_window_extent(r)
            assert not lb.overlaps(ab), (leg.get_texts()[0].get_text(), ax.get_title())


def test_thin_keeps_endpoints_in_order_and_spreads_points_along_the_curve():
    # dense at the start (as a logger at constant time steps on a curve that flattens)
    t = np.linspace(0.0, 1.0, 5000) ** 3
    x, y = t, np.sqrt(t)
    i = P.thin(x, y, 40)
    assert len(i) <= 40 and i[0] == 0 and i[-1] == len(x) - 1
    assert np.all(np.diff(i) > 0)
    seg = np.hypot(np.diff(x[i]), np.diff(y[i]))
    assert seg.max() < 2.5 * np.median(seg)  # evenly spread as drawn, not in time
    # with the panel's extent: a short curve gets few markers, a long one at most n
    assert len(P.thin(x[:100], y[:100], 40, ranges=(1.0, 1.0))) < 10
    assert len(P.thin(x, y, 40, ranges=(1.0, 1.0))) == 40
    assert list(P.thin([0, 1, 2], [0, 1, np.nan], 40)) == [0, 1]


def test_twelve_tests_get_separate_panels_and_legends_outside(twelve):
    summary, data, exps, figs = twelve
    for name in ("q_eps_a", "q_p", "u_eps_a", "e_logp"):
        fig = figs[name]
        axes = _visible_axes(fig)
        assert [a.get_title() for a in axes] == ["undrained triaxial compression", "undrained triaxial extension"]
        for a, want in zip(axes, (["T1", "T2", "T3", "T4", "T5", "T6"], ["T7", "T8", "T9", "T10", "T11", "T12"])):
            sims = [ln.get_label() for ln in a.get_lines() if ln.get_linestyle() == "-"]
            assert sims == want
            meas = [ln for ln in a.get_lines() if ln.get_label().endswith("(measured)")]
            assert len(meas) == (0 if name == "e_logp" else 6)  # the 'measurements' have no e
            for mk in meas:
                ln = [s for s in a.get_lines() if s.get_label() == mk.get_label().split(" ")[0]][0]
                assert mk.get_color() == ln.get_color() and mk.get_zorder() > ln.get_zorder()
                assert 2 <= len(mk.get_xdata()) <= P.MAX_MARKERS
            # every axis has its unit
            assert a.get_xlabel().endswith("]") or a.get_xlabel().endswith("(log scale)")
            assert a.get_ylabel().endswith("]")
        _assert_no_legend_over_axes(fig)
    # no drained panels where every test is undrained
    assert "eps_v_eps_a" not in figs and "paper_layout" not in figs
    # the NRMSE of each test in its legend entry
    texts = [t.get_text() for a in figs["q_eps_a"].axes if a.get_legend() for t in a.get_legend().get_texts()]
    for i in range(12):
        pct = f"{i + 1}.0" if i + 1 < 10 else f"{i + 1}"  # NRMSE 0.01 (i + 1), in percent
        assert f"T{i + 1} (q {pct} %)" in texts, texts


def test_per_test_small_multiples_share_axes_within_a_group(twelve):
    summary, data, exps, figs = twelve
    fig = figs["q_p_per_test"]
    axes = _visible_axes(fig)
    assert len(axes) == 12
    assert [a.get_title().split("\n")[0] for a in axes] == [f"T{i}" for i in range(1, 13)]
    assert axes[0].get_title() == "T1\nNRMSE q 1.0 %, p' 50 %"
    # shared within a group (compression: T1-6, extension: T7-12), not across
    assert axes[0].get_ylim() == axes[5].get_ylim() and axes[6].get_ylim() == axes[11].get_ylim()
    assert axes[0].get_ylim() != axes[6].get_ylim()
    for a, n in zip(axes, data):
        ln = [s for s in a.get_lines() if s.get_label() == n][0]
        assert np.allclose(ln.get_xdata(), data[n]["p_kPa"]) and np.allclose(ln.get_ydata(), data[n]["q_kPa"])
    _assert_no_legend_over_axes(fig)


def test_twenty_five_tests_become_small_multiples():
    tests, data = [], {}
    for i in range(25):
        n = f"D{i + 1}"
        ea = np.linspace(0, 0.2, 50)
        data[n] = pd.DataFrame({"eps_a": ea, "eps_v": -0.1 * ea, "q_kPa": 500 * (1 - np.exp(-40 * ea)) + i,
                                "p_kPa": 100 + 170 * (1 - np.exp(-40 * ea)), "e": 0.8 + 0.1 * ea})
        tests.append(_tx(n, "drained", "compression"))
    summary = {"config": {"title": "25", "tests": tests}, "tests": [{"name": t["name"]} for t in tests]}
    figs = P.programme_figures(summary, data, {})
    try:
        axes = _visible_axes(figs["q_eps_a"])
        assert len(axes) == 25 and all(a.get_ylim() == axes[0].get_ylim() for a in axes)
        for a, n in zip(axes, data):
            assert a.get_title() == n
            assert np.allclose(a.get_lines()[0].get_ydata(), data[n]["q_kPa"])
        _assert_no_legend_over_axes(figs["q_eps_a"])
        _assert_no_legend_over_axes(figs["paper_layout"])  # overlay, legend outside the axes
        assert "q_eps_a_per_test" not in figs  # no measurements: nothing to set beside
    finally:
        for f in figs.values():
            plt.close(f)


# ------------------------------------------------------------------ cyclic
def _sine_test(n_cycles=6.0, amp=20.0, rows_per_cycle=40):
    """q = A sin(2 pi N) (continuous N), u rising linearly with N: r_u(N) = 0.1 N exactly."""
    N = np.linspace(0.0, n_cycles, int(n_cycles * rows_per_cycle) + 1)
    q = amp * np.sin(2 * np.pi * N)
    # a piecewise-linear (triangle) load keeps cumulative |dq| / 4A exactly equal to N
    q = amp * (2 / np.pi) * np.arcsin(np.sin(2 * np.pi * N))
    u = 10.0 * N  # sigma'_r0 = 100 kPa
    sr = 100.0 - u
    ea = 1e-4 * np.sin(2 * np.pi * N) * np.exp(N / 3)  # amplitude grows, DA < 5 % by N = 12
    return N, pd.DataFrame({"step": 1, "eps_a": ea, "q_kPa": q, "p_kPa": sr + 2 * q / 3, "u_kPa": u,
                            "sigma_1_kPa": sr + q, "sigma_2_kPa": sr, "sigma_3_kPa": sr, "cycle": 1})


def test_cycle_count_and_end_of_cycle_ru_of_a_triangle_load():
    N, df = _sine_test()
    step = {"kind": "cyclic_triaxial", "control": "stress", "amplitude_q_kPa": 20.0, "_index": 0}
    n = P.cycle_count(df, step)
    assert np.allclose(n, N, atol=1e-9)
    ru = P.ru_of(df)
    assert np.allclose(ru, 0.1 * N)
    k, r = P.at_cycle_ends(n, ru)
    assert list(k) == [1, 2, 3, 4, 5, 6] and np.allclose(r, 0.1 * k)
    k, da = P.double_amplitude(n, df["eps_a"])
    want = [np.ptp(df["eps_a"][(N >= kk - 1) & (N <= kk)]) for kk in k]
    assert np.allclose(da, want) and np.all(np.diff(da) > 0)


def test_cycles_to_liquefaction_names_the_criterion_met_first():
    N = np.linspace(0, 20, 2001)
    ru = 0.05 * N  # reaches 0.95 at N = 19
    ea = 1e-3 * np.sin(2 * np.pi * N)
    assert P.cycles_to_liquefaction(N, ru, ea) == pytest.approx((19.0, "r_u ≥ 0.95"))
    ea2 = 0.001 * np.exp(0.25 * N) * np.sin(2 * np.pi * N)  # DA = 2 * 0.001 e^(N/4) ~ 5 % near N = 13
    nl, crit = P.cycles_to_liquefaction(N, ru, ea2)
    assert crit == "ε_a,DA ≥ 5 %" and 12.0 < nl < 14.5
    da = P.running_double_amplitude(N, ea2)
    assert da[np.searchsorted(N, nl)] >= 0.05 > da[np.searchsorted(N, nl) - 2]
    assert P.cycles_to_liquefaction(N, 0.01 * N, ea) == (None, "")


def _cyclic_programme():
    """A 12-cycle undrained stress-controlled test as granlab run writes it (its summary and
    rows) and the measured SJT-01 cycles."""
    N, df = _sine_test(n_cycles=12.0)
    step = {"kind": "cyclic_triaxial", "drainage": "undrained", "control": "stress", "amplitude_q_kPa": 20.0}
    summary = {"config": {"title": "cyc", "tests": [{"name": "c", "steps": [step]}]},
               "tests": [{"name": "c", "status": "completed"}]}
    return N, df, summary, pd.read_csv(SJT01)


def test_cyclic_figures_mark_nl_and_set_the_measured_test_beside():
    N, df, summary, meas = _cyclic_programme()
    figs = P.programme_figures(summary, {"c": df}, {"c": meas})
    try:
        assert {"cyclic_ru_N", "cyclic_eps_da_N", "cyclic_q_p", "cyclic_q_eps_a", "cyclic_overview"} <= set(figs)
        ax = figs["cyclic_ru_N"].axes[0]
        ln = [x for x in ax.get_lines() if x.get_label() == "c"][0]
        assert np.allclose(ln.get_xdata(), np.arange(1, 13)) and np.allclose(ln.get_ydata(), 0.1 * np.arange(1, 13))
        # the measurement: its own continuous cycle count, r_u at N = 1, 2, ...
        mk = [x for x in ax.get_lines() if x.get_label() == "c (measured)"][0]
        k = np.arange(1, int(meas["cycle"].max()) + 1)
        assert np.allclose(mk.get_xdata(), k)
        assert np.allclose(mk.get_ydata(), np.interp(k, meas["cycle"], meas["ru"]))
        # N_L marked with its criterion: r_u = 0.1 N reaches 0.95 at N = 9.5
        texts = [t.get_text() for t in ax.get_legend().get_texts()]
        assert "c: N_L = 9.5 (r_u ≥ 0.95)" in texts, texts
        assert any(t.startswith("c measured: N_L = ") for t in texts)
        assert "N_L: first of r_u ≥ 0.95 or ε_a,DA ≥ 5 %" in ax.get_title()
        _assert_no_legend_over_axes(figs["cyclic_ru_N"])
        # q-p path: simulation and the measured test in the panel beside it, same data as the CSVs
        fig = figs["cyclic_q_p"]
        a, b = _visible_axes(fig)
        assert a.get_title() == "c: simulation" and b.get_title() == "c: measured"
        assert np.allclose(a.get_lines()[0].get_xdata(), df["p_kPa"])
        assert np.allclose(b.get_lines()[0].get_xdata(), meas["p_kPa"])
        assert np.allclose(b.get_lines()[0].get_ydata(), meas["q_kPa"])
        da_ax = figs["cyclic_eps_da_N"].axes[0]
        da = [x for x in da_ax.get_lines() if x.get_label() == "c"][0]
        assert "[%]" in da_ax.get_ylabel()
        assert np.allclose(da.get_ydata(), 100 * P.double_amplitude(N, df["eps_a"])[1])
    finally:
        for f in figs.values():
            plt.close(f)



def test_cyclic_figures_draw_a_measured_file_of_no_test():
    """granlab plot --experiments with a cyclic file that belongs to no test: its r_u at the
    end of each of its own cycles are markers in the r_u-N figure (r_u read at N = 1, 2, ...)."""
    N, df, summary, meas = _cyclic_programme()
    figs = P.programme_figures(summary, {"c": df}, {"SJT-01": meas})
    ax = figs["cyclic_ru_N"].axes[0]
    mk = [x for x in ax.get_lines() if x.get_label() == "SJT-01 (measured)"][0]
    k = np.arange(1, int(meas["cycle"].max()) + 1)
    assert np.allclose(mk.get_xdata(), k)
    assert np.allclose(mk.get_ydata(), np.interp(k, meas["cycle"], meas["ru"]))
    assert "SJT-01 (measured)" in [t.get_text() for t in ax.get_legend().get_texts()]

def test_figures_leave_the_users_backend_alone(tmp_path):
    """In a fresh interpreter whose user chose the SVG backend: importing the figure modules,
    drawing a cyclic programme and a fabric figure and saving them as PNG keeps that backend,
    and pyplot is never imported (the figures are written by the PNG writer, not by a backend)."""
    import subprocess
    import sys

    code = f"""
import sys, matplotlib
matplotlib.use("svg")
import numpy as np, pandas as pd
from pathlib import Path
from granlab import plot, plot_fabric, report
N = np.linspace(0.0, 2.0, 81)
df = pd.DataFrame({{"step": 1, "eps_a": 0.01 * np.sin(2 * np.pi * N), "q_kPa": 30 * np.sin(2 * np.pi * N),
                    "p_kPa": 100 - 20 * N, "u_kPa": 20 * N, "sigma_2_kPa": 80 - 20 * N, "sigma_3_kPa": 80 - 20 * N}})
summary = {{"config": {{"title": "t", "tests": [{{"name": "c", "steps": [{{"kind": "cyclic_triaxial"}}]}}]}},
            "tests": [{{"name": "c"}}]}}
figs = plot.programme_figures(summary, {{"c": df}}, {{}})
figs["anisotropy"] = plot_fabric.anisotropy_figure({{"c": df.assign(a_n=0.1, a_t=0.1, a_c=0.1, qp=0.5, qp_sff=0.5,
    sliding_fraction=0.1, strong_fraction=0.4, psi=0.0, phi_K=1.0)}}, "t")
paths = plot.save(figs, Path(sys.argv[1]))
print(matplotlib.get_backend(), "matplotlib.pyplot" in sys.modules, len(paths))
"""
    out = subprocess.run([sys.executable, "-c", code, str(tmp_path)], capture_output=True, text=True,
                         cwd=Path(__file__).resolve().parents[1], timeout=300)
    assert out.returncode == 0, out.stderr
    backend, pyplot_loaded, n = out.stdout.split()
    assert backend == "svg"
    assert pyplot_loaded == "False"
    assert int(n) >= 5 and all((tmp_path / f"{k}.png").stat().st_size > 1000
                               for k in ("cyclic_ru_N", "cyclic_q_p", "anisotropy"))
