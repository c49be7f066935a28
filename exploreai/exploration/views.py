"""The views an orbit captured: their records, and a tester's checks of each photo afterwards.

After the orbit, in this order: an object set at an angle is squared up again from the footprint
seen all round (:func:`refit_axis`); each view is labelled with the side its camera heading shows
(:func:`label_by_heading`); a side with no confirmed view takes the orbit frame nearest its bearing
in which the target was made out (:func:`fill_from_frames`); the half-way views are added
(:func:`faceless_views`). Once the trace's position is known, each view is named again by where its
camera stood, seen from there (:func:`label_by_stand`). :func:`to_view` turns a shot into the
EKB's :class:`~exploreai.ekb.records.View`. All pure: nothing here writes a file.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from ..app import Observation
from ..ekb.records import View, Waypoint
from ..perception import Detection, signature
from ..perception.signature import crop
from ..sides import DIAGONAL_OFFSET_DEG, SIDE_OFFSET_DEG, angle_diff, heading_to, nearest_quarter, nearest_side, side_bearing
from .centre import Target, match_target
from .face import square_axis, surface_points

__all__ = ["Shot", "CaptureResult", "to_view", "camera_of", "label_by_heading", "label_by_stand", "fill_from_frames",
           "refit_axis", "FILL_DEG", "REFIT_DEG", "SIDE_HEADING_DEG", "free_axis", "diagonal_views", "faceless_views",
           "footprint_axis", "flatness", "seen_from", "FLAT", "FLAT_DEPTH_TOLERANCE",
           "RELIEF_TOLERANCES", "BILLBOARD_SPREAD_DEG"]


@dataclass(frozen=True)
class Shot:
    """One view as captured: the side it is taken for, the frame, the target's box in it (None:
    the detector did not make the target out there), and the step count when it was taken."""

    side: str
    obs: Observation
    det: Detection | None
    step: int

    @property
    def confirmed(self) -> bool:
        return self.det is not None

    @property
    def yaw_deg(self) -> float:
        return self.obs.pose.yaw_deg


@dataclass(frozen=True)
class CaptureResult:
    """What one orbit gave: the views kept (one per side as captured; relabelled by heading, two
    may show one side), every capture in the order taken (a view later replaced included: its ray
    still saw the target), which sides an orbit position reached, the path, every position's frame
    with its detections, and the capture policy's notes."""

    shots: tuple[Shot, ...] = ()
    taken: tuple[Shot, ...] = ()
    reached: dict[str, bool] = field(default_factory=dict)
    waypoints: tuple[Waypoint, ...] = ()
    blocked_steps: int = 0
    axis_deg: float = 0.0  # the front's bearing from the target (squared up to its face)
    frames: tuple[tuple[Observation, list[Detection]], ...] = ()
    decisions: tuple[str, ...] = ()
    centre_xz: tuple[float, float] | None = None  # the orbit's centre at its end (re-centred on the box rays)
    unsided: str = ""  # why the target was judged to have no sides (a picture facing every viewer), or ""


#: a box is a flat face turned to the camera when this share of its pixels near the object's depth
#: lie at the median depth, to the depth image's precision (a sprite, a painting seen squarely)
FLAT = 0.75
#: the depth image's precision, as a share of the depth: pixels this close to the median lie at it
#: (a centimetre at 2 m; a world's float depth agrees to a millimetre on a plane, Doom's 8-bit
#: buffer gives a sprite's pixels one level, 0.24 m apart from the next, so any tolerance finer than
#: a level counts a sprite alike)
FLAT_DEPTH_TOLERANCE = 0.005
#: the narrowest object, in depth tolerances, whose relief the depth image can show: a round one
#: (a bottle, a post) ``w`` wide recedes by ``w/2``, and FLAT of its pixels lie within one tolerance
#: of their median while ``w`` is under 10 tolerances (0.79 at 8, 0.72 at 12): under 12 there is no
#: judgement (at a 90° view, a box under 3 % of the frame's width, whatever the depth)
RELIEF_TOLERANCES = 12.0
#: a target flat towards the camera in every frame of a run of the orbit, seen from directions
#: this far apart (one frame after another, none missing it), faces every viewer: a sprite
BILLBOARD_SPREAD_DEG = 40.0


