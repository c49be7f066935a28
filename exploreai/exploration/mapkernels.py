"""The map's two hot loops, compiled with numba on first use (cached on disk): folding a depth
image into the grid, and A* over the clearance cost. Also the cell states they read and write, and
the clearance cost itself (obstacles grown by the body's radius, with OpenCV)."""

from __future__ import annotations

import heapq
import math

import numpy as np

__all__ = ["FREE", "UNKNOWN", "BLOCKED", "WALKED", "FREE_RUN", "integrate_kernel", "terrain_kernel", "astar_kernel",
           "clearance"]

FREE, UNKNOWN, BLOCKED, WALKED = 0, 1, 2, 3  # FREE: seen free in depth; WALKED: the body has been there

_INTEGRATE = None
FREE_RUN = np.linspace(0.0, 0.95, 24)  # where along a depth ray its free cells are sampled


def integrate_kernel():
    """The depth integration loop compiled with numba on first use (cached on disk)."""
    global _INTEGRATE
    if _INTEGRATE is None:
        import numba

        _INTEGRATE = numba.njit(cache=True, nogil=True)(_integrate)
    return _INTEGRATE


def _integrate(grid, bumped, tall, depth, vs, us, fu, fv, c0, du, dv, origin, ts, x0, z0, res, max_m, lo,
               hi, see_over):  # pragma: no cover - compiled
    """First every sampled ray's free run (``ts`` of the way to its hit, or to ``max_m``): unknown
    cells become free; then the hits within the body's height band: blocked, unless walked, and
    tall where a hit stands above ``see_over``.

    The ray of sample ``(i, j)`` (pixel ``(us[j], vs[i])``) is ``c0 + fu[j] du + fv[i] dv``."""
    n = grid.shape[0]
    rows, cols = vs.shape[0], us.shape[0]
    rays = np.empty((rows, cols, 3))
    d = np.empty((rows, cols))
    for i in range(rows):
        for j in range(cols):
            for k in range(3):
                rays[i, j, k] = c0[k] + fu[j] * du[k] + fv[i] * dv[k]
            d[i, j] = depth[vs[i], us[j]]
    for i in range(rows):
        for j in range(cols):
            end = min(d[i, j], max_m) if math.isfinite(d[i, j]) else max_m
            for k in range(ts.shape[0]):
                s = end * ts[k]
                r = int((origin[2] + rays[i, j, 2] * s - z0) / res)
                c = int((origin[0] + rays[i, j, 0] * s - x0) / res)
                if 0 <= r < n and 0 <= c < n and grid[r, c] == UNKNOWN:
                    grid[r, c] = FREE
    for i in range(rows):
        for j in range(cols):
            if not (math.isfinite(d[i, j]) and d[i, j] <= max_m):
                continue
            end = d[i, j]
            y = origin[1] + rays[i, j, 1] * end
            if not lo <= y <= hi:
                continue
            r = int((origin[2] + rays[i, j, 2] * end - z0) / res)
            c = int((origin[0] + rays[i, j, 0] * end - x0) / res)
            if 0 <= r < n and 0 <= c < n:
                if grid[r, c] != WALKED:
                    grid[r, c] = BLOCKED
                    if y > see_over:
                        tall[r, c] = True
                bumped[r, c] = False


_TERRAIN = None


def terrain_kernel():
    """The depth integration loop for apps that climb steps, compiled on first use."""
    global _TERRAIN
    if _TERRAIN is None:
        import numba

        _TERRAIN = numba.njit(cache=True, nogil=True)(_integrate_terrain)
    return _TERRAIN


def _integrate_terrain(grid, bumped, tall, ground, depth, vs, us, fu, fv, c0, du, dv, origin, ts, x0, z0, res,
                       max_m, step, body, see_over, near, feet):  # pragma: no cover - compiled
    """As :func:`_integrate`, for ground of many heights (stairs, ledges, lifts): each cell keeps the
    lowest point seen in it (``ground``, inf where none), and a hit is an obstacle when it stands
    more than ``step`` and at most ``body`` above the lowest ground within ``near`` cells of it: a
    riser is a step up from the tread before it, a wall is not. And only where it stands more than
    ``step`` above the tester's own feet (``feet``; -inf while unknown): from the top of a ledge its
    edge is a drop the body can walk off, from below a wall."""
    n = grid.shape[0]
    rows, cols = vs.shape[0], us.shape[0]
    rays = np.empty((rows, cols, 3))
    d = np.empty((rows, cols))
    for i in range(rows):
        for j in range(cols):
            for k in range(3):
                rays[i, j, k] = c0[k] + fu[j] * du[k] + fv[i] * dv[k]
            d[i, j] = depth[vs[i], us[j]]
    for i in range(rows):
        for j in range(cols):
            end = min(d[i, j], max_m) if math.isfinite(d[i, j]) else max_m
            for k in range(ts.shape[0]):
                s = end * ts[k]
                r = int((origin[2] + rays[i, j, 2] * s - z0) / res)
                c = int((origin[0] + rays[i, j, 0] * s - x0) / res)
                if 0 <= r < n and 0 <= c < n and grid[r, c] == UNKNOWN:
                    grid[r, c] = FREE
    hr = np.full((rows, cols), -1, np.int64)
    hc = np.full((rows, cols), -1, np.int64)
    hy = np.zeros((rows, cols))
    for i in range(rows):
        for j in range(cols):
            if not (math.isfinite(d[i, j]) and d[i, j] <= max_m):
                continue
            end = d[i, j]
            r = int((origin[2] + rays[i, j, 2] * end - z0) / res)
            c = int((origin[0] + rays[i, j, 0] * end - x0) / res)
            if 0 <= r < n and 0 <= c < n:
                y = origin[1] + rays[i, j, 1] * end
                hr[i, j], hc[i, j], hy[i, j] = r, c, y
                if y < ground[r, c]:
                    ground[r, c] = y
    for i in range(rows):
        for j in range(cols):
            r, c, y = hr[i, j], hc[i, j], hy[i, j]
            if r < 0:
                continue
            g = ground[r, c]
            for rr in range(max(r - near, 0), min(r + near + 1, n)):
                for cc in range(max(c - near, 0), min(c + near + 1, n)):
                    if ground[rr, cc] < g:
                        g = ground[rr, cc]
            rise = y - g
            if step < rise <= body and y - feet > step:
                if grid[r, c] != WALKED:
                    grid[r, c] = BLOCKED
                    if rise > see_over:
                        tall[r, c] = True
                bumped[r, c] = False


