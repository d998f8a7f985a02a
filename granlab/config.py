"""The configuration schema (pydantic v2, strict, frozen) and its loader.

A config names a sand (a file in ``configs/sands/`` by name, a path, or inline),
optionally overrides its inherent fabric, sets the numerics and lists the tests,
each with an initial state and typed loading steps.  Units are in the field
names: kPa for stresses, degrees for angles, mm for d50, N/mm for k_n0; strains
are dimensionless (0.01 = 1 %), compression positive.
"""

from __future__ import annotations

import hashlib
import json
import math
from pathlib import Path
from typing import Annotated, Any, Literal, Union

import numpy as np
import yaml
from pydantic import BaseModel, ConfigDict, Field, PrivateAttr, ValidationError, field_validator, model_validator

from .experiments import yaml_where
from .micromech import directions as dirs
from .micromech import fabric as fab


class ConfigError(ValueError):
    """A config that cannot be used; ``str(err)`` is one line per problem."""


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True)


# --------------------------------------------------------------------- sand
class Coordination(_Strict):
    c0: float = Field(13.28, gt=0, description="n_c = c0 - c1 e: constant c0 [-] (CH papers)")
    c1: float = Field(8.0, ge=0, description="n_c = c0 - c1 e: slope c1 [-] (CH papers)")


class Cap(_Strict):
    enabled: bool = Field(False, description="close the yield surface with the cap of paper Eq. 3")
    n: float = Field(20.0, gt=0, description="cap shape exponent n [-] (SANISAND default)")
    rho_c: float = Field(0.01, gt=0, description="cap hardening df_n0 = f_n0 <d delta_n^p>/(rho_c l) [-] (granlab choice)")
    ocr: float = Field(2.0, gt=1, description="initial cap size f_n0 / f_n [-] (granlab choice)")


class Fabric(_Strict):
    a20: float = Field(0.0, ge=-1.5, le=1.5, description="fabric parameter a20 of paper Eq. 1 [-]")
    a22: float = Field(0.0, ge=-1.0, le=1.0, description="fabric parameter a22 of paper Eq. 1 [-]")
    b22: float = Field(0.0, ge=-1.0, le=1.0, description="fabric parameter b22 of paper Eq. 1 [-]")


class SandParameters(_Strict):
    """The contact-law and critical-state parameters (model.md section 5)."""

    kn0_N_per_mm: float = Field(gt=0, le=1e7, description="k_n0: normal contact stiffness at f_ref [N/mm], range (0, 1e7]; paper Table 2")
    ne: float = Field(ge=0, lt=1, description="n_e: exponent of the normal stiffness law [-], range [0, 1); paper Table 2")
    krR: float = Field(gt=0, le=100, description="k_rR = k_r / k_n [-], range (0, 100]; paper Table 2")
    phi_c_deg: float = Field(gt=0, lt=90, description="phi_c: critical friction angle [deg], range (0, 90); paper Table 2")
    e_ref: float = Field(gt=0, le=5, description="e_ref: critical void ratio at p = 0 [-], range (0, 5]; paper Eq. 7")
    lambda_: float = Field(alias="lambda", gt=0, le=10, description="lambda: critical state line constant [-], range (0, 10]; paper Eq. 7")
    xi: float = Field(gt=0, le=2, description="xi: critical state line exponent [-], range (0, 2]; paper Eq. 7")
    n_b: float = Field(ge=0, le=20, description="n_b: bounding exponent [-], range [0, 20]; paper Eq. 6")
    n_d: float = Field(ge=0, le=20, description="n_d: dilatancy exponent [-], range [0, 20]; paper Eq. 6")
    A_d: float = Field(ge=0, le=100, description="A_d: dilatancy constant [-], range [0, 100]; paper Eq. 4")
    h: float = Field(gt=0, le=1e4, description="h: hardening constant [-], scaled by k_n/f_n, range (0, 1e4]; paper Eq. 5")
    d50_mm: float = Field(gt=0, le=100, description="d50: mean grain size = branch length l [mm], range (0, 100]; paper Table 1")
    m: float = Field(0.01, gt=0, lt=1, description="m: yield surface opening [-], range (0, 1); SANISAND value")
    V: float = Field(1000.0, ge=0, description="V: flow-rule exponent [-]; SANISAND value")
    X: float = Field(0.0, ge=0, description="X: flow-rule constant [-]; SANISAND value 0")
    p_ref_kPa: float = Field(100.0, gt=0, description="p_ref: reference stress of Eq. 7 and f_ref = p_ref d50^2 [kPa] (granlab choice)")
    coordination: Coordination = Coordination()
    cap: Cap = Cap()
    hardening_scale: Literal["kn_over_fn", "none"] = Field(
        "kn_over_fn", description="h_eff = h k_n/f_n (granlab choice, model.md section 4) or h_eff = h [1/mm] ('none')")
    dilatancy_form: Literal["e_over_ec", "paper"] = Field(
        "e_over_ec", description="alpha_c^d = alpha_c^c (e/e_c)^n_d (granlab choice) or (e_c/e)^n_d as printed ('paper')")


