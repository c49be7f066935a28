"""Near-view control and multi-view capture: centre the target, orbit it, save the views.

Angles are relative to the face the target showed when capture began: where the app gives
depth, the visible surface is fitted with a line (RANSAC over the box's middle rows) and the
orbit's sides are squared up to that face, as a tester squares up to an object before photographing
its four sides; without depth (or without a clear face) the sides are relative to the approach
bearing, snapped to the scene's axes (built scenes square most furniture to their walls). ``front`` is
the side the tester started on, ``right`` a quarter turn clockwise around the
target seen from above (compass bearing + 90° from the target), then ``back`` and ``left``. The orbit has 36 steps
(10° each) at an adaptive radius; when a step is blocked it tries a tighter and a wider circle,
and if the way stays blocked it goes back and tries the other way round for the sides it missed.
Afterwards the orbit path is reversed back to where capture began.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Callable

import numpy as np

from ..app import Action, Observation
from ..brain.types import OrbitDecision
from ..ekb.records import View, Waypoint
from ..perception import Detection, Detector
from ..perception.tracking import pixel_ray
from .motion import Driver, angle_diff, heading_to

__all__ = ["Target", "CaptureResult", "centre_on", "cross_rays", "face_bearing", "orbit_capture", "square_axis",
           "SIDES"]

SIDES = {"front": 0.0, "right": 90.0, "back": 180.0, "left": 270.0}
ViewSink = Callable[[str, Observation, Detection | None], tuple[str, str, tuple[float, ...]]]
#: the capture policy where the way round is blocked: (captured, missing, within reach, first way
#: round) -> which sides to capture here at an angle, whether to try the other way round, why
WhenBlocked = Callable[[tuple[str, ...], tuple[str, ...], tuple[str, ...], bool], OrbitDecision]


def capture_at_angle_and_turn_back(captured, missing, within_reach, first_way) -> OrbitDecision:
    """The default where no capture policy is given: what the orbit did before the decision was a
    hook, kept as the reference the rules brain's ``when_blocked`` is tested against."""
    return OrbitDecision(tuple(within_reach), first_way, "blocked")


@dataclass(frozen=True)
class Target:
    label: str
    x_m: float
    z_m: float
    width_m: float = 0.5
    height_m: float = 0.8  # centre height used to aim the camera


@dataclass
class CaptureResult:
    views: list[View] = field(default_factory=list)
    reached: dict[str, bool] = field(default_factory=dict)  # side -> an orbit position there was reached
    waypoints: list[Waypoint] = field(default_factory=list)
    blocked_steps: int = 0
    axis_deg: float = 0.0  # the front's bearing from the target (squared up to its face)
    frames: list[tuple[Observation, list[Detection]]] = field(default_factory=list)  # every position's frame
    decisions: list[str] = field(default_factory=list)  # the capture policy's reasons where the way was blocked
    centre_xz: tuple[float, float] | None = None  # the orbit's centre at its end (re-centred on the box rays)


def _match(dets: list[Detection], label: str, obs: Observation, target: "Target | None" = None) -> Detection | None:
    """The detection of ``label`` nearest the image centre (the target once it is centred).

    With depth and a ``target``, a detection showing only what lies beyond the target (a cabinet
    in the next room, seen through a doorway) is another object of the label and confirms nothing.
    """
    w, h = obs.size
    same = [d for d in dets if d.label == label]
    if target is not None and obs.depth_m is not None:
        slack = target.width_m / 2 + 0.75
        same = [d for d in same if _near_target(obs, d, target, slack)]
    if not same:
        return None
    return min(same, key=lambda d: math.hypot(d.centre[0] - w / 2, d.centre[1] - h / 2))


