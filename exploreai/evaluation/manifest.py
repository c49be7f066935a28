"""Frozen manifests: the objects a tester should observe and the views that should be reachable.

A manifest is the evaluation oracle, never an output of the system under test. It is drafted
from ground truth (:func:`draft_manifest`: visibility from walkable space, which orbit sides a
walker can reach), reviewed, then frozen with a checksum that scoring verifies
(``docs/manifest-format.md``).
"""

from __future__ import annotations

import hashlib
import json
import math
import os
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Collection

import numpy as np
import yaml

from ..errors import ManifestError
from ..sides import SIDE_OFFSET_DEG
from ..world.spec import SceneSpec, scene_sha256

__all__ = ["MANIFEST_FORMAT", "UNSIDED", "ManifestTarget", "Manifest", "load_manifest", "save_manifest", "freeze",
           "draft_manifest", "DraftConfig", "manifest_path", "manifests_dir", "scene_sha256", "ORBIT_GAPS_M"]

MANIFEST_FORMAT = "exploreai-manifest/1"
#: where a draft looks at a target from: these gaps (metres) beyond its half size, indoors and outdoors
ORBIT_GAPS_M = {"indoor": (0.6, 1.0, 1.5, 2.2), "outdoor": (1.5, 3.0, 5.0, 8.0)}

#: the one view of a target without sides (a sprite that faces every viewer): any confirmed view
UNSIDED = "any"


@dataclass(frozen=True)
class ManifestTarget:
    id: str
    category: str
    asset: str
    position: tuple[float, float, float]
    size: tuple[float, float, float]
    views: tuple[str, ...]  # reachable angles (E_m)
    required: int  # views that complete the target: 4 free-standing, 2 wall-adjacent, fewer if fewer reachable
    reason: str
    group: str | None = None
    yaw_deg: float | None = None  # the object's compass yaw: which way its front faces (views are scored by bearing)


@dataclass(frozen=True)
class Manifest:
    scene: str
    version: str
    targets: tuple[ManifestTarget, ...]
    excluded: tuple[dict, ...] = ()
    status: str = "draft"  # draft | frozen
    scene_sha256: str = ""
    tolerance_m: float = 0.75
    notes: str = ""
    checksum: str = ""
    source: str = "<memory>"

    @property
    def ref(self) -> str:
        return self.scene if self.version == "base" else f"{self.scene}@{self.version}"

    def content(self) -> dict:
        """Everything the checksum covers (all but ``checksum`` and ``source``)."""
        d = {"format": MANIFEST_FORMAT, "scene": self.scene, "version": self.version, "status": self.status,
             "scene_sha256": self.scene_sha256, "tolerance_m": self.tolerance_m, "notes": self.notes,
             "targets": [_target_dict(t) for t in self.targets], "excluded": [dict(e) for e in self.excluded]}
        return d


def _target_dict(t: ManifestTarget) -> dict:
    d = asdict(t)
    d["position"] = [round(float(v), 3) for v in t.position]
    d["size"] = [round(float(v), 3) for v in t.size]
    d["views"] = list(t.views)
    if d["group"] is None:
        del d["group"]
    if d["yaw_deg"] is None:
        del d["yaw_deg"]
    else:
        d["yaw_deg"] = round(float(t.yaw_deg), 1)
    return d


def _checksum(content: dict) -> str:
    blob = json.dumps(content, sort_keys=True, separators=(",", ":")).encode()
    return "sha256:" + hashlib.sha256(blob).hexdigest()


def freeze(manifest: Manifest, notes: str | None = None) -> Manifest:
    """Mark a reviewed draft frozen and stamp its checksum."""
    frozen = replace(manifest, status="frozen", notes=manifest.notes if notes is None else notes)
    return replace(frozen, checksum=_checksum(frozen.content()))


