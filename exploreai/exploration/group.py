"""Grouped mode: a functional group's anchor documented with one orbit, its members seen in it.

The paper's grouping is LLM-interpreted and geometry-instantiated: the brain names the groups (a
table set: a table and its chairs; a shelf set: a shelf and its bottles) and this module assigns
members by distance to the anchor's trace. The orbit's close-up frames show small members a far
sweep cannot (bottles on a shelf): every orbit position's frame is looked at, since the oblique
positions between the sides show members from their sides. The frames holding members are kept
as a near-view scan; each member becomes a member trace with its own capture policy, its id kept.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from ..brain import Task
from ..ekb import DetectionRec, ExpectedViews, Failure, ObjectTrace, Scan
from ..ekb.records import View
from ..perception import Tracker, signature
from ..perception.signature import crop
from ..perception.tracking import Candidate, box_depth
from ..rays import project
from ..sides import CLOCKWISE, DIAGONAL_OFFSET_DEG, SIDE_OFFSET_DEG, angle_diff, completes, heading_to, nearest_side
from .document import Documented, unwalled
from .motion import Driver
from .scan import frame_rec
from .sink import Image
from .state import Kit, Spot
from .views import camera_of

__all__ = ["Grouped", "group_members", "distinct", "documented_already", "same_object", "GROUP_REACH_M",
           "ON_TOP_REACH_M", "MEMBER_SIDE_DEG"]

#: how far beyond the anchor's half width a group member may stand (metres)
GROUP_REACH_M = {"table": 1.0, "shelf": 0.45, "bar_counter": 1.1, "cabinet": 0.25}
#: members that stand on the anchor (a bottle on a table) lie within its footprint
ON_TOP_REACH_M = {"bottle": 0.25, "glass": 0.25, "tv": 0.25, "lamp": 0.25}
#: a member's side is seen from an orbit frame within this many degrees of its bearing, as the manifest counts a side
MEMBER_SIDE_DEG = 35.0


@dataclass(frozen=True)
class Grouped:
    trace: ObjectTrace  # the anchor's trace with its members
    scan: Scan | None  # the near-view scan of the frames that show members
    images: tuple[Image, ...]
    det_ids: dict[tuple, tuple[str, str]]


def same_object(a_xyz, a_width_m: float, b_xyz, b_width_m: float) -> bool:
    """Two estimates of one label nearer each other (in 3-D: a shelf's bottles stand one above
    the other) than half the smaller's width: they overlap by more than half, so they are one
    object."""
    return math.dist(a_xyz, b_xyz) < 0.5 * min(max(a_width_m, 0.05), max(b_width_m, 0.05))


def distinct(cands: list[Candidate]) -> list[Candidate]:
    """One candidate per object (:func:`same_object`): the tracker splits a small object's
    sightings from different angles into several estimates; the best-supported one is kept.
    Neighbours (a counter's stools 0.56 m apart, 0.4 m wide) stay apart."""
    kept: list[Candidate] = []
    for c in sorted(cands, key=lambda c: (-len(c.sightings), c.id)):
        if not any(k.label == c.label and same_object(k.position, k.width_m, c.position, c.width_m) for k in kept):
            kept.append(c)
    return sorted(kept, key=lambda c: c.id)


def _image_row(obs, point) -> float | None:
    """The image row a 3-D point projects to in ``obs``'s camera (None behind it)."""
    at = project(obs.pose, point, obs.rgb.shape[1], obs.rgb.shape[0], obs.hfov_deg)
    return None if at is None or at[2] <= 1e-3 else at[1]


def documented_already(c: Candidate, documented: list[Spot]) -> bool:
    """Whether ``c`` was documented already (its own trace, or a member of another group): an
    estimate of its label within half its width of one documented (room 80049's chair, documented
    on its own, then 0.1 m from there as a member of the table's set: the partial member is the
    trace the audit scored). A neighbour (the next chair, 0.6 m on) is not."""
    return any(s.label == c.label and math.dist((s.x_m, s.z_m), (c.position[0], c.position[2]))
               < 0.5 * max(c.width_m, 0.3) for s in documented)


def _projected(c: Candidate, obs, found):
    """The detection of ``c``'s label whose box contains ``c``'s projected position, if any: across
    the image, and, where the candidate's height was measured along its boxes' rays (depth or
    size), up and down too (bottles stacked on a shelf's levels share a column)."""
    w = obs.rgb.shape[1]
    offset = angle_diff(obs.pose.yaw_deg, heading_to(obs.pose.x_m, obs.pose.z_m, *c.position[::2]))
    half = obs.hfov_deg / 2
    if abs(offset) >= half:
        return None
    u = w / 2 + math.tan(math.radians(offset)) / math.tan(math.radians(half)) * w / 2
    v = _image_row(obs, c.position) if c.method in ("depth", "size") else None
    # with depth, the box must show something at the member's range, not a neighbour in front of
    # it (bottles along a shelf overlap when seen along the wall)
    yaw = math.radians(obs.pose.yaw_deg)
    ahead = (c.position[0] - obs.pose.x_m) * math.sin(yaw) + (c.position[2] - obs.pose.z_m) * math.cos(yaw)
    best = None
    for d in found:
        if d.label != c.label:
            continue
        x0, y0, x1, y1 = d.box
        slack = 0.15 * (x1 - x0) + 4
        if v is not None and not (y0 - 0.15 * (y1 - y0) - 4 <= v <= y1 + 0.15 * (y1 - y0) + 4):
            continue
        if obs.depth_m is not None:
            r = box_depth(obs, d.box, d.label)
            if r is not None and abs(r * math.cos(math.radians(obs.pose.pitch_deg)) - ahead) > max(0.25, c.width_m / 2):
                continue
        if x0 - slack <= u <= x1 + slack:
            if best is None or abs((x0 + x1) / 2 - u) < abs((best.box[0] + best.box[2]) / 2 - u):
                best = d
    return best


def _near_view_scan(kit: Kit, driver: Driver, tracker: Tracker, doc: Documented, member_labels, cycle: int):
    """Every orbit frame's member detections; the frames holding members as scan ``g{cycle}``.
    Only the captured sides' frames (squarely in front of each side) feed the tracker: an oblique
    frame's boxes of small members overlap their neighbours and would scatter the estimates into
    duplicates; there the members are only looked up."""
    capture = doc.capture
    shots = [(s.obs, path, None) for s, path in zip(capture.taken, doc.frame_paths)] + \
        [(obs, None, found) for obs, found in capture.frames]
    squarely = len(capture.taken)
    detections, frames, dets, images, det_ids = [], [], [], [], {}
    for k, (obs, path, found) in enumerate(shots):
        found = kit.detector.detect(obs) if found is None else found  # the orbit looked at its positions
        here = [d for d in found if d.label in member_labels]
        if not here:
            detections.append((obs, here, None))
            continue
        fid = f"g{cycle}f{len(frames)}"
        if path is None:
            path = f"scans/{fid}.png"
            images.append((path, obs.rgb))
        detections.append((obs, here, path))
        if k < squarely:
            for i, d in enumerate(here):
                det_ids[(tracker.frames, d.label, d.box)] = (f"{fid}d{i}", f"g{cycle}")
            tracker.update(obs, here)
        frames.append(frame_rec(fid, path, obs, driver.steps, kit.clock()))
        dets += [DetectionRec(f"{fid}d{i}", fid, d.label, d.confidence, d.box) for i, d in enumerate(here)]
    scan = Scan(f"g{cycle}", cycle, tuple(frames), tuple(dets), kit.clock()) if dets else None
    return detections, scan, images, det_ids


def _member_views(kit: Kit, c: Candidate, detections, front_bearing: float) -> tuple[list[View], set[str]]:
    """A member's best view per side (the frame nearest the side's bearing that shows it), and the
    sides the group's orbit stood on, whether it was made out there or not. A member also gets its
    best view half-way between each two sides, within 22.5° of that bearing (views.diagonal_views:
    the sides are named from the anchor's front, and which way the member was turned nobody saw)."""
    best: dict[str, tuple] = {}  # side -> (offset from the side's bearing, frame, detection, its saved path)
    passed: set[str] = set()
    for obs, found, path in detections:
        from_bearing = heading_to(c.position[0], c.position[2], obs.pose.x_m, obs.pose.z_m)
        rel = angle_diff(front_bearing, from_bearing)
        side = nearest_side(rel)
        off = abs(angle_diff(SIDE_OFFSET_DEG[side], rel))
        half = min(DIAGONAL_OFFSET_DEG, key=lambda d: abs(angle_diff(DIAGONAL_OFFSET_DEG[d], rel)))
        half_off = abs(angle_diff(DIAGONAL_OFFSET_DEG[half], rel))
        if off <= MEMBER_SIDE_DEG:
            passed.add(side)
        # a half-way view within 22.5° of its bearing: nearer it than any side's
        better = [(name, o) for name, o, limit in ((side, off, MEMBER_SIDE_DEG),
                                                   (half, half_off, 45.0 / 2))
                  if o <= limit and not (name in best and best[name][0] <= o)]
        det = _projected(c, obs, found) if better else None
        for name, o in better if det is not None else ():
            best[name] = (o, obs, det, path)
    views = []
    for side in (a for a in (*CLOCKWISE, *DIAGONAL_OFFSET_DEG) if a in best):
        _, obs, det, path = best[side]
        # the heading along which the member was seen (the camera aims at the anchor)
        seen_along = heading_to(obs.pose.x_m, obs.pose.z_m, c.position[0], c.position[2])
        views.append(View(side, seen_along, kit.clock(), True, float(det.confidence), "", path or "",
                          tuple(float(v) for v in signature(crop(obs.rgb, det.box))), step=int(obs.step),
                          camera=camera_of(obs), box=tuple(float(v) for v in det.box)))
    return views, passed


def group_members(kit: Kit, driver: Driver, tracker: Tracker, task: Task, doc: Documented, anchor: Candidate,
                  cycle: int, documented: list[Spot], support) -> Grouped:
    """Attach the members seen around a group anchor in its orbit views, as member traces.
    ``support(candidate)`` gives a candidate's detection and scan ids."""
    trace = doc.trace
    group = next(((name, cats[1:]) for name, cats in task.groups if cats and cats[0] == anchor.label), None)
    if group is None or doc.capture is None or not doc.capture.taken:
        return Grouped(trace, None, (), {})
    name, member_labels = group
    detections, scan, images, det_ids = _near_view_scan(kit, driver, tracker, doc, member_labels, cycle)

    def reach(label: str) -> float:
        beyond = GROUP_REACH_M.get(anchor.label, 1.0)
        if anchor.label != "shelf":  # a shelf holds its bottles within its own reach
            beyond = min(beyond, ON_TOP_REACH_M.get(label, beyond))
        return anchor.width_m / 2 + beyond

    pool = distinct([c for c in tracker.candidates if c.label in member_labels and c.id != anchor.id
                     and math.dist((c.position[0], c.position[2]), (trace.position[0], trace.position[2]))
                     <= reach(c.label) and not documented_already(c, documented)])
    if not pool:
        return Grouped(replace(trace, group=name), scan, tuple(images), det_ids)
    # sides are relative to the anchor's front (where its orbit began, squared up to its face)
    front_bearing = doc.capture.axis_deg
    members = []
    for c in pool:
        views, passed = _member_views(kit, c, detections, front_bearing)
        if not views:
            continue  # not seen from the group's orbit: left for its own trace
        # the member's own capture policy, from the sides the group's orbit stood on: a member
        # short of its views is partial, and RecoverMissingTrace visits its missing sides
        reachable, _ = unwalled(driver, {a: a in passed for a in CLOCKWISE}, (c.position[0], c.position[2]),
                                max(c.width_m, 0.3) / 2, front_bearing)
        policy = kit.brain.capture_policy(c.label, reachable)
        have = {v.angle for v in views}
        complete = completes(have, policy.angles, policy.required)
        missing = [a for a in policy.angles if a not in have]
        dets, scans = support(c, det_ids)
        members.append(ObjectTrace(
            f"{trace.id}-m{len(members)}-{c.id}", c.label, c.position, "completed" if complete else "partial",
            (max(c.width_m, 0.1), 0.0, max(c.width_m, 0.1)), group=name, detections=dets, scans=scans,
            views=tuple(views), expected=ExpectedViews(policy.angles, policy.required, policy.reason),
            failures=() if complete else (Failure("missing_view", f"missing {', '.join(missing)}", driver.steps),),
            rationale=kit.brain.record(c.label, {"support": len(c.frames), "confidence": c.confidence,
                                                 "group": name, "views": [v.angle for v in views]}
                                       | ({} if complete else {"missing": missing}))))
    return Grouped(replace(trace, group=name, members=tuple(members)), scan, tuple(images), det_ids)
