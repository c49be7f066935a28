"""One exploration run, end to end: app + detector + brain → Explorer → run folder, video, score.

This is the composition edge the CLI and ``exploreai.explore(...)`` share. It may pick the
oracle detector (an upper-bound ablation, never the default) and score against the frozen
manifest, because it sits outside the black-box packages; the Explorer itself never sees either.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from .errors import AppError, ExploreAIError

__all__ = ["RunResult", "TourResult", "drive", "explore", "explore_baseline", "prepare", "parse_task", "run_tour", "score_run", "audit_run",
           "DETECTORS"]

_log = logging.getLogger(__name__)

DETECTORS = ("yolo", "oracle")
VIDEO_FPS = 5.0

@dataclass(frozen=True)
class RunResult:
    """What a run left behind: its folder, the loaded EKB and (for built-in scenes) its score."""

    folder: Path
    ekb: object  # exploreai.ekb.EKB
    score: object | None  # exploreai.evaluation.Score, when a frozen manifest exists for the scene
    video: Path | None
    steps: int
    wall_s: float
    audit: object | None = None  # exploreai.evaluation.audit.Audit: ``score`` is its audited score

    def summary(self) -> dict:
        out = {"run": self.ekb.run_id, "folder": str(self.folder), "traces": len(self.ekb.traces()),
               "steps": self.steps, "wall_s": round(self.wall_s, 1), "end": self.ekb.run.get("endReason", "")}
        usage = self.ekb.model_usage()
        if usage["model_calls"]:
            out.update({"model": self.ekb.run.get("model", ""), **usage, "cost_usd": round(usage["cost_usd"], 6)})
        if self.score is not None:
            out.update({k: round(v, 4) if isinstance(v, float) else v for k, v in self.score.summary().items()})
            out["scorer"] = "audited" if self.audit is not None else "heading-only"
        if self.audit is not None:
            h = self.audit.heading_only.summary()
            out.update({"heading_object": h["object"], "heading_view": h["view"]})
        return out

def parse_task(task: str) -> str:
    """``complete`` → "" (complete exploration); ``target:QUERY`` or plain text → the query."""
    text = (task or "").strip()
    if text in ("", "complete"):
        return ""
    if text.startswith("target:"):
        query = text[len("target:"):].strip()
        if not query:
            raise ExploreAIError(f"task {task!r}: give the query after 'target:' (e.g. 'target:inspect cars')")
        return query
    return text

def _app_id(scene: str) -> str:
    """An app id: as given (``world:bar``), a built-in scene's (``world:bar``), or a spec file's by
    its absolute path (so the run can be scored, and its ground truth found, from anywhere)."""
    if ":" in scene and not Path(scene).exists():
        return scene
    if scene.endswith((".yaml", ".yml")) or "/" in scene:
        return f"world:{Path(scene).resolve()}"
    return f"world:{scene}"

def make_detector(kind, app):
    """A detector by name (``"yolo"``, ``"oracle"`` for the unwrapped world ``app``) or as given."""
    if not isinstance(kind, str):
        return kind  # a Detector instance
    if kind == "yolo":
        from .perception import YoloDetector
        from .perception.detector import weights_for

        # a Doom map (in-process or served over the bridge) gets the Doom detector
        return YoloDetector(weights_for(app.info.app_id) if app is not None else None)
    if kind == "oracle":
        from .evaluation.oracle_detector import OracleDetector
        from .oracle import oracle_for

        from .doom.app import DoomApp

        if isinstance(app, DoomApp):  # a Doom map: its label buffer, its things' categories
            from .oracle.doom import TARGET_CATEGORIES, DoomOracle

            return OracleDetector(DoomOracle.for_app(app), classes=TARGET_CATEGORIES)
        return OracleDetector(oracle_for(app))
    raise ExploreAIError(f"detector {kind!r}: choose one of {', '.join(DETECTORS)} (or pass a Detector)")

def _brain(name):
    if not isinstance(name, str):
        return name
    from .brain import make_brain

    return make_brain(name)

@dataclass
class Prepared:
    """An Explorer ready to step, and what closes the run (its folder's writers, the app).
    Use it as a context manager, or call :meth:`close` when the steps are done."""

    explorer: object
    app: object
    sink: object  # exploreai.runfolder.FolderSink
    owns_app: bool
    detector: object = None  # the detector the run made (an oracle detector may hold a game of its own)

    def close(self) -> Path | None:
        """Wait for the run folder's images, metrics and video; close the app if the run made it.
        Returns the video's path (None when no video was made)."""
        from .runfolder import close_all

        video, *_ = close_all(self.sink.close, self.app.close if self.owns_app else (lambda: None),
                              getattr(self.detector, "close", None) or (lambda: None))
        return video

    def __enter__(self) -> "Prepared":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def prepare(app="living-room", *, out: str | Path, task: str = "complete", brain="rules", detector="yolo",
            grouped: bool = True, max_scan_cycles: int | None = 30, step_budget: int = 6000, seed: int = 0,
            ablate: str | None = None, width: int = 640, height: int = 360, video: bool = True,
            run_id: str | None = None, depth: bool = True, max_wall_s: float | None = None,
            replace: bool = False, plan=None, orbit_stride_deg: float | None = 10.0,
            return_to_scan: bool = True) -> Prepared:
    """Build the Explorer for a run without starting it (the step API: ``prepare(...).explorer.steps()``).

    ``out`` must be new or empty; with ``replace``, an earlier run folder there is deleted first
    (anything else is refused). ``plan``: an :class:`~exploreai.exploration.reproduce.Plan` from a
    baseline run makes it a reproduction (:class:`~exploreai.exploration.reproduce.Reproducer`)."""
    from .app import StreamFrames, make
    from .brain import ablate as ablated
    from .exploration.engine import ExploreConfig, Explorer
    from .runfolder import FolderSink, claim_folder

    # every argument checked before anything is made or an earlier run folder replaced
    query, the_brain = parse_task(task), _brain(brain)
    ablated(the_brain, ablate)
    if isinstance(detector, str) and detector not in DETECTORS:
        make_detector(detector, None)  # raises, naming the choices
    config = ExploreConfig(query=query, grouped=grouped, max_scan_cycles=max_scan_cycles, step_budget=step_budget,
                           seed=seed, ablate=ablate, run_id=run_id or Path(out).name, max_wall_s=max_wall_s,
                           orbit_stride_deg=orbit_stride_deg, return_to_scan=return_to_scan)
    out = claim_folder(out, replace=replace)
    owns = isinstance(app, str)
    if owns:
        app_id = _app_id(app)
        # the embedded world offers a depth image, as AI2-THOR and most engines do: a tester uses it
        extra = {"depth": depth} if app_id.startswith(("world:", "bridge:", "thor:", "doom:")) else {}
        world = make(app_id, width=width, height=height, **extra)
    else:
        world = app
    try:
        det = make_detector(detector, world)  # the oracle needs the unwrapped app
        sink = FolderSink(out, VIDEO_FPS if video else None)
    except BaseException:
        if owns:
            world.close()
        raise
    driven = StreamFrames(world, sink.frame) if video else world
    if plan is None:
        explorer = Explorer(driven, det, the_brain, config, sink=sink)
    else:
        from .exploration.reproduce import Reproducer

        explorer = Reproducer(driven, det, the_brain, plan, config, sink=sink)
    return Prepared(explorer, world, sink, owns, det if isinstance(detector, str) else None)

def drive(run: Prepared, on_event: Callable | None = None) -> tuple[int, Path | None]:
    """Step a prepared run to its end (``on_event(event, explorer)`` after each decision) and close
    it; returns the steps it spent and its video's path. A run that fails is closed too: its own
    error is the one raised, a failed close noted on it."""
    steps = 0
    try:
        for event in run.explorer.steps():
            if event.kind == "done":
                steps = event.detail.get("steps", 0)
            if on_event is not None:
                on_event(event, run.explorer)
    except BaseException as exc:
        try:
            run.close()
        except Exception as close_exc:
            exc.add_note(f"closing the run folder also failed: {type(close_exc).__name__}: {close_exc}")
        else:
            if isinstance(exc, AppError) and getattr(run.explorer, "recorded", False):
                exc.add_note(f"what the run recorded before the app failed is in {run.sink.folder} "
                             "(its EKB loads; the failure is on the run, endReason app_failed)")
        raise
    return steps, run.close()


def explore(app="living-room", *, out: str | Path, task: str = "complete", brain="rules", detector="yolo",
            grouped: bool = True, max_scan_cycles: int | None = 30, step_budget: int = 6000, seed: int = 0,
            ablate: str | None = None, width: int = 640, height: int = 360, video: bool = True,
            manifest: str | Path | None = None, on_event: Callable | None = None,
            run_id: str | None = None, depth: bool = True, max_wall_s: float | None = None,
            replace: bool = False, orbit_stride_deg: float | None = 10.0, return_to_scan: bool = True) -> RunResult:
    """Run a whole exploration and return its folder, EKB and score.

    ``app`` is a built-in scene (``"bar"``, ``"cabin@blocked-door"``), an app id, a scene spec path
    or an :class:`~exploreai.app.App`. ``out`` must be new or empty (``replace``: an earlier run
    folder there is deleted first). ``task`` is ``"complete"`` or ``"target:check the shelf
    bottles"``. ``detector`` is ``"yolo"`` (the shipped weights), ``"oracle"`` (upper bound,
    ablation only) or a Detector. The score uses the scene's frozen manifest when there is one
    (or ``manifest``).
    """
    import time

    t0 = time.perf_counter()
    run = prepare(app, out=out, task=task, brain=brain, detector=detector, grouped=grouped,
                  max_scan_cycles=max_scan_cycles, step_budget=step_budget, seed=seed, ablate=ablate,
                  width=width, height=height, video=video, run_id=run_id, depth=depth, max_wall_s=max_wall_s,
                  replace=replace, orbit_stride_deg=orbit_stride_deg, return_to_scan=return_to_scan)
    steps, video_path = drive(run, on_event)
    from .ekb import load

    ekb = load(out)
    scored, audited = _score_and_audit(ekb, manifest, None)
    result = RunResult(Path(out), ekb, scored, video_path, steps, time.perf_counter() - t0, audited)
    _log.info("run %s: %s", out, result.summary())
    return result

def explore_baseline(app="living-room", *, out: str | Path, explorer: str = "frontier", detector="yolo",
                     frame_budget: int = 6000, seed: int = 0, width: int = 640, height: int = 360,
                     depth: bool = True, manifest: str | Path | None = None, run_id: str | None = None,
                     replace: bool = False, checkpoints: dict[int, str | Path] | None = None) -> RunResult:
    """A baseline tester instead of the agent (``explorer``: random, sweep or frontier; see
    :mod:`exploreai.exploration.baselines`), scored as :func:`explore` scores the agent.
    ``checkpoints``: {frames: folder}: the run's EKB as it stood after that many frames, each
    written as a run folder of its own (what the same run would have left with that budget)."""
    import time

    from .app import make
    from .ekb import load
    from .exploration.baselines import EXPLORERS, BaselineConfig, BaselineExplorer
    from .runfolder import FolderSink, claim_folder

    if explorer not in EXPLORERS:
        raise ExploreAIError(f"explorer {explorer!r}: choose one of agent, {', '.join(EXPLORERS)}")
    if isinstance(detector, str) and detector not in DETECTORS:
        make_detector(detector, None)
    late = sorted(f for f in (checkpoints or {}) if not 0 < f < frame_budget)
    if late:
        raise ExploreAIError(f"checkpoints: {late[0]} frames is not below the frame budget ({frame_budget})")
    t0 = time.perf_counter()
    out = claim_folder(out, replace=replace)
    extra_dirs = {f: claim_folder(d, replace=replace) for f, d in (checkpoints or {}).items()}
    owns = isinstance(app, str)
    world = make(_app_id(app), width=width, height=height,
                 **({"depth": depth} if _app_id(app).startswith(("world:", "bridge:", "thor:", "doom:")) else {})) \
        if owns else app

    def write(folder):
        def sink_kb(kb, images):
            sink = FolderSink(folder)
            for path, rgb in images:
                sink.image(path, rgb)
            sink.checkpoint(kb)
            sink.close()
        return sink_kb

    try:
        det = make_detector(detector, world)
        sink = FolderSink(out)
        config = BaselineConfig(explorer, frame_budget, seed, run_id or out.name, checkpoints=tuple(extra_dirs))
        baseline = BaselineExplorer(world, det, config, sink,
                                    on_budget=lambda frames, kb, images: write(extra_dirs[frames])(kb, images))
        try:
            baseline.run()
        finally:
            sink.close()
            if isinstance(detector, str) and hasattr(det, "close"):
                det.close()
    finally:
        if owns:
            world.close()
    ekb = load(out)
    scored, audited = _score_and_audit(ekb, manifest, None)
    return RunResult(Path(out), ekb, scored, None, baseline.steps_spent, time.perf_counter() - t0, audited)


def score_run(ekb, manifest: str | Path | None = None, scene: str | Path | None = None):
    """The score of a run against ``manifest`` or the frozen manifest of the run's scene (None when
    there is none): audited for runs of the embedded world (see :func:`audit_run`), heading-only
    for other apps, which have no ground truth to audit against."""
    scored, _ = _score_and_audit(ekb, manifest, scene)
    return scored


def audit_run(ekb, manifest: str | Path | None = None, scene: str | Path | None = None):
    """The :class:`~exploreai.evaluation.audit.Audit` of a world run (audited and heading-only
    scores, every view's check), or None when there is no manifest or no ground truth."""
    _, audited = _score_and_audit(ekb, manifest, scene)
    return audited


def _score_and_audit(ekb, manifest, scene):
    """``(score, audit)``: against ``manifest`` or the built-in frozen manifest of the run's scene
    (``(None, None)`` when there is none, or when that manifest describes other content than the
    run's build: a spec file of the user's own named like a built-in scene)."""
    from .evaluation import load_manifest, manifest_path, score
    from .evaluation.audit import audit, oracle_for_run

    run = ekb.run
    if manifest is None:
        path = manifest_path(run.get("scene", ""), run.get("sceneVersion", "base"))
        if not Path(path).exists():
            return None, None
        m = load_manifest(path)
        if run.get("buildSha256") and m.scene_sha256 and m.scene_sha256 != run.get("buildSha256"):
            _log.info("not scored: the built-in manifest %s describes other content than the run's build", path)
            return None, None
    else:
        m = load_manifest(manifest)
    if str(run.get("appId", "")).startswith("world:") or scene is not None:
        result = audit(ekb, m, oracle_for_run(ekb, scene))
        return result.score, result
    return score(ekb, m), None


@dataclass(frozen=True)
class TourResult:
    frames: int
    blocked: int
    frames_dir: Path | None
    video: Path | None


def run_tour(app, out_dir: str | Path | None = None, video: str | Path | None = None, config=None,
             fps: float = 5.0, frame_every: int = 6) -> TourResult:
    """The scripted tour (:func:`exploreai.exploration.tour.scripted_tour`) of ``app``: every
    ``frame_every``-th frame as a PNG under ``out_dir``, every frame into the video (streamed)."""
    from .exploration.tour import TourConfig, scripted_tour
    from .media import VideoWriter, write_png

    out = Path(out_dir) if out_dir is not None else None
    writer = VideoWriter(video, fps) if video is not None else None
    blocked = count = 0
    try:
        for obs in scripted_tour(app, config or TourConfig()):
            blocked += obs.blocked
            if out is not None and count % frame_every == 0:
                write_png(out / f"frame_{count:04d}.png", obs.rgb)
            if writer is not None:
                writer.write(obs.rgb)
            count += 1
    finally:
        path = writer.close() if writer is not None else None
    return TourResult(count, blocked, out, path)
