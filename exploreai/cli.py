"""The ``exploreai`` command line: the same API the notebooks use, from a terminal or CI."""

from __future__ import annotations

import enum
import logging
import sys
from pathlib import Path
from typing import Optional

import typer

from . import __version__
from .brain import HOOKS
from .errors import ExploreAIError
from .runner import DETECTORS

__all__ = ["app", "main"]

# plain (not rich) help and errors: a usage error is a short block naming the option, the value
# and the choices, readable in a CI log
app = typer.Typer(add_completion=False, no_args_is_help=True, rich_markup_mode=None,
                  help="Explore black-box 3D apps and keep what was seen as a queryable knowledge base.")

#: the choices the options offer (typer lists them in --help and refuses anything else)
DetectorChoice = enum.Enum("DetectorChoice", {name: name for name in DETECTORS}, type=str)
HookChoice = enum.Enum("HookChoice", {name: name for name in HOOKS}, type=str)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"exploreai {__version__}")
        raise typer.Exit()


@app.callback()
def main_options(
    verbose: int = typer.Option(0, "--verbose", "-v", count=True,
                                help="log what the run does to stderr (-v: each trace and sweep, -vv: every decision)"),
    version: bool = typer.Option(False, "--version", callback=_version, is_eager=True,
                                 help="print the version and exit"),
) -> None:
    """Explore black-box 3D apps and keep what was seen as a queryable knowledge base."""
    if verbose:
        logging.basicConfig(level=logging.DEBUG if verbose > 1 else logging.INFO, stream=sys.stderr,
                            format="%(asctime)s %(name)s: %(message)s", datefmt="%H:%M:%S")
        logging.getLogger("exploreai").setLevel(logging.DEBUG if verbose > 1 else logging.INFO)


def _fail(message: str) -> None:
    typer.echo(f"error: {message}", err=True)
    raise typer.Exit(2)


BRAIN_HELP = ("the decision brain: rules, llm:MODEL (any litellm model string: gpt-5-mini, claude-haiku-4-5, "
              "gemini/gemini-2.5-flash, openai/NAME with --api-base) or replay:RUN_DIR (a recorded run's decisions)")


def _make_brain(brain: str, api_base: Optional[str], mock_model: Optional[str], ask: str):
    """The brain the options name, built before anything runs (a bad name fails here, clearly)."""
    from .brain import make_brain

    if mock_model not in (None, "rules"):
        _fail(f"--mock-model {mock_model!r}: the one scripted model is 'rules' (answers as the rules brain would)")
    if mock_model and not brain.startswith("llm:"):
        _fail(f"--mock-model needs --brain llm:MODEL (got --brain {brain!r})")
    responder = None
    if mock_model:
        from .brain.scripted import RulesResponder

        responder = RulesResponder()
    try:
        if brain.startswith("llm:"):
            return make_brain(brain, api_base=api_base, responder=responder, ask=ask)
        return make_brain(brain)
    except (ExploreAIError, ValueError) as exc:
        _fail(str(exc))


def _pose(text: str) -> tuple[float, float, float]:
    parts = text.split(",")
    try:
        x, z, yaw = (float(p) for p in parts)
    except ValueError:
        _fail(f"--pose must be X,Z,YAW in metres and degrees (got {text!r})")
    return x, z, yaw


@app.command()
def scenes() -> None:
    """List the built-in scenes and their versions."""
    from rich.console import Console
    from rich.table import Table

    from .world.loader import builtin_scenes, builtin_versions, load_spec

    table = Table("scene", "versions", "environment", "objects", "title")
    for name in builtin_scenes():
        spec = load_spec(name)
        versions = ", ".join(builtin_versions(name))
        table.add_row(name, versions, spec.environment, str(len(spec.objects)), spec.title)
    Console().print(table)


@app.command()
def render(
    scene: str = typer.Argument(..., help="built-in scene (bar, bar@version) or a spec .yaml"),
    pose: Optional[str] = typer.Option(None, help="camera X,Z,YAW (metres, compass degrees: 0 faces +z); "
                                                  "default: the scene's spawn pose"),
    pitch: float = typer.Option(0.0, help="degrees, positive looks up"),
    eye_height: Optional[float] = typer.Option(None, "--eye-height", help="eye height in metres (default: scene's)"),
    width: int = typer.Option(640, help="image width in pixels (16..1280)"),
    height: int = typer.Option(360, help="image height in pixels (16..720)"),
    out: Path = typer.Option(Path("frame.png"), help="PNG to write"),
) -> None:
    """Render one frame of a scene from a pose (by default where a run starts)."""
    from .app.types import Pose
    from .media import write_png
    from .world.app import load_world
    from .world.render import Renderer

    world = load_world(scene)
    x, z, yaw = _pose(pose) if pose is not None else world.spec.spawn
    eye = world.spec.eye_height_m if eye_height is None else eye_height
    if not (16 <= width <= 1280 and 16 <= height <= 720):
        _fail(f"resolution must be within 16x16..1280x720 (got {width}x{height})")
    result = Renderer(world.geometry, width, height).render(Pose(x, eye, z, yaw, pitch))
    typer.echo(str(write_png(out, result.rgb)))


