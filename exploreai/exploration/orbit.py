"""Multi-view capture: orbit the centred target on the paper's 36-step circle and take its four sides.

``front`` is the side the tester started on, squared up to the face it showed
(:mod:`~exploreai.exploration.face`); the other sides follow clockwise (:mod:`exploreai.sides`).
The circle's positions lie every 10° (``360 / steps``) and fall on the sides' bearings. By
default the orbit walks every one, as the paper's does; a striding orbit (``stride_deg=None``)
strides over several of them at once where one sidestep can cover the arc with the target
still in view (:func:`orbit_stride`: 30° on a circle of up to 3.86 m), and goes on position by
position over the arc of a stride that was refused, and over the stride past a side whose own
bearing did not make the target out (the frames within ``FILL_DEG`` of it can show it instead). Where a step is blocked it tries a tighter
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
from ..errors import ConfigError
from ..perception import Detection, Detector
from ..rays import cross_rays, view_ray
from ..sides import CLOCKWISE, angle_diff, heading_to, side_bearing
from .centre import Target, centre_on, match_target
from .face import ANGLED, face_bearing
from .motion import Driver
from .views import (BILLBOARD_SPREAD_DEG, FLAT, CaptureResult, Shot, faceless_views, fill_from_frames, flatness,
                    label_by_heading, refit_axis, seen_from)

__all__ = ["Shot", "CaptureResult", "WhenBlocked", "orbit_capture", "orbit_stride", "capture_at_angle_and_turn_back",
           "step_to", "MAX_STRAFE_M"]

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
                 when_blocked: WhenBlocked, grid_deg: float = 10.0, stride_deg: float | None = None) -> None:
        self.driver, self.detector, self.target, self.wanted = driver, detector, target, wanted
        self.grid, self.stride_cap, self.when_blocked = grid_deg, stride_deg, when_blocked
        # a striding orbit looks before it steps (no input on a point seen blocked); the paper's,
        # every position, walks as it always did, bumps and all
        self.look_first = stride_deg is None or stride_deg >= 2 * grid_deg
        self.centre = _Centre(target)
        self.shots: list[Shot] = []
        self.taken: list[Shot] = []
        self.frames: list[tuple[Observation, list[Detection]]] = []
        self.reached: dict[str, bool] = {}
        self.decisions: list[str] = []
        self.done: set[str] = set()
        self.oblique: set[str] = set()  # sides captured up to 40° off their bearing, where the way was blocked
        self.flat_from: list[float] = []  # lines of sight (headings) of the latest run of frames flat to the camera
        self.unsided = ""  # why the target has no sides, once its frames show it
        self.blocked_steps = 0
        self.half_way = False  # walk on to the front-left's frame (views.diagonal_views): a four-sided target's
        self.start_flat: float | None = None  # the start frame's line of sight, where it was flat

    def seen_flat(self, obs: Observation, det: Detection | None) -> None:
        """Follow the run of frames, one after another round the orbit, whose target box is flat
        towards the camera (:func:`views.flatness`). A solid's flat face lies flat in the planar
        depth only while the camera looks square at it, whichever way it has walked; a run whose
        lines of sight to the box (:func:`views.seen_from`) span ``BILLBOARD_SPREAD_DEG`` shows
        a picture that turns to face every viewer (a sprite): no sides, and one confirmed view
        completes it. A frame that does not make the target out breaks the run, as one that
        shows it receding does (two flat faces of a box either side of a missed frame are no run)."""
        if self.unsided:
            return
        flat = flatness(obs, det.box) if det is not None else None
        if flat is None or flat < FLAT:
            self.flat_from = []
            return
        self.flat_from.append(seen_from(obs, det.box))
        apart = max(abs(angle_diff(a, b)) for a in self.flat_from for b in self.flat_from)
        if apart >= BILLBOARD_SPREAD_DEG:
            self.unsided = (f"flat towards the camera, seen from directions {apart:.0f}° apart round the orbit: a "
                            f"picture facing every viewer, without sides; one confirmed view completes it")

    def step(self, target: Target, theta: float, r: float) -> bool:
        ok = step_to(self.driver, target, theta, r, look_first=self.look_first)
        self.blocked_steps += not ok
        return ok

    def look(self) -> None:
        """This position's frame: its detections are kept, and its box ray re-centres the circle."""
        obs = self.driver.obs
        found = self.detector.detect(obs)
        self.frames.append((obs, found))
        det = match_target(found, self.target.label, obs, self.centre.target)
        self.seen_flat(obs, det)
        self.centre.add(obs, det)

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
        self.seen_flat(driver.obs, det)
        self.taken.append(shot)
        self.shots.append(shot)
        self.done.add(side)

    def open_sides(self) -> list[str]:
        if self.unsided and any(s.confirmed for s in self.shots):
            return []  # no sides to go round for: the confirmed view completes it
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
        """One way round (clockwise for +1), the circle's positions beyond where we stood, once round
        at most, in strides of :func:`orbit_stride` (one position at a time over the arc of a stride
        that was refused); True unless the capture policy said not to try the other way round."""
        r, last, at = base_r, bearing0, rel0
        stride, resume = self.stride(base_r), None
        if direction < 0:  # the run of flat frames goes one way round, from where the orbit began
            self.flat_from = [self.start_flat] if self.start_flat is not None else []
        # each pass walks to a position or, once per refused stride, drops to the grid (twice the positions bound it)
        for _ in range(2 * steps):
            rel = _next_position(at, stride, direction)
            if abs(rel - rel0) >= 360.0 - 1e-6:
                break
            theta = (axis + rel) % 360
            side = next((s for s in CLOCKWISE if abs(angle_diff(side_bearing(axis, s), theta)) < 1.0), None)
            tgt = self.centre.target
            if not self.step(tgt, theta, r):
                if stride > self.grid:  # a long stride refused: one position at a time up to where it would have ended
                    resume, stride = rel, self.grid
                    continue
                # adaptive radius: a tighter circle, then a wider one (1.7: round a car's end)
                factor = next((f for f in (0.8, 1.3, 1.7) if self.step(tgt, theta, r * f)), None)
                if factor is None:
                    return self.blocked_here(last, axis, direction > 0)
                r *= factor
            at, last = rel, theta
            if resume is not None and abs(rel - resume) < 1e-6:  # past what refused the stride: long strides again
                stride, resume = self.stride(r), None
            self.look()
            if side is not None and (side not in self.done or side in self.oblique):
                self.reached[side] = True
                if side in self.wanted:
                    self.capture(side)
                    if stride > self.grid and not any(sh.side == side and sh.confirmed for sh in self.shots):
                        # not made out at the side's own bearing: on one position at a time, so the
                        # frames just past it can show the side instead (views.fill_from_frames)
                        resume, stride = _next_position(rel, stride, direction), self.grid
            if not self.open_sides() and not (self.half_way and direction > 0 and rel - rel0 < 315 - self.grid / 2):
                break  # (a four-sided target goes on to the front-left's frame: views.diagonal_views)
        return True

    def stride(self, r: float) -> float:
        """The arc between this orbit's positions: :func:`orbit_stride`, at most the cap it was given."""
        return orbit_stride(self.grid, r, self.stride_cap)

    def square_up(self, bearing0: float, dist: float) -> tuple[float, float, tuple[float, float]]:
        """The front's bearing, squared up to the face the target shows (the Manhattan prior where
        none is clear), and the arc walked to stand on it: (axis, bearing stood at, where)."""
        driver, target = self.driver, self.target
        det = match_target(self.detector.detect(driver.obs), target.label, driver.obs, target)
        face = face_bearing(driver.obs, det, corner=target.label in ANGLED) if det is not None else None
        if face is None:  # no clear face: built scenes square their furniture to the walls
            face = 0.0
        axis = (face + 90.0 * round(angle_diff(face, bearing0) / 90.0)) % 360  # the face normal nearest to us
        if abs(angle_diff(bearing0, axis)) > 4.0 and self.walk_arc(bearing0, axis, dist):
            return axis, axis, driver.pose.xz
        return axis, bearing0, self.start

    def walk_arc(self, frm: float, to: float, r: float) -> bool:
        """Walk around the target from bearing ``frm`` to ``to`` in strides (tighter or wider where blocked;
        the rest of the way one grid position at a time where a stride is refused)."""
        turn = angle_diff(frm, to)
        for stride in dict.fromkeys((self.stride(r), self.grid)):  # long steps; where one is refused, the grid's
            n = max(1, int(math.ceil(abs(turn) / stride - 1e-9)))
            for k in range(1, n + 1):
                theta = (frm + turn * k / n) % 360
                if not any(self.step(self.target, theta, r * f) for f in (1.0, 0.8, 1.3)):
                    break
            else:
                return True
            # refused: the rest of the way in grid steps from where the walk stopped
            frm = heading_to(self.target.x_m, self.target.z_m, *self.driver.pose.xz)
            turn = angle_diff(frm, to)
        return False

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
        # the start's frame was flat: the other way round's run begins there
        self.start_flat = self.flat_from[0] if self.flat_from else None
        rel0 = angle_diff(axis, bearing0)  # where we stand, relative to the front's bearing
        if abs(rel0) <= 5.0 and "front" in self.wanted:
            self.reached["front"] = True
            self.capture("front")
        # on to the front-left's frame: a front squared up to a face may lie 45° off the object's own
        turn_back, self.half_way = True, len(self.wanted) == 4
        for direction in (1.0, -1.0):  # clockwise first, then the other way round for what was missed
            if not self.open_sides() or not turn_back:
                break
            if direction < 0:  # back to the start of the orbit the way it came, then the other way round
                driver.retrace([(w.x_m, w.z_m) for w in reversed(driver.waypoints[first_wp:])] + [start],
                               phase="orbit")
            turn_back = self.go_round(direction, axis, rel0, bearing0, base_r, steps)
        centre = self.centre.target
        result = CaptureResult(tuple(self.shots), tuple(self.taken), self.reached, (), self.blocked_steps, axis,
                               tuple(self.frames), tuple(self.decisions),
                               unsided=self.unsided if any(s.confirmed for s in self.shots) else "")
        if align and target.label in ANGLED:
            result = refit_axis(result, target.label, centre)
        result = label_by_heading(result)
        result = fill_from_frames(result, target.label, centre, self.wanted, driver.steps)
        if not result.unsided:
            result = faceless_views(result, target.label, centre, self.grid / 2, driver.steps)
        return replace(result, reached={**{s: False for s in CLOCKWISE}, **result.reached},
                       waypoints=tuple(driver.waypoints[first_wp:]), centre_xz=centre.xz)


