"""CPU rendering: the nearest hit per pixel, then our own shading.

One primary ray per pixel through its centre. The hits come from our z-buffer rasteriser
(:mod:`.raster`, the default) or from open3d's Embree ray caster (``backend="embree"``, the
reference the rasteriser is tested against); both give the triangle and planar depth per pixel.
Shading: Lambert sun light, ambient, a soft head-light term so indoor rooms stay legible,
procedural textures (floor tiles, wood, lanes, noise, facades) evaluated at the hit point, sky
or ceiling for misses. The shading loop is compiled with numba. The same hits yield planar depth
and per-pixel instance ids (the latter only for the oracle).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._env import load_open3d
from ..app.types import Pose
from ..errors import AppError
from .compile import SceneGeometry
from .kernels import compiled
from .materials import TEXTURES
from .raster import face_normals, rasterise

__all__ = ["Renderer", "RenderResult", "camera_basis", "BACKENDS"]

BACKENDS = ("raster", "embree")

_SKY_HORIZON = np.float32([0.80, 0.85, 0.90])
_SKY_ZENITH = np.float32([0.42, 0.60, 0.85])
_INVALID = np.uint32(0xFFFFFFFF)
_SHADE_Q = 127.5  # palette levels per unit of shade


@dataclass(frozen=True)
class RenderResult:
    rgb: np.ndarray  # (H, W, 3) uint8
    depth_m: np.ndarray | None  # (H, W) float32 planar depth, inf where nothing was hit
    instance_ids: np.ndarray | None  # (H, W) int32, 0 = structure or sky


def camera_basis(pose: Pose) -> np.ndarray:
    """Rows: right, up, forward unit vectors in world coordinates."""
    yaw, pitch = math.radians(pose.yaw_deg), math.radians(pose.pitch_deg)
    f = np.float32([math.sin(yaw) * math.cos(pitch), math.sin(pitch), math.cos(yaw) * math.cos(pitch)])
    r = np.float32([math.cos(yaw), 0.0, -math.sin(yaw)])
    u = np.cross(f, r)
    return np.stack([r, u, f]).astype(np.float32)


class Renderer:
    """Renders a :class:`SceneGeometry` from a pose.

    ``backend`` finds the hits: ``"raster"`` (default) or ``"embree"`` (builds open3d's
    ray-cast scene on first use).
    """

    def __init__(self, geometry: SceneGeometry, width: int = 640, height: int = 360, hfov_deg: float = 90.0,
                 backend: str = "raster") -> None:
        if backend not in BACKENDS:
            raise AppError(f"render backend must be one of {', '.join(BACKENDS)} (got {backend!r})")
        self.geometry = geometry
        self.width = width
        self.height = height
        self.hfov_deg = hfov_deg
        self.backend = backend
        self._scene = None
        self._normals: np.ndarray | None = None
        self._last_basis: tuple | None = None
        self._cols: np.ndarray | None = None
        self._lut: np.ndarray | None = None

    def _buffers(self) -> None:
        """Per-resolution constants: pixel-centre ray slopes and their norms, texture scales."""
        if self._cols is None:
            w, h = self.width, self.height
            t = math.tan(math.radians(self.hfov_deg) / 2)
            self._cols = ((np.arange(w, dtype=np.float32) + 0.5) / w * 2 - 1) * t
            self._rows = -((np.arange(h, dtype=np.float32) + 0.5) - h / 2) / (w / 2) * t
            norm = np.sqrt(self._cols[None, :] ** 2 + self._rows[:, None] ** 2 + 1.0)
            self._inv_norm = (1.0 / norm).astype(np.float32)
            self._inv_scale = (1.0 / self.geometry.tex_scale).astype(np.float32)
            g = self.geometry
            self._normals = face_normals(g.vertices, g.triangles)
            self._tri64 = g.triangles.astype(np.int64)

    def _ensure(self):
        """open3d's ray-cast scene (the ``embree`` backend and :meth:`cast`)."""
        self._buffers()
        if self._scene is None:
            o3d = load_open3d()
            scene = o3d.t.geometry.RaycastingScene()
            g = self.geometry
            scene.add_triangles(o3d.core.Tensor(g.vertices), o3d.core.Tensor(g.triangles))
            self._scene = scene
            self._o3d = o3d
            self._rays = np.empty((self.height, self.width, 6), np.float32)
        return self._scene

    def _basis(self, pose: Pose) -> np.ndarray:
        """:func:`camera_basis` of ``pose``, kept for the frame (the hits and the shading both use it)."""
        if self._last_basis is None or self._last_basis[0] != pose:
            self._last_basis = (pose, camera_basis(pose))
        return self._last_basis[1]

    def _ray_parts(self, pose: Pose) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Pixel (i, j)'s ray: origin, direction ``row_part[i] + col_part[j]`` (forward part 1)."""
        self._buffers()
        right, up, fwd = self._basis(pose)
        row_part = (self._rows[:, None] * up + fwd).astype(np.float32)  # (H, 3)
        col_part = (self._cols[:, None] * right).astype(np.float32)  # (W, 3)
        return np.float32([pose.x_m, pose.y_m, pose.z_m]), row_part, col_part

    def rays(self, pose: Pose) -> np.ndarray:
        """The (H, W, 6) ray tensor for ``pose``: origin and a direction whose forward part is 1.

        Directions are not normalised, so the ray parameter of a hit is its planar depth;
        ``self._inv_norm`` turns it into a distance. The buffer is reused between frames.
        """
        self._ensure()
        origin, row_part, col_part = self._ray_parts(pose)
        _rays_kernel()(row_part, col_part, origin, self._rays)
        return self._rays

    def cast(self, rays: np.ndarray) -> dict:
        """Embree's answer for a ray tensor: ``t_hit`` and ``primitive_ids`` per ray."""
        scene = self._ensure()
        ans = scene.cast_rays(self._o3d.core.Tensor.from_numpy(rays))
        return {k: ans[k].numpy() for k in ("t_hit", "primitive_ids")}

    def hits(self, pose: Pose) -> tuple[np.ndarray, np.ndarray]:
        """``(t_hit, primitive_ids)`` per pixel for ``pose`` from the chosen backend."""
        if self.backend == "embree":
            ans = self.cast(self.rays(pose))
            return ans["t_hit"], ans["primitive_ids"]
        self._buffers()
        g = self.geometry
        t_hit = np.empty((self.height, self.width), np.float32)
        prim = np.empty((self.height, self.width), np.uint32)
        rasterise(g.vertices, self._tri64, self._normals, self._basis(pose),
                  np.float32([pose.x_m, pose.y_m, pose.z_m]), self.width, self.height, self.hfov_deg, t_hit, prim)
        return t_hit, prim

    def _palette(self) -> np.ndarray:
        """``(K * 256, 3)`` uint8: each material's colour at 256 shade levels over 0..2."""
        if self._lut is None:
            levels = np.arange(256, dtype=np.float32) / _SHADE_Q
            lut = self.geometry.albedo[:, None, :] * levels[None, :, None] * 255.0
            self._lut = np.clip(lut, 0, 255).astype(np.uint8).reshape(-1, 3)
        return self._lut

    def render(self, pose: Pose, *, depth: bool = False, instances: bool = False) -> RenderResult:
        t_hit, prim = self.hits(pose)
        origin, row_part, col_part = self._ray_parts(pose)
        g = self.geometry
        rgb = np.empty((self.height, self.width, 3), np.uint8)
        inst = np.empty((self.height, self.width) if instances else (0, 0), np.int32)
        _shade_kernel()(
            t_hit, prim, self._normals, origin, row_part, col_part, self._inv_norm,
            g.tri_material, g.tri_instance, g.texture, self._inv_scale, _tiles(), self._palette(), g.sun,
            np.float32(g.ambient), g.outdoor, _SKY_HORIZON, _SKY_ZENITH, rgb, inst, instances,
        )
        depth_m = t_hit if depth else None  # unnormalised rays: t is planar depth
        return RenderResult(rgb, depth_m, inst if instances else None)


