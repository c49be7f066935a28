"""``exploreai diff`` and ``exploreai approve``: regression testing across versions from a terminal or CI.

``diff`` exits 0 when nothing regressed, 1 when something did and 2 on bad input (two runs of
different scenes, a folder that is no run, a corrupt EKB), with a one-line error.
"""

from __future__ import annotations

import json
import shutil
from datetime import datetime, timezone
from pathlib import Path
from typing import Optional

import typer

__all__ = ["register"]

#: the re-check runner (:func:`exploreai.rechecking.recheck`), given by :func:`register`: it drives
#: apps, and this module stays on the black-box side of the import contract
_RECHECK: list = []


def diff(base_run: Path = typer.Argument(..., help="the baseline run folder (e.g. one `approve` promoted)"),
         cand_run: Path = typer.Argument(..., help="the candidate run folder (the new version's run)"),
         base_rerun: list[Path] = typer.Option([], "--base-rerun", help="another run of the baseline version "
                                                                         "(repeatable): a regression must hold against each"),
         cand_rerun: list[Path] = typer.Option([], "--cand-rerun", help="another run of the candidate version "
                                                                         "(repeatable): a regression must hold in each"),
         as_json: bool = typer.Option(False, "--json", help="print the report as JSON"),
         html: Optional[Path] = typer.Option(None, "--html", help="also write an HTML report into this folder"),
         notes: bool = typer.Option(False, "--notes", help="also list what is not a regression (views missed by "
                                                           "chance, duplicate traces)"),
         move_m: float = typer.Option(0.75, help="a position shift beyond this (metres) is a move"),
         signature: float = typer.Option(0.60, help="the appearance distance beyond which an asset differs"),
         recheck: bool = typer.Option(False, "--recheck", help="re-check each finding in both versions from the "
                                                               "same stands (runs both apps; see docs/regressions.md)"),
         base_app: Optional[str] = typer.Option(None, help="the baseline version's app for --recheck (default: "
                                                          "the one its run explored)"),
         cand_app: Optional[str] = typer.Option(None, help="the candidate version's app for --recheck (default: "
                                                          "the one its run explored)"),
         recheck_out: Optional[Path] = typer.Option(None, help="where --recheck's runs go (default: "
                                                               "CAND_RUN.recheck beside the candidate run)")) -> None:
    """Diff two runs of one scene (DiffEKBs): missing and added objects, wrong objects, moves,
    unreachable objects and lost views. Exit 0: nothing regressed; 1: something did; 2: bad input."""
    from .diff import Tolerance
    from .diff import diff as run_diff

    if move_m <= 0 or not 0 < signature <= 1:
        raise typer.BadParameter(f"--move-m must be above 0 and --signature in (0, 1] (got {move_m}, {signature})")
    report = run_diff(base_run, cand_run, Tolerance(move_m=move_m, signature=signature), base_reruns=base_rerun,
                      cand_reruns=cand_rerun)
    if recheck:
        from .diff.recheck import app_of, recheck_summary

        where = recheck_out or cand_run.parent / f"{cand_run.name}.recheck"
        report = _RECHECK[0](report, base_app or app_of(base_run), cand_app or app_of(cand_run), where,
                             log=lambda m: typer.echo(m, err=True))
        s = recheck_summary(report)
        typer.echo(f"re-check: {s['held']} held, {s['refuted']} refuted, {s['not_rechecked']} not re-checked "
                   f"(runs under {where})", err=True)
    if html is not None:
        from .diff.html import write_html

        index = write_html(report, html)
        typer.echo(f"report: {index}", err=True)
    if as_json:
        typer.echo(report.to_json().rstrip())
    else:
        _print(report, notes)
    raise typer.Exit(report.exit_code)


def _print(report, notes: bool) -> None:
    from rich.console import Console
    from rich.table import Table

    b, c = report.base, report.cand
    typer.echo(f"baseline {b.run_id} ({b.scene}@{b.version}) vs candidate {c.run_id} ({c.scene}@{c.version})")
    rows = report.findings if notes else report.regressions
    if rows:
        table = Table("category", "object", "baseline", "candidate", "evidence")
        for f in rows:
            table.add_row(f.category + ("" if f.flagged else " (note)"), f.object_category, f.baseline or "-",
                          f.candidate or "-", f.evidence)
        Console(width=200).print(table)
    counts = report.counts()
    typer.echo("no regression" if not counts else
               f"{len(report.regressions)} regressions: " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())))


def approve(cand_run: Path = typer.Argument(..., help="the candidate run folder to promote"),
            baseline: Path = typer.Option(..., help="the baseline folder (replaced only if it is a run folder)")) -> None:
    """Promote a candidate run to the baseline, as visual-regression tools do: later diffs
    compare against it. An earlier baseline there is replaced; any other non-empty folder is refused."""
    from .ekb import load
    from .errors import RunFolderError
    from .runfolder import is_run_folder

    ekb = load(cand_run)  # refuses a folder that is no run
    cand, dest = cand_run.resolve(), baseline.resolve()
    if cand == dest or cand in dest.parents or dest in cand.parents:
        raise RunFolderError(str(baseline), f"holds or is inside the candidate {cand_run}; choose a --baseline "
                                            f"outside it")
    if baseline.exists() and not baseline.is_dir():
        raise RunFolderError(str(baseline), "exists and is not a folder; choose another --baseline")
    if baseline.is_dir() and any(baseline.iterdir()) and not is_run_folder(baseline):
        raise RunFolderError(str(baseline), "exists and is not an exploreai run folder (no run.json): not "
                                            "replaced; choose a new --baseline or empty it")
    # copy beside it first, then swap: a failed copy leaves the old baseline as it was
    staging = baseline.parent / f".{baseline.name}.approving"
    if staging.exists():
        shutil.rmtree(staging)
    shutil.copytree(cand_run, staging)
    if baseline.exists():
        old = baseline.parent / f".{baseline.name}.replaced"
        if old.exists():
            shutil.rmtree(old)
        baseline.rename(old)
        staging.rename(baseline)
        shutil.rmtree(old)
    else:
        staging.rename(baseline)
    record = {"approved_at": datetime.now(timezone.utc).isoformat(timespec="seconds"),
              "from": str(cand_run.resolve()), "run": ekb.run_id}
    (baseline / "approved.json").write_text(json.dumps(record, indent=2) + "\n")
    typer.echo(f"approved {ekb.run_id} as the baseline at {baseline}")


def register(app: typer.Typer, recheck) -> None:
    """``recheck``: the function ``diff --recheck`` re-checks a report with."""
    _RECHECK[:] = [recheck]
    app.command()(diff)
    app.command()(approve)
