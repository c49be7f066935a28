"""Randomised layouts of the asset library, for detector training and held-out evaluation.

``random_layout(seed)`` builds a valid :class:`~exploreai.world.spec.SceneSpec`: an indoor room
(tables with chairs, shelves of bottles against walls, a counter with stools and glasses,
sofas, beds, cabinets with a tv or lamp, frames on walls, ...) or an outdoor lot (vehicles,
trees, buildings, street furniture), with random materials, light and asset variants. The
same seed always gives the same layout, so dataset splits by seed are splits by layout.
"""

from __future__ import annotations

import math
import random

import numpy as np

from ..world.assets import ASSETS
from ..world.layout import Placement, _overlap, footprint, local_bounds
from ..world.spec import AreaSpec, ObjectSpec, OnSupport, SceneSpec, WallSpec

__all__ = ["random_layout", "Placer", "chair_beside", "finish", "indoor_room", "outdoor_lot", "GROUNDS", "WALLS"]

_FLOORS = ["floor_tiles", "floor_wood", "floor_dark", "carpet", "marble"]
WALLS = ["plaster", "plaster_blue", "plaster_green", "brick", "concrete"]
GROUNDS = ["grass", "asphalt", "sidewalk", "parking_lot", "concrete"]


class Placer:
    """Rejection sampling of non-overlapping footprints inside a rectangle; ``ids(prefix)`` names
    objects ``<prefix>_<n>`` with one counter per layout."""

    def __init__(self, rng: random.Random, bounds: tuple[float, float, float, float], margin: float) -> None:
        self.rng, self.bounds, self.margin = rng, bounds, margin
        self.rects: list = []
        self.objects: list[ObjectSpec] = []
        self.ids = _id_maker()

    def block(self, rect: tuple[float, float, float, float]) -> None:
        """Keep objects off a rectangle ``x0, z0, x1, z1`` (an inner wall, a doorway)."""
        x0, z0, x1, z1 = rect
        self.rects.append(np.array([[x0, z0], [x1, z0], [x1, z1], [x0, z1]], np.float64))

    def fits(self, category: str, variant: str, x: float, z: float, yaw: float, pad: float = 0.05) -> bool:
        pl = Placement("?", category, variant, x, 0.0, z, yaw, 0)
        rect = footprint(pl, -pad)
        x0, z0, x1, z1 = self.bounds
        m = self.margin
        if rect[:, 0].min() < x0 + m or rect[:, 0].max() > x1 - m or rect[:, 1].min() < z0 + m or \
                rect[:, 1].max() > z1 - m:
            return False
        return not any(_overlap(rect, other) for other in self.rects)

    def add(self, oid: str, category: str, variant: str, x: float, z: float, yaw: float, **kw) -> ObjectSpec:
        pl = Placement(oid, category, variant, x, 0.0, z, yaw, 0)
        self.rects.append(footprint(pl, -0.05))
        obj = ObjectSpec(oid, category, variant, (round(x, 3), round(z, 3)), round(yaw % 360, 1), **kw)
        self.objects.append(obj)
        return obj

    def on(self, oid: str, category: str, variant: str, support: ObjectSpec, level: int,
           offset: tuple[float, float], yaw: float = 0.0) -> None:
        self.objects.append(ObjectSpec(oid, category, variant, yaw_deg=yaw,
                                       on=OnSupport(support.id, level, (round(offset[0], 3), round(offset[1], 3)))))

    def try_place(self, oid: str, category: str, variant: str | None = None, tries: int = 40,
                  yaw: float | None = None, region=None, **kw) -> ObjectSpec | None:
        rng = self.rng
        variant = variant or rng.choice(list(ASSETS[category]))
        x0, z0, x1, z1 = region or self.bounds
        for _ in range(tries):
            x, z = rng.uniform(x0, x1), rng.uniform(z0, z1)
            y = rng.uniform(0, 360) if yaw is None else yaw
            if self.fits(category, variant, x, z, y):
                return self.add(oid, category, variant, x, z, y, **kw)
        return None

    def against_wall(self, oid: str, category: str, variant: str | None = None, tries: int = 30,
                     elevation: float = 0.0, blocking: bool = True, back_gap: float = 0.0) -> ObjectSpec | None:
        """Back against a random side of the bounds (walls have 0.075 m half thickness), or
        ``back_gap`` out from it."""
        rng = self.rng
        variant = variant or rng.choice(list(ASSETS[category]))
        lo, hi = local_bounds(category, variant)
        back = -float(lo[2])
        x0, z0, x1, z1 = self.bounds
        face = 0.075 + 0.02 + back_gap
        for _ in range(tries):
            side = rng.choice("NSEW")
            if side == "N":
                x, z, yaw = rng.uniform(x0 + 1, x1 - 1), z1 - face - back, 180.0
            elif side == "S":
                x, z, yaw = rng.uniform(x0 + 1, x1 - 1), z0 + face + back, 0.0
            elif side == "E":
                x, z, yaw = x1 - face - back, rng.uniform(z0 + 1, z1 - 1), 270.0
            else:
                x, z, yaw = x0 + face + back, rng.uniform(z0 + 1, z1 - 1), 90.0
            if not blocking:
                return self.add(oid, category, variant, x, z, yaw, elevation_m=elevation)
            saved = self.margin
            self.margin = 0.08  # clear of the perpendicular walls (0.075 m half thickness)
            ok = self.fits(category, variant, x, z, yaw, pad=0.0)
            self.margin = saved
            if ok:
                return self.add(oid, category, variant, x, z, yaw, elevation_m=elevation)
        return None


