"""Multi-view capture: orbit the centred target in 36 steps and take its four sides.

``front`` is the side the tester started on, squared up to the face it showed
(:mod:`~exploreai.exploration.face`); the other sides follow clockwise (:mod:`exploreai.sides`).
The orbit's 10° positions fall on the sides' bearings; where a step is blocked it tries a tighter
and a wider circle, and where the way stays blocked the capture policy (the brain's
``when_blocked``) decides which missing sides to take from there at an angle and whether to go
back and try the other way round. Every position's frame is looked at: the rays through the
target's box re-centre the circle on the object. Afterwards the caller reverses the orbit path.

:func:`orbit_capture` returns records and frames (:class:`CaptureResult`); it writes nothing.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Callable

from ..app import Action, Observation
from ..brain.types import OrbitDecision
from ..perception import Detection, Detector
from ..rays import cross_rays, view_ray
from ..sides import CLOCKWISE, angle_diff, heading_to, side_bearing
from .centre import Target, centre_on, match_target
from .face import ANGLED, face_bearing
from .motion import Driver
from .views import CaptureResult, Shot, fill_from_frames, label_by_heading, refit_axis

__all__ = ["Shot", "CaptureResult", "WhenBlocked", "orbit_capture", "capture_at_angle_and_turn_back", "step_to"]

#: the capture policy where the way round is blocked: (captured, missing, within reach, first way
#: round) -> which sides to capture here at an angle, whether to try the other way round, why
WhenBlocked = Callable[[tuple[str, ...], tuple[str, ...], tuple[str, ...], bool], OrbitDecision]


def capture_at_angle_and_turn_back(captured, missing, within_reach, first_way) -> OrbitDecision:
    """The default where no capture policy is given: what the orbit did before the decision was a
    hook, kept as the reference the rules brain's ``when_blocked`` is tested against."""
    return OrbitDecision(tuple(within_reach), first_way, "blocked")


class _Centre:
    """The orbit's centre, re-estimated from the rays through the target's box in the frames so far.

    Once the orbit has come ``MIN_TURN_DEG`` round from the first of three or more rays, they are
    crossed (:func:`exploreai.rays.cross_rays`). A crossing
    far from the estimate the orbit began with (more than half the target's width, at least 0.5 m)
    is not trusted: the boxes may belong to a neighbour of the same label. The circle moves only
    for a correction of ``MOVE_M`` or more (a box's centre is not exactly the object's)."""

    MOVE_M = 0.15
    MIN_TURN_DEG = 30.0

    def __init__(self, target: Target) -> None:
        self.start = self.target = target
        self.rays: list = []

    def add(self, obs: Observation, det: Detection | None) -> None:
        ray = view_ray(obs, det)
        if ray is None:
            return
        self.rays.append(ray)
        # the orbit must have come 30° round from where it first saw the target (rays from nearly
        # one bearing cross anywhere along their common line)
        first = self.rays[0].yaw_deg
        if len(self.rays) < 3 or max(abs(angle_diff(first, r.yaw_deg)) for r in self.rays) < self.MIN_TURN_DEG:
            return
        xz = cross_rays((r.origin, r.direction) for r in self.rays)
        if xz is None or math.dist(xz, self.start.xz) > max(0.5, self.start.width_m / 2):
            return
        if math.dist(xz, self.target.xz) >= self.MOVE_M:
            self.target = replace(self.start, x_m=xz[0], z_m=xz[1])