def _near_target(obs: Observation, det: Detection, target: Target, slack_m: float) -> bool:
    """False when everything the box shows lies well beyond the target (what it shows is
    something behind: a cabinet in the next room). The nearest depth in the box is used, so a
    thin sign's pole counts, and something in front of the target (it may hide part of it) is
    no reason to doubt the detection."""
    if obs.depth_m is None:
        return True
    x0, y0, x1, y1 = (int(round(v)) for v in det.box)
    h, w = obs.depth_m.shape
    patch = obs.depth_m[max(y0, 0):max(min(y1, h), y0 + 1), max(x0, 0):max(min(x1, w), x0 + 1)]
    finite = patch[np.isfinite(patch)]
    if not finite.size:
        return True  # nothing measured: no reason to doubt it
    nearest = float(np.percentile(finite, 5))
    yaw, pitch = math.radians(obs.pose.yaw_deg), math.radians(obs.pose.pitch_deg)
    ahead = ((target.x_m - obs.pose.x_m) * math.sin(yaw) + (target.z_m - obs.pose.z_m) * math.cos(yaw)) * math.cos(pitch) \
        + (target.height_m - obs.pose.y_m) * math.sin(pitch)  # the target's planar depth
    return nearest <= ahead + slack_m


def centre_on(driver: Driver, detector: Detector, target: Target, phase: str = "near", tolerance_px: float = 0.06,
              max_steps: int = 6) -> Detection | None:
    """Turn and tilt until the target's box centre is within ``tolerance_px`` × width of the image centre."""
    driver.face_point(target.x_m, target.z_m, phase)
    _aim_pitch(driver, target, phase)
    det = None
    for _ in range(max_steps):
        obs = driver.obs
        det = _match(detector.detect(obs), target.label, obs, target)
        if det is None:
            # not where the typical height says: look level, then up, then down (a street sign's
            # plate is above the eyes, a bottle on a low shelf below), as a tester would
            for pitch in (0.0, 15.0, -25.0):
                if abs(pitch - driver.pose.pitch_deg) < 5.0:
                    continue
                obs = driver.pitch_to(pitch, phase)
                det = _match(detector.detect(obs), target.label, obs, target)
                if det is not None:
                    break
            else:
                # look back at the target's height: the orbit's next frames (and their
                # detections) would otherwise stare at the ground or the sky
                _aim_pitch(driver, target, phase)
                return None
        w, h = obs.size
        err_u = det.centre[0] - w / 2
        err_v = det.centre[1] - h / 2
        if abs(err_u) <= tolerance_px * w and abs(err_v) <= tolerance_px * w:
            return det
        t = math.tan(math.radians(obs.hfov_deg) / 2)
        yaw = math.degrees(math.atan(err_u / (w / 2) * t))
        pitch = -math.degrees(math.atan(err_v / (w / 2) * t))
        if abs(yaw) > 0.5:
            driver.act(Action.turn(yaw), phase)
        if abs(pitch) > 0.5:
            driver.act(Action.look(pitch), phase)
    # out of steps, the last turn or tilt unchecked: the box as the frame now shows it
    obs = driver.obs
    return _match(detector.detect(obs), target.label, obs, target)


def _aim_pitch(driver: Driver, target: Target, phase: str) -> None:
    dist = max(0.3, math.dist(driver.pose.xz, (target.x_m, target.z_m)))
    pitch = math.degrees(math.atan2(target.height_m - driver.pose.y_m, dist))
    driver.pitch_to(max(-45.0, min(30.0, pitch)), phase)


def _surface_points(obs: Observation, det: Detection) -> np.ndarray | None:
    """Ground-plane points (x, z) of the box's middle rows, from depth: the target's visible surface."""
    if obs.depth_m is None:
        return None
    w, h = obs.size
    x0, y0, x1, y1 = (float(v) for v in det.box)
    if x1 - x0 < 6:
        return None
    us = np.linspace(x0 + 1, x1 - 1, 48)
    pts = []
    for v in np.linspace(y0 + 0.3 * (y1 - y0), y0 + 0.7 * (y1 - y0), 5):
        row = int(min(max(v, 0), h - 1))
        for u in us:
            d = float(obs.depth_m[row, int(min(max(u, 0), w - 1))])
            if math.isfinite(d) and d > 0:
                ray = pixel_ray(obs.pose, u, row, w, h, obs.hfov_deg)
                pts.append((obs.pose.x_m + d * ray[0], obs.pose.z_m + d * ray[2], d))
    if len(pts) < 20:
        return None
    p = np.array(pts)
    near = p[p[:, 2] <= np.percentile(p[:, 2], 60) + 0.3][:, :2]  # the object, not the wall behind it
    return near if len(near) >= 15 else None