def orbit_capture(driver: Driver, detector: Detector, target: Target, wanted: tuple[str, ...] = CLOCKWISE,
                  steps: int = 36, radius_m: float | None = None, align: bool = True,
                  when_blocked: WhenBlocked = capture_at_angle_and_turn_back,
                  stride_deg: float | None = 10.0) -> CaptureResult:
    """Orbit the centred target and capture the ``wanted`` sides; see the module docstring.

    ``steps``: the circle's positions (36: every 10°); ``stride_deg``: the longest arc walked
    between two frames (``360 / steps``, the default on the 36-step circle: every position, the
    paper's step-by-step orbit; None: :func:`orbit_stride`'s, and points seen blocked are refused
    without an input).

    Where the way round stays blocked, ``when_blocked`` (the brain's capture policy) decides
    which missing sides within 40° of where the orbit stopped are captured from there at an
    angle, and whether to go back and try the other way round; each decision's reason is kept in
    ``result.decisions``. The sides lie at the squared-up bearings, and the orbit's positions
    (multiples of its stride from the front) fall on them even where the walk to square up was
    blocked.
    """
    if steps < 4 or steps % 4:
        raise ConfigError(f"orbit steps must be a positive multiple of 4 (the sides lie on its positions), not {steps}")
    return _Orbit(driver, detector, target, wanted, when_blocked, 360.0 / steps, stride_deg).run(steps, radius_m, align)


