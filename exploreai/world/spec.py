"""Scene specs as frozen records: objects, walls, areas, the scene.

:mod:`exploreai.world.loader` parses the YAML format of ``docs/scene-format.md`` into these;
:mod:`exploreai.world.layout` checks their geometry.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass

__all__ = ["OnSupport", "ObjectSpec", "Door", "WallSpec", "AreaSpec", "SceneSpec", "COMPASS", "CHANGE_KINDS", "scene_sha256"]

#: the compass sides of a scene (a push_to_wall change moves an object towards one), as unit (x, z) vectors
COMPASS = {"north": (0.0, 1.0), "south": (0.0, -1.0), "east": (1.0, 0.0), "west": (-1.0, 0.0)}
CHANGE_KINDS = ("remove", "add", "swap", "move", "rotate", "block", "push_to_wall")


@dataclass(frozen=True)
class OnSupport:
    """Stand on a surface of another object: ``level`` indexes its asset's shelf levels."""

    object: str
    level: int = 0
    offset: tuple[float, float] = (0.0, 0.0)  # metres in the support's local (x, z)


@dataclass(frozen=True)
class ObjectSpec:
    id: str
    category: str
    variant: str
    position: tuple[float, float] = (0.0, 0.0)  # (x, z) metres; ignored when ``on`` is set
    yaw_deg: float = 0.0
    elevation_m: float = 0.0  # base height above the floor (wall-hung frames, signs)
    on: OnSupport | None = None
    group: str | None = None  # grouping hint (table set, shelf set)
    field_path: str = ""  # where it was declared, for error messages


@dataclass(frozen=True)
class Door:
    at_m: float  # distance of the door's centre along the wall path from its start
    width_m: float = 1.0
    height_m: float = 2.1


@dataclass(frozen=True)
class WallSpec:
    path: tuple[tuple[float, float], ...]
    material: str = "plaster"
    height_m: float = 3.0
    thickness_m: float = 0.15
    doors: tuple[Door, ...] = ()


@dataclass(frozen=True)
class AreaSpec:
    name: str
    rect: tuple[float, float, float, float]  # x0, z0, x1, z1
    floor: str = "floor_tiles"


@dataclass(frozen=True)
class SceneSpec:
    name: str
    bounds: tuple[float, float, float, float]
    spawn: tuple[float, float, float]  # x, z, yaw_deg
    objects: tuple[ObjectSpec, ...]
    version: str = "base"
    title: str = ""
    environment: str = "indoor"  # indoor (ceiling) | outdoor (sky)
    areas: tuple[AreaSpec, ...] = ()
    walls: tuple[WallSpec, ...] = ()
    ground: str = "grass"
    eye_height_m: float = 1.6
    ceiling_m: float = 3.0
    sun: tuple[float, float, float] = (0.4, 0.8, 0.3)
    ambient: float = 0.35
    source: str = "<memory>"
    base: str | None = None

    @property
    def ref(self) -> str:
        """``name`` for a base scene, ``name@version`` for a derived one."""
        return self.name if self.version == "base" else f"{self.name}@{self.version}"

    def object(self, object_id: str) -> ObjectSpec:
        for obj in self.objects:
            if obj.id == object_id:
                return obj
        raise KeyError(object_id)


def scene_sha256(spec: SceneSpec) -> str:
    """A hash of a scene version's objects and bounds: what a manifest is a manifest of, and the
    build checksum a world app reports (two spec files with the same content hash the same)."""
    objs = [[o.id, o.category, o.variant, list(o.position), o.yaw_deg, o.elevation_m,
             None if o.on is None else [o.on.object, o.on.level, list(o.on.offset)]] for o in spec.objects]
    blob = json.dumps({"bounds": list(spec.bounds), "objects": objs}, sort_keys=True).encode()
    return hashlib.sha256(blob).hexdigest()
