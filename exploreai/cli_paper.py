"""``exploreai paper-tables --out DIR``: the paper's RQ1, RQ2, RQ3 and DiffEKBs tables, regenerated."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

__all__ = ["paper_tables_cmd", "register"]


def _names(text: Optional[str]) -> Optional[list[str]]:
    return None if text is None else [t.strip() for t in text.split(",") if t.strip()]


def paper_tables_cmd(out: Path = typer.Option(Path("out/paper-tables"), help="where the runs, tables (tables.md, "
                                                                            "one CSV each) and meta.json go; an "
                                                                            "interrupted invocation there resumes"),
                     scenes: Optional[str] = typer.Option(None, help="comma-separated built-in scenes "
                                                                     "(default: the six)"),
                     parts: Optional[str] = typer.Option(None, help="comma-separated of rq1, rq2, rq3, diff "
                                                                    "(default: all)"),
                     hooks: Optional[str] = typer.Option(None, help="RQ2's hooks to switch off, comma-separated "
                                                                    "(default: all four)"),
                     jobs: int = typer.Option(2, help="runs at once (processes)"),
                     seed: int = typer.Option(0, help="every run's seed"),
                     budget: int = typer.Option(6000, help="each exploration's step budget (the paper's 6,000; "
                                                           "another is named in every table)"),
                     diff_changes: int = typer.Option(6, help="injected changes per scene for the DiffEKBs table "
                                                              "(the paper: 36 over six scenes)"),
                     diff_runs: int = typer.Option(1, help="explorations of each version for the DiffEKBs table "
                                                           "(a regression must hold in every pair)"),
                     diff_recheck: bool = typer.Option(True, "--diff-recheck/--no-diff-recheck",
                                                       help="re-check the DiffEKBs table's findings in both versions")) -> None:
    """Regenerate the paper's tables on the embedded world: RQ1 (complete and target, per scene),
    RQ2 (ablations), RQ3 (reproduction with and without the EKB) and DiffEKBs, as Markdown and
    CSV, with the machine, commit and seeds; what cannot be measured here is listed as missing."""
    from .evaluation.paper import paper_tables
    from .evaluation.paper_tables import markdown

    result = paper_tables(out, scenes=_names(scenes), parts=_names(parts), jobs=jobs, seed=seed, budget=budget,
                          hooks=None if hooks is None else tuple(_names(hooks)), diff_changes=diff_changes,
                          diff_runs=diff_runs, diff_recheck=diff_recheck, log=lambda m: typer.echo(m, err=True))
    for table in result.tables:
        typer.echo(markdown(table))
    typer.echo("missing: " + "; ".join(t for t, _ in result.missing))
    typer.echo(f"wall time {result.meta['timing']['wall_s'] / 60:.1f} min; tables in {out / 'tables.md'}")


def register(app: typer.Typer) -> None:
    app.command("paper-tables")(paper_tables_cmd)
