"""Dataset generation: layouts by seed, oracle labels, YOLO files, the layout split."""

import numpy as np
import pytest

from exploreai.app import Pose
from exploreai.oracle import WorldOracle
from exploreai.training import DETECTOR_CLASSES, build_dataset, frame_boxes, random_layout
from exploreai.world.app import load_world


def test_random_layouts_are_valid_and_reproducible():
    specs = [random_layout(s) for s in range(12)]
    for spec in specs:
        load_world(spec)  # validates: no overlaps, inside walls, walkable spawn
    assert random_layout(5) == random_layout(5)
    assert random_layout(5) != random_layout(6)
    assert {s.environment for s in specs} == {"indoor", "outdoor"}


def test_boxes_cover_visible_pixels_only(bar_world):
    oracle = WorldOracle(bar_world, 320, 180)
    ids = oracle.instance_ids(Pose(7.0, 1.2, 5.6, 0.0, -15.0))
    boxes = frame_boxes(ids, oracle)
    assert boxes and all(b.category in DETECTOR_CLASSES for b in boxes)
    for b in boxes:
        inst = next(o.instance_id for o in oracle.objects() if o.id == b.object_id)
        ys, xs = np.nonzero(ids == inst)
        assert (b.x0, b.y0, b.x1, b.y1) == (xs.min(), ys.min(), xs.max() + 1, ys.max() + 1)
        assert b.area_ratio(320, 180) >= 0.0004


def test_build_dataset_writes_yolo_files(tmp_path):
    info = build_dataset(tmp_path / "ds", 14, seed=3, frames_per_layout=4, builtin_share=0.5)
    assert info.images == {"train": 12, "val": 2}
    root = tmp_path / "ds"
    assert "names:" in (root / "data.yaml").read_text()
    labels = sorted((root / "labels" / "train").glob("*.txt"))
    assert len(labels) == 12 and len(list((root / "images" / "train").glob("*.jpg"))) == 12
    rows = [line.split() for f in labels for line in f.read_text().splitlines()]
    assert rows
    for cls, *xywh in rows:
        assert 0 <= int(cls) < len(DETECTOR_CLASSES)
        assert all(0.0 <= float(v) <= 1.0 for v in xywh)
    assert sum(info.boxes.values()) == len(rows) + sum(
        len(f.read_text().splitlines()) for f in (root / "labels" / "val").glob("*.txt"))
    # split by layout: validation frames come from layouts never used for training
    assert info.layouts["val"] and not set(info.layouts["val"]) & set(info.layouts["train"])
    # half of the 12 training frames: one from each built-in scene; the rest from layouts from
    # seed 3 * 10,000, the validation frames from layouts from 1,000,000 + 3 * 10,000
    assert info.layouts == {"train": ["bar", "cabin", "city", "living-room", "parking", "random-30000",
                                      "random-30001", "road"], "val": ["random-1030000"]}




def test_a_dataset_can_draw_its_layouts_from_the_wider_generator_of_places(tmp_path):
    info = build_dataset(tmp_path / "ds", 12, seed=3, frames_per_layout=2, builtin_share=0.0, places_share=0.5,
                         width=320, height=180)
    names = info.layouts["train"] + info.layouts["val"]
    places = [n for n in names if not n.startswith("random-")]
    assert places and len(places) < len(names)  # half the layouts are places, the rest random layouts
    assert {n.split("-")[0] for n in places} <= {"room", "cafe", "office", "garage", "lot", "plaza", "street"}
    # a dataset's places come from their own seeds: never the generalisation benchmark's (70,000 on)
    assert all(int(n.rsplit("-", 1)[1]) >= 3_000_000 for n in places)
    assert not set(info.layouts["val"]) & set(info.layouts["train"]) and info.places_share == 0.5