#: categories often set at an angle to the walls (a car parked askew, an armchair turned into a
#: corner), where the corner fit is worth its risk; the rest are squared to the walls in built
#: scenes, and a box of theirs often holds other things (a table's chairs, a bed's nightstand)
#: that would line up at a false angle, so for them the Manhattan prior is the better guess
ANGLED = frozenset({"car", "truck", "bus", "chair", "sofa", "bench"})


def face_bearing(obs: Observation, det: Detection, rng_seed: int = 0, corner: bool = True) -> float | None:
    """Compass bearing of the outward normal of one of the target's faces, from depth.

    Back-projects the box's middle rows into the ground plane. One face dominating the view
    (a shelf's front, a car's side seen square on) is fitted with a line by RANSAC. Where none
    dominates (a car seen at its corner shows two faces) and ``corner`` is set, the surface is
    searched for the pair of perpendicular directions its points line up along
    (:func:`square_axis`). The normal returned
    points at the camera. None without depth, or where neither finds a clear answer (a chair's
    legs, a plant, a round bin).
    """
    near = _surface_points(obs, det)
    if near is None:
        return None
    rng = np.random.default_rng(rng_seed)
    best, best_n = None, 0
    for _ in range(80):
        i, j = rng.choice(len(near), 2, replace=False)
        d = near[j] - near[i]
        n = np.hypot(*d)
        if n < 0.1:
            continue
        normal = np.array([-d[1], d[0]]) / n
        inliers = np.abs((near - near[i]) @ normal) < 0.03
        if inliers.sum() > best_n:
            best_n, best = int(inliers.sum()), inliers
    camera = np.array(obs.pose.xz)
    if best is not None and best_n >= max(20, 0.5 * len(near)):
        pts_in = near[best]
        centre = pts_in.mean(axis=0)
        _, _, vt = np.linalg.svd(pts_in - centre)
        direction = vt[0]
        if np.ptp((pts_in - centre) @ direction) >= 0.3:  # a long enough stretch of surface to trust
            normal = np.array([-direction[1], direction[0]])
            if normal @ (camera - centre) < 0:
                normal = -normal
            return math.degrees(math.atan2(normal[0], normal[1])) % 360
    towards = heading_to(*near.mean(axis=0), *camera)
    axis = square_axis(near, sight_deg=towards) if corner else None
    if axis is None:
        return None
    # of the four normals of that pair of directions, the one facing the camera
    return min(((axis + 90.0 * k) % 360 for k in range(4)), key=lambda a: abs(angle_diff(a, towards)))


#: how much more sharply the points line up along the best pair of directions than along a typical one
SQUARE_AXIS_CONTRAST = 1.5


#: bearings this near the line of sight (mod 90°) are no candidates for the corner fit
SIGHT_MASK_DEG = 8.0


def square_axis(points: np.ndarray, bin_m: float = 0.04, sight_deg: float | None = None) -> float | None:
    """The bearing (mod 90°) along which ground points line up with their perpendicular: the
    orientation of an object's box-like footprint seen as one face or as an L of two.

    For every candidate bearing the points are projected on it and on its perpendicular and
    binned at ``bin_m``; points along the object's faces fall in a few bins (a high sum of squared
    counts). None where no bearing stands out (a round object: every bearing looks alike).

    With ``sight_deg`` (the bearing of the line of sight), bearings within ``SIGHT_MASK_DEG`` of it
    (mod 90°) are not candidates: the points one pixel column measures on a slatted or open
    object (a bench's seat and backrest, a chair's legs) lie along the camera's ray, and line up
    along it whatever the object's orientation. A peak there is the camera's, not the object's.
    """
    if len(points) < 15 or np.ptp(points, axis=0).max() < 0.3:
        return None
    angles = np.radians(np.arange(90.0))
    scores = np.empty(len(angles))
    for k, b in enumerate(angles):
        total = 0.0
        for ax in ((math.sin(b), math.cos(b)), (math.cos(b), -math.sin(b))):
            r = points @ np.array(ax)
            counts = np.bincount(((r - r.min()) / bin_m).astype(int))
            total += float((counts.astype(float) ** 2).sum())
        scores[k] = total
    allowed = scores.copy()
    if sight_deg is not None:
        off = np.abs((np.arange(90.0) - sight_deg + 45.0) % 90.0 - 45.0)
        allowed[off <= SIGHT_MASK_DEG] = -np.inf
    best = int(np.argmax(allowed))
    if allowed[best] < SQUARE_AXIS_CONTRAST * float(np.median(scores)):
        return None
    return float(best)


