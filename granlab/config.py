"""The configuration schema (pydantic v2, strict, frozen) and its loader.

A config names a sand (a file in ``configs/sands/`` by name, a path, or inline),
optionally overrides its inherent fabric, sets the numerics and lists the tests,
each with an initial state and typed loading steps.  Units are in the field
names: kPa for stresses, degrees for angles, mm for d50, N/mm for k_n0; strains
are dimensionless (0.01 = 1 %), compression positive.
"""

from __future__ import annotations

import difflib
import hashlib
import json
import math
from pathlib import Path
from typing import Annotated, Any, ClassVar, Literal, Union, get_args, get_origin

import numpy as np
import yaml
from pydantic import BaseModel, BeforeValidator, Field, PrivateAttr, ValidationError, field_validator, model_validator

from .reading import YAML_MAX_BYTES, read_yaml
from .reading import read_text as _safe_text
from .micromech import directions as dirs
from .micromech import fabric as fab
from .errors import GranlabError
from .micromech.critical_state import bounding_ratios, critical_void_ratio
from .micromech.material import Numerics
from .parameters import (E0_MIN_UNSTATED, STRESS_MAX_KPA, VOID_RATIO_MARGIN, Cap,  # noqa: F401 - the schema's names
                         Coordination, Fabric, Int, Num, Sand, SandParameters, _no_bool, _Strict, field_range)


class ConfigError(GranlabError, ValueError):
    """A config that cannot be used; ``str(err)`` is one line per problem."""


# Bounds of the schema (documented in the README, "Bad input, budgets and output folders"); STRESS_MAX_KPA,
# the bound of any stress [kPa], is in granlab.parameters with the sand
STRAIN_MAX = 0.5  # any strain target [-] (the driver's strain limit, granlab.driver.run.STRAIN_LIMIT)
INCREMENTS_MAX = 100_000  # max_increments and general-step increments (minutes of run time at 1-2 ms each)


# -------------------------------------------------------------------- numerics
_SOLVER = Numerics()  # the material point's solver defaults, written once in granlab.micromech.material
# the smallest residual tolerance [-]: about 50 machine epsilons (2.2e-16), what sums of contact forces over
# the directions resolve (1e-300 could never be met: the model would not start, or a step would stop)
TOL_MIN = 1e-14


class NumericsConfig(_Strict):
    """The config's ``numerics``: direction rule, increment control, tolerances and budgets.  The fields it
    shares with the material's ``Numerics`` take their defaults from it."""

    rule: str = Field(_SOLVER.rule, description="contact-direction rule: bazant_oh_21|33|37 or lebedev_<order>")
    step_control: Literal["fixed", "adaptive"] = Field(
        "adaptive", description="adaptive: the driver picks each increment from a local error estimate so that "
        "it stays below error_tol, up to d_eps (d_p_kPa); fixed: increments of d_eps (d_p_kPa)")
    error_tol: Num = Field(5e-3, gt=0, le=0.1, description="adaptive increments: local error estimate per "
                             "increment, relative to p [-], range (0, 0.1]")
    d_eps: Num = Field(5e-3, gt=0, le=0.05, description="strain increment of strain-driven steps (adaptive: "
                         "the largest) [-], range (0, 0.05]")
    d_p_kPa: Num = Field(10.0, gt=0, le=1e4, description="mean-stress increment of isotropic steps (adaptive: "
                           "the largest) [kPa], range (0, 1e4]")
    equilibrium_tol: Num = Field(_SOLVER.equilibrium_tol, gt=0, le=1e-3, description="material Newton: max |R| / mean f_n, "
                                 "range [1e-14, 1e-3]")
    control_tol: Num = Field(1e-6, gt=0, le=1e-3, description="mixed control: residual relative to p, range (0, 1e-3]")
    contact_tol: Num = Field(_SOLVER.contact_tol, gt=0, le=1e-6, description="contact return: scaled residual, "
                             "range [1e-14, 1e-6]")
    contact_substeps: Int = Field(_SOLVER.contact_substeps, ge=1, le=1000, description="equal sub-increments of each contact return, range [1, 1000]")
    nv_update: Literal["implicit", "lagged"] = Field(
        _SOLVER.nv_update, description="contacts per volume N/V within an increment: at its end, solved with it "
        "(implicit), or at its start (lagged: the committed forces then meet the next increment out of balance "
        "by the change of N/V)")
    bounds_update: Literal["auto", "lagged", "implicit"] = Field(
        "auto", description="bounding and dilatancy ratios alpha^b, alpha^d within an increment: at its start "
        "(lagged), at its end, solved with it (implicit), or lagged with a test they stop on a solver failure "
        "rerun whole implicit (auto)")
    bounds_tol: Num = Field(_SOLVER.bounds_tol, ge=0, le=1, description="implicit ratios: settled where they equal "
                            "their end values to this fraction of their change over the increment, else the closest "
                            "are taken (0: the fixed point to 1e-10, an increment whose ratios do not settle is cut "
                            "back), range [0, 1]")
    max_cutbacks: Int = Field(12, ge=0, le=40, description="halvings of an increment before giving up, range [0, 40]")
    max_increments: Int = Field(5_000, ge=1, le=INCREMENTS_MAX, description="the budget of each step: increments "
                                "before it stops INCOMPLETE, range [1, 100000] (1-4 ms each)")
    liquefaction_p_kPa: Num = Field(1.0, gt=0, le=100, description="an undrained test whose p falls below this is "
                                      "liquefied [kPa], range (0, 100]")

    @field_validator("equilibrium_tol", "contact_tol")
    @classmethod
    def _resolvable(cls, v: float, info) -> float:
        """A residual tolerance the round-off of the contact forces can meet."""
        if v < TOL_MIN:
            hi = field_range(cls.model_fields[info.field_name])[2]
            raise ValueError(f"{_show(v)} is below {TOL_MIN:g}, tighter than the round-off of the contact forces "
                             f"lets a residual get (the model would not start, or a step would stop); allowed: "
                             f"[{TOL_MIN:g}, {hi:g}]")
        return v

    @field_validator("rule")
    @classmethod
    def _rule_exists(cls, v: str) -> str:
        try:
            dirs.get_rule(v)
        except ValueError as exc:
            raise ValueError(str(exc)) from None
        return v


