"""``granlab convergence``: error against run time over increments, direction rules and tolerances."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Optional

import typer

from .. import config as C
from ..errors import InputError
from ._common import load

_NUM = C.NumericsConfig.model_fields
_RULES = _NUM["rule"].description.split(": ", 1)[-1]  # the rules the schema takes, in words
REPEATS_MAX = 20  # timed runs per setting: each repeat reruns the whole sweep, and a median of more adds little


def _interval(lo: float, loi: bool, hi: float, hii: bool) -> str:
    return f"{'[' if loi else '('}{lo:g}, {hi:g}{']' if hii else ')'}"


def _in(v: float, lo: float, loi: bool, hi: float, hii: bool) -> bool:
    return math.isfinite(v) and (v >= lo if loi else v > lo) and (v <= hi if hii else v < hi)


def _bounds(field: str, scale: float = 1.0) -> tuple[float, bool, float, bool]:
    """The range of numerics.<field> in the config schema, its upper bound divided by ``scale``."""
    lo, loi, hi, hii = C.field_range(_NUM[field])
    return lo, loi, hi / scale, hii


_REF_D_EPS = _bounds("d_eps", 2.0)  # the reference also runs at twice its increment
_TARGET = (0.0, False, 1.0, False)


def _check_number(option: str, values, bounds, what: str) -> None:
    """InputError naming the option where one of its values is not finite or outside ``bounds``."""
    for v in values:
        if not _in(v, *bounds):
            why = "is not a finite number" if not math.isfinite(v) else "is out of range"
            raise InputError(f"{option}: {v:g} {why}; allowed: {_interval(*bounds)} {what}")


def _check_rule(option: str, name: str) -> None:
    from ..micromech.directions import get_rule

    try:
        get_rule(name)
    except (ValueError, NotImplementedError) as exc:
        why = str(exc).rstrip(".")
        raise InputError(f"{option}: {why}" + ("" if "allowed:" in why else f"; allowed: {_RULES}")) from None


def _check_with(cfg: C.Config, where: str, **num) -> None:
    """The config with these numerics, checked as loading checks it (the increment budget of each
    step, the contact density of each rule): its one-line problems under ``where``."""
    cfg.updated_copy(where, numerics=num)


def _where(config: Path, option: str, value, typed) -> str:
    """Where a setting's problem is reported: the config, the option and its value (typed or its default)."""
    shown = f"{value:g}" if isinstance(value, float) else value
    return f"{config}: {option} {shown}" + ("" if typed else " (its default)")


def _step(r) -> str:
    return f"d_eps {r['d_eps']:g}" if r["step_control"] == "fixed" else f"adaptive, error_tol {r['error_tol']:g}"


