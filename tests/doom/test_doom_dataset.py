"""The Doom detector's dataset: poses inside the map's sectors, boxes from the label buffer, splits by
map with freedoom2 held out."""

import random
from types import SimpleNamespace

import numpy as np
import pytest

from exploreai.errors import AppError

vizdoom = pytest.importorskip("vizdoom")

from exploreai.training.doom_dataset import (DOOM_CLASSES, HELD_OUT_MAPS, TRAIN_MAPS, VAL_MAPS,  # noqa: E402
                                             DoomFrames, MapGeometry, build_doom_dataset)


def _square(x0, y0, x1, y1, blocking=True):
    pts = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
    return [SimpleNamespace(x1=a[0], y1=a[1], x2=b[0], y2=b[1], is_blocking=blocking)
            for a, b in zip(pts, pts[1:] + pts[:1])]


def test_a_point_lies_in_the_innermost_sector_that_holds_it():
    outer = SimpleNamespace(floor_height=0, ceiling_height=128, lines=_square(0, 0, 512, 512) + _square(200, 200, 300, 300, False))
    inner = SimpleNamespace(floor_height=0, ceiling_height=40, lines=_square(200, 200, 300, 300, False))
    # a walk-over line with the outer sector on both sides: listed once, no boundary
    outer.lines.append(SimpleNamespace(x1=50, y1=0, x2=50, y2=512, is_blocking=False))
    g = MapGeometry([outer, inner])
    assert g.sector_at(100, 100) == 0
    assert g.sector_at(250, 250) == 1
    assert g.sector_at(600, 100) == -1  # the void
    assert g.clearance(100, 100) == pytest.approx(100)
    assert g.standable(100, 100)
    assert not g.standable(250, 250)  # 40 units of headroom: the player is 56 tall
    assert not g.standable(10, 100)  # within the player's radius of a wall
    assert not g.standable(600, 100)


def test_frames_are_the_testers_and_boxes_cover_the_things_label_pixels():
    frames = DoomFrames(TRAIN_MAPS[0])
    try:
        poses = frames.poses(random.Random(0), 24)
        assert len(poses) == 24
        assert all(frames.geometry.standable(x, y) for x, y, _ in poses)
        shot = [frames.frame(*p) for p in poses]
    finally:
        frames.close()
    assert all(f.rgb.shape == (360, 640, 3) and f.rgb.dtype == np.uint8 for f in shot)
    boxes = [b for f in shot for b in f.boxes]
    assert len(boxes) >= 24  # most poses are turned towards a thing
    assert {b.category for b in boxes} <= set(DOOM_CLASSES)
    assert len({b.category for b in boxes}) >= 3
    for b in boxes:
        assert 0 <= b.x0 < b.x1 <= 640 and 0 <= b.y0 < b.y1 <= 360
        assert b.visible_px <= (b.x1 - b.x0) * (b.y1 - b.y0)
        assert b.area_ratio(640, 360) >= 0.0004
    # warping to 24 poses picked nothing up: the first frame again shows the same things
    again = DoomFrames(TRAIN_MAPS[0])
    try:
        assert again.frame(*poses[0]).boxes == shot[0].boxes
        for p in poses[1:]:
            again.frame(*p)
        assert again.frame(*poses[0]).boxes == shot[0].boxes
    finally:
        again.close()


def test_a_dataset_splits_by_map_and_never_renders_a_held_out_map(tmp_path):
    for spelt in ("freedoom2/MAP02", "doom:freedoom2/map02", "freedoom2/MAP02@changed"):
        with pytest.raises(AppError, match="held out"):
            build_doom_dataset(tmp_path / "bad", train_maps=("freedoom1/E1M2", spelt))
    with pytest.raises(AppError, match="both the training and the validation"):
        build_doom_dataset(tmp_path / "bad", train_maps=("freedoom1/E1M2",), val_maps=("freedoom1/e1m2",))
    assert not set(HELD_OUT_MAPS) & (set(TRAIN_MAPS) | set(VAL_MAPS))
    assert not set(TRAIN_MAPS) & set(VAL_MAPS)
    info = build_doom_dataset(tmp_path / "ds", train_per_map=6, val_per_map=4, train_maps=TRAIN_MAPS[:2],
                              val_maps=VAL_MAPS[:1])
    assert info.images == {"train": 12, "val": 4}
    labels = sorted((tmp_path / "ds" / "labels" / "train").glob("*.txt"))
    assert len(labels) == 12 and len(list((tmp_path / "ds" / "images" / "val").glob("*.jpg"))) == 4
    rows = [line.split() for f in labels for line in f.read_text().splitlines()]
    assert len(rows) == info.boxes["train"] > 0
    assert all(0 <= int(r[0]) < len(DOOM_CLASSES) and all(0 < float(v) <= 1 for v in r[1:]) for r in rows)
    assert "names:\n  0: health" in (tmp_path / "ds" / "data.yaml").read_text()