# ------------------------------------------------------------------------ steps
class Until(_Strict):
    """Conditions ending a step: the first one met ends it.  Strains are measured
    from the start of the test; q and eta are signed (negative in extension)."""

    eps_a: Num | None = Field(None, ge=-STRAIN_MAX, le=STRAIN_MAX,
                                description="axial strain reached [-], range [-0.5, 0.5] (the strain limit)")
    eps_v: Num | None = Field(None, ge=-STRAIN_MAX, le=STRAIN_MAX,
                                description="volumetric strain reached [-], range [-0.5, 0.5]; drained steps only")
    q_kPa: Num | None = Field(None, ge=-STRESS_MAX_KPA, le=STRESS_MAX_KPA,
                                description="deviatoric stress reached [kPa] (signed), range [-1e5, 1e5]")
    p_kPa: Num | None = Field(None, gt=0, le=STRESS_MAX_KPA,
                                description="mean effective stress reached [kPa], range (0, 1e5]")
    eta: Num | None = Field(None, gt=-1.5, lt=3, description="stress ratio q/p reached [-] (signed), range (-1.5, 3) "
                              "(a triaxial state with sigma_a, sigma_r >= 0 has -1.5 <= q/p <= 3)")
    sigma_a_kPa: Num | None = Field(None, gt=0, le=STRESS_MAX_KPA,
                                      description="axial effective stress reached [kPa], range (0, 1e5]")
    ru: Num | None = Field(None, gt=0, le=1, description="excess pore pressure ratio u / sigma'_r0 reached [-], "
                             "range (0, 1]; undrained steps only")
    eps_a_da: Num | None = Field(None, gt=0, le=1, description="double-amplitude axial strain within a cycle "
                                   "reached [-], range (0, 1]; cyclic steps only")
    eps_a_sa: Num | None = Field(None, gt=0, le=STRAIN_MAX, description="single-amplitude axial strain |eps_a - eps_a "
                                   "at the step's start| reached [-], range (0, 0.5]; cyclic steps only")
    cycles: Int | None = Field(None, ge=1, le=10_000, description="number of load cycles completed (pairs of "
                               "reversals: the step ends at its 2n-th reversal), range [1, 10000]; cyclic steps only")
    liquefaction: bool = Field(False, description="stop when p falls below numerics.liquefaction_p_kPa; undrained "
                               "steps only")

    @model_validator(mode="after")
    def _one(self):
        if all(getattr(self, k) is None for k in ("eps_a", "eps_v", "q_kPa", "p_kPa", "eta", "sigma_a_kPa",
                                                  "ru", "eps_a_da", "eps_a_sa", "cycles")) and not self.liquefaction:
            raise ValueError("give at least one condition (eps_a, eps_v, q_kPa, p_kPa, eta, sigma_a_kPa, "
                             "ru, eps_a_da, eps_a_sa, cycles, liquefaction)")
        return self


Direction = Literal["compression", "extension"]


UNTIL_DESCRIPTION = ("the end condition: a mapping of one or more of eps_a, eps_v, q_kPa, p_kPa, eta, sigma_a_kPa, "
                     "ru, eps_a_da, cycles, liquefaction (the first met ends the step), e.g. {eps_a: 0.2}")


class _Step(_Strict):
    """What the checks of a config ask of every step kind (the driver's side is driver/steps.py).
    Each kind overrides what differs from these defaults."""

    cyclic: ClassVar[bool] = False  # load cycles (until.cycles, until.eps_a_da apply)

    def drained(self) -> bool:
        """Whether the step lets the pore fluid drain (no excess pore pressure)."""
        return getattr(self, "drainage", "drained") == "drained"

    def keeps_p(self) -> bool:
        """Whether the step holds p constant (an until.p_kPa can never end it)."""
        return False

    def eps_a_sign(self) -> float | None:
        """+1 / -1 where the step drives eps_a up / down at every increment; None otherwise."""
        return None

    def monotone_keys(self) -> tuple[str, ...]:
        """Quantities that move with eps_a (sign eps_a_sign) from the start of the step, at least at
        first: a target on the other side of the start cannot be reached from an initial state."""
        return ()


class IsotropicStep(_Step):
    """Isotropic compression or unloading to a mean effective stress p [kPa]."""

    kind: Literal["isotropic"]
    p_kPa: Num = Field(gt=0, le=STRESS_MAX_KPA, description="target mean effective stress [kPa] (compression or "
                         "unloading), range (0, 1e5]")


class TriaxialStep(_Step):
    """Triaxial compression or extension, drained (sigma_r or p constant) or undrained (eps_v = 0)."""

    kind: Literal["triaxial"]
    drainage: Literal["drained", "undrained"] = "drained"
    direction: Direction = "compression"
    lateral: Literal["sigma_r", "p"] | None = Field(
        None, description="drained only: keep sigma_r (default) or p constant")
    until: Until = Field(description=UNTIL_DESCRIPTION)

    @model_validator(mode="after")
    def _undrained_lateral(self):
        if self.drainage == "undrained" and self.lateral is not None:
            raise ValueError(
                "an undrained triaxial step cannot also prescribe the lateral stress ('lateral'): "
                "it keeps eps_v = 0 and the total lateral stress constant; allowed: omit 'lateral'")
        return self

    def keeps_p(self) -> bool:
        """Drained at constant p (lateral: p)."""
        return self.drained() and self.lateral == "p"

    def eps_a_sign(self) -> float | None:
        """+1 in compression, -1 in extension."""
        return 1.0 if self.direction == "compression" else -1.0

    def monotone_keys(self) -> tuple[str, ...]:
        """Drained: eps_a, q, q/p, sigma_a (and p at constant sigma_r); undrained: eps_a alone."""
        if not self.drained():
            return ("eps_a",)
        return ("eps_a", "q_kPa", "eta", "sigma_a_kPa") + (("p_kPa",) if self.lateral != "p" else ())


class TrueTriaxialStep(_Step):
    """Axial loading at constant p and constant intermediate principal stress ratio b [-]."""

    kind: Literal["true_triaxial"]
    b: Num = Field(ge=0, le=1, description="intermediate principal stress ratio b = (s2 - s3)/(s1 - s3), range [0, 1]")
    until: Until = Field(description=UNTIL_DESCRIPTION)

    def keeps_p(self) -> bool:
        """Always: p is one of its restrictions."""
        return True

    def eps_a_sign(self) -> float | None:
        """+1: axial loading."""
        return 1.0

    def monotone_keys(self) -> tuple[str, ...]:
        """eps_a, q, q/p, sigma_a (and p, which its own check already refuses as constant)."""
        return ("eps_a", "q_kPa", "eta", "sigma_a_kPa", "p_kPa")


class OedometricStep(_Step):
    """Axial loading or unloading with no lateral strain (K0 conditions)."""

    kind: Literal["oedometric"]
    direction: Literal["loading", "unloading"] = "loading"
    until: Until = Field(description=UNTIL_DESCRIPTION)

    def eps_a_sign(self) -> float | None:
        """+1 loading, -1 unloading."""
        return 1.0 if self.direction == "loading" else -1.0

    def monotone_keys(self) -> tuple[str, ...]:
        """eps_a, eps_v, p and sigma_a all move with eps_a."""
        return ("eps_a", "eps_v", "p_kPa", "sigma_a_kPa")


class Onset(_Strict):
    """The criteria of the onset of liquefaction of a cyclic step, N_L (granlab/cyclic.py, docs/cyclic.md):
    the first N at which one is met; null switches a criterion off."""

    ru: Num | None = Field(0.95, gt=0, le=1, description="excess pore pressure ratio du / p'0 reached [-] (du and "
                           "p'0 from the step's start), range (0, 1]")
    eps_a_da: Num | None = Field(0.05, gt=0, le=1, description="double amplitude of eps_a within the last cycle "
                                 "reached [-], range (0, 1]")
    eps_a_sa: Num | None = Field(0.05, gt=0, le=STRAIN_MAX, description="single amplitude |eps_a - eps_a at the "
                                 "step's start| reached [-], range (0, 0.5]")


