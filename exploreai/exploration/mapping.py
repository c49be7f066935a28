"""What the tester has learned about where it can walk: a local occupancy map and a planner.

The map starts empty (unknown = walkable) and learns only from what the tester experiences:
cells it walked through are free, a refused move marks the cells just ahead as blocked, and a
depth image (when the app offers one) marks the obstacles it shows and the free space in front
of them. :meth:`LocalMap.plan` runs A* over it, keeping a clearance from known obstacles.
"""

from __future__ import annotations

import math

import numpy as np

from ..app.types import Observation, Pose
from ..rays import pixel_ray
from .mapkernels import BLOCKED, FREE, FREE_RUN, UNKNOWN, WALKED, astar_kernel, integrate_kernel, terrain_kernel
from .mapkernels import clearance as _clearance

__all__ = ["LocalMap", "FREE", "UNKNOWN", "BLOCKED", "WALKED"]

#: a walked cell's cost within the body's radius of an obstacle seen since (free: 1, near one: 3)
WALKED_SQUEEZE_COST = 6.0


class LocalMap:
    """A square occupancy grid centred on the start, ``size_m`` wide at ``res_m`` per cell."""

    def __init__(self, origin: tuple[float, float], size_m: float = 120.0, res_m: float = 0.1,
                 body_radius_m: float = 0.25, body_band_m: tuple[float, float] = (0.1, 1.7),
                 see_over_m: float = 0.85) -> None:
        self.res_m = res_m
        self.n = int(size_m / res_m)
        self.x0 = origin[0] - size_m / 2
        self.z0 = origin[1] - size_m / 2
        self.grid = np.full((self.n, self.n), UNKNOWN, np.uint8)
        # cells marked only by a refused move (a bump marks a strip ahead, wider than what stopped
        # the body): forgotten when a plan finds no way at all, so bumps cannot wall off a room
        self.bumped = np.zeros((self.n, self.n), bool)
        # obstacles seen in depth above ``see_over_m`` (a wall, a chair's back, a shelf): what is
        # lower (a table, a stool) stops the body but not the eye, which looks over it
        self.tall = np.zeros((self.n, self.n), bool)
        self.see_over_m = see_over_m
        self._cost: np.ndarray | None = None  # clearance_cost's cache and the grid it was computed from
        self._seen: np.ndarray | None = None
        self._search: tuple | None = None  # A*'s reusable tables (see plan)
        self._samples: tuple | None = None  # integrate_depth's sampled pixels for the last frame size
        self.body_radius_m = body_radius_m
        self.body_band_m = body_band_m
        self.step_m = 0.0  # how high a step the app's walking climbs (AppInfo.step_m; set by the driver)
        self.ground: np.ndarray | None = None  # the lowest point seen per cell (apps that climb steps)
        self.eye_above_ground_m: float | None = None  # learned from the ground seen at the start

    # coordinates ----------------------------------------------------------------------------
    def cell(self, x: float, z: float) -> tuple[int, int]:
        return int((z - self.z0) / self.res_m), int((x - self.x0) / self.res_m)

    def centre(self, r: int, c: int) -> tuple[float, float]:
        return self.x0 + (c + 0.5) * self.res_m, self.z0 + (r + 0.5) * self.res_m

    def inside(self, r: int, c: int) -> bool:
        return 0 <= r < self.n and 0 <= c < self.n

    def state(self, x: float, z: float) -> int:
        r, c = self.cell(x, z)
        return int(self.grid[r, c]) if self.inside(r, c) else BLOCKED

    def cells_along(self, a: tuple[float, float], b: tuple[float, float]):
        """Row and column indices of the cells the segment ``a``-``b`` passes (sampled every half
        cell), or ``(None, None)`` when it leaves the map."""
        xs, zs = _sample_xz(a, b, self.res_m / 2)
        rows = ((zs - self.z0) / self.res_m).astype(np.int64)
        cols = ((xs - self.x0) / self.res_m).astype(np.int64)
        if rows.min() < 0 or cols.min() < 0 or rows.max() >= self.n or cols.max() >= self.n:
            return None, None
        return rows, cols

    def walls_sight(self, rows, cols) -> np.ndarray:
        """Which of these cells block the eye: obstacles seen standing above the see-over height,
        or known only from a bump (of unknown height)."""
        return (self.grid[rows, cols] == BLOCKED) & (self.tall[rows, cols] | self.bumped[rows, cols])

    def sight_blocked(self, eye: tuple[float, float], target: tuple[float, float], body_m: float,
                      look_over: bool = False) -> bool:
        """True when a known obstacle lies on the line from ``eye`` to ``target``, short of the
        target's own body (``body_m`` around it, plus a cell); with ``look_over``, only one the
        eye cannot look over (:meth:`walls_sight`: a table between is looked over)."""
        d = math.dist(eye, target)
        stop = d - body_m - 2 * self.res_m
        if stop <= 0:
            return False
        end = (eye[0] + (target[0] - eye[0]) * stop / d, eye[1] + (target[1] - eye[1]) * stop / d)
        rows, cols = self.cells_along(eye, end)
        if rows is None:
            return False
        return bool(self.walls_sight(rows, cols).any() if look_over else (self.grid[rows, cols] == BLOCKED).any())

    def wall_beside(self, target: tuple[float, float], half_m: float, bearing_deg: float, reach_m: float = 0.8,
                    flank_m: float = 0.5, share: float = 0.6) -> bool:
        """True when the target's side at ``bearing_deg`` backs onto a wall: obstacles the eye cannot
        look over (:meth:`walls_sight`; a table does not wall a chair's side off) fill ``share`` of
        each flank (the strips just beyond the target's own width, ``flank_m`` wide,
        from its centre out to ``reach_m`` beyond its half width). A wall runs on past both ends
        of what stands against it; what hems a side in without walling it off (a table's chair, a
        chair's table) is about as wide as the object or narrower, and leaves a flank open."""
        b = math.radians(bearing_deg)
        out, side = (math.sin(b), math.cos(b)), (math.cos(b), -math.sin(b))
        depths = np.arange(0.1, half_m + reach_m, self.res_m / 2)
        for sign in (1.0, -1.0):
            lateral = np.arange(half_m, half_m + flank_m, self.res_m) * sign
            hit = 0
            for lat in lateral:
                xs = target[0] + depths * out[0] + lat * side[0]
                zs = target[1] + depths * out[1] + lat * side[1]
                rows = ((zs - self.z0) / self.res_m).astype(np.int64)
                cols = ((xs - self.x0) / self.res_m).astype(np.int64)
                inside = (rows >= 0) & (cols >= 0) & (rows < self.n) & (cols < self.n)
                hit += bool((~inside).any() or self.walls_sight(rows[inside], cols[inside]).any())
            if hit < share * len(lateral):
                return False
        return True

    def clear_stand(self, target: tuple[float, float], half_m: float, bearing_deg: float,
                    near_m: float = 0.6, far_m: float = 2.2) -> bool:
        """True when the map shows a place to stand squarely on the target's side at ``bearing_deg``:
        a known-free cell where the body fits, ``near_m`` to ``far_m`` beyond the target's half
        width on that bearing, with no known obstacle between it and the target's surface. (Along a
        wall that runs out from the side, both flanks look walled, yet the side itself is open.)"""
        b = math.radians(bearing_deg)
        ux, uz = math.sin(b), math.cos(b)
        cost = self.clearance_cost()
        start = half_m + 0.05
        for d in np.arange(half_m + near_m, half_m + far_m + 1e-9, self.res_m):
            r, c = self.cell(target[0] + d * ux, target[1] + d * uz)
            if not self.inside(r, c) or self.grid[r, c] not in (FREE, WALKED) or not math.isfinite(cost[r, c]):
                continue
            rows, cols = self.cells_along((target[0] + start * ux, target[1] + start * uz),
                                          (target[0] + d * ux, target[1] + d * uz))
            if rows is not None and not (self.grid[rows, cols] == BLOCKED).any():
                return True
        return False

    def seen_blocked(self, xz: tuple[float, float]) -> bool:
        """Whether the body plainly cannot stand at ``xz``: a cell seen blocked in depth (a bump's
        strip does not count: it is wider than what stopped the body) lies wholly within the
        body's radius of it (its centre nearer than the radius less half the cell's diagonal,
        so wherever in the cell the surface is, the body would touch it), and the body never
        walked there. A tester does not walk into a wall it can see to find out."""
        r, c = self.cell(*xz)
        if not self.inside(r, c):
            return True
        if self.grid[r, c] == WALKED:
            return False
        reach = self.body_radius_m - self.res_m / math.sqrt(2)
        if reach <= 0:
            return False
        k = int(math.ceil(reach / self.res_m))
        r0, c0 = max(r - k, 0), max(c - k, 0)
        grid, bumped = self.grid[r0:r + k + 1, c0:c + k + 1], self.bumped[r0:r + k + 1, c0:c + k + 1]
        rows, cols = np.nonzero((grid == BLOCKED) & ~bumped)
        if not len(rows):
            return False
        cx = self.x0 + (cols + c0 + 0.5) * self.res_m
        cz = self.z0 + (rows + r0 + 0.5) * self.res_m
        return bool((np.hypot(cx - xz[0], cz - xz[1]) < reach).any())

    def known_clear(self, a: tuple[float, float], b: tuple[float, float]) -> bool:
        """The straight way from ``a`` to ``b`` runs over cells the body has walked, or seen free in
        depth with the body's clearance from every known obstacle."""
        rows, cols = self.cells_along(a, b)
        if rows is None:
            return False
        state = self.grid[rows, cols]
        ok = (state == WALKED) | ((state == FREE) & np.isfinite(self.clearance_cost()[rows, cols]))
        return bool(ok.all())

    # learning -------------------------------------------------------------------------------
    def mark_free(self, a: tuple[float, float], b: tuple[float, float]) -> None:
        """The body moved from ``a`` to ``b``: that strip is walkable."""
        for x, z in _samples(a, b, self.res_m / 2):
            r, c = self.cell(x, z)
            if self.inside(r, c):
                self.grid[r, c] = WALKED

    def remember(self, a: tuple[float, float], b: tuple[float, float]) -> None:
        """An earlier run walked from ``a`` to ``b``: where nothing is known yet, that strip is taken
        as free (not walked: a bump or depth in this run still overrules it, the way may be shut)."""
        for x, z in _samples(a, b, self.res_m / 2):
            r, c = self.cell(x, z)
            if self.inside(r, c) and self.grid[r, c] == UNKNOWN:
                self.grid[r, c] = FREE

    def mark_contact(self, xz: tuple[float, float], heading_xz: tuple[float, float]) -> bool:
        """The body cannot move along ``heading_xz`` at all from ``xz``, again and again: something
        touches it on that side. The first cell the way enters beyond the body's own is marked
        blocked (as a bump: forgotten when the bumps wall the body in), walked or not. True when
        that cell was not blocked already."""
        r0, c0 = self.cell(*xz)
        for i in range(1, 8):
            d = i * self.res_m / 4
            r, c = self.cell(xz[0] + heading_xz[0] * d, xz[1] + heading_xz[1] * d)
            if (r, c) != (r0, c0):
                if not self.inside(r, c) or self.grid[r, c] == BLOCKED:
                    return False
                self.grid[r, c] = BLOCKED
                self.bumped[r, c] = True
                return True
        return False

    def mark_blocked(self, pose: Pose, heading_xz: tuple[float, float], move_m: float) -> None:
        """A move of ``move_m`` along ``heading_xz`` was refused: something stands just ahead."""
        dx, dz = heading_xz
        reach = move_m + self.body_radius_m
        start = self.body_radius_m + 0.05
        for x, z in _samples((pose.x_m + dx * start, pose.z_m + dz * start),
                             (pose.x_m + dx * reach, pose.z_m + dz * reach), self.res_m / 2):
            r, c = self.cell(x, z)
            if self.inside(r, c) and self.grid[r, c] != WALKED:  # a bump outranks what depth suggested
                if self.grid[r, c] != BLOCKED:
                    self.bumped[r, c] = True
                self.grid[r, c] = BLOCKED

    def forget_bumps(self) -> bool:
        """Clear what only refused moves marked (a bump in a doorway must not wall off a room);
        True when there was something to forget."""
        if not self.bumped.any():
            return False
        self.grid[self.bumped & (self.grid == BLOCKED)] = UNKNOWN
        self.bumped[:] = False
        return True

    def integrate_depth(self, obs: Observation, rows: int = 9, cols: int = 64, max_m: float = 8.0) -> None:
        """Mark obstacles seen in the depth image within the body's height band, and the free
        floor in front of them (image rows from a little above the centre to the bottom)."""
        if obs.depth_m is None:
            return
        w, h = obs.size
        pose = obs.pose
        key = (w, h, rows, cols)
        if self._samples is None or self._samples[0] != key:  # the sampled pixels, per frame size
            vs = np.linspace(h * 0.35, h * 0.95, rows).astype(int)
            us = np.linspace(0, w - 1, cols).astype(int)
            fu = (us - us[0]) / max(us[-1] - us[0], 1)
            fv = (vs - vs[0]) / max(vs[-1] - vs[0], 1)
            self._samples = (key, vs, us, fu, fv)
        _, vs, us, fu, fv = self._samples
        c0, c1, c2 = (pixel_ray(pose, u, v, w, h, obs.hfov_deg) for v, u in ((vs[0], us[0]), (vs[0], us[-1]),
                                                                             (vs[-1], us[0])))
        # rays are affine in (u, v): the kernel interpolates them from three corners
        if self.step_m > 0:  # an app whose walking climbs steps: obstacles stand above the ground by them
            if self.ground is None:
                self.ground = np.full((self.n, self.n), np.inf, np.float32)
            terrain_kernel()(self.grid, self.bumped, self.tall, self.ground, obs.depth_m, vs, us, fu, fv, c0, c1 - c0,
                             c2 - c0, np.array([pose.x_m, pose.y_m, pose.z_m]), FREE_RUN, self.x0, self.z0,
                             self.res_m, max_m, self.step_m + 0.05, self.body_band_m[1], self.see_over_m,
                             max(1, int(round(0.25 / self.res_m))), self._feet(pose))
            return
        lo, hi = self.body_band_m
        integrate_kernel()(self.grid, self.bumped, self.tall, obs.depth_m, vs, us, fu, fv, c0, c1 - c0, c2 - c0,
                            np.array([pose.x_m, pose.y_m, pose.z_m]), FREE_RUN, self.x0, self.z0, self.res_m,
                            max_m, lo, hi, self.see_over_m)

    def _feet(self, pose: Pose) -> float:
        """How high the tester's feet are: the eye's height less the eye's height above the ground,
        learned once from the ground seen around where it stood (-inf until then)."""
        if self.eye_above_ground_m is None:
            r, c = self.cell(pose.x_m, pose.z_m)
            k = int(round(1.5 / self.res_m))
            near = self.ground[max(r - k, 0):r + k + 1, max(c - k, 0):c + k + 1]
            seen = near[np.isfinite(near)]
            if len(seen) < 20:
                return -math.inf
            self.eye_above_ground_m = float(pose.y_m - np.median(seen))
        return pose.y_m - self.eye_above_ground_m

    # planning -------------------------------------------------------------------------------
    def clearance_cost(self) -> np.ndarray:
        """Per-cell traversal cost: impassable within the body radius of a known obstacle.

        Cached: only the window around cells changed since the last call is recomputed (a step
        changes a few metres of a 120 m map). The returned array must not be modified."""
        k = max(1, int(math.ceil(self.body_radius_m / self.res_m)))
        cache = self._cost
        if cache is None:
            self._cost, self._seen = _clearance(self.grid, k), self.grid.copy()
            return self._cost
        rows, cols = _changed(self.grid, self._seen)
        if rows is None:
            return cache
        reach = 2 * k  # the soft band's radius: how far a changed cell affects the cost
        r0, r1 = max(rows[0] - reach, 0), min(rows[1] + reach + 1, self.n)  # outputs to redo
        c0, c1 = max(cols[0] - reach, 0), min(cols[1] + reach + 1, self.n)
        i0, i1 = max(r0 - reach, 0), min(r1 + reach, self.n)  # inputs they depend on
        j0, j1 = max(c0 - reach, 0), min(c1 + reach, self.n)
        sub = _clearance(self.grid[i0:i1, j0:j1], k)
        cache[r0:r1, c0:c1] = sub[r0 - i0:r1 - i0, c0 - j0:c1 - j0]
        self._seen[i0:i1, j0:j1] = self.grid[i0:i1, j0:j1]
        return cache

    def plan(self, start: tuple[float, float], goal: tuple[float, float], goal_radius_m: float = 0.0,
             max_expansions: int = 200_000, through_walked: bool = False,
             squeeze: bool = False) -> list[tuple[float, float]] | None:
        """A* from ``start`` to within ``goal_radius_m`` of ``goal``; waypoints every few cells.
        ``through_walked``: walked cells pass (at a price) however near an obstacle seen since,
        the fallback where depth closed a narrow way walked (a stair's side walls seen from above).
        ``squeeze``: the last fallback, keeping the body only its own radius from obstacle cells'
        centres, and letting it through every cell it has walked. The usual clearance rounds the
        radius up to whole cells (an obstacle cell's hit may lie anywhere in it), so between two
        obstacles it needs about 0.8 m between their cells where the 0.5 m body fits through 0.6 m:
        a cramped room's gaps (between a cabinet, a table's chairs and a bed) close on the map,
        and every approach there is "blocked" at once. Squeezed, the way may bump: the map learns."""
        if squeeze:  # a new array, computed afresh (a rare fallback): the cache stays as it is
            k = max(1, int(math.ceil(self.body_radius_m / self.res_m)))
            cost = _clearance(self.grid, k, self.body_radius_m / self.res_m, walked=True)
        else:
            cost = self.clearance_cost()
        if through_walked and not squeeze:  # a new array: the cache stays as it is
            cost = np.where((self.grid == WALKED) & ~np.isfinite(cost), np.float32(WALKED_SQUEEZE_COST), cost)
        sr, sc = self.cell(*start)
        gr, gc = self.cell(*goal)
        if not self.inside(sr, sc):
            return None  # the start is off the map: no way is known from there
        # the body is where it is: let it leave a zone it is already inside (at a price), wide
        # enough to get out of a corner the orbit squeezed into (behind a sofa, beside a bed).
        # A* gets this escape zone, simplifying does not: it is written into the cached cost and
        # put back afterwards (copying the whole map cost more than the search)
        k = int(math.ceil((3 * self.body_radius_m + 0.1) / self.res_m))
        window = (slice(max(sr - k, 0), sr + k + 1), slice(max(sc - k, 0), sc + k + 1))
        saved = cost[window].copy()
        reach_m = max(goal_radius_m - 0.75 * self.res_m, 0.75 * self.res_m)  # a cell centre safely inside
        if self._search is None:  # the search's per-cell tables, kept between plans (reset as used)
            self._search = (np.full(self.n * self.n, np.inf), np.full(self.n * self.n, -1, np.int64),
                            np.empty(self.n * self.n, np.int64))
        try:
            near = cost[window]
            near[~np.isfinite(near) & (self.grid[window] != BLOCKED)] = 8.0
            cost[sr, sc] = min(cost[sr, sc], 1.0)
            flat = astar_kernel()(cost, sr, sc, gr, gc, (goal[0] - self.x0) / self.res_m,
                                   (goal[1] - self.z0) / self.res_m, reach_m / self.res_m, max_expansions,
                                   *self._search)
        finally:
            cost[window] = saved
        if not len(flat):
            return None
        cells = [(int(i) // self.n, int(i) % self.n) for i in flat]
        return _simplify([self.centre(r, c) for r, c in cells], self, cost)


def _changed(a: np.ndarray, b: np.ndarray) -> tuple[tuple[int, int] | None, tuple[int, int] | None]:
    """First and last rows, and first and last columns, where ``a`` and ``b`` differ (``None``
    when they do not). The columns may come out up to 7 wider than the change: the uint8 maps
    are compared 8 cells at a time, as uint64 (a full-map comparison per step was the costliest
    part of the planner)."""
    if a.shape[1] % 8 == 0 and a.flags.c_contiguous and b.flags.c_contiguous:
        changed = a.view(np.uint64) != b.view(np.uint64)
        rows = np.flatnonzero(changed.any(axis=1))
        if rows.size == 0:
            return None, None
        groups = np.flatnonzero(changed[rows[0]:rows[-1] + 1].any(axis=0))
        return (int(rows[0]), int(rows[-1])), (int(groups[0]) * 8, int(groups[-1]) * 8 + 7)
    changed = a != b
    rows, cols = np.flatnonzero(changed.any(axis=1)), np.flatnonzero(changed.any(axis=0))
    if rows.size == 0:
        return None, None
    return (int(rows[0]), int(rows[-1])), (int(cols[0]), int(cols[-1]))


def _sample_xz(a: tuple[float, float], b: tuple[float, float], step: float) -> tuple[np.ndarray, np.ndarray]:
    """Points along the segment ``a``-``b`` at most ``step`` apart, both ends included."""
    n = max(1, int(math.ceil(math.dist(a, b) / step)))
    i = np.arange(n + 1)
    return a[0] + (b[0] - a[0]) * i / n, a[1] + (b[1] - a[1]) * i / n


def _samples(a: tuple[float, float], b: tuple[float, float], step: float):
    xs, zs = _sample_xz(a, b, step)
    return zip(xs.tolist(), zs.tolist())


def _simplify(points: list[tuple[float, float]], grid: LocalMap, cost: np.ndarray) -> list[tuple[float, float]]:
    """Drop waypoints while the straight line between the kept ones stays on passable cells (of ``cost``)."""
    if len(points) <= 2:
        return points[1:] if len(points) == 2 else points

    def clear(a, b) -> bool:  # passable: clear of known obstacles, or walked (the body fitted there)
        rows, cols = grid.cells_along(a, b)
        if rows is None:
            return False
        return bool((np.isfinite(cost[rows, cols]) | (grid.grid[rows, cols] == WALKED)).all())

    out, anchor = [], points[0]
    i = 1
    while i < len(points):
        j = i
        while j + 1 < len(points) and clear(anchor, points[j + 1]):
            j += 1
        out.append(points[j])
        anchor = points[j]
        i = j + 1
    return out
