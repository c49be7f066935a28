"""ConstructEKB and RecoverMissingTrace (the paper's Algorithms 1 and 2).

``Explorer(app, detector, brain, config).steps()`` yields an :class:`Event` after every decision
so a notebook can pause and look; ``run()`` drives it to the end. The loop: a seed sweep, then
rank → select or skip → approach (far view) → centre (near view) → 36-step orbit → reverse the
orbit → return to the scan state → rescan, until the scan cycles or the step budget are spent;
then the RecoverMissingTrace pass. In grouped mode a functional group's anchor (a table, a shelf,
the bar counter) is documented with one orbit and the members seen around it in those views (its
chairs, bottles, stools) become member traces of the group trace, their ids preserved.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from functools import partial
from pathlib import Path
from typing import Iterator

from ..app import Action, App
from ..brain import Brain, CandidateInfo, RankContext, ScoreWeights, TraceReview, ablate
from ..ekb import (CoveragePoint, DetectionRec, ExpectedViews, Failure, FrameRec, KnowledgeBase, NavigationPath,
                   ObjectTrace, Recovery, RunInfo, RunWriter, Scan, SelectedTarget, Skip)
from ..ekb.records import View
from ..perception import Detection, Detector, Tracker, signature
from ..perception.signature import crop
from ..perception.tracking import HEIGHT_PRIOR_M, SURFACE_TO_CENTRE_M, Candidate, box_depth
from .capture import SIDES, Target, centre_on, cross_rays, orbit_capture
from .mapping import approach_goals, frontiers, unswept
from .motion import BudgetExhausted, Driver, angle_diff, heading_to

__all__ = ["ExploreConfig", "Event", "Explorer"]


@dataclass(frozen=True)
class ExploreConfig:
    query: str = ""  # "" = complete exploration; otherwise the target query ("inspect cars")
    max_scan_cycles: int = 30
    step_budget: int = 6000
    max_wall_s: float | None = None  # optional wall-clock budget (a run using it is not reproducible)
    sweep_steps: int = 12
    orbit_steps: int = 36
    approach_margin_m: float = 0.9  # approach radius beyond the target's half width
    seed: int = 0
    weights: ScoreWeights = field(default_factory=ScoreWeights)
    ablate: str | None = None
    grouped: bool = True  # group members (chairs of a table, bottles of a shelf) into one group trace
    # complete exploration first sweeps from up to this many frontiers (doorways, unseen parts of
    # a hall), as a tester walks through every room before documenting: far rooms are not left
    # for cycles that never come
    explore_sweeps: int = 6
    run_id: str = "run"


#: how far beyond the anchor's half width a group member may stand (metres)
GROUP_REACH_M = {"table": 1.0, "shelf": 0.45, "bar_counter": 1.1, "cabinet": 0.25}
#: members that stand on the anchor (a bottle on a table) lie within its footprint
ON_TOP_REACH_M = {"bottle": 0.25, "glass": 0.25, "tv": 0.25, "lamp": 0.25}


@dataclass(frozen=True)
class Event:
    kind: str  # sweep | select | skip | approach | capture | trace | return | recover | done
    detail: dict


class _Writer:
    """The run folder's writer and the images queued for it: a checkpoint waits until every
    image queued before it is on disk, so the graph never names a missing file."""

    def __init__(self, folder: Path) -> None:
        from ..media import ImageWriter

        self.run, self.images = RunWriter(folder, background=True), ImageWriter()

    def checkpoint(self, kb: KnowledgeBase) -> None:
        self.images.flush()
        self.run.checkpoint(kb)

    def close(self) -> None:
        try:
            self.images.close()
        finally:
            self.run.close()


class Explorer:
    """One exploration run; writes an EKB run folder when ``out`` is given."""

    def __init__(self, app: App, detector: Detector, brain: Brain, config: ExploreConfig = ExploreConfig(),
                 out: str | Path | None = None) -> None:
        self.app, self.detector, self.config = app, detector, config
        self.brain = ablate(brain, config.ablate)
        self.out = Path(out) if out is not None else None
        self.kb: KnowledgeBase | None = None
        # live state for notebooks (set when the run starts): the driver (pose, map, waypoints),
        # the tracker (candidates) and the last ranking (score terms of every candidate)
        self.driver: Driver | None = None
        self.tracker: Tracker | None = None
        self.ranked: list = []

    # ---------------------------------------------------------------- helpers
    def _sink(self, trace_id: str):
        def save(side, obs, det):
            sig = tuple(float(v) for v in signature(crop(obs.rgb, det.box))) if det else ()
            crop_path, frame_path = f"views/{trace_id}_{side}.jpg", f"views/{trace_id}_{side}_frame.jpg"
            if self.out is not None:
                if det is not None:
                    self._writer.images.write(self.out / crop_path.replace(".jpg", ".png"), crop(obs.rgb, det.box))
                self._writer.images.write(self.out / frame_path.replace(".jpg", ".png"), obs.rgb)
                crop_path, frame_path = crop_path.replace(".jpg", ".png"), frame_path.replace(".jpg", ".png")
            self._orbit_frames.append((side, obs, det, frame_path))
            return (crop_path if det else ""), frame_path, sig
        return save

    def _sweep(self, driver: Driver, tracker: Tracker, cycle: int) -> Scan:
        frames, dets = [], []
        # look level first: a capture may have left the view tilted (down at a hydrant, up at a
        # sign), and a tilted sweep sees far objects only at the frame's edge
        driver.pitch_to(0.0, "scan")
        for k in range(self.config.sweep_steps):
            obs = driver.obs
            found = self.detector.detect(obs)
            fid = f"s{cycle}f{k}"
            for i, d in enumerate(found):
                self._det_ids[(tracker.frames, d.label, d.box)] = (f"{fid}d{i}", f"s{cycle}")
            tracker.update(obs, found)
            path = f"scans/{fid}.png"
            if self.out is not None:
                self._writer.images.write(self.out / path, obs.rgb)
            p = obs.pose
            frames.append(FrameRec(fid, path, p.x_m, p.y_m, p.z_m, p.yaw_deg, p.pitch_deg, driver.steps,
                                   time.perf_counter() - self._t0))
            dets += [DetectionRec(f"{fid}d{i}", fid, d.label, d.confidence, d.box) for i, d in enumerate(found)]
            driver.act(Action.turn(360.0 / self.config.sweep_steps), "scan")
        return Scan(f"s{cycle}", cycle, tuple(frames), tuple(dets), time.perf_counter() - self._t0)

    # ---------------------------------------------------------------- the loop
    def steps(self) -> Iterator[Event]:
        """The run, one event per decision; the run folder is complete when ``done`` is yielded.

        A run that ends otherwise (an app error, an interrupt, a caller that stops iterating)
        still waits for the images and metrics already queued for its folder."""
        self._writer = None
        try:
            yield from self._steps()
        except BaseException as exc:
            if self._writer is not None:
                try:
                    self._writer.close()
                except Exception as close_exc:  # keep the first error; say what else failed
                    exc.add_note(f"closing the run folder also failed: {close_exc}")
            raise

    def _steps(self) -> Iterator[Event]:
        cfg = self.config
        self._t0 = time.perf_counter()
        self._det_ids: dict[tuple, tuple[str, str]] = {}
        self._orbit_frames: list = []
        self._orbit_steps: list = []  # every orbit position's frame and detections, for a group anchor's members
        self._failed_spots: list[tuple[str, float, float, float]] = []
        known = tuple(getattr(self.detector, "classes", ()))
        task = self.brain.interpret(cfg.query, known)
        self._anchors = {cats[0] for _, cats in task.groups if cats} if cfg.grouped and task.grouped else set()
        info = getattr(self.app, "info", None)
        kb = self.kb = KnowledgeBase(RunInfo(
            cfg.run_id, info.app_id if info else "app", (info.app_id.split(":", 1)[-1].split("@")[0] if info else ""),
            (info.app_id.split("@", 1)[1] if info and "@" in info.app_id else "base"), task.mode, task.query,
            task.categories, cfg.grouped and task.grouped, self.brain.name, detector=getattr(self.detector, "name", ""),
            score_weights=cfg.weights.as_tuple(), max_scan_cycles=cfg.max_scan_cycles, step_budget=cfg.step_budget,
            seed=cfg.seed, started_at=time.strftime("%Y-%m-%dT%H:%M:%S"), risk_notes=task.risk_notes))
        writer = self._writer = _Writer(self.out) if self.out is not None else None
        driver = self.driver = Driver.start(self.app, seed=cfg.seed, max_steps=cfg.step_budget)
        if cfg.max_wall_s is not None:
            driver.deadline_s = self._t0 + cfg.max_wall_s
        tracker = self.tracker = Tracker()
        home = driver.pose
        scan_states = [home.xz]
        tried_frontiers: list[tuple[float, float]] = []
        attempts: dict[str, int] = {}
        failures: dict[str, int] = {}
        skipped: set[tuple[str, str]] = set()
        documented: list[tuple[str, float, float, float]] = []  # (label, x, z, how near is the same object)
        completed_labels: list[str] = []
        scans = [self._sweep(driver, tracker, 0)]
        kb.add_scan(scans[-1])
        yield Event("sweep", {"cycle": 0, "candidates": len(tracker.candidates)})
        cycle = scouted = 0
        second_look = False
        try:
            while cycle < cfg.max_scan_cycles:
                infos = [self._info(c, driver, attempts, failures, documented) for c in tracker.candidates]
                ranked = self.ranked = self.brain.rank(infos, RankContext(task, cfg.sweep_steps * len(scans),
                                                                          tuple(completed_labels), cfg.weights,
                                                                          second_look))
                for r in ranked:
                    label = next(i.label for i in infos if i.id == r.candidate)
                    if not r.selected and r.reason != "ranked lower" and (r.candidate, r.reason) not in skipped:
                        skipped.add((r.candidate, r.reason))
                        kb.add_skip(Skip(f"k{len(skipped)}", r.candidate, label, r.reason, cycle))
                chosen = next((r for r in ranked if r.selected), None)
                scouting = task.mode == "complete" and scouted < cfg.explore_sweeps and \
                    cycle < cfg.max_scan_cycles // 3
                if scouting:
                    scouted += 1
                if chosen is None or scouting:
                    # scouting, or nothing left to inspect from here: sweep from the nearest frontier
                    # (a doorway, the unseen part of a hall) as a new scan state, or stop when there is none
                    if not self._move_to_frontier(driver, scan_states, tried_frontiers):
                        if scouting:  # nothing left to scout: document from here on
                            scouted = cfg.explore_sweeps
                            continue
                        if chosen is None and not second_look:  # budget to spare: look again first
                            second_look = True
                            continue
                        break
                    home = driver.pose
                    scan_states.append(home.xz)
                    cycle += 1
                    scans.append(self._sweep(driver, tracker, cycle))
                    kb.add_scan(scans[-1])
                    if writer is not None:
                        writer.checkpoint(kb)
                    yield Event("sweep", {"cycle": cycle, "candidates": len(tracker.candidates),
                                          "frontier": [round(v, 2) for v in home.xz]})
                    continue
                cand = next(c for c in tracker.candidates if c.id == chosen.candidate)
                yield Event("select", {"candidate": cand.id, "label": cand.label, "score": chosen.score,
                                       "reason": chosen.reason, "terms": dict(chosen.terms)})
                attempts[cand.id] = attempts.get(cand.id, 0) + 1
                self._orbit_frames, self._orbit_steps, self._orbit_axis = [], [], 0.0
                try:
                    trace = self._document(driver, cand, chosen, scans, cycle)
                except BudgetExhausted as exc:  # the target in hand is recorded, not dropped
                    kb.add_trace(ObjectTrace(
                        f"t{len(kb.traces):03d}-{cand.id}", cand.label, cand.position, "failed",
                        selected=SelectedTarget(chosen.reason, chosen.score, cycle, chosen.terms),
                        failures=(Failure("budget_exhausted", str(exc), driver.steps),)))
                    raise
                if cfg.grouped and task.grouped:
                    trace = self._group(trace, cand, task, tracker, documented, cycle, driver)
                    for m in trace.members:
                        documented.append((m.category, m.position[0], m.position[2], 0.8))
                kb.add_trace(trace)
                if trace.status == "completed":
                    completed_labels.append(cand.label)
                if trace.views:  # completed or partial: RecoverMissingTrace finishes a partial trace
                    same_m = same_object_m(cand)  # a car's estimates from two sides differ
                    documented.append((cand.label, cand.position[0], cand.position[2], same_m))
                    documented.append((cand.label, trace.position[0], trace.position[2], same_m))
                else:
                    # reached the place and found nothing there (the candidate was a false estimate:
                    # a door jamb's depth, a far sign's background), or found no way there (an
                    # estimate beyond the walkable ground, a room with no known door): neither is
                    # worth a second walk from the main loop, nor one in a second look (counted as
                    # three failures); self-verification tries a lost target once more from the far
                    # side (the rules brain does not retry a trace that found no way there). In
                    # the six scenes' YOLO runs no retry of a failed walk ever reached its target,
                    # and road's and city's retries of far false signs cost a third of their steps
                    weight = 3
                    failures[cand.id] = failures.get(cand.id, 0) + weight
                    self._failed_spots += [(cand.label, cand.position[0], cand.position[2], 0.8)] * weight
                yield Event("trace", {"trace": trace.id, "status": trace.status,
                                      "views": [v.angle for v in trace.views if v.confirmed]})
                if not trace.views and attempts[cand.id] == 1:
                    # Algorithm 1: navigation failed or detector support was lost, so the failed
                    # trace is appended and the loop goes on to the next candidate from here,
                    # with no capture path to reverse and no rescan (no scan cycle is spent). A
                    # candidate failing again (a ranking that ignores failures, as the planning
                    # ablation's does) spends its cycle as any trace does, so the loop still ends
                    if writer is not None:
                        writer.checkpoint(kb)
                    continue
                # back to the scan state nearest the target (after scouting, not always the last one)
                home_xz = min(scan_states, key=lambda p: math.dist(p, driver.pose.xz))
                driver.go_to(*home_xz, within_m=0.3, phase="return")
                yield Event("return", {"pose": driver.pose})
                cycle += 1
                scans.append(self._sweep(driver, tracker, cycle))
                kb.add_scan(scans[-1])
                kb.add_coverage(CoveragePoint(driver.steps, time.perf_counter() - self._t0, len(kb.traces),
                                              sum(t.status == "completed" for t in kb.traces.values()),
                                              sum(len(t.views) for t in kb.traces.values()), driver.steps))
                if writer is not None:
                    writer.checkpoint(kb)
                yield Event("sweep", {"cycle": cycle, "candidates": len(tracker.candidates)})
            yield from self._recover(driver, scan_states)
        except BudgetExhausted as exc:
            for tid, trace in kb.traces.items():  # what self-verification never reached
                if trace.status != "completed" and trace.recovery is None:
                    kb.add_recovery(tid, Recovery(False, "not_attempted", "", (), f"budget exhausted ({exc})"))
            yield Event("budget", {"steps": driver.steps, "reason": str(exc)})
        kb.finish(time.strftime("%Y-%m-%dT%H:%M:%S"), time.perf_counter() - self._t0)
        if writer is not None:
            writer.checkpoint(kb)
            writer.close()
        yield Event("done", {"traces": len(kb.traces), "steps": driver.steps})

    def run(self) -> KnowledgeBase:
        for _ in self.steps():
            pass
        return self.kb

    # ---------------------------------------------------------------- one target
    def _info(self, c: Candidate, driver: Driver, attempts, failures, documented) -> CandidateInfo:
        radius = same_object_m(c)

        def near(spots) -> int:
            return sum(label == c.label and math.hypot(x - c.position[0], z - c.position[2]) < max(radius, same_m)
                       for label, x, z, same_m in spots)

        # failures are remembered by place, not by candidate id: a rescan that re-creates the
        # same object under a new id must not make the planner walk into the same dead end
        failed_here = max(failures.get(c.id, 0), near(self._failed_spots))
        return CandidateInfo(c.id, c.label, math.dist(driver.pose.xz, (c.position[0], c.position[2])),
                             len(c.frames), c.prominence, c.confidence, attempts.get(c.id, 0),
                             failed_here, near(documented) > 0)

    def _document(self, driver: Driver, cand: Candidate, chosen, scans: list[Scan], cycle: int) -> ObjectTrace:
        cfg = self.config
        width = max(cand.width_m, 0.3)
        aim = HEIGHT_PRIOR_M.get(cand.label, 0.8) / 2 + (cand.position[1] if cand.method == "depth" else 0)
        if cand.method == "depth" and self._is_anchor(cand.label) and \
                HEIGHT_PRIOR_M.get(cand.label, 0.8) > driver.pose.y_m:
            # a group anchor taller than the eye (a shelf) holds members at every height: aim at
            # its visible centre, not above it, so the orbit's frames show every row of bottles
            aim = cand.position[1]
        target = Target(cand.label, cand.position[0], cand.position[2], width, aim)
        first_wp = len(driver.waypoints)
        radius = self._approach_radius(driver, target)
        # from the side it was seen from (the sighting nearest where we stand): the near side of
        # a wall is not always the side the object stands on (a painting on the next room's wall)
        seen_from = min((s.pose.xz for s in cand.sightings), key=lambda p: math.dist(p, driver.pose.xz), default=None)
        outcome, goal = self._approach(driver, target, radius, towards=seen_from)
        failures: list[Failure] = []
        views: list[View] = []
        reached = {s: False for s in SIDES}
        orbit_notes: list[str] = []
        orbit_centre = None
        if outcome == "reached":
            det = centre_on(driver, self.detector, target, phase="near")
            if det is None:
                # not made out up close (a thin sign seen from below): step back and look again
                if self._approach(driver, target, 1.6 * radius, within_deg=60.0)[0] == "reached":
                    det = centre_on(driver, self.detector, target, phase="near")
            if det is None:
                failures.append(Failure("target_lost", "no detection of the target after the approach", driver.steps))
            else:
                result = orbit_capture(driver, self.detector, target, self._sink(cand.id), steps=cfg.orbit_steps,
                                       when_blocked=partial(self.brain.when_blocked, cand.label))
                views, orbit_notes, orbit_centre = result.views, list(result.decisions), result.centre_xz
                reached, open_sides = _unwalled(driver, result.reached, orbit_centre, width / 2, result.axis_deg)
                if open_sides:
                    orbit_notes.append(f"{', '.join(open_sides)} not reached on the orbit but not walled off "
                                       f"on the map: expected")
                if self._is_anchor(cand.label):
                    self._orbit_steps, self._orbit_axis = result.frames, result.axis_deg
                # reverse the orbit path before returning
                driver.retrace([(w.x_m, w.z_m) for w in reversed(result.waypoints)][1:], phase="return")
        else:
            failures.append(Failure("path_failure" if outcome == "failed" else "blocked",
                                    f"could not reach {goal[0]:.1f},{goal[1]:.1f}", driver.steps))
        policy = self.brain.capture_policy(cand.label, reached)
        confirmed = {v.angle for v in views if v.confirmed} & set(policy.angles)
        complete = policy.required > 0 and len(confirmed) >= policy.required
        status = "completed" if complete else ("partial" if views else "failed")
        if views and not complete:
            missing = [a for a in policy.angles if a not in confirmed]
            failures.append(Failure("missing_view", f"missing {', '.join(missing)}", driver.steps))
        rationale = self.brain.record(cand.label, {"support": len(cand.frames), "confidence": cand.confidence,
                                                   "views": sorted(confirmed)})
        wps = tuple(driver.waypoints[first_wp:])
        support = [self._det_ids[k] for k in ((s.frame, s.detection.label, s.detection.box) for s in cand.sightings)
                   if k in self._det_ids]
        crossing = _triangulate([(s, o, d) for s, o, d, _ in self._orbit_frames])
        position = trace_position(cand.position, crossing.xz if crossing else None, orbit_centre, width,
                                  agreed=bool(crossing and crossing.agreed))
        return ObjectTrace(
            f"t{len(self.kb.traces):03d}-{cand.id}", cand.label, position, status, (width, 0.0, width),
            detections=tuple(dict.fromkeys(ids[0] for ids in support)), scans=tuple(dict.fromkeys(ids[1] for ids in support)),
            selected=SelectedTarget(chosen.reason, chosen.score, cycle,
                                                                                     chosen.terms),
            path=NavigationPath(wps, outcome if outcome != "reached" or views else "failed",
                                returned=outcome == "reached"),
            views=tuple(views), expected=ExpectedViews(policy.angles, policy.required,
                                                       "; ".join([policy.reason, *orbit_notes])),
            failures=tuple(failures), rationale=rationale)

    def _approach_radius(self, driver: Driver, target: Target) -> float:
        """The approach margin beyond the target's half width, or far enough back for its typical
        height to fit the frame (a tester steps back from a street sign to see all of it)."""
        obs = driver.obs
        w, h = obs.size
        vfov = 2 * math.atan(math.tan(math.radians(obs.hfov_deg) / 2) * h / w)
        fit = HEIGHT_PRIOR_M.get(target.label, 0.8) / 2 / math.tan(vfov / 2)
        return max(target.width_m / 2 + self.config.approach_margin_m, min(fit, 5.0))

    def _move_to_frontier(self, driver: Driver, scan_states, tried, tries: int = 12) -> bool:
        """Walk to the nearest frontier (or, when depth has already seen past every frontier, the
        nearest free place far from every sweep) not tried before; False when none is left.

        A frontier may lie beyond what the walker can pass (open ground seen past a scene's
        invisible bounds, a yard through a fence): a walk there gives up after a few replans, and
        more frontiers are tried, so a run does not end while reachable ones remain."""
        for _ in range(tries):
            visited = scan_states + tried
            goals = frontiers(driver.map, driver.pose.xz, visited) or unswept(driver.map, driver.pose.xz, visited)
            if not goals:
                return False
            goal = goals[0]
            tried.append(goal)
            if driver.go_to(*goal, within_m=0.5, phase="far", max_replans=4) == "reached":
                return True
        return False

    def _approach(self, driver: Driver, target: Target, radius: float, towards=None, tries: int = 3,
                  within_deg: float = 180.0, look_over: bool = False):
        """Far-view navigation: walk to a free point at ``radius`` from the target (the one nearest
        the side ``towards``, by default where we stand, and within ``within_deg`` of it); if that
        way fails, the next point."""
        towards = towards or driver.pose.xz
        goals = approach_goals(driver.map, (target.x_m, target.z_m), radius, towards, body_m=target.width_m / 2,
                               look_over=look_over)
        aim = heading_to(target.x_m, target.z_m, *towards)
        goals = [g for g in goals if abs(angle_diff(aim, heading_to(target.x_m, target.z_m, *g))) <= within_deg]
        if not goals:
            return "blocked", (target.x_m, target.z_m)
        outcome = "blocked"
        for goal in goals[:tries]:
            outcome = driver.go_to(*goal, within_m=0.4, phase="far")
            if outcome == "reached":
                return outcome, goal
        return outcome, goals[0]

    # ---------------------------------------------------------------- grouped mode
    def _is_anchor(self, label: str) -> bool:
        return label in self._anchors

    def _group(self, trace: ObjectTrace, anchor: Candidate, task, tracker: Tracker, documented, cycle: int,
               driver: Driver) -> ObjectTrace:
        """Attach the members seen around a group anchor in its orbit views, as member traces."""
        group = next(((name, cats[1:]) for name, cats in task.groups if cats and cats[0] == anchor.label), None)
        if group is None or not self._orbit_frames:
            return trace
        name, member_labels = group
        # the orbit's close-up frames show the small members a far sweep cannot (bottles on a
        # shelf): every orbit position's frame, not only the captured sides, since the oblique
        # positions in between show members from their sides. The frames holding members are kept
        # as a near-view scan. Only the captured sides' frames (squarely in front of each side)
        # feed the tracker: an oblique frame's boxes of small members overlap their neighbours and
        # would scatter the estimates into duplicates; there the members are only looked up.
        shots = [(obs, path, None) for _, obs, _, path in self._orbit_frames] + \
            [(obs, None, found) for obs, found in self._orbit_steps]
        squarely = len(self._orbit_frames)
        detections = []
        frames, dets = [], []
        for k, (obs, path, found) in enumerate(shots):
            found = self.detector.detect(obs) if found is None else found  # the orbit looked at its positions
            members_here = [d for d in found if d.label in member_labels]
            detections.append((obs, members_here))
            if not members_here:
                continue
            fid = f"g{cycle}f{len(frames)}"
            if path is None:
                path = f"scans/{fid}.png"
                if self.out is not None:
                    self._writer.images.write(self.out / path, obs.rgb)
            if k < squarely:
                for i, d in enumerate(members_here):
                    self._det_ids[(tracker.frames, d.label, d.box)] = (f"{fid}d{i}", f"g{cycle}")
                tracker.update(obs, members_here)
            p = obs.pose
            frames.append(FrameRec(fid, path, p.x_m, p.y_m, p.z_m, p.yaw_deg, p.pitch_deg, driver.steps,
                                   time.perf_counter() - self._t0))
            dets += [DetectionRec(f"{fid}d{i}", fid, d.label, d.confidence, d.box) for i, d in enumerate(members_here)]
        if dets:
            self.kb.add_scan(Scan(f"g{cycle}", cycle, tuple(frames), tuple(dets), time.perf_counter() - self._t0))
        def reach(label: str) -> float:
            beyond = GROUP_REACH_M.get(anchor.label, 1.0)
            if anchor.label != "shelf":  # a shelf holds its bottles within its own reach
                beyond = min(beyond, ON_TOP_REACH_M.get(label, beyond))
            return anchor.width_m / 2 + beyond

        done = {(label, round(x, 1), round(z, 1)) for label, x, z, _ in documented}
        pool = [c for c in tracker.candidates if c.label in member_labels and c.id != anchor.id
                and math.dist((c.position[0], c.position[2]), (trace.position[0], trace.position[2])) <= reach(c.label)
                and (c.label, round(c.position[0], 1), round(c.position[2], 1)) not in done]
        pool = _distinct(pool)
        if not pool:
            return replace(trace, group=name)
        # sides are relative to the anchor's front (where its orbit began, squared up to its face)
        front_bearing = self._orbit_axis
        members = []
        for c in pool:
            best: dict[str, tuple] = {}  # side -> (offset from the side's bearing, frame, detection)
            passed: set[str] = set()  # the member's sides the orbit stood on, whether it was made out or not
            for obs, found in detections:
                # the side of the member the camera stood on: within 35° of that side's bearing,
                # as the manifest counts a side (the orbit passes the members at every angle)
                from_bearing = heading_to(c.position[0], c.position[2], obs.pose.x_m, obs.pose.z_m)
                rel = angle_diff(front_bearing, from_bearing)
                side = min(SIDES, key=lambda a: abs(angle_diff(SIDES[a], rel)))
                off = abs(angle_diff(SIDES[side], rel))
                if off > 35.0:
                    continue
                passed.add(side)
                det = _projected(c, obs, found)
                if det is None or (side in best and best[side][0] <= off):
                    continue
                best[side] = (off, obs, det)
            views = []
            for side in (a for a in SIDES if a in best):
                _, obs, det = best[side]
                # the heading along which the member was seen (the camera aims at the anchor)
                seen_along = heading_to(obs.pose.x_m, obs.pose.z_m, c.position[0], c.position[2])
                views.append(View(side, seen_along, time.perf_counter() - self._t0, True, float(det.confidence), "", "",
                                  tuple(float(v) for v in signature(crop(obs.rgb, det.box)))))
            if not views:
                continue  # not seen from the group's orbit: left for its own trace
            support = [self._det_ids[k] for k in ((s.frame, s.detection.label, s.detection.box)
                                                  for s in c.sightings) if k in self._det_ids]
            # the member's own capture policy, from the sides the group's orbit stood on: a member
            # short of its views is partial, and RecoverMissingTrace visits its missing sides
            reachable, _ = _unwalled(driver, {a: a in passed for a in SIDES}, (c.position[0], c.position[2]),
                                     max(c.width_m, 0.3) / 2, front_bearing)
            policy = self.brain.capture_policy(c.label, reachable)
            have = {v.angle for v in views} & set(policy.angles)
            complete = len(have) >= max(policy.required, 1)
            missing = [a for a in policy.angles if a not in have]
            members.append(ObjectTrace(
                f"{trace.id}-m{len(members)}-{c.id}", c.label, c.position, "completed" if complete else "partial",
                (max(c.width_m, 0.1), 0.0, max(c.width_m, 0.1)), group=name,
                detections=tuple(dict.fromkeys(i[0] for i in support)),
                scans=tuple(dict.fromkeys(i[1] for i in support)), views=tuple(views),
                expected=ExpectedViews(policy.angles, policy.required, policy.reason),
                failures=() if complete else (Failure("missing_view", f"missing {', '.join(missing)}", driver.steps),),
                rationale=self.brain.record(c.label, {"support": len(c.frames), "confidence": c.confidence,
                                                      "group": name, "views": [v.angle for v in views]})))
        return replace(trace, group=name, members=tuple(members))

    # ---------------------------------------------------------------- RecoverMissingTrace
    def _recover(self, driver: Driver, scan_states: list[tuple[float, float]]) -> Iterator[Event]:
        """For each trace that is not complete: ask the verification hook, then go to the missing
        sides (or, for a trace with no views, approach from another side and orbit again)."""
        kb = self.kb
        for tid, trace in list(kb.traces.items()):
            if trace.status == "completed":
                continue
            twin = _documented_twin(trace, kb.traces.values())
            if twin is not None:  # the same object, completed by another trace (a member of two groups)
                reason = f"the same {trace.category} is completed by {twin.id}"
                kb.add_recovery(tid, Recovery(False, "not_attempted", "", (), reason))
                yield Event("recover", {"trace": tid, "retry": False, "reason": reason})
                continue
            exp = trace.expected
            confirmed = {v.angle for v in trace.views if v.confirmed}
            missing = tuple(a for a in (exp.angles if exp else ()) if a not in confirmed)
            review = TraceReview(tid, trace.category, trace.status, missing, (), trace.failures[0].kind
                                 if trace.failures else "", 1, driver.budget_left)
            decision = self.brain.verify(review)
            if not decision.retry:
                kb.add_recovery(tid, Recovery(False, "not_attempted", "", (), decision.reason))
                yield Event("recover", {"trace": tid, "retry": False, "reason": decision.reason})
                continue
            target = Target(trace.category, trace.position[0], trace.position[2], max(trace.extent_m[0], 0.3),
                            HEIGHT_PRIOR_M.get(trace.category, 0.8) / 2)
            r = self._approach_radius(driver, target)
            confirmed_views = [v for v in trace.views if v.confirmed]
            first_wp = len(driver.waypoints)
            if confirmed_views:
                added = self._recover_sides(driver, tid, target, r, confirmed_views, decision.side, missing,
                                            (exp.required if exp else 2) - len(confirmed & set(exp.angles if exp else ())))
                have = confirmed | {v.angle for v in added}
                ok = bool(added) and len(have & set(exp.angles if exp else have)) >= (exp.required if exp else 1)
            else:
                added, ok = self._recover_orbit(driver, tid, target, r, trace)
            # back to the nearest scan state, as after every capture; the walk is the recovery's path
            base = min(scan_states, key=lambda p: math.dist(p, driver.pose.xz))
            back = driver.go_to(*base, within_m=0.3, phase="return")
            path = NavigationPath(tuple(driver.waypoints[first_wp:]), "reached" if added else "failed",
                                  returned=bool(added) and back == "reached")
            kb.add_recovery(tid, Recovery(True, "recovered" if ok else "unresolved", decision.side,
                                          tuple(v.angle for v in added), decision.reason, path), tuple(added))
            yield Event("recover", {"trace": tid, "retry": True, "side": decision.side, "recovered": ok,
                                    "views_added": [v.angle for v in added]})

    def _recover_sides(self, driver, tid, target, r, views, first_side, missing, needed) -> list[View]:
        """Visit missing sides (the hook's choice first) and keep a view only for the side it was
        really taken from (camera bearing within 45° of that side's bearing).

        A stand the map allows may still be off the side's bearing (a chair between its table and
        its neighbours): 45–90° off, the agent steps round the target towards the bearing
        (:meth:`_step_round`); where the view still shows another side, the next, further radius
        is tried. A view that shows another side not captured yet is kept for that side (a
        single view's side frame may be a corner off) as evidence of the object, but does not
        count as the one sought."""
        front_bearing = (views[0].yaw_deg + 180.0 - SIDES.get(views[0].angle, 0.0)) % 360
        order = [first_side] + [m for m in missing if m != first_side]
        have = {v.angle for v in views}
        added: list[View] = []
        for side in order:
            if sum(v.angle in missing for v in added) >= max(needed, 1) or side not in SIDES:
                break
            if side in have:
                continue  # captured on the way to another side
            bearing = (front_bearing + SIDES[side]) % 360
            towards = (target.x_m + 3 * r * math.sin(math.radians(bearing)),
                       target.z_m + 3 * r * math.cos(math.radians(bearing)))
            # the orbit's circle may be hemmed in on that side (a table's chairs): from further
            # back a tester looks past what stands in between
            for radius in (r, 1.6 * r, 2.2 * r):
                outcome, _ = self._approach(driver, target, radius, towards=towards, within_deg=50.0, look_over=True)
                if outcome != "reached":
                    continue
                det = centre_on(driver, self.detector, target, phase="near")
                if det is None:
                    continue
                seen_from = (driver.pose.yaw_deg + 180.0) % 360
                if 45.0 < abs(angle_diff(seen_from, bearing)) <= 90.0:
                    det = self._step_round(driver, target, seen_from, bearing, det)
                    if det is None:
                        continue  # stepped round and lost it there
                    seen_from = (driver.pose.yaw_deg + 180.0) % 360
                obs = driver.obs
                shown = min(SIDES, key=lambda a: abs(angle_diff(seen_from, (front_bearing + SIDES[a]) % 360)))
                if shown != side and shown in have:
                    continue  # another side, captured before: no view for this one
                crop_path, frame_path, sig = self._sink(f"{tid}_r")(shown, obs, det)
                added.append(View(shown, obs.pose.yaw_deg, float(driver.steps), True, float(det.confidence),
                                  crop_path, frame_path, sig, True))
                have.add(shown)
                if shown == side:
                    break
        return added

    def _step_round(self, driver, target, seen_from: float, bearing: float, det: Detection) -> Detection | None:
        """Stood off a side's bearing (the stand the map allowed was at its corner): step round the
        target, at the same distance, to 30° short of that bearing, and centre it again wherever
        the step ended (there, or short of it where the way was refused: a refused walk has still
        turned the camera). ``det`` where no input was given; None where the target is lost."""
        turn = angle_diff(seen_from, bearing)
        b = math.radians(seen_from + turn - math.copysign(30.0, turn))
        d = math.dist(driver.pose.xz, (target.x_m, target.z_m))
        goal = (target.x_m + d * math.sin(b), target.z_m + d * math.cos(b))
        steps = driver.steps
        driver.go_to(*goal, within_m=0.15, phase="near", max_replans=3)
        if driver.steps == steps:
            return det  # no way there was planned: the view from here stands
        return centre_on(driver, self.detector, target, phase="near")

    def _recover_orbit(self, driver, tid, target, r, trace) -> tuple[list[View], bool]:
        """A trace with no views: approach from the side opposite the failed approach, orbit again."""
        start = trace.path.waypoints[0] if trace.path and trace.path.waypoints else None
        if start is not None:
            away = math.atan2(target.x_m - start.x_m, target.z_m - start.z_m)  # beyond the target
            towards = (target.x_m + 3 * r * math.sin(away), target.z_m + 3 * r * math.cos(away))
        else:
            towards = None
        outcome, _ = self._approach(driver, target, r, towards=towards)
        if outcome != "reached" or centre_on(driver, self.detector, target, phase="near") is None:
            return [], False
        result = orbit_capture(driver, self.detector, target, self._sink(f"{tid}_r"), steps=self.config.orbit_steps,
                               when_blocked=partial(self.brain.when_blocked, trace.category))
        driver.retrace([(w.x_m, w.z_m) for w in reversed(result.waypoints)][1:], phase="return")
        added = [replace(v, recovered=True) for v in result.views if v.confirmed]
        policy = self.brain.capture_policy(trace.category, result.reached)
        ok = policy.required > 0 and len({v.angle for v in added} & set(policy.angles)) >= policy.required
        return added, ok


def _documented_twin(trace: ObjectTrace, traces) -> ObjectTrace | None:
    """A completed (or recovered) trace or member trace of the same object as ``trace``
    (:func:`_overlap`): already documented."""
    def every(ts):
        for t in ts:
            yield t
            yield from t.members

    for t in every(traces):
        done = t.status == "completed" or (t.recovery is not None and t.recovery.result == "recovered")
        if t.id != trace.id and t.category == trace.category and done and \
                _overlap(t.position, t.extent_m[0], trace.position, trace.extent_m[0]):
            return t
    return None


def _overlap(a_xyz, a_width_m: float, b_xyz, b_width_m: float) -> bool:
    """Two estimates of one label nearer each other (in 3-D: a shelf's bottles stand one above
    the other) than half the smaller's width: they overlap by more than half, so they are one
    object."""
    return math.dist(a_xyz, b_xyz) < 0.5 * min(max(a_width_m, 0.05), max(b_width_m, 0.05))


def _distinct(cands: list[Candidate]) -> list[Candidate]:
    """One candidate per object (:func:`_overlap`): the tracker splits a small object's
    sightings from different angles into several estimates; the best-supported one is kept.
    Neighbours (a counter's stools 0.56 m apart, 0.4 m wide) stay apart."""
    kept: list[Candidate] = []
    for c in sorted(cands, key=lambda c: (-len(c.sightings), c.id)):
        if not any(k.label == c.label and _overlap(k.position, k.width_m, c.position, c.width_m)
                   for k in kept):
            kept.append(c)
    return sorted(kept, key=lambda c: c.id)


def same_object_m(c: Candidate) -> float:
    """How near another estimate of the same label must lie to be this object again: 0.8 m, or half
    its seen width for a big one (a bed), or a quarter of its typical length and width (a bus's
    estimates from its end and from its side lie metres apart; neighbouring buses stand farther)."""
    return max(0.8, 0.5 * c.width_m, SURFACE_TO_CENTRE_M.get(c.label, 0.0))


def _unwalled(driver: Driver, reached: dict[str, bool], centre_xz, half_m: float, axis_deg: float):
    """The sides that count as reachable: those reached, and those not reached with no wall beside
    them on the map (hemmed in by furniture, a table's chairs, they are reachable from further back,
    so they stay expected and self-verification goes there) or with a clear place to stand squarely
    on them (a chair between its table and the wall, seen from its open end). Also the latter, by
    name."""
    grid = driver.map

    def open_side(s: str) -> bool:
        bearing = (axis_deg + SIDES[s]) % 360
        return not grid.wall_beside(centre_xz, half_m, bearing) or grid.clear_stand(centre_xz, half_m, bearing)

    open_sides = [s for s in SIDES if not reached.get(s) and open_side(s)]
    return {s: bool(reached.get(s)) or s in open_sides for s in SIDES}, open_sides


def trace_position(scanned, seen, orbit_centre, width_m: float, agreed: bool = False) -> tuple[float, float, float]:
    """A trace's p̂: where the captured views' box rays cross (``seen``), unless that lies away from
    where the orbit circled (more than half the width, at least 0.5 m: one view's box was a
    neighbour's, as with two kitchen chairs 1.1 m apart) and the rays do not ``agree`` (three or
    more crossing within centimetres: then they all showed one object, and the orbit circled a
    poor estimate of it, a table's depth taken on the chair in front of it), when the orbit's
    centre is taken; either only within 3 m of the scans' estimate (``scanned``), which is kept
    otherwise."""
    if seen is not None and orbit_centre is not None and not agreed and \
            math.dist(seen, orbit_centre) > max(0.5, width_m / 2):
        seen = orbit_centre
    if seen is not None and math.dist(seen, (scanned[0], scanned[2])) <= 3.0:
        return (seen[0], scanned[1], seen[1])
    return scanned


def _projected(c: Candidate, obs, found):
    """The detection of ``c``'s label whose box contains ``c``'s projected position, if any."""
    h, w = obs.rgb.shape[:2]
    offset = angle_diff(obs.pose.yaw_deg, heading_to(obs.pose.x_m, obs.pose.z_m, *c.position[::2]))
    half = obs.hfov_deg / 2
    if abs(offset) >= half:
        return None
    u = w / 2 + math.tan(math.radians(offset)) / math.tan(math.radians(half)) * w / 2
    # with depth, the box must show something at the member's range, not a neighbour in front of
    # it (bottles along a shelf overlap when seen along the wall)
    yaw = math.radians(obs.pose.yaw_deg)
    ahead = (c.position[0] - obs.pose.x_m) * math.sin(yaw) + (c.position[2] - obs.pose.z_m) * math.cos(yaw)
    best = None
    for d in found:
        if d.label != c.label:
            continue
        x0, _, x1, _ = d.box
        slack = 0.15 * (x1 - x0) + 4
        if obs.depth_m is not None:
            r = box_depth(obs, d.box)
            if r is not None and abs(r * math.cos(math.radians(obs.pose.pitch_deg)) - ahead) > max(0.25, c.width_m / 2):
                continue
        if x0 - slack <= u <= x1 + slack:
            if best is None or abs((x0 + x1) / 2 - u) < abs((best.box[0] + best.box[2]) / 2 - u):
                best = d
    return best


@dataclass(frozen=True)
class Crossing:
    """Where an orbit's view rays cross, how far they pass from it (RMS), and how many there were."""

    xz: tuple[float, float]
    rms_m: float
    rays: int

    @property
    def agreed(self) -> bool:
        """Three or more rays within 0.1 m (RMS) of one point: they all showed one object (two
        rays always cross exactly, so they cannot tell)."""
        return self.rays >= 3 and self.rms_m <= 0.1


def _triangulate(frames) -> Crossing | None:
    """The point nearest (least squares) to the rays through the target's box centre in the
    orbit's confirmed views: from several sides these cross at the object, a far better p̂ than
    one view's depth. None with fewer than two views 30° apart."""
    import numpy as np

    from ..perception.tracking import pixel_ray

    rays = []
    for _, obs, det in frames:
        if det is None:
            continue
        w, h = obs.size
        d = pixel_ray(obs.pose, det.centre[0], det.centre[1], w, h, obs.hfov_deg)
        v = np.array([d[0], d[2]])
        n = np.linalg.norm(v)
        if n > 1e-6:
            rays.append((np.array(obs.pose.xz), v / n, obs.pose.yaw_deg))
    if len(rays) < 2:
        return None
    yaws = [r[2] for r in rays]
    spread = max(abs(angle_diff(a, b)) for a in yaws for b in yaws)
    if spread < 30.0:
        return None
    xz = cross_rays([(c, v) for c, v, _ in rays])
    if xz is None:
        return None
    p = np.array(xz)
    off = [float(np.linalg.norm((np.eye(2) - np.outer(v, v)) @ (p - c))) for c, v, _ in rays]
    return Crossing(xz, float(np.sqrt(np.mean(np.square(off)))), len(rays))
