"""The CH micromechanical model with the SANISAND-type contact law (no I/O).

The compiled kernels come from an ahead-of-time module or numba's JIT (``_kernels.py``),
resolved at the first call of one of them."""

from .homogenize import IncrementFailure
from .material import Material, MaterialError, Numerics
from .state import State

__all__ = ["Material", "MaterialError", "Numerics", "State", "IncrementFailure"]
