"""The oracle of the embedded world: its scene spec, placements, meshes and id buffers."""

from __future__ import annotations

import numpy as np

from ..app.types import Pose
from ..world.app import World, WorldApp, load_world
from ..world.layout import local_bounds, placements, world_parts
from ..world.raster import face_normals, rasterise
from ..world.render import Renderer, camera_basis
from .protocol import GroundTruthObject

__all__ = ["WorldOracle", "oracle_for"]

_MISS = np.uint32(0xFFFFFFFF)  # the rasteriser's "no triangle" id


class WorldOracle:
    """Ground truth of a world scene, rendered at ``width``×``height`` with ``hfov_deg``."""

    def __init__(self, world: World, width: int = 640, height: int = 360, hfov_deg: float = 90.0) -> None:
        self.world = world
        self.width, self.height, self.hfov_deg = width, height, hfov_deg
        self._renderer: Renderer | None = None
        self._solo: dict[str, tuple[np.ndarray, np.ndarray]] = {}
        self._ids: dict[str, int] | None = None

    @classmethod
    def from_scene(cls, ref: str, **kwargs) -> "WorldOracle":
        return cls(load_world(ref), **kwargs)

    @property
    def spec(self):
        return self.world.spec

    def objects(self) -> list[GroundTruthObject]:
        out = []
        for pl in placements(self.world.spec).values():
            lo, hi = local_bounds(pl.category, pl.variant)
            out.append(GroundTruthObject(pl.id, pl.instance_id, pl.category, pl.variant, (pl.x_m, pl.y_m, pl.z_m),
                                         pl.yaw_deg, tuple(float(v) for v in hi - lo), pl.group, pl.support))
        return out

    def _render(self, pose: Pose):
        if self._renderer is None:
            self._renderer = Renderer(self.world.geometry, self.width, self.height, self.hfov_deg)
        return self._renderer.render(pose, depth=True, instances=True)

    def instance_ids(self, pose: Pose) -> np.ndarray:
        return self._render(pose).instance_ids

    def frame(self, pose: Pose):
        """RGB, depth and instance ids of one pose in a single cast (dataset generation)."""
        return self._render(pose)

    def silhouette(self, object_id: str, pose: Pose) -> np.ndarray:
        """(H, W) bool: the object's pixels with nothing else in the scene (its unoccluded silhouette)."""
        g = self.world.geometry
        if object_id not in self._solo:
            iid = self._instances()[object_id]
            tris = g.triangles[g.tri_instance == iid].astype(np.int64)
            self._solo[object_id] = (tris, face_normals(g.vertices, tris))
        tris, normals = self._solo[object_id]
        t_hit = np.empty((self.height, self.width), np.float32)
        prim = np.empty((self.height, self.width), np.uint32)
        if len(tris):
            rasterise(g.vertices, tris, normals, camera_basis(pose), np.float32([pose.x_m, pose.y_m, pose.z_m]),
                      self.width, self.height, self.hfov_deg, t_hit, prim)
        else:
            prim.fill(_MISS)
        return prim != _MISS

    def _instances(self) -> dict[str, int]:
        if self._ids is None:
            self._ids = {pl.id: pl.instance_id for pl in placements(self.world.spec).values()}
        return self._ids

    def mesh(self, object_id: str) -> tuple[np.ndarray, np.ndarray]:
        pl = placements(self.world.spec)[object_id]
        parts = world_parts(pl)
        offsets = np.cumsum([0] + [len(p.vertices) for p in parts[:-1]])
        verts = np.concatenate([p.vertices for p in parts])
        tris = np.concatenate([p.triangles + o for p, o in zip(parts, offsets)])
        return verts, tris

    def walkable(self, x: float, z: float) -> bool:
        return self.world.grid.is_free(x, z)


def oracle_for(app) -> WorldOracle:
    """The oracle of a running world app, at the app's resolution and field of view. A world
    served over the bridge (``exploreai serve world:bar``) has its oracle read from the scene
    it names, on this side, and only if that scene's checksum is the one the served app reported:
    no ground truth crosses the wire."""
    if isinstance(app, WorldApp):
        return WorldOracle(app._open(), app.width, app.height, app.hfov_deg)
    info = getattr(app, "info", None)
    if info is None or not info.transport or not info.app_id.startswith("world:"):
        raise TypeError(f"no oracle for {type(app).__name__}: ground truth exists only for world apps")
    from ..world.spec import scene_sha256

    world = load_world(info.app_id.split(":", 1)[1])
    if scene_sha256(world.spec) != info.build:
        raise TypeError(f"no oracle for {info.app_id} at {info.transport}: the served scene's checksum "
                        f"{info.build[:12]} is not this machine's ({scene_sha256(world.spec)[:12]})")
    return WorldOracle(world, info.width, info.height, info.hfov_deg)
