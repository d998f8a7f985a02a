"""The CH micromechanical model with the SANISAND-type contact law (no I/O)."""

from ._blas import preload
from ._cache import use_source_keyed_cache

use_source_keyed_cache()  # before the compiled modules are imported
preload()  # BLAS/LAPACK for numba without the whole of scipy.linalg

from .homogenize import IncrementFailure  # noqa: E402
from .material import Material, MaterialError, Numerics  # noqa: E402
from .state import State  # noqa: E402

__all__ = ["Material", "MaterialError", "Numerics", "State", "IncrementFailure"]
