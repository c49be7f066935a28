"""The version an injection builds, one state per change: its spec, walkable grid and the part of
it a walker starting at the spawn can reach, plus the what-if grids the drawers try barriers on.

Every state is parsed from the derived-spec text it would be written as (``parse_spec``) and
checked with ``validate_layout``, so a change that would not load is refused where it is drawn.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import Iterable

import numpy as np
import yaml

from ..world.layout import (BODY_BAND_M, BODY_RADIUS_M, OccupancyGrid, Placement, footprint, occupancy, placements,
                            validate_layout, world_parts)
from ..world.loader import parse_spec
from ..world.spec import SceneSpec

__all__ = ["SceneState", "build", "derived_text", "flow", "connected", "footprint_cells", "grown_mask",
           "reachable", "REACH_MARGIN_M", "SOURCE"]

#: a target is reachable when the walker can stand this close to its footprint (the explorer's
#: approach margin: ``ExplorerConfig.approach_margin_m``)
REACH_MARGIN_M = 0.9
SOURCE = "<inject>"  # what errors name while a version is being built


def flow(value: object) -> str:
    """One YAML flow-style line (``{object: stool_3, to: [1.5, 2.0]}``; a scalar quoted only if it must be)."""
    if isinstance(value, (dict, list, tuple)):
        return yaml.safe_dump(value, default_flow_style=True, sort_keys=False, width=10**6).strip()
    return flow([value])[1:-1]


def derived_text(base: str, version: str, changes: Iterable[dict], title: str = "",
                 comments: Iterable[str] = ()) -> str:
    """A derived spec in the scene format: ``base``, ``version``, ``title`` and one change a line."""
    lines = [f"# {c}" for c in comments]
    lines += [f"base: {flow(base)}", f"version: {flow(version)}"]
    if title:
        lines.append(f"title: {flow(title)}")
    body = [f"  - {flow(c)[1:-1]}" for c in changes]
    lines += ["changes:" + ("" if body else " []")] + body
    return "\n".join(lines) + "\n"


def connected(blocked: np.ndarray, grid: OccupancyGrid, spawn: tuple[float, float]) -> np.ndarray:
    """Free cells 4-connected to the spawn's cell (what ``draft_manifest`` calls walkable)."""
    import cv2

    free = (~blocked).astype(np.uint8)
    r, c = grid.cell(*spawn)
    if not (0 <= r < free.shape[0] and 0 <= c < free.shape[1]) or not free[r, c]:
        return np.zeros_like(blocked)
    _, labels = cv2.connectedComponents(free, connectivity=4)
    return labels == labels[r, c]


@dataclass(frozen=True)
class SceneState:
    """The base plus the changes drawn so far. ``views`` caches each target's reachable sides in
    this state (filled by whoever computes them; a state's views never change)."""

    base: str  # what ``base:`` names while building: a built-in ref or an absolute path
    changes: tuple[dict, ...]
    spec: SceneSpec
    grid: OccupancyGrid
    views: dict = field(default_factory=dict, compare=False, repr=False)

    @cached_property
    def reach(self) -> np.ndarray:
        return connected(self.grid.blocked, self.grid, self.spec.spawn[:2])

    @cached_property
    def raw(self) -> np.ndarray:
        """Cells under walls and blocking furniture (grown by one cell: a what-if barrier that keeps
        off them does not overlap anything)."""
        return occupancy(self.spec, radius_m=self.grid.res_m).blocked

    @cached_property
    def placements(self) -> dict[str, Placement]:
        return placements(self.spec)


def build(base: str, changes: Iterable[dict], version: str = "inject") -> SceneState:
    """Parse and validate ``base`` plus ``changes``; raises :class:`~exploreai.errors.SceneSpecError`."""
    changes = tuple(changes)
    spec = parse_spec(derived_text(base, version, changes), source=SOURCE)
    return SceneState(base, changes, spec, validate_layout(spec))