@app.command()
def tour(
    scene: str = typer.Argument(..., help="built-in scene or a spec .yaml"),
    out: Path = typer.Option(Path("tour.mp4"), help="video to write"),
    frames_dir: Optional[Path] = typer.Option(None, help="also write sampled PNG frames here"),
    steps: int = typer.Option(48, help="walking steps after the sweep"),
) -> None:
    """Walk a scripted tour (360° sweep, then an obstacle-avoiding walk) and encode it."""
    from .app import make
    from .exploration.tour import TourConfig
    from .runner import run_tour

    with make(_app_id(scene)) as world_app:
        result = run_tour(world_app, frames_dir, out, TourConfig(walk_steps=steps))
    typer.echo(f"{result.frames} frames ({result.blocked} blocked moves) -> {result.video}")


@app.command()
def explore(
    scene: str = typer.Argument(..., help="a built-in scene (bar, cabin@blocked-door, ...), an app id or a spec path"),
    out: Path = typer.Option(..., help="the run folder to write (must be new or empty)"),
    task: str = typer.Option("complete", help='"complete" or "target:QUERY" (e.g. "target:check the shelf bottles")'),
    brain: str = typer.Option("rules", help=BRAIN_HELP),
    api_base: Optional[str] = typer.Option(None, "--api-base", help="an OpenAI-compatible server for llm:openai/NAME"),
    mock_model: Optional[str] = typer.Option(None, "--mock-model", help="rules: script the llm brain's model offline "
                                             "(litellm's mock_response, answering as the rules brain would)"),
    ask: str = typer.Option("plan", help="llm brain: call the model where its answer can change something, for "
                                         "decisions the run reuses: a tour of targets, one capture policy, one "
                                         "review (plan); there for each decision (choices); at every hook (all)"),
    detector: DetectorChoice = typer.Option("yolo", help="yolo (the shipped weights) or oracle (upper-bound ablation only)"),
    grouped: bool = typer.Option(True, "--grouped/--ungrouped", help="functional groups as one trace"),
    budget: int = typer.Option(6000, help="step budget: the most inputs sent to the app (a hard cap)"),
    cycles: Optional[int] = typer.Option(30, help="a cap on scan cycles; 0: none (the run ends when nothing is "
                                                  "left to document)"),
    wall_s: Optional[float] = typer.Option(None, "--wall-s", help="optional wall-clock budget in seconds"),
    seed: int = typer.Option(0, help="the run's seed (the app's reset)"),
    ablate: Optional[HookChoice] = typer.Option(None, help="switch one decision hook off (the paper's RQ2 ablation)"),
    width: int = typer.Option(640, help="frame width in pixels (16..1280)"),
    height: int = typer.Option(360, help="frame height in pixels (16..720)"),
    video: bool = typer.Option(True, "--video/--no-video", help="a 5 FPS video of the run (run.mp4)"),
    depth: bool = typer.Option(True, "--depth/--rgb-only", help="use the app's depth image when it has one"),
    manifest: Optional[Path] = typer.Option(None, help="a frozen manifest to score the run against (default: the "
                                                       "built-in scene's, when there is one)"),
    explorer: str = typer.Option("agent", help="agent (the ExploreAI engine), or a baseline tester at the same "
                                               "budget: random (a monkey), sweep (a lawn-mower over the learned "
                                               "map), frontier (nearest-frontier exploration); a baseline saves "
                                               "every frame it confirms an object in"),
    orbit_stride: str = typer.Option("10", "--orbit-stride", help="the longest arc in degrees the orbit walks "
                                     "between two frames: 10 (every position, the paper's 36-step orbit), or "
                                     "auto (derived from its radius: 30° where one sidestep covers it; it also "
                                     "refuses points seen blocked without an input)"),
    return_to_scan: bool = typer.Option(True, "--return-to-scan/--no-return", help="after each trace walk the orbit "
                                        "back to the scan state and sweep there again (Algorithm 1), or go on "
                                        "from where the orbit began, sweeping only where no sweep was made near"),
    as_json: bool = typer.Option(False, "--json", help="print the summary as JSON"),
) -> None:
    """Explore an app: sweep, select, approach, orbit, verify; writes the EKB run folder and scores it."""
    import json

    from .runner import explore as run_explore

    if explorer != "agent":
        from .runner import explore_baseline

        result = explore_baseline(scene, out=out, explorer=explorer, detector=detector.value, frame_budget=budget,
                                  seed=seed, width=width, height=height, depth=depth, manifest=manifest)
        summary = _print_summary(result, quiet=as_json)
        if as_json:
            typer.echo(json.dumps(summary, indent=2))
        return
    the_brain = _make_brain(brain, api_base, mock_model, ask)
    summary = _explore_with_progress(run_explore, scene, dict(
        out=out, task=task, brain=the_brain, detector=detector.value, grouped=grouped, step_budget=budget,
        max_scan_cycles=cycles or None, seed=seed, ablate=ablate.value if ablate else None, width=width, height=height,
        video=video, depth=depth, max_wall_s=wall_s, manifest=manifest, orbit_stride_deg=_orbit_stride(orbit_stride),
        return_to_scan=return_to_scan),
        quiet=as_json)
    if as_json:
        typer.echo(json.dumps(summary, indent=2))


