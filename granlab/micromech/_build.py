"""Build the ahead-of-time module of the exported kernels (``_kernels.py``) into a folder:
``python -m granlab.micromech._build FOLDER``.  Run by ``_kernels`` in a child process, with
numba's JIT (the exported functions' callees are compiled into the module from their numba
dispatchers)."""

from __future__ import annotations

import sys
import warnings


def build(out_dir: str) -> None:
    """Compile every kernel declared with ``export=`` into ``out_dir/granlab_kernels*.so``."""
    import granlab.driver.control  # noqa: F401 - registers its kernels
    import granlab.micromech.increment  # noqa: F401
    from granlab.micromech import _kernels

    _kernels._materialize_jit()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # numba's notice that pycc is pending deprecation
        from numba.pycc import CC

        cc = CC(_kernels.MODULE_NAME)
        cc.output_dir = out_dir
        cc.verbose = False
        for k in _kernels._registry:
            if k.export is not None:
                cc.export(k.__name__, k.export)(k.py_func)
        cc.compile()


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: python -m granlab.micromech._build FOLDER")
    build(sys.argv[1])