class CyclicTriaxialStep(_Step):
    """Triaxial cycles between q_static +- amplitude of q [kPa] (stress control) or +-amplitude of eps_a [-]
    (strain control), from the state the step starts at (docs/cyclic.md)."""

    cyclic: ClassVar[bool] = True

    kind: Literal["cyclic_triaxial"]
    drainage: Literal["drained", "undrained"] = "undrained"
    control: Literal["stress", "strain"] = "stress"
    amplitude_q_kPa: Num | None = Field(None, gt=0, le=STRESS_MAX_KPA, description="stress control: q reverses at "
                                          "q_static_kPa +-amplitude [kPa], range (0, 1e5]")
    amplitude_eps_a: Num | None = Field(None, gt=0, le=0.2, description="strain control: eps_a reverses at "
                                          "+-amplitude [-], range (0, 0.2]")
    q_static_kPa: Num = Field(0.0, ge=-STRESS_MAX_KPA, le=STRESS_MAX_KPA, description="stress control: the mean "
                              "deviator the cycles reverse about [kPa] (signed), range [-1e5, 1e5]; applied by an "
                              "earlier step (the step starts from the current q, which must lie between the two "
                              "reversal points)")
    first: Direction = Field("compression", description="the first half-cycle: compression (q up to q_static + "
                             "amplitude, eps_a up to +amplitude) or extension (down)")
    onset: Onset | None = Field(None, description="the criteria of N_L, the number of cycles to the onset of "
                                "liquefaction, reported in summary.json (and a column N of the cycles counted "
                                "from the step's start); {} for the defaults")
    until: Until = Field(description=UNTIL_DESCRIPTION)

    @model_validator(mode="after")
    def _amplitude(self):
        if self.control == "stress" and (self.amplitude_q_kPa is None or self.amplitude_eps_a is not None):
            raise ValueError("stress-controlled cycles need amplitude_q_kPa (and no amplitude_eps_a)")
        if self.control == "strain" and (self.amplitude_eps_a is None or self.amplitude_q_kPa is not None):
            raise ValueError("strain-controlled cycles need amplitude_eps_a (and no amplitude_q_kPa)")
        if self.control == "strain" and self.q_static_kPa != 0:
            raise ValueError("q_static_kPa applies to stress-controlled cycles only (strain-controlled ones reverse "
                             "at +-amplitude_eps_a); allowed: omit q_static_kPa, or control: stress")
        return self

    def centre(self) -> float:
        """The value the cycles reverse about: q_static_kPa [kPa] (stress control) or 0 (strain control)."""
        return self.q_static_kPa if self.control == "stress" else 0.0

    def amplitude(self) -> float:
        """The amplitude about centre(): amplitude_q_kPa [kPa] or amplitude_eps_a [-]."""
        return self.amplitude_q_kPa if self.control == "stress" else self.amplitude_eps_a

    def first_sign(self) -> float:
        """+1 where the first half-cycle loads (compression), -1 where it unloads (extension)."""
        return 1.0 if self.first == "compression" else -1.0


_COMPONENTS = ("11", "22", "33", "23", "13", "12")


class GeneralStep(_Step):
    """Each Voigt component is prescribed either as a strain (eps_ij, total from
    the test start) or as a stress (sig_ij_kPa), ramped linearly."""

    kind: Literal["general"]
    targets: dict[str, Num] = Field(description="six entries: eps_ij [-] (range [-0.5, 0.5]) or sig_ij_kPa [kPa] "
                                      "(normal: (0, 1e5], shear: [-1e5, 1e5]) for ij in 11, 22, 33, 23, 13, 12")
    increments: Int = Field(ge=1, le=INCREMENTS_MAX, description="number of equal increments, range [1, 100000] "
                            "and at most numerics.max_increments")

    @field_validator("targets")
    @classmethod
    def _six(cls, v: dict[str, float]) -> dict[str, float]:
        seen = []
        for k in v:
            if k.startswith("eps_") and k[4:] in _COMPONENTS:
                seen.append(k[4:])
            elif k.startswith("sig_") and k.endswith("_kPa") and k[4:-4] in _COMPONENTS:
                seen.append(k[4:-4])
            else:
                raise ValueError(f"unknown target {k!r}; allowed: eps_ij or sig_ij_kPa with ij in {', '.join(_COMPONENTS)}")
        if sorted(seen) != sorted(_COMPONENTS):
            raise ValueError("prescribe each of the six components 11, 22, 33, 23, 13, 12 exactly once")
        for k, x in v.items():
            if k.startswith("eps_") and not -STRAIN_MAX <= x <= STRAIN_MAX:
                raise ValueError(f"{k} = {_show(x)} is out of range; allowed: [-0.5, 0.5] (the strain limit)")
            if k.startswith("sig_") and k[4:-4] in ("11", "22", "33") and not 0 < x <= STRESS_MAX_KPA:
                raise ValueError(f"{k} = {_show(x)} kPa is out of range; allowed: (0, 1e5] kPa (effective normal "
                                 f"stresses are compressive: sand carries no tension)")
            if k.startswith("sig_") and k[4:-4] in ("23", "13", "12") and not abs(x) <= STRESS_MAX_KPA:
                raise ValueError(f"{k} = {_show(x)} kPa is out of range; allowed: [-1e5, 1e5] kPa")
        return v


Step = Annotated[
    Union[IsotropicStep, TriaxialStep, TrueTriaxialStep, OedometricStep, CyclicTriaxialStep, GeneralStep],
    Field(discriminator="kind"),
]
# the step kinds, in the union's order: each class's ``kind`` Literal (a new kind is one class in Step)
STEP_KINDS = tuple(get_args(m.model_fields["kind"].annotation)[0] for m in get_args(get_args(Step)[0]))


_Stress = Annotated[float, BeforeValidator(_no_bool), Field(gt=0, le=STRESS_MAX_KPA)]


class Initial(_Strict):
    """The state at the start of a test: an isotropic p [kPa] or three principal stresses [kPa], and e0 [-]."""

    p_kPa: Num | None = Field(None, gt=0, le=STRESS_MAX_KPA, description="isotropic consolidation stress [kPa], "
                                "range (0, 1e5], above numerics.liquefaction_p_kPa")
    sigma_kPa: tuple[_Stress, _Stress, _Stress] | None = Field(
        None, description="principal effective stresses (axial, lateral 2, lateral 3) [kPa], each in (0, 1e5]")
    e0: Num = Field(gt=0, description="void ratio at the start of the test (after consolidation) [-], range "
                      "(0, c0/c1): the coordination number n_c = c0 - c1 e must be > 0, so e0 < "
                      f"{Coordination().c0:g}/{Coordination().c1:g} = {Coordination().c0 / Coordination().c1:.2f} "
                      "with the default sand.parameters.coordination; and within the sand's e_min, e_max widened "
                      f"by {VOID_RATIO_MARGIN:g} (e_max - e_min) on each side, or >= {E0_MIN_UNSTATED:g} for a sand "
                      "that states neither")

    @model_validator(mode="after")
    def _one(self):
        if (self.p_kPa is None) == (self.sigma_kPa is None):
            raise ValueError("give exactly one of p_kPa or sigma_kPa")
        if self.sigma_kPa is not None and min(self.sigma_kPa) <= 0:
            raise ValueError("sigma_kPa must be compressive (all > 0)")
        return self

    def stress(self) -> np.ndarray:
        """The initial effective stress, Voigt (11, 22, 33, 23, 13, 12) [kPa]."""
        if self.p_kPa is not None:
            return np.array([self.p_kPa] * 3 + [0.0] * 3)
        return np.array(list(self.sigma_kPa) + [0.0] * 3)


