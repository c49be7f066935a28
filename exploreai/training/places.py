"""A wider generator of places: rooms, cafés, offices, garages, lots, plazas and streets.

``random_place(seed, kind)`` builds a valid :class:`~exploreai.world.spec.SceneSpec` of one
kind, with random size, materials, light and asset variants, and 10 to 60 targets. Each kind
has what makes the six built-in scenes' tuning fail elsewhere: stools in a row at a counter,
cars parked close together in a confined garage, two rooms joined by a door, floor lamps and
plants outdoors, a bus on a plaza. The same seed always gives the same place. The
generalisation benchmark (``benchmarks/generalise.py``) draws its places here, on seeds the
engine was never tuned on (``docs/exploration.md`` lists the ones used in tuning).
"""

from __future__ import annotations

import math
import random

from ..world.spec import AreaSpec, Door, ObjectSpec, SceneSpec, WallSpec
from .layouts import WALLS, Placer, chair_beside, finish, indoor_room, outdoor_lot

__all__ = ["KINDS", "random_place", "targets_of"]

_FLOORS = ["floor_tiles", "floor_wood", "floor_dark", "carpet", "marble", "concrete"]
#: categories counted as targets (what the detector knows; a barrier is scenery)
_NOT_TARGETS = {"barrier"}


def targets_of(spec: SceneSpec) -> int:
    return sum(o.category not in _NOT_TARGETS for o in spec.objects)


def _axes(yaw_deg: float) -> tuple[tuple[float, float], tuple[float, float]]:
    """An object's front and right as ground directions (x, z)."""
    a = math.radians(yaw_deg)
    return (math.sin(a), math.cos(a)), (math.cos(a), -math.sin(a))


def _room_walls(rng: random.Random, bounds, height: float, doors=()) -> WallSpec:
    x0, z0, x1, z1 = bounds
    return WallSpec(((x0, z0), (x1, z0), (x1, z1), (x0, z1), (x0, z0)), rng.choice(WALLS), height, 0.15, tuple(doors))


def _table_set(p: Placer, nid, rng: random.Random, chairs: tuple[int, int] = (2, 4), region=None) -> None:
    table = p.try_place(nid("table"), "table", yaw=rng.choice([0.0, 90.0, rng.uniform(0, 360)]), region=region)
    if table is None:
        return
    for k in rng.sample(range(4), rng.randint(*chairs)):
        chair_beside(p, nid, rng, table, k, 12.0)
    for _ in range(rng.randint(0, 2)):
        cat = rng.choice(["bottle", "glass", "lamp"])
        variant = "desk" if cat == "lamp" else rng.choice(["wine", "beer"] if cat == "bottle" else ["wine", "tumbler"])
        p.on(nid(cat), cat, variant, table, 0, (rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)))


def _cafe(rng: random.Random, seed: int) -> SceneSpec:
    w, d = rng.uniform(10, 16), rng.uniform(8, 12)
    bounds = (0.0, 0.0, round(w, 2), round(d, 2))
    p = Placer(rng, bounds, margin=0.1)
    nid = p.ids
    counter = p.against_wall(nid("counter"), "bar_counter", "straight", back_gap=rng.uniform(1.0, 1.4))
    if counter is not None:  # a row of stools along its front, glasses and bottles on it
        (cx, cz), (fwd, right) = counter.position, _axes(counter.yaw_deg)
        gap = rng.uniform(0.55, 0.75)
        n = rng.randint(4, 6)
        for i in range(n):
            along = (i - (n - 1) / 2) * gap
            sx, sz = cx + fwd[0] * 0.78 + right[0] * along, cz + fwd[1] * 0.78 + right[1] * along
            variant = rng.choice(["round", "square"])
            if p.fits("stool", variant, sx, sz, counter.yaw_deg, pad=0.0):
                p.add(nid("stool"), "stool", variant, sx, sz, counter.yaw_deg + rng.uniform(-10, 10))
        for dx in (-1.2, -0.6, 0.0, 0.6, 1.2):
            if rng.random() < 0.45:
                p.on(nid("glass"), "glass", rng.choice(["wine", "tumbler"]), counter, 0, (dx, 0.1))
            elif rng.random() < 0.3:
                p.on(nid("bottle"), "bottle", rng.choice(["wine", "beer"]), counter, 0, (dx + 0.15, -0.15))
    for _ in range(rng.randint(3, 6)):
        _table_set(p, nid, rng)
    for cat, (lo, hi) in {"lamp": (1, 3), "plant": (1, 3), "stool": (0, 2), "sofa": (0, 1)}.items():
        for _ in range(rng.randint(lo, hi)):
            p.try_place(nid(cat), cat, "floor" if cat == "lamp" else None)
    for _ in range(rng.randint(0, 3)):
        p.against_wall(nid("frame"), "picture_frame", elevation=rng.uniform(1.1, 1.6), blocking=False)
    walls = (_room_walls(rng, bounds, round(rng.uniform(2.8, 3.4), 2)),)
    return finish(rng, seed, p, bounds, "indoor", (AreaSpec("floor", bounds, rng.choice(_FLOORS)),), walls, "cafe")