class Sand(_Strict):
    name: str = Field(description="name of the sand")
    source: str = Field("", description="where the parameter values come from")
    parameters: SandParameters
    fabric: Fabric = Fabric()


# -------------------------------------------------------------------- numerics
class NumericsConfig(_Strict):
    rule: str = Field("bazant_oh_37", description="contact-direction rule: bazant_oh_21|33|37 or lebedev_<order>")
    step_control: Literal["fixed", "adaptive"] = Field(
        "adaptive", description="adaptive: the driver picks each increment from a local error estimate so that "
        "it stays below error_tol, up to d_eps (d_p_kPa); fixed: increments of d_eps (d_p_kPa)")
    error_tol: float = Field(1e-2, gt=0, le=0.1, description="adaptive increments: local error estimate per "
                             "increment, relative to p [-], range (0, 0.1]")
    d_eps: float = Field(5e-3, gt=0, le=0.05, description="strain increment of strain-driven steps (adaptive: "
                         "the largest) [-], range (0, 0.05]")
    d_p_kPa: float = Field(10.0, gt=0, description="mean-stress increment of isotropic steps (adaptive: the "
                           "largest) [kPa]")
    equilibrium_tol: float = Field(1e-9, gt=0, le=1e-3, description="material Newton: max |R| / mean f_n, range (0, 1e-3]")
    control_tol: float = Field(1e-6, gt=0, le=1e-3, description="mixed control: residual relative to p, range (0, 1e-3]")
    contact_tol: float = Field(1e-11, gt=0, le=1e-6, description="contact return: scaled residual, range (0, 1e-6]")
    contact_substeps: int = Field(1, ge=1, le=1000, description="equal sub-increments of each contact return, range [1, 1000]")
    max_cutbacks: int = Field(12, ge=0, le=40, description="halvings of an increment before giving up, range [0, 40]")
    max_increments: int = Field(200000, ge=1, description="increments per step before giving up")
    liquefaction_p_kPa: float = Field(1.0, gt=0, description="a test whose p falls below this is liquefied [kPa]")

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

    eps_a: float | None = Field(None, description="axial strain reached [-]")
    eps_v: float | None = Field(None, description="volumetric strain reached [-]")
    q_kPa: float | None = Field(None, description="deviatoric stress reached [kPa] (signed)")
    p_kPa: float | None = Field(None, gt=0, description="mean effective stress reached [kPa]")
    eta: float | None = Field(None, description="stress ratio q/p reached [-] (signed)")
    sigma_a_kPa: float | None = Field(None, gt=0, description="axial effective stress reached [kPa]")
    ru: float | None = Field(None, gt=0, le=1, description="excess pore pressure ratio u / sigma'_r0 reached [-], range (0, 1]")
    eps_a_da: float | None = Field(None, gt=0, description="double-amplitude axial strain within a cycle reached [-]")
    cycles: int | None = Field(None, ge=1, description="number of load cycles completed")
    liquefaction: bool = Field(False, description="stop when p falls below numerics.liquefaction_p_kPa")

    @model_validator(mode="after")
    def _one(self):
        if all(getattr(self, k) is None for k in ("eps_a", "eps_v", "q_kPa", "p_kPa", "eta", "sigma_a_kPa",
                                                  "ru", "eps_a_da", "cycles")) and not self.liquefaction:
            raise ValueError("give at least one condition (eps_a, eps_v, q_kPa, p_kPa, eta, sigma_a_kPa, "
                             "ru, eps_a_da, cycles, liquefaction)")
        return self


Direction = Literal["compression", "extension"]