def _orbit_stride(text: str) -> float | None:
    """``--orbit-stride``: ``auto`` (None: derived per orbit) or degrees."""
    if text.strip().lower() == "auto":
        return None
    try:
        return float(text)
    except ValueError:
        _fail(f"--orbit-stride must be auto or a number of degrees (got {text!r})")


def _explore_with_progress(run_explore, scene: str, kwargs: dict, quiet: bool = False) -> dict:
    """Run with a live line: scan cycle, targets done / traces, views, failures."""
    import contextlib

    from rich.console import Console
    from rich.live import Live

    console = Console(stderr=True)
    state = {"cycle": 0, "traces": 0, "completed": 0, "views": 0, "failed": 0, "last": "sweep"}

    def line() -> str:
        cap = kwargs.get("max_scan_cycles")
        return (f"cycle {state['cycle']}{f'/{cap}' if cap else ''}  traces {state['completed']} completed / "
                f"{state['traces']}  views {state['views']}  failures {state['failed']}  [{state['last']}]")

    live = Live(line(), console=console, refresh_per_second=4, transient=True)
    with (contextlib.nullcontext() if quiet else live):
        def on_event(event, explorer) -> None:
            d = event.detail
            if event.kind == "sweep":
                state["cycle"] = d.get("cycle", state["cycle"])
            elif event.kind == "trace":
                state["traces"] += 1
                state["completed"] += d.get("status") == "completed"
                state["failed"] += d.get("status") == "failed"
                state["views"] += len(d.get("views", ()))
            state["last"] = f"{event.kind} {d.get('label') or d.get('trace') or ''}".strip()
            live.update(line())

        result = run_explore(scene, on_event=on_event, **kwargs)
    return _print_summary(result, quiet)


def _print_summary(result, quiet: bool = False) -> dict:
    summary = result.summary()
    if not quiet:
        typer.echo(f"run {summary['run']}: {summary['traces']} traces, {summary['steps']} steps, "
                   f"{summary['wall_s']:.0f} s -> {result.folder}")
        if result.video is not None:
            typer.echo(f"video: {result.video}")
        if result.score is not None:
            typer.echo(f"completeness vs the frozen manifest ({summary['targets']} targets, {summary['mode']}, "
                       f"{summary['scorer']}): object {summary['object']:.3f}  view {summary['view']:.3f}  "
                       f"path {summary['path']:.3f}  log {summary['log']:.3f}")
            if "heading_object" in summary:
                typer.echo(f"  (crediting views by camera heading alone: object {summary['heading_object']:.3f}  "
                           f"view {summary['heading_view']:.3f})")
        if summary.get("model_calls"):
            typer.echo(_usage_line(summary))
    return summary


def _usage_line(s: dict) -> str:
    return (f"model {s['model']}: {s['model_calls']} calls for {s['decisions']} decisions, {s['tokens_in']:,} tokens in "
            f"/ {s['tokens_out']:,} out, ${s['cost_usd']:.4f}; {s['fallbacks']} decisions fell back to rules"
            + (f"; {s['replay_mismatches']} replay mismatches" if s.get("replay_mismatches") else ""))


@app.command()
def reproduce(
    base_run: Path = typer.Argument(..., help="the baseline run folder (its EKB is what the reproduction knows)"),
    out: Path = typer.Option(..., help="the run folder to write (must be new or empty)"),
    scene: Optional[str] = typer.Option(None, help="the version to reproduce on: a built-in scene or version "
                                                   "(living-room@rearranged), an app id or a spec path (default: "
                                                   "the baseline's own app)"),
    budget: Optional[int] = typer.Option(None, help="step budget (default: as many steps as the baseline spent)"),
    brain: str = typer.Option("rules", help=BRAIN_HELP),
    api_base: Optional[str] = typer.Option(None, "--api-base", help="an OpenAI-compatible server for llm:openai/NAME"),
    mock_model: Optional[str] = typer.Option(None, "--mock-model", help="rules: script the llm brain's model offline"),
    detector: DetectorChoice = typer.Option("yolo", help="yolo (the shipped weights) or oracle (upper-bound ablation only)"),
    seed: int = typer.Option(0, help="the run's seed (the app's reset)"),
    video: bool = typer.Option(True, "--video/--no-video", help="a 5 FPS video of the run (run.mp4)"),
    as_json: bool = typer.Option(False, "--json", help="print the summary as JSON"),
) -> None:
    """Re-obtain a baseline run's objects and views on the same or a changed version (the paper's RQ3).

    Plans a tour over the baseline EKB's objects, re-takes each view for real from the stands the
    baseline used, records what is missing, unreachable or new, and writes a run folder of its own
    (``reproducedFrom`` the baseline) that scores, queries and diffs like any run."""
    import json

    from .reproduction import reproduce as run_reproduce

    the_brain = _make_brain(brain, api_base, mock_model, "plan")
    result = run_reproduce(base_run, scene, out=out, budget=budget, brain=the_brain, detector=detector.value,
                           seed=seed, video=video)
    summary = result.summary()
    if as_json:
        typer.echo(json.dumps(summary, indent=2))
        return
    typer.echo(f"run {summary['run']}: reproduced {summary['known']} known objects of {summary['reproduced_from']} "
               f"in {summary['steps']} steps ({summary['wall_s']:.0f} s) -> {result.run.folder}")
    typer.echo("  " + ", ".join(f"{k} {v}" for k, v in summary["outcomes"].items()) + f"; added {summary['added']}")
    if result.run.score is not None:
        typer.echo(f"completeness vs the frozen manifest ({summary['targets']} targets, {summary['scorer']}): "
                   f"object {summary['object']:.3f}  view {summary['view']:.3f}")


