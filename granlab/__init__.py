"""granlab: an element-test laboratory for the CH micromechanical sand model."""

__version__ = "0.1.0"
