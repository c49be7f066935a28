"""The oracle detector: perfect boxes from ground truth. An upper-bound ablation only.

It reads the scene graph, so it lives outside perception and is never the default.
"""

from __future__ import annotations

from ..app.types import Observation
from ..oracle.world import WorldOracle
from ..perception.types import Detection
from ..training.dataset import DETECTOR_CLASSES, frame_boxes

__all__ = ["OracleDetector"]


class OracleDetector:
    """Boxes of the visible pixels of every detectable object, confidence 1 (ablation only)."""

    name = "oracle (upper bound)"
    classes = DETECTOR_CLASSES

    def __init__(self, oracle: WorldOracle, classes=DETECTOR_CLASSES) -> None:
        self.oracle, self.classes = oracle, tuple(classes)

    def close(self) -> None:
        """Close the oracle's own resources (a Doom oracle's second game), where it has any."""
        close = getattr(self.oracle, "close", None)
        if close is not None:
            close()

    def detect(self, obs: Observation) -> list[Detection]:
        ids = self.oracle.instance_ids(obs.pose)
        return [Detection(b.category, 1.0, (float(b.x0), float(b.y0), float(b.x1), float(b.y1)))
                for b in frame_boxes(ids, self.oracle, classes=self.classes)]