def _office(rng: random.Random, seed: int) -> SceneSpec:
    w, d = rng.uniform(11, 15), rng.uniform(8, 11)
    bounds = (0.0, 0.0, round(w, 2), round(d, 2))
    split = round(rng.uniform(0.4, 0.6) * w, 2)  # an inner wall from south to north, with a door
    door_at = round(rng.uniform(1.5, d - 1.5), 2)
    p = Placer(rng, bounds, margin=0.1)
    nid = p.ids
    p.block((split - 0.1, 0.0, split + 0.1, door_at - 0.55))
    p.block((split - 0.1, door_at + 0.55, split + 0.1, d))
    p.block((split - 0.6, door_at - 0.6, split + 0.6, door_at + 0.6))  # keep the doorway clear
    for region in ((0.0, 0.0, split, d), (split, 0.0, w, d)):
        for _ in range(rng.randint(2, 4)):  # desks with a chair (and a lamp)
            _table_set(p, nid, rng, chairs=(1, 2), region=region)
    for cat, (lo, hi) in {"cabinet": (1, 3), "shelf": (1, 3), "sofa": (0, 1)}.items():
        for _ in range(rng.randint(lo, hi)):
            item = p.against_wall(nid(cat), cat)
            if item is not None and cat == "cabinet" and item.variant == "low" and rng.random() < 0.6:
                extra = rng.choice(["tv", "lamp", "plant"])
                variant = {"tv": rng.choice(["flat", "crt"]), "lamp": "desk", "plant": "potted"}[extra]
                p.on(nid(extra), extra, variant, item, 0, (rng.uniform(-0.3, 0.3), 0.0))
    for cat, (lo, hi) in {"plant": (1, 3), "lamp": (0, 2)}.items():
        for _ in range(rng.randint(lo, hi)):
            p.try_place(nid(cat), cat, "floor" if cat == "lamp" else None)
    for _ in range(rng.randint(1, 3)):
        p.against_wall(nid("frame"), "picture_frame", elevation=rng.uniform(1.1, 1.6), blocking=False)
    height = round(rng.uniform(2.7, 3.2), 2)
    material = rng.choice(WALLS)
    walls = (_room_walls(rng, bounds, height),
             WallSpec(((split, 0.0), (split, d)), material, height, 0.15, (Door(door_at, 1.1, 2.1),)))
    areas = (AreaSpec("west", (0.0, 0.0, split, d), rng.choice(_FLOORS)),
             AreaSpec("east", (split, 0.0, w, d), rng.choice(_FLOORS)))
    return finish(rng, seed, p, bounds, "indoor", areas, walls, "office")


def _vehicles_in_a_row(p: Placer, nid, rng: random.Random, start: tuple[float, float], step: tuple[float, float],
                       yaw: float, count: int, categories=("car", "car", "car", "truck")) -> None:
    """Vehicles side by side (a car park's bays, a kerb): each ``step`` along from the last."""
    x, z = start
    for _ in range(count):
        cat = rng.choice(categories)
        variant = rng.choice(["sedan", "hatchback"] if cat == "car" else ["pickup", "box"])
        if p.fits(cat, variant, x, z, yaw, pad=0.0):
            p.add(nid(cat), cat, variant, x, z, yaw + rng.uniform(-4, 4))
        x, z = x + step[0] * rng.uniform(0.95, 1.15), z + step[1] * rng.uniform(0.95, 1.15)