def orbit_capture(driver: Driver, detector: Detector, target: Target, sink: ViewSink,
                  wanted: tuple[str, ...] = tuple(SIDES), steps: int = 36, radius_m: float | None = None,
                  align: bool = True, when_blocked: WhenBlocked = capture_at_angle_and_turn_back) -> CaptureResult:
    """Orbit the target and capture the ``wanted`` sides; see the module docstring.

    Where the way round stays blocked, ``when_blocked`` (the brain's capture policy) decides
    which missing sides within 40° of where the orbit stopped are captured from there at an angle,
    and whether to go back and try the other way round; each decision's reason is kept in
    ``result.decisions``.

    The sides lie at the squared-up bearings (the face normal nearest the start, then quarter
    turns), and the orbit's 10° positions fall on them even where the walk to square up was
    blocked. Every position's frame is looked at: the rays through the target's box centre are
    crossed to re-centre the circle on the object (the scans' estimate of a car's centre may be
    half a metre out, which skews every view after the first), and the frames with their
    detections are kept in ``result.frames`` (what the orbit passed at oblique angles: a shelf's
    bottles from the side).
    """
    result = CaptureResult()
    start = driver.pose.xz
    bearing0 = heading_to(target.x_m, target.z_m, *start)
    dist = math.dist(start, (target.x_m, target.z_m))
    axis = bearing0  # without aligning, the sides are relative to where we stand
    if align:
        det = _match(detector.detect(driver.obs), target.label, driver.obs, target)
        face = face_bearing(driver.obs, det, corner=target.label in ANGLED) if det is not None else None
        if face is None:
            face = 0.0  # no clear face: built scenes square their furniture to the walls (a Manhattan prior)
        axis = (face + 90.0 * round(angle_diff(face, bearing0) / 90.0)) % 360  # the face normal nearest to us
        if abs(angle_diff(bearing0, axis)) > 4.0 and _walk_arc(driver, target, bearing0, axis, dist, result):
            bearing0, start = axis, driver.pose.xz
    result.axis_deg = axis
    base_r = radius_m or min(max(dist, 0.75 + target.width_m / 2), 2.5 + target.width_m / 2)
    done: set[str] = set()
    oblique: set[str] = set()  # sides captured from up to 40° off their bearing, where the way was blocked
    first_wp = len(driver.waypoints)
    centre = _Centre(target)

    def look() -> None:
        obs = driver.obs
        found = detector.detect(obs)
        result.frames.append((obs, found))
        centre.add(obs, _match(found, target.label, obs, centre.target))

    def capture_here(side: str) -> None:
        det = centre_on(driver, detector, centre.target, phase="orbit")
        if det is None:
            # not made out from here (a bus's side filling the frame, a car seen past its
            # bumper): step back along the line of sight and look again, as a tester would
            driver.face_point(centre.target.x_m, centre.target.z_m, "orbit")
            if not driver.act(Action.back(min(2.0, max(0.8, 0.4 * target.width_m))), "orbit").blocked:
                det = centre_on(driver, detector, centre.target, phase="orbit")
        obs = driver.obs
        if side in oblique:  # the other way round reached the side's own bearing
            oblique.discard(side)
            old = next(v for v in result.views if v.angle == side)
            if det is None and old.confirmed:
                return  # the view at an angle stays: it is confirmed, this one is not
            result.views.remove(old)
        crop_path, frame_path, signature = sink(side, obs, det)
        result.views.append(View(side, obs.pose.yaw_deg, float(driver.steps), det is not None,
                                 det.confidence if det else 0.0, crop_path, frame_path, signature))
        done.add(side)

    look()
    rel0 = angle_diff(axis, bearing0)  # where we stand, relative to the front's bearing
    if abs(rel0) <= 5.0 and "front" in wanted:
        result.reached["front"] = True
        capture_here("front")

    def open_sides() -> list[str]:
        return [s for s in wanted if s not in done or s in oblique]

    turn_back = True
    for direction in (1.0, -1.0):  # clockwise first, then the other way round for what was missed
        missing = open_sides()
        if not missing or not turn_back:
            break
        if direction < 0:  # back to the start of the orbit the way it came, then the other way round
            driver.retrace([(w.x_m, w.z_m) for w in reversed(driver.waypoints[first_wp:])] + [start], phase="orbit")
        r = base_r
        last = bearing0
        # the 10° positions relative to the front, beyond where we stand, once round at most
        first = math.floor(rel0 / 10.0) + 1 if direction > 0 else math.ceil(rel0 / 10.0) - 1
        for k in range(steps):
            rel = 10.0 * (first + direction * k)
            if abs(rel - rel0) >= 360.0 - 1e-6:
                break
            theta = (axis + rel) % 360
            side = next((s for s, off in SIDES.items() if abs(angle_diff((axis + off) % 360, theta)) < 1.0), None)
            tgt = centre.target
            if not _step_to(driver, tgt, theta, r, result):
                # adaptive radius: a tighter circle, then a wider one
                for factor in (0.8, 1.3, 1.7):  # (1.7: round a car's end, or a neighbour's corner)
                    if _step_to(driver, tgt, theta, r * factor, result):
                        r = r * factor
                        break
                else:
                    # this way round is blocked: a side within 40° of where we stand is still seen
                    # from that side (at an angle, as along a wall), so the policy may capture it
                    # here; the other way round may still reach its own bearing, and then takes it there
                    offs = {s: abs(angle_diff(last, (axis + offset) % 360)) for s, offset in SIDES.items()}
                    reach = tuple(s for s in SIDES if s in wanted and s not in done and offs[s] <= 40.0)
                    decision = when_blocked(tuple(s for s in SIDES if s in done and s not in oblique),
                                            tuple(open_sides()), reach, direction > 0)
                    result.decisions.append(decision.reason)
                    turn_back = decision.other_way
                    for s in (s for s in reach if s in decision.at_angle):
                        result.reached[s] = True
                        capture_here(s)
                        if offs[s] > 5.0:
                            oblique.add(s)
                    break
            last = theta
            look()
            if side is not None and (side not in done or side in oblique):
                result.reached[side] = True
                if side in wanted:
                    capture_here(side)
            if not open_sides():
                break
    if align and target.label in ANGLED:
        _refit_axis(result, target.label, centre.target)
    _label_by_heading(result)
    _fill_from_frames(result, target.label, centre.target, wanted, sink, float(driver.steps))
    for side in SIDES:
        result.reached.setdefault(side, False)
    result.waypoints = driver.waypoints[first_wp:]
    result.centre_xz = (centre.target.x_m, centre.target.z_m)
    return result


