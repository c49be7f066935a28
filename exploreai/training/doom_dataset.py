"""Detector datasets of Doom maps, labelled from ViZDoom's label buffer.

Frames are what the tester's :class:`~exploreai.doom.app.DoomApp` shows (640x360 of square pixels
cut from a 640x480 render, eyes 41 units over the floor, level view), at poses drawn inside the
map's sectors: most turned towards one of its things from 1 to 12 m away, some anywhere. Each box
covers a thing's visible label pixels, named by the tester's category
(:data:`~exploreai.oracle.doom.TARGET_CATEGORIES`); remains and gore are not labelled.

Which maps: Freedoom's first game (``freedoom1``, E1M1-E4M9) only. Episodes 1-3 train, episode 4
validates; no map of ``freedoom2`` is ever rendered for training, so its MAP01-MAP03 (where the
engine is tuned and reported) are held out for the detector benchmark and MAP04 on stay untouched.
"""

from __future__ import annotations

import json
import math
import random
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from ..doom.app import UNITS_PER_M, DoomRef, _game, parse_ref, render_size, square_rows, yaw_to_doom
from ..errors import AppError
from ..oracle.doom import TARGET_CATEGORIES, category_of
from .dataset import MIN_AREA_RATIO, MIN_VISIBLE_PX, Box

__all__ = ["DOOM_CLASSES", "TRAIN_MAPS", "VAL_MAPS", "HELD_OUT_MAPS", "MapGeometry", "DoomFrames",
           "build_doom_dataset", "doom_held_out_frames", "DoomDatasetInfo"]

DOOM_CLASSES: tuple[str, ...] = TARGET_CATEGORIES
TRAIN_MAPS: tuple[str, ...] = tuple(f"freedoom1/E{e}M{m}" for e in (1, 2, 3) for m in range(1, 10))
VAL_MAPS: tuple[str, ...] = tuple(f"freedoom1/E4M{m}" for m in range(1, 10))
#: the detector benchmark's maps: never rendered for training (the engine's tuning maps)
HELD_OUT_MAPS: tuple[str, ...] = ("freedoom2/MAP01", "freedoom2/MAP02", "freedoom2/MAP03")

PLAYER_HEIGHT = 56.0  # map units: a sector lower than this cannot hold the player
CLEARANCE = 20.0  # map units from any blocking line (the player's radius is 16)
NEAR_M, FAR_M = 1.0, 12.0  # how far from the thing an aimed pose stands


class MapGeometry:
    """A map's sectors and lines (ViZDoom's ``state.sectors``), in map units: which sector a point
    lies in, and how far it is from the nearest blocking line."""

    def __init__(self, sectors) -> None:
        rows, owner = [], []
        self.floor, self.ceiling = [], []
        # a line with the same sector on both sides (a walk-over trigger, a decoration line) is
        # listed once, in that sector, and is no boundary: it would flip the parity of every point
        # to its left. One-sided walls are listed once too, but block.
        listed: dict[tuple, int] = {}
        for sector in sectors:
            for line in sector.lines:
                key = (line.x1, line.y1, line.x2, line.y2)
                listed[key] = listed.get(key, 0) + 1
        for k, sector in enumerate(sectors):
            self.floor.append(float(sector.floor_height))
            self.ceiling.append(float(sector.ceiling_height))
            for line in sector.lines:
                if not line.is_blocking and listed[(line.x1, line.y1, line.x2, line.y2)] == 1:
                    continue
                rows.append((line.x1, line.y1, line.x2, line.y2, float(line.is_blocking)))
                owner.append(k)
        if not rows:
            raise AppError("the map has no sectors (was set_sectors_info_enabled on?)")
        self.lines = np.asarray(rows, np.float64)
        self.owner = np.asarray(owner, np.intp)
        self.n = len(self.floor)
        blocking = self.lines[self.lines[:, 4] > 0]
        self.blocking = blocking if len(blocking) else self.lines
        self.bounds = (self.lines[:, [0, 2]].min(), self.lines[:, [1, 3]].min(),
                       self.lines[:, [0, 2]].max(), self.lines[:, [1, 3]].max())

    def sector_at(self, x: float, y: float) -> int:
        """The sector holding ``(x, y)`` (-1: none, the void): an odd number of its lines crossed by
        a ray towards +x. Of nested sectors, the innermost (the fewest lines)."""
        x1, y1, x2, y2 = self.lines[:, 0], self.lines[:, 1], self.lines[:, 2], self.lines[:, 3]
        straddles = (y1 > y) != (y2 > y)
        with np.errstate(divide="ignore", invalid="ignore"):
            xc = x1 + (y - y1) * (x2 - x1) / (y2 - y1)
        crosses = straddles & (xc > x)
        odd = np.flatnonzero(np.bincount(self.owner, weights=crosses, minlength=self.n) % 2 == 1)
        if not len(odd):
            return -1
        sizes = np.bincount(self.owner, minlength=self.n)
        return int(odd[np.argmin(sizes[odd])])

    def clearance(self, x: float, y: float) -> float:
        """Distance from ``(x, y)`` to the nearest blocking line, in map units."""
        a, b = self.blocking[:, 0:2], self.blocking[:, 2:4]
        ab = b - a
        p = np.array([x, y])
        t = np.clip(((p - a) * ab).sum(1) / np.maximum((ab * ab).sum(1), 1e-9), 0.0, 1.0)
        return float(np.hypot(*(a + t[:, None] * ab - p).T).min())

    def standable(self, x: float, y: float) -> bool:
        """Inside a sector tall enough for the player, and clear of its walls."""
        k = self.sector_at(x, y)
        return k >= 0 and self.ceiling[k] - self.floor[k] >= PLAYER_HEIGHT and self.clearance(x, y) >= CLEARANCE