class ExperimentRef(_Strict):
    """A measurement to compare a test with: its CSV path, column names, units and sign flips."""

    path: str = Field(description="experiment CSV, relative to the config file")
    columns: dict[str, str] | None = Field(
        None, description="granlab quantity -> column name in the file (omit for granlab-convention files)")
    units: dict[str, str] | None = Field(None, description="granlab quantity -> unit of its column (percent, MPa, ...)")
    flip_sign: list[str] | None = Field(None, description="quantities whose sign is flipped (compression-negative files)")


class AnisotropyDiagnostics(_Strict):
    """Per-step fabric and anisotropy measures (docs/model.md section 7, docs/anisotropy.md)."""

    kind: Literal["anisotropy"] = "anisotropy"
    K_c_alpha: Num = Field(0.41, gt=0, le=1e3, description="K_c = alpha p'^zeta (p' in kPa): alpha [-], range (0, 1e3], seed 001 Eq. 10")
    K_c_zeta: Num = Field(0.894, gt=0, le=2, description="K_c = alpha p'^zeta (p' in kPa): zeta [-], range (0, 2], seed 001 Eq. 10")


class TestConfig(_Strict):
    """One test: its name, loading angle omega [deg], initial state, steps, experiment and diagnostics."""

    name: str = Field(min_length=1, max_length=100, pattern=r"^[A-Za-z0-9_.\-]+$",
                      description="test name (letters, digits, _ . -; at most 100 characters; it names the CSV file)")
    omega_deg: Num = Field(0.0, ge=-180, le=180, description="angle between axial load and deposition direction [deg]")
    initial: Initial = Field(description="the state at the start of the test: {p_kPa: P, e0: E} or "
                             "{sigma_kPa: [S1, S2, S3], e0: E}")
    steps: list[Step] = Field(min_length=1, description="a list of loading steps, each a mapping with kind "
                              f"({', '.join(STEP_KINDS)}) and its fields")
    experiment: ExperimentRef | None = None
    diagnostics: list[AnisotropyDiagnostics] = Field(
        default_factory=list, max_length=1,
        description="extra per-step measures: [anisotropy] (or [{kind: anisotropy, K_c_alpha, K_c_zeta}]); "
                    "default none")
    rose_at_eps_a: list[Num] = Field(
        default_factory=lambda: [0.0, 0.01, 0.1], max_length=12,
        description="|axial strains| [-] at which contact states are kept for rose diagrams (diagnostics only), "
                    "each in [0, 1]")

    @field_validator("diagnostics", mode="before")
    @classmethod
    def _diag_names(cls, v):
        if isinstance(v, list):
            return [{"kind": x} if isinstance(x, str) else x for x in v]
        return v

    @field_validator("rose_at_eps_a")
    @classmethod
    def _rose_range(cls, v: list[float]) -> list[float]:
        bad = [x for x in v if not 0.0 <= x <= 1.0]
        if bad:
            raise ValueError(f"rose_at_eps_a: {bad[0]} is out of range; allowed: [0, 1] (|axial strain|)")
        return sorted(set(v))


class Config(_Strict):
    """A run config: title, sand, fabric override, numerics and tests; checked for what would fail or run
    away before anything runs."""

    _base_dir: Path = PrivateAttr(default_factory=Path.cwd)
    title: str = ""
    sand: Sand = Field(description="a bundled sand name (configs/sands/: cambria, hostun, karlsruhe_fine_sand, ...), "
                                   "a path to a sand YAML file, or an inline mapping {name, parameters, fabric}")
    fabric: Fabric | None = Field(None, description="overrides the sand's inherent fabric")
    numerics: NumericsConfig = NumericsConfig()
    tests: list[TestConfig] = Field(min_length=1, description="a list of tests, each a mapping with name, initial "
                                    "{p_kPa or sigma_kPa, e0} and steps")

    @property
    def base_dir(self) -> Path:
        """Folder that relative paths (experiments) are resolved against."""
        return self._base_dir

    def experiment_path(self, test: "TestConfig") -> Path | None:
        """The path of a test's experiment, resolved against base_dir; None without one."""
        return None if test.experiment is None else (self._base_dir / test.experiment.path)

    @property
    def effective_fabric(self) -> Fabric:
        """The config's fabric override, else the sand's inherent fabric."""
        return self.fabric if self.fabric is not None else self.sand.fabric

    def updated_copy(self, source: str = "<config>", *, sand: dict | None = None, numerics: dict | None = None,
                     tests: list[str] | None = None) -> "Config":
        """A re-validated copy: ``sand`` (a mapping as written) replaces the sand, ``numerics`` overrides
        those fields, ``tests`` keeps only the tests of these names (in the config's order).  Same checks
        and located one-line errors (prefixed by ``source``) as loading; the base dir carries over."""
        data = canonical(self)
        if sand is not None:
            data["sand"] = sand
        if numerics:
            data["numerics"] = {**data["numerics"], **numerics}
        if tests is not None:
            keep = set(tests)
            data["tests"] = [t for t in data["tests"] if t["name"] in keep]
        new = config_from_dict(data, source)
        new._base_dir = self._base_dir
        return new

    @model_validator(mode="after")
    def _physics(self):
        problems = run_problems(self)
        if problems:
            raise _LocErrors(problems)
        return self


class _LocErrors(GranlabError, ValueError):
    """Problems found after the fields validated: (location, message) each, one line each."""

    def __init__(self, items: list[tuple[tuple, str]]):
        super().__init__("; ".join(m for _, m in items))
        self.items = items


def _show(x) -> str:
    """A number as a user reads it: at most 6 significant digits, never hundreds of digits."""
    if isinstance(x, bool) or not isinstance(x, (int, float, np.integer, np.floating)):
        s = repr(x)
        return s if len(s) <= 40 else s[:37] + "..."
    if isinstance(x, (int, np.integer)):
        s = str(int(x))
        digits = s.lstrip("-")
        return s if len(digits) <= 15 else f"{'-' if s.startswith('-') else ''}{digits[0]}.{digits[1:4]}e+{len(digits) - 1}"
    return f"{float(x):.6g}"


# ------------------------------------------------------- what a step can reach
def until_not_applicable(step) -> dict[str, str]:
    """Keys of ``until`` that can never end this step -> why (the physics of the step kind)."""
    no: dict[str, str] = {}
    if not step.cyclic:
        no["cycles"] = no["eps_a_da"] = no["eps_a_sa"] = \
            f"a {step.kind} step has no load cycles (only cyclic_triaxial steps do)"
    if step.drained():
        no["ru"] = "a drained step has no excess pore pressure (ru = u/sigma'_r0 needs drainage: undrained)"
        no["liquefaction"] = ("liquefaction is the loss of effective stress to pore pressure, which needs "
                              "drainage: undrained (a drained step that unloads ends with until.p_kPa)")
    else:
        no["eps_v"] = "an undrained step keeps eps_v = 0"
    if step.keeps_p():
        no["p_kPa"] = f"the step keeps p constant ({'true_triaxial' if step.kind == 'true_triaxial' else 'lateral: p'})"
    return no


