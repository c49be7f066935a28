"""Compile a scene spec into one triangle soup with per-triangle material and instance ids."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .geometry import Part, box, transform
from .layout import placements, wall_pieces, world_parts
from .materials import MATERIALS, TEXTURES
from .spec import SceneSpec

__all__ = ["SceneGeometry", "compile_scene"]


@dataclass(frozen=True)
class SceneGeometry:
    """Everything the renderer needs. Instance 0 is structure (floors, walls, ceiling)."""

    vertices: np.ndarray  # (N, 3) float32
    triangles: np.ndarray  # (M, 3) uint32
    tri_material: np.ndarray  # (M,) int32 index into the material tables
    tri_instance: np.ndarray  # (M,) int32
    albedo: np.ndarray  # (K, 3) float32 in 0..1
    texture: np.ndarray  # (K,) int8 index into TEXTURES
    tex_scale: np.ndarray  # (K,) float32 metres
    material_names: tuple[str, ...]
    outdoor: bool
    sun: np.ndarray  # (3,) unit vector towards the light
    ambient: float


def _quad(x0: float, z0: float, x1: float, z1: float, y: float, material: str) -> Part:
    verts = np.float32([[x0, y, z0], [x1, y, z0], [x1, y, z1], [x0, y, z1]])
    return Part(verts, np.int32([[0, 1, 2], [0, 2, 3]]), material)


def _wall_part(piece) -> Part:
    (ax, az), (bx, bz) = piece.a, piece.b
    length = math.dist(piece.a, piece.b)
    part = box((length + piece.thickness_m, piece.y1_m - piece.y0_m, piece.thickness_m), piece.material)
    yaw = math.degrees(math.atan2(bx - ax, bz - az)) - 90.0  # local +x runs along the wall
    return transform(part, yaw, ((ax + bx) / 2, piece.y0_m, (az + bz) / 2))


def compile_scene(spec: SceneSpec) -> SceneGeometry:
    """Build the renderable geometry of ``spec`` (no validation; see ``validate_layout``)."""
    structure: list[Part] = []
    x0, z0, x1, z1 = spec.bounds
    margin = 80.0 if spec.environment == "outdoor" else 0.0
    structure.append(_quad(x0 - margin, z0 - margin, x1 + margin, z1 + margin, 0.0, spec.ground))
    for i, area in enumerate(spec.areas):
        ax0, az0, ax1, az1 = area.rect
        structure.append(_quad(ax0, az0, ax1, az1, 0.002 + 0.001 * i, area.floor))
    if spec.environment == "indoor":
        structure.append(_quad(x0, z0, x1, z1, spec.ceiling_m, "ceiling"))
    structure.extend(_wall_part(p) for p in wall_pieces(spec))

    groups: list[tuple[int, list[Part]]] = [(0, structure)]
    for pl in placements(spec).values():
        groups.append((pl.instance_id, world_parts(pl)))

    names: list[str] = []
    index: dict[str, int] = {}
    verts, tris, mats, insts = [], [], [], []
    offset = 0
    for inst, parts in groups:
        for part in parts:
            if part.material not in index:
                index[part.material] = len(names)
                names.append(part.material)
            verts.append(part.vertices)
            tris.append(part.triangles + offset)
            mats.append(np.full(len(part.triangles), index[part.material], np.int32))
            insts.append(np.full(len(part.triangles), inst, np.int32))
            offset += len(part.vertices)
    mats_ = [MATERIALS[n] for n in names]
    sun = np.float32(spec.sun)
    return SceneGeometry(
        vertices=np.concatenate(verts).astype(np.float32),
        triangles=np.concatenate(tris).astype(np.uint32),
        tri_material=np.concatenate(mats),
        tri_instance=np.concatenate(insts),
        albedo=np.float32([m.rgb for m in mats_]) / 255.0,
        texture=np.int8([TEXTURES.index(m.texture) for m in mats_]),
        tex_scale=np.float32([m.scale_m for m in mats_]),
        material_names=tuple(names),
        outdoor=spec.environment == "outdoor",
        sun=sun / np.linalg.norm(sun),
        ambient=float(spec.ambient),
    )