def save_manifest(manifest: Manifest, path: str | Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    data = manifest.content()
    data["checksum"] = manifest.checksum
    targets = data.pop("targets")
    excluded = data.pop("excluded")
    head = yaml.safe_dump(data, sort_keys=False, width=120)
    lines = [f"# Manifest of {manifest.ref}: {len(manifest.targets)} targets. Frozen manifests are verified by checksum;",
             "# edit only a draft, then `exploreai manifest freeze`.", head.rstrip(), "targets:"]
    for t in targets:
        lines.append("  - " + json.dumps(t))
    lines.append("excluded:" + ("" if excluded else " []"))
    for e in excluded:
        lines.append("  - " + json.dumps(e))
    path.write_text("\n".join(lines) + "\n")
    return path


def load_manifest(path: str | Path, verify: bool = True) -> Manifest:
    """Read a manifest; a frozen one must match its checksum."""
    path = Path(path)
    src = str(path)
    if not path.exists():
        raise ManifestError(src, "file", "does not exist")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}" if mark else "document"
        raise ManifestError(src, f"yaml ({where})", "invalid YAML") from None
    if not isinstance(data, dict):
        raise ManifestError(src, "<document>", "must be a mapping")
    if data.get("format") != MANIFEST_FORMAT:
        raise ManifestError(src, "format", f"must be {MANIFEST_FORMAT!r} (got {data.get('format')!r})")
    targets = []
    for i, t in enumerate(data.get("targets") or []):
        targets.append(_target(src, f"targets[{i}]", t))
    manifest = Manifest(scene=str(data.get("scene", "")), version=str(data.get("version", "base")),
                        targets=tuple(targets), excluded=tuple(data.get("excluded") or ()),
                        status=str(data.get("status", "draft")), scene_sha256=str(data.get("scene_sha256", "")),
                        tolerance_m=float(data.get("tolerance_m", 0.75)), notes=str(data.get("notes", "")),
                        checksum=str(data.get("checksum", "")), source=src)
    if verify and manifest.status == "frozen":
        expected = _checksum(manifest.content())
        if manifest.checksum != expected:
            raise ManifestError(src, "checksum", f"does not match the content ({manifest.checksum or 'none'} != "
                                                 f"{expected}): edited after freezing? re-review and re-freeze")
    return manifest


