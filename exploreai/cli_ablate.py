"""``exploreai ablate``: the paper's RQ2 table (one decision hook switched off at a time) for any brain."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Optional

import typer

__all__ = ["register", "ablation_rows"]

KEYS = ("object", "view", "path", "log")


def ablation_rows(scene: str, out: Path, make_brain, hooks: list[str], **run) -> list[dict]:
    """One run with every hook on, then one per hook in ``hooks`` switched off; a row per run."""
    from .runner import explore

    rows = []
    for hook in [None, *hooks]:
        name = "full" if hook is None else f"without {hook}"
        result = explore(scene, out=out / (hook or "full"), brain=make_brain(), ablate=hook, replace=True, **run)
        s = result.summary()
        row = {"config": name, **{k: s.get(k) for k in KEYS}, "traces": s["traces"], "steps": s["steps"],
               "tokens": s.get("tokens_in", 0) + s.get("tokens_out", 0), "cost_usd": s.get("cost_usd", 0.0),
               "fallbacks": s.get("fallbacks", 0)}
        rows.append(row)
    return rows


def ablate_cmd(scene: str = typer.Argument(..., help="a built-in scene (bar, cabin@blocked-door, ...) or a spec path"),
               out: Path = typer.Option(Path("runs/ablate"), help="a folder for the runs (one sub-folder each; "
                                                                  "earlier runs there are replaced)"),
               brain: str = typer.Option("rules", help="the decision brain: rules, llm:MODEL or replay:RUN_DIR"),
               api_base: Optional[str] = typer.Option(None, "--api-base", help="an OpenAI-compatible server"),
               mock_model: Optional[str] = typer.Option(None, "--mock-model", help="rules: script the llm brain's "
                                                        "model offline"),
               hooks: str = typer.Option("planning,multiview,recording,verification",
                                         help="the hooks to switch off, one run each (comma-separated)"),
               task: str = typer.Option("complete", help='"complete" or "target:QUERY"'),
               detector: str = typer.Option("yolo", help="yolo or oracle"),
               seed: int = typer.Option(0, help="the runs' seed"),
               cycles: Optional[int] = typer.Option(30, help="a cap on scan cycles; 0: none"),
               as_json: bool = typer.Option(False, "--json", help="print the rows as JSON")) -> None:
    """The RQ2 ablation: a full run, then one run per hook switched off (its decisions fall back to
    the paper's fixed policy), scored against the scene's frozen manifest."""
    from .brain import HOOKS

    _make_brain, _print_table = _HELPERS["make_brain"], _HELPERS["print_table"]
    chosen = [h.strip() for h in hooks.split(",") if h.strip()]
    bad = [h for h in chosen if h not in HOOKS]
    if bad:
        raise typer.BadParameter(f"--hooks: {', '.join(bad)} not a hook; hooks: {', '.join(HOOKS)}")
    _make_brain(brain, api_base, mock_model, "plan")  # a bad brain fails before any run
    rows = ablation_rows(scene, out, lambda: _make_brain(brain, api_base, mock_model, "plan"), chosen,
                         task=task, detector=detector, seed=seed, max_scan_cycles=cycles or None, video=False)
    if as_json:
        typer.echo(json.dumps(rows, indent=2))
        return
    typer.echo(f"RQ2 ablation on {scene} ({task}, brain {brain}):")
    _print_table([{k: (f"{v:.3f}" if isinstance(v, float) and k in KEYS else v) for k, v in r.items()} for r in rows])


_HELPERS: dict = {}


def register(app: typer.Typer, make_brain, print_table) -> None:
    """Add ``ablate`` to ``app``; ``make_brain(brain, api_base, mock_model, ask)`` and
    ``print_table(rows)`` are the CLI's own (passed in: this module does not import the CLI)."""
    _HELPERS.update(make_brain=make_brain, print_table=print_table)
    app.command("ablate")(ablate_cmd)
