"""Where to walk next, from the learned map: frontiers to sweep from, unswept places, and the
stands on a circle round a target where the body fits and the eye sees it."""

from __future__ import annotations

import math

import numpy as np

from .mapping import FREE, UNKNOWN, WALKED, LocalMap

__all__ = ["frontiers", "unswept", "approach_goals"]


def frontiers(grid: LocalMap, here: tuple[float, float], visited: list[tuple[float, float]],
              min_gap_m: float = 2.5, min_cells: int = 8, max_goals: int = 8) -> list[tuple[float, float]]:
    """Where known free space meets the unknown (a doorway, the end of a corridor), nearest first.

    Each frontier is a connected run of free cells next to unknown ones, at least ``min_cells``
    long; its goal is the free cell of that run nearest its middle where the body fits, at least
    ``min_gap_m`` from every place already swept from.
    """
    import cv2

    full = grid.grid
    free_rows = np.flatnonzero(((full == FREE) | (full == WALKED)).any(axis=1))
    if not len(free_rows):
        return []
    # the known part of the map (a 120 m map is mostly unknown): its free cells' box and a
    # margin of one cell, so each free cell keeps its four neighbours; components and their
    # labels come out as on the whole map, shifted by the box's corner
    free_cols = np.flatnonzero(((full[free_rows[0]:free_rows[-1] + 1] == FREE)
                                | (full[free_rows[0]:free_rows[-1] + 1] == WALKED)).any(axis=0))
    r0, c0 = max(free_rows[0] - 1, 0), max(free_cols[0] - 1, 0)
    g = full[r0:free_rows[-1] + 2, c0:free_cols[-1] + 2]
    free = (g == FREE) | (g == WALKED)
    unknown = g == UNKNOWN
    near_unknown = np.zeros_like(unknown)
    near_unknown[1:, :] |= unknown[:-1, :]
    near_unknown[:-1, :] |= unknown[1:, :]
    near_unknown[:, 1:] |= unknown[:, :-1]
    near_unknown[:, :-1] |= unknown[:, 1:]
    edge = (free & near_unknown).astype(np.uint8)
    if not edge.any():
        return []
    cost = grid.clearance_cost()[r0:r0 + g.shape[0], c0:c0 + g.shape[1]]
    count, labels, stats, _ = cv2.connectedComponentsWithStats(edge, connectivity=8)
    goals = []
    all_r, all_c = np.nonzero(labels)
    order_by_label = np.argsort(labels[all_r, all_c], kind="stable")
    all_r, all_c = all_r[order_by_label], all_c[order_by_label]
    bounds = np.concatenate([[0], np.cumsum(stats[1:, cv2.CC_STAT_AREA])])
    for k in range(1, count):
        if stats[k, cv2.CC_STAT_AREA] < min_cells:
            continue
        rs, cs = all_r[bounds[k - 1]:bounds[k]], all_c[bounds[k - 1]:bounds[k]]
        mid_r, mid_c = np.median(rs), np.median(cs)
        order = np.argsort((rs - mid_r) ** 2 + (cs - mid_c) ** 2, kind="stable")
        for i in order[:40]:
            if math.isfinite(cost[rs[i], cs[i]]):
                x, z = grid.centre(int(rs[i]) + r0, int(cs[i]) + c0)
                if all(math.dist((x, z), v) >= min_gap_m for v in visited):
                    goals.append((math.dist((x, z), here), (x, z)))
                break
    goals.sort()
    return [p for _, p in goals[:max_goals]]


def unswept(grid: LocalMap, here: tuple[float, float], visited: list[tuple[float, float]],
            min_gap_m: float = 3.0, stride: int = 3, max_goals: int = 8) -> list[tuple[float, float]]:
    """Known free places (seen in depth, e.g. through a doorway) at least ``min_gap_m`` from every
    place swept from, nearest first: where a new sweep would see what the old ones could not."""
    cost = grid.clearance_cost()
    g = grid.grid[::stride, ::stride]
    ok = ((g == FREE) | (g == WALKED)) & np.isfinite(cost[::stride, ::stride])
    rs, cs = np.nonzero(ok)
    if not len(rs):
        return []
    pts = np.stack([grid.x0 + (cs * stride + 0.5) * grid.res_m, grid.z0 + (rs * stride + 0.5) * grid.res_m], axis=1)
    if visited:
        v = np.array(visited)
        gap = np.min(np.linalg.norm(pts[:, None, :] - v[None, :, :], axis=2), axis=1)
        pts = pts[gap >= min_gap_m]
    if not len(pts):
        return []
    order = np.argsort(np.linalg.norm(pts - np.array(here), axis=1), kind="stable")
    out: list[tuple[float, float]] = []
    for i in order:  # spread the proposals out: one per 2 m
        p = (float(pts[i][0]), float(pts[i][1]))
        if all(math.dist(p, q) >= 2.0 for q in out):
            out.append(p)
        if len(out) >= max_goals:
            break
    return out


def approach_goals(grid: LocalMap, target_xz: tuple[float, float], radius_m: float, from_xz: tuple[float, float],
                   bearings: int = 16, body_m: float | None = None,
                   look_over: bool = False) -> list[tuple[float, float]]:
    """Points on the circle of ``radius_m`` around a target where the body fits, best first.

    With ``body_m`` (the target's half width), a point whose line of sight to the target crosses
    a known obstacle short of the target's own body (a wall: the plant in the next room's corner
    is 1.4 m away through it) comes after every point with a clear view; with ``look_over``, an
    obstacle the eye looks over (a table between a chair and the far side) does not hide it.
    Then known-free points come before unknown ones; within each, the bearing closest to where
    the tester stands comes first (the shortest walk, and the side it already saw the target
    from). A point inside an obstacle's clearance zone, or in a wall, is never proposed.
    """
    cost = grid.clearance_cost()
    tx, tz = target_xz
    home = math.atan2(from_xz[0] - tx, from_xz[1] - tz)
    scored = []
    for k in range(bearings):
        a = home + 2 * math.pi * k / bearings
        x, z = tx + radius_m * math.sin(a), tz + radius_m * math.cos(a)
        r, c = grid.cell(x, z)
        if not grid.inside(r, c) or not math.isfinite(cost[r, c]):
            continue
        unknown = grid.grid[r, c] == UNKNOWN
        turn = abs((2 * math.pi * k / bearings + math.pi) % (2 * math.pi) - math.pi)
        hidden = body_m is not None and grid.sight_blocked((x, z), target_xz, body_m, look_over)
        scored.append((hidden, unknown, turn, (x, z)))
    scored.sort(key=lambda s: s[:3])
    return [p for *_, p in scored]
