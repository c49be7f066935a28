"""Reproduction with an EKB in hand, end to end: a baseline run folder → a plan → a new run folder.

``plan_from_run(folder)`` reads what a reproduction may know from a baseline run's EKB (each
documented object's category, place, width, confirmed sides and the camera stands of its views;
the candidates it found nothing at; the ways its walks took) into an
:class:`~exploreai.exploration.reproduce.Plan`. ``reproduce(...)`` runs the
:class:`~exploreai.exploration.reproduce.Reproducer` on an app of the same scene (the same
version or a changed one) into a run folder of its own, scored like any run. Both read only the
baseline's records: this module is on the black-box side.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from .errors import ExploreAIError
from .exploration.plan import baseline_steps, load_run, plan_from_run

__all__ = ["plan_from_run", "reproduce", "ReproduceResult", "baseline_steps"]

@dataclass(frozen=True)
class ReproduceResult:
    """A reproduction's run (folder, EKB, score as any run has) and what became of each known object."""

    run: object  # exploreai.runner.RunResult
    plan: object  # exploreai.exploration.reproduce.Plan
    outcomes: dict[str, str]  # baseline trace id -> confirmed | moved | covered | missing | unreachable | lost | not_reached
    added: tuple[str, ...]  # trace ids of objects the baseline never had

    def summary(self) -> dict:
        counts: dict[str, int] = {}
        for o in self.outcomes.values():
            counts[o] = counts.get(o, 0) + 1
        return {**self.run.summary(), "reproduced_from": self.plan.run_id, "known": len(self.plan.known),
                "outcomes": dict(sorted(counts.items())), "added": len(self.added)}


def reproduce(base_run: str | Path, scene: str | None = None, *, out: str | Path, budget: int | None = None,
              brain="rules", detector="yolo", seed: int = 0, width: int = 640, height: int = 360,
              video: bool = True, depth: bool = True, replace: bool = False, run_id: str | None = None,
              spawn: dict | None = None, on_event: Callable | None = None, plan=None) -> ReproduceResult:
    """Reproduce the run in ``base_run`` on ``scene`` (a built-in scene or version, ``bar@missing-stool``,
    a spec file, an app id or an :class:`~exploreai.app.App` the caller closes; by default the
    baseline's own app) into ``out``, within ``budget``
    steps (by default as many as the baseline spent). ``spawn``: the world's spawn overrides
    (``spawn_jitter_m`` ...), as for a jittered benchmark run. Raises
    :class:`~exploreai.errors.RunFolderError` for a baseline folder that is no run and
    :class:`~exploreai.errors.ExploreAIError` for a scene other than the baseline's. ``plan``: what to
    reproduce, where not the whole of ``base_run``'s plan (a diff's re-check: a few of its objects,
    :mod:`exploreai.diff.recheck`)."""
    import time

    from .app import make
    from .runner import RunResult, _app_id, _score_and_audit, drive, prepare

    if plan is None:
        plan = plan_from_run(base_run)
    ekb = load_run(base_run)
    if budget is None:
        budget = max(1, baseline_steps(ekb))
    if budget <= 0:
        raise ExploreAIError(f"--budget: must be a positive number of steps (got {budget})")
    owns = scene is None or isinstance(scene, str)
    if owns:
        app_id = _app_id(scene) if scene else str(ekb.run.get("appId", ""))
        extra = {"depth": depth, **(spawn or {})} if app_id.startswith("world:") else {}
        app = make(app_id, width=width, height=height, **extra)
    else:  # an App the caller made (and closes)
        app, app_id = scene, scene.info.app_id
    t0 = time.perf_counter()
    try:
        name = app.info.name or app_id.split(":", 1)[-1].split("@")[0]
        if name != plan.scene:
            raise ExploreAIError(f"{base_run}: the baseline explored scene {plan.scene!r}, not {name!r} "
                                 f"({app_id}); reproduce a run on a version of its own scene")
        run = prepare(app, out=out, brain=brain, detector=detector, step_budget=budget, max_scan_cycles=None,
                      seed=seed, video=video, run_id=run_id, replace=replace, plan=plan)
        steps, video_path = drive(run, on_event)
        explorer = run.explorer
    finally:
        if owns:
            app.close()
    from .ekb import load

    new = load(out)
    scored, audited = _score_and_audit(new, None, None)
    result = RunResult(Path(out), new, scored, video_path, steps, time.perf_counter() - t0, audited)
    return ReproduceResult(result, plan, dict(explorer.outcomes), tuple(explorer.added))
