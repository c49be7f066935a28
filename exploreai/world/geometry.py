"""Mesh primitives for the procedural asset library.

A :class:`Part` is a triangle mesh with one material. Builders return parts in the
object's local frame: metres, ``y`` up, the object's front facing ``+z`` (yaw 0),
centred on the origin in ``x``/``z`` with its base at ``y = 0``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = [
    "Part",
    "box",
    "cylinder",
    "lathe",
    "extrude",
    "sphere",
    "transform",
    "yaw_matrix",
]


@dataclass(frozen=True)
class Part:
    """A triangle mesh with one material name (see :mod:`exploreai.world.materials`)."""

    vertices: np.ndarray  # (N, 3) float32, metres
    triangles: np.ndarray  # (M, 3) int32
    material: str

    def moved(self, dx: float = 0.0, dy: float = 0.0, dz: float = 0.0) -> "Part":
        return Part(self.vertices + np.float32([dx, dy, dz]), self.triangles, self.material)

    def rotated_y(self, yaw_deg: float) -> "Part":
        return Part(_rot(self.vertices, yaw_matrix(yaw_deg)), self.triangles, self.material)

    def rotated_x(self, angle_deg: float) -> "Part":
        a = math.radians(angle_deg)
        c, s = math.cos(a), math.sin(a)
        rot = np.float32([[1, 0, 0], [0, c, -s], [0, s, c]])
        return Part(_rot(self.vertices, rot), self.triangles, self.material)

    def rotated_z(self, angle_deg: float) -> "Part":
        a = math.radians(angle_deg)
        c, s = math.cos(a), math.sin(a)
        rot = np.float32([[c, -s, 0], [s, c, 0], [0, 0, 1]])
        return Part(_rot(self.vertices, rot), self.triangles, self.material)


def _rot(v: np.ndarray, m: np.ndarray) -> np.ndarray:
    """``v @ m.T`` without BLAS: elementwise products and sums round alike on every CPU."""
    v = np.asarray(v, np.float32)
    return (v[:, 0:1] * m[:, 0] + v[:, 1:2] * m[:, 1] + v[:, 2:3] * m[:, 2]).astype(np.float32)


def yaw_matrix(yaw_deg: float) -> np.ndarray:
    """Rotation about ``+y`` by a compass yaw: yaw 0 faces ``+z``, yaw 90 faces ``+x``."""
    a = math.radians(yaw_deg)
    c, s = math.cos(a), math.sin(a)
    # maps local +z (front) to (sin a, 0, cos a) and local +x (right) to (cos a, 0, -sin a)
    return np.float32([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def transform(part: Part, yaw_deg: float, position: tuple[float, float, float]) -> Part:
    """Place a local-frame part in the world: rotate by ``yaw_deg`` then translate."""
    verts = _rot(part.vertices, yaw_matrix(yaw_deg)) + np.float32(position)
    return Part(verts.astype(np.float32), part.triangles, part.material)


_BOX_FACES = np.int32(
    [
        [0, 2, 1], [0, 3, 2],  # bottom
        [4, 5, 6], [4, 6, 7],  # top
        [0, 1, 5], [0, 5, 4],  # back (-z)
        [2, 3, 7], [2, 7, 6],  # front (+z)
        [1, 2, 6], [1, 6, 5],  # right (+x)
        [3, 0, 4], [3, 4, 7],  # left (-x)
    ]
)


def box(size: tuple[float, float, float], material: str, at: tuple[float, float, float] = (0, 0, 0)) -> Part:
    """An axis-aligned box of ``size`` (x, y, z) whose base centre sits at ``at``."""
    sx, sy, sz = (float(v) / 2 for v in size)
    x, y, z = at
    sy2 = sy * 2
    verts = np.float32(
        [
            [x - sx, y, z - sz], [x + sx, y, z - sz], [x + sx, y, z + sz], [x - sx, y, z + sz],
            [x - sx, y + sy2, z - sz], [x + sx, y + sy2, z - sz], [x + sx, y + sy2, z + sz], [x - sx, y + sy2, z + sz],
        ]
    )
    return Part(verts, _BOX_FACES.copy(), material)


def lathe(profile: list[tuple[float, float]], material: str, segments: int = 16,
          at: tuple[float, float, float] = (0, 0, 0)) -> Part:
    """A surface of revolution about ``+y`` from ``(radius, height)`` points, bottom to top.

    The ends are closed with fans, so bottles, glasses and cones are solid silhouettes.
    """
    prof = np.float32(profile)
    rings = len(prof)
    # libm on float64, then float32: numpy's float32 sin/cos round differently per SIMD level
    ang = [2 * math.pi * k / segments for k in range(segments)]
    cos, sin = np.float32([math.cos(a) for a in ang]), np.float32([math.sin(a) for a in ang])
    verts = np.empty((rings * segments + 2, 3), np.float32)
    for i, (r, h) in enumerate(prof):
        verts[i * segments:(i + 1) * segments] = np.stack([r * cos, np.full_like(cos, h), r * sin], 1)
    bottom, top = rings * segments, rings * segments + 1
    verts[bottom] = (0.0, prof[0, 1], 0.0)
    verts[top] = (0.0, prof[-1, 1], 0.0)
    tris = []
    j = np.arange(segments)
    jn = (j + 1) % segments
    for i in range(rings - 1):
        a, b = i * segments + j, i * segments + jn
        c, d = (i + 1) * segments + j, (i + 1) * segments + jn
        tris.append(np.stack([a, c, b], 1))
        tris.append(np.stack([b, c, d], 1))
    tris.append(np.stack([np.full(segments, bottom), j, jn], 1))
    last = (rings - 1) * segments
    tris.append(np.stack([np.full(segments, top), last + jn, last + j], 1))
    verts += np.float32(at)
    return Part(verts, np.concatenate(tris).astype(np.int32), material)


def cylinder(radius: float, height: float, material: str, segments: int = 16,
             at: tuple[float, float, float] = (0, 0, 0), top_radius: float | None = None) -> Part:
    """A vertical cylinder (or frustum, with ``top_radius``) standing on ``at``."""
    top = radius if top_radius is None else top_radius
    return lathe([(radius, 0.0), (top, height)], material, segments, at)


def sphere(radius: float, material: str, at: tuple[float, float, float] = (0, 0, 0),
           segments: int = 12, squash: float = 1.0) -> Part:
    """A sphere centred at ``at`` (``squash`` scales it vertically)."""
    n = max(4, segments // 2)
    th = np.linspace(-np.pi / 2, np.pi / 2, n + 1)[1:-1]
    prof = [(0.0, -radius * squash)] + [(radius * math.cos(t), radius * math.sin(t) * squash) for t in th]
    prof.append((0.0, radius * squash))
    part = lathe(prof[1:-1], material, segments)
    # close the poles at the sphere's true extent
    verts = part.vertices.copy()
    verts[-2] = (0.0, -radius * squash, 0.0)
    verts[-1] = (0.0, radius * squash, 0.0)
    return Part(verts + np.float32(at), part.triangles, material)


def extrude(outline: list[tuple[float, float]], depth: float, material: str, axis: str = "x",
            at: tuple[float, float, float] = (0, 0, 0)) -> Part:
    """Extrude a convex-or-star-shaped 2-D outline across ``depth`` metres.

    ``axis="x"``: the outline is a side profile in (z, y) extruded along x (car bodies);
    ``axis="z"``: the outline is a front profile in (x, y) extruded along z (signs, frames).
    The caps are fans from the outline's centroid, so outlines must be star-shaped about it.
    """
    pts = np.float32(outline)
    n = len(pts)
    centre = pts.mean(0)
    half = depth / 2
    ring = np.concatenate([pts, [centre]])
    if axis == "x":
        near = np.stack([np.full(n + 1, -half), ring[:, 1], ring[:, 0]], 1)
        far = np.stack([np.full(n + 1, half), ring[:, 1], ring[:, 0]], 1)
    else:
        near = np.stack([ring[:, 0], ring[:, 1], np.full(n + 1, -half)], 1)
        far = np.stack([ring[:, 0], ring[:, 1], np.full(n + 1, half)], 1)
    verts = np.concatenate([near, far]).astype(np.float32)
    j = np.arange(n)
    jn = (j + 1) % n
    off = n + 1
    side = np.concatenate([np.stack([j, jn, jn + off], 1), np.stack([j, jn + off, j + off], 1)])
    cap_near = np.stack([np.full(n, n), jn, j], 1)
    cap_far = np.stack([np.full(n, n + off), j + off, jn + off], 1)
    tris = np.concatenate([side, cap_near, cap_far]).astype(np.int32)
    return Part(verts + np.float32(at), tris, material)