@app.command()
def demo(out: Path = typer.Option(Path("out/demo"), help="the run folder (an earlier run folder there is replaced; "
                                                        "anything else is refused)"),
         scene: str = typer.Option("living-room", help="a built-in scene"),
         detector: DetectorChoice = typer.Option("yolo", help="yolo (the shipped weights) or oracle"),
         cycles: Optional[int] = typer.Option(30, help="a cap on scan cycles; 0: none"),
         width: int = typer.Option(640, help="frame width in pixels"),
         height: int = typer.Option(360, help="frame height in pixels")) -> None:
    """The main job on the embedded world: a complete exploration, scored against the frozen manifest."""
    from .runner import explore as run_explore

    _explore_with_progress(run_explore, scene, dict(out=out, detector=detector.value, max_scan_cycles=cycles or None,
                                                    width=width, height=height, replace=True))


detector = typer.Typer(no_args_is_help=True, rich_markup_mode=None, help="Build the detector's dataset and train it.")
app.add_typer(detector, name="detector")


@detector.command("dataset")
def detector_dataset(
    out: Path = typer.Option(..., help="dataset folder (YOLO layout, data.yaml)"),
    images: int = typer.Option(1000, help="frames to render (train + val)"),
    seed: int = typer.Option(0, help="the layouts' and cameras' seed"),
    val_fraction: float = typer.Option(0.15, help="share of frames from held-out layouts"),
    builtin_share: float = typer.Option(0.3, help="share of training frames from the six built-in scenes"),
    places_share: float = typer.Option(0.0, help="share of the randomised layouts drawn from the wider generator "
                                                 "of places (cafés, offices, garages, plazas, streets, ...)"),
) -> None:
    """Render oracle-labelled frames from the built-in scenes and randomised layouts."""
    from rich.progress import Progress

    from .training.dataset import build_dataset

    with Progress() as bar:
        task = bar.add_task("rendering", total=images)
        info = build_dataset(out, images, seed=seed, val_fraction=val_fraction, builtin_share=builtin_share,
                             places_share=places_share, progress=lambda done, total: bar.update(task, completed=done))
    typer.echo(f"{info.images['train']} train / {info.images['val']} val frames, "
               f"{info.boxes['train']} / {info.boxes['val']} boxes -> {Path(out) / 'data.yaml'}")


@detector.command("doom-dataset")
def detector_doom_dataset(
    out: Path = typer.Option(..., help="dataset folder (YOLO layout, data.yaml)"),
    train_per_map: int = typer.Option(80, help="frames from each training map (freedoom1 E1M1-E3M9)"),
    val_per_map: int = typer.Option(30, help="frames from each validation map (freedoom1 E4M1-E4M9)"),
    seed: int = typer.Option(0, help="the poses' seed"),
) -> None:
    """Render Doom frames labelled from ViZDoom's label buffer (freedoom2's maps are never rendered: held out)."""
    from rich.progress import Progress

    from .training.doom_dataset import build_doom_dataset

    with Progress() as bar:
        task = bar.add_task("rendering", total=None)
        info = build_doom_dataset(out, train_per_map=train_per_map, val_per_map=val_per_map, seed=seed,
                                  progress=lambda done, total: bar.update(task, completed=done, total=total))
    typer.echo(f"{info.images['train']} train / {info.images['val']} val frames, "
               f"{info.boxes['train']} / {info.boxes['val']} boxes -> {Path(out) / 'data.yaml'}")


