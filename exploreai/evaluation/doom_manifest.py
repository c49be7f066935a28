"""Drafting a Doom map's manifest from its things and where the tester can walk.

A thing is a target when it is one of :data:`~exploreai.oracle.doom.TARGET_CATEGORIES` (items
and the standing scenery) and lies within :data:`NEAR_M` (plus half its sprite's width) of a
place the player can reach from the spawn by walking, and one of the walkable cells nearest to it
sees it (its label pixels, in a view turned to it). Walking means: no doors (the tester has no ``use``
control), no lifts, no switches, steps up to 24 units, drops of any height. Where it can walk is
found by trying it: a breadth-first search over a grid of :data:`CELL_M` cells, each step a real
move in the game from a cell already reached (``DoomApp.place`` stands the player there).
Targets have no sides (``views: [any]``, one confirmed view): Doom's things are sprites that face
every viewer. Everything else is listed under ``excluded`` with its reason.
"""

from __future__ import annotations

import math
from collections import deque
from datetime import date

import numpy as np

from ..app.types import Action, Pose
from ..doom.app import UNITS_PER_M, DoomApp, parse_ref
from ..errors import AppError
from ..oracle.doom import TARGET_CATEGORIES, DoomOracle
from .manifest import UNSIDED, Manifest, ManifestTarget

__all__ = ["CELL_M", "NEAR_M", "reachable_cells", "draft_doom_manifest"]

CELL_M = 1.0  # the reachability grid (32 units: twice the player's radius)
NEAR_M = 1.0  # how near a reachable place a target must lie, beyond half its width
_EYE_M = 41 / UNITS_PER_M  # Doom's eyes over the floor
_ARRIVE_M = 0.3  # a step reached its cell when it ended this near the cell's centre


def reachable_cells(ref: str, max_cells: int = 20000) -> tuple[set[tuple[int, int]], Pose]:
    """Grid cells ``(i, j)`` (centre ``(i * CELL_M, j * CELL_M)``) the player walks to from the spawn."""
    app = DoomApp(ref, width=160, height=90, depth=False, labels=False)
    try:
        start = app.reset(seed=0).pose
        s = (round(start.x_m / CELL_M), round(start.z_m / CELL_M))
        app.place(Pose(s[0] * CELL_M, 0.0, s[1] * CELL_M, 0.0))
        seen, queue = {s}, deque([s])
        while queue and len(seen) < max_cells:
            cell = queue.popleft()
            for (di, dj), yaw in (((0, 1), 0.0), ((1, 0), 90.0), ((0, -1), 180.0), ((-1, 0), 270.0)):
                nxt = (cell[0] + di, cell[1] + dj)
                if nxt in seen:
                    continue
                try:
                    app.place(Pose(cell[0] * CELL_M, 0.0, cell[1] * CELL_M, yaw))
                    o = app.act(Action.forward(CELL_M))
                except AppError:  # the step crossed an exit (the episode ended): not a way on
                    app.reset(seed=0)
                    continue
                if not o.blocked and math.hypot(o.pose.x_m - nxt[0] * CELL_M, o.pose.z_m - nxt[1] * CELL_M) < _ARRIVE_M:
                    seen.add(nxt)
                    queue.append(nxt)
        return seen, start
    finally:
        app.close()


def _seen_from(oracle: DoomOracle, o, centres: np.ndarray, tries: int = 12) -> float | None:
    """The distance from the nearest walkable cell whose view, turned to the thing, shows it in the
    label buffer (None: none of the ``tries`` nearest does). Cells too near for the level view to
    take in the thing's foot (Doom cannot look down) are skipped."""
    x, _, z = o.position
    vfov = 2 * math.atan(math.tan(math.radians(90.0) / 2) * oracle.height / oracle.width)
    closest = _EYE_M / math.tan(vfov / 2)  # a thing on the floor of the cell's height
    d = np.hypot(centres[:, 0] - x, centres[:, 1] - z)
    for k in [k for k in np.argsort(d) if d[k] >= closest][:tries]:
        cx, cz = centres[k]
        yaw = math.degrees(math.atan2(x - cx, z - cz)) % 360.0
        if (oracle.instance_ids(Pose(float(cx), 0.0, float(cz), yaw)) == o.instance_id).sum() >= 4:
            return float(d[k])
    return None


def draft_doom_manifest(ref: str) -> Manifest:
    """A draft manifest of a Doom map (review it, then ``exploreai manifest freeze``)."""
    from ..doom.wad import wad_sha256

    parsed = parse_ref(ref)
    cells, spawn = reachable_cells(ref)
    centres = np.array([(i * CELL_M, j * CELL_M) for i, j in cells])
    oracle = DoomOracle(parsed, 320, 180)
    try:
        objects = oracle.objects()
        seen = {o.id: _seen_from(oracle, o, centres) for o in objects if o.category in TARGET_CATEGORIES}
    finally:
        oracle.close()
    targets, excluded = [], []
    for o in objects:
        x, y, z = o.position
        if o.category not in TARGET_CATEGORIES:
            excluded.append({"id": o.id, "category": o.category, "reason": f"{o.variant}: {o.category} are not "
                             "documented (flat remains on the floor, or gore)" if o.category in ("remains", "gore")
                             else f"{o.variant}: not a thing a tester documents"})
            continue
        near = float(np.min(np.hypot(centres[:, 0] - x, centres[:, 1] - z))) if len(centres) else math.inf
        if near > NEAR_M + o.size_m[0] / 2 + CELL_M / 2:
            excluded.append({"id": o.id, "category": o.category, "reason": f"not reachable by walking from the "
                             f"spawn (nearest walkable cell {near:.1f} m away: behind a door, a lift or a switch, "
                             "or on a ledge)"})
            continue
        if seen[o.id] is None:
            excluded.append({"id": o.id, "category": o.category, "reason": "not in view from any of the 12 walkable "
                             "cells nearest to it far enough for a level view to take it in (behind a wall, "
                             "a window's frame or a ledge's edge)"})
            continue
        targets.append(ManifestTarget(o.id, o.category, o.variant, (round(x, 3), round(y, 3), round(z, 3)),
                                      tuple(round(v, 3) for v in o.size_m), (UNSIDED,), 1,
                                      f"reachable: in view from a walkable cell {seen[o.id]:.1f} m away; "
                                      "a sprite: no sides"))
    notes = (f"Drafted {date.today().isoformat()} from the map's things and a walk over a {CELL_M:g} m grid "
             f"({len(cells)} cells reached from the spawn at {spawn.x_m:.1f}, {spawn.z_m:.1f}).")
    return Manifest(parsed.name, parsed.version, tuple(targets), excluded=tuple(excluded), status="draft",
                    scene_sha256=wad_sha256(parsed.wad), tolerance_m=0.75, notes=notes)
