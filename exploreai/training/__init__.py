"""Detector training: randomised layouts, oracle-labelled datasets, ultralytics training.

This is the only perception-side code allowed to use the oracle (ground truth labels).
"""

from .dataset import DETECTOR_CLASSES, MIN_AREA_RATIO, build_dataset, frame_boxes
from .layouts import random_layout

__all__ = ["DETECTOR_CLASSES", "MIN_AREA_RATIO", "build_dataset", "frame_boxes", "random_layout"]