class _Orbit:
    """One orbit's working state; :meth:`run` returns the :class:`CaptureResult`."""

    def __init__(self, driver: Driver, detector: Detector, target: Target, wanted: tuple[str, ...],
                 when_blocked: WhenBlocked) -> None:
        self.driver, self.detector, self.target, self.wanted = driver, detector, target, wanted
        self.when_blocked = when_blocked
        self.centre = _Centre(target)
        self.shots: list[Shot] = []
        self.taken: list[Shot] = []
        self.frames: list[tuple[Observation, list[Detection]]] = []
        self.reached: dict[str, bool] = {}
        self.decisions: list[str] = []
        self.done: set[str] = set()
        self.oblique: set[str] = set()  # sides captured up to 40° off their bearing, where the way was blocked
        self.blocked_steps = 0

    def step(self, target: Target, theta: float, r: float) -> bool:
        ok = step_to(self.driver, target, theta, r)
        self.blocked_steps += not ok
        return ok

    def look(self) -> None:
        """This position's frame: its detections are kept, and its box ray re-centres the circle."""
        obs = self.driver.obs
        found = self.detector.detect(obs)
        self.frames.append((obs, found))
        self.centre.add(obs, match_target(found, self.target.label, obs, self.centre.target))

    def capture(self, side: str) -> None:
        driver, centre = self.driver, self.centre
        det = centre_on(driver, self.detector, centre.target, phase="orbit")
        if det is None:
            # not made out from here (a bus's side filling the frame, a car seen past its
            # bumper): step back along the line of sight and look again, as a tester would
            driver.face_point(centre.target.x_m, centre.target.z_m, "orbit")
            if not driver.act(Action.back(min(2.0, max(0.8, 0.4 * self.target.width_m))), "orbit").blocked:
                det = centre_on(driver, self.detector, centre.target, phase="orbit")
        if side in self.oblique:  # the other way round reached the side's own bearing
            self.oblique.discard(side)
            old = next(s for s in self.shots if s.side == side)
            if det is None and old.confirmed:
                return  # the view at an angle stays: it is confirmed, this one is not
            self.shots.remove(old)
        shot = Shot(side, driver.obs, det, driver.steps)
        self.taken.append(shot)
        self.shots.append(shot)
        self.done.add(side)

    def open_sides(self) -> list[str]:
        return [s for s in self.wanted if s not in self.done or s in self.oblique]

    def blocked_here(self, last: float, axis: float, first_way: bool) -> bool:
        """The way round is blocked at ``last``: the capture policy decides what is taken here at
        an angle (a side within 40° is still seen from that side, as along a wall); True when it
        asks to try the other way round."""
        offs = {s: abs(angle_diff(last, side_bearing(axis, s))) for s in CLOCKWISE}
        reach = tuple(s for s in CLOCKWISE if s in self.wanted and s not in self.done and offs[s] <= 40.0)
        decision = self.when_blocked(tuple(s for s in CLOCKWISE if s in self.done and s not in self.oblique),
                                     tuple(self.open_sides()), reach, first_way)
        self.decisions.append(decision.reason)
        for s in (s for s in reach if s in decision.at_angle):
            self.reached[s] = True
            self.capture(s)
            if offs[s] > 5.0:
                self.oblique.add(s)
        return decision.other_way

    def go_round(self, direction: float, axis: float, rel0: float, bearing0: float, base_r: float,
                 steps: int) -> bool:
        """One way round (clockwise for +1), the 10° positions beyond where we stood, once round
        at most; True unless the capture policy said not to try the other way round."""
        r, last = base_r, bearing0
        first = math.floor(rel0 / 10.0) + 1 if direction > 0 else math.ceil(rel0 / 10.0) - 1
        for k in range(steps):
            rel = 10.0 * (first + direction * k)
            if abs(rel - rel0) >= 360.0 - 1e-6:
                break
            theta = (axis + rel) % 360
            side = next((s for s in CLOCKWISE if abs(angle_diff(side_bearing(axis, s), theta)) < 1.0), None)
            tgt = self.centre.target
            if not self.step(tgt, theta, r):
                # adaptive radius: a tighter circle, then a wider one (1.7: round a car's end)
                factor = next((f for f in (0.8, 1.3, 1.7) if self.step(tgt, theta, r * f)), None)
                if factor is None:
                    return self.blocked_here(last, axis, direction > 0)
                r *= factor
            last = theta
            self.look()
            if side is not None and (side not in self.done or side in self.oblique):
                self.reached[side] = True
                if side in self.wanted:
                    self.capture(side)
            if not self.open_sides():
                break
        return True

    def square_up(self, bearing0: float, dist: float) -> tuple[float, float, tuple[float, float]]:
        """The front's bearing, squared up to the face the target shows (the Manhattan prior where
        none is clear), and the arc walked to stand on it: (axis, bearing stood at, where)."""
        driver, target = self.driver, self.target
        det = match_target(self.detector.detect(driver.obs), target.label, driver.obs, target)
        face = face_bearing(driver.obs, det, corner=target.label in ANGLED) if det is not None else None
        if face is None:
            face = 0.0  # no clear face: built scenes square their furniture to the walls
        axis = (face + 90.0 * round(angle_diff(face, bearing0) / 90.0)) % 360  # the face normal nearest to us
        if abs(angle_diff(bearing0, axis)) > 4.0 and self.walk_arc(bearing0, axis, dist):
            return axis, axis, driver.pose.xz
        return axis, bearing0, self.start

    def walk_arc(self, frm: float, to: float, r: float) -> bool:
        """Walk around the target from bearing ``frm`` to ``to`` in 10° steps (tighter or wider where blocked)."""
        turn = angle_diff(frm, to)
        n = max(1, int(math.ceil(abs(turn) / 10.0)))
        for k in range(1, n + 1):
            theta = (frm + turn * k / n) % 360
            if not any(self.step(self.target, theta, r * f) for f in (1.0, 0.8, 1.3)):
                return False
        return True

    def run(self, steps: int, radius_m: float | None, align: bool) -> CaptureResult:
        driver, target = self.driver, self.target
        self.start = start = driver.pose.xz
        bearing0 = heading_to(target.x_m, target.z_m, *start)
        dist = math.dist(start, target.xz)
        axis = bearing0  # without aligning, the sides are relative to where we stand
        if align:
            axis, bearing0, start = self.square_up(bearing0, dist)
        base_r = radius_m or min(max(dist, 0.75 + target.width_m / 2), 2.5 + target.width_m / 2)
        first_wp = len(driver.waypoints)
        self.look()
        rel0 = angle_diff(axis, bearing0)  # where we stand, relative to the front's bearing
        if abs(rel0) <= 5.0 and "front" in self.wanted:
            self.reached["front"] = True
            self.capture("front")
        turn_back = True
        for direction in (1.0, -1.0):  # clockwise first, then the other way round for what was missed
            if not self.open_sides() or not turn_back:
                break
            if direction < 0:  # back to the start of the orbit the way it came, then the other way round
                driver.retrace([(w.x_m, w.z_m) for w in reversed(driver.waypoints[first_wp:])] + [start],
                               phase="orbit")
            turn_back = self.go_round(direction, axis, rel0, bearing0, base_r, steps)
        centre = self.centre.target
        result = CaptureResult(tuple(self.shots), tuple(self.taken), self.reached, (), self.blocked_steps, axis,
                               tuple(self.frames), tuple(self.decisions))
        if align and target.label in ANGLED:
            result = refit_axis(result, target.label, centre)
        result = label_by_heading(result)
        result = fill_from_frames(result, target.label, centre, self.wanted, driver.steps)
        return replace(result, reached={**{s: False for s in CLOCKWISE}, **result.reached},
                       waypoints=tuple(driver.waypoints[first_wp:]), centre_xz=centre.xz)


