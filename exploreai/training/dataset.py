"""Detector datasets in YOLO format, labelled from the oracle's per-pixel instance ids.

Frames come from walkable poses in the six built-in scenes (training split only) and in
randomised layouts (:mod:`.layouts`); the validation split uses layouts never trained on.
Boxes cover an object's *visible* pixels, so occlusion is handled; boxes under the paper's
minimum area ratio (0.0004 of the frame) are dropped.
"""

from __future__ import annotations

import json
import math
import random
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from ..app.types import Pose
from ..errors import SceneSpecError
from ..oracle.world import WorldOracle
from ..world.app import World, load_world
from ..world.assets import CATEGORIES
from ..world.loader import builtin_scenes
from .layouts import random_layout
from .places import KINDS, random_place

__all__ = ["DETECTOR_CLASSES", "MIN_AREA_RATIO", "Box", "frame_boxes", "sample_poses", "DatasetInfo",
           "build_dataset", "VAL_SEED_OFFSET"]

#: Categories the shipped detector knows (barriers are obstacles, not targets).
DETECTOR_CLASSES: tuple[str, ...] = tuple(c for c in CATEGORIES if c != "barrier")
MIN_AREA_RATIO = 0.0004  # the paper's YOLO minimum box area ratio
MIN_VISIBLE_PX = 20
VAL_SEED_OFFSET = 1_000_000  # validation layouts use seeds from here on, never seen in training


@dataclass(frozen=True)
class Box:
    """A labelled box in pixels (``x1``/``y1`` exclusive) with its visible pixel count."""

    category: str
    object_id: str
    x0: int
    y0: int
    x1: int
    y1: int
    visible_px: int

    def area_ratio(self, width: int, height: int) -> float:
        return (self.x1 - self.x0) * (self.y1 - self.y0) / (width * height)


def frame_boxes(instance_ids: np.ndarray, oracle: WorldOracle, min_area_ratio: float = MIN_AREA_RATIO,
                classes=DETECTOR_CLASSES) -> list[Box]:
    """Boxes of the visible pixels of each detectable object (one of ``classes``) in an instance-id image."""
    from scipy import ndimage

    h, w = instance_ids.shape
    by_instance = {o.instance_id: o for o in oracle.objects()}
    counts = np.bincount(instance_ids.ravel())
    boxes = []
    for inst, sl in enumerate(ndimage.find_objects(instance_ids), start=1):
        obj = by_instance.get(inst)
        if sl is None or obj is None or obj.category not in classes or counts[inst] < MIN_VISIBLE_PX:
            continue
        box = Box(obj.category, obj.id, sl[1].start, sl[0].start, sl[1].stop, sl[0].stop, int(counts[inst]))
        if box.area_ratio(w, h) >= min_area_ratio:
            boxes.append(box)
    return boxes


def sample_poses(world: World, rng: random.Random, n: int, aimed: float = 0.8) -> list[Pose]:
    """Walkable poses: most aimed at a random object from a random side, some fully random."""
    spec = world.spec
    objects = WorldOracle(world).objects()
    outdoor = spec.environment == "outdoor"
    x0, z0, x1, z1 = spec.bounds
    poses: list[Pose] = []
    while len(poses) < n:
        eye = rng.uniform(1.2, 1.9)
        if objects and rng.random() < aimed:
            obj = rng.choice(objects)
            ox, oy, oz = obj.position
            dist = rng.uniform(2.0, 28.0) if outdoor else rng.uniform(0.8, 7.0)
            bearing = rng.uniform(0, 2 * math.pi)
            x, z = ox + dist * math.sin(bearing), oz + dist * math.cos(bearing)
            if not world.grid.is_free(x, z):
                continue
            yaw = math.degrees(math.atan2(ox - x, oz - z)) + rng.uniform(-30, 30)
            centre_y = oy + obj.size_m[1] / 2
            pitch = math.degrees(math.atan2(centre_y - eye, dist)) + rng.uniform(-10, 10)
        else:
            x, z = rng.uniform(x0, x1), rng.uniform(z0, z1)
            if not world.grid.is_free(x, z):
                continue
            yaw, pitch = rng.uniform(0, 360), rng.uniform(-25, 10)
        poses.append(Pose(x, eye, z, yaw % 360, max(-45.0, min(30.0, pitch))))
    return poses


@dataclass(frozen=True)
class DatasetInfo:
    root: str
    images: dict[str, int]
    boxes: dict[str, int]
    per_class: dict[str, int]
    seed: int
    width: int
    height: int
    frames_per_layout: int
    builtin_share: float
    layouts: dict[str, list[str]]  # scene / layout names per split
    places_share: float = 0.0  # share of the randomised layouts drawn from the wider generator of places


#: held-out seeds: never used by `detector dataset` (train from 0, validation from 1,000,000) nor,
#: for the wider generator's places, by the generalisation benchmark (from 70,000)
HELD_OUT_SEEDS = {"layouts": 5_000_000, "places": 6_000_000}