_ASTAR = None


def astar_kernel():
    """The A* search compiled with numba on first use (cached on disk)."""
    global _ASTAR
    if _ASTAR is None:
        import numba

        _ASTAR = numba.njit(cache=True, nogil=True)(_astar)
    return _ASTAR


def _astar(cost, sr, sc, gr, gc, goal_c, goal_r, reach_cells, max_expansions,
           best, came, touched):  # pragma: no cover - compiled
    """8-connected A* over ``cost`` (inf = impassable) from cell ``(sr, sc)`` until a cell centre lies
    within ``reach_cells`` of the goal point (in fractional cells); the heuristic is the straight
    distance to the goal cell ``(gr, gc)``. Returns the flat cell indices from start to end, or none.

    ``best`` (all inf) and ``came`` (all -1) are the per-cell tables, left as they were found:
    the cells written are listed in ``touched`` and reset at the end."""
    n = cost.shape[0]
    n_touched = 0
    drs = (-1, 1, 0, 0, -1, -1, 1, 1)
    dcs = (0, 0, -1, 1, -1, 1, -1, 1)
    steps = (1.0, 1.0, 1.0, 1.0, 1.414, 1.414, 1.414, 1.414)
    start = sr * n + sc
    best[start] = 0.0
    touched[0] = start
    n_touched = 1
    heap = [(0.0, 0.0, sr, sc)]
    end = -1
    expansions = 0
    while len(heap) > 0 and expansions < max_expansions:
        f, g, r, c = heapq.heappop(heap)
        if g > best[r * n + c]:
            continue
        expansions += 1
        if math.hypot(c + 0.5 - goal_c, r + 0.5 - goal_r) <= reach_cells:
            end = r * n + c
            break
        for k in range(8):
            nr = r + drs[k]
            nc = c + dcs[k]
            if nr < 0 or nr >= n or nc < 0 or nc >= n:
                continue
            step_cost = cost[nr, nc]
            if not math.isfinite(step_cost):
                continue
            ng = g + steps[k] * step_cost
            if ng < best[nr * n + nc]:
                if not math.isfinite(best[nr * n + nc]):
                    touched[n_touched] = nr * n + nc
                    n_touched += 1
                best[nr * n + nc] = ng
                came[nr * n + nc] = r * n + c
                heapq.heappush(heap, (ng + math.hypot(nr - gr, nc - gc), ng, nr, nc))
    out = np.empty(0, np.int64)
    if end >= 0:
        path = [end]
        while path[-1] != start:
            path.append(came[path[-1]])
        out = np.empty(len(path), np.int64)
        for i in range(len(path)):
            out[i] = path[len(path) - 1 - i]
    for i in range(n_touched):
        best[touched[i]] = np.inf
        came[touched[i]] = -1
    return out


def clearance(grid: np.ndarray, k: int, hard_cells: float | None = None, walked: bool = False) -> np.ndarray:
    """The cost of :meth:`~exploreai.exploration.mapping.LocalMap.clearance_cost`: impassable
    within ``k`` cells of an obstacle cell (an ellipse ``2k + 1`` cells across), or, with
    ``hard_cells``, only where a cell's centre lies within that many cells of an obstacle cell's
    centre; with ``walked``, never where the body has walked. A soft band ``2k`` cells wide costs more."""
    import cv2

    blocked = (grid == BLOCKED).astype(np.uint8)
    if hard_cells is None:
        kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * k + 1, 2 * k + 1))
    else:
        reach = int(math.floor(hard_cells))
        dr, dc = np.mgrid[-reach:reach + 1, -reach:reach + 1]
        kernel = (dr * dr + dc * dc <= hard_cells * hard_cells + 1e-9).astype(np.uint8)
    hard = cv2.dilate(blocked, kernel).astype(bool)
    if walked:
        hard &= grid != WALKED
    soft = cv2.dilate(blocked, cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (4 * k + 1, 4 * k + 1))).astype(bool)
    cost = np.where(grid == UNKNOWN, 1.5, 1.0).astype(np.float32)
    cost[soft] += 2.0
    cost[hard] = np.inf
    return cost
