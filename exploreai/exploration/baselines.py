"""What a user would run instead of the agent: a monkey, a lawn-mower sweep, frontier exploration.

Each baseline drives the app with the same :class:`~.motion.Driver` (the same learned map, the
same bumps), runs the same detector on **every** frame it renders and feeds the same
:class:`~exploreai.perception.Tracker`; every frame in which the tracker confirms an object is a
view of it, as a tester who saves every frame would have. The EKB keeps, per object, the largest
confirmed view in each 30° of bearing round it (another frame from the same bearing shows no
side the kept one does not), with its camera pose and box, so the same scorer scores a baseline
as the engine: a side counts where the frame shows the target from that side. A baseline makes
no decision the engine's brain makes: no ranking, no approach, no orbit, no verification.

- ``random``: a seeded monkey: mostly 0.3 m steps forward, now and then a turn of 15–120°, a
  larger one after a bump.
- ``sweep``: a lawn-mower over the free space the tester has learned: stops 2 m apart in
  boustrophedon order over the known free cells, a 360° scan at each, more stops as the map grows.
- ``frontier``: nearest-frontier exploration (Yamauchi's, on the same map): walk to the nearest
  frontier, scan 360° there, until none is left.

Only what the black-box agent may use: frames, depth, pose, bumps.
"""

from __future__ import annotations

import math
import random
import time
from dataclasses import dataclass, field
from typing import Callable, Iterator

import numpy as np

from ..app import Action, App, StepLimit, opaque
from ..ekb import ExpectedViews, KnowledgeBase, ObjectTrace, RunInfo
from ..ekb.records import View
from ..errors import BudgetExhausted
from ..perception import Detector, Tracker, opaque_detector
from ..perception.signature import crop, signature
from ..sides import ANGLES, angle_diff, heading_to, nearest_side
from .goals import frontiers
from .mapkernels import FREE, WALKED
from .motion import Driver
from .views import camera_of

__all__ = ["EXPLORERS", "BaselineConfig", "Recorder", "BaselineExplorer", "BIN_DEG", "MIN_SIGHTINGS"]

EXPLORERS = ("random", "sweep", "frontier")
BIN_DEG = 30.0  # one kept view per object per this much bearing
MIN_SIGHTINGS = 2  # an object seen in one frame only is not recorded (a flicker of the detector)
MIN_AREA = 0.0004  # the paper's minimum box area: smaller detections are not views


@dataclass(frozen=True)
class BaselineConfig:
    explorer: str = "frontier"
    frame_budget: int = 6000  # inputs sent to the app (each renders one frame)
    seed: int = 0
    run_id: str = "run"
    scan_turns: int = 12  # a 360° scan's turns (the engine's sweep: 12 × 30°)
    stop_spacing_m: float = 2.0  # the sweep's lane and stop spacing
    #: budgets below ``frame_budget`` at which the run's EKB so far is handed to ``on_budget``:
    #: what the same run would have recorded with that budget (a baseline never plans on it)
    checkpoints: tuple[int, ...] = ()


@dataclass
class _Kept:
    rgb_crop: np.ndarray
    box: tuple[float, float, float, float]
    confidence: float
    camera: tuple[float, float, float, float, float]
    step: int
    t_s: float
    area: float


