"""Barriers an injection puts down: across a narrow passage, in a ring that shuts a target off
from the spawn, or in a tall row beside a target that hides one of its sides.

Pure geometry on a :class:`~exploreai.evaluation.inject_scene.SceneState`'s grids: a line of
barriers is laid across each stretch of free cells it crosses, with gaps under a walker's width
(two grown footprints touch), and the caller checks what the line really does by flood fill.
"""

from __future__ import annotations

import itertools
import random
from dataclasses import dataclass
from typing import Iterator

import numpy as np

from ..world.layout import BODY_RADIUS_M, Placement, footprint, local_bounds
from .inject_scene import SceneState, footprint_cells, grown_mask

__all__ = ["Barrier", "PIECES", "fit", "enclosure", "passages", "box_in", "overlaps"]


@dataclass(frozen=True)
class Barrier:
    """A barrier object to add: ``variant`` (crates, fence) standing at ``(x_m, z_m)`` turned ``yaw_deg``."""

    variant: str
    x_m: float
    z_m: float
    yaw_deg: float

    def placement(self, object_id: str = "what-if") -> Placement:
        return Placement(object_id, "barrier", self.variant, self.x_m, 0.0, self.z_m, self.yaw_deg, 0)


@dataclass(frozen=True)
class Piece:
    variant: str
    turned: bool  # laid across the line (its local x perpendicular to it)
    along_m: float
    depth_m: float


def _piece(variant: str, turned: bool) -> Piece:
    lo, hi = local_bounds("barrier", variant)
    w, d = float(hi[0] - lo[0]), float(hi[2] - lo[2])
    return Piece(variant, turned, d if turned else w, w if turned else d)


#: fence along a line (2 m), crates along it (1.2 m), crates across it (0.82 m)
PIECES: tuple[Piece, ...] = (_piece("fence", False), _piece("crates", False), _piece("crates", True))
_GAPS_M = (0.03, 0.4)  # gaps a line leaves: under 0.5 m (two body radii), a walker cannot pass


def fit(length_m: float, pieces: tuple[Piece, ...], gaps_m: tuple[float, float] = _GAPS_M,
        max_pieces: int = 4) -> tuple[tuple[Piece, ...], float] | None:
    """The fewest pieces (then the smallest gaps) that span ``length_m`` with every gap, the two ends'
    included, within ``gaps_m``; None when no mix does."""
    best = None
    for counts in itertools.product(range(max_pieces + 1), repeat=len(pieces)):
        n = sum(counts)
        if not 1 <= n <= max_pieces:
            continue
        used = sum(c * p.along_m for c, p in zip(counts, pieces))
        gap = (length_m - used) / (n + 1)
        if gaps_m[0] <= gap <= gaps_m[1] and (best is None or (n, gap) < best[:2]):
            best = (n, gap, tuple(p for c, p in zip(counts, pieces) for _ in range(c)))
    return None if best is None else (best[2], best[1])


def _lay(axis: str, fixed: float, start: float, pieces: tuple[Piece, ...], gap: float) -> list[Barrier]:
    """Pieces in a row along ``axis`` (``x``: a line of constant z = ``fixed``) from ``start``."""
    out, cursor = [], start + gap
    for p in pieces:
        centre = cursor + p.along_m / 2
        yaw = (90.0 if p.turned else 0.0) if axis == "x" else (0.0 if p.turned else 90.0)
        x, z = (centre, fixed) if axis == "x" else (fixed, centre)
        out.append(Barrier(p.variant, round(float(x), 3), round(float(z), 3), yaw))
        cursor += p.along_m + gap
    return out


def _runs(blocked: np.ndarray, state: SceneState, axis: str, fixed: float, lo: float,
          hi: float) -> list[tuple[float, float]]:
    """Stretches a walker could cross the line on, as the raw gaps to fill: a stretch that ends on
    a grown obstacle ends a body radius further; one that reaches the line's end stops there."""
    step = state.grid.res_m / 2
    ts = np.arange(lo, hi + 1e-9, step)
    free = []
    for t in ts:
        x, z = (t, fixed) if axis == "x" else (fixed, t)
        r, c = state.grid.cell(x, z)
        inside = 0 <= r < blocked.shape[0] and 0 <= c < blocked.shape[1]
        free.append(inside and not blocked[r, c])
    out, i = [], 0
    while i < len(ts):
        if not free[i]:
            i += 1
            continue
        j = i
        while j + 1 < len(ts) and free[j + 1]:
            j += 1
        a = lo if i == 0 else float(ts[i]) - BODY_RADIUS_M
        b = hi if j == len(ts) - 1 else float(ts[j]) + BODY_RADIUS_M
        out.append((a, b))
        i = j + 1
    return out