@dataclass(frozen=True)
class LabelledFrame:
    rgb: np.ndarray
    boxes: list[Box]
    pose: tuple[float, float, float]  # x, z (metres), yaw (degrees)


class DoomFrames:
    """Labelled frames of one map at the tester's resolution: a game of its own, noclip and god mode
    (warping touches no item), the player warped to each pose."""

    def __init__(self, ref: str | DoomRef, width: int = 640, height: int = 360) -> None:
        self.ref = parse_ref(ref) if isinstance(ref, str) else ref
        self.width, self.height = width, height
        self.rows = square_rows(width, height)
        self.game = _game(self.ref, *render_size(width, height), False, True, sectors=True)
        self.game.new_episode()
        self.game.send_game_command("noclip")
        self.game.send_game_command("god")
        self.game.advance_action(8)
        state = self.game.get_state()
        self.geometry = MapGeometry(state.sectors)
        #: the things a tester documents, (category, x, y) in map units
        self.things = [(category_of(o.name), o.position_x, o.position_y) for o in state.objects
                       if category_of(o.name) in DOOM_CLASSES]

    def poses(self, rng: random.Random, n: int, aimed: float = 0.85, tries: int = 200) -> list[tuple[float, float, float]]:
        """``n`` standable poses (x, y in map units, Doom angle in degrees); ``aimed`` of them turned
        towards a thing (within 35° of it) from ``NEAR_M``-``FAR_M`` away, a category drawn first and
        then one of its things (so a map's few keys are seen as often as its many health bonuses)."""
        out: list[tuple[float, float, float]] = []
        g = self.geometry
        by_class: dict[str, list] = {}
        for t in self.things:
            by_class.setdefault(t[0], []).append(t)
        classes = sorted(by_class)
        for _ in range(n * tries):
            if len(out) >= n:
                break
            if classes and rng.random() < aimed:
                _, tx, ty = rng.choice(by_class[rng.choice(classes)])
                d = rng.uniform(NEAR_M, FAR_M) * UNITS_PER_M
                bearing = rng.uniform(0, 2 * math.pi)
                x, y = tx + d * math.cos(bearing), ty + d * math.sin(bearing)
                angle = math.degrees(math.atan2(ty - y, tx - x)) + rng.uniform(-35, 35)
            else:
                x0, y0, x1, y1 = g.bounds
                x, y, angle = rng.uniform(x0, x1), rng.uniform(y0, y1), rng.uniform(0, 360)
            if g.standable(x, y):
                out.append((x, y, angle % 360.0))
        if len(out) < n:
            raise AppError(f"{self.ref.app_id}: {len(out)} standable poses found in {n * tries} tries, {n} asked")
        return out

    def frame(self, x: float, y: float, angle: float, min_area_ratio: float = MIN_AREA_RATIO) -> LabelledFrame:
        game = self.game
        game.send_game_command(f"warp {x:.3f} {y:.3f}")
        game.advance_action(1)
        import vizdoom as vzd

        now = game.get_game_variable(vzd.GameVariable.ANGLE)
        game.make_action([0.0, 0.0, -((angle - now + 180.0) % 360.0 - 180.0), 0.0], 1)
        state = game.get_state()
        rgb = state.screen_buffer[self.rows]
        labels = state.labels_buffer[self.rows]
        from scipy import ndimage

        lut = np.zeros(256, np.int32)
        cats: dict[int, tuple[str, str]] = {}
        for i, label in enumerate(state.labels, start=1):
            cat = category_of(label.object_name)
            if cat in DOOM_CLASSES:
                lut[int(label.value)] = i
                cats[i] = (cat, f"{label.object_name}@{label.object_position_x:.0f},{label.object_position_y:.0f}")
        ids = lut[labels]
        counts = np.bincount(ids.ravel(), minlength=len(state.labels) + 1)
        h, w = ids.shape
        boxes = []
        for inst, sl in enumerate(ndimage.find_objects(ids), start=1):
            if sl is None or inst not in cats or counts[inst] < MIN_VISIBLE_PX:
                continue
            box = Box(cats[inst][0], cats[inst][1], sl[1].start, sl[0].start, sl[1].stop, sl[0].stop, int(counts[inst]))
            if box.area_ratio(w, h) >= min_area_ratio:
                boxes.append(box)
        return LabelledFrame(rgb, boxes, (x / UNITS_PER_M, y / UNITS_PER_M, (90.0 - angle) % 360.0))

    def close(self) -> None:
        game, self.game = self.game, None
        if game is not None:
            game.close()