#: a sidestep keeps the target within this many degrees of the view centre, or the walker turns and walks
STRAFE_OFF_AXIS_DEG = 25.0
#: the longest sidestep the orbit takes (a longer chord is walked: turn, walk, turn back)
MAX_STRAFE_M = 2.0


def orbit_stride(grid_deg: float, r: float, cap_deg: float | None = None) -> float:
    """The longest arc an orbit on a circle of radius ``r`` covers in one sidestep: a multiple of the
    circle's ``grid_deg`` that divides the 90° between sides (each side's bearing is a position
    walked to), whose chord turns at most ``STRAFE_OFF_AXIS_DEG`` from square to the target at
    either end (half the arc) and is at most ``MAX_STRAFE_M`` long. On the 10° circle: 30° up to a
    radius of 3.86 m (1 / sin 15°), 10° beyond. Each position costs two inputs where its chord is
    sidestepped (turn, sidestep; three where it is walked) and one frame looked at, whatever the
    arc, so a longer stride is fewer inputs round the same circle.
    ``cap_deg``: no longer than that (the grid itself at least)."""
    best, k = grid_deg, 1
    top = 2 * STRAFE_OFF_AXIS_DEG if cap_deg is None else min(2 * STRAFE_OFF_AXIS_DEG, cap_deg)
    while grid_deg * k <= top + 1e-9:
        arc = grid_deg * k
        if abs(90.0 / arc - round(90.0 / arc)) < 1e-9 and 2 * r * math.sin(math.radians(arc / 2)) <= MAX_STRAFE_M:
            best = arc
        k += 1
    return best