def flatness(obs: Observation, box) -> float | None:
    """How flat towards the camera the object in ``box`` is, from the (planar) depth image: of the
    box's pixels within the object's width (in metres, from the box and its median depth) of the
    median depth, the share at the median, to half a percent of it (:data:`FLAT_DEPTH_TOLERANCE`).
    A picture parallel to the image plane (a Doom sprite, a painting seen squarely with the camera
    level) lies at one planar depth and scores near 1, less the background its box takes in; a
    solid's visible surface recedes, by centimetres even on a curved face seen close (a trunk, a
    canopy, a post), and scores low. ``benchmarks/flatness.py`` (the oracle's boxes, all round):
    66 of 73 Freedoom things flat along 40° or more of orbit (the rest trees), none of the six
    scenes' 125 objects nor of 140 in 14 random places along more than 10°. None without depth,
    for a box too narrow for its relief to show (:data:`RELIEF_TOLERANCES`), or one whose pixels
    split between the object and what lies far past it."""
    depth = obs.depth_m
    if depth is None:
        return None
    h, w = depth.shape
    x0, y0, x1, y1 = (int(round(v)) for v in box)
    x0, y0, x1, y1 = max(0, x0), max(0, y0), min(w, x1), min(h, y1)
    d = depth[y0:y1, x0:x1]
    d = d[np.isfinite(d)]
    if x1 <= x0 or y1 <= y0 or d.size < 16:
        return None
    med = float(np.median(d))
    width_m = 2.0 * med * math.tan(math.radians(obs.hfov_deg) / 2) * (x1 - x0) / w
    tol = max(FLAT_DEPTH_TOLERANCE * med, 0.002)
    if width_m < RELIEF_TOLERANCES * tol:  # too narrow for its relief to show at this depth
        return None
    near = d[np.abs(d - med) <= max(width_m, 0.3)]
    if near.size == 0:  # the pixels split between the object and what lies far past it: no judgement
        return None
    return float((np.abs(near - med) <= tol).mean())


def seen_from(obs: Observation, box) -> float:
    """The heading of the line of sight through ``box``'s centre: the direction the object is seen
    from (the camera's heading, turned by the box's offset from the image's centre)."""
    w = obs.size[0]
    t = math.tan(math.radians(obs.hfov_deg) / 2)
    u = ((box[0] + box[2]) / 2 - w / 2) / (w / 2)
    return (obs.pose.yaw_deg + math.degrees(math.atan(u * t))) % 360


def camera_of(obs: Observation) -> tuple[float, float, float, float, float]:
    """A frame's camera pose as a view records it: ``(x, y, z, yaw, pitch)``."""
    p = obs.pose
    return (float(p.x_m), float(p.y_m), float(p.z_m), float(p.yaw_deg), float(p.pitch_deg))


def to_view(shot: Shot, crop_path: str = "", frame_path: str = "", recovered: bool = False, t_s: float = 0.0) -> View:
    """The EKB record of a shot: side, camera pose, the target's box, step and time, confirmation
    and appearance signature."""
    det = shot.det
    sig = tuple(float(v) for v in signature(crop(shot.obs.rgb, det.box))) if det is not None else ()
    return View(shot.side, shot.yaw_deg, float(t_s), det is not None, float(det.confidence) if det else 0.0,
                crop_path if det is not None else "", frame_path, sig, recovered, step=int(shot.step),
                camera=camera_of(shot.obs), box=tuple(float(v) for v in det.box) if det is not None else None)


#: how far a view's camera heading may turn from its side's (looking at the target from that side)
#: and still show that side: the nearest of four sides, as the views are scored
SIDE_HEADING_DEG = 45.0


def label_by_heading(result: CaptureResult) -> CaptureResult:
    """Give each view the side its camera heading shows. Centring on the box turns the camera
    towards the object as seen, not towards the orbit's centre: where the estimate was off, or a
    capture at an angle was steep, a view taken for ``back`` may show the object's left. A tester
    checks each photo against where it was taken; a side whose only view shows another side is
    left missing, for self-verification."""
    shots = []
    for s in result.shots:
        rel = angle_diff(result.axis_deg, (s.yaw_deg + 180.0) % 360)  # where the camera stood, from the front
        if abs(angle_diff(SIDE_OFFSET_DEG[s.side], rel)) > SIDE_HEADING_DEG:
            s = replace(s, side=nearest_side(rel))
        shots.append(s)
    return replace(result, shots=tuple(shots))


