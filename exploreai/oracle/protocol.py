"""The ``Oracle`` interface: what is really in the scene, which the tester never sees."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from ..app.types import Pose

__all__ = ["GroundTruthObject", "Oracle"]


@dataclass(frozen=True)
class GroundTruthObject:
    """One scene object as the engine knows it. Positions in metres, yaw in degrees."""

    id: str
    instance_id: int
    category: str
    variant: str
    position: tuple[float, float, float]  # base centre (x, y, z)
    yaw_deg: float
    size_m: tuple[float, float, float]  # local bounding-box extent (x, y, z)
    group: str | None = None
    support: str | None = None  # the object it stands on, if any


class Oracle(Protocol):
    """Ground truth of one app (scene version)."""

    def objects(self) -> list[GroundTruthObject]: ...

    def instance_ids(self, pose: Pose) -> np.ndarray:
        """(H, W) int32 object instance id per pixel for a camera pose (0 = none)."""
        ...

    def silhouette(self, object_id: str, pose: Pose) -> np.ndarray:
        """(H, W) bool: the object's pixels for a camera pose with nothing else in the scene."""
        ...

    def mesh(self, object_id: str) -> tuple[np.ndarray, np.ndarray]:
        """World-space ``(vertices (N, 3), triangles (M, 3))`` of one object."""
        ...
