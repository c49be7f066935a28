"""The Exploration Knowledge Base: records, the RDF graph, the run folder, queries."""

from .artifact import EKB, load
from .graph import KnowledgeBase
from .queries import PRESETS
from .records import (ANGLES, CoveragePoint, DetectionRec, ExpectedViews, Failure, FrameRec, ModelCall,
                      NavigationPath, ObjectTrace, Recovery, RunInfo, Scan, SelectedTarget, Skip, View, Waypoint)
from .store import RunWriter
from .vocab import EKB as EKB_NS

__all__ = [
    "ANGLES", "EKB", "EKB_NS", "PRESETS", "CoveragePoint", "DetectionRec", "ExpectedViews", "Failure", "FrameRec",
    "KnowledgeBase", "ModelCall", "NavigationPath", "ObjectTrace", "Recovery", "RunInfo", "RunWriter", "Scan",
    "SelectedTarget", "Skip", "View", "Waypoint", "load",
]
