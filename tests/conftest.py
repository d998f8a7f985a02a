import os

# single-threaded BLAS, as granlab sets it when it is imported first (see granlab/__init__.py)
for _v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")
# every call of an ahead-of-time kernel checked against its declared signature (granlab/micromech/_kernels.py)
os.environ.setdefault("GRANLAB_KERNEL_CHECK", "1")

import numpy as np
import pytest

from granlab.micromech import Material

# sand parameters by their YAML names (configs/sands/*.yaml), for Material.from_params
HOSTUN = {"kn0_N_per_mm": 417, "ne": 0.04, "krR": 0.26, "phi_c_deg": 31.3, "e_ref": 1.2, "lambda": 0.43,
          "xi": 0.15, "n_b": 1.31, "n_d": 2.58, "A_d": 0.66, "h": 5.34, "d50_mm": 1.3}
CAMBRIA = {"kn0_N_per_mm": 25.4, "ne": 0.85, "krR": 4.09, "phi_c_deg": 28.7, "e_ref": 2.54, "lambda": 0.30,
           "xi": 0.48, "n_b": 0.29, "n_d": 1.81, "A_d": 0.33, "h": 15.3, "d50_mm": 1.42, "a20": 0.2}


@pytest.fixture
def hostun():
    return Material.from_params(**HOSTUN)


@pytest.fixture
def rng():
    return np.random.default_rng(20261214)


@pytest.fixture(autouse=True)
def _close_figures():
    """Figures a test builds without saving are closed after it (pyplot keeps them open);
    those of longer-lived fixtures stay."""
    import sys

    plt = sys.modules.get("matplotlib.pyplot")
    before = set(plt.get_fignums()) if plt else set()
    yield
    plt = sys.modules.get("matplotlib.pyplot")
    if plt:
        for num in set(plt.get_fignums()) - before:
            plt.close(num)


@pytest.fixture
def runner():
    """typer's in-process runner of the granlab command line."""
    from typer.testing import CliRunner

    return CliRunner()
