"""A minimal drained-triaxial loop on the control API (axis k is axial)."""

import numpy as np

from granlab.driver.control import ControlFailure, Restriction, solve_mixed
from granlab.micromech.voigt import q_invariant


def drained_triaxial(mat, p0, e0, d_eps, n, axis=0, record_states=False):
    st = mat.initial_state([p0] * 3 + [0.0] * 3, e0)
    sig = st.sigma * 1e3
    _, _, D, _ = mat.update(st, np.zeros(6))
    M, N = np.zeros((6, 6)), np.zeros((6, 6))
    N[0, axis] = 1.0
    rows = 1
    for i in range(6):
        if i != axis:
            M[rows, i] = 1.0
            rows += 1
    b = np.zeros(6)
    b[0] = d_eps
    r = Restriction(M, N, b)
    eps = np.zeros(6)
    out = [(0.0, p0, 0.0, e0)]
    states = [st]
    for _ in range(n):
        # one increment, split in halves where the material asks for it (as the driver does)
        todo = [1.0]
        deps = np.zeros(6)
        while todo:
            frac = todo.pop()
            try:
                rr = Restriction(r.M, r.N, r.b * frac)
                d, sig, st, D, info = solve_mixed(mat, st, sig, rr, D, tol=1e-10)
                deps = deps + d
            except ControlFailure:
                if frac < 1e-3:
                    raise
                todo += [frac / 2, frac / 2]
        eps = eps + deps
        perm = [axis] + [i for i in range(3) if i != axis]
        q = q_invariant(np.r_[sig[perm], 0, 0, 0])
        out.append((eps[axis], np.mean(sig[:3]), q, st.e))
        states.append(st)
    out = np.array(out)
    return (out, states) if record_states else out
