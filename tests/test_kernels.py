"""The compiled kernels (granlab/micromech/_kernels.py): the declared signatures of the
ahead-of-time module, the call check, and the choice between the module and numba's JIT."""

import inspect
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from granlab.driver import control
from granlab.micromech import _kernels, contact, homogenize, increment

ROOT = Path(__file__).resolve().parent.parent
EXPORTED = [increment.solve_fast, increment.predictors, control._solve6, contact._integrate_all,
            contact._loading_denominator, homogenize.condensed_step_into, homogenize._tangent]

# one quickstart-like test in a child process; prints whether numba was imported and the curve
RUN = """
import json, sys
sys.path.insert(0, {root!r})
from benchmarks.bench import cfg, general_solver
from granlab.driver.run import run_test
c = cfg(); r = run_test(c, c.tests[0], material=general_solver(c) if {general} else None)
print(json.dumps({{"completed": r.completed, "numba": "numba" in sys.modules,
                  "q": r.column("q_kPa").tolist(), "e": r.column("e").tolist()}}))
"""


def _child(tmp_path, general=False, **env):
    full = dict(os.environ, GRANLAB_KERNELS_DIR=str(tmp_path), **env)
    out = subprocess.run([sys.executable, "-c", RUN.format(root=str(ROOT), general=general)], capture_output=True,
                         text=True,
                         env=full, timeout=900)
    assert out.returncode == 0, out.stderr[-2000:]
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_every_exported_kernel_declares_one_type_per_parameter():
    assert {k.__name__ for k in _kernels._registry if k.export} == {k.__name__ for k in EXPORTED}
    for k in EXPORTED:
        spec = _kernels.parse_signature(k.export)
        assert len(spec) == len(inspect.signature(k.py_func).parameters), k.__name__
        assert all(code in ("f8", "i8", "b1") and 0 <= nd <= 3 for code, nd in spec)


def test_parse_signature():
    assert _kernels.parse_signature("optional(f8[::1])(f8[:, ::1], f8[::1], b1[::1])") == [("f8", 2), ("f8", 1),
                                                                                          ("b1", 1)]
    assert _kernels.parse_signature("void(f8[:, :, ::1], f8, i8, b1)") == [("f8", 3), ("f8", 0), ("i8", 0), ("b1", 0)]


def test_the_check_refuses_what_the_module_would_misread():
    """The extension module reads memory as declared; the check (on in the test suite) refuses
    an array in another order or of another dtype, and a wrong count, before the call."""
    calls = []
    checked = _kernels._checked(lambda *a: calls.append(a) or 1, "i8(f8[:, ::1], f8, b1[::1])", "k")
    a, flags = np.zeros((3, 2)), np.zeros(2, bool)
    assert checked(a, 1.0, flags) == 1 and len(calls) == 1
    for bad in [(a.T, 1.0, flags), (a.astype(np.float32), 1.0, flags), (a[:, :1][::2], 1.0, flags),
                (a, 1.0, flags.astype(float)), (a, True, flags), (a, 1.0)]:
        with pytest.raises(_kernels.KernelSignatureError):
            checked(*bad)
    assert len(calls) == 1


def test_kernels_mode_is_checked(monkeypatch):
    monkeypatch.setenv("GRANLAB_KERNELS", "fast")
    with pytest.raises(_kernels.KernelError, match="GRANLAB_KERNELS='fast': allowed: auto, jit, aot"):
        _kernels._mode()


def test_without_a_compiler_the_jit_runs_and_the_build_is_not_retried(tmp_path):
    """A failed build (here: no C compiler) leaves its reason in FAILED and the run goes on with
    numba's JIT, with the same curve; the next process does not try again."""
    first = _child(tmp_path, CC="/bin/false")
    assert first["completed"] and first["numba"]
    (failed,) = tmp_path.glob("kernels-*/FAILED")
    assert "failed" in failed.read_text()
    stamp = failed.stat().st_mtime_ns
    second = _child(tmp_path, CC="/bin/false")
    assert second == first
    assert failed.stat().st_mtime_ns == stamp and not list(tmp_path.glob("kernels-build-*"))
    out = subprocess.run([sys.executable, "-c", RUN.format(root=str(ROOT), general=False)], capture_output=True,
                         text=True, env=dict(os.environ, GRANLAB_KERNELS_DIR=str(tmp_path), GRANLAB_KERNELS="aot"),
                         timeout=300)
    assert out.returncode != 0 and "GRANLAB_KERNELS=aot: the compiled kernels are not available" in out.stderr


@pytest.mark.slow
@pytest.mark.skipif(not (shutil.which("cc") or shutil.which("gcc")), reason="no C compiler: the JIT runs instead")
def test_the_module_is_built_once_and_runs_without_numba(tmp_path):
    """Built in a fresh folder, the ahead-of-time module gives the JIT's curve bit for bit, and a
    later process runs the test without importing numba."""
    jit = _child(tmp_path, GRANLAB_KERNELS="jit")
    assert jit["numba"] and not list(tmp_path.iterdir())
    first = _child(tmp_path)
    assert list(tmp_path.glob(f"kernels-*/{_kernels.MODULE_NAME}*"))
    later = _child(tmp_path)
    assert not later["numba"]
    assert first["q"] == jit["q"] == later["q"] and first["e"] == jit["e"]
    # the general solver's kernels are in the module too: an increment the compiled one hands
    # over (here every increment) runs without numba, to the compiled path's curve within the
    # equilibrium tolerance
    general = _child(tmp_path, general=True)
    assert general["completed"] and not general["numba"]
    assert len(general["q"]) == len(later["q"])
    assert np.allclose(general["q"], later["q"], rtol=1e-6, atol=1e-6)