@detector.command("train")
def detector_train(
    data: Path = typer.Option(..., help="dataset folder made by `detector dataset`"),
    out: Path = typer.Option(Path("runs/detector"), help="training folder; best weights at OUT/best.pt"),
    model: str = typer.Option("yolo11n.yaml", help="model yaml (from scratch) or .pt to fine-tune"),
    epochs: int = typer.Option(30, help="training epochs"),
    imgsz: int = typer.Option(512, help="training image size in pixels"),
    batch: int = typer.Option(16, help="images per batch"),
    time_h: Optional[float] = typer.Option(None, help="wall-clock budget in hours (overrides epochs)"),
    seed: int = typer.Option(0, help="the training seed"),
    optimizer: str = typer.Option("auto", help="auto, SGD, AdamW, ..."),
    lr0: Optional[float] = typer.Option(None, help="initial learning rate"),
    warmup_epochs: float = typer.Option(3.0, help="learning-rate warm-up; 0 when fine-tuning a .pt"),
) -> None:
    """Train the YOLO detector with ultralytics on the CPU (offline, no pretrained weights)."""
    from .training.train import TrainConfig, train_detector

    result = train_detector(data, out, TrainConfig(model=model, epochs=epochs, imgsz=imgsz, batch=batch,
                                                   time_h=time_h, seed=seed, optimizer=optimizer, lr0=lr0,
                                                   warmup_epochs=warmup_epochs))
    keys = ("metrics/mAP50(B)", "metrics/mAP50-95(B)", "metrics/recall(B)")
    summary = ", ".join(f"{k.split('/')[1]} {result.metrics[k]:.3f}" for k in keys if k in result.metrics)
    typer.echo(f"{result.epochs_run} epochs: {summary} -> {result.weights}")


@detector.command("export")
def detector_export(
    weights: Path = typer.Option(..., help="trained .pt weights"),
    out: Optional[Path] = typer.Option(None, help="ONNX file to write (default: next to the weights)"),
) -> None:
    """Export weights to ONNX for onnxruntime (runs use an export cached by checksum on their own)."""
    from .perception.export import export_onnx

    path = export_onnx(weights, out or weights.with_suffix(".onnx"))
    typer.echo(f"{weights} -> {path} ({path.stat().st_size / 1e6:.1f} MB)")


manifest_cli = typer.Typer(no_args_is_help=True, rich_markup_mode=None, help="Draft and freeze evaluation manifests (`score` checks a run "
                                                        "against a frozen one).")
app.add_typer(manifest_cli, name="manifest")


@manifest_cli.command("draft")
def manifest_draft(scene: str = typer.Argument(..., help="built-in scene, scene@version, spec .yaml, or a Doom "
                                                         "map (doom:freedoom2/MAP01)"),
                   out: Path = typer.Option(..., help="draft manifest to write (YAML)")) -> None:
    """Draft a manifest from ground truth: visible objects and reachable orbit sides."""
    from .evaluation.manifest import draft_manifest, save_manifest

    if scene.startswith("doom:"):
        from .evaluation.doom_manifest import draft_doom_manifest

        m = draft_doom_manifest(scene.split(":", 1)[1])
    else:
        m = draft_manifest(scene)
    save_manifest(m, out)
    typer.echo(f"{len(m.targets)} targets, {len(m.excluded)} excluded -> {out} (review it, then `manifest freeze`)")


@manifest_cli.command("freeze")
def manifest_freeze(draft: Path = typer.Argument(..., help="a reviewed draft"),
                    out: Optional[Path] = typer.Option(None, help="frozen manifest (default: overwrite the draft)"),
                    notes: Optional[str] = typer.Option(None, help="review notes to record")) -> None:
    """Freeze a reviewed draft: stamp the checksum scoring verifies."""
    from .evaluation.manifest import freeze, load_manifest, save_manifest

    m = freeze(load_manifest(draft, verify=False), notes)
    save_manifest(m, out or draft)
    typer.echo(f"frozen {m.ref}: {len(m.targets)} targets, {m.checksum} -> {out or draft}")


@app.command("doom-version")
def doom_version(
    ref: str = typer.Argument(..., help="a Doom map: freedoom2/MAP01 or PATH.wad/MAP03"),
    version: str = typer.Argument(..., help="the new version's name: doom:REF@VERSION"),
    remove: list[str] = typer.Option([], help="a thing to remove, by the oracle's id (stimpack_1)"),
    move: list[str] = typer.Option([], help="ID:DX,DZ: a thing to move, by metres east and north"),
    swap: list[str] = typer.Option([], help="ID:CLASS: a thing to replace by another class (Medikit)"),
) -> None:
    """Write a changed version of a Doom map (things removed, moved, swapped) for regression tests."""
    from .doom.edit import write_version
    from .oracle.doom import DoomOracle

    def pair(text: str, what: str) -> tuple[str, str]:
        tid, sep, rest = text.partition(":")
        if not sep or not rest:
            raise typer.BadParameter(f"--{what} {text!r}: write ID:{'DX,DZ' if what == 'move' else 'CLASS'}")
        return tid, rest

    moves = {}
    for text in move:
        tid, rest = pair(text, "move")
        try:
            dx, dz = (float(v) for v in rest.split(","))
        except ValueError:
            raise typer.BadParameter(f"--move {text!r}: DX,DZ must be two numbers (metres)") from None
        moves[tid] = (dx, dz)
    oracle = DoomOracle(ref, 160, 90)
    try:
        things = {o.id: (o.position[0], o.position[2]) for o in oracle.objects()}
    finally:
        oracle.close()
    try:
        path = write_version(ref, version, things=things, remove=remove, move=moves,
                             swap=dict(pair(t, "swap") for t in swap))
    except ExploreAIError as exc:
        raise typer.BadParameter(str(exc)) from exc
    typer.echo(f"doom:{ref}@{version}: {len(remove)} removed, {len(moves)} moved, {len(swap)} swapped -> {path}")


