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

__all__ = ["Ray", "Crossing", "pixel_ray", "project", "camera_axes", "view_ray", "cross_rays", "spread_deg", "crossing"]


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


def project(pose: Pose, point: Sequence[float], width: int, height: int, hfov_deg: float) \
        -> tuple[float, float, float] | None:
    """Where the world ``point`` (x, y, z) shows in the image: ``(u, v, planar depth)``, the inverse
    of :func:`pixel_ray`; None for a point not in front of the camera."""
    (rx, rz), (ux, uy, uz), (fx, fy, fz) = camera_axes(pose)
    dx, dy, dz = point[0] - pose.x_m, point[1] - pose.y_m, point[2] - pose.z_m
    depth = dx * fx + dy * fy + dz * fz
    if depth <= 1e-6:
        return None
    t = math.tan(math.radians(hfov_deg) / 2)
    xc, yc = (dx * rx + dz * rz) / depth, (dx * ux + dy * uy + dz * uz) / depth
    return (xc / t + 1) * width / 2, height / 2 - yc / t * width / 2, depth


@dataclass(frozen=True)
class Ray:
    """A line of sight on the ground plane: where the camera stood, a unit direction, its heading.
    Plain floats: rays are made and crossed per sighting, where numpy's small arrays cost most."""

    origin: tuple[float, float]  # (x, z) metres
    direction: tuple[float, float]  # unit (dx, dz)
    yaw_deg: float  # the camera's heading when it looked


def view_ray(obs, det) -> Ray | None:
    """The ground-plane ray from ``obs``'s camera through the centre of ``det``'s box (None for
    no detection, or a ray straight up or down)."""
    if det is None:
        return None
    w, h = obs.size
    d = pixel_ray(obs.pose, det.centre[0], det.centre[1], w, h, obs.hfov_deg)
    v = np.array([d[0], d[2]])
    n = math.hypot(float(v[0]), float(v[1]))
    if n < 1e-6:
        return None
    u = v / n
    return Ray((obs.pose.x_m, obs.pose.z_m), (float(u[0]), float(u[1])), obs.pose.yaw_deg)


def cross_rays(rays: Iterable[tuple[Sequence[float], Sequence[float]]]) -> tuple[float, float] | None:
    """The ground point nearest (least squares) to rays given as (origin, unit direction) in x, z;
    None where they are parallel."""
    a, b = np.zeros((2, 2)), np.zeros(2)
    for (ox, oz), (dx, dz) in rays:
        m = np.array([[1.0 - dx * dx, -dx * dz], [-dx * dz, 1.0 - dz * dz]])  # the projector off the ray
        a += m
        b += np.array([m[0, 0] * ox + m[0, 1] * oz, m[1, 0] * ox + m[1, 1] * oz])
    det = a[0, 0] * a[1, 1] - a[0, 1] * a[1, 0]  # Cramer's rule: LAPACK's kernels vary by CPU
    if det == 0.0:
        return None
    x = (b[0] * a[1, 1] - a[0, 1] * b[1]) / det
    z = (a[0, 0] * b[1] - a[1, 0] * b[0]) / det
    return float(x), float(z)


def spread_deg(yaws: Sequence[float]) -> float:
    """The widest angle between any two headings (degrees, at most 180)."""
    return max((abs(angle_diff(a, b)) for a in yaws for b in yaws), default=0.0)


def _spread_at_least(yaws: Sequence[float], min_deg: float) -> bool:
    """Whether two of the headings lie ``min_deg`` or more apart (stops at the first such pair)."""
    return min_deg <= 0 or any(abs(angle_diff(a, b)) >= min_deg for i, a in enumerate(yaws) for b in yaws[i + 1:])


@dataclass(frozen=True)
class Crossing:
    """Where rays cross, and the rays: how many, and how far they pass from it (RMS)."""

    xz: tuple[float, float]
    crossed: tuple[Ray, ...]

    @property
    def rays(self) -> int:
        return len(self.crossed)

    @property
    def rms_m(self) -> float:
        """How far the rays pass from the crossing, root mean square (metres)."""
        px, pz = self.xz
        off = [abs((px - r.origin[0]) * r.direction[1] - (pz - r.origin[1]) * r.direction[0]) for r in self.crossed]
        return math.sqrt(sum(o * o for o in off) / len(off))

    @property
    def agreed(self) -> bool:
        """Three or more rays within 0.1 m (RMS) of one point: they all showed one object (two
        rays always cross exactly, so they cannot tell)."""
        return self.rays >= 3 and self.rms_m <= 0.1


def crossing(rays: Sequence[Ray], min_rays: int = 2, min_spread_deg: float = 30.0) -> Crossing | None:
    """Where ``rays`` cross, if there are ``min_rays`` of them and two of their headings lie at least
    ``min_spread_deg`` apart (rays from nearly one heading cross anywhere along their common line)."""
    if len(rays) < min_rays or not _spread_at_least([r.yaw_deg for r in rays], min_spread_deg):
        return None
    xz = cross_rays((r.origin, r.direction) for r in rays)
    return Crossing(xz, tuple(rays)) if xz is not None else None
