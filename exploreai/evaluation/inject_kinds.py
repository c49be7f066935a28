"""One drawer per kind of injected change: each yields candidate changes in its ``rng``'s order,
cheap checks first (free cells, separation, what-if flood fills); :func:`~.inject_check.evaluate`
then measures the few that pass."""

from __future__ import annotations

import math
import random
from typing import Callable, Iterator

import numpy as np

from ..errors import SceneSpecError
from ..sides import nearest_side, side_bearing
from ..training.dataset import DETECTOR_CLASSES
from ..world.assets import ASSETS
from ..world.layout import Placement, footprint, local_bounds, push_to_wall
from ..world.spec import COMPASS
from .inject_barriers import Barrier, box_in, enclosure, passages
from .inject_check import BENIGN_SHIFT_M, Context, Proposal
from .inject_scene import SOURCE, connected, footprint_cells, grown_mask, reachable

__all__ = ["DRAWERS"]


def _eligible(ctx: Context, rng: random.Random, floor: bool = False) -> list[str]:
    """Targets no change has touched, clear of every earlier change, in ``rng``'s order."""
    pls = ctx.state.placements
    out = [i for i in sorted(ctx.targets) if i in pls and i not in ctx.touched and (not floor or pls[i].support is None)
           and ctx.clear_of((pls[i].x_m, pls[i].z_m))]
    rng.shuffle(out)
    return out


def _dependents(ctx: Context, oid: str) -> list[str]:
    pls = ctx.state.placements
    out, frontier = [], {oid}
    while frontier:
        frontier = {i for i, pl in pls.items() if pl.support in frontier}
        out += sorted(frontier)
    return out


def _free_spot(ctx: Context, rng: random.Random) -> tuple[float, float]:
    """The centre of a random cell a walker can reach from the spawn, to the centimetre."""
    cells = np.flatnonzero(ctx.state.reach)
    r, c = np.unravel_index(cells[rng.randrange(len(cells))], ctx.state.reach.shape)
    res = ctx.state.grid.res_m
    x0, z0 = ctx.state.grid.origin
    return round(float(x0 + (c + 0.5) * res), 2), round(float(z0 + (r + 0.5) * res), 2)


def _fits(ctx: Context, pl: Placement, own: Placement | None = None) -> bool:
    """Does ``pl``'s footprint lie inside the bounds, on cells reachable from the spawn (a body radius
    from everything else), or on ``own``'s old place?"""
    quad = footprint(pl)
    x0, z0, x1, z1 = ctx.state.spec.bounds
    if quad[:, 0].min() < x0 or quad[:, 0].max() > x1 or quad[:, 1].min() < z0 or quad[:, 1].max() > z1:
        return False
    window, mask = footprint_cells(ctx.state.grid, quad)
    ok = ctx.state.reach[window].copy()
    if own is not None:
        w2, m2 = footprint_cells(ctx.state.grid, footprint(own), 0.35)
        mine = np.zeros_like(ctx.state.reach)
        mine[w2] = m2
        ok |= mine[window]
    return bool(mask.any()) and bool(ok[mask].all())


def _lonely(ctx: Context, category: str, xz: tuple[float, float], but: set[str] = frozenset()) -> bool:
    """No other object of ``category`` within the separation (a stool next to stools is ambiguous)."""
    return all(math.dist(xz, (pl.x_m, pl.z_m)) >= ctx.separation_m for i, pl in ctx.state.placements.items()
               if pl.category == category and i not in but)


def _what_if(ctx: Context, barriers: list[Barrier]) -> tuple[list[str], int]:
    """Barriers on the grid without building: (targets they cut off from the spawn, cells cut off)."""
    st = ctx.state
    blocked = st.grid.blocked | grown_mask(st.grid, [b.placement() for b in barriers])
    reach = connected(blocked, st.grid, st.spec.spawn[:2])
    pls = [pl for pl in st.placements.values() if pl.category in DETECTOR_CLASSES]
    before, after = reachable(st.grid, st.reach, pls), reachable(st.grid, reach, pls)
    return sorted(i for i in before if before[i] and not after[i]), int((st.reach & ~reach).sum())


