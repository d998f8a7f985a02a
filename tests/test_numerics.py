"""The solver defaults are written once, in ``granlab.micromech.material.Numerics``: the config's
``numerics`` takes the defaults of the fields it shares with it, and the driver hands every
shared field of a config on to the material."""

import dataclasses
from pathlib import Path

import pytest

from granlab import config as C
from granlab.driver.run import build_material
from granlab.micromech import Numerics

CONFIGS = Path(__file__).resolve().parents[1] / "configs"

# the shared fields and their defaults before the solver defaults were written once (README, "A config")
SHARED = {"rule": "bazant_oh_37", "contact_tol": 1e-11, "contact_substeps": 1, "equilibrium_tol": 1e-9,
          "nv_update": "implicit", "bounds_update": "lagged", "bounds_tol": 0.2}


def test_the_config_and_the_material_share_these_fields():
    shared = {f.name for f in dataclasses.fields(Numerics)} & set(C.NumericsConfig.model_fields)
    assert shared == set(SHARED)


@pytest.mark.parametrize("name", sorted(set(SHARED) - {"bounds_update"}))
def test_each_shared_default_agrees_and_is_unchanged(name):
    assert getattr(C.NumericsConfig(), name) == getattr(Numerics(), name) == SHARED[name]


def test_the_bounds_update_default_is_lagged_with_an_implicit_rerun():
    """The config's default ``auto`` is the material's ``lagged`` (the driver reruns implicit a test
    the lagged ratios stop on a solver failure, ``run.run_test``); the two explicit choices pass as named."""
    assert C.NumericsConfig().bounds_update == "auto"
    assert Numerics().bounds_update == SHARED["bounds_update"]
    cfg = C.load_config(CONFIGS / "quickstart.yaml")
    assert build_material(cfg, cfg.tests[0]).numerics.bounds_update == "lagged"
    for mode in ("lagged", "implicit"):
        c = cfg.updated_copy(numerics={"bounds_update": mode})
        assert build_material(c, c.tests[0]).numerics.bounds_update == mode


def test_the_driver_hands_every_shared_field_on():
    chosen = {"rule": "lebedev_17", "contact_tol": 1e-10, "contact_substeps": 3, "equilibrium_tol": 1e-8,
              "nv_update": "lagged", "bounds_update": "implicit", "bounds_tol": 0.0}
    assert all(chosen[k] != v for k, v in SHARED.items())  # every field away from its default
    cfg = C.load_config(CONFIGS / "quickstart.yaml").updated_copy(numerics=chosen)
    num = build_material(cfg, cfg.tests[0]).numerics
    assert {k: getattr(num, k) for k in SHARED} == chosen
