"""``granlab convergence``: error against run time over increments, direction rules and tolerances."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from ..errors import InputError
from ._common import load


def _step(r) -> str:
    return f"d_eps {r['d_eps']:g}" if r["step_control"] == "fixed" else f"adaptive, error_tol {r['error_tol']:g}"


def convergence(
    config: Path = typer.Argument(..., help="YAML config whose tests are studied."),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="Output folder (default: outputs/<config>_convergence)."),
    target: float = typer.Option(0.01, help="Error target (max relative error of q and of e) for the recommendation."),
    d_eps: Optional[list[float]] = typer.Option(None, "--d-eps", help="Fixed increments to sweep (repeatable)."),
    error_tol: Optional[list[float]] = typer.Option(None, "--error-tol",
                                                    help="Adaptive-increment error tolerances to sweep (repeatable)."),
    rule: Optional[list[str]] = typer.Option(None, "--rule", help="Direction rules to sweep (repeatable)."),
    reference_rule: str = typer.Option("lebedev_23", help="Direction rule of the reference solution."),
    reference_d_eps: float = typer.Option(6.25e-5, help="Increment of the reference solution."),
    repeats: int = typer.Option(1, help="Timing repeats per setting (the median is reported)."),
):
    """Error against run time: sweep increment, direction rule and tolerance against a reference.

    Writes convergence.csv, reference.json, report.md and a work-precision plot per test, and
    names the fastest setting whose errors of q and e stay under TARGET."""
    import json

    from ..analysis.convergence import Sweep, fastest_under, report_markdown, study, work_precision_figure
    from ..micromech.directions import get_rule

    cfg = load(config)
    for r in (rule or []) + [reference_rule]:
        try:
            get_rule(r)
        except ValueError as exc:
            raise InputError(f"--rule: {exc}") from None
    sw = Sweep(d_eps=tuple(d_eps) if d_eps else Sweep.d_eps, rules=tuple(rule) if rule else Sweep.rules,
               error_tols=tuple(error_tol) if error_tol else Sweep.error_tols,
               reference_rule=reference_rule, reference_d_eps=reference_d_eps, repeats=repeats)
    out = out or Path("outputs") / f"{config.stem}_convergence"
    out.mkdir(parents=True, exist_ok=True)
    df, refs = study(cfg, sw, log=typer.echo)
    df.to_csv(out / "convergence.csv", index=False, float_format="%.6g")
    best = fastest_under(df, target)
    (out / "reference.json").write_text(json.dumps(refs, indent=2))
    (out / "report.md").write_text(report_markdown(df, refs, target, reference_rule))
    for t in df["test"].unique():
        fig = work_precision_figure(df, t)
        fig.savefig(out / f"work_precision_{t}.png", dpi=130)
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