def _target(src: str, path: str, t) -> ManifestTarget:
    """One target, every field checked."""
    if not isinstance(t, dict):
        raise ManifestError(src, path, f"must be a mapping (got {t!r})")
    for key in ("id", "category", "position", "views", "required"):
        if key not in t:
            raise ManifestError(src, f"{path}.{key}", "is required")

    def vec(key: str, default=None) -> tuple[float, float, float]:
        v = t.get(key, default)
        if not isinstance(v, (list, tuple)) or len(v) != 3 or not all(
                isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
            raise ManifestError(src, f"{path}.{key}", f"must be 3 numbers (got {v!r})")
        return tuple(float(x) for x in v)

    views = t["views"]
    if views != [UNSIDED] and (not isinstance(views, list) or not views or len(set(views)) != len(views) or
                               not all(v in SIDE_OFFSET_DEG for v in views)):
        raise ManifestError(src, f"{path}.views", f"must be a list of distinct angles from "
                                                  f"{', '.join(SIDE_OFFSET_DEG)}, or [{UNSIDED!r}] for an object "
                                                  f"without sides (got {views!r})")
    required = t["required"]
    if isinstance(required, bool) or not isinstance(required, int) or not 1 <= required <= len(views):
        raise ManifestError(src, f"{path}.required", f"must be an integer 1..{len(views)} (got {required!r})")
    yaw = t.get("yaw_deg")
    if yaw is not None and (isinstance(yaw, bool) or not isinstance(yaw, (int, float)) or not 0 <= yaw < 360):
        raise ManifestError(src, f"{path}.yaw_deg", f"must be a compass heading in [0, 360) (got {yaw!r})")
    return ManifestTarget(id=str(t["id"]), category=str(t["category"]), asset=str(t.get("asset", "")),
                          position=vec("position"), size=vec("size", [0, 0, 0]), views=tuple(views),
                          required=required, reason=str(t.get("reason", "")), group=t.get("group"),
                          yaw_deg=None if yaw is None else float(yaw))


def manifests_dir() -> Path:
    """The frozen manifests (``manifests/`` of the repository, installed as the package
    ``exploreai.manifests``); ``EXPLOREAI_MANIFESTS`` points elsewhere."""
    env = os.environ.get("EXPLOREAI_MANIFESTS")
    if env:
        return Path(env)
    from importlib.resources import files

    return Path(str(files("exploreai.manifests")))


def manifest_path(scene: str, version: str = "base") -> Path:
    name = scene if version in ("", "base") else f"{scene}@{version}"
    return manifests_dir() / f"{name}.yaml"


# --- drafting from ground truth ------------------------------------------------------------------
def _connected_free(grid, spawn: tuple[float, float]) -> np.ndarray:
    """Free cells connected to the spawn cell."""
    import cv2

    free = (~grid.blocked).astype(np.uint8)
    r, c = grid.cell(*spawn)
    n, labels = cv2.connectedComponents(free, connectivity=4)
    return labels == labels[r, c]


@dataclass(frozen=True)
class DraftConfig:
    width: int = 160
    height: int = 90
    min_pixels: int = 12  # visible pixels at 160x90 for a view to count (~0.0008 of the frame)
    spread_deg: tuple[float, ...] = (0.0, -20.0, 20.0, -35.0, 35.0)
    min_share: float = 0.3  # of the best side's visible pixels


def draft_manifest(scene: str | SceneSpec, config: "DraftConfig | None" = None, *,
                   only: Collection[str] | None = None) -> Manifest:
    """Machine-assisted draft of a scene version's manifest, from the oracle.

    ``only`` drafts just those object ids (the same views a full draft gives them): what
    :mod:`~exploreai.evaluation.inject` uses to see which sides a change costs its neighbours."""
    from ..app.types import Pose
    from ..oracle.world import WorldOracle
    from ..training.dataset import DETECTOR_CLASSES
    from ..world.app import load_world

    cfg = config or DraftConfig()
    world = load_world(scene)
    spec = world.spec
    oracle = WorldOracle(world, cfg.width, cfg.height)
    reach = _connected_free(world.grid, spec.spawn[:2])
    outdoor = spec.environment == "outdoor"
    targets, excluded = [], []

    def walkable(x: float, z: float) -> bool:
        r, c = world.grid.cell(x, z)
        return 0 <= r < reach.shape[0] and 0 <= c < reach.shape[1] and bool(reach[r, c])

    for obj in oracle.objects():
        if obj.category not in DETECTOR_CLASSES or (only is not None and obj.id not in only):
            continue
        half = max(obj.size_m[0], obj.size_m[2]) / 2
        distances = tuple(half + d for d in ORBIT_GAPS_M[spec.environment])
        cy = obj.position[1] + obj.size_m[1] / 2
        best: dict[str, int] = {}
        for angle, offset in SIDE_OFFSET_DEG.items():
            best[angle] = 0
            for dist in distances:
                for spread in cfg.spread_deg:
                    bearing = math.radians(obj.yaw_deg + offset + spread)
                    x = obj.position[0] + dist * math.sin(bearing)
                    z = obj.position[2] + dist * math.cos(bearing)
                    if not walkable(x, z):
                        continue
                    yaw = math.degrees(math.atan2(obj.position[0] - x, obj.position[2] - z))
                    pitch = math.degrees(math.atan2(cy - spec.eye_height_m, dist))
                    ids = oracle.instance_ids(Pose(x, spec.eye_height_m, z, yaw, pitch))
                    best[angle] = max(best[angle], int((ids == obj.instance_id).sum()))
        # a side counts when it shows a fair share of the object (not a sliver through a doorway)
        floor = max(cfg.min_pixels, cfg.min_share * max(best.values()))
        views = [a for a in SIDE_OFFSET_DEG if best[a] >= floor]
        if not views:
            excluded.append({"id": obj.id, "category": obj.category,
                             "reason": "not visible from any reachable orbit position"})
            continue
        if len(views) == 4:
            required, reason = 4, "free-standing: all four sides reachable"
        else:
            required = min(2, len(views))
            blocked = [a for a in SIDE_OFFSET_DEG if a not in views]
            reason = f"wall-adjacent or hemmed in: {', '.join(blocked)} not reachable"
        targets.append(ManifestTarget(obj.id, obj.category, obj.variant, tuple(round(v, 3) for v in obj.position),
                                      tuple(round(v, 3) for v in obj.size_m), tuple(views), required, reason,
                                      obj.group, round(obj.yaw_deg % 360.0, 1)))
    return Manifest(scene=spec.name, version=spec.version, targets=tuple(targets), excluded=tuple(excluded),
                    status="draft", scene_sha256=scene_sha256(spec), tolerance_m=2.0 if outdoor else 0.75,
                    notes="drafted from the oracle: visibility from walkable space connected to the spawn, "
                          "orbit sides reachable at 0.6-2.2 m (indoor) / 1.5-8 m (outdoor) beyond the object's half size")
