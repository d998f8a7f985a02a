"""The BLAS/LAPACK preload (granlab.micromech._blas): numba's compiled linear algebra works
without scipy.linalg imported, and scipy.linalg imports and works after it."""

import subprocess
import sys

CHECK = """
import sys
import numpy as np
import granlab.micromech  # preloads
from granlab.driver.control import _solve6
assert "scipy.linalg" not in sys.modules, "scipy.linalg imported"
x = _solve6(np.diag([2.0, 4, 5, 8, 10, 16]), np.array([2.0, 4, 5, 8, 10, 16]), np.zeros(6, dtype=np.bool_))
assert np.allclose(x, 1.0), x  # a compiled least-squares solve (LAPACK through numba)
import scipy.linalg as sla
lu = sla.lu_factor(np.array([[4.0, 3.0], [6.0, 3.0]]))
assert np.allclose(sla.lu_solve(lu, np.array([10.0, 12.0])), [1.0, 2.0])
print("ok")
"""


def test_compiled_lapack_without_scipy_linalg_then_scipy_linalg():
    out = subprocess.run([sys.executable, "-c", CHECK], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "ok"