def orbit_capture(driver: Driver, detector: Detector, target: Target, wanted: tuple[str, ...] = CLOCKWISE,
                  steps: int = 36, radius_m: float | None = None, align: bool = True,
                  when_blocked: WhenBlocked = capture_at_angle_and_turn_back) -> CaptureResult:
    """Orbit the centred target and capture the ``wanted`` sides; see the module docstring.

    Where the way round stays blocked, ``when_blocked`` (the brain's capture policy) decides
    which missing sides within 40° of where the orbit stopped are captured from there at an
    angle, and whether to go back and try the other way round; each decision's reason is kept in
    ``result.decisions``. The sides lie at the squared-up bearings, and the orbit's 10° positions
    fall on them even where the walk to square up was blocked.
    """
    return _Orbit(driver, detector, target, wanted, when_blocked).run(steps, radius_m, align)


#: a sidestep keeps the target within this many degrees of the view centre, or the walker turns and walks
STRAFE_OFF_AXIS_DEG = 25.0


def step_to(driver: Driver, target: Target, theta: float, r: float) -> bool:
    """Move to the orbit point at bearing ``theta`` and radius ``r`` from the target, looking at
    it; False where the move was refused.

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
        return False
    if not sideways:
        driver.face_point(target.x_m, target.z_m, "orbit")
    return True