def overlaps(state: SceneState, barriers: list[Barrier]) -> bool:
    """Does any barrier stand on a wall, an object or outside the bounds (to within a cell)?"""
    x0, z0, x1, z1 = state.spec.bounds
    for b in barriers:
        quad = footprint(b.placement())
        if quad[:, 0].min() < x0 or quad[:, 0].max() > x1 or quad[:, 1].min() < z0 or quad[:, 1].max() > z1:
            return True
        window, mask = footprint_cells(state.grid, quad)
        if mask.size and (state.raw[window] & mask).any():
            return True
    return False


def _seal(state: SceneState, blocked: np.ndarray, axis: str, fixed: float, lo: float, hi: float,
          pieces: tuple[Piece, ...]) -> list[Barrier] | None:
    out = []
    for a, b in _runs(blocked, state, axis, fixed, lo, hi):
        fitted = fit(b - a, pieces)
        if fitted is None:
            return None
        out += _lay(axis, fixed, a, *fitted)
    return out


def enclosure(state: SceneState, pl: Placement, offset_m: float, max_pieces: int = 6) -> list[Barrier] | None:
    """A ring of barriers ``offset_m`` outside ``pl``'s footprint, wherever a walker could cross it:
    the two lines along z first (past the corners), then the two along x between them."""
    quad = footprint(pl)
    (x0, z0), (x1, z1) = quad.min(0), quad.max(0)
    bx0, bz0, bx1, bz1 = state.spec.bounds
    pieces = tuple(p for p in PIECES if p.depth_m / 2 <= offset_m - 0.05)
    corner = max(p.depth_m for p in pieces) / 2 + 0.05
    lines = [("z", x0 - offset_m, z0 - offset_m - corner, z1 + offset_m + corner),
             ("z", x1 + offset_m, z0 - offset_m - corner, z1 + offset_m + corner),
             ("x", z0 - offset_m, x0 - offset_m, x1 + offset_m), ("x", z1 + offset_m, x0 - offset_m, x1 + offset_m)]
    blocked = state.grid.blocked.copy()
    out: list[Barrier] = []
    for axis, fixed, lo, hi in lines:
        lo_b, hi_b = (bx0, bx1) if axis == "x" else (bz0, bz1)
        fixed_lo, fixed_hi = (bz0, bz1) if axis == "x" else (bx0, bx1)
        if not fixed_lo < fixed < fixed_hi:
            continue
        line = _seal(state, blocked, axis, fixed, max(lo, lo_b), min(hi, hi_b), pieces)
        if line is None or len(out) + len(line) > max_pieces or overlaps(state, line):
            return None
        out += line
        blocked |= grown_mask(state.grid, [b.placement() for b in line])
    return out or None


def passages(state: SceneState, rng: random.Random, limit: int = 30) -> Iterator[list[Barrier]]:
    """Single barriers at narrow places (free cells on the ridge of the free space, under 0.45 m
    from an obstacle), beside and across each, in ``rng``'s order."""
    import cv2

    res = state.grid.res_m
    clear = cv2.distanceTransform(state.reach.astype(np.uint8), cv2.DIST_L2, 5) * res
    ridge = state.reach & (clear >= cv2.dilate(clear, np.ones((3, 3), np.uint8)) - 1e-6) & (clear <= 0.45)
    cells = [tuple(int(v) for v in rc) for rc in np.argwhere(ridge)]
    rng.shuffle(cells)
    seen: set[tuple[float, float]] = set()
    for r, c in cells:
        x, z = state.grid.origin[0] + (c + 0.5) * res, state.grid.origin[1] + (r + 0.5) * res
        key = (round(x / 0.5), round(z / 0.5))
        if key in seen:
            continue
        seen.add(key)
        if len(seen) > limit:
            return
        for variant, yaw, (dx, dz) in itertools.product(("crates", "fence"), (0.0, 90.0),
                                                      ((0, 0), (0.5, 0), (-0.5, 0), (0, 0.5), (0, -0.5))):
            b = Barrier(variant, round(float(x + dx), 3), round(float(z + dz), 3), yaw)
            if not overlaps(state, [b]):
                yield [b]


def box_in(state: SceneState, pl: Placement, bearing_deg: float, gap_m: float, crates: int) -> list[Barrier] | None:
    """A row of ``crates`` crates (taller than the eye) ``gap_m`` off ``pl``'s footprint on the compass
    side nearest ``bearing_deg``, centred on that side: the side cannot be seen or stood at."""
    quad = footprint(pl)
    (x0, z0), (x1, z1) = quad.min(0), quad.max(0)
    piece = PIECES[1]
    k = round(bearing_deg / 90.0) % 4  # 0 north, 1 east, 2 south, 3 west
    off = gap_m + piece.depth_m / 2
    length = crates * piece.along_m + (crates + 1) * 0.03
    if k in (0, 2):
        axis, fixed, centre = "x", (z1 + off if k == 0 else z0 - off), (x0 + x1) / 2
    else:
        axis, fixed, centre = "z", (x1 + off if k == 1 else x0 - off), (z0 + z1) / 2
    row = _lay(axis, fixed, centre - length / 2, (piece,) * crates, 0.03)
    return None if overlaps(state, row) else row