def _next_id(ctx: Context, stem: str, taken: set[str] = frozenset()) -> str:
    n = 1
    while f"{stem}_{n}" in ctx.state.placements or f"{stem}_{n}" in taken:
        n += 1
    return f"{stem}_{n}"


def _barrier_detail(b: Barrier, oid: str) -> dict:
    return {"id": oid, "variant": b.variant, "at": [b.x_m, b.z_m], "yaw": b.yaw_deg}


def draw_remove(ctx: Context, rng: random.Random) -> Iterator[Proposal]:
    for i in _eligible(ctx, rng):
        pl = ctx.state.placements[i]
        yield Proposal("remove", ({"remove": i},), {"object": i, "category": pl.category, "with": _dependents(ctx, i)})


def draw_add(ctx: Context, rng: random.Random) -> Iterator[Proposal]:
    pls = ctx.state.placements
    floor = sorted({t.category for i, t in ctx.targets.items() if i in pls and pls[i].support is None}
                   or {t.category for t in ctx.targets.values()})
    for _ in range(400):
        category = rng.choice(floor)
        variant = rng.choice(sorted(ASSETS[category]))
        yaw = float(rng.choice((0, 90, 180, 270)))
        x, z = _free_spot(ctx, rng)
        pl = Placement("what-if", category, variant, x, 0.0, z, yaw, 0)
        if ctx.clear_of((x, z)) and _lonely(ctx, category, (x, z)) and _fits(ctx, pl):
            oid = _next_id(ctx, f"added_{category}")
            entry = {"id": oid, "category": category, "variant": variant, "position": [x, z], "yaw": yaw}
            yield Proposal("add", ({"add": entry},), {"object": oid, "category": category, "variant": variant,
                                                      "position": [x, z], "yaw": yaw})


def _size(category: str, variant: str) -> float:
    lo, hi = local_bounds(category, variant)
    return float(max(hi[0] - lo[0], hi[2] - lo[2]))


def draw_swap(ctx: Context, rng: random.Random) -> Iterator[Proposal]:
    """Alternately another category and another variant of the same category (the hard case)."""
    order = ("category", "variant") if ctx.done.count("swap") % 2 == 0 else ("variant", "category")
    pls = ctx.state.placements
    for i in _eligible(ctx, rng):
        pl = pls[i]
        on_floor = pl.support is None
        for swap_kind in order:
            if swap_kind == "variant":
                options = [(pl.category, v) for v in sorted(ASSETS[pl.category]) if v != pl.variant]
            else:
                alike = sorted({t.category for j, t in ctx.targets.items() if j in pls
                                and (pls[j].support is None) == on_floor} - {pl.category})
                size = _size(pl.category, pl.variant)
                options = [(c, v) for c in alike for v in sorted(ASSETS[c]) if _size(c, v) <= 1.25 * size + 0.15]
            if not options:
                continue
            category, variant = rng.choice(options)
            entry = {"object": i, "variant": variant} if swap_kind == "variant" else \
                {"object": i, "category": category, "variant": variant}
            yield Proposal("swap", ({"swap": entry},), {
                "object": i, "swap_kind": swap_kind, "from": {"category": pl.category, "variant": pl.variant},
                "to": {"category": category, "variant": variant}})


def draw_move(ctx: Context, rng: random.Random) -> Iterator[Proposal]:
    tol = ctx.tolerance_m
    for i in _eligible(ctx, rng, floor=True):
        pl = ctx.state.placements[i]
        group = {i, *_dependents(ctx, i)}
        found = 0
        for _ in range(150):
            x, z = _free_spot(ctx, rng)
            d = math.dist((x, z), (pl.x_m, pl.z_m))
            to = Placement(i, pl.category, pl.variant, x, pl.y_m, z, pl.yaw_deg, 0)
            if d < 2 * tol + 0.05 or not ctx.clear_of((x, z)) or not _lonely(ctx, pl.category, (x, z), group) \
                    or not _fits(ctx, to, pl):
                continue
            found += 1
            yield Proposal("move", ({"move": {"object": i, "to": [x, z]}},), {
                "object": i, "from": [round(pl.x_m, 3), round(pl.y_m, 3), round(pl.z_m, 3)],
                "to": [x, round(pl.y_m, 3), z], "distance_m": round(d, 3), "with": sorted(group - {i})})
            if found == 2:
                break


