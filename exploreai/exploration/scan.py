"""The stationary sweep: turn on the spot, detect in every frame, feed the tracker.

The paper's seed sweep and every rescan after a capture. Returns the scan record (frames and
detections), the frames to keep, and the ids that link each detection to the candidates the
tracker made of it; it writes nothing.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..app import Action
from ..ekb import DetectionRec, FrameRec, Scan
from ..perception import Tracker
from .motion import Driver
from .sink import Image
from .state import Kit

__all__ = ["Swept", "sweep", "look", "frame_rec"]


@dataclass(frozen=True)
class Swept:
    scan: Scan
    images: tuple[Image, ...]
    det_ids: dict[tuple, tuple[str, str]]  # (tracker frame, label, box) -> (detection id, scan id)


def frame_rec(fid: str, path: str, obs, step: int, t_s: float) -> FrameRec:
    p = obs.pose
    return FrameRec(fid, path, p.x_m, p.y_m, p.z_m, p.yaw_deg, p.pitch_deg, step, t_s)


def sweep(kit: Kit, driver: Driver, tracker: Tracker, cycle: int, steps: int = 12) -> Swept:
    """A 360° sweep in ``steps`` equal turns, looking level first: a capture may have left the view
    tilted (down at a hydrant, up at a sign), and a tilted sweep sees far objects only at the
    frame's edge."""
    driver.pitch_to(0.0, "scan")
    return _scan(kit, driver, tracker, f"s{cycle}", cycle, [360.0 / steps] * steps)


def look(kit: Kit, driver: Driver, tracker: Tracker, sid: str, cycle: int, toward_xz: tuple[float, float],
         spread_deg: float = 35.0, aim_y_m: float | None = None) -> Swept:
    """A glance at one place: facing ``toward_xz``, tilted to look at height ``aim_y_m`` there (level
    when None: a hydrant 1.7 m off lies below a level frame), then ``spread_deg`` to either side
    (three frames; a reproduction looks where the baseline saw an object before it sweeps all round)."""
    pitch = 0.0
    if aim_y_m is not None:
        dist = max(0.3, math.dist(driver.pose.xz, toward_xz))
        pitch = max(-45.0, min(30.0, math.degrees(math.atan2(aim_y_m - driver.pose.y_m, dist))))
    driver.pitch_to(pitch, "scan")
    driver.face_point(*toward_xz, "scan")
    driver.act(Action.turn(-spread_deg), "scan")
    return _scan(kit, driver, tracker, sid, cycle, [spread_deg, spread_deg, 0.0])


def _scan(kit: Kit, driver: Driver, tracker: Tracker, sid: str, cycle: int, turns: list[float]) -> Swept:
    """Detect in the current frame, then turn by the next of ``turns`` (no input for a 0° turn)."""
    frames, dets, images, det_ids = [], [], [], {}
    for k, turn in enumerate(turns):
        obs = driver.obs
        found = kit.detector.detect(obs)
        fid = f"{sid}f{k}"
        for i, d in enumerate(found):
            det_ids[(tracker.frames, d.label, d.box)] = (f"{fid}d{i}", sid)
        tracker.update(obs, found)
        path = f"scans/{fid}.png"
        images.append((path, obs.rgb))
        frames.append(frame_rec(fid, path, obs, driver.steps, kit.clock()))
        dets += [DetectionRec(f"{fid}d{i}", fid, d.label, d.confidence, d.box) for i, d in enumerate(found)]
        if turn:
            driver.act(Action.turn(turn), "scan")
    return Swept(Scan(sid, cycle, tuple(frames), tuple(dets), kit.clock()), tuple(images), det_ids)
