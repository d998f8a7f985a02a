"""Issue 33's cliff pair: the default-law Toyoura sand, p'0 = 150 kPa, undrained triaxial
compression of e0 = 0.810 and 0.815 (docs/undrained_cliff.md, experiments/undrained_cliff.py).

Today both paths dive to p' of about 1 kPa by eps_a = 0.03 %; 0.810 turns at 1.28 kPa and dilates
to q(5 %) = 2017 kPa, 0.815 falls below the 1 kPa liquefaction threshold (0.99 kPa) and stops at
q = 0.6 kPa.  The first test is what the mended model must do (it fails today by a factor of about
3400, so it is marked xfail strict and flips when the model is mended); the second pins the
diagnosis, which stays true of a mended model: the status follows the lowest p' against the
threshold, and the two paths are neighbours of one continuous family.
"""

from pathlib import Path

import numpy as np
import pytest

from granlab import config as C
from granlab.driver import run_test

SAND = Path(__file__).resolve().parent.parent / "configs" / "sands" / "toyoura_calibrated_m_kr_over_fn_reversal.yaml"
PAIR = (0.810, 0.815)


def _run_pair(tmp_path, threshold_kPa=None):
    """The pair to eps_a = 5 % (bazant_oh_37): [(status, q at 5 % or its last value [kPa], lowest p' [kPa])]."""
    num = "  rule: bazant_oh_37\n" + (f"  liquefaction_p_kPa: {threshold_kPa}\n" if threshold_kPa else "")
    tests = "".join(
        f"  - name: e{e0}\n    initial: {{p_kPa: 150, e0: {e0}}}\n    steps:\n"
        "      - {kind: triaxial, drainage: undrained, direction: compression,"
        " until: {eps_a: 0.05, liquefaction: true}}\n" for e0 in PAIR)
    path = tmp_path / f"cliff_{threshold_kPa}.yaml"
    path.write_text(f"title: cliff pair\nsand: {SAND}\nnumerics:\n{num}tests:\n{tests}")
    cfg = C.load_config(path)
    out = []
    for t in cfg.tests:
        r = run_test(cfg, t)
        ea, q = r.column("eps_a"), r.column("q_kPa")
        q5 = float(np.interp(0.05, ea, q)) if ea[-1] >= 0.05 - 1e-12 else float(q[-1])
        out.append((r.status, q5, float(r.column("p_kPa").min())))
    return out


@pytest.mark.xfail(strict=True, reason="the cliff: issue 33")
def test_cliff_pair_q_at_5_percent_within_a_factor_of_2(tmp_path):
    """Neighbouring densities dense of critical (e_c(150 kPa) = 0.880) give neighbouring
    strengths: q at eps_a = 5 % of e0 = 0.810 and 0.815 within a factor of 2 (issue 33, "No cliff")."""
    (_, qa, _), (_, qb, _) = _run_pair(tmp_path)
    assert max(qa, qb) / min(qa, qb) <= 2.0


def test_cliff_is_the_liquefaction_threshold_across_one_continuous_family(tmp_path):
    """Each test is liquefied exactly where its lowest p' falls below numerics.liquefaction_p_kPa
    (1 kPa), the pair's lowest p' differ by less than a factor of 1.5, and with the threshold
    lowered to 0.001 kPa both reach eps_a = 5 % with q within 20 % of each other: the jump of q(5 %)
    between them is the threshold cutting a continuous family of paths, not a second branch of
    the model's response nor a path without a quasi-static continuation."""
    default = _run_pair(tmp_path)
    for status, _, p_min in default:
        assert (status == "liquefied") == (p_min < 1.0)
    (_, _, pa), (_, _, pb) = default
    assert max(pa, pb) / min(pa, pb) < 1.5
    low = _run_pair(tmp_path, threshold_kPa=0.001)
    assert [s for s, _, _ in low] == ["completed", "completed"]
    (_, qa, _), (_, qb, _) = low
    assert max(qa, qb) / min(qa, qb) < 1.2