def _blocks(ctx: Context, barriers: list[Barrier], how: str, detail: dict) -> Proposal:
    ids: list[str] = []
    for _ in barriers:
        ids.append(_next_id(ctx, "block", set(ids)))
    changes = tuple({"block": _barrier_detail(b, oid)} for b, oid in zip(barriers, ids))
    return Proposal("block", changes, {"how": how, **detail,
                                       "barriers": [_barrier_detail(b, oid) for b, oid in zip(barriers, ids)]})


def draw_block(ctx: Context, rng: random.Random) -> Iterator[Proposal]:
    """A barrier across a narrow passage; else a ring of barriers that shuts a target off."""
    half = 0.5 * ctx.state.reach.sum()

    def worth(barriers: list[Barrier]) -> bool:
        cut, cells = _what_if(ctx, barriers)
        return bool(cut) and cells < half and all(j in ctx.targets and j not in ctx.touched for j in cut) and \
            all(ctx.clear_of((ctx.state.placements[j].x_m, ctx.state.placements[j].z_m)) for j in cut)

    tried = 0
    for barriers in passages(ctx.state, rng):
        tried += 1
        if tried > 400:
            break
        if worth(barriers):
            yield _blocks(ctx, barriers, "passage", {})
    for i in _eligible(ctx, rng, floor=True):
        for offset in (0.55, 0.75):
            barriers = enclosure(ctx.state, ctx.state.placements[i], offset)
            if barriers and worth(barriers):
                yield _blocks(ctx, barriers, "enclosure", {"around": i})
                break


def _boxes(ctx: Context, barriers: list[Barrier], i: str, side: str) -> Proposal:
    ids: list[str] = []
    for _ in barriers:
        ids.append(_next_id(ctx, "barrier", set(ids)))
    changes = tuple({"add": {"id": oid, "category": "barrier", "variant": b.variant, "position": [b.x_m, b.z_m],
                             "yaw": b.yaw_deg}} for b, oid in zip(barriers, ids))
    return Proposal("lose-view", changes, {"object": i, "how": "box_in", "side": side,
                                           "barriers": [_barrier_detail(b, oid) for b, oid in zip(barriers, ids)]},
                    primary=i)


def draw_lose_view(ctx: Context, rng: random.Random) -> Iterator[Proposal]:
    """Push a target against a wall (when that moves it well within the tolerance, turning it by
    quarter turns at most, and the side it turns to the wall is seen now); else a row of crates
    beside it that hides a side. (Pushes rarely qualify: a side a draft can see from 0.6 m beyond
    the half size is mostly further from the wall than a push within the tolerance covers.)"""
    spec, tol = ctx.state.spec, ctx.tolerance_m
    candidates = _eligible(ctx, rng, floor=True)
    pushes = 0
    for i in candidates:
        obj = spec.object(i)
        for side in sorted(COMPASS):
            towards = math.degrees(math.atan2(*COMPASS[side])) % 360
            if nearest_side((towards - obj.yaw_deg) % 360) not in ctx.targets[i].views:
                continue  # the side it would turn to the wall is not seen now: nothing to lose
            try:
                pushed = push_to_wall(spec, list(spec.objects), obj, side, SOURCE, "push")
            except SceneSpecError:
                continue
            d = math.dist(pushed.position, obj.position)
            turn = (pushed.yaw_deg - obj.yaw_deg) % 90
            if 0.3 <= d <= 0.8 * tol and min(turn, 90 - turn) < 1e-6 and pushes < 3:
                pushes += 1
                yield Proposal("lose-view", ({"push_to_wall": {"object": i, "side": side}},),
                               {"object": i, "how": "push_to_wall", "side": side, "shift_m": round(d, 3)}, primary=i)
    for i in candidates:
        pl = ctx.state.placements[i]
        sides = list(ctx.targets[i].views)
        rng.shuffle(sides)
        for side in sides:
            for gap, crates in ((0.35, 2), (0.05, 2), (0.7, 2), (0.35, 3)):
                barriers = box_in(ctx.state, pl, side_bearing(pl.yaw_deg, side), gap, crates)
                if barriers and not _what_if(ctx, barriers)[0] and \
                        all(ctx.clear_of((b.x_m, b.z_m)) for b in barriers):
                    yield _boxes(ctx, barriers, i, side)
                    break


