"""Config.updated_copy: the one way to patch a config (calibration candidates, convergence
settings, the validation's sand): a validated copy, the original untouched, the errors of
loading, the base dir kept."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest
import yaml

from granlab import config as C

REPO = Path(__file__).resolve().parents[1]
HOSTUN = yaml.safe_load((REPO / "configs" / "sands" / "hostun.yaml").read_text())


def _config(**numerics) -> dict:
    step = {"kind": "triaxial", "drainage": "drained", "until": {"eps_a": 0.002}}
    return {"sand": copy.deepcopy(HOSTUN), "numerics": {"d_eps": 0.001, **numerics},
            "tests": [{"name": n, "initial": {"p_kPa": p, "e0": 0.6}, "steps": [step]}
                      for n, p in (("a", 100), ("b", 200), ("c", 300))]}


def _load(tmp_path: Path, data: dict, name: str = "cfg.yaml") -> tuple[C.Config, Path]:
    path = tmp_path / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return C.load_config(path), path


def test_changed_fields_show_in_the_copy_and_not_in_the_original(tmp_path):
    cfg, _ = _load(tmp_path, _config())
    sand = copy.deepcopy(HOSTUN)
    sand["parameters"]["h"] = 7.5
    new = cfg.updated_copy(sand=sand, numerics={"d_eps": 0.0005, "rule": "bazant_oh_21"}, tests=["c", "a"])
    assert new.numerics.d_eps == 0.0005 and new.numerics.rule == "bazant_oh_21"
    assert new.sand.parameters.h == 7.5
    assert [t.name for t in new.tests] == ["a", "c"]  # the config's order, not the argument's
    assert new.tests[1].initial.p_kPa == 300
    # the original as loaded
    assert cfg.numerics.d_eps == 0.001 and cfg.numerics.rule == C.NumericsConfig().rule
    assert cfg.sand.parameters.h == HOSTUN["parameters"]["h"]
    assert [t.name for t in cfg.tests] == ["a", "b", "c"]
    # fields not named are those of the original
    assert new.numerics.equilibrium_tol == cfg.numerics.equilibrium_tol
    assert C.canonical(cfg.updated_copy()) == C.canonical(cfg)


@pytest.mark.parametrize("change, numerics, where", [
    ("numerics", {"d_eps": -0.01}, "numerics.d_eps"),
    ("sand", {"h": -1.0}, "sand.parameters.h"),
])
def test_a_bad_value_gives_the_located_error_of_loading(tmp_path, change, numerics, where):
    cfg, _ = _load(tmp_path, _config())
    bad = _config()
    if change == "numerics":
        bad["numerics"].update(numerics)
        kwargs = {"numerics": numerics}
    else:
        bad["sand"]["parameters"].update(numerics)
        kwargs = {"sand": bad["sand"]}
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(bad, sort_keys=False))
    with pytest.raises(C.ConfigError) as loading:
        C.load_config(path)
    with pytest.raises(C.ConfigError) as copying:
        cfg.updated_copy(str(path), **kwargs)
    assert str(copying.value) == str(loading.value)
    assert str(copying.value).startswith(f"{path}: {where}: ")


def test_the_base_dir_carries_over(tmp_path):
    data = _config()
    data["tests"][0]["experiment"] = {"path": "lab/a.csv"}
    (tmp_path / "sub" / "lab").mkdir(parents=True)
    (tmp_path / "sub" / "lab" / "a.csv").write_text("eps_a,q_kPa\n0,0\n0.001,50\n0.002,80\n")
    cfg, path = _load(tmp_path, data, "sub/cfg.yaml")
    new = cfg.updated_copy(numerics={"d_eps": 0.002})
    assert new.base_dir == path.resolve().parent != Path.cwd()
    assert new.experiment_path(new.tests[0]) == path.resolve().parent / "lab" / "a.csv"