def _cell_centres(grid: OccupancyGrid, r0: int, r1: int, c0: int, c1: int) -> np.ndarray:
    rows, cols = np.mgrid[r0:r1, c0:c1]
    return np.stack([grid.origin[0] + (cols + 0.5) * grid.res_m, grid.origin[1] + (rows + 0.5) * grid.res_m], -1)


def _quad_distance(points: np.ndarray, quad: np.ndarray) -> np.ndarray:
    """Distance of each (…, 2) point to a convex quad (0 inside)."""
    inside = np.ones(points.shape[:-1], bool)
    best = np.full(points.shape[:-1], np.inf)
    e0, e1 = quad[1] - quad[0], quad[2] - quad[1]
    turn = 1.0 if e0[0] * e1[1] - e0[1] * e1[0] >= 0 else -1.0  # the corners' winding
    for i in range(4):
        a, b = quad[i], quad[(i + 1) % 4]
        ab = b - a
        ap = points - a
        inside &= turn * (ab[0] * ap[..., 1] - ab[1] * ap[..., 0]) >= 0
        t = np.clip((ap @ ab) / max(float(ab @ ab), 1e-12), 0.0, 1.0)
        best = np.minimum(best, np.linalg.norm(ap - t[..., None] * ab, axis=-1))
    return np.where(inside, 0.0, best)


def footprint_cells(grid: OccupancyGrid, quad: np.ndarray, margin_m: float = 0.0) -> tuple[tuple[slice, slice], np.ndarray]:
    """The grid window around ``quad`` and, in it, the cells whose centres lie within ``margin_m`` of it."""
    rows, cols = grid.blocked.shape
    lo, hi = quad.min(0) - margin_m, quad.max(0) + margin_m
    c0 = max(0, int(math.floor((lo[0] - grid.origin[0]) / grid.res_m)))
    c1 = min(cols, int(math.ceil((hi[0] - grid.origin[0]) / grid.res_m)) + 1)
    r0 = max(0, int(math.floor((lo[1] - grid.origin[1]) / grid.res_m)))
    r1 = min(rows, int(math.ceil((hi[1] - grid.origin[1]) / grid.res_m)) + 1)
    window = (slice(r0, max(r0, r1)), slice(c0, max(c0, c1)))
    if r1 <= r0 or c1 <= c0:
        return window, np.zeros((0, 0), bool)
    return window, _quad_distance(_cell_centres(grid, r0, r1, c0, c1), quad) <= margin_m


def reachable(grid: OccupancyGrid, reach: np.ndarray, pls: Iterable[Placement],
              margin_m: float = REACH_MARGIN_M) -> dict[str, bool]:
    """Per placement: can a walker from the spawn (``reach``) stand within ``margin_m`` of its footprint?"""
    out = {}
    for pl in pls:
        window, mask = footprint_cells(grid, footprint(pl), margin_m)
        out[pl.id] = bool((reach[window] & mask).any()) if mask.size else False
    return out


def grown_mask(grid: OccupancyGrid, pls: Iterable[Placement], radius_m: float = BODY_RADIUS_M) -> np.ndarray:
    """The cells ``pls`` would block for a walking body: ``occupancy``'s rasterising and growing,
    for a few what-if objects on ``grid`` (growing is a dilation, so it adds to a grid's cells)."""
    import cv2

    raw = np.zeros(grid.blocked.shape, np.uint8)
    origin = np.float64(grid.origin)
    lo_band, hi_band = BODY_BAND_M
    for pl in pls:
        for part in world_parts(pl):
            ys = part.vertices[:, 1]
            if ys.max() >= lo_band and ys.min() <= hi_band:
                px = np.round((part.vertices[:, [0, 2]].astype(np.float64) - origin) / grid.res_m).astype(np.int32)
                cv2.fillConvexPoly(raw, cv2.convexHull(px), 1)
    k = int(math.ceil(radius_m / grid.res_m))
    if k:
        raw = cv2.dilate(raw, cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * k + 1, 2 * k + 1)))
    return raw.astype(bool)
