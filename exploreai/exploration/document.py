"""One target documented: approach, centre, orbit, decide what the views are worth, build the trace.

The body of Algorithm 1's loop for one selected candidate: far-view navigation to the approach
radius, near-view centring (stepping back once where the target is not made out up close), the
36-step orbit, its path reversed, the capture policy applied to the sides the orbit and the map
say are reachable, and the object trace ⟨id, c, p̂, D, S, N, V, R, F⟩ with its views' images.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import partial
from typing import NamedTuple

from ..brain.types import CapturePolicy
from ..ekb import ExpectedViews, Failure, NavigationPath, ObjectTrace, SelectedTarget
from ..ekb.records import View
from ..perception.signature import crop
from ..perception.tracking import HEIGHT_PRIOR_M, Candidate
from ..rays import crossing, view_ray
from ..sides import CLOCKWISE, completes, side_bearing
from .centre import Target, centre_on
from .motion import Driver
from .navigate import approach, approach_radius
from .orbit import orbit_capture
from .sink import Image
from .state import Kit
from .views import CaptureResult, Shot, label_by_stand, to_view

__all__ = ["Documented", "Judged", "document", "judge_views", "keep_views", "unwalled", "trace_position"]


@dataclass(frozen=True)
class Documented:
    """A trace, the images its views refer to, and the orbit behind it (None where there was none)."""

    trace: ObjectTrace
    images: tuple[Image, ...]
    capture: CaptureResult | None
    frame_paths: tuple[str | None, ...] = ()  # per ``capture.taken`` shot: the path its frame is kept at, or None


def keep_views(key: str, shots, recovered: bool = False, t_s: float = 0.0) -> tuple[list[View], list[Image], list[str]]:
    """The EKB views of ``shots`` with their crop and frame images under ``views/`` (named by
    ``key`` and side), and each shot's frame path; ``t_s`` is the run's clock as they are kept."""
    views, images, paths, used = [], [], [], set()
    for i, shot in enumerate(shots):
        name = f"{key}_{shot.side}" if f"{key}_{shot.side}" not in used else f"{key}_{shot.side}_{i}"
        used.add(name)
        crop_path, frame_path = f"views/{name}.png", f"views/{name}_frame.png"
        if shot.det is not None:
            images.append((crop_path, crop(shot.obs.rgb, shot.det.box)))
        images.append((frame_path, shot.obs.rgb))
        views.append(to_view(shot, crop_path, frame_path, recovered, t_s))
        paths.append(frame_path)
    return views, images, paths


def unwalled(driver: Driver, reached: dict[str, bool], centre_xz, half_m: float, axis_deg: float):
    """The sides that count as reachable: those reached, and those not reached with no wall beside
    them on the map (hemmed in by furniture, a table's chairs, they are reachable from further back,
    so they stay expected and self-verification goes there) or with a clear place to stand squarely
    on them (a chair between its table and the wall, seen from its open end). Also the latter, by
    name."""
    grid = driver.map

    def open_side(s: str) -> bool:
        bearing = side_bearing(axis_deg, s)
        return not grid.wall_beside(centre_xz, half_m, bearing) or grid.clear_stand(centre_xz, half_m, bearing)

    open_sides = [s for s in CLOCKWISE if not reached.get(s) and open_side(s)]
    return {s: bool(reached.get(s)) or s in open_sides for s in CLOCKWISE}, open_sides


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


class Judged(NamedTuple):
    views: list[View]
    images: list[Image]
    kept_paths: list[str]
    policy: object  # the brain's CapturePolicy
    status: str
    failures: list[Failure]
    rationale: str


def judge_views(kit: Kit, driver: Driver, cand: Candidate, shots, reached: dict[str, bool],
                failures: list[Failure], unsided: str = "") -> Judged:
    """The views of ``shots`` kept, the capture policy for the sides ``reached``, the status it gives
    (completed, partial, failed), ``failures`` with the missing views added, and the evidence record:
    what every way of taking a target's views ends with (the orbit, the known stands).
    ``unsided``: why the orbit's frames showed the target has no sides (a picture facing every
    viewer); then a confirmed view from any side completes it (every side stays expected, none is
    held out of reach: a later run's view from another side is no lost view)."""
    views, images, kept_paths = keep_views(cand.id, shots, t_s=kit.clock())
    seen = any(v.confirmed for v in views)
    policy = CapturePolicy(CLOCKWISE, 1, unsided) if unsided and seen else kit.brain.capture_policy(cand.label, reached)
    confirmed = {v.angle for v in views if v.confirmed} & set(policy.angles)
    complete = completes(confirmed, policy.angles, policy.required)
    status = "completed" if complete else ("partial" if views else "failed")
    failures = list(failures)
    missing = [] if complete else [a for a in policy.angles if a not in confirmed]
    if views and not complete:
        failures.append(Failure("missing_view", f"missing {', '.join(missing)}", driver.steps))
    evidence = {"support": len(cand.frames), "confidence": cand.confidence, "views": sorted(confirmed)}
    rationale = kit.brain.record(cand.label, evidence | ({"missing": missing} if missing else {}))
    return Judged(views, images, kept_paths, policy, status, failures, rationale)


def aim_target(cand: Candidate, anchor: bool, eye_m: float) -> Target:
    """The target to walk to and look at: the candidate's estimate, aimed at its typical centre
    height; a group anchor taller than the eye (a shelf) holds members at every height and is
    aimed at its visible centre, so the orbit's frames show every row of bottles."""
    tall = HEIGHT_PRIOR_M.get(cand.label, 0.8)
    aim = tall / 2 + (cand.position[1] if cand.method == "depth" else 0)
    if cand.method == "depth" and anchor and tall > eye_m:
        aim = cand.position[1]
    return Target(cand.label, cand.position[0], cand.position[2], max(cand.width_m, 0.3), aim)


def document(kit: Kit, driver: Driver, cand: Candidate, trace_id: str, selected: SelectedTarget,
             support: tuple[tuple[str, ...], tuple[str, ...]], anchor: bool = False, reverse: bool = True) -> Documented:
    """Approach, centre and orbit ``cand``; the trace with its status, expected views and failures.
    ``reverse``: walk the orbit's path back afterwards (towards the scan state it came from)."""
    target = aim_target(cand, anchor, driver.pose.y_m)
    width = target.width_m
    first_wp = len(driver.waypoints)
    radius = approach_radius(driver, target, kit.approach_margin_m)
    # from the side it was seen from (the sighting nearest where we stand): the near side of
    # a wall is not always the side the object stands on (a painting on the next room's wall)
    seen_from = min((s.pose.xz for s in cand.sightings), key=lambda p: math.dist(p, driver.pose.xz), default=None)
    outcome, goal = approach(driver, target, radius, towards=seen_from)
    failures: list[Failure] = []
    reached = {s: False for s in CLOCKWISE}
    notes: list[str] = []
    result = None
    if outcome == "reached":
        det = centre_on(driver, kit.detector, target, phase="near")
        if det is None:
            # not made out up close (a thin sign seen from below): step back and look again
            if approach(driver, target, 1.6 * radius, within_deg=60.0)[0] == "reached":
                det = centre_on(driver, kit.detector, target, phase="near")
        if det is None:
            failures.append(Failure("target_lost", "no detection of the target after the approach", driver.steps))
        else:
            result = orbit_capture(driver, kit.detector, target, steps=kit.orbit_steps, stride_deg=kit.orbit_stride_deg,
                                   when_blocked=partial(kit.brain.when_blocked, cand.label))
            notes = list(result.decisions)
            reached, open_sides = unwalled(driver, result.reached, result.centre_xz, width / 2, result.axis_deg)
            if open_sides and not result.unsided:
                notes.append(f"{', '.join(open_sides)} not reached on the orbit but not walled off on the map: "
                             f"expected")
            if reverse:  # reverse the orbit path before returning
                driver.retrace([(w.x_m, w.z_m) for w in reversed(result.waypoints)][1:], phase="return")
    else:
        failures.append(Failure("path_failure" if outcome == "failed" else "blocked",
                                f"could not reach {goal[0]:.1f},{goal[1]:.1f}", driver.steps))
    found = crossing([r for r in (view_ray(s.obs, s.det) for s in result.taken) if r is not None]) \
        if result is not None else None
    position = trace_position(cand.position, found.xz if found else None, result.centre_xz if result else None,
                              width, agreed=bool(found and found.agreed))
    shots: tuple[Shot, ...] = label_by_stand(result.shots, result.axis_deg, (position[0], position[2])) \
        if result is not None else ()
    views, images, kept_paths, policy, status, failures, rationale = judge_views(
        kit, driver, cand, shots, reached, failures, result.unsided if result is not None else "")
    trace = ObjectTrace(
        trace_id, cand.label, position, status, (width, cand.height_m, width), detections=support[0],
        scans=support[1],
        selected=selected,
        path=NavigationPath(tuple(driver.waypoints[first_wp:]), outcome if outcome != "reached" or views else "failed",
                            returned=outcome == "reached"),
        views=tuple(views), expected=ExpectedViews(policy.angles, policy.required, "; ".join([policy.reason, *notes])),
        failures=tuple(failures), rationale=rationale)
    # the frame of each capture taken, where a kept view shows it (a relabelled view is a new
    # record of the same frame): a group's near-view scan refers to it instead of writing it again
    paths = tuple(next((p for s, p in zip(shots, kept_paths) if s.obs is t.obs), None) for t in result.taken) \
        if result is not None else ()
    return Documented(trace, tuple(images), result, paths)