def chair_beside(p: Placer, nid, rng: random.Random, table: ObjectSpec, side: int, jitter_deg: float) -> None:
    """A chair at side ``side`` (0-3, quarter turns from its front) of ``table``, facing it, where it fits."""
    (tx, tz), base = table.position, table.yaw_deg
    a = math.radians(base + 90 * side)
    dist = rng.uniform(0.75, 0.95)
    cx, cz = tx + dist * math.sin(a), tz + dist * math.cos(a)
    yaw = (base + 90 * side + 180) % 360 + rng.uniform(-jitter_deg, jitter_deg)
    variant = "ladder" if rng.random() < 0.75 else "armchair"
    if p.fits("chair", variant, cx, cz, yaw, pad=0.0):
        p.add(nid("chair"), "chair", variant, cx, cz, yaw)


def _id_maker():
    """Object ids ``<prefix>_<n>`` with one counter per layout."""
    counter = iter(range(1, 1_000_000))
    return lambda prefix: f"{prefix}_{next(counter)}"


def indoor_room(rng: random.Random, seed: int, name: str = "random") -> SceneSpec:
    """A room: tables with chairs, shelves of bottles, a counter with stools and glasses, sofas,
    beds, cabinets with a tv or lamp, frames on the walls."""
    w, d = rng.uniform(6, 13), rng.uniform(5, 10)
    bounds = (0.0, 0.0, round(w, 2), round(d, 2))
    p = Placer(rng, bounds, margin=0.1)
    nid = _id_maker()

    for _ in range(rng.randint(0, 3)):  # shelves with bottles / books
        shelf = p.against_wall(nid("shelf"), "shelf")
        if shelf is not None and shelf.variant == "bottle_rack":
            for level in rng.sample([0, 1, 2, 3], rng.randint(1, 3)):
                for dx in (-0.55, -0.2, 0.2, 0.55):
                    if rng.random() < 0.7:
                        p.on(nid("bottle"), "bottle", rng.choice(["wine", "beer"]), shelf, level,
                             (dx + rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05)))
    if rng.random() < 0.4:  # a counter with glasses and stools
        counter = p.try_place(nid("counter"), "bar_counter", yaw=rng.choice([0, 90, 180, 270]))
        if counter is not None:
            for dx in (-1.2, -0.6, 0.0, 0.6, 1.2):
                if rng.random() < 0.5:
                    p.on(nid("glass"), "glass", rng.choice(["wine", "tumbler"]), counter, 0, (dx, 0.1))
                if rng.random() < 0.4:
                    p.on(nid("bottle"), "bottle", rng.choice(["wine", "beer"]), counter, 0, (dx + 0.2, -0.15))
    for _ in range(rng.randint(1, 4)):  # tables with chairs
        table = p.try_place(nid("table"), "table")
        if table is None:
            continue
        for k in range(4):
            if rng.random() < 0.75:
                chair_beside(p, nid, rng, table, k, 15.0)
        for _ in range(rng.randint(0, 2)):
            cat = rng.choice(["bottle", "glass"])
            p.on(nid(cat), cat, rng.choice(list(ASSETS[cat])), table, 0,
                 (rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)))
        if rng.random() < 0.15:
            p.on(nid("lamp"), "lamp", "desk", table, 0, (0.0, 0.0))
    for _ in range(rng.randint(0, 2)):
        cab = p.against_wall(nid("cabinet"), "cabinet")
        if cab is not None and cab.variant == "low" and rng.random() < 0.7:
            cat = rng.choice(["tv", "tv", "lamp", "plant"])
            variant = {"tv": rng.choice(["flat", "crt"]), "lamp": "desk", "plant": "potted"}[cat]
            p.on(nid(cat), cat, variant, cab, 0, (rng.uniform(-0.3, 0.3), 0.0))
    for cat in ("sofa", "bed", "lamp", "plant", "stool", "chair", "bench", "tv"):
        for _ in range(rng.randint(0, 2 if cat in ("stool", "chair", "plant") else 1)):
            if cat in ("sofa", "bed") and rng.random() < 0.6:
                p.against_wall(nid(cat), cat)
            else:
                variant = None if cat != "lamp" else "floor"
                p.try_place(nid(cat), cat, variant)
    for _ in range(rng.randint(0, 3)):
        p.against_wall(nid("frame"), "picture_frame", elevation=rng.uniform(1.0, 1.6), blocking=False)
    walls = (WallSpec(((0, 0), (bounds[2], 0), (bounds[2], bounds[3]), (0, bounds[3]), (0, 0)), rng.choice(WALLS),
                      3.2, 0.15),)
    areas = (AreaSpec("floor", bounds, rng.choice(_FLOORS)),)
    return finish(rng, seed, p, bounds, "indoor", areas, walls, name)


