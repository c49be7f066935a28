"""The oracle of an AI2-THOR scene: its objects, from the last event's ``metadata["objects"]``.

Ground truth for evaluation and manifest drafting only. Per-pixel instance ids and silhouettes at
an arbitrary pose would need a second controller teleported there (AI2-THOR renders segmentation
only at the agent's own pose); they are not built, and say so.
"""

from __future__ import annotations

from ..app.types import Pose
from ..thor.app import ThorApp
from .protocol import GroundTruthObject

__all__ = ["ThorOracle", "thor_objects"]


def thor_objects(metadata: dict) -> list[GroundTruthObject]:
    """Every object of an AI2-THOR event's metadata: category ``objectType``, the base centre and
    extent of its axis-aligned box, its heading, the receptacle it rests on."""
    out = []
    for i, o in enumerate(metadata.get("objects", ())):
        box = o.get("axisAlignedBoundingBox") or {}
        c, s = box.get("center") or o["position"], box.get("size") or {"x": 0.0, "y": 0.0, "z": 0.0}
        parents = o.get("parentReceptacles") or []
        out.append(GroundTruthObject(o["objectId"], i + 1, o["objectType"], o.get("name", o["objectType"]),
                                     (float(c["x"]), float(c["y"]) - float(s["y"]) / 2, float(c["z"])),
                                     float(o.get("rotation", {}).get("y", 0.0)),
                                     (float(s["x"]), float(s["y"]), float(s["z"])), None,
                                     parents[0] if parents else None))
    return out


class ThorOracle:
    """Ground truth of a running :class:`ThorApp`: what its last event's metadata lists."""

    def __init__(self, app: ThorApp) -> None:
        self.app = app

    def objects(self) -> list[GroundTruthObject]:
        if self.app.last_event is None:
            raise RuntimeError(f"{self.app!r}: no event yet; reset the app first")
        return thor_objects(self.app.last_event.metadata)

    def _not_built(self, what: str):
        raise NotImplementedError(f"ThorOracle.{what}: AI2-THOR renders segmentation only at the agent's pose; "
                                  "an oracle at any pose needs a second controller (not built)")

    def instance_ids(self, pose: Pose):
        self._not_built("instance_ids")

    def silhouette(self, object_id: str, pose: Pose):
        self._not_built("silhouette")

    def mesh(self, object_id: str):
        self._not_built("mesh")