@app.command("inject")
def inject_changes(
    scene: str = typer.Argument(..., help="built-in scene (bar, bar@missing-stool), a spec .yaml to derive from, or a "
                                          "Doom map (doom:freedoom2/MAP01)"),
    out: Path = typer.Option(..., help="the derived spec to write (.yaml); its ground truth goes beside it "
                                       "(same stem, .truth.json). A Doom map: the ground truth (NAME.truth.json); "
                                       "the version doom:MAP@NAME goes to the versions folder"),
    seed: int = typer.Option(0, help="the draw's seed: the same arguments write byte-identical files"),
    count: Optional[int] = typer.Option(None, help="changes to inject (kept 2 m apart; default 7, a Doom map 3)"),
    kinds: Optional[str] = typer.Option(None, help="comma-separated kinds, drawn round-robin: block, lose-view, "
                                                   "move, swap, add, remove, benign (default: all; a Doom map: "
                                                   "move, swap, remove)"),
) -> None:
    """Inject changes whose regressions are known: a derived scene version and its ground truth
    (see docs/regressions.md)."""
    if scene.startswith("doom:"):
        from .evaluation.doom_inject import DOOM_KINDS, inject_doom, write_doom_injection

        from .errors import InjectionError

        name = out.name[:-len(".truth.json")]
        if not out.name.endswith(".truth.json") or not name:
            raise InjectionError("out", "a Doom map's injection writes its ground truth: name a NAME.truth.json "
                                        "(the version is doom:MAP@NAME)", str(out))
        chosen = tuple(k.strip() for k in kinds.split(",")) if kinds else DOOM_KINDS
        injection = inject_doom(scene, seed=seed, count=3 if count is None else count, kinds=chosen, version=name)
        app_id, truth = write_doom_injection(injection, out)
        made = [c["kind"] for c in injection.changes]
        summary = ", ".join(f"{k} {made.count(k)}" for k in injection.kinds if k in made)
        typer.echo(f"{len(made)} changes to {injection.ref} ({summary}), {len(made)} expected regressions -> "
                   f"{app_id}, {truth}")
        return
    from .evaluation.inject import KINDS, check_out, inject, parse_kinds, write_injection

    check_out(out)
    injection = inject(scene, seed=seed, count=7 if count is None else count,
                       kinds=parse_kinds(kinds if kinds is not None else KINDS), version=out.stem)
    spec_path, truth = write_injection(injection, out)
    made = [c.kind for c in injection.changes]
    summary = ", ".join(f"{k} {made.count(k)}" for k in injection.kinds if k in made)
    flagged = sum(len(c.expected) for c in injection.changes)
    typer.echo(f"{len(made)} changes to {injection.scene} ({summary}), {flagged} expected regressions -> "
               f"{spec_path}, {truth}")


@app.command()
def score(run_dir: Path = typer.Argument(..., help="a run folder"),
          manifest: Optional[Path] = typer.Option(None, help="frozen manifest (default: manifests/<scene>.yaml)"),
          scene: Optional[Path] = typer.Option(None, help="the spec file the run explored, when it has moved "
                                                          "(default: the path the run recorded)"),
          audit: bool = typer.Option(False, "--audit", help="per target: which views were credited, and why "
                                                            "each other view was refused"),
          heading_only: bool = typer.Option(False, "--heading-only", help="credit views by camera heading alone "
                                                                          "(the old scorer; no ground truth used)"),
          as_json: bool = typer.Option(False, "--json", help="print JSON"),
          detail: bool = typer.Option(False, help="per-target rows")) -> None:
    """Object / view / path / log completeness of a run against a frozen manifest.

    World runs are audited: a side counts only where re-rendering the view's recorded camera
    pose shows the target in its recorded box, from that side (see docs/evaluation.md). Runs of
    other apps (doom:, thor:) are scored by heading (``--audit`` refuses them)."""
    import json

    from .ekb import load
    from .evaluation.manifest import load_manifest
    from .evaluation.score import score as score_run

    ekb = load(run_dir)
    path = manifest or _default_manifest(ekb)
    m = load_manifest(path)
    checks = ()
    world = str(ekb.run.get("appId", "")).startswith("world:") or scene is not None
    if heading_only or (not world and not audit):  # other apps: nothing to re-render views with here
        result = score_run(ekb, m)
        scorer = "heading-only" if heading_only else \
            f"heading-only: {ekb.run.get('appId', '?')} has no ground truth to audit views against here"
    else:
        from .evaluation.audit import audit as audit_run, oracle_for_run

        try:
            oracle = oracle_for_run(ekb, scene)
        except ExploreAIError as exc:
            raise typer.BadParameter(f"{exc} (score it --heading-only)") from exc
        audited = audit_run(ekb, m, oracle)
        result, scorer, checks = audited.score, "audited", audited.checks
    if as_json:
        payload = {**result.summary(), "scorer": scorer}
        if detail:
            payload["detail"] = result.rows()
        if audit:
            payload["views"] = [_check_row(c) for c in checks]
        typer.echo(json.dumps(payload, indent=2))
        return
    s = result.summary()
    typer.echo(f"{ekb.run_id} vs {path}: {s['targets']} targets ({s['mode']}), {s['traces']} traces, {scorer}")
    typer.echo(f"object {s['object']:.3f}  view {s['view']:.3f}  path {s['path']:.3f}  log {s['log']:.3f}")
    if detail:
        _print_table(result.rows())
    if audit:
        _print_audit(result, checks)


