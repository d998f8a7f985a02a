"""benchmarks/peer_opensees_cyclic.py: the peer's cycles are counted as granlab counts them, and without
openseespy the script says so and exits 0 (docs/cyclic.md, "Against OpenSees")."""

from __future__ import annotations

import importlib.util
import math
import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "benchmarks"))
import peer_opensees_cyclic as P  # noqa: E402

from granlab import config as C  # noqa: E402
from granlab.driver.steps import kind_of  # noqa: E402

HAS_OPENSEES = importlib.util.find_spec("openseespylinux") is not None


def test_without_openseespy_the_script_says_so_and_exits_0(monkeypatch, capsys):
    monkeypatch.setattr(P, "load_opensees", lambda: None)
    assert P.main([]) == 0
    assert "openseespy is not installed" in capsys.readouterr().out


@pytest.mark.skipif(not HAS_OPENSEES, reason="openseespy is not installed (pip install 'granlab[peers]')")
def test_the_peers_N_is_granlabs_count_of_its_q():
    """SJT-18 (static shear 18 kPa drained first, then cycles of +-30 kPa, extension first), 1.25 cycles at 40
    steps per cycle: granlab's count of N from q (``CyclicTriaxial._phase``, the sinusoidal command's phase in
    each leg, docs/cyclic.md section 2) applied to the q the peer's element carries gives the script's N to
    0.01 cycle (the peaks' ill-conditioning), and the reversals fall at q_s -+ q_cyc.  It fails where the
    load's phase, sign or period is off (a command that starts before the cycling's time 0 is off by its
    lead; compression first puts q above q_s in the first quarter; N as reversals / 2 is off by up to 1/4)."""
    ops = P.load_opensees()
    s = P.setups(["SJT-18"])[0]
    r = P.opensees_cyclic(ops, s, steps=40, cap=1.25)
    assert r.stop.startswith("cap"), r.stop
    cfg = C.load_config(P.CONFIG)
    step = next(t for t in cfg.tests if t.name == "SJT-18").steps[-1]
    kind = kind_of(step, cfg.numerics)
    N, q = np.asarray(r.N), np.asarray(r.q)
    assert abs(q[0] - 18.0) < 0.5  # the static shear was applied
    legs = np.floor(2 * N + 0.5 - 1e-9).astype(int)  # reversals done: at N = 1/4, 3/4, ...
    n0 = kind._phase(q[0], 0, s.first)  # granlab's N is the phase less its value at the step's start
    n_granlab = np.array([kind._phase(qi, L, s.first * (-1) ** L) for qi, L in zip(q, legs)]) - n0
    assert np.max(np.abs(n_granlab - N)) < 0.01
    assert q[np.argmin(np.abs(N - 0.25))] == pytest.approx(18.0 - 30.0, abs=0.5)
    assert q[np.argmin(np.abs(N - 0.75))] == pytest.approx(18.0 + 30.0, abs=0.5)
    assert math.isclose(N[-1], 1.25)