def eps_a_sign(step) -> float | None:
    """+1 / -1 where the step drives eps_a up / down at every increment; None otherwise."""
    return step.eps_a_sign()


_UNITS = {"eps_a": "", "eps_v": "", "q_kPa": " kPa", "p_kPa": " kPa", "eta": "", "sigma_a_kPa": " kPa"}
_NAMES = {"eps_a": "eps_a", "eps_v": "eps_v", "q_kPa": "q", "p_kPa": "p", "eta": "q/p", "sigma_a_kPa": "sigma_a"}


def wrong_side(step, start: dict, keys=None) -> list[tuple[str, str]]:
    """(key, message) for each ``until`` target that is met at the start or lies behind it.
    ``start`` holds the quantities at the start of the step (eps_a, q_kPa, p_kPa, eta, sigma_a_kPa, ...)."""
    until = getattr(step, "until", None)
    sgn = eps_a_sign(step)
    if until is None or sgn is None:
        return []
    out = []
    way = {1.0: "increases", -1.0: "decreases"}[sgn]
    what = f"{step.kind}" + (f" {step.direction}" if hasattr(step, "direction") else "")
    what = ("an " if what[0] in "aeiou" else "a ") + what
    for k in step.monotone_keys() if keys is None else keys:
        tv, v0 = getattr(until, k, None), start.get(k)
        if tv is None or v0 is None or not math.isfinite(v0):
            continue
        u = _UNITS[k]
        if tv == v0:
            out.append((k, f"{k} = {_show(tv)}{u} is met at the start of the step; allowed: a target beyond the "
                           f"start {_NAMES[k]} = {_show(v0)}{u}"))
        elif (tv - v0) * sgn < 0:
            rel = "above" if sgn > 0 else "below"
            out.append((k, f"{k} = {_show(tv)}{u} can never be reached: {what} step {way} {_NAMES[k]} from its "
                           f"start value {_show(v0)}{u}; allowed: {rel} {_show(v0)}{u}"))
    return out


def _state_quantities(sig3: np.ndarray, eps_a: float | None) -> dict:
    p = float(np.mean(sig3))
    q = float(sig3[0] - 0.5 * (sig3[1] + sig3[2]))  # the triaxial q (sigma_a - sigma_r); signed
    if abs(sig3[1] - sig3[2]) > 1e-12 * max(p, 1.0):
        from .micromech.voigt import q_invariant
        q = q_invariant(np.r_[sig3, 0.0, 0.0, 0.0])
    return dict(eps_a=eps_a, eps_v=0.0 if eps_a == 0.0 else None, p_kPa=p, q_kPa=q, eta=q / p,
                sigma_a_kPa=float(sig3[0]), sigma_r=float(0.5 * (sig3[1] + sig3[2])))


def peak_friction_deg(sand: Sand, e0: float, p_kPa: float) -> float:
    """The largest friction angle the contacts carry at e0 and p: tan phi_b = (tan phi_c - m)(e_c/e0)^n_b + m,
    the bounding ratio alpha_c^b of paper Eq. 6 plus the yield-surface opening m, with the critical void ratio
    e_c = e_ref exp(-lambda (p/p_ref)^xi) of Eq. 7."""
    sp = sand.parameters
    ec = critical_void_ratio(p_kPa, sp.e_ref, sp.lambda_, sp.xi, sp.p_ref_kPa)
    tb = bounding_ratios(e0, ec, sp.phi_c_deg, sp.m, sp.n_b, sp.n_d, sp.dilatancy_form)[0] + sp.m
    return math.degrees(math.atan(max(tb, 0.0)))


ADAPTIVE_RAMP_INCREMENTS = 7  # adaptive steps start at 1e-2 of the largest increment and at most double


def run_problems(cfg: "Config") -> list[tuple[tuple, str]]:
    """Everything that would make a config fail or run away, found before it runs: one (location, message)
    per problem, for every test."""
    out = _duplicate_names(cfg)
    for i, t in enumerate(cfg.tests):
        start = _initial_problems(cfg, i, t, out)
        if start is None:
            continue
        first = True  # start is what is known of the state at a step's start
        for j, s in enumerate(t.steps):
            sloc = ("tests", i, "steps", j)
            until = getattr(s, "until", None)
            out += _until_problems(s, sloc, start, first)
            if isinstance(s, CyclicTriaxialStep):
                out += _cyclic_problems(s, sloc, start, first)
            out += _budget_problems(cfg.numerics, s, sloc, start, t.name)
            start, first = _next_start(s, until)
    return out


def _duplicate_names(cfg: "Config") -> list[tuple[tuple, str]]:
    """A test name given twice."""
    out, names = [], {}
    for i, t in enumerate(cfg.tests):
        if t.name in names:
            out.append((("tests", i, "name"), f"test name {t.name!r} is already used by tests[{names[t.name]}]; "
                                              f"allowed: a name unique in the config"))
        names.setdefault(t.name, i)
    return out


def _initial_problems(cfg: "Config", i: int, t, out: list) -> dict | None:
    """Append the problems of test i's fabric and initial state to out; return what is known of the
    state at the start of its first step, or None where the initial state rules out checking its steps."""
    fb = cfg.effective_fabric
    rule = dirs.get_rule(cfg.numerics.rule)
    co = cfg.sand.parameters.coordination
    num = cfg.numerics
    dens = fab.density_factors(rule.n, fab.rotated_F(fb.a20, fb.a22, fb.b22, t.omega_deg))
    if np.min(dens) <= 0:
        out.append((("fabric",), f"fabric (a20={fb.a20}, a22={fb.a22}, b22={fb.b22}) gives a "
                                 f"non-positive contact density 1 + F:nn = {np.min(dens):.3f} (test {t.name}, "
                                 f"rule {rule.name}); allowed: 1 + F:nn > 0 in every direction"))
    ini = t.initial
    iloc = ("tests", i, "initial")
    n_c = fab.coordination_number(ini.e0, co.c0, co.c1)
    if n_c <= 0:  # then c1 > 0: e0 >= c0/c1
        out.append((iloc + ("e0",), f"e0 = {_show(ini.e0)} gives a coordination number n_c = c0 - c1 e0 = "
                                    f"{n_c:.3g} <= 0; allowed: (0, {co.c0 / co.c1:.3f}) "
                                    f"(c0/c1 = {co.c0:g}/{co.c1:g})"))
        return None
    lo, hi, why = cfg.sand.e0_range()
    if not lo <= ini.e0 <= hi:  # before anything computes with e0 (5e-324 would overflow (e_c/e0)^n_b)
        side = f"below {lo:.4g}" if ini.e0 < lo else f"above {hi:.4g}"
        top = f"{hi:.4g}]" if math.isfinite(hi) else f"{co.c0 / co.c1:.3f})" if co.c1 > 0 else "inf)"
        out.append((iloc + ("e0",), f"e0 = {_show(ini.e0)} is {side}; allowed: [{lo:.4g}, {top} "
                                    f"({cfg.sand.name}: {why})"))
        return None
    sig3 = ini.stress()[:3]
    p0 = float(np.mean(sig3))
    which = "p_kPa" if ini.p_kPa is not None else "sigma_kPa"
    if p0 < num.liquefaction_p_kPa:  # the driver's own test: p below the threshold is liquefied
        out.append((iloc + (which,), f"p = {_show(p0)} kPa is below numerics.liquefaction_p_kPa = "
                                     f"{_show(num.liquefaction_p_kPa)} kPa: the test would start liquefied; "
                                     f"allowed: p >= {_show(num.liquefaction_p_kPa)} kPa"))
        return None
    smax, smin = float(np.max(sig3)), float(np.min(sig3))
    sin_mob = (smax - smin) / (smax + smin)
    phi_b = peak_friction_deg(cfg.sand, ini.e0, p0)
    sin_b = math.sin(math.radians(phi_b))
    if sin_mob > sin_b:
        st = _state_quantities(sig3, 0.0)
        out.append((iloc + ("sigma_kPa",),
                    f"[{', '.join(_show(float(s)) for s in sig3)}] kPa mobilises a friction angle of "
                    f"{math.degrees(math.asin(sin_mob)):.1f} deg (q/p = {st['eta']:.3f}), more than the "
                    f"{phi_b:.1f} deg the contacts carry at e0 = {_show(ini.e0)}, p = {p0:.4g} kPa "
                    f"(tan phi_b = (tan phi_c - m)(e_c/e0)^n_b + m, paper Eqs. 6-7); allowed: "
                    f"(sigma_max - sigma_min)/(sigma_max + sigma_min) <= sin phi_b = {sin_b:.3f}, in triaxial "
                    f"states {-6 * sin_b / (3 + sin_b):.3f} <= q/p <= {6 * sin_b / (3 - sin_b):.3f}"))
        return None
    return _state_quantities(sig3, 0.0)