def _default_manifest(ekb) -> Path:
    """The built-in frozen manifest of the run's scene version, or a usage error saying what to pass."""
    from .evaluation.manifest import manifest_path

    run = ekb.run
    scene, version = run.get("scene", ""), run.get("sceneVersion", "base")
    path = manifest_path(scene, version)
    if not path.exists():
        ref = scene if version == "base" else f"{scene}@{version}"
        raise typer.BadParameter(f"no built-in manifest for {ref!r}: give one (`exploreai manifest draft SPEC --out M`, "
                                 "review it, `exploreai manifest freeze M`)", param_hint="--manifest")
    return path


def _check_row(c) -> dict:
    return {"target": c.target, "trace": c.trace, "angle": c.angle, "side": c.side, "credited": c.credited,
            "reason": c.reason, "iou": round(c.iou, 3), "visible": round(c.visible, 3), "area": round(c.area, 5),
            "frame": c.frame_path, "recovered": c.recovered}


def _print_audit(result, checks) -> None:
    """Per target: its credited sides and each view's verdict."""
    by_target: dict[str, list] = {}
    for c in checks:
        by_target.setdefault(c.target, []).append(c)
    for t in result.detail:
        mark = "complete" if t.completed else "INCOMPLETE"
        head = f"{t.target} ({t.category}): {t.views_captured}/{t.views_required} {mark}"
        typer.echo(head + ("" if t.trace else "  (no trace matched)"))
        for c in by_target.get(t.target, []):
            verdict = "credited" if c.credited else "refused "
            side = f"shows {c.side}" if c.side else "side ?"
            why = "" if c.credited else f": {c.reason}"
            typer.echo(f"    {verdict} {c.angle:>5} view ({side}, IoU {c.iou:.2f}, visible {c.visible:.0%}) "
                       f"{c.frame_path}{why}")


@app.command()
def views(run_dir: Path = typer.Argument(..., help="a run folder"),
          target: str = typer.Option(..., help="a manifest target id (see `score --audit`)"),
          out: Path = typer.Option(..., help="the contact sheet to write (PNG)"),
          manifest: Optional[Path] = typer.Option(None, help="frozen manifest (default: manifests/<scene>.yaml)"),
          scene: Optional[Path] = typer.Option(None, help="the spec file the run explored, when it has moved"),
          refused: bool = typer.Option(False, "--refused", help="also the views the audit refused")) -> None:
    """A contact sheet of a target's credited views: the crop, the full frame with its box, the side."""
    from .ekb import load
    from .evaluation.audit import audit as audit_run, oracle_for_run
    from .evaluation.manifest import load_manifest
    from .evaluation.sheet import contact_sheet

    ekb = load(run_dir)
    m = load_manifest(manifest or _default_manifest(ekb))
    if target not in {t.id for t in m.targets}:
        raise typer.BadParameter(f"{target!r} is not a target of {m.source} (its targets: "
                                 f"{', '.join(t.id for t in m.targets[:12])}{', ...' if len(m.targets) > 12 else ''})",
                                 param_hint="--target")
    audited = audit_run(ekb, m, oracle_for_run(ekb, scene))
    chosen = [c for c in audited.checks if c.target == target and (c.credited or refused)]
    n = contact_sheet(ekb.folder, chosen, out, title=f"{ekb.run_id}: {target}")
    typer.echo(f"{n} views of {target} -> {out}")


@app.command()
def query(run_dir: Path = typer.Argument(..., help="a run folder"),
          sparql: Optional[str] = typer.Argument(None, help="a read-only SPARQL query"),
          preset: Optional[str] = typer.Option(None, help="a preset: lost-views, failed-paths, skips, ..."),
          category: Optional[str] = typer.Option(None, help="preset or --traces filter: only this category"),
          traces: bool = typer.Option(False, "--traces", help="list every trace (the DuckDB targets table)"),
          as_json: bool = typer.Option(False, "--json", help="print JSON records"),
          as_csv: bool = typer.Option(False, "--csv", help="print CSV")) -> None:
    """Query an EKB with SPARQL or a preset, or list its traces; prints a table (or JSON / CSV)."""
    from .ekb import PRESETS, load

    if (sparql is not None) + (preset is not None) + traces != 1:
        _fail("give one of: a SPARQL query, --preset NAME (presets: " + ", ".join(PRESETS) + "), --traces")
    ekb = load(run_dir)
    if traces:
        result = ekb.traces(category=category)
    else:
        result = ekb.preset(preset, category=category) if preset else ekb.query(sparql)
    if isinstance(result, bool):
        typer.echo("true" if result else "false")
    elif as_json:
        typer.echo(result.to_json(orient="records", indent=2))
    elif as_csv:
        typer.echo(result.to_csv(index=False).rstrip())
    else:
        _print_table(result.to_dict("records"), columns=list(result.columns))