prange = range  # numba.prange once a kernel is compiled (see kernels.compiled)


def _rays_kernel():
    """The ray-tensor fill: a parallel loop writes the 6 floats of a pixel in one pass (1.2 ms a
    frame here, where numpy's 8 strided passes took 2.9 ms)."""
    return compiled(_fill_rays)


def _fill_rays(row_part, col_part, origin, rays):  # pragma: no cover - runs compiled
    h, w = rays.shape[0], rays.shape[1]
    for i in prange(h):
        for j in range(w):
            for c in range(3):
                rays[i, j, c] = origin[c]
                rays[i, j, 3 + c] = row_part[i, c] + col_part[j, c]


def _shade_kernel():
    """The per-pixel shading loop."""
    return compiled(_shade, fastmath=True)


def _shade(t, prim, normals, origin, row_part, col_part, inv_norm, tri_material, tri_instance, texture, inv_scale, tiles, lut, sun,
           ambient, outdoor, sky_h, sky_z, rgb, inst, want_inst):  # pragma: no cover - runs compiled
    """shade = ambient + two-sided Lambert sun + soft head-light, times the texture tile factor.

    Textures: the hit point is projected on the surface's dominant plane, scaled by the
    material's period (32 texels each) and looked up in that texture's tile.
    """
    h, w = t.shape
    mask = tiles.shape[1] - 1
    for i in prange(h):
        for j in range(w):
            p = prim[i, j]
            dx = row_part[i, 0] + col_part[j, 0]
            dy = row_part[i, 1] + col_part[j, 1]
            dz = row_part[i, 2] + col_part[j, 2]
            if p == 0xFFFFFFFF:
                if outdoor:
                    up = min(max(dy * inv_norm[i, j] * 2.5, 0.0), 1.0)
                    for c in range(3):
                        rgb[i, j, c] = np.uint8((sky_h[c] + (sky_z[c] - sky_h[c]) * up) * 255.0)
                else:
                    for c in range(3):
                        rgb[i, j, c] = 38
                if want_inst:
                    inst[i, j] = 0
                continue
            m = tri_material[p]
            nx, ny, nz = normals[p, 0], normals[p, 1], normals[p, 2]
            ndotd = nx * dx + ny * dy + nz * dz
            ndotl = nx * sun[0] + ny * sun[1] + nz * sun[2]
            if ndotd > 0:  # two-sided: flip the normal towards the camera
                ndotl = -ndotl
            s = ambient + 0.55 * max(ndotl, 0.0) + 0.25 * abs(ndotd) * inv_norm[i, j]
            tt = t[i, j]
            code = texture[m]
            if code != 0:
                px = origin[0] + dx * tt
                py = origin[1] + dy * tt
                pz = origin[2] + dz * tt
                ax, az = abs(nx), abs(nz)
                if abs(ny) > 0.7:
                    u, v = px, pz
                elif ax >= az:
                    u, v = pz, py
                else:
                    u, v = px, py
                k = inv_scale[m] * 32.0
                s *= tiles[code, int(np.floor(v * k)) & mask, int(np.floor(u * k)) & mask]
            if not outdoor:
                s *= 1.0 - min(tt, 15.0) * 0.02  # gentle depth cue indoors
            row = m * 256 + min(int(s * 127.5), 255)
            rgb[i, j, 0] = lut[row, 0]
            rgb[i, j, 1] = lut[row, 1]
            rgb[i, j, 2] = lut[row, 2]
            if want_inst:
                inst[i, j] = tri_instance[p]


