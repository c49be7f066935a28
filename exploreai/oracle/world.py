"""The oracle of the embedded world: its scene spec, placements, meshes and id buffers."""

from __future__ import annotations

import numpy as np

from ..app.types import Pose
from ..world.app import World, WorldApp, load_world
from ..world.layout import local_bounds, placements, world_parts
from ..world.render import Renderer
from .protocol import GroundTruthObject

__all__ = ["WorldOracle", "oracle_for"]


class WorldOracle:
    """Ground truth of a world scene, rendered at ``width``×``height`` with ``hfov_deg``."""

    def __init__(self, world: World, width: int = 640, height: int = 360, hfov_deg: float = 90.0) -> None:
        self.world = world
        self.width, self.height, self.hfov_deg = width, height, hfov_deg
        self._renderer: Renderer | None = None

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

    def mesh(self, object_id: str) -> tuple[np.ndarray, np.ndarray]:
        pl = placements(self.world.spec)[object_id]
        parts = world_parts(pl)
        offsets = np.cumsum([0] + [len(p.vertices) for p in parts[:-1]])
        verts = np.concatenate([p.vertices for p in parts])
        tris = np.concatenate([p.triangles + o for p, o in zip(parts, offsets)])
        return verts, tris

    def walkable(self, x: float, z: float) -> bool:
        return self.world.grid.is_free(x, z)


def oracle_for(app: WorldApp) -> WorldOracle:
    """The oracle of a running world app, at the app's resolution and field of view."""
    if not isinstance(app, WorldApp):
        raise TypeError(f"no oracle for {type(app).__name__}: ground truth exists only for world apps")
    return WorldOracle(app._open(), app.width, app.height, app.hfov_deg)