class IsotropicStep(_Strict):
    kind: Literal["isotropic"]
    p_kPa: float = Field(gt=0, description="target mean effective stress [kPa] (compression or unloading)")


class TriaxialStep(_Strict):
    kind: Literal["triaxial"]
    drainage: Literal["drained", "undrained"] = "drained"
    direction: Direction = "compression"
    lateral: Literal["sigma_r", "p"] | None = Field(
        None, description="drained only: keep sigma_r (default) or p constant")
    until: Until

    @model_validator(mode="after")
    def _undrained_lateral(self):
        if self.drainage == "undrained" and self.lateral is not None:
            raise ValueError(
                "an undrained triaxial step cannot also prescribe the lateral stress ('lateral'): "
                "it keeps eps_v = 0 and the total lateral stress constant; allowed: omit 'lateral'")
        return self


class TrueTriaxialStep(_Strict):
    kind: Literal["true_triaxial"]
    b: float = Field(ge=0, le=1, description="intermediate principal stress ratio b = (s2 - s3)/(s1 - s3), range [0, 1]")
    until: Until


class OedometricStep(_Strict):
    kind: Literal["oedometric"]
    direction: Literal["loading", "unloading"] = "loading"
    until: Until


class CyclicTriaxialStep(_Strict):
    kind: Literal["cyclic_triaxial"]
    drainage: Literal["drained", "undrained"] = "undrained"
    control: Literal["stress", "strain"] = "stress"
    amplitude_q_kPa: float | None = Field(None, gt=0, description="stress control: q reverses at +-amplitude [kPa]")
    amplitude_eps_a: float | None = Field(None, gt=0, le=0.2, description="strain control: eps_a reverses at +-amplitude [-]")
    until: Until

    @model_validator(mode="after")
    def _amplitude(self):
        if self.control == "stress" and (self.amplitude_q_kPa is None or self.amplitude_eps_a is not None):
            raise ValueError("stress-controlled cycles need amplitude_q_kPa (and no amplitude_eps_a)")
        if self.control == "strain" and (self.amplitude_eps_a is None or self.amplitude_q_kPa is not None):
            raise ValueError("strain-controlled cycles need amplitude_eps_a (and no amplitude_q_kPa)")
        return self


_COMPONENTS = ("11", "22", "33", "23", "13", "12")


class GeneralStep(_Strict):
    """Each Voigt component is prescribed either as a strain (eps_ij, total from
    the test start) or as a stress (sig_ij_kPa), ramped linearly."""

    kind: Literal["general"]
    targets: dict[str, float] = Field(description="six entries: eps_ij or sig_ij_kPa for ij in 11, 22, 33, 23, 13, 12")
    increments: int = Field(ge=1, le=1_000_000, description="number of equal increments")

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
        return v


Step = Annotated[
    Union[IsotropicStep, TriaxialStep, TrueTriaxialStep, OedometricStep, CyclicTriaxialStep, GeneralStep],
    Field(discriminator="kind"),
]


class Initial(_Strict):
    p_kPa: float | None = Field(None, gt=0, description="isotropic consolidation stress [kPa]")
    sigma_kPa: tuple[float, float, float] | None = Field(
        None, description="principal effective stresses (axial, lateral 2, lateral 3) [kPa]")
    e0: float = Field(gt=0, description="void ratio at the start of the test (after consolidation) [-], range (0, inf)")

    @model_validator(mode="after")
    def _one(self):
        if (self.p_kPa is None) == (self.sigma_kPa is None):
            raise ValueError("give exactly one of p_kPa or sigma_kPa")
        if self.sigma_kPa is not None and min(self.sigma_kPa) <= 0:
            raise ValueError("sigma_kPa must be compressive (all > 0)")
        return self

    def stress(self) -> np.ndarray:
        if self.p_kPa is not None:
            return np.array([self.p_kPa] * 3 + [0.0] * 3)
        return np.array(list(self.sigma_kPa) + [0.0] * 3)


class ExperimentRef(_Strict):
    path: str = Field(description="experiment CSV, relative to the config file")
    columns: dict[str, str] | None = Field(
        None, description="granlab quantity -> column name in the file (omit for granlab-convention files)")
    units: dict[str, str] | None = Field(None, description="granlab quantity -> unit of its column (percent, MPa, ...)")
    flip_sign: list[str] | None = Field(None, description="quantities whose sign is flipped (compression-negative files)")


