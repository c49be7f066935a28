"""Deterministic motion through an :class:`~exploreai.app.App`: turning, walking, path following.

The :class:`Driver` owns the current observation, counts the inputs it sent, records every
pose as a waypoint tagged with its phase (far / near / orbit / return), and keeps the tester's
:class:`~exploreai.exploration.mapping.LocalMap` up to date from what each move did. Budgets are
the app's wrappers' business (:class:`~exploreai.app.StepLimit`, :class:`~exploreai.app.WallClockLimit`:
they raise :class:`~exploreai.errors.BudgetExhausted`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..app import Action, App, Control, Observation
from ..ekb.records import Waypoint
from ..sides import angle_diff, heading_to
from .mapping import LocalMap

__all__ = ["Driver", "BACK_OUT_M", "TRAIL_POINTS"]

#: the farthest a wedged walker walks back the way it came before it plans again (an orbit's
#: squeeze between two parked cars is a car's length)
BACK_OUT_M = 5.0
#: the points of the way the body came that the driver keeps (a few hundred metres of walking)
TRAIL_POINTS = 2000
#: a map cell's planning cost on open ground: free or unknown, with no known obstacle within
#: twice the body's radius (LocalMap.clearance_cost: 1 or 1.5 there, 3 or 3.5 in the soft band)
OPEN_COST = 1.5
#: the replans a walk has left after backing out
BACKED_REPLANS = 4
#: a walk whose replans ran out this near where it began, in a tight spot, was wedged there (one
#: that got farther bumped at the end of a way: a scene's invisible fence, where backing out is no use)
WEDGED_WITHIN_M = 1.0


@dataclass
class Driver:
    app: App
    obs: Observation
    map: LocalMap
    step_m: float = 0.3
    long_step_m: float = 1.2  # a stride where the way is known to be clear (walked, or seen free in depth)
    steps: int = 0  # inputs sent since the start
    waypoints: list[Waypoint] = field(default_factory=list)
    # a move refused once is refused again from the same pose (the app is deterministic): such a
    # move is not sent again within a walk; the cell it would enter is marked
    # (LocalMap.mark_contact) and the walker replans, or, where that cell was marked already, backs
    # out the way it came (:meth:`back_out`) and plans once more from there. Off, the walker sends
    # the same refused move once per replan (a garage's orbit squeezed between two cars: 300 inputs
    # refused on one spot, and every later walk failed from there: docs/exploration.md)
    wedge_guard: bool = True
    # where the body has stood, one point per move the app carried out (the current pose last):
    # each leg between two is a way the app let the body go, so it can be walked back exactly
    # (:meth:`back_out`) when the walker is wedged where its map sees a way the app refuses
    trail: list = field(default_factory=list)
    backs_out: bool = True

    @classmethod
    def start(cls, app: App, seed: int | None = None, **kw) -> "Driver":
        obs = app.reset(seed=seed)
        driver = cls(app, obs, LocalMap(obs.pose.xz), **kw)
        driver.map.step_m = float(getattr(getattr(app, "info", None), "step_m", 0.0) or 0.0)
        driver.map.integrate_depth(obs)
        driver.trail.append(obs.pose.xz)
        return driver

    @property
    def pose(self):
        return self.obs.pose

    def act(self, action: Action, phase: str) -> Observation:
        """One input; the map learns from what it did."""
        before = self.obs.pose
        obs = self.app.act(action)
        self.steps += 1
        moving = action.control.value.startswith(("move", "strafe"))
        if moving:
            heading = _motion_heading(before.yaw_deg, action)
            if obs.blocked:
                self.map.mark_blocked(before, heading, action.amount)
            else:
                self.map.mark_free(before.xz, obs.pose.xz)
                if obs.pose.xz != before.xz:
                    self.trail.append(obs.pose.xz)
                    del self.trail[:-TRAIL_POINTS]
        self.map.integrate_depth(obs)
        self.obs = obs
        self.waypoints.append(Waypoint(obs.pose.x_m, obs.pose.z_m, obs.pose.yaw_deg, phase, self.steps))
        return obs

    def face(self, yaw_deg: float, phase: str) -> Observation:
        turn = angle_diff(self.pose.yaw_deg, yaw_deg)
        return self.act(Action.turn(turn), phase) if abs(turn) > 0.5 else self.obs

    def face_point(self, x: float, z: float, phase: str) -> Observation:
        return self.face(heading_to(self.pose.x_m, self.pose.z_m, x, z), phase)

    @property
    def can_look(self) -> bool:
        """Whether the app lets the view tilt (Doom's does not: ``AppInfo.controls`` leaves ``look`` out)."""
        controls = getattr(getattr(self.app, "info", None), "controls", None)
        return controls is None or Control.LOOK in controls

    def pitch_to(self, pitch_deg: float, phase: str) -> Observation:
        if not self.can_look:  # a level view: nothing to tilt, no input spent
            return self.obs
        delta = pitch_deg - self.pose.pitch_deg
        return self.act(Action.look(delta), phase) if abs(delta) > 0.5 else self.obs

    def go_to(self, x: float, z: float, within_m: float, phase: str, max_replans: int = 12) -> str:
        """Walk until within ``within_m`` of ``(x, z)``, replanning around what blocks the way.

        Returns ``reached``, ``blocked`` (no known way) or ``failed`` (kept bumping).
        """
        refused: list = []
        backed = not self.backs_out  # backed out once this walk already (or not to)
        began = self.pose.xz
        replans = max_replans
        while replans > 0:
            replans -= 1
            if math.dist(self.pose.xz, (x, z)) <= within_m:
                return "reached"
            path = self.map.plan(self.pose.xz, (x, z), goal_radius_m=within_m)
            if path is None and self.map.forget_bumps():  # the way may be walled off by our own bumps
                path = self.map.plan(self.pose.xz, (x, z), goal_radius_m=within_m)
            if path is None:  # or by obstacles seen beside a narrow way the body has walked
                path = self.map.plan(self.pose.xz, (x, z), goal_radius_m=within_m, through_walked=True)
            if path is None:  # or by the map's margin round obstacles, wider than the body needs
                path = self.map.plan(self.pose.xz, (x, z), goal_radius_m=within_m, squeeze=True)
            if path is None:
                # no way known from a tight spot (an orbit squeezed between two cars): from open
                # ground the map may know one
                if not backed and self._tight() and self.back_out(phase):
                    backed, refused, replans = True, [], max(replans, BACKED_REPLANS)
                    continue
                return "blocked"
            followed = self._follow(path, (x, z), within_m, phase, refused if self.wedge_guard else None)
            if followed:
                return "reached"
            # wedged: the app refuses again what it refused from here, or the replans ran out in a
            # tight spot the walk never got out of (a slot the body came down): back out the way the
            # body came, and plan again from there
            wedged = followed is None or (not replans and self._tight()
                                          and math.dist(self.pose.xz, began) < WEDGED_WITHIN_M)
            if wedged and not backed and self.back_out(phase):
                backed, refused, replans = True, [], max(replans, BACKED_REPLANS)
                continue
            if followed is None:
                break
        return "reached" if math.dist(self.pose.xz, (x, z)) <= within_m else "failed"

    def _tight(self) -> bool:
        """Whether the body stands within its radius of an obstacle on the map."""
        r, c = self.map.cell(*self.pose.xz)
        return self.map.inside(r, c) and not math.isfinite(float(self.map.clearance_cost()[r, c]))

    def back_out(self, phase: str, max_m: float = BACK_OUT_M) -> bool:
        """Walk back the way the body came, leg by leg exactly (the app let it come that way),
        until it stands on open ground (no known obstacle within twice its radius) or ``max_m``
        has been walked. False where it could not move at all (no trail, or the app refused even
        the way back: an app whose collision is not symmetric)."""
        walked = 0.0
        cost = self.map.clearance_cost
        while len(self.trail) > 1 and walked < max_m:
            here, there = self.trail[-1], self.trail[-2]
            if math.dist(self.pose.xz, here) > 1e-3:
                break  # the trail and the pose disagree (an app that teleported the body)
            self.face_point(*there, phase)
            left = math.dist(self.pose.xz, there)
            keep = self.trail[:-1]
            while left > 1e-3:
                obs = self.act(Action.forward(min(left, self.step_m * 4)), phase)
                if obs.blocked:
                    self.trail = keep + [self.pose.xz] if self.pose.xz != keep[-1] else keep
                    return walked > 0
                left = math.dist(self.pose.xz, there)
            self.trail = keep[:-1] + [self.pose.xz]  # where the body stands, to the last bit
            walked += math.dist(here, there)
            r, c = self.map.cell(*self.pose.xz)
            if self.map.inside(r, c) and cost()[r, c] <= OPEN_COST:
                break
        return walked > 0

    def retrace(self, points: list[tuple[float, float]], phase: str, within_m: float = 0.2) -> None:
        """Walk back through ``points`` (a path just walked, most recent first), cutting a corner
        wherever the straight way to a later point is known to be clear."""
        i = 0
        while i < len(points):
            j = i
            while j + 1 < len(points) and self.map.known_clear(self.pose.xz, points[j + 1]):
                j += 1
            self.go_to(*points[j], within_m=within_m, phase=phase, max_replans=2)
            i = j + 1

    def _follow(self, path: list[tuple[float, float]], goal: tuple[float, float], within_m: float, phase: str,
                refused: list | None = None) -> bool | None:
        """Follow waypoints; False as soon as a move is refused (the caller replans). With
        ``refused`` (the walk's refusals so far, which it extends), None where the next move is one
        already refused from this pose and the map had marked its way already (give up)."""
        for wx, wz in path:
            while math.dist(self.pose.xz, (wx, wz)) > 0.05:
                if math.dist(self.pose.xz, goal) <= within_m:
                    return True
                self.face_point(wx, wz, phase)
                stride = self.long_step_m if self.map.known_clear(self.pose.xz, (wx, wz)) else self.step_m
                dist = min(stride, math.dist(self.pose.xz, (wx, wz)))
                if refused is not None and any(_repeats(self.pose, dist, r) for r in refused):
                    heading = _motion_heading(self.pose.yaw_deg, Action.forward(dist))
                    return False if self.map.mark_contact(self.pose.xz, heading) else None
                before, gap = self.pose, math.dist(self.pose.xz, (wx, wz))
                obs = self.act(Action.forward(dist), phase)
                if not obs.blocked and gap - math.dist(obs.pose.xz, (wx, wz)) < dist / 2:
                    # it moved, but not half as near: the body slid along a wall it touched (Doom's
                    # collision does), and would slide back and forth for ever; a bump, and replan
                    self.map.mark_blocked(before, _motion_heading(before.yaw_deg, Action.forward(dist)), dist)
                    return False
                if obs.blocked:
                    if refused is not None:
                        refused.append((self.pose, dist))
                    if dist > 0.1:  # find out how far is free before replanning
                        if self.act(Action.forward(dist / 2), phase).blocked and refused is not None:
                            refused.append((self.pose, dist / 2))
                    return False
        return math.dist(self.pose.xz, goal) <= within_m


def _repeats(pose, dist: float, refusal) -> bool:
    """Moving ``dist`` forward from ``pose`` goes at least as far along the way of a refused move."""
    was, was_m = refusal
    return (abs(pose.x_m - was.x_m) < 1e-6 and abs(pose.z_m - was.z_m) < 1e-6
            and abs(angle_diff(pose.yaw_deg, was.yaw_deg)) < 0.5 and dist >= was_m - 1e-9)


def _motion_heading(yaw_deg: float, action: Action) -> tuple[float, float]:
    offset = {"move_forward": 0.0, "move_back": 180.0, "strafe_right": 90.0, "strafe_left": -90.0}[action.control.value]
    a = math.radians(yaw_deg + offset)
    return (math.sin(a), math.cos(a))
