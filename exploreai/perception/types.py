"""Perception records: detections in a frame."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Detection", "MIN_AREA_RATIO"]

MIN_AREA_RATIO = 0.0004  # the paper's YOLO minimum box area ratio


@dataclass(frozen=True)
class Detection:
    """A detected object in one frame. ``box`` is ``(x0, y0, x1, y1)`` in pixels."""

    label: str
    confidence: float
    box: tuple[float, float, float, float]

    @property
    def centre(self) -> tuple[float, float]:
        x0, y0, x1, y1 = self.box
        return ((x0 + x1) / 2, (y0 + y1) / 2)

    def area_ratio(self, width: int, height: int) -> float:
        x0, y0, x1, y1 = self.box
        return max(0.0, x1 - x0) * max(0.0, y1 - y0) / (width * height)


def iou(a: tuple[float, float, float, float], b: tuple[float, float, float, float]) -> float:
    """Intersection over union of two ``xyxy`` boxes."""
    ix = max(0.0, min(a[2], b[2]) - max(a[0], b[0]))
    iy = max(0.0, min(a[3], b[3]) - max(a[1], b[1]))
    inter = ix * iy
    union = (a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter
    return inter / union if union > 0 else 0.0