def label_by_stand(shots: tuple[Shot, ...], axis_deg: float, centre_xz) -> tuple[Shot, ...]:
    """Name each view again by where its camera stood, seen from the trace's estimate ``centre_xz``
    (the views' box rays crossed there): the side a view shows is the one its stand faces, as a
    tester and the paper's ±45° rule count it. The orbit circled its own centre, which may lie
    off the object (a table's depth taken on the chair before it, 1 m off): its positions, and
    the frames taken at them with the camera turned to a part of the object, stood on other
    sides of the object than the orbit meant. A side view more than 45° from its side's bearing
    takes the side it stands on; a half-way view more than 22.5° from its bearing, the half-way
    name it stands nearest (:data:`~exploreai.sides.DIAGONAL_OFFSET_DEG`)."""
    out = []
    for s in shots:
        rel = angle_diff(axis_deg, heading_to(centre_xz[0], centre_xz[1], *s.obs.pose.xz)) % 360
        names = SIDE_OFFSET_DEG if s.side in SIDE_OFFSET_DEG else DIAGONAL_OFFSET_DEG
        limit = 45.0 if s.side in SIDE_OFFSET_DEG else 22.5
        if s.side in names and abs(angle_diff(names[s.side], rel)) > limit:
            s = replace(s, side=min(names, key=lambda n: abs(angle_diff(names[n], rel))))
        out.append(s)
    return tuple(out)


#: how far from a side's bearing an orbit position's frame may stand to show that side instead
FILL_DEG = 25.0


def nearest_frame(result: CaptureResult, label: str, target: Target, bearing: float):
    """The orbit frame nearest ``bearing`` from the target, within ``FILL_DEG``, in which the
    detector made the target out: ``(frame, its box)``, or None."""
    best = None
    for obs, found in result.frames:
        off = abs(angle_diff(bearing, heading_to(target.x_m, target.z_m, *obs.pose.xz)))
        if off <= FILL_DEG and (best is None or off < best[0]):
            det = match_target(found, label, obs, target)
            if det is not None:
                best = (off, obs, det)
    return None if best is None else best[1:]


def fill_from_frames(result: CaptureResult, label: str, target: Target, wanted, step: int) -> CaptureResult:
    """A side with no confirmed view (the target not made out at its exact bearing, or the way
    there blocked) takes the orbit position's frame nearest that bearing, within ``FILL_DEG``, in
    which the detector did make the target out: the side seen at a slight angle."""
    confirmed = {s.side for s in result.shots if s.confirmed}
    shots, taken, reached = list(result.shots), list(result.taken), dict(result.reached)
    for side in (s for s in wanted if s not in confirmed):
        best = nearest_frame(result, label, target, side_bearing(result.axis_deg, side))
        if best is None:
            continue
        shot = Shot(side, *best, step)
        taken.append(shot)
        shots = [s for s in shots if s.side != side] + [shot]
        reached[side] = True
    return replace(result, shots=tuple(shots), taken=tuple(taken), reached=reached)


def free_axis(result: CaptureResult, label: str, target: Target, tol_deg: float, step: int) -> CaptureResult:
    """Sides chosen where the orbit reached, for a target that shows no face (a round table, a
    lamp, a bottle): its front is the tester's choice, not the object's. Four views a quarter turn
    apart show four sides however the object is turned; a view at an angle (the way round
    blocked by a chair) may show the same side as its neighbour. So where the views as captured
    are not four a quarter turn apart, the front is turned to a bearing from which all four sides
    have a confirmed view or frame within ``tol_deg`` (half the orbit's step) of their own bearings
    (the one nearest the front as it was). Nothing changes where no bearing gives four: a lamp in
    a corner keeps the sides it was seen from."""
    cands = [(heading_to(target.x_m, target.z_m, *s.obs.pose.xz), s.obs, s.det) for s in result.shots if s.confirmed]
    for obs, found in result.frames:
        det = match_target(found, label, obs, target)
        if det is not None:
            cands.append((heading_to(target.x_m, target.z_m, *obs.pose.xz), obs, det))
    if not cands:
        return result

    def pick(front: float):
        """Each side's candidate nearest its bearing with the front at ``front``, within ``tol_deg``."""
        chosen = {}
        for side in SIDE_OFFSET_DEG:
            b = side_bearing(front, side)
            off, k = min((abs(angle_diff(b, c[0])), k) for k, c in enumerate(cands))
            if off <= tol_deg:
                chosen[side] = cands[k]
        return chosen

    best_front, best = result.axis_deg, pick(result.axis_deg)
    for bearing, _, _ in cands:  # each confirmed frame's bearing as the front, in turn
        for quarter in range(4):
            front = (bearing + 90.0 * quarter) % 360
            chosen = pick(front)
            if len(chosen) > len(best) or (len(chosen) == len(best) and
                                           abs(angle_diff(front, result.axis_deg)) < abs(angle_diff(best_front, result.axis_deg))):
                best_front, best = front, chosen
    square = len({s.side for s in result.shots if s.confirmed and abs(angle_diff(
        side_bearing(result.axis_deg, s.side), heading_to(target.x_m, target.z_m, *s.obs.pose.xz))) <= tol_deg})
    if len(best) < 4 or square == 4:
        return result
    shots = tuple(Shot(side, obs, det, step) for side, (_, obs, det) in best.items())
    note = f"no face to square up to: front at {best_front:.0f}° (was {result.axis_deg:.0f}°), where four " \
           f"views lie a quarter turn apart ({square} of the views as captured did)"
    return replace(result, shots=shots, taken=(*result.taken, *shots), axis_deg=best_front,
                   reached={**result.reached, **{side: True for side in best}}, decisions=(*result.decisions, note))