class AnisotropyDiagnostics(_Strict):
    """Per-step fabric and anisotropy measures (model.md section 7, docs/anisotropy.md)."""

    kind: Literal["anisotropy"] = "anisotropy"
    K_c_alpha: float = Field(0.41, gt=0, description="K_c = alpha p'^zeta (p' in kPa): alpha [-], seed 001 Eq. 10")
    K_c_zeta: float = Field(0.894, gt=0, le=2, description="K_c = alpha p'^zeta (p' in kPa): zeta [-], range (0, 2], seed 001 Eq. 10")


class TestConfig(_Strict):
    name: str = Field(min_length=1, pattern=r"^[A-Za-z0-9_.\-]+$", description="test name (letters, digits, _ . -)")
    omega_deg: float = Field(0.0, ge=-180, le=180, description="angle between axial load and deposition direction [deg]")
    initial: Initial
    steps: list[Step] = Field(min_length=1)
    experiment: ExperimentRef | None = None
    diagnostics: list[AnisotropyDiagnostics] = Field(
        default_factory=list, max_length=1,
        description="extra per-step measures: [anisotropy] (or [{kind: anisotropy, K_c_alpha, K_c_zeta}]); "
                    "default none")
    rose_at_eps_a: list[float] = Field(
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
    _base_dir: Path = PrivateAttr(default_factory=Path.cwd)
    title: str = ""
    sand: Sand
    fabric: Fabric | None = Field(None, description="overrides the sand's inherent fabric")
    numerics: NumericsConfig = NumericsConfig()
    tests: list[TestConfig] = Field(min_length=1)

    @property
    def base_dir(self) -> Path:
        """Folder that relative paths (experiments) are resolved against."""
        return self._base_dir

    def experiment_path(self, test: "TestConfig") -> Path | None:
        return None if test.experiment is None else (self._base_dir / test.experiment.path)

    @property
    def effective_fabric(self) -> Fabric:
        return self.fabric if self.fabric is not None else self.sand.fabric

    @model_validator(mode="after")
    def _physics(self):
        names = [t.name for t in self.tests]
        dup = {n for n in names if names.count(n) > 1}
        if dup:
            raise ValueError(f"test names must be unique; repeated: {', '.join(sorted(dup))}")
        fb = self.effective_fabric
        rule = dirs.get_rule(self.numerics.rule)
        co = self.sand.parameters.coordination
        emax = co.c0 / co.c1 if co.c1 > 0 else math.inf
        for i, t in enumerate(self.tests):
            F = fab.rotated_F(fb.a20, fb.a22, fb.b22, t.omega_deg)
            dens = 1.0 + np.einsum("ai,ij,aj->a", rule.n, F, rule.n)
            if np.min(dens) <= 0:
                raise _LocError(("fabric",), f"fabric (a20={fb.a20}, a22={fb.a22}, b22={fb.b22}) gives a "
                                f"non-positive contact density 1 + F:nn = {np.min(dens):.3f} (test {t.name}, "
                                f"rule {rule.name}); allowed: 1 + F:nn > 0 in every direction")
            if t.initial.e0 >= emax:
                raise _LocError(("tests", i, "initial", "e0"),
                                f"e0 = {t.initial.e0} gives coordination number n_c <= 0; allowed: (0, {emax:.3f})")
        return self


class _LocError(ValueError):
    def __init__(self, loc: tuple, msg: str):
        super().__init__(msg)
        self.loc = loc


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


def _field_range(model, loc) -> str:
    """The 'allowed' text of a field from its metadata, when it can be found."""
    try:
        cur = model
        info = None
        for part in loc:
            if isinstance(part, int):
                continue
            fields = getattr(cur, "model_fields", None)
            if fields is None:
                return ""
            match = None
            for name, f in fields.items():
                if name == part or f.alias == part:
                    match = f
            if match is None:
                return ""
            info = match
            ann = match.annotation
            args = getattr(ann, "__args__", ()) or ()
            nxt = [a for a in (ann, *args) if isinstance(a, type) and issubclass(a, BaseModel)]
            if isinstance(ann, type) and issubclass(ann, BaseModel):
                cur = ann
            elif nxt:
                cur = nxt[0]
        return info.description or "" if info is not None else ""
    except Exception:  # pragma: no cover - best effort only
        return ""


def _pydantic_lines(err: ValidationError, source: str, model=None, data=None) -> list[str]:
    lines = []
    for e in err.errors():
        loc = e["loc"]
        # drop the discriminator tag pydantic inserts in union locations
        loc = tuple(p for p in loc if not (isinstance(p, str) and p in {
            "isotropic", "triaxial", "true_triaxial", "oedometric", "cyclic_triaxial", "general"}))
        msg = e["msg"].removeprefix("Value error, ")
        where = _fmt_loc(loc)
        extra = ""
        if e["type"] == "extra_forbidden":
            msg = "unknown key"
        elif e["type"] == "missing":
            msg = "missing required field"
        if model is not None and e["type"] not in ("extra_forbidden",):
            desc = _field_range(model, loc)
            if desc:
                extra = f" ({desc})"
        if "input" in e and e["type"] not in ("missing", "extra_forbidden", "value_error", "model_type") \
                and not isinstance(e["input"], (dict, list)):
            msg = f"{msg}, got {e['input']!r}"
        lines.append(f"{source}: {where}: {msg}{extra}")
    return lines


def find_sand(name: str, base: Path) -> Path:
    cands = []
    p = Path(name)
    if p.suffix in (".yaml", ".yml"):
        cands += [base / p, p]
    else:
        cands += [base / "sands" / f"{name}.yaml", base / f"{name}.yaml", REPO_SANDS / f"{name}.yaml"]
    for c in cands:
        if c.is_file():
            return c
    known = sorted(f.stem for f in REPO_SANDS.glob("*.yaml")) if REPO_SANDS.is_dir() else []
    raise FileNotFoundError(f"sand {name!r} not found (looked in {', '.join(str(c.parent) for c in cands)}); "
                            f"bundled sands: {', '.join(known) or 'none'}")


def _read_yaml(path: Path) -> Any:
    try:
        text = path.read_text()
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read file ({exc.strerror})") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        problem = getattr(exc, "problem", None) or "invalid syntax"
        raise ConfigError(f"{path}: not valid YAML{yaml_where(exc)}: {problem}") from None
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: (top level): expected a YAML mapping of keys (title, sand, fabric, numerics, tests), "
                          f"got {type(data).__name__}")
    return data


