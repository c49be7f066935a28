"""RecoverMissingTrace (the paper's Algorithm 2): go back for what a trace is missing.

For a trace short of its views the agent visits the missing sides (the verification hook's
choice first), from further back where the orbit's circle was hemmed in; for a trace with no
views it approaches from the far side and orbits again. Each attempt returns to the nearest scan
state; its walk is the recovery's own path. Returns records and images; writes nothing.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import partial
from typing import Callable

from ..brain import VerifyDecision
from ..ekb import NavigationPath, ObjectTrace, Recovery
from ..ekb.records import View
from ..perception import Detection
from ..perception.tracking import HEIGHT_PRIOR_M
from ..sides import SIDE_OFFSET_DEG, angle_diff, completes, front_of, heading_to, nearest_side, side_bearing
from .centre import Target, centre_on
from .document import keep_views
from .group import same_object
from .motion import Driver
from .navigate import approach, approach_radius
from .orbit import orbit_capture
from .sink import Image
from .state import Kit
from .views import Shot

__all__ = ["Recovered", "recover_trace", "documented_twin", "step_round"]


@dataclass(frozen=True)
class Recovered:
    recovery: Recovery
    views: tuple[View, ...]
    images: tuple[Image, ...]


def documented_twin(trace: ObjectTrace, traces) -> ObjectTrace | None:
    """A completed (or recovered) trace or member trace of the same object as ``trace``
    (:func:`~exploreai.exploration.group.same_object`): already documented."""
    def every(ts):
        for t in ts:
            yield t
            yield from t.members

    for t in every(traces):
        done = t.status == "completed" or (t.recovery is not None and t.recovery.result == "recovered")
        if t.id != trace.id and t.category == trace.category and done and \
                same_object(t.position, t.extent_m[0], trace.position, trace.extent_m[0]):
            return t
    return None


def recover_trace(kit: Kit, driver: Driver, trace: ObjectTrace, decision: VerifyDecision,
                  home: Callable[[], tuple[float, float]], further: bool = False) -> Recovered:
    """One self-verification attempt at ``trace`` (the hook chose to retry it from ``decision.side``);
    afterwards the agent walks back to ``home()``, the scan state nearest where the attempt ended.
    ``further``: a trace with no views whose target was well seen (``TraceReview.well_seen``) is
    also approached from further back where the near stands are walled off or do not make it out."""
    exp = trace.expected
    angles, required = (exp.angles, exp.required) if exp is not None else ((), 2)
    confirmed = {v.angle for v in trace.views if v.confirmed}
    missing = tuple(a for a in angles if a not in confirmed)
    target = Target(trace.category, trace.position[0], trace.position[2], max(trace.extent_m[0], 0.3),
                    HEIGHT_PRIOR_M.get(trace.category, 0.8) / 2)
    r = approach_radius(driver, target, kit.approach_margin_m)
    confirmed_views = [v for v in trace.views if v.confirmed]
    first_wp = len(driver.waypoints)
    key = f"{trace.id}_r"
    if confirmed_views:
        shots = _recover_sides(kit, driver, target, r, confirmed_views, decision.side, missing,
                               required - len(confirmed & set(angles)))
        added, images, _ = keep_views(key, shots, recovered=True, t_s=kit.clock())
        ok = bool(added) and completes(confirmed | {v.angle for v in added}, angles, required)
    else:
        shots, ok = _recover_orbit(kit, driver, target, r, trace, further)
        added, images, _ = keep_views(key, shots, recovered=True, t_s=kit.clock())
    # back to the nearest scan state, as after every capture; the walk is the recovery's path
    back = driver.go_to(*home(), within_m=0.3, phase="return")
    path = NavigationPath(tuple(driver.waypoints[first_wp:]), "reached" if added else "failed",
                          returned=bool(added) and back == "reached")
    recovery = Recovery(True, "recovered" if ok else "unresolved", decision.side, tuple(v.angle for v in added),
                        decision.reason, path)
    return Recovered(recovery, tuple(added), tuple(images))


def _recover_sides(kit: Kit, driver: Driver, target: Target, r: float, views: list[View], first_side: str,
                   missing: tuple[str, ...], needed: int) -> list[Shot]:
    """Visit missing sides (the hook's choice first) and keep a view only for the side it was
    really taken from (camera bearing within 45° of that side's bearing).

    A stand the map allows may still be off the side's bearing (a chair between its table and
    its neighbours): 45–90° off, the agent steps round the target towards the bearing
    (:func:`step_round`); where the view still shows another side, the next, further radius
    is tried. A view that shows another side not captured yet is kept for that side (a
    single view's side frame may be a corner off) as evidence of the object, but does not
    count as the one sought."""
    stands = [(v.angle, v.camera[0], v.camera[2]) for v in views if v.camera is not None and v.angle in SIDE_OFFSET_DEG]
    front_bearing = front_of(target.xz, stands) if stands else \
        (views[0].yaw_deg + 180.0 - SIDE_OFFSET_DEG.get(views[0].angle, 0.0)) % 360
    order = [first_side] + [m for m in missing if m != first_side]
    have = {v.angle for v in views}
    added: list[Shot] = []
    for side in order:
        if sum(s.side in missing for s in added) >= max(needed, 1) or side not in SIDE_OFFSET_DEG:
            break
        if side in have:
            continue  # captured on the way to another side
        bearing = side_bearing(front_bearing, side)
        towards = (target.x_m + 3 * r * math.sin(math.radians(bearing)),
                   target.z_m + 3 * r * math.cos(math.radians(bearing)))
        # the orbit's circle may be hemmed in on that side (a table's chairs): from further
        # back a tester looks past what stands in between
        for radius in (r, 1.6 * r, 2.2 * r):
            outcome, _ = approach(driver, target, radius, towards=towards, within_deg=50.0, look_over=True)
            if outcome != "reached":
                continue
            det = centre_on(driver, kit.detector, target, phase="near")
            if det is None:
                continue
            seen_from = heading_to(target.x_m, target.z_m, *driver.pose.xz)  # where the camera stands
            if 45.0 < abs(angle_diff(seen_from, bearing)) <= 90.0:
                det = step_round(kit, driver, target, seen_from, bearing, det)
                if det is None:
                    continue  # stepped round and lost it there
                seen_from = heading_to(target.x_m, target.z_m, *driver.pose.xz)
            shown = nearest_side(angle_diff(front_bearing, seen_from))
            if shown != side and shown in have:
                continue  # another side, captured before: no view for this one
            added.append(Shot(shown, driver.obs, det, driver.steps))
            have.add(shown)
            if shown == side:
                break
    return added


def step_round(kit: Kit, driver: Driver, target: Target, seen_from: float, bearing: float,
               det: Detection) -> Detection | None:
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
    return centre_on(driver, kit.detector, target, phase="near")


def _recover_orbit(kit: Kit, driver: Driver, target: Target, r: float, trace: ObjectTrace,
                   further: bool = False) -> tuple[list[Shot], bool]:
    """A trace with no views: approach from the side opposite the failed approach, orbit again.
    ``further``: where no stand at the approach radius is reached or makes the target out, from
    1.6 and 2.2 times as far, looking over what stands between (a picture over a bed's headboard,
    a chair hemmed in by its neighbours: every stand near it is on them), as the missing sides are."""
    start = trace.path.waypoints[0] if trace.path and trace.path.waypoints else None
    if start is not None:
        away = math.atan2(target.x_m - start.x_m, target.z_m - start.z_m)  # beyond the target
        towards = (target.x_m + 3 * r * math.sin(away), target.z_m + 3 * r * math.cos(away))
    else:
        towards = None
    for radius in (r, 1.6 * r, 2.2 * r) if further else (r,):
        outcome, _ = approach(driver, target, radius, towards=towards, look_over=radius > r)
        if outcome == "reached" and centre_on(driver, kit.detector, target, phase="near") is not None:
            break
    else:
        return [], False
    result = orbit_capture(driver, kit.detector, target, steps=kit.orbit_steps, stride_deg=kit.orbit_stride_deg,
                           when_blocked=partial(kit.brain.when_blocked, trace.category))
    driver.retrace([(w.x_m, w.z_m) for w in reversed(result.waypoints)][1:], phase="return")
    shots = [s for s in result.shots if s.confirmed]
    if result.unsided and shots:  # a picture facing every viewer: its one confirmed view completes it
        return shots, True
    policy = kit.brain.capture_policy(trace.category, result.reached)
    return shots, completes({s.side for s in shots}, policy.angles, policy.required)