def _until_problems(s, sloc: tuple, start: dict | None, first: bool) -> list[tuple[tuple, str]]:
    """Targets of a step that do not apply to its kind, or that lie on the wrong side of its start."""
    out = []
    until = getattr(s, "until", None)
    if until is not None:
        bad = until_not_applicable(s)
        for k, why in bad.items():
            v = getattr(until, k)
            if (v is not None and k != "liquefaction") or (k == "liquefaction" and v):
                allowed = [x for x in Until.model_fields if x not in bad]
                out.append((sloc + ("until", k), f"not applicable: {why}; allowed for this step: "
                                                 f"{', '.join(allowed)}"))
    if start is not None and until is not None:
        # from a known stress state every monotone quantity moves with eps_a at first; in later
        # steps only eps_a itself is sure to (the others may soften back past their start)
        for k, msg in wrong_side(s, start, None if first else ("eps_a",)):
            out.append((sloc + ("until", k), msg))
        sr = start.get("sigma_r")
        if isinstance(s, TriaxialStep) and s.drained() and s.direction == "extension" and first \
                and s.lateral != "p" and sr is not None:
            if until.q_kPa is not None and until.q_kPa <= -sr:
                out.append((sloc + ("until", "q_kPa"),
                            f"q_kPa = {_show(until.q_kPa)} kPa can never be reached with sigma_r = "
                            f"{_show(sr)} kPa constant (sigma_a = sigma_r + q would be <= 0); allowed: "
                            f"(-{_show(sr)}, {_show(start['q_kPa'])}) kPa"))
            if until.p_kPa is not None and until.p_kPa <= 2 * sr / 3:
                out.append((sloc + ("until", "p_kPa"),
                            f"p_kPa = {_show(until.p_kPa)} kPa can never be reached with sigma_r = "
                            f"{_show(sr)} kPa constant (p >= 2 sigma_r/3 = {2 * sr / 3:.4g} kPa); allowed: "
                            f"({2 * sr / 3:.4g}, {_show(start['p_kPa'])}) kPa"))
    return out


def _cyclic_problems(s: "CyclicTriaxialStep", sloc: tuple, start: dict | None,
                     first: bool) -> list[tuple[tuple, str]]:
    """Targets a cyclic step never reaches within its amplitude, a drained amplitude beyond sigma_r, a
    q_static the step's start cannot cycle about (its q outside the two reversal points) and an onset
    block on strain-controlled cycles."""
    out = []
    until = s.until
    qs, amp = s.centre(), s.amplitude()
    about = f"{_show(qs)} +-" if qs else "+-"
    if s.control == "stress" and until.q_kPa is not None and abs(until.q_kPa - qs) > amp:
        allowed = "|q_kPa| <= amplitude_q_kPa" if not qs else f"{_show(qs - amp)} <= q_kPa <= {_show(qs + amp)} kPa"
        out.append((sloc + ("until", "q_kPa"), f"q_kPa = {_show(until.q_kPa)} kPa is never reached: the "
                                               f"cycles reverse at {about}{_show(amp)} kPa; allowed: {allowed}"))
    if s.control == "strain" and until.eps_a is not None and abs(until.eps_a) > s.amplitude_eps_a:
        out.append((sloc + ("until", "eps_a"), f"eps_a = {_show(until.eps_a)} is never reached: the "
                                               f"cycles reverse at +-{_show(s.amplitude_eps_a)}; "
                                               f"allowed: |eps_a| <= amplitude_eps_a"))
    if s.control == "strain" and until.eps_a_da is not None and until.eps_a_da > 2 * s.amplitude_eps_a:
        out.append((sloc + ("until", "eps_a_da"),
                    f"eps_a_da = {_show(until.eps_a_da)} is never reached: cycles of +-"
                    f"{_show(s.amplitude_eps_a)} have a double amplitude of {_show(2 * s.amplitude_eps_a)};"
                    f" allowed: eps_a_da <= 2 amplitude_eps_a"))
    if s.control == "strain" and s.onset is not None:
        out.append((sloc + ("onset",), "N_L is the onset of liquefaction under stress-controlled cycles; "
                                       "allowed: omit onset, or control: stress"))
    sr = start.get("sigma_r") if start is not None and first else None
    if s.control == "stress" and s.drained() and sr is not None:
        if amp - qs >= sr:
            what = f"amplitude - q_static = {_show(amp - qs)} kPa" if qs else f"{_show(amp)} kPa"
            out.append((sloc + ("amplitude_q_kPa",),
                        f"{what} can never be reached in extension with "
                        f"sigma_r = {_show(sr)} kPa constant (sigma_a = sigma_r - amplitude would be "
                        f"<= 0); allowed: (0, {_show(sr + qs)}) kPa"))
    q0 = start.get("q_kPa") if start is not None and first else None
    if s.control == "stress" and q0 is not None and not qs - amp < q0 < qs + amp:
        out.append((sloc + ("q_static_kPa",),
                    f"{_show(qs)} kPa cannot be cycled about from the step's start at q = {_show(q0)} kPa: the "
                    f"cycles start from the current q, which must lie between the reversal points "
                    f"{_show(qs - amp)} and {_show(qs + amp)} kPa; allowed: apply the static shear in an earlier "
                    f"step (the laboratory's: kind: triaxial, lateral: p, until: {{q_kPa: {_show(qs)}}}), or "
                    f"{_show(q0 - amp)} < q_static_kPa < {_show(q0 + amp)} kPa"))
    return out


