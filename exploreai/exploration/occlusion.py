"""Is a place hidden from where the camera stands? Depth along the line of sight to it.

A reproduction that finds nothing where the baseline saw an object, looking from the very stand
the baseline saw it from, must tell *gone* from *hidden*: with the object removed the camera sees
past its place (the floor, a wall behind it); with crates stacked in front of it the camera sees
something nearer than the place. The app's depth image says which, from the frame alone.
"""

from __future__ import annotations

import math

import numpy as np

from ..rays import camera_axes

__all__ = ["hidden_by", "cover_from_here", "HIDDEN_MARGIN_M"]

#: what stands this much nearer than the place's near face hides it (depth noise and a thin
#: object's estimate spread, ~0.3 m, stay below it)
HIDDEN_MARGIN_M = 0.3


def hidden_by(obs, xz: tuple[float, float], y_m: float, width_m: float) -> float | None:
    """The depth (metres, planar) of what stands between the camera of ``obs`` and the place
    ``xz`` at height ``y_m`` (an object ``width_m`` across), where most of the place's window in
    the frame is nearer than its near face by :data:`HIDDEN_MARGIN_M`; None when the place is in
    plain sight, out of the frame, or the app gives no depth."""
    depth = obs.depth_m
    if depth is None:
        return None
    pose = obs.pose
    (rx, rz), (ux, uy, uz), (fx, fy, fz) = camera_axes(pose)
    px, py, pz = xz[0] - pose.x_m, y_m - pose.y_m, xz[1] - pose.z_m
    ahead = px * fx + py * fy + pz * fz
    if ahead <= 0.3:
        return None
    w, h = obs.size
    t = math.tan(math.radians(obs.hfov_deg) / 2)
    focal = (w / 2) / t
    u = w / 2 + focal * (px * rx + pz * rz) / ahead
    v = h / 2 - focal * (px * ux + py * uy + pz * uz) / ahead
    if not (0 <= u < w and 0 <= v < h):
        return None
    half_u = max(3, int(focal * 0.5 * width_m / ahead))
    half_v = max(3, int(focal * 0.25 / ahead))
    window = depth[max(0, int(v) - half_v):int(v) + half_v + 1, max(0, int(u) - half_u):int(u) + half_u + 1]
    near_face = ahead - width_m / 2
    nearer = np.isfinite(window) & (window < near_face - HIDDEN_MARGIN_M)
    if nearer.mean() < 0.5:
        return None
    return float(np.median(window[nearer]))


def cover_from_here(driver, xz: tuple[float, float], y_m: float, width_m: float) -> float | None:
    """Face the place ``xz`` (tilted to ``y_m``) from where the tester stands and read the depth
    of what hides it (:func:`hidden_by`); None when in plain sight, or too near to tell (0.5 m)."""
    if math.dist(driver.pose.xz, xz) < 0.5:
        return None
    pitch = max(-45.0, min(30.0, math.degrees(math.atan2(y_m - driver.pose.y_m, math.dist(driver.pose.xz, xz)))))
    driver.pitch_to(pitch, "scan")
    driver.face_point(*xz, "scan")
    return hidden_by(driver.obs, xz, y_m, width_m)