#: how far from a side's bearing an orbit position's frame may stand to show that side instead
FILL_DEG = 25.0


def _fill_from_frames(result: CaptureResult, label: str, target: Target, wanted, sink: ViewSink,
                      step: float) -> None:
    """A side with no confirmed view (the target not made out at its exact bearing, or the way
    there blocked) takes the orbit position's frame nearest that bearing, within ``FILL_DEG``, in
    which the detector did make the target out: the side seen at a slight angle."""
    confirmed = {v.angle for v in result.views if v.confirmed}
    for side in (s for s in wanted if s not in confirmed):
        bearing = (result.axis_deg + SIDES[side]) % 360
        best = None
        for obs, found in result.frames:
            off = abs(angle_diff(bearing, heading_to(target.x_m, target.z_m, *obs.pose.xz)))
            if off <= FILL_DEG and (best is None or off < best[0]):
                det = _match(found, label, obs, target)
                if det is not None:
                    best = (off, obs, det)
        if best is None:
            continue
        _, obs, det = best
        crop_path, frame_path, signature = sink(side, obs, det)
        view = View(side, obs.pose.yaw_deg, step, True, det.confidence, crop_path, frame_path, signature)
        result.views = [v for v in result.views if v.angle != side] + [view]
        result.reached[side] = True