def diagonal_views(result: CaptureResult, label: str, target: Target, step: int) -> CaptureResult:
    """Four more views, half-way between the sides, of a target that shows no face (a lamp, a
    potted plant, a bottle): which way its maker turned it nobody can see, and four views a
    quarter turn apart taken near the half-way bearings of its own sides (its front 45° off the
    tester's, a chance of one in nine on a 10° orbit) show two of its sides twice and two not at
    all. With the half-way views, every quarter of the way round has a view within 23° of its
    middle, however the object is turned. Each takes the orbit frame nearest its bearing, within
    ``FILL_DEG``, in which the target was made out: no input is spent. Named by
    ``DIAGONAL_OFFSET_DEG`` ("front-right", ...), they are no side: nothing expects them."""
    shots, taken = list(result.shots), list(result.taken)
    for name, offset in DIAGONAL_OFFSET_DEG.items():
        best = nearest_frame(result, label, target, (result.axis_deg + offset) % 360)
        if best is not None:
            shot = Shot(name, *best, step)
            shots.append(shot)
            taken.append(shot)
    return replace(result, shots=tuple(shots), taken=tuple(taken))


def faceless_views(result: CaptureResult, label: str, target: Target, tol_deg: float, step: int) -> CaptureResult:
    """The half-way views of every target, and the turned front of one that shows no face. Where
    its footprint was judged faceless (:func:`footprint_axis`: judged, and no axis), the front turns to where four views
    lie a quarter turn apart (:func:`free_axis`). Then the half-way views are added
    (:func:`diagonal_views`), to any target: a front squared up to a face may still be off the
    object's own (a chair's seat fitted 20° off its back, a round table's chosen front), and a
    view taken near the edge of its side's quarter then shows the neighbouring side."""
    if footprint_axis(result, label, target) == (True, None):
        result = free_axis(result, label, target, tol_deg, step)
    return diagonal_views(result, label, target, step)


#: how far the footprint fitted from the whole orbit may turn the axis before the sides follow it
REFIT_DEG = 15.0


def footprint_axis(result: CaptureResult, label: str, target: Target) -> tuple[bool, float | None]:
    """The footprint the orbit's frames outline (the surface points of every position's box, near
    the target): whether there was enough of it to judge, and its faces' axis (None: no face, a
    round object, or too little seen)."""
    pts = []
    for obs, found in result.frames:
        det = match_target(found, label, obs, target)
        p = surface_points(obs, det) if det is not None else None
        if p is not None:
            pts.append(p)
    if len(pts) < 4:
        return False, None
    allp = np.concatenate(pts)
    near = allp[np.hypot(allp[:, 0] - target.x_m, allp[:, 1] - target.z_m) <= target.width_m / 2 + 0.3]
    if len(near) < 30:
        return False, None
    return True, square_axis(near)


def refit_axis(result: CaptureResult, label: str, target: Target) -> CaptureResult:
    """Square the sides up again to the footprint seen from the whole orbit.

    One frame's surface may show no clear face (an armchair turned into a corner, seen at its
    corner), and the orbit then took the scene's axes; from all round, the surface points of every
    position's frame outline the footprint, and the corner fit on their union finds the object's
    own axes. Where those turn the sides by more than ``REFIT_DEG``, the axis follows (the face
    normal nearest the old front), and :func:`label_by_heading` labels the views again."""
    _, axis = footprint_axis(result, label, target)
    if axis is None:
        return result
    new = nearest_quarter(axis, result.axis_deg)
    if abs(angle_diff(new, result.axis_deg)) <= REFIT_DEG:
        return result
    note = f"sides squared up again to the footprint seen from all round: front at {new:.0f}° (was {result.axis_deg:.0f}°)"
    return replace(result, axis_deg=new, decisions=(*result.decisions, note))