def held_out_frames(n: int, per_layout: int = 8, seed: int = 11, places: bool = False) -> list:
    """``n`` oracle-labelled frames of held-out layouts (or places), ``per_layout`` sampled poses in
    each in turn: ``(rgb, boxes)`` pairs, the frames benchmarks/detector.py and its test measure on."""
    rng = random.Random(seed)
    frames, layout = [], HELD_OUT_SEEDS["places" if places else "layouts"]
    while len(frames) < n:
        world = load_world(random_place(layout, KINDS[layout % len(KINDS)]) if places else random_layout(layout))
        oracle = WorldOracle(world)
        for pose in sample_poses(world, rng, min(per_layout, n - len(frames))):
            res = oracle.frame(pose)
            frames.append((res.rgb, frame_boxes(res.instance_ids, oracle)))
        layout += 1
    return frames


def _write_split_frame(root: Path, split: str, name: str, rgb: np.ndarray, boxes: list[Box], w: int, h: int) -> None:
    import cv2

    cv2.imwrite(str(root / "images" / split / f"{name}.jpg"), rgb[..., ::-1], [cv2.IMWRITE_JPEG_QUALITY, 92])
    lines = []
    for b in boxes:
        cls = DETECTOR_CLASSES.index(b.category)
        cx, cy = (b.x0 + b.x1) / 2 / w, (b.y0 + b.y1) / 2 / h
        lines.append(f"{cls} {cx:.6f} {cy:.6f} {(b.x1 - b.x0) / w:.6f} {(b.y1 - b.y0) / h:.6f}")
    (root / "labels" / split / f"{name}.txt").write_text("\n".join(lines) + ("\n" if lines else ""))


#: a dataset's places are drawn from seeds 3,000,000 + its layout seeds (train below 4,000,000,
#: validation above): never the generalisation benchmark's (70,000 on) nor the detector
#: benchmark's held-out places (6,000,000 on)
PLACES_SEED_OFFSET = 3_000_000


def build_dataset(out: str | Path, images: int, *, seed: int = 0, val_fraction: float = 0.15,
                  width: int = 640, height: int = 360, frames_per_layout: int = 8,
                  builtin_share: float = 0.3, places_share: float = 0.0, progress=None) -> DatasetInfo:
    """Render ``images`` labelled frames into ``out`` (YOLO layout with ``data.yaml``).

    The frames not from the built-in scenes come from randomised layouts; ``places_share`` of
    those layouts are drawn from the wider generator of places instead (rooms, cafés, offices,
    garages, lots, plazas, streets, in turn: :mod:`exploreai.training.places`). Splits are by layout."""
    root = Path(out)
    for split in ("train", "val"):
        (root / "images" / split).mkdir(parents=True, exist_ok=True)
        (root / "labels" / split).mkdir(parents=True, exist_ok=True)
    rng = random.Random(seed)
    n_val = max(1, int(round(images * val_fraction)))
    n_train = images - n_val
    n_builtin = int(n_train * builtin_share)
    jobs: list[tuple[str, World, int]] = []  # (split, world, frames)
    scenes = builtin_scenes()
    per_scene = [n_builtin // len(scenes) + (i < n_builtin % len(scenes)) for i in range(len(scenes))]
    for name, k in zip(scenes, per_scene):
        if k:
            jobs.append(("train", load_world(name), k))
    for split, count, offset in (("train", n_train - n_builtin, 0), ("val", n_val, VAL_SEED_OFFSET)):
        layout = seed * 10_000 + offset
        drawn = 0
        while count > 0:
            k = min(frames_per_layout, count)
            # every 1/places_share-th layout a place of the wider generator, the kinds in turn
            place = places_share > 0 and int((drawn + 1) * places_share) > int(drawn * places_share)
            try:
                world = load_world(random_place(PLACES_SEED_OFFSET + layout, KINDS[drawn % len(KINDS)]) if place
                                   else random_layout(layout))
            except SceneSpecError:  # a rare unlucky draw; the next seed is another layout
                layout += 1
                continue
            jobs.append((split, world, k))
            layout += 1
            drawn += 1
            count -= k
    counts = {"train": 0, "val": 0}
    box_counts = {"train": 0, "val": 0}
    per_class = {c: 0 for c in DETECTOR_CLASSES}
    for split, world, k in jobs:
        oracle = WorldOracle(world, width, height)
        for pose in sample_poses(world, rng, k):
            res = oracle.frame(pose)
            boxes = frame_boxes(res.instance_ids, oracle)
            name = f"{split}_{counts[split]:05d}"
            _write_split_frame(root, split, name, res.rgb, boxes, width, height)
            counts[split] += 1
            box_counts[split] += len(boxes)
            for b in boxes:
                per_class[b.category] += 1
            if progress is not None:
                progress(sum(counts.values()), images)
    names = "\n".join(f"  {i}: {c}" for i, c in enumerate(DETECTOR_CLASSES))
    (root / "data.yaml").write_text(f"path: {root.resolve()}\ntrain: images/train\nval: images/val\nnames:\n{names}\n")
    layouts = {split: sorted({w.spec.name for s, w, _ in jobs if s == split}) for split in ("train", "val")}
    info = DatasetInfo(str(root), counts, box_counts, per_class, seed, width, height, frames_per_layout, builtin_share,
                       layouts, places_share)
    (root / "dataset.json").write_text(json.dumps(asdict(info), indent=2))
    return info