@dataclass(frozen=True)
class DoomDatasetInfo:
    root: str
    images: dict[str, int]
    boxes: dict[str, int]
    per_class: dict[str, int]
    seed: int
    maps: dict[str, list[str]]
    frames_per_map: dict[str, int]


def _write(root: Path, split: str, name: str, frame: LabelledFrame) -> None:
    import cv2

    h, w = frame.rgb.shape[:2]
    cv2.imwrite(str(root / "images" / split / f"{name}.jpg"), frame.rgb[..., ::-1], [cv2.IMWRITE_JPEG_QUALITY, 92])
    lines = [f"{DOOM_CLASSES.index(b.category)} {(b.x0 + b.x1) / 2 / w:.6f} {(b.y0 + b.y1) / 2 / h:.6f} "
             f"{(b.x1 - b.x0) / w:.6f} {(b.y1 - b.y0) / h:.6f}" for b in frame.boxes]
    (root / "labels" / split / f"{name}.txt").write_text("\n".join(lines) + ("\n" if lines else ""))


def _map_key(ref: str) -> tuple[str, str]:
    """A map as a WAD and a map name, whatever the spelling (``doom:``, case, a version)."""
    r = parse_ref((ref[len("doom:"):] if ref.startswith("doom:") else ref).partition("@")[0])
    return (r.name.rpartition("/")[0].lower(), r.map)


def build_doom_dataset(out: str | Path, *, train_per_map: int = 80, val_per_map: int = 30, seed: int = 0,
                       train_maps=TRAIN_MAPS, val_maps=VAL_MAPS, progress=None) -> DoomDatasetInfo:
    """Render a YOLO dataset (``data.yaml``) of Doom frames into ``out``; splits are by map."""
    held = {_map_key(m) for m in HELD_OUT_MAPS}
    bad = [m for m in (*train_maps, *val_maps) if _map_key(m) in held]
    if bad:
        raise AppError(f"{', '.join(bad)}: held out for the detector benchmark, never rendered for training")
    both = sorted({_map_key(m) for m in train_maps} & {_map_key(m) for m in val_maps})
    if both:
        raise AppError(f"{', '.join('/'.join(k) for k in both)}: in both the training and the validation maps")
    root = Path(out)
    for split in ("train", "val"):
        (root / "images" / split).mkdir(parents=True, exist_ok=True)
        (root / "labels" / split).mkdir(parents=True, exist_ok=True)
    rng = random.Random(seed)
    counts, box_counts = {"train": 0, "val": 0}, {"train": 0, "val": 0}
    per_class = {c: 0 for c in DOOM_CLASSES}
    jobs = [("train", m, train_per_map) for m in train_maps] + [("val", m, val_per_map) for m in val_maps]
    total = sum(k for _, _, k in jobs)
    for split, ref, k in jobs:
        frames = DoomFrames(ref)
        try:
            for x, y, angle in frames.poses(rng, k):
                f = frames.frame(x, y, angle)
                _write(root, split, f"{split}_{counts[split]:05d}", f)
                counts[split] += 1
                box_counts[split] += len(f.boxes)
                for b in f.boxes:
                    per_class[b.category] += 1
                if progress is not None:
                    progress(sum(counts.values()), total)
        finally:
            frames.close()
    names = "\n".join(f"  {i}: {c}" for i, c in enumerate(DOOM_CLASSES))
    (root / "data.yaml").write_text(f"path: {root.resolve()}\ntrain: images/train\nval: images/val\nnames:\n{names}\n")
    info = DoomDatasetInfo(str(root), counts, box_counts, per_class, seed,
                           {"train": list(train_maps), "val": list(val_maps)},
                           {"train": train_per_map, "val": val_per_map})
    (root / "dataset.json").write_text(json.dumps(asdict(info), indent=2))
    return info


def doom_held_out_frames(per_map: int = 100, seed: int = 11, maps=HELD_OUT_MAPS) -> list[tuple[np.ndarray, list[Box]]]:
    """``(rgb, boxes)`` of maps the detector never trained on, ``per_map`` poses each: what
    benchmarks/detector.py --doom measures on."""
    rng = random.Random(seed)
    out = []
    for ref in maps:
        frames = DoomFrames(ref)
        try:
            out += [(f.rgb, f.boxes) for f in (frames.frame(*p) for p in frames.poses(rng, per_map))]
        finally:
            frames.close()
    return out