def _seen_in_the_way(grid, here: tuple[float, float], there: tuple[float, float]) -> bool:
    """Whether the map has seen the way from ``here`` to ``there`` blocked: a point on it, every
    body radius along and the end, where the body plainly cannot stand (:meth:`LocalMap.seen_blocked`)."""
    n = max(1, math.ceil(math.dist(here, there) / grid.body_radius_m))
    return any(grid.seen_blocked((here[0] + k / n * (there[0] - here[0]), here[1] + k / n * (there[1] - here[1])))
               for k in range(1, n + 1))


def _next_position(at: float, stride: float, direction: float) -> float:
    """The first multiple of ``stride`` beyond ``at`` (degrees from the front) in ``direction``."""
    q = at / stride
    return stride * (math.floor(q + 1e-6) + 1) if direction > 0 else stride * (math.ceil(q - 1e-6) - 1)


def step_to(driver: Driver, target: Target, theta: float, r: float, look_first: bool = True) -> bool:
    """Move to the orbit point at bearing ``theta`` and radius ``r`` from the target, looking at
    it; False where the move was refused.

    With ``look_first``, a point the map has seen blocked (an obstacle wholly within the body's
    radius of it, or of a point every body radius along the way, seen in depth) is refused without
    an input: a wall the orbit backs onto is not walked into to find out. A tester circles an object sideways: turn so the chord to the next point lies square to the
    left or right, then sidestep along it (2 inputs; the target stays within a few degrees of the
    view centre, and the next capture centres it). Where a sidestep would look too far past the
    target (a change of radius, a long chord), turn, walk and turn back to face it (3 inputs).
    """
    a = math.radians(theta)
    px, pz = target.x_m + r * math.sin(a), target.z_m + r * math.cos(a)
    here = driver.pose.xz
    chord = math.dist(here, (px, pz))
    if chord <= 1e-3:
        driver.face_point(target.x_m, target.z_m, "orbit")
        return True
    if look_first and _seen_in_the_way(driver.map, here, (px, pz)):
        return False  # no input spent on it
    along = heading_to(*driver.pose.xz, px, pz)
    look_there = heading_to(px, pz, target.x_m, target.z_m)
    look_here = heading_to(*driver.pose.xz, target.x_m, target.z_m)
    # strafing right moves along heading + 90, strafing left along heading - 90
    options = [((along - 90.0) % 360, Action.strafe_right), ((along + 90.0) % 360, Action.strafe_left)]
    heading, move = min(options, key=lambda o: abs(angle_diff(o[0], look_there)))
    sideways = chord <= MAX_STRAFE_M and max(abs(angle_diff(heading, look_there)), abs(angle_diff(heading, look_here))) \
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
