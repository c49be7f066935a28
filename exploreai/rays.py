"""Rays from the camera through the image, and where several of them cross: one module for everyone.

A tester who sees an object from several places knows where it is: the lines of sight through
its box cross there. :func:`pixel_ray` turns a pixel into a world direction; :func:`cross_rays`
finds the ground point nearest (least squares) to several rays; :func:`crossing` does so only
for rays whose headings spread far enough apart to tell, and says how well they agree.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable, Sequence

import numpy as np

from .app.types import Pose
from .sides import angle_diff

__all__ = ["Ray", "Crossing", "pixel_ray", "camera_axes", "view_ray", "cross_rays", "spread_deg", "crossing"]


def camera_axes(pose: Pose) -> tuple[tuple[float, float], tuple[float, float, float], tuple[float, float, float]]:
    """The camera's right (x, z; it is level), up and forward unit vectors, as plain floats
    (called per sighting and candidate pair: numpy's small-array overhead dominated there)."""
    yaw, pitch = math.radians(pose.yaw_deg), math.radians(pose.pitch_deg)
    fx, fy, fz = math.sin(yaw) * math.cos(pitch), math.sin(pitch), math.cos(yaw) * math.cos(pitch)
    rx, rz = math.cos(yaw), -math.sin(yaw)
    return (rx, rz), (fy * rz, fz * rx - fx * rz, -fy * rx), (fx, fy, fz)  # up = forward x right


def pixel_ray(pose: Pose, u: float, v: float, width: int, height: int, hfov_deg: float) -> np.ndarray:
    """World direction through pixel ``(u, v)`` whose forward component is 1 (planar-depth units)."""
    t = math.tan(math.radians(hfov_deg) / 2)
    xc = (u / width * 2 - 1) * t
    yc = -(v - height / 2) / (width / 2) * t
    (rx, rz), (ux, uy, uz), (fx, fy, fz) = camera_axes(pose)
    return np.array([xc * rx + yc * ux + fx, yc * uy + fy, xc * rz + yc * uz + fz])


@dataclass(frozen=True)
class Ray:
    """A line of sight on the ground plane: where the camera stood, a unit direction, its heading."""

    origin: np.ndarray  # (x, z) metres
    direction: np.ndarray  # unit (dx, dz)
    yaw_deg: float  # the camera's heading when it looked


def view_ray(obs, det) -> Ray | None:
    """The ground-plane ray from ``obs``'s camera through the centre of ``det``'s box (None for
    no detection, or a ray straight up or down)."""
    if det is None:
        return None
    w, h = obs.size
    d = pixel_ray(obs.pose, det.centre[0], det.centre[1], w, h, obs.hfov_deg)
    v = np.array([d[0], d[2]])
    n = float(np.linalg.norm(v))
    if n < 1e-6:
        return None
    return Ray(np.array(obs.pose.xz), v / n, obs.pose.yaw_deg)


def cross_rays(rays: Iterable[tuple[np.ndarray, np.ndarray]]) -> tuple[float, float] | None:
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


def spread_deg(yaws: Sequence[float]) -> float:
    """The widest angle between any two headings (degrees, at most 180)."""
    return max((abs(angle_diff(a, b)) for a in yaws for b in yaws), default=0.0)


@dataclass(frozen=True)
class Crossing:
    """Where rays cross, how far they pass from it (RMS), and how many there were."""

    xz: tuple[float, float]
    rms_m: float
    rays: int

    @property
    def agreed(self) -> bool:
        """Three or more rays within 0.1 m (RMS) of one point: they all showed one object (two
        rays always cross exactly, so they cannot tell)."""
        return self.rays >= 3 and self.rms_m <= 0.1


def crossing(rays: Sequence[Ray], min_rays: int = 2, min_spread_deg: float = 30.0) -> Crossing | None:
    """Where ``rays`` cross, if there are ``min_rays`` of them and their headings spread at least
    ``min_spread_deg`` (rays from nearly one heading cross anywhere along their common line)."""
    if len(rays) < min_rays or spread_deg([r.yaw_deg for r in rays]) < min_spread_deg:
        return None
    xz = cross_rays((r.origin, r.direction) for r in rays)
    if xz is None:
        return None
    p = np.array(xz)
    off = [float(np.linalg.norm((np.eye(2) - np.outer(r.direction, r.direction)) @ (p - r.origin))) for r in rays]
    return Crossing(xz, float(np.sqrt(np.mean(np.square(off)))), len(rays))
