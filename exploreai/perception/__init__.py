"""Perception: detectors, association of detections into candidate objects, signatures.

Sees only :class:`~exploreai.app.Observation` records (never the oracle or the world).
"""

from ..errors import DetectorError
from .detector import Detector, YoloDetector, default_weights
from .signature import SIGNATURE_SIZE, signature, signature_distance
from .tracking import Candidate, Sighting, Tracker
from .types import MIN_AREA_RATIO, Detection, iou
from .wrappers import OpaqueDetector, TimedDetector, opaque_detector

__all__ = ["Candidate", "Detection", "Detector", "DetectorError", "MIN_AREA_RATIO", "OpaqueDetector", "SIGNATURE_SIZE",
           "Sighting", "TimedDetector", "Tracker", "YoloDetector", "default_weights", "iou", "opaque_detector",
           "signature", "signature_distance"]
