"""N_L, the number of cycles to the onset of liquefaction of a stress-controlled cyclic test, from a
measured record or from the rows of a run: one function (:func:`onset`) for both (docs/cyclic.md).

N counts the cycles from the start of cycling, fractional, as the laboratory's sinusoidal command counts
them: 1/4 at the first peak, 3/4 at the second, 1 back at the static shear.  A measurement's N is its
``cycle`` column (restarted where the counter restarts: the rows before a restart are a hold before
cycling, left out); a run's is its ``N`` column (``driver.steps.CyclicTriaxial``).

The onset is the first row at which one criterion is met (the thresholds of the step's ``onset``):
- ``ru``: the excess pore pressure ratio du / p'0 (a measurement's ``ru`` column as published, else
  its u_kPa over its first p'; a run's u_kPa - u_kPa at the start, over p' at the start);
- ``DA``: the double amplitude of eps_a, max - min over the last cycle (the rows with N >= N_i - 1);
- ``SA``: the single amplitude |eps_a - eps_a at the start|;
and, where none of these is met, the flow instability: the first row where q falls under stress control,
its magnitude about the static shear decreasing while eps_a advances (a measurement: by at least
FLOW_EPS_MEASURED in one sample, above the noise of its strain).  None where none is met.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from .errors import GranlabError

DEFAULTS = {"ru": 0.95, "eps_a_da": 0.05, "eps_a_sa": 0.05}  # config.Onset's defaults
LABELS = {"ru": "ru>={:g}", "eps_a_da": "DA>={:g}%", "eps_a_sa": "SA>={:g}%"}
FLOW = "flow instability"
FLOW_EPS_MEASURED = 5e-4  # a measured sample's eps_a advances by at least this (0.05 %) at the flow instability
FLOW_EPS_RUN = 0.0  # ... a run's increment, by any amount
FLOW_Q_TOL = 1e-6  # q falls by more than this [kPa] (round-off)


@dataclass
class Onset:
    """N_L and the criterion that gave it (None, None: not reached), the N of the flow instability (None:
    none), N at the end of the record or step."""

    N_L: float | None
    criterion: str | None
    N_flow: float | None
    N_end: float

    def as_dict(self, suffix: str = "") -> dict:
        """The summary entries: N_L, N_L_criterion, N_flow, N_end (each name + suffix)."""
        d = asdict(self)
        return {("N_L_criterion" if k == "criterion" else k) + suffix: v for k, v in d.items()}


def label(key: str, threshold: float) -> str:
    """'ru>=0.95', 'DA>=5%', 'SA>=5%' for a criterion."""
    return LABELS[key].format(threshold * (1 if key == "ru" else 100))


def double_amplitude(N: np.ndarray, eps_a: np.ndarray) -> np.ndarray:
    """max - min of eps_a over the last cycle at each row: the rows j <= i with N_j >= N_i - 1 (N non-decreasing)."""
    j0 = np.searchsorted(N, N - 1.0, side="left")
    return np.array([np.ptp(eps_a[j:i + 1]) for i, j in enumerate(j0)])


def flow_instability(N, q, eps_a, q_static: float, eps_tol: float) -> float | None:
    """N of the first row where |q - q_static| falls by more than FLOW_Q_TOL while eps_a advances on the
    side of q (by more than eps_tol), else None."""
    side = np.sign(q[:-1] - q_static)
    dq, de = np.diff(q) * side, np.diff(eps_a) * side
    hit = np.flatnonzero((dq < -FLOW_Q_TOL) & (de > eps_tol))
    return float(N[hit[0] + 1]) if hit.size else None


def onset(N, eps_a, q, ru, q_static: float, thresholds: dict | None = None, eps_tol: float = FLOW_EPS_RUN) -> Onset:
    """The onset of liquefaction of one record from the start of cycling (arrays, row 0 the start; ru None
    where there is no pore pressure)."""
    th = DEFAULTS if thresholds is None else thresholds
    N, eps_a, q = (np.asarray(x, float) for x in (N, eps_a, q))
    measures = {"ru": None if ru is None else np.asarray(ru, float),
                "eps_a_da": double_amplitude(N, eps_a), "eps_a_sa": np.abs(eps_a - eps_a[0])}
    best = None
    for key, v in measures.items():
        t = th.get(key)
        if t is None or v is None:
            continue
        hit = np.flatnonzero(v >= t)
        if hit.size and (best is None or hit[0] < best[0]):
            best = (int(hit[0]), label(key, t))
    n_flow = flow_instability(N, q, eps_a, q_static, eps_tol)
    if best is not None:
        n_l, crit = float(N[best[0]]), best[1]
    else:
        n_l, crit = (n_flow, FLOW) if n_flow is not None else (None, None)
    return Onset(n_l, crit, n_flow, float(N[-1]))


def cycling_start(cycle: np.ndarray) -> int:
    """The first row of cycling of a measurement: after the last restart of its cycle counter, else 0."""
    back = np.flatnonzero(np.diff(cycle) < 0)
    return int(back[-1] + 1) if back.size else 0


def measured_cycling(df) -> dict:
    """The cycling of a measured record (a DataFrame of eps_a, q_kPa, cycle and ru or u_kPa, p_kPa) from its
    first row of cycling: arrays N (its cycle column), eps_a, q_kPa and ru (None without pore pressure)."""
    i0 = cycling_start(df["cycle"].to_numpy(float))
    d = df.iloc[i0:]
    if "ru" in d:
        ru = d["ru"].to_numpy(float)
    elif "u_kPa" in d and "p_kPa" in d:
        ru = d["u_kPa"].to_numpy(float) / float(d["p_kPa"].iloc[0])
    else:
        ru = None
    return dict(N=d["cycle"].to_numpy(float), eps_a=d["eps_a"].to_numpy(float), q_kPa=d["q_kPa"].to_numpy(float),
                ru=ru)


def measured_onset(df, q_static: float, thresholds: dict | None = None) -> Onset:
    """The onset of a measured record (a DataFrame of eps_a, q_kPa, cycle and ru or u_kPa, p_kPa)."""
    c = measured_cycling(df)
    return onset(c["N"], c["eps_a"], c["q_kPa"], c["ru"], q_static, thresholds, FLOW_EPS_MEASURED)


def read_measured_onset(path: str | Path, q_static: float, thresholds: dict | None = None) -> Onset:
    """The onset of a granlab-convention experiment CSV (and its mapping's defaults)."""
    from .experiments import load_experiment

    df, _ = load_experiment(path)
    return measured_onset(df, q_static, thresholds)


def onset_spec(cfg, test) -> dict | None:
    """What the onset of a test needs besides its rows (``Result.meta['onset']``): the step number of its
    first cyclic step with an ``onset`` block, its static shear [kPa], thresholds, and the measurement's
    path; None where the test has no such step."""
    for j, s in enumerate(test.steps):
        if getattr(s, "onset", None) is not None:
            exp = cfg.experiment_path(test)
            return dict(step=j + 1, q_static_kPa=s.q_static_kPa, thresholds=s.onset.model_dump(),
                        experiment=None if exp is None else str(exp))
    return None


def run_cycling(rows: list[dict], spec: dict) -> dict | None:
    """The cycling of a run from its rows (with the N column) and its ``onset_spec``, from the state its step
    started at: arrays N, eps_a, q_kPa and ru (None without pore pressure); None without rows of the step."""
    k = spec["step"]
    idx = [i for i, r in enumerate(rows) if r["step"] == k]
    if not idx:
        return None
    sel = rows[idx[0] - 1:idx[-1] + 1]  # from the state the step started at
    col = {c: np.array([r.get(c, np.nan) for r in sel], float) for c in ("N", "eps_a", "q_kPa", "p_kPa", "u_kPa")}
    sel0 = sel[0]
    ru = None if "u_kPa" not in sel0 else (col["u_kPa"] - col["u_kPa"][0]) / col["p_kPa"][0]
    col["N"][0] = 0.0  # the row before the step: N = 0 (an earlier cyclic step's N otherwise)
    return dict(N=col["N"], eps_a=col["eps_a"], q_kPa=col["q_kPa"], ru=ru)


def run_onset(rows: list[dict], spec: dict) -> Onset | None:
    """The onset of a run from its rows (with the N column) and its ``onset_spec``; None without rows of the step."""
    c = run_cycling(rows, spec)
    if c is None:
        return None
    return onset(c["N"], c["eps_a"], c["q_kPa"], c["ru"], spec["q_static_kPa"], spec["thresholds"])


def summary(res) -> dict:
    """The summary.json entries of a run's onset and, where the test names a measurement, of its
    measurement's (suffix _measured); {} where the test has no onset block."""
    spec = res.meta.get("onset")
    if not spec or len(res.rows) < 2:
        return {}
    got = run_onset(res.rows, spec)
    out = {} if got is None else got.as_dict()
    if spec.get("experiment"):
        try:
            out |= read_measured_onset(spec["experiment"], spec["q_static_kPa"], spec["thresholds"]).as_dict("_measured")
        except (GranlabError, OSError, KeyError) as exc:  # a measurement that cannot be read is said, not raised
            out["N_L_measured_error"] = str(exc)
    return out