@dataclass
class Recorder:
    """Every frame through the detector and the tracker; per candidate, the best view per bearing bin."""

    detector: Detector
    tracker: Tracker = field(default_factory=Tracker)
    kept: dict[str, dict[int, _Kept]] = field(default_factory=dict)
    frames: int = 0
    t0: float = field(default_factory=time.perf_counter)

    def observe(self, obs, step: int) -> None:
        self.frames += 1
        w, h = obs.size
        found = [d for d in self.detector.detect(obs) if d.area_ratio(w, h) >= MIN_AREA]
        for cand in self.tracker.update(obs, found):
            s = cand.sightings[-1]
            det = s.detection
            bearing = heading_to(cand.position[0], cand.position[2], obs.pose.x_m, obs.pose.z_m)
            b = int(bearing // BIN_DEG)
            area = det.area_ratio(w, h)
            bins = self.kept.setdefault(cand.id, {})
            if b not in bins or area > bins[b].area:
                bins[b] = _Kept(crop(obs.rgb, det.box).copy(), tuple(float(v) for v in det.box),
                                float(det.confidence), camera_of(obs), step, time.perf_counter() - self.t0, area)

    def traces(self) -> tuple[list[ObjectTrace], list[tuple[str, np.ndarray]]]:
        """The objects recorded so far, and their views' crops (run-relative paths)."""
        traces, images = [], []
        for cand in self.tracker.candidates:
            bins = self.kept.get(cand.id)
            if len(cand.frames) < MIN_SIGHTINGS or not bins:
                continue
            shots = sorted(bins.values(), key=lambda k: k.step)
            px, pz = cand.position[0], cand.position[2]
            front = heading_to(px, pz, shots[0].camera[0], shots[0].camera[2])  # the first view's side
            views = []
            for i, k in enumerate(shots):
                stood = heading_to(px, pz, k.camera[0], k.camera[2])
                side = nearest_side(angle_diff(front, stood) % 360.0)
                path = f"views/{cand.id}_{i}.png"
                images.append((path, k.rgb_crop))
                views.append(View(side, heading_to(k.camera[0], k.camera[2], px, pz), k.t_s, True, k.confidence,
                                  path, "", tuple(float(v) for v in signature(k.rgb_crop)), False, k.step, k.camera,
                                  k.box))
            sides = {v.angle for v in views}
            status = "completed" if len(sides) == 4 else "partial"
            traces.append(ObjectTrace(f"{cand.id}", cand.label, cand.position, status,
                                      (cand.width_m, cand.height_m, cand.width_m), views=tuple(views),
                                      expected=ExpectedViews(ANGLES, 4, "baseline: every side, no capture policy")))
        return traces, images


class BaselineExplorer:
    """One baseline run. ``on_budget(frames, kb, images)`` receives the EKB at each checkpoint;
    the final one goes to ``sink`` (an :class:`~.sink.Sink`) as the engine's does."""

    def __init__(self, app: App, detector: Detector, config: BaselineConfig = BaselineConfig(), sink=None,
                 on_budget: Callable | None = None) -> None:
        if config.explorer not in EXPLORERS:
            from ..errors import ExploreAIError

            raise ExploreAIError(f"explorer {config.explorer!r}: choose one of {', '.join(EXPLORERS)}")
        self.app, self.detector, self.config = opaque(app), opaque_detector(detector), config
        self.sink, self.on_budget = sink, on_budget
        self.recorder: Recorder | None = None
        self.steps_spent = 0  # inputs sent (frames rendered after the reset's)

    def run(self) -> KnowledgeBase:
        for event in self.steps():
            if event[0] == "done":
                return event[1]
        raise AssertionError("unreachable")

    def steps(self) -> Iterator[tuple[str, object]]:
        cfg = self.config
        budget = StepLimit(self.app, cfg.frame_budget)
        rec = self.recorder = Recorder(self.detector)
        pending = sorted(c for c in cfg.checkpoints if c < cfg.frame_budget)
        driver = _RecordingDriver.start(budget, seed=cfg.seed)

        def seen(obs) -> None:
            rec.observe(obs, driver.steps)
            self.steps_spent = driver.steps
            while pending and driver.steps >= pending[0]:
                frames = pending.pop(0)
                if self.on_budget is not None:
                    self.on_budget(frames, *self._kb(rec, frames, "budget_exhausted"))

        driver.on_frame = seen
        seen(driver.obs)
        end = "finished"
        try:
            for _ in _POLICIES[cfg.explorer](driver, random.Random(cfg.seed), cfg):
                yield ("step", driver.steps)
        except BudgetExhausted:
            end = "budget_exhausted"
        kb, images = self._kb(rec, cfg.frame_budget, end)
        for frames in pending:  # the run ended before these budgets: the same EKB for each
            if self.on_budget is not None:
                self.on_budget(frames, *self._kb(rec, frames, end))
        if self.sink is not None:
            for path, rgb in images:
                self.sink.image(path, rgb)
            self.sink.checkpoint(kb)
        yield ("done", kb)

    def _kb(self, rec: Recorder, budget: int, end: str):
        cfg, info = self.config, self.app.info
        scene = info.name or info.app_id.split(":", 1)[-1].split("@")[0]
        version = info.version or (info.app_id.split("@", 1)[1] if "@" in info.app_id else "base")
        kb = KnowledgeBase(RunInfo(cfg.run_id, info.app_id, scene, version, brain=f"explorer:{cfg.explorer}",
                                   detector=self.detector.name, step_budget=budget, seed=cfg.seed,
                                   max_scan_cycles=0, started_at=time.strftime("%Y-%m-%dT%H:%M:%S"),
                                   build_sha256=info.build, width=info.width, height=info.height,
                                   hfov_deg=info.hfov_deg, transport=info.transport))
        traces, images = rec.traces()
        for trace in traces:
            kb.add_trace(trace)
        kb.finish(time.strftime("%Y-%m-%dT%H:%M:%S"), time.perf_counter() - rec.t0, end)
        return kb, images


@dataclass
class _RecordingDriver(Driver):
    """The engine's driver, showing every frame it gets to ``on_frame``."""

    on_frame: Callable | None = None

    def act(self, action: Action, phase: str):
        obs = super().act(action, phase)
        if self.on_frame is not None:
            self.on_frame(obs)
        return obs


# ---------------------------------------------------------------- the policies (generators: one
# yield per move or scan, so the explorer can report progress; BudgetExhausted ends them)
def _scan(driver: Driver, turns: int) -> None:
    driver.pitch_to(0.0, "scan")
    for _ in range(turns):
        driver.act(Action.turn(360.0 / turns), "scan")


def _random(driver: Driver, rng: random.Random, cfg: BaselineConfig):
    while True:
        if rng.random() < 0.8:
            if driver.act(Action.forward(0.3), "far").blocked:
                driver.act(Action.turn(rng.choice((-1, 1)) * rng.uniform(90, 180)), "far")
        else:
            driver.act(Action.turn(rng.choice((-1, 1)) * rng.uniform(15, 120)), "far")
        yield


def _sweep_stops(driver: Driver, spacing: float, visited: list) -> list[tuple[float, float]]:
    """Stops on a lattice ``spacing`` apart, anchored at the map's centre (the start), over the
    known free cells, lane by lane in boustrophedon order, not near a visited one. The lattice
    does not move as the map grows: a stop once visited stays visited."""
    grid = driver.map
    step = max(1, int(round(spacing / grid.res_m)))
    free = (grid.grid == FREE) | (grid.grid == WALKED)
    rows = np.flatnonzero(free.any(axis=1))
    if not len(rows):
        return []
    anchor = grid.n // 2
    first = rows.min() + (anchor - rows.min()) % step
    stops = []
    for r in range(first, rows.max() + 1, step):
        lane = (r - anchor) // step
        cols = [c for c in range(anchor % step, grid.n, step) if free[r, c]]
        for c in (cols if lane % 2 == 0 else cols[::-1]):
            xz = grid.centre(r, c)
            if all(math.dist(xz, v) > spacing / 2 for v in visited):
                stops.append(xz)
    return stops


def _sweep(driver: Driver, rng: random.Random, cfg: BaselineConfig):
    visited: list[tuple[float, float]] = []
    _scan(driver, cfg.scan_turns)
    visited.append(driver.pose.xz)
    yield
    while True:
        stops = _sweep_stops(driver, cfg.stop_spacing_m, visited)
        if not stops:
            return
        goal = stops[0]  # the next stop in lane order
        visited.append(goal)
        if driver.go_to(*goal, within_m=0.5, phase="far", max_replans=4) == "reached":
            _scan(driver, cfg.scan_turns)
        yield


def _frontier(driver: Driver, rng: random.Random, cfg: BaselineConfig):
    visited: list[tuple[float, float]] = []
    _scan(driver, cfg.scan_turns)
    visited.append(driver.pose.xz)
    yield
    while True:
        goals = frontiers(driver.map, driver.pose.xz, visited)
        if not goals:
            return
        visited.append(goals[0])
        if driver.go_to(*goals[0], within_m=0.5, phase="far", max_replans=4) == "reached":
            _scan(driver, cfg.scan_turns)
            visited.append(driver.pose.xz)
        yield


_POLICIES = {"random": _random, "sweep": _sweep, "frontier": _frontier}
