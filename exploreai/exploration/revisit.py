"""Documenting from known stands: re-take a target's views from where an earlier run took them.

A reproduction knows, per object, the sides the baseline confirmed and where its camera stood for
each. Instead of circling the object (the orbit: some 90 inputs), the tester walks stand to stand
(nearest first), centres the target there and takes the view; the side a view shows is read
from where the camera really stood (its bearing from the target, against the front the baseline's
stands imply), as self-verification labels its views. A stand the world now refuses leaves its
side unreached; whether that side is still expected is the capture policy's call from the learned
map (:func:`~exploreai.exploration.document.unwalled`), so a side now against a wall is recorded
as not reachable, with its reason. Returns the same :class:`~exploreai.exploration.document.Documented`
as the orbit's skill, so group members, recovery and the EKB treat both alike.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from ..ekb import ExpectedViews, Failure, NavigationPath, ObjectTrace, SelectedTarget
from ..perception.tracking import Candidate
from ..rays import crossing, view_ray
from ..sides import CLOCKWISE, SIDE_OFFSET_DEG, angle_diff, front_of, heading_to, nearest_quarter, nearest_side
from .centre import centre_on
from .document import Documented, aim_target, judge_views, trace_position, unwalled
from .face import square_axis, surface_points
from .motion import Driver
from .occlusion import cover_from_here
from .state import Kit
from .views import REFIT_DEG, CaptureResult, Shot

__all__ = ["revisit", "front_of", "stand_failure"]

#: how near a known stand the tester stops: a stand 0.3 m short of it on the way in can put the
#: camera at the object's end (a sofa's end filling the frame, its box holding half of it)
STAND_WITHIN_M = 0.15
#: where the stand itself cannot be reached (the planner keeps more clearance than the body needs)
STAND_NEAR_M = 0.45

#: how far off the image centre (a share of the frame's width) a box may stay at a known stand: the
#: stand already faces the side, so the view needs the target in frame, not centred to a few pixels
#: (the orbit's 0.06 costs a turn and a tilt or two per view, a third of a reproduction's inputs)
CENTRED_PX = 0.15

#: a group member's stand this near one of the anchor's (or another taken) gives no new frame
EXTRA_APART_M = 0.5

#: a fit of the faces seen turning the sides by more than this relabels them (as an orbit's refit does)
TURNED_DEG = REFIT_DEG


def stand_failure(kind: str, side: str, x: float, z: float, why: str, step: int) -> Failure:
    """The record of a known stand that gave no view of ``side``: ``blocked`` (no way to it) or
    ``occluded`` (the object hidden from it); a diff's re-check reads the stand back
    (:func:`exploreai.diff.recheck.stand_of`)."""
    return Failure(kind, f"{side} view from its known stand ({x:.2f},{z:.2f}): {why}", step)


def revisit(kit: Kit, driver: Driver, cand: Candidate, trace_id: str, selected: SelectedTarget,
            support: tuple[tuple[str, ...], tuple[str, ...]], anchor: bool = False, *,
            views: tuple[tuple[str, float, float], ...], known_xz: tuple[float, float],
            extra: tuple[tuple[float, float], ...] = ()) -> Documented:
    """Take ``cand``'s views from the stands ``views`` (side, x, z: an earlier run's, about the
    object's place then, ``known_xz``: the object has not moved beyond its estimates' spread), and
    frames from the ``extra`` stands (where the earlier run saw a group's members from: the group's
    skill looks for them in every frame taken here)."""
    target = aim_target(cand, anchor, driver.pose.y_m)
    width = target.width_m
    stands = [(side, x, z) for side, x, z in views if side in SIDE_OFFSET_DEG]
    front = front_of(known_xz, stands)
    stands += [("", x, z) for x, z in extra if all(math.dist((x, z), (s[1], s[2])) > EXTRA_APART_M for s in stands)]
    first_wp = len(driver.waypoints)
    shots: list[Shot] = []
    reached = {s: False for s in CLOCKWISE}
    failures: list[Failure] = []
    left = list(dict.fromkeys(stands))
    walked = False
    refused: list[Failure] = []  # per known stand that gave no view: why (no way there, hidden from there)
    surface: list[np.ndarray] = []
    while left:
        side, x, z = min(left, key=lambda s: math.dist(driver.pose.xz, (s[1], s[2])))
        left.remove((side, x, z))
        if side and reached[side]:
            continue
        if not side and any(math.dist((x, z), s.obs.pose.xz) <= EXTRA_APART_M for s in shots):
            continue  # a member's stand beside one a frame was taken from already
        # the first walk is the far view's; from stand to stand it is the capture circuit (the orbit's phase)
        phase = "far" if not walked else "orbit"
        outcome = driver.go_to(x, z, within_m=STAND_WITHIN_M, phase=phase)
        if outcome != "reached":  # the map's clearance may not admit the very stand: near it will do
            outcome = driver.go_to(x, z, within_m=STAND_NEAR_M, phase=phase, max_replans=4)
        walked = walked or outcome == "reached"
        if outcome != "reached":
            if side:
                refused.append(stand_failure("blocked", side, x, z, f"no way to it ({outcome})", driver.steps))
            continue
        det = centre_on(driver, kit.detector, target, phase="near", tolerance_px=CENTRED_PX)
        if det is None:
            cover = cover_from_here(driver, target.xz, target.height_m, width) if side else None
            if cover is not None:  # what the earlier run saw from here is behind something now
                refused.append(stand_failure("occluded", side, x, z, f"hidden from it: something stands {cover:.1f} m "
                                             f"off, nearer than the object "
                                             f"({math.dist(driver.pose.xz, target.xz):.1f} m)", driver.steps))
            continue
        shown = nearest_side(angle_diff(front, heading_to(target.x_m, target.z_m, *driver.pose.xz)))
        reached[shown] = True
        shots.append(Shot(shown, driver.obs, det, driver.steps))
        pts = surface_points(driver.obs, det)
        if pts is not None:
            surface.append(pts)
    if not walked:
        failures.append(Failure("path_failure", f"could not reach any of {len(stands)} known stands", driver.steps))
    elif not shots:
        failures.append(Failure("target_lost", "no detection of the target from its known stands", driver.steps))
    found = crossing([r for r in (view_ray(s.obs, s.det) for s in shots) if r is not None])
    centre = found.xz if found else target.xz
    notes = [f"views re-taken from {len(stands)} known stands"]
    turned = _turned_front(surface, centre, width, front)
    if turned is not None:  # the object stands turned since: its sides are where its faces say
        notes.append(f"sides squared up to the faces seen: front at {turned:.0f}° (the known stands imply {front:.0f}°)")
        front = turned
        shots = [replace(s, side=nearest_side(angle_diff(front, heading_to(centre[0], centre[1], *s.obs.pose.xz))))
                 for s in shots]
        reached = {s: any(x.side == s for x in shots) for s in CLOCKWISE}
    reached, open_sides = unwalled(driver, reached, centre, width / 2, front)
    if open_sides:
        notes.append(f"{', '.join(open_sides)} not reached from the known stands but not walled off on the map: "
                     f"expected")
    kept, images, kept_paths, policy, status, failures, rationale = judge_views(kit, driver, cand, shots, reached,
                                                                                failures)
    failures = [*failures, *refused]  # last: verification reads the first failure as the trace's
    position = trace_position(cand.position, found.xz if found else None, None, width,
                              agreed=bool(found and found.agreed))
    outcome = "reached" if shots else "failed"
    trace = ObjectTrace(
        trace_id, cand.label, position, status, (width, cand.height_m, width), detections=support[0],
        scans=support[1], selected=selected,
        path=NavigationPath(tuple(driver.waypoints[first_wp:]), outcome, returned=False),
        views=tuple(kept), expected=ExpectedViews(policy.angles, policy.required, "; ".join([policy.reason, *notes])),
        failures=tuple(failures), rationale=rationale)
    # no extra frames: the stands' frames are the captures themselves (a group's members are looked for in them)
    capture = CaptureResult(tuple(shots), tuple(shots), reached, tuple(driver.waypoints[first_wp:]), 0, front,
                            (), tuple(notes), centre)
    return Documented(trace, tuple(images), capture, tuple(kept_paths))


def _turned_front(surface: list[np.ndarray], centre: tuple[float, float], width_m: float, front: float) -> float | None:
    """The front's bearing the faces seen from the stands give (the quarter of their square fit
    nearest ``front``), where it differs from ``front`` by more than :data:`TURNED_DEG`; else None."""
    if len(surface) < 2:
        return None
    pts = np.concatenate(surface)
    near = pts[np.hypot(pts[:, 0] - centre[0], pts[:, 1] - centre[1]) <= width_m / 2 + 0.3]
    axis = square_axis(near) if len(near) >= 30 else None
    if axis is None:
        return None
    new = nearest_quarter(axis, front)
    return new if abs(angle_diff(new, front)) > TURNED_DEG else None