def _eps_a_alone(s, until) -> bool:
    """The step ends on eps_a alone, in a kind that drives eps_a (so its end strain is known)."""
    return until is not None and until.eps_a is not None and eps_a_sign(s) is not None and \
        all(getattr(until, k) in (None, False) for k in Until.model_fields if k != "eps_a")


def _budget_problems(num: "Numerics", s, sloc: tuple, start: dict | None, name: str) -> list[tuple[tuple, str]]:
    """A step that needs more increments than numerics.max_increments, at least."""
    out = []
    until = getattr(s, "until", None)
    i, j = sloc[1], sloc[3]
    need, what = None, ""
    if isinstance(s, GeneralStep):
        if s.increments > num.max_increments:
            out.append((sloc + ("increments",), f"{s.increments} increments exceed the budget of a step, "
                                                f"numerics.max_increments = {num.max_increments}; allowed: "
                                                f"[1, {num.max_increments}] (or raise max_increments, at "
                                                f"most {INCREMENTS_MAX})"))
    elif isinstance(s, IsotropicStep):
        if start is not None and start.get("p_kPa") is not None:
            dp = abs(s.p_kPa - start["p_kPa"])
            if dp == 0:
                out.append((sloc + ("p_kPa",), f"{_show(s.p_kPa)} kPa is the mean stress at the start of "
                                               f"the step; allowed: another target"))
            need = dp / num.d_p_kPa
            what = ("d_p_kPa", f"{_show(dp)} kPa of mean stress", dp)
    elif _eps_a_alone(s, until) and start is not None and start.get("eps_a") is not None:
        de = abs(until.eps_a - start["eps_a"])  # eps_a alone ends the step: its increments are known
        need = de / num.d_eps
        what = ("d_eps", f"an axial strain of {_show(de)}", de)
    if need is not None:
        ramp = ADAPTIVE_RAMP_INCREMENTS if num.step_control == "adaptive" else 0
        need += ramp
        if need > num.max_increments:
            key, span, amount = what
            least = f"{amount / max(num.max_increments - ramp, 1):.3g}" + (" kPa" if key == "d_p_kPa" else "")
            out.append((("numerics", key), f"{_show(getattr(num, key))} needs {need:.3g} increments for "
                                           f"{span} in tests[{i}].steps[{j}] ({name}), more than the "
                                           f"budget numerics.max_increments = {num.max_increments}; allowed: "
                                           f"{key} >= {least} (or raise max_increments, at most "
                                           f"{INCREMENTS_MAX})"))
    return out


def _next_start(s, until) -> tuple[dict | None, bool]:
    """(what is known of the state at the start of the next step, whether it is as well known as an
    initial state)."""
    if isinstance(s, IsotropicStep):
        return _state_quantities(np.full(3, s.p_kPa), None), True
    if isinstance(s, GeneralStep):
        return {"eps_a": s.targets.get("eps_11")}, False
    if _eps_a_alone(s, until):
        return {"eps_a": until.eps_a}, False
    return None, False


# ------------------------------------------------------------------------ loading
PACKAGE_ROOT = Path(__file__).resolve().parent
REPO_SANDS = PACKAGE_ROOT.parent / "configs" / "sands"


def _fmt_loc(loc) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out or "(top level)"


def _models_in(ann) -> list[type[BaseModel]]:
    """The pydantic models an annotation holds (through Optional, list, tuple, dict values, unions)."""
    if isinstance(ann, type) and issubclass(ann, BaseModel):
        return [ann]
    out = []
    for a in get_args(ann):
        out += _models_in(a)
    return out


def _field_of(models, key):
    for m in models:
        for name, f in m.model_fields.items():
            if key in (name, f.alias):
                return m, name, f
    return None, None, None


def _walk(root, loc):
    """(models at the location's parent, field info of its last part) along a raw pydantic location."""
    models, info = [root], None
    for k, part in enumerate(loc):
        if isinstance(part, int):
            continue
        if part in STEP_KINDS and k >= 2 and loc[k - 2] == "steps" and isinstance(loc[k - 1], int):
            models = [m for m in models if m.model_fields.get("kind") is not None
                      and get_args(m.model_fields["kind"].annotation) == (part,)] or models
            continue
        if k == len(loc) - 1:
            _, _, info = _field_of(models, part)
            break
        _, _, f = _field_of(models, part)
        if f is None:
            return models, None
        nxt = _models_in(f.annotation)
        if not nxt:
            return [], f
        models = nxt
    return models, info


def _bounds_text(f) -> str:
    lo, loi, hi, hii = field_range(f)
    if lo == -math.inf and hi == math.inf:
        return ""
    g = lambda v: f"{v:g}"  # noqa: E731
    return f"range {'[' if loi else '('}{g(lo)}, {g(hi)}{']' if hii else ')'}"


def _allowed_text(f) -> str:
    """What a field takes: its description, with its range where the description does not state one."""
    if f is None:
        return ""
    desc = f.description or ""
    rng = _bounds_text(f)
    if rng and "range" not in desc:
        desc = f"{desc}, {rng}" if desc else rng
    if not desc:
        ann = f.annotation
        desc = getattr(ann, "__name__", "") if get_origin(ann) is None else ""
    return desc


def _keys_of(models) -> list[str]:
    keys = []
    for m in models:
        for name, f in m.model_fields.items():
            k = f.alias or name
            if k not in keys:
                keys.append(k)
    return keys


def _nearest(word, choices) -> str:
    hit = difflib.get_close_matches(str(word), [str(c) for c in choices], n=1, cutoff=0.6)
    return f"did you mean {hit[0]!r}? " if hit else ""


def _type_name(v) -> str:
    return {dict: "a mapping", list: "a list", str: "text", int: "a number", float: "a number",
            bool: "a boolean", type(None): "nothing (null)"}.get(type(v), type(v).__name__)


