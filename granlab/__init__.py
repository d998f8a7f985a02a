"""granlab: an element-test laboratory for the CH micromechanical sand model."""

import os as _os
import sys as _sys

__version__ = "0.1.0"

# The material point solves many small dense systems; a threaded BLAS spends
# more time waking its threads than solving them (measured: 2.7 ms instead of
# 0.13 ms for a 117 x 117 solve on 2 cores).  Parallelism belongs to the level
# of tests and calibration candidates (processes), so BLAS runs single-threaded
# unless the user has said otherwise before numpy was imported.
if "numpy" not in _sys.modules:
    for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        _os.environ.setdefault(_var, "1")