def outdoor_lot(rng: random.Random, seed: int, name: str = "random") -> SceneSpec:
    """An outdoor lot: vehicles, trees, buildings, street furniture, maybe a road."""
    w, d = rng.uniform(30, 50), rng.uniform(25, 40)
    bounds = (0.0, 0.0, round(w, 2), round(d, 2))
    p = Placer(rng, bounds, margin=1.0)
    nid = _id_maker()

    areas = []
    if rng.random() < 0.7:
        z = rng.uniform(8, d - 8)
        areas.append(AreaSpec("road", (0.0, round(z - 3, 2), bounds[2], round(z + 3, 2)), "road"))
        areas.append(AreaSpec("walk", (0.0, round(z + 3, 2), bounds[2], round(z + 5, 2)), "sidewalk"))
    counts = {"car": (1, 4), "truck": (0, 2), "bus": (0, 1), "tree": (1, 4), "building": (0, 2), "hydrant": (0, 2),
              "street_sign": (0, 2), "traffic_light": (0, 2), "traffic_cone": (0, 4), "bench": (0, 2)}
    for cat, (lo, hi) in counts.items():
        for _ in range(rng.randint(lo, hi)):
            p.try_place(nid(cat), cat)
    return finish(rng, seed, p, bounds, "outdoor", tuple(areas), (), name)


def finish(rng, seed, p: Placer, bounds, env, areas, walls, name: str = "random") -> SceneSpec:
    """The scene ``<name>-<seed>`` of what ``p`` placed: light, ground, and a spawn where the body fits."""
    from ..world.layout import occupancy

    sun = (rng.uniform(-0.8, 0.8), rng.uniform(0.5, 1.0), rng.uniform(-0.8, 0.8))
    spec = SceneSpec(name=f"{name}-{seed}", bounds=bounds, spawn=(0.0, 0.0, 0.0), objects=tuple(p.objects),
                     environment=env, areas=areas, walls=walls, ground=rng.choice(GROUNDS),
                     ceiling_m=round(rng.uniform(2.6, 3.4), 2), sun=sun, ambient=round(rng.uniform(0.25, 0.45), 3),
                     source=f"<random layout {seed}>")
    grid = occupancy(spec)
    # the spawn lies where the body can reach most of the place: in the largest free region, not a
    # pocket walled in by a bed and a table's chairs (room 80098's spawn stood in one holding 5 %
    # of the free floor, 13 of 140 rooms' and 2 of 140 garages' over seeds 80000-80139); a place
    # whose first free draw is in the largest region is drawn as before
    main = _largest_region(grid)
    for _ in range(500):
        x, z = rng.uniform(bounds[0], bounds[2]), rng.uniform(bounds[1], bounds[3])
        if grid.is_free(x, z) and main[grid.cell(x, z)]:
            break
    import dataclasses

    return dataclasses.replace(spec, spawn=(round(x, 3), round(z, 3), round(rng.uniform(0, 360), 1)))


def _largest_region(grid) -> np.ndarray:
    """The cells of the largest 8-connected region of free cells of an occupancy grid."""
    import cv2

    _, labels = cv2.connectedComponents((~grid.blocked).astype(np.uint8), connectivity=8)
    sizes = np.bincount(labels.ravel())
    sizes[0] = 0  # the blocked cells' label
    return labels == int(sizes.argmax())


def random_layout(seed: int) -> SceneSpec:
    """A random valid layout; ~60% indoor rooms, the rest outdoor lots."""
    rng = random.Random(seed)
    return indoor_room(rng, seed) if rng.random() < 0.6 else outdoor_lot(rng, seed)