def _pydantic_lines(err: ValidationError, source: str, model=None) -> list[str]:
    lines = []
    kinds = ", ".join(STEP_KINDS)
    errors = err.errors()
    # a misspelt key is one problem, not an unknown key and a missing field: the missing field that the
    # unknown key's nearest match names is folded into the unknown key's line
    missing = {tuple(e["loc"]): e for e in errors if e["type"] == "missing"}
    folded = set()
    for e in errors:
        if e["type"] == "extra_forbidden" and model is not None:
            models, _ = _walk(model, e["loc"])
            hit = difflib.get_close_matches(str(e["loc"][-1]), _keys_of(models), n=1, cutoff=0.6)
            if hit and tuple(e["loc"][:-1]) + (hit[0],) in missing:
                folded.add(tuple(e["loc"][:-1]) + (hit[0],))
    for e in errors:
        raw = e["loc"]
        typ = e["type"]
        if typ == "missing" and tuple(raw) in folded:
            continue
        # drop the discriminator tag pydantic inserts in the location of a step
        loc = tuple(p for k, p in enumerate(raw)
                    if not (isinstance(p, str) and p in STEP_KINDS and k >= 2 and raw[k - 2] == "steps"
                            and isinstance(raw[k - 1], int)))
        where = _fmt_loc(loc)
        msg = e["msg"].removeprefix("Value error, ")
        models, info = _walk(model, raw) if model is not None else ([], None)
        allowed = _allowed_text(info)
        inp = e.get("input")
        if typ == "extra_forbidden":
            keys = _keys_of(models)
            near = _nearest(loc[-1], keys)
            if near and tuple(raw[:-1]) + (near.split("'")[1],) in folded:
                near = near.replace("? ", f" (a required field, missing)? ")
            msg = f"unknown key {loc[-1]!r}; {near}allowed: {', '.join(keys)}" if keys else "unknown key"
            allowed = ""
        elif typ == "missing":
            msg = f"missing required field; expected: {allowed}" if allowed else "missing required field"
            allowed = ""
        elif typ == "union_tag_not_found":
            msg = f"a step needs a kind; allowed kinds: {kinds}"
            allowed = ""
        elif typ == "union_tag_invalid":
            tag = (e.get("ctx") or {}).get("tag", inp)
            msg = f"unknown step kind {tag!r}; {_nearest(tag, STEP_KINDS)}allowed kinds: {kinds}"
            allowed = ""
        elif typ in ("model_type", "model_attributes_type", "dict_type"):
            keys = _keys_of(_models_in(info.annotation)) if info is not None else []
            msg = f"expected a mapping{' of ' + ', '.join(keys) if keys else ''}, got {_type_name(inp)}"
            if inp is not None and not isinstance(inp, (dict, list)):
                msg += f" ({_show(inp)})"
        elif typ in ("list_type", "tuple_type"):
            msg = f"expected a list, got {_type_name(inp)}"
        elif typ == "finite_number":
            msg = f"not a finite number (got {_show(inp)}); NaN and inf are not allowed"
        elif "input" in e and typ != "value_error" and not isinstance(inp, (dict, list)):
            msg = f"{msg}, got {_show(inp)}"
        lines.append(f"{source}: {where}: {msg}" + (f" ({allowed})" if allowed else ""))
    return lines


def find_sand(name: str, base: Path) -> Path:
    """The sand file a name means: a .yaml path (relative to base or as given), else <name>.yaml in
    base/sands, base or configs/sands.  FileNotFoundError naming where it looked."""
    cands = []
    p = Path(name)
    if p.suffix in (".yaml", ".yml"):
        cands += [base / p, p]
    else:
        cands += [base / "sands" / f"{name}.yaml", base / f"{name}.yaml", REPO_SANDS / f"{name}.yaml"]
        cands += [base / p]  # a folder given by its name is reported as such
    for c in cands:
        if c.is_file():
            return c
    for c in cands:
        if c.is_dir():
            raise FileNotFoundError(f"sand {name!r} is the folder {c}, not a sand file; allowed: a bundled sand "
                                    f"name, a .yaml file or an inline mapping")
    known = sorted(f.stem for f in REPO_SANDS.glob("*.yaml")) if REPO_SANDS.is_dir() else []
    raise FileNotFoundError(f"sand {name!r} not found (looked in {', '.join(dict.fromkeys(str(c.parent) for c in cands))}); "
                            f"bundled sands: {', '.join(known) or 'none'}")


def read_text(path: Path, what: str = "file", max_bytes: int = YAML_MAX_BYTES) -> str:
    """A file's text, read safely (granlab.reading: a regular file of at most max_bytes, UTF-8 text
    without NUL bytes); ConfigError naming the file and what is allowed otherwise."""
    return _safe_text(path, what, max_bytes, ConfigError)


def _read_yaml(path: Path, what: str = "config", keys: list[str] | None = None) -> Any:
    """The top-level mapping of a YAML file (a ``what``: config, sand file, ...), read safely
    (granlab.reading); ConfigError naming the file, and the keys (default: a config's) it must hold."""
    data = read_yaml(path, f"YAML {what}", ConfigError)
    if not isinstance(data, dict):
        got = "an empty file" if data is None else type(data).__name__
        raise ConfigError(f"{path}: (top level): not a {what}: got {got}; allowed: a YAML mapping of keys "
                          f"({', '.join(keys or _keys_of([Config]))})")
    return data


def load_sand(path: Path) -> Sand:
    """Read and validate a sand YAML file; ConfigError with one line per problem."""
    data = _read_yaml(path, "sand file", _keys_of([Sand]))
    try:
        return Sand.model_validate(data)
    except ValidationError as err:
        raise ConfigError("\n".join(_pydantic_lines(err, str(path), Sand))) from None


def load_config(path: str | Path) -> Config:
    """Read and validate a run config (its sand by name, path or inline); relative paths resolve against
    its folder.  ConfigError with one line per problem."""
    path = Path(path)
    data = _read_yaml(path)
    sand = data.get("sand")
    if isinstance(sand, str):
        try:
            sp = find_sand(sand, path.parent)
        except FileNotFoundError as exc:
            raise ConfigError(f"{path}: sand: {exc}") from None
        data = dict(data)
        try:
            data["sand"] = _read_yaml(sp, "sand file", _keys_of([Sand]))
        except ConfigError as exc:
            raise ConfigError(f"{path}: sand: {exc}") from None
        source = f"{path} (sand from {sp})"
    else:
        source = str(path)
    cfg = config_from_dict(data, source, base_dir=path.resolve().parent)
    cfg._base_dir = path.resolve().parent
    return cfg


def check_experiments(cfg: Config, source: str) -> list[str]:
    """Load every experiment a config names, so a bad file is refused before anything runs: one line per
    problem (none: an empty list)."""
    from .experiments import ExperimentError, check_monotonic, load_experiment

    lines = []
    for i, t in enumerate(cfg.tests):
        if t.experiment is None:
            continue
        ex = t.experiment
        try:
            df, _ = load_experiment(cfg.experiment_path(t), ex.columns, ex.units, ex.flip_sign)
            if not any(isinstance(s, (CyclicTriaxialStep, GeneralStep)) for s in t.steps):
                signs = {eps_a_sign(s) for s in t.steps} - {None}
                if len(signs) == 1:
                    check_monotonic(df, cfg.experiment_path(t), signs.pop())
        except ExperimentError as exc:
            lines.append(f"{source}: tests[{i}].experiment: {exc}")
    return lines


def config_from_dict(data: dict, source: str = "<config>", base_dir: Path | None = None) -> Config:
    """Validate a config mapping: schema, physics, budgets and (with base_dir) the experiments it names.
    Raises ConfigError with one line per problem."""
    try:
        cfg = Config.model_validate(data)
    except ValidationError as err:
        lines = []
        for e in err.errors():
            inner = (e.get("ctx") or {}).get("error")
            if isinstance(inner, _LocErrors):
                lines += [f"{source}: {_fmt_loc(loc)}: {msg}" for loc, msg in inner.items]
        if not lines:
            lines = _pydantic_lines(err, source, Config)
        raise ConfigError("\n".join(lines)) from None
    if base_dir is not None:
        cfg._base_dir = base_dir
        lines = check_experiments(cfg, source.split(" (sand from ")[0])
        if lines:
            raise ConfigError("\n".join(lines))
    return cfg


def canonical(cfg: Config) -> dict:
    """The config as a JSON-ready mapping with every default filled in (YAML names)."""
    return cfg.model_dump(mode="json", by_alias=True)


def config_hash(cfg: Config) -> str:
    """The first 16 hex digits of the SHA-256 of the canonical config (sorted keys): same config, same hash."""
    text = json.dumps(canonical(cfg), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]