def _print_table(rows: list[dict], columns: list[str] | None = None) -> None:
    from rich.console import Console
    from rich.table import Table

    columns = columns or (list(rows[0]) if rows else [])
    table = Table(*columns)
    import pandas as pd

    for row in rows:
        table.add_row(*("" if row[c] is None or row[c] is pd.NA or (isinstance(row[c], float) and row[c] != row[c])
                        else str(row[c]) for c in columns))
    Console(width=200).print(table)
    typer.echo(f"{len(rows)} rows")


def _app_id(scene: str) -> str:
    from .runner import _app_id as app_id

    return app_id(scene)


@app.command("evaluate-diff")
def evaluate_diff(scenes: str = typer.Option("all", help="comma-separated built-in scenes, or all"),
                  per_scene: int = typer.Option(20, help="injected changes per scene (in one derived version)"),
                  seed: int = typer.Option(0, help="the injection seed (scene i draws from seed + i)"),
                  runs: int = typer.Option(1, help="explorations of each version (a regression must hold in "
                                                   "every baseline-candidate pair)"),
                  jobs: int = typer.Option(2, help="explorations at once (processes)"),
                  out: Path = typer.Option(Path("out/evaluate-diff"), help="where runs, specs and reports go"),
                  recheck: bool = typer.Option(True, "--recheck/--no-recheck",
                                               help="re-check each diff's findings in both versions from the same "
                                                    "stands (exploreai.diff.recheck)"),
                  as_json: bool = typer.Option(False, "--json", help="print the per-scene results as JSON")) -> None:
    """Evaluate DiffEKBs: baselines, injected changes with ground truth, candidates, an unchanged
    re-run; prints per-category TP / FP / FN with precision and recall (the paper's table)."""
    import json
    import time

    from .evaluation.diffeval import evaluate_diff as run_eval, format_table
    from .world.loader import builtin_scenes

    names = builtin_scenes() if scenes == "all" else [s.strip() for s in scenes.split(",") if s.strip()]
    unknown = [n for n in names if n not in builtin_scenes()]
    if unknown:
        raise typer.BadParameter(f"unknown scene {unknown[0]!r}; built-in: {', '.join(builtin_scenes())}",
                                 param_hint="--scenes")
    if per_scene < 1 or runs < 1 or jobs < 1:
        raise typer.BadParameter("--per-scene, --runs and --jobs must be at least 1")
    t0 = time.perf_counter()
    results = run_eval(names, per_scene, seed, out, runs=runs, jobs=jobs, recheck=recheck,
                       log=lambda m: typer.echo(m, err=True))
    wall = time.perf_counter() - t0
    from dataclasses import asdict

    rows = [{"scene": r.scene, "table": r.score.table(), "unchanged_flags": r.unchanged_flags,
             "false_positives": r.score.false_positives, "benign_flags": r.score.benign_flags,
             "barriers_seen": r.score.barriers_seen, "outcomes": [asdict(o) for o in r.score.outcomes],
             "report": r.report_path, "runs_s": round(r.runs_s, 1)} for r in results]
    (out / "results.json").write_text(json.dumps({"scenes": names, "per_scene": per_scene, "seed": seed, "runs": runs,
                                                  "recheck": recheck,
                                                  "table": format_table(results), "wall_s": round(wall, 1),
                                                  "results": rows}, indent=2) + "\n")
    if as_json:
        typer.echo(json.dumps(rows, indent=2))
    else:
        typer.echo(format_table(results))
    typer.echo(f"wall time {wall / 60:.1f} min; reports under {out / 'reports'}")


from .cli_diff import register as _register_diff  # noqa: E402 (diff, approve)

def _recheck(*args, **kw):
    from .rechecking import recheck

    return recheck(*args, **kw)


_register_diff(app, _recheck)

from .cli_ablate import register as _register_ablate  # noqa: E402 (ablate)

_register_ablate(app, _make_brain, _print_table)


from .cli_serve import register as _register_serve  # noqa: E402 (serve)

_register_serve(app)

from .cli_paper import register as _register_paper  # noqa: E402 (paper-tables)

_register_paper(app)


def main() -> None:
    try:
        app()
    except ExploreAIError as exc:
        typer.echo(f"error: {exc}", err=True)
        for note in getattr(exc, "__notes__", ()):
            typer.echo(f"  {note}", err=True)
        sys.exit(2)


if __name__ == "__main__":
    main()
