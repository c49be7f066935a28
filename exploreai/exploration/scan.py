"""The stationary sweep: turn on the spot, detect in every frame, feed the tracker.

The paper's seed sweep and every rescan after a capture. Returns the scan record (frames and
detections), the frames to keep, and the ids that link each detection to the candidates the
tracker made of it; it writes nothing.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..app import Action
from ..ekb import DetectionRec, FrameRec, Scan
from ..perception import Tracker
from .motion import Driver
from .sink import Image
from .state import Kit

__all__ = ["Swept", "sweep", "frame_rec"]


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
    frames, dets, images, det_ids = [], [], [], {}
    sid = f"s{cycle}"
    driver.pitch_to(0.0, "scan")
    for k in range(steps):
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
        driver.act(Action.turn(360.0 / steps), "scan")
    return Swept(Scan(sid, cycle, tuple(frames), tuple(dets), kit.clock()), tuple(images), det_ids)
