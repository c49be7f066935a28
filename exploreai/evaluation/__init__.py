"""Evaluation: frozen manifests (drafted from ground truth) and completeness scoring."""

from .manifest import Manifest, ManifestTarget, draft_manifest, freeze, load_manifest, manifest_path, save_manifest
from .score import Score, score

__all__ = ["Manifest", "ManifestTarget", "Score", "draft_manifest", "freeze", "load_manifest", "manifest_path",
           "save_manifest", "score"]