def _non_target(ctx: Context, rng: random.Random) -> Iterator[Proposal]:
    """Move a non-target object (nothing tracks it) a little; where there is none, add a barrier
    (not a target category) on free floor."""
    pls = ctx.state.placements
    others = sorted(i for i, pl in pls.items() if i not in ctx.targets and i not in ctx.touched
                    and pl.support is None and not any(j in ctx.targets for j in _dependents(ctx, i))
                    and ctx.clear_of((pl.x_m, pl.z_m)))
    for i in rng.sample(others, min(3, len(others))):
        pl, a, d = pls[i], rng.uniform(0, 2 * math.pi), rng.uniform(0.3, 0.6)
        x, z = round(pl.x_m + d * math.sin(a), 2), round(pl.z_m + d * math.cos(a), 2)
        yield Proposal("benign", ({"move": {"object": i, "to": [x, z]}},), {
            "how": "non-target", "object": i, "from": [round(pl.x_m, 3), round(pl.z_m, 3)], "to": [x, z]}, primary=i)
    for _ in range(200):
        x, z = _free_spot(ctx, rng)
        b = Barrier(rng.choice(("crates", "fence")), x, z, float(rng.choice((0, 90))))
        if ctx.clear_of((x, z)) and _fits(ctx, b.placement()):
            oid = _next_id(ctx, "barrier")
            yield Proposal("benign", ({"add": {"id": oid, "category": "barrier", "variant": b.variant,
                                               "position": [x, z], "yaw": b.yaw_deg}},),
                           {"how": "non-target", "object": oid, "added": _barrier_detail(b, oid)})


def draw_benign(ctx: Context, rng: random.Random) -> Iterator[Proposal]:
    """In turn: a shift within 0.15 m, a swap to the variant it already has, a change to a non-target."""
    pls = ctx.state.placements
    hows = ("shift", "same-variant", "non-target")
    start = ctx.done.count("benign") % len(hows)
    for how in hows[start:] + hows[:start]:
        if how == "non-target":
            yield from _non_target(ctx, rng)
        elif how == "same-variant":
            for i in _eligible(ctx, rng)[:3]:
                yield Proposal("benign", ({"swap": {"object": i, "variant": pls[i].variant}},),
                               {"how": how, "object": i, "variant": pls[i].variant}, primary=i)
        else:
            for i in _eligible(ctx, rng, floor=True)[:4]:
                pl, a = pls[i], rng.uniform(0, 2 * math.pi)
                d = rng.uniform(0.05, BENIGN_SHIFT_M)
                x, z = round(pl.x_m + d * math.sin(a), 2), round(pl.z_m + d * math.cos(a), 2)
                d = math.dist((x, z), (pl.x_m, pl.z_m))
                if d <= BENIGN_SHIFT_M:
                    yield Proposal("benign", ({"move": {"object": i, "to": [x, z]}},), {
                        "how": how, "object": i, "from": [round(pl.x_m, 3), round(pl.z_m, 3)], "to": [x, z],
                        "distance_m": round(d, 3)}, primary=i)


#: kind -> drawer (``--kinds`` names)
DRAWERS: dict[str, Callable[[Context, random.Random], Iterator[Proposal]]] = {
    "remove": draw_remove, "add": draw_add, "swap": draw_swap, "move": draw_move, "block": draw_block,
    "lose-view": draw_lose_view, "benign": draw_benign,
}