def load_sand(path: Path) -> Sand:
    data = _read_yaml(path)
    try:
        return Sand.model_validate(data)
    except ValidationError as err:
        raise ConfigError("\n".join(_pydantic_lines(err, str(path), Sand))) from None


def load_config(path: str | Path) -> Config:
    path = Path(path)
    data = _read_yaml(path)
    sand = data.get("sand")
    if isinstance(sand, str):
        try:
            sp = find_sand(sand, path.parent)
        except FileNotFoundError as exc:
            raise ConfigError(f"{path}: sand: {exc}") from None
        data = dict(data)
        data["sand"] = _read_yaml(sp)
        source = f"{path} (sand from {sp})"
    else:
        source = str(path)
    cfg = config_from_dict(data, source)
    cfg._base_dir = path.resolve().parent
    check_experiments(cfg, str(path))
    return cfg


def check_experiments(cfg: Config, source: str) -> None:
    """Load every experiment a config names, so a bad file is refused before anything runs."""
    from .experiments import ExperimentError, load_experiment

    for i, t in enumerate(cfg.tests):
        if t.experiment is None:
            continue
        ex = t.experiment
        try:
            load_experiment(cfg.experiment_path(t), ex.columns, ex.units, ex.flip_sign)
        except ExperimentError as exc:
            raise ConfigError(f"{source}: tests[{i}].experiment: {exc}") from None


def config_from_dict(data: dict, source: str = "<config>") -> Config:
    try:
        return Config.model_validate(data)
    except ValidationError as err:
        lines = []
        for e in err.errors():
            ctx = e.get("ctx") or {}
            inner = ctx.get("error")
            if isinstance(inner, _LocError):
                lines.append(f"{source}: {_fmt_loc(inner.loc)}: {inner}")
        if not lines:
            lines = _pydantic_lines(err, source, Config, data)
        raise ConfigError("\n".join(lines)) from None


def canonical(cfg: Config) -> dict:
    return cfg.model_dump(mode="json", by_alias=True)


def config_hash(cfg: Config) -> str:
    text = json.dumps(canonical(cfg), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]