#: how far the footprint fitted from the whole orbit may turn the axis before the sides follow it
REFIT_DEG = 15.0


def _refit_axis(result: CaptureResult, label: str, target: Target) -> None:
    """Square the sides up again to the footprint seen from the whole orbit.

    One frame's surface may show no clear face (an armchair turned into a corner, seen at its
    corner), and the orbit then took the scene's axes; from all round, the surface points of every
    position's frame outline the footprint, and the corner fit on their union finds the object's
    own axes. Where those turn the sides by more than ``REFIT_DEG``, the axis follows (the face
    normal nearest the old front) and the views are labelled again by heading."""
    pts = []
    for obs, found in result.frames:
        det = _match(found, label, obs, target)
        p = _surface_points(obs, det) if det is not None else None
        if p is not None:
            pts.append(p)
    if len(pts) < 4:
        return
    allp = np.concatenate(pts)
    near = allp[np.hypot(allp[:, 0] - target.x_m, allp[:, 1] - target.z_m) <= target.width_m / 2 + 0.3]
    axis = square_axis(near) if len(near) >= 30 else None
    if axis is None:
        return
    new = min(((axis + 90.0 * k) % 360 for k in range(4)), key=lambda a: abs(angle_diff(a, result.axis_deg)))
    if abs(angle_diff(new, result.axis_deg)) > REFIT_DEG:
        result.decisions.append(f"sides squared up again to the footprint seen from all round: "
                                f"front at {new:.0f}° (was {result.axis_deg:.0f}°)")
        result.axis_deg = new


#: how far a view's camera heading may turn from its side's (looking at the target from that side)
#: and still show that side: the nearest of four sides, as the views are scored
SIDE_HEADING_DEG = 45.0


def _label_by_heading(result: CaptureResult) -> None:
    """Give each view the side its camera heading shows. Centring on the box turns the camera
    towards the object as seen, not towards the orbit's centre: where the estimate was off, or a
    capture at an angle was steep, a view taken for ``back`` may show the object's left. A tester
    checks each photo against where it was taken; a side whose only view shows another side is
    left missing, for self-verification."""
    for i, v in enumerate(result.views):
        rel = angle_diff(result.axis_deg, (v.yaw_deg + 180.0) % 360)  # where the camera stood, from the front
        if abs(angle_diff(SIDES[v.angle], rel)) <= SIDE_HEADING_DEG:
            continue
        shown = min(SIDES, key=lambda a: abs(angle_diff(SIDES[a], rel)))
        result.views[i] = replace(v, angle=shown)


def cross_rays(rays: list[tuple[np.ndarray, np.ndarray]]) -> tuple[float, float] | None:
    """The ground point nearest (least squares) to rays given as (origin, unit direction) in x, z;
    None where they are parallel."""
    a, b = np.zeros((2, 2)), np.zeros(2)
    for c, u in rays:
        m = np.eye(2) - np.outer(u, u)
        a += m
        b += m @ c
    try:
        x, z = np.linalg.solve(a, b)
    except np.linalg.LinAlgError:
        return None
    return float(x), float(z)


