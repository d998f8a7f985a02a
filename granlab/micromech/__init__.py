"""The CH micromechanical model with the SANISAND-type contact law (no I/O)."""

from .homogenize import IncrementFailure
from .material import Material, MaterialError, MaterialParams, Numerics
from .state import State

__all__ = ["Material", "MaterialError", "MaterialParams", "Numerics", "State", "IncrementFailure"]
