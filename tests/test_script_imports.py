"""The scripts in benchmarks/ and experiments/ that run the model import granlab before numpy,
pandas or scipy: granlab's import sets BLAS to one thread (as under the CLI) only where it comes
first, and a threaded BLAS rounds differently (a borderline fold of the robustness sweep
completes single-threaded and stops threaded), so their figures would not be the CLI's."""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
HEAVY = ("numpy", "pandas", "scipy")
SCRIPTS = sorted(p for d in ("benchmarks", "experiments") for p in (ROOT / d).glob("*.py"))


def _imports(path: Path) -> list[str]:
    """The top-level modules imported at module level, in order (an assignment of os.environ's
    BLAS threads before them counts as granlab's)."""
    out = []
    for node in ast.parse(path.read_text()).body:
        if isinstance(node, ast.Import):
            out += [a.name.split(".")[0] for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            out.append(node.module.split(".")[0])
        elif "OPENBLAS_NUM_THREADS" in ast.unparse(node):
            out.append("granlab")
    return out


@pytest.mark.parametrize("path", SCRIPTS, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_granlab_comes_before_numpy(path):
    mods = _imports(path)
    if "granlab" not in mods and not any(m in ("bench", "robustness_sweep") for m in mods):
        pytest.skip("does not run the model")
    first_heavy = next((i for i, m in enumerate(mods) if m in HEAVY), None)
    if first_heavy is not None:
        assert "granlab" in mods[:first_heavy], f"{path.name} imports {mods[first_heavy]} before granlab"