_TILE = 128  # texels per tile side: four material periods of 32 texels


def _tile(name: str) -> np.ndarray:
    """The shading-factor tile of texture ``name`` (coordinates in material periods)."""
    c = (np.arange(_TILE, dtype=np.float32) + 0.5) / 32.0
    u, v = np.meshgrid(c, c)  # rows are v, columns are u
    fu, fv = u - np.floor(u), v - np.floor(v)
    if name == "tiles":
        grout = (np.minimum(fu, 1 - fu) < 0.03) | (np.minimum(fv, 1 - fv) < 0.03)
        return np.where(grout, 0.72, 0.97 - ((np.floor(u) + np.floor(v)) % 2) * 0.06)
    if name == "wood":
        sin = np.vectorize(math.sin, otypes=[np.float64])  # libm: numpy's float32 sin rounds per SIMD level
        u64, v64 = u.astype(np.float64), v.astype(np.float64)
        return (0.93 + 0.07 * sin(2 * np.pi * u64 + 0.6 * sin(2 * np.pi * v64 / 4))).astype(np.float32)
    if name == "stripes":  # dashed lane lines every period, dashes half a period long
        return np.where((np.minimum(fv, 1 - fv) < 0.02) & (fu < 0.5), 2.6, 1.0)
    if name == "noise":
        cells = 0.88 + 0.24 * np.random.default_rng(7).random((4, 4))
        return cells[np.floor(v).astype(int) % 4, np.floor(u).astype(int) % 4]
    if name == "windows":
        return np.where((fu > 0.25) & (fu < 0.75) & (fv > 0.3) & (fv < 0.8), 0.35, 1.0)
    return np.ones((_TILE, _TILE))


_TILES: np.ndarray | None = None


def _tiles() -> np.ndarray:
    global _TILES
    if _TILES is None:
        _TILES = np.stack([_tile(name) for name in TEXTURES]).astype(np.float32)
    return _TILES