def _garage(rng: random.Random, seed: int) -> SceneSpec:
    w, d = rng.uniform(14, 20), rng.uniform(11, 15)
    bounds = (0.0, 0.0, round(w, 2), round(d, 2))
    p = Placer(rng, bounds, margin=0.15)
    nid = p.ids
    bay = rng.uniform(2.6, 3.2)  # cars 1.8 m wide: 0.8-1.4 m between them
    for z, yaw in ((0.4 + 2.7, 0.0), (d - 0.4 - 2.7, 180.0)):
        if rng.random() < 0.85:
            n = int((w - 3.0) // bay)
            _vehicles_in_a_row(p, nid, rng, (1.6 + rng.uniform(0, 0.5), z), (bay, 0.0), yaw, rng.randint(2, max(2, n)))
    for cat, (lo, hi) in {"traffic_cone": (2, 6), "barrier": (0, 2)}.items():
        for _ in range(rng.randint(lo, hi)):
            p.try_place(nid(cat), cat)
    for cat, (lo, hi) in {"shelf": (1, 2), "cabinet": (0, 2)}.items():
        for _ in range(rng.randint(lo, hi)):
            p.against_wall(nid(cat), cat)
    walls = (_room_walls(rng, bounds, round(rng.uniform(3.0, 3.8), 2)),)
    return finish(rng, seed, p, bounds, "indoor", (AreaSpec("floor", bounds, rng.choice(["concrete", "asphalt",
                                                                                          "parking_lot"])),),
                  walls, "garage")


def _plaza(rng: random.Random, seed: int) -> SceneSpec:
    w, d = rng.uniform(24, 36), rng.uniform(20, 30)
    bounds = (0.0, 0.0, round(w, 2), round(d, 2))
    p = Placer(rng, bounds, margin=0.8)
    nid = p.ids
    counts = {"bench": (2, 4), "tree": (2, 5), "lamp": (3, 6), "plant": (2, 5), "hydrant": (1, 2), "bus": (0, 1),
              "traffic_light": (1, 2), "street_sign": (0, 2), "traffic_cone": (0, 2)}
    for cat, (lo, hi) in counts.items():
        for _ in range(rng.randint(lo, hi)):
            p.try_place(nid(cat), cat, "floor" if cat == "lamp" else None)
    walls = (_room_walls(rng, bounds, round(rng.uniform(2.0, 3.5), 2)),)  # plain walls round the square
    areas = (AreaSpec("paving", bounds, rng.choice(["sidewalk", "concrete", "marble"])),)
    return finish(rng, seed, p, bounds, "outdoor", areas, walls, "plaza")


def _street(rng: random.Random, seed: int) -> SceneSpec:
    w, d = rng.uniform(40, 55), rng.uniform(22, 30)
    bounds = (0.0, 0.0, round(w, 2), round(d, 2))
    p = Placer(rng, bounds, margin=1.0)
    nid = p.ids
    road = rng.uniform(9, d - 9)  # the road's centre line, along x
    kerb = road - 3.0 - 1.1  # cars parked along the south kerb, nose east
    _vehicles_in_a_row(p, nid, rng, (rng.uniform(3, 8), kerb), (rng.uniform(5.2, 6.5), 0.0), 90.0,
                       rng.randint(3, 6), categories=("car", "car", "car", "truck"))
    if rng.random() < 0.5:
        p.try_place(nid("bus"), "bus", yaw=rng.choice([90.0, 270.0]), region=(5.0, road - 1.0, w - 5.0, road + 1.0))
    for cat, (lo, hi) in {"building": (2, 3), "tree": (2, 5), "traffic_light": (1, 2), "street_sign": (1, 3),
                          "hydrant": (1, 2), "bench": (0, 2), "plant": (0, 2), "lamp": (0, 3)}.items():
        for _ in range(rng.randint(lo, hi)):
            region = (0.0, road + 3.2, w, d) if cat == "building" or rng.random() < 0.5 else (0.0, 0.0, w, road - 3.2)
            p.try_place(nid(cat), cat, "floor" if cat == "lamp" else None, region=region)
    areas = (AreaSpec("road", (0.0, round(road - 3, 2), bounds[2], round(road + 3, 2)), "road"),
             AreaSpec("north walk", (0.0, round(road + 3, 2), bounds[2], round(road + 5, 2)), "sidewalk"),
             AreaSpec("south walk", (0.0, round(road - 5, 2), bounds[2], round(road - 3, 2)), "sidewalk"))
    return finish(rng, seed, p, bounds, "outdoor", areas, (), "street")


def _room(rng: random.Random, seed: int) -> SceneSpec:
    return indoor_room(rng, seed, "room")


def _lot(rng: random.Random, seed: int) -> SceneSpec:
    return outdoor_lot(rng, seed, "lot")


_MAKERS = {"room": _room, "cafe": _cafe, "office": _office, "garage": _garage, "lot": _lot, "plaza": _plaza,
           "street": _street}
#: the kinds of place, in the benchmark's round-robin order
KINDS: tuple[str, ...] = tuple(_MAKERS)


def random_place(seed: int, kind: str | None = None) -> SceneSpec:
    """A random valid place of ``kind`` (drawn from the seed when None) with 10 to 60 targets: a
    draw with fewer or more is redrawn from the next sub-seed, so the same seed gives the same place."""
    if kind is not None and kind not in _MAKERS:
        from ..errors import ExploreAIError

        raise ExploreAIError(f"unknown kind of place {kind!r}; kinds: {', '.join(KINDS)}")
    for attempt in range(50):
        rng = random.Random(f"{seed}/{attempt}")
        chosen = kind or rng.choice(KINDS)
        spec = _MAKERS[chosen](rng, seed)
        if 10 <= targets_of(spec) <= 60:
            return spec
    return spec
