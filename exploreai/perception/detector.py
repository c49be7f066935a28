"""Detectors: one protocol (observation → detections) and the YOLO implementation.

``YoloDetector`` runs ultralytics offline with weights trained by our own pipeline (shipped
under ``data/detector/``) or a user's weights with a label mapping (e.g. COCO names for a
real app). The model loads once, on first use; by default a ``.pt`` runs through its ONNX
export under onnxruntime (2-3× faster on a CPU, the same detections; see
:mod:`~exploreai.perception.export`), or under torch where onnxruntime is missing or
``backend="torch"`` is asked for. The oracle detector (an upper bound for
ablations) lives in :mod:`exploreai.evaluation.oracle_detector`, outside perception.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path
from typing import Mapping, Protocol, runtime_checkable

import numpy as np

from ..app.types import Observation
from ..errors import DetectorError
from .types import MIN_AREA_RATIO, Detection, iou

__all__ = ["Detector", "YoloDetector", "default_weights", "doom_weights", "weights_for"]


@runtime_checkable
class Detector(Protocol):
    name: str

    def detect(self, obs: Observation) -> list[Detection]: ...


def data_dir() -> Path:
    """The shipped data (``data/`` of the repository, installed as the package ``exploreai.data``);
    ``EXPLOREAI_DATA`` points elsewhere."""
    env = os.environ.get("EXPLOREAI_DATA")
    if env:
        return Path(env)
    from importlib.resources import files

    return Path(str(files("exploreai.data")))


def default_weights() -> Path:
    """The detector shipped with the package (trained on the embedded world)."""
    return data_dir() / "detector" / "exploreai-yolo11n.pt"


def doom_weights() -> Path:
    """The detector shipped for Doom maps (trained on Freedoom's first game, its own model card)."""
    return data_dir() / "detector" / "doom-yolo11n.pt"


def weights_for(app_id: str) -> Path:
    """The shipped weights for an app: Doom's for a ``doom:`` map, else the embedded world's."""
    return doom_weights() if app_id.startswith("doom:") else default_weights()


class YoloDetector:
    """YOLO via ultralytics. ``label_map`` renames (or, mapping to ``None``, drops) model classes."""

    def __init__(self, weights: str | Path | None = None, *, imgsz: int = 384, conf: float = 0.25,
                 iou: float = 0.6, min_area_ratio: float = MIN_AREA_RATIO,
                 label_map: Mapping[str, str | None] | None = None, device: str = "cpu",
                 cross_label_iou: float | None = 0.7, backend: str = "auto") -> None:
        if backend not in ("auto", "onnx", "torch"):
            raise DetectorError(f"backend must be auto, onnx or torch (got {backend!r})")
        self.weights = Path(weights) if weights is not None else default_weights()
        self.backend = backend
        self.imgsz, self.conf, self.iou = imgsz, conf, iou
        # one object, two labels (a tv stand as "cabinet" and as "table"): keep the surer one
        self.cross_label_iou = cross_label_iou
        self.min_area_ratio = min_area_ratio
        self.label_map = dict(label_map or {})
        self.device = device
        self.name = f"yolo:{self.weights.name}"
        self._model = None
        self._names: dict[int, str | None] = {}

    def load(self) -> "YoloDetector":
        if self._model is not None:
            return self
        if not self.weights.exists():
            raise DetectorError(f"{self.weights}: detector weights not found")
        from ultralytics import YOLO

        from .export import onnx_available, onnx_weights, quiet_ultralytics

        path = self.weights
        if self.weights.suffix == ".pt" and self.backend != "torch":
            if self.backend == "onnx" or onnx_available():
                path = onnx_weights(self.weights)
        elif self.weights.suffix == ".onnx" and self.backend == "torch":
            raise DetectorError(f"{self.weights}: an ONNX file cannot run under torch; give the .pt")
        with quiet_ultralytics():  # loading, and the first prediction that builds the session, log at INFO
            try:
                self._model = YOLO(str(path), task="detect")
            except Exception as exc:  # ultralytics raises many types for a bad file
                raise DetectorError(f"{self.weights}: cannot load weights ({type(exc).__name__}: {exc})") from None
            self._model.predict(np.zeros((64, 64, 3), np.uint8), imgsz=self.imgsz, device=self.device, verbose=False)
        self.backend = "onnx" if path.suffix == ".onnx" else "torch"
        names = self._model.names
        unknown = set(self.label_map) - set(names.values())
        if unknown:
            raise DetectorError(f"{self.weights}: label_map names {sorted(unknown)} are not classes of this model")
        self._names = {i: self.label_map.get(n, n) for i, n in names.items()}
        return self

    @property
    def classes(self) -> tuple[str, ...]:
        self.load()
        return tuple(n for n in self._names.values() if n)

    def sha256(self) -> str:
        return hashlib.sha256(self.weights.read_bytes()).hexdigest()

    def detect(self, obs: Observation) -> list[Detection]:
        return self.detect_frame(obs.rgb)

    def detect_frame(self, rgb: np.ndarray) -> list[Detection]:
        """Detections in one RGB frame (H×W×3 uint8), small boxes dropped."""
        self.load()
        h, w = rgb.shape[:2]
        import cv2

        # ultralytics takes BGR; cvtColor is ~25x faster than copying a reversed-stride view
        result = self._model.predict(cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR), imgsz=self.imgsz, conf=self.conf,
                                     iou=self.iou, device=self.device, verbose=False)[0]
        out = []
        boxes = result.boxes
        for xyxy, conf, cls in zip(boxes.xyxy.tolist(), boxes.conf.tolist(), boxes.cls.tolist()):
            label = self._names.get(int(cls))
            if label is None:
                continue
            det = Detection(label, float(conf), tuple(float(v) for v in xyxy))
            if det.area_ratio(w, h) >= self.min_area_ratio:
                out.append(det)
        return suppress_cross_label(out, self.cross_label_iou) if self.cross_label_iou else out


def suppress_cross_label(dets: list[Detection], iou_min: float) -> list[Detection]:
    """Drop a detection when a surer one of another label covers the same box (IoU >= ``iou_min``)."""
    kept: list[Detection] = []
    for d in sorted(dets, key=lambda d: -d.confidence):
        if not any(k.label != d.label and iou(k.box, d.box) >= iou_min for k in kept):
            kept.append(d)
    return kept