class _Centre:
    """The orbit's centre, re-estimated from the rays through the target's box in the frames so far.

    Rays from bearings at least 30° apart are crossed (least squares). A crossing far from the
    estimate the orbit began with (more than half the target's width, at least 0.5 m) is not
    trusted: the boxes may belong to a neighbour of the same label. The circle moves only for a
    correction of ``MOVE_M`` or more (a box's centre is not exactly the object's: the crossing
    wanders by centimetres)."""

    MOVE_M = 0.15

    def __init__(self, target: Target) -> None:
        self.start = self.target = target
        self.rays: list[tuple[np.ndarray, np.ndarray, float]] = []

    def add(self, obs: Observation, det: Detection | None) -> None:
        if det is None:
            return
        w, h = obs.size
        d = pixel_ray(obs.pose, det.centre[0], det.centre[1], w, h, obs.hfov_deg)
        v = np.array([d[0], d[2]])
        n = float(np.linalg.norm(v))
        if n < 1e-6:
            return
        self.rays.append((np.array(obs.pose.xz), v / n, obs.pose.yaw_deg))
        if len(self.rays) < 3:
            return
        yaws = [r[2] for r in self.rays]
        if max(abs(angle_diff(yaws[0], y)) for y in yaws) < 30.0:
            return
        crossing = cross_rays([(c, u) for c, u, _ in self.rays])
        if crossing is None:
            return
        x, z = crossing
        if math.dist((x, z), (self.start.x_m, self.start.z_m)) > max(0.5, self.start.width_m / 2):
            return
        if math.dist((x, z), (self.target.x_m, self.target.z_m)) >= self.MOVE_M:
            self.target = replace(self.start, x_m=float(x), z_m=float(z))


def _walk_arc(driver: Driver, target: Target, frm: float, to: float, r: float, result: CaptureResult) -> bool:
    """Walk around the target from bearing ``frm`` to ``to`` in 10° steps (tighter or wider where blocked)."""
    turn = angle_diff(frm, to)
    n = max(1, int(math.ceil(abs(turn) / 10.0)))
    for k in range(1, n + 1):
        theta = (frm + turn * k / n) % 360
        if not any(_step_to(driver, target, theta, r * f, result) for f in (1.0, 0.8, 1.3)):
            return False
    return True


#: a sidestep keeps the target within this many degrees of the view centre, or the walker turns and walks
STRAFE_OFF_AXIS_DEG = 25.0


def _step_to(driver: Driver, target: Target, theta: float, r: float, result: CaptureResult) -> bool:
    """Move to the orbit point at bearing ``theta`` and radius ``r`` from the target, looking at it.

    A tester circles an object sideways: turn so the chord to the next point lies square to the
    left or right, then sidestep along it (2 inputs; the target stays within a few degrees of the
    view centre, and the next capture centres it). Where a sidestep would look too far past the
    target (a change of radius, a long chord), turn, walk and turn back to face it (3 inputs).
    """
    a = math.radians(theta)
    px, pz = target.x_m + r * math.sin(a), target.z_m + r * math.cos(a)
    chord = math.dist(driver.pose.xz, (px, pz))
    if chord <= 1e-3:
        driver.face_point(target.x_m, target.z_m, "orbit")
        return True
    along = heading_to(*driver.pose.xz, px, pz)
    look_there = heading_to(px, pz, target.x_m, target.z_m)
    look_here = heading_to(*driver.pose.xz, target.x_m, target.z_m)
    # strafing right moves along heading + 90, strafing left along heading - 90
    options = [((along - 90.0) % 360, Action.strafe_right), ((along + 90.0) % 360, Action.strafe_left)]
    heading, move = min(options, key=lambda o: abs(angle_diff(o[0], look_there)))
    sideways = chord <= 2.0 and max(abs(angle_diff(heading, look_there)), abs(angle_diff(heading, look_here))) \
        <= STRAFE_OFF_AXIS_DEG
    if sideways:
        driver.face(heading, "orbit")
        obs = driver.act(move(chord), "orbit")
    else:
        driver.face(along, "orbit")
        obs = driver.act(Action.forward(min(chord, 2.0)), "orbit")
    if obs.blocked:
        result.blocked_steps += 1
        return False
    if not sideways:
        driver.face_point(target.x_m, target.z_m, "orbit")
    return True
