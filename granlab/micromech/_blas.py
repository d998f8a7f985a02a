"""The BLAS and LAPACK of numba's compiled linear algebra, without all of scipy.linalg.

numba takes the addresses of BLAS/LAPACK routines from scipy's Cython modules
``scipy.linalg.cython_blas`` and ``cython_lapack``.  Importing those by name first runs
``scipy/linalg/__init__.py``, which imports the whole of scipy.linalg (about 0.15 s per
process, a fifth of a ``granlab run`` with a warm cache), although the compiled kernels need
only the two Cython modules.  :func:`preload` loads just those two from scipy's package
folder, so that numba finds them already imported.  Where anything differs from what it
expects (scipy.linalg already imported, another layout), it does nothing and numba imports
scipy.linalg as usual; a later ``import scipy.linalg`` works either way.
"""

from __future__ import annotations

import importlib.machinery
import importlib.util
import sys
from pathlib import Path

MODULES = ("cython_blas", "cython_lapack")


def _extension(folder: Path, name: str) -> Path | None:
    for suffix in importlib.machinery.EXTENSION_SUFFIXES:
        path = folder / f"{name}{suffix}"
        if path.is_file():
            return path
    return None


def preload() -> bool:
    """Load scipy.linalg.cython_blas/cython_lapack alone; True where both are loaded."""
    if "scipy.linalg" in sys.modules or all(f"scipy.linalg.{m}" in sys.modules for m in MODULES):
        return False
    added = []
    try:
        spec = importlib.util.find_spec("scipy")
        if spec is None or not spec.submodule_search_locations:
            return False
        folder = Path(next(iter(spec.submodule_search_locations))) / "linalg"
        paths = [_extension(folder, m) for m in MODULES]
        if None in paths:
            return False
        for name, path in zip(MODULES, paths):
            full = f"scipy.linalg.{name}"
            mspec = importlib.util.spec_from_file_location(full, path)
            module = importlib.util.module_from_spec(mspec)
            sys.modules[full] = module
            added.append(full)
            mspec.loader.exec_module(module)
    except Exception:  # noqa: BLE001 - any surprise: leave the import to numba
        for full in added:
            sys.modules.pop(full, None)
        return False
    return True
