"""Near-view control: find the target's box in a frame, and turn and tilt until it is centred.

The paper's near-view navigation: the controller uses the detector's box to estimate the
target's screen-centre error and adjusts the view until the box centre falls within a
tolerance, or reports the target lost.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..app import Action, Observation
from ..perception import Detection, Detector
from ..perception.tracking import HEIGHT_PRIOR_M, box_depth
from ..rays import project
from .motion import Driver

__all__ = ["Target", "match_target", "centre_on", "aim_pitch", "AT_RANGE_M", "AIM_SLACK_M", "MIN_HEIGHT_SHARE"]


@dataclass(frozen=True)
class Target:
    """What the tester walks to and looks at: a label, a ground position, a width, an aim height."""

    label: str
    x_m: float
    z_m: float
    width_m: float = 0.5
    height_m: float = 0.8  # centre height used to aim the camera

    @property
    def xz(self) -> tuple[float, float]:
        return (self.x_m, self.z_m)


def match_target(dets: list[Detection], label: str, obs: Observation, target: Target | None = None) -> Detection | None:
    """The detection of ``label`` nearest the image centre (the target once it is centred); with a
    ``target``, nearest (across) where its estimate projects, and none that stands off that column
    by more than ``AIM_SLACK_M`` (or half the target's width) at its depth.

    With depth and a ``target``, a detection showing only what lies beyond the target (a cabinet
    in the next room, seen through a doorway) is another object of the label and confirms nothing;
    with a ``target``, so is a whole box too short for it at its range (``MIN_HEIGHT_SHARE``).
    """
    w, h = obs.size
    same = [d for d in dets if d.label == label and (target is None or not _too_small(obs, d, target))]
    if target is not None and obs.depth_m is not None:
        slack = target.width_m / 2 + 0.75
        gaps = {id(d): _range_gap(obs, d, target) for d in same}
        same = [d for d in same if gaps[id(d)] is None or gaps[id(d)] <= slack]
        # of those, the ones whose nearest surface lies where the target's does (half its width
        # in front of its centre): a table further off in line with the target, seen past its
        # near edge nearer the image centre, is another table
        at_range = [d for d in same if gaps[id(d)] is None or abs(gaps[id(d)] + target.width_m / 2) <= AT_RANGE_M
                    + target.width_m / 2]
        # and of those, the ones whose box's middle shows something at the target's range: a chair
        # further off whose box's lower edge takes in the near target's own seat (the target seen
        # close, its box cut by the frame's bottom) has its nearest depth there, not its middle
        middle = [d for d in at_range if _middle_at_range(obs, d, target)]
        same = middle or at_range or same
    column = _column(obs, target) if target is not None else None
    if column is not None:
        # of those, the ones standing where the estimate projects, nearest it across: another
        # glass on the counter nearer the image centre, where the camera's turn left the target
        # off to one side, is another glass
        same = [d for d in same if _at_column(obs, d, column, target)]
    if not same:
        return None
    u = w / 2 if column is None else column[0]
    return min(same, key=lambda d: math.hypot(d.centre[0] - u, d.centre[1] - h / 2))


#: a whole box (not cut by the frame's top or bottom) that would stand less than this share of the
#: category's typical height at the target's range shows something further off: the car beyond,
#: seen over the roof of the target that fills the frame from close by (the detector does not box
#: it there). Of the views audited on the places of seeds 80028-80034 and the six scenes (whole
#: boxes, at the traces' final places), none of 581 credited stood under 0.45 of it, and 21 of the
#: 82 that held something else stood under 0.35; the lowest variant of a category in the embedded
#: world is 0.62 of its typical height (a stone bench)
MIN_HEIGHT_SHARE = 0.35


def _too_small(obs: Observation, det: Detection, target: Target) -> bool:
    """Whether the box, whole, is too short for the target at the target's planar depth."""
    typical = HEIGHT_PRIOR_M.get(target.label)
    _, y0, _, y1 = det.box
    w, h = obs.size
    ahead = _ahead(obs, target)
    if typical is None or y0 <= 2 or y1 >= h - 2 or ahead <= 0.1:
        return False
    return (y1 - y0) / (w / 2) * math.tan(math.radians(obs.hfov_deg) / 2) * ahead < MIN_HEIGHT_SHARE * typical


#: how far across the line of sight (metres) from where the target's estimate projects a box's
#: edge may stand and still show the target, at least; a wider target's estimate strays further
#: (from whichever part of it was seen), by up to half its width. Of the views audited on the
#: places of seeds 80049-80050 whose box held something else, the traces' estimates stood 0.01-0.31 m
#: from the objects' centres, and their boxes up to 250 px from the estimates' columns
AIM_SLACK_M = 0.3


def _column(obs: Observation, target: Target) -> tuple[float, float] | None:
    """The image column where the target's estimate (its ground position at its aim height)
    projects, and its planar depth; None where it is not in front of the camera."""
    w, h = obs.size
    at = project(obs.pose, (target.x_m, target.height_m, target.z_m), w, h, obs.hfov_deg)
    return None if at is None or at[2] < 0.2 else (float(at[0]), float(at[2]))


def _at_column(obs: Observation, det: Detection, column: tuple[float, float], target: Target) -> bool:
    """Whether the box, widened by ``AIM_SLACK_M`` (or half the target's width) either side at the
    target's depth, takes in the column; a box cut by the frame's side reaches on beyond it."""
    w, _ = obs.size
    u, depth = column
    slack = max(AIM_SLACK_M, target.width_m / 2) * (w / 2) / math.tan(math.radians(obs.hfov_deg) / 2) / depth
    x0, _, x1, _ = det.box
    lo = -math.inf if x0 <= 2 else x0 - slack
    hi = math.inf if x1 >= w - 2 else x1 + slack
    return lo <= u <= hi


#: how far a box's nearest surface may lie from where the target's would (half its width in front
#: of its centre, plus that half width again either way) and still count as at the target's range
AT_RANGE_M = 0.5


def _middle_at_range(obs: Observation, det: Detection, target: Target) -> bool:
    """Whether what the middle of the box shows (the planar depth the tracker ranges it by,
    ``box_depth``) lies where the target's surface would: within its half width and ``AT_RANGE_M``
    of its centre."""
    r = box_depth(obs, det.box, det.label)
    return r is not None and abs(r - _ahead(obs, target)) <= AT_RANGE_M + target.width_m / 2


def _ahead(obs: Observation, target: Target) -> float:
    """The target's planar depth in the frame."""
    yaw, pitch = math.radians(obs.pose.yaw_deg), math.radians(obs.pose.pitch_deg)
    return ((target.x_m - obs.pose.x_m) * math.sin(yaw) + (target.z_m - obs.pose.z_m) * math.cos(yaw)) * math.cos(pitch) \
        + (target.height_m - obs.pose.y_m) * math.sin(pitch)


def _range_gap(obs: Observation, det: Detection, target: Target) -> float | None:
    """How far beyond the target's planar depth the nearest depth in the box lies (negative: in
    front of it); None where nothing in the box was measured. The nearest depth is used, so a
    thin sign's pole counts, and something in front of the target (it may hide part of it) is no
    reason to doubt the detection; a box whose nearest depth lies well beyond the target shows
    something behind it (a cabinet in the next room)."""
    x0, y0, x1, y1 = (int(round(v)) for v in det.box)
    h, w = obs.depth_m.shape
    patch = obs.depth_m[max(y0, 0):max(min(y1, h), y0 + 1), max(x0, 0):max(min(x1, w), x0 + 1)]
    finite = patch[np.isfinite(patch)]
    if not finite.size:
        return None  # nothing measured: no reason to doubt it
    nearest = float(np.percentile(finite, 5))
    return nearest - _ahead(obs, target)


def centre_on(driver: Driver, detector: Detector, target: Target, phase: str = "near", tolerance_px: float = 0.06,
              max_steps: int = 6) -> Detection | None:
    """Turn and tilt until the target's box centre is within ``tolerance_px`` × width of the image centre."""
    driver.face_point(target.x_m, target.z_m, phase)
    aim_pitch(driver, target, phase)
    det = None
    for _ in range(max_steps):
        obs = driver.obs
        det = match_target(detector.detect(obs), target.label, obs, target)
        if det is None:
            # not where the typical height says: look level, then up, then down (a street sign's
            # plate is above the eyes, a bottle on a low shelf below), as a tester would
            for pitch in ((0.0, 15.0, -25.0) if driver.can_look else ()):
                if abs(pitch - driver.pose.pitch_deg) < 5.0:
                    continue
                obs = driver.pitch_to(pitch, phase)
                det = match_target(detector.detect(obs), target.label, obs, target)
                if det is not None:
                    break
            else:
                # look back at the target's height: the orbit's next frames (and their
                # detections) would otherwise stare at the ground or the sky
                aim_pitch(driver, target, phase)
                return None
        w, h = obs.size
        err_u = det.centre[0] - w / 2
        err_v = det.centre[1] - h / 2
        level = not driver.can_look  # a view that cannot tilt: centred across is all it can do
        if abs(err_u) <= tolerance_px * w and (level or abs(err_v) <= tolerance_px * w):
            return det
        t = math.tan(math.radians(obs.hfov_deg) / 2)
        yaw = math.degrees(math.atan(err_u / (w / 2) * t))
        pitch = -math.degrees(math.atan(err_v / (w / 2) * t))
        if abs(yaw) > 0.5:
            driver.act(Action.turn(yaw), phase)
        if abs(pitch) > 0.5 and not level:
            driver.act(Action.look(pitch), phase)
    # out of steps, the last turn or tilt unchecked: the box as the frame now shows it
    obs = driver.obs
    return match_target(detector.detect(obs), target.label, obs, target)


def aim_pitch(driver: Driver, target: Target, phase: str) -> None:
    """Tilt to look at the target's aim height from where the tester stands."""
    dist = max(0.3, math.dist(driver.pose.xz, (target.x_m, target.z_m)))
    pitch = math.degrees(math.atan2(target.height_m - driver.pose.y_m, dist))
    driver.pitch_to(max(-45.0, min(30.0, pitch)), phase)