def convergence(
    config: Path = typer.Argument(..., help="YAML config whose tests are studied."),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="Output folder (default: outputs/<config>_convergence)."),
    target: float = typer.Option(0.01, help="Error target (max relative error of q and of e) for the recommendation "
                                 f"[-], {_interval(*_TARGET)}."),
    d_eps: Optional[list[float]] = typer.Option(None, "--d-eps", help="Fixed increments to sweep (repeatable) [-], "
                                                f"{_interval(*_bounds('d_eps'))} (numerics.d_eps)."),
    error_tol: Optional[list[float]] = typer.Option(None, "--error-tol",
                                                    help="Adaptive-increment error tolerances to sweep (repeatable) "
                                                    f"[-], {_interval(*_bounds('error_tol'))} (numerics.error_tol)."),
    rule: Optional[list[str]] = typer.Option(None, "--rule", help=f"Direction rules to sweep (repeatable): {_RULES}."),
    reference_rule: str = typer.Option("lebedev_23", help=f"Direction rule of the reference solution: {_RULES}."),
    reference_d_eps: float = typer.Option(6.25e-5, help="Increment of the reference solution [-], "
                                          f"{_interval(*_REF_D_EPS)} (it also runs at twice it, a numerics.d_eps)."),
    repeats: int = typer.Option(1, help=f"Timing repeats per setting (the median is reported), 1 to {REPEATS_MAX}: "
                                "each repeat reruns every setting of the sweep."),
):
    """Error against run time: sweep increment, direction rule and tolerance against a reference.

    Writes convergence.csv, reference.json, report.md and a work-precision plot per test, and
    names the fastest setting whose errors of q and e stay under TARGET.  Every option is checked
    before anything runs or is written."""
    import json

    from ..analysis.convergence import Sweep, fastest_under, report_markdown, study, work_precision_figure
    from ..io import check_out_dir, publish_files, staged_output

    if not 1 <= repeats <= REPEATS_MAX:
        raise InputError(f"--repeats: {repeats}; allowed: 1 to {REPEATS_MAX} (each repeat reruns the whole sweep)")
    _check_number("--target", [target], _TARGET, "[-] (a relative error)")
    _check_number("--d-eps", d_eps or [], _bounds("d_eps"), "[-] (the range of numerics.d_eps)")
    _check_number("--error-tol", error_tol or [], _bounds("error_tol"), "[-] (the range of numerics.error_tol)")
    _check_number("--reference-d-eps", [reference_d_eps], _REF_D_EPS,
                  "[-] (the reference also runs at twice it, and numerics.d_eps allows "
                  f"{_interval(*_bounds('d_eps'))})")
    for r in rule or []:
        _check_rule("--rule", r)
    _check_rule("--reference-rule", reference_rule)
    out = out or Path("outputs") / f"{config.stem}_convergence"
    check_out_dir(out)
    cfg = load(config, probe=True)
    sw = Sweep(d_eps=tuple(d_eps) if d_eps else Sweep.d_eps, rules=tuple(rule) if rule else Sweep.rules,
               error_tols=tuple(error_tol) if error_tol else Sweep.error_tols,
               reference_rule=reference_rule, reference_d_eps=reference_d_eps, repeats=repeats)
    # each setting of the sweep, typed or the default, against the config, before anything runs
    for d in sw.d_eps:
        _check_with(cfg, _where(config, "--d-eps", d, d_eps), d_eps=d, step_control="fixed")
    for t in sw.error_tols:
        _check_with(cfg, _where(config, "--error-tol", t, error_tol), error_tol=t, step_control="adaptive")
    for r in sw.rules:
        _check_with(cfg, _where(config, "--rule", r, rule), rule=r)
    for d in (reference_d_eps, 2 * reference_d_eps):
        _check_with(cfg, _where(config, "--reference-d-eps", reference_d_eps, True), d_eps=d,
                    step_control="fixed", rule=reference_rule)
    # locked and made once every option is checked; written into a staging folder and moved into place
    # when the study is done, so a stop, an interrupt or a full disk leaves the earlier folder or nothing
    with staged_output(out, publish=publish_files) as staged:
        df, refs = study(cfg, sw, log=typer.echo)
        best = fastest_under(df, target)
        st = staged.stage
        df.to_csv(st / "convergence.csv", index=False, float_format="%.6g")
        (st / "reference.json").write_text(json.dumps(refs, indent=2))
        (st / "report.md").write_text(report_markdown(df, refs, target, reference_rule))
        for t in df["test"].unique():
            fig = work_precision_figure(df, t)
            fig.savefig(st / f"work_precision_{t}.png", dpi=130)
    typer.echo(f"fastest setting with max errors of q and e <= {target:g}:")
    for _, r in best.iterrows():
        typer.echo(f"  {r['test']}: rule {r['rule']}, {_step(r)}, equilibrium_tol {r['equilibrium_tol']:g}: "
                   f"{r['time_s']:.2f} s (q {r['err_q_max']:.2e}, e {r['err_e_max']:.2e})")
    missing = set(df["test"]) - set(best["test"])
    for t in sorted(missing):
        typer.echo(f"  {t}: no setting of the sweep reaches the target")
    typer.echo(f"per direction rule, fastest setting with time-integration errors (against the rule's own "
               f"fine reference) <= {target:g}:")
    for _, r in fastest_under(df, target, "int_", ("test", "rule")).iterrows():
        typer.echo(f"  {r['test']}: rule {r['rule']}, {_step(r)}: {r['time_s']:.2f} s "
                   f"(q {r['int_err_q_max']:.2e}, e {r['int_err_e_max']:.2e}; against {reference_rule}: "
                   f"q {r['err_q_max']:.2e}, e {r['err_e_max']:.2e})")
    typer.echo(f"results in {out}/")
