"""Contact-direction rules on the hemisphere.

Each rule is a set of unit vectors ``n`` (one of each antipodal pair +-n) with
weights ``w`` that sum to 1.  A weighted sum over the rule approximates the
average over the unit sphere of an even function.

Rules offered
-------------
* Bazant & Oh (1986) 2x21, 2x33 and 2x37 (default; the paper's 37).
* SciPy's Lebedev rules (``scipy.integrate.lebedev_rule``) folded to a
  hemisphere; only orders whose weights are all positive are accepted.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from itertools import permutations, product

import numpy as np

# Generators: (kind, coordinates, weight per direction); the weights are the
# hemisphere weights of docs/model.md section 2 (they sum to 1 over a rule).
_BAZANT_OH: dict[int, list[tuple[tuple[float, float, float], float]]] = {
    37: [
        ((1.0, 0.0, 0.0), 0.0214477714606),
        ((2**-0.5, 2**-0.5, 0.0), 0.0422832190396),
        ((3**-0.5, 3**-0.5, 3**-0.5), 0.0376964619016),
        ((0.308951267775, 0.951077869651, 0.0), 0.0107101118167),
        ((0.335154591939, 0.335154591939, 0.880535518310), 0.0335541818312),
    ],
    21: [
        ((1.0, 0.0, 0.0), 0.0530428488186),
        ((2**-0.5, 2**-0.5, 0.0), 0.0398602952624),
        ((0.387907304067, 0.387907304067, 0.836095596749), 0.0501424734974),
    ],
    33: [
        ((1.0, 0.0, 0.0), 0.01970707986866),
        ((2**-0.5, 2**-0.5, 0.0), 0.0325939371772),
        ((0.357537045978, 0.933898956394, 0.0), 0.0269577688016),
        ((0.437263676092, 0.785875915868, 0.437263676092), 0.0351518259760),
    ],
}

BAZANT_OH_COUNTS = tuple(sorted(_BAZANT_OH))


@dataclass(frozen=True)
class DirectionRule:
    """A hemisphere quadrature: unit normals ``n`` (N, 3), weights ``w`` (N,)."""

    name: str
    n: np.ndarray
    w: np.ndarray
    degree: int  # highest polynomial degree integrated exactly

    @property
    def count(self) -> int:
        """The number of directions of the rule."""
        return int(self.w.size)


def _canonical(v: np.ndarray) -> bool:
    """True for the representative of the pair +-v kept on the hemisphere."""
    for c in v:
        if abs(c) > 1e-12:
            return c > 0
    return False


def _orbit(gen: tuple[float, float, float]) -> list[np.ndarray]:
    pts: list[np.ndarray] = []
    for perm in set(permutations(gen)):
        for signs in product((1.0, -1.0), repeat=3):
            v = np.array(perm) * np.array(signs)
            if not _canonical(v):
                continue
            if not any(np.allclose(v, u, atol=1e-12) for u in pts):
                pts.append(v)
    return pts


@lru_cache(maxsize=None)
def bazant_oh(count: int) -> DirectionRule:
    """The Bazant-Oh hemisphere rule of 21, 33 or 37 directions (weights summing to 1), cached."""
    if count not in _BAZANT_OH:
        raise ValueError(f"Bazant-Oh rule must be one of {BAZANT_OH_COUNTS}, got {count}")
    ns, ws = [], []
    for gen, weight in _BAZANT_OH[count]:
        for v in _orbit(gen):
            ns.append(v / np.linalg.norm(v))
            ws.append(weight)
    n = np.array(ns)
    w = np.array(ws)
    if n.shape[0] != count:  # pragma: no cover - table integrity
        raise RuntimeError(f"Bazant-Oh {count}: generated {n.shape[0]} directions")
    w = w / w.sum()  # remove the last-digit rounding of the published table
    degree = {21: 9, 33: 9, 37: 11}[count]
    n.setflags(write=False)
    w.setflags(write=False)
    return DirectionRule(f"bazant_oh_{count}", n, w, degree)


@lru_cache(maxsize=None)
def lebedev(order: int) -> DirectionRule:
    """SciPy's Lebedev rule of ``order`` folded onto a hemisphere."""
    from scipy.integrate import lebedev_rule

    if order < 5:
        raise ValueError(f"Lebedev order {order} does not integrate fourth moments (A = I/3 + 2F/15); "
                         "allowed: order >= 5 with positive weights (5, 7, 9, 11, 15, 17, ...)")
    try:
        x, w = lebedev_rule(order)
    except (NotImplementedError, ValueError):  # scipy has rules of some orders only (5, 7, 9, 11, 13, 15, ...)
        raise ValueError(f"Lebedev order {order} is not one that SciPy provides; allowed: an odd order >= 5 with "
                         "positive weights (5, 7, 9, 11, 15, 17, ...)") from None
    x = x.T
    if np.any(w <= 0):
        raise ValueError(
            f"Lebedev order {order} has non-positive weights and cannot stand for contact densities"
        )
    keep = np.array([_canonical(v) for v in x])
    n, wh = x[keep], w[keep]
    # every Lebedev rule is centrally symmetric: each kept point has its twin
    if 2 * n.shape[0] != x.shape[0]:  # pragma: no cover - scipy contract
        raise RuntimeError(f"Lebedev order {order} is not centrally symmetric")
    wh = wh / wh.sum()
    n = n / np.linalg.norm(n, axis=1, keepdims=True)
    n.setflags(write=False)
    wh.setflags(write=False)
    return DirectionRule(f"lebedev_{order}", n, wh, order)


def get_rule(name: str) -> DirectionRule:
    """Look a rule up by name: ``bazant_oh_37``, ``bazant_oh_21``, ``lebedev_17``..."""
    kind, _, num = name.rpartition("_")
    if not num.isdigit():
        raise ValueError(f"unknown direction rule {name!r}")
    if kind == "bazant_oh":
        return bazant_oh(int(num))
    if kind == "lebedev":
        return lebedev(int(num))
    raise ValueError(f"unknown direction rule {name!r}: use bazant_oh_<21|33|37> or lebedev_<order>")


def local_frames(n: np.ndarray) -> np.ndarray:
    """Orthonormal frames (N, 3, 3): rows are n, s, t for each direction."""
    n = np.asarray(n, dtype=float)
    a = np.zeros_like(n)
    away = np.abs(n[:, 0]) < 0.9  # the helper axis: e_1, or e_2 for directions near e_1
    a[away, 0] = 1.0
    a[~away, 1] = 1.0
    s = np.cross(n, a)
    s /= np.linalg.norm(s, axis=1)[:, None]
    t = np.cross(n, s)
    return np.stack([n, s, t], axis=1)
