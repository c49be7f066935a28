"""Scene layout: where every object stands, its footprint, walls, and the walkable grid.

Pure geometry over a :class:`~exploreai.world.spec.SceneSpec`; :func:`validate_layout`
raises :class:`~exploreai.errors.SceneSpecError` for overlaps, objects outside the bounds
or inside walls, and a spawn point a walker cannot stand on.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..errors import SceneSpecError
from .assets import asset
from .geometry import Part, transform
from .spec import COMPASS, ObjectSpec, SceneSpec

__all__ = [
    "Placement", "WallPiece", "placements", "wall_pieces", "local_parts", "local_bounds",
    "footprint", "OccupancyGrid", "occupancy", "validate_layout", "push_to_wall",
    "BODY_RADIUS_M", "BODY_BAND_M", "GRID_RES_M",
]

BODY_RADIUS_M = 0.25  # the walker's radius
BODY_BAND_M = (0.05, 1.75)  # heights at which geometry blocks a walking body
GRID_RES_M = 0.05
_TOL = 0.01  # metres of slack for touching footprints


@dataclass(frozen=True)
class Placement:
    """An object's world pose. ``instance_id`` is 1-based in spec order (0 = structure)."""

    id: str
    category: str
    variant: str
    x_m: float
    y_m: float
    z_m: float
    yaw_deg: float
    instance_id: int
    group: str | None = None
    support: str | None = None


@dataclass(frozen=True)
class WallPiece:
    """A straight solid stretch of wall between heights ``y0_m`` and ``y1_m``."""

    a: tuple[float, float]
    b: tuple[float, float]
    y0_m: float
    y1_m: float
    thickness_m: float
    material: str


@lru_cache(maxsize=None)
def local_parts(category: str, variant: str) -> tuple[Part, ...]:
    return tuple(asset(category, variant).build())


@lru_cache(maxsize=None)
def local_bounds(category: str, variant: str) -> tuple[np.ndarray, np.ndarray]:
    """``(min_xyz, max_xyz)`` of an asset in its local frame."""
    verts = np.concatenate([p.vertices for p in local_parts(category, variant)])
    return verts.min(0), verts.max(0)


def placements(spec: SceneSpec) -> dict[str, Placement]:
    """Resolve every object's world pose (objects ``on`` others follow their support)."""
    by_id = {o.id: o for o in spec.objects}
    index = {o.id: i + 1 for i, o in enumerate(spec.objects)}
    out: dict[str, Placement] = {}

    def place(obj: ObjectSpec) -> Placement:
        if obj.id in out:
            return out[obj.id]
        if obj.on is None:
            pl = Placement(obj.id, obj.category, obj.variant, obj.position[0], obj.elevation_m, obj.position[1],
                           obj.yaw_deg % 360, index[obj.id], obj.group)
        else:
            sup = place(by_id[obj.on.object])
            level = asset(sup.category, sup.variant).shelf_levels_m[obj.on.level]
            a = math.radians(sup.yaw_deg)
            ox, oz = obj.on.offset
            wx = sup.x_m + ox * math.cos(a) + oz * math.sin(a)
            wz = sup.z_m - ox * math.sin(a) + oz * math.cos(a)
            pl = Placement(obj.id, obj.category, obj.variant, wx, sup.y_m + level + obj.elevation_m, wz,
                           (sup.yaw_deg + obj.yaw_deg) % 360, index[obj.id], obj.group or sup.group, sup.id)
        out[obj.id] = pl
        return pl

    for obj in spec.objects:
        place(obj)
    return out


def world_parts(pl: Placement) -> list[Part]:
    return [transform(p, pl.yaw_deg, (pl.x_m, pl.y_m, pl.z_m)) for p in local_parts(pl.category, pl.variant)]


def footprint(pl: Placement, shrink: float = 0.0) -> np.ndarray:
    """The object's oriented bounding rectangle on the ground, (4, 2) ``(x, z)`` corners."""
    lo, hi = local_bounds(pl.category, pl.variant)
    x0, x1, z0, z1 = lo[0] + shrink, hi[0] - shrink, lo[2] + shrink, hi[2] - shrink
    corners = np.float64([[x0, z0], [x1, z0], [x1, z1], [x0, z1]])
    a = math.radians(pl.yaw_deg)
    c, s = math.cos(a), math.sin(a)
    # local x -> (c, -s), local z -> (s, c) on the (x, z) plane (row vectors)
    rot = np.float64([[c, -s], [s, c]])
    return corners @ rot + np.float64([pl.x_m, pl.z_m])


def wall_pieces(spec: SceneSpec) -> list[WallPiece]:
    """Split each wall path into solid pieces, door gaps and the lintels above them."""
    pieces: list[WallPiece] = []
    for wall in spec.walls:
        start = 0.0
        for a, b in zip(wall.path, wall.path[1:]):
            length = math.dist(a, b)
            if length == 0:
                continue
            ux, uz = (b[0] - a[0]) / length, (b[1] - a[1]) / length

            def at(t: float) -> tuple[float, float]:
                return (a[0] + ux * t, a[1] + uz * t)

            cuts = []
            for door in wall.doors:
                d0, d1 = door.at_m - door.width_m / 2 - start, door.at_m + door.width_m / 2 - start
                if d1 > 0 and d0 < length:
                    cuts.append((max(d0, 0.0), min(d1, length), door.height_m))
            cuts.sort()
            t = 0.0
            for d0, d1, h in cuts:
                if d0 > t:
                    pieces.append(WallPiece(at(t), at(d0), 0.0, wall.height_m, wall.thickness_m, wall.material))
                if h < wall.height_m:
                    pieces.append(WallPiece(at(d0), at(d1), h, wall.height_m, wall.thickness_m, wall.material))
                t = max(t, d1)
            if t < length:
                pieces.append(WallPiece(at(t), at(length), 0.0, wall.height_m, wall.thickness_m, wall.material))
            start += length
    return pieces


def _piece_rect(piece: WallPiece) -> np.ndarray:
    (ax, az), (bx, bz) = piece.a, piece.b
    length = math.dist(piece.a, piece.b)
    nx, nz = -(bz - az) / length * piece.thickness_m / 2, (bx - ax) / length * piece.thickness_m / 2
    return np.float64([[ax + nx, az + nz], [bx + nx, bz + nz], [bx - nx, bz - nz], [ax - nx, az - nz]])


def _overlap(p: np.ndarray, q: np.ndarray) -> bool:
    """Separating-axis test for two convex quads."""
    for poly in (p, q):
        for i in range(4):
            edge = poly[(i + 1) % 4] - poly[i]
            axis = np.float64([-edge[1], edge[0]])
            pa, qa = p @ axis, q @ axis
            if pa.max() <= qa.min() or qa.max() <= pa.min():
                return False
    return True


def _blocks(pl: Placement) -> bool:
    return asset(pl.category, pl.variant).blocks_walking and pl.support is None


@dataclass(frozen=True)
class OccupancyGrid:
    """Cells a walking body's centre cannot occupy (already grown by the body radius)."""

    blocked: np.ndarray  # (rows=z, cols=x) bool
    origin: tuple[float, float]  # world (x, z) of cell (0, 0)'s corner
    res_m: float

    def cell(self, x: float, z: float) -> tuple[int, int]:
        return int((z - self.origin[1]) / self.res_m), int((x - self.origin[0]) / self.res_m)

    def is_free(self, x: float, z: float) -> bool:
        r, c = self.cell(x, z)
        if r < 0 or c < 0 or r >= self.blocked.shape[0] or c >= self.blocked.shape[1]:
            return False
        return not bool(self.blocked[r, c])

    def segment_free(self, a: tuple[float, float], b: tuple[float, float]) -> bool:
        n = max(1, int(math.ceil(math.dist(a, b) / (self.res_m * 0.5))))
        return all(self.is_free(a[0] + (b[0] - a[0]) * i / n, a[1] + (b[1] - a[1]) * i / n) for i in range(n + 1))


def occupancy(spec: SceneSpec, radius_m: float = BODY_RADIUS_M, res_m: float = GRID_RES_M) -> OccupancyGrid:
    """Rasterise walls and furniture in the body's height band, then grow by ``radius_m``."""
    import cv2

    x0, z0, x1, z1 = spec.bounds
    cols, rows = int(math.ceil((x1 - x0) / res_m)), int(math.ceil((z1 - z0) / res_m))
    raw = np.zeros((rows, cols), np.uint8)

    def fill(points_xz: np.ndarray) -> None:
        px = np.round((points_xz - np.float64([x0, z0])) / res_m).astype(np.int32)
        hull = cv2.convexHull(px)
        cv2.fillConvexPoly(raw, hull, 1)

    lo_band, hi_band = BODY_BAND_M
    for pl in placements(spec).values():
        if not _blocks(pl):
            continue
        for part in world_parts(pl):
            ys = part.vertices[:, 1]
            if ys.max() >= lo_band and ys.min() <= hi_band:
                fill(part.vertices[:, [0, 2]].astype(np.float64))
    for piece in wall_pieces(spec):
        if piece.y0_m <= hi_band and piece.y1_m >= lo_band:
            fill(_piece_rect(piece))
    k = int(math.ceil(radius_m / res_m))
    kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * k + 1, 2 * k + 1))
    grown = cv2.dilate(raw, kernel)
    # the bounds are a fence: the body cannot come within its radius of them
    grown[:k, :] = 1
    grown[-k:, :] = 1
    grown[:, :k] = 1
    grown[:, -k:] = 1
    return OccupancyGrid(grown.astype(bool), (x0, z0), res_m)


def validate_layout(spec: SceneSpec) -> OccupancyGrid:
    """Check the geometry of a parsed spec; returns its occupancy grid."""
    objs = {o.id: o for o in spec.objects}
    pls = placements(spec)
    x0, z0, x1, z1 = spec.bounds

    def fail(oid: str, sub: str, problem: str, value: object = None) -> SceneSpecError:
        return SceneSpecError(spec.source, f"{objs[oid].field_path or oid}.{sub}", problem, value)

    floor = [pl for pl in pls.values() if pl.support is None]
    for pl in floor:
        fp = footprint(pl, _TOL)
        if fp[:, 0].min() < x0 or fp[:, 0].max() > x1 or fp[:, 1].min() < z0 or fp[:, 1].max() > z1:
            raise fail(pl.id, "position", f"{pl.id} lies outside the scene bounds {list(spec.bounds)}",
                       [round(pl.x_m, 3), round(pl.z_m, 3)])
    blocking = [pl for pl in floor if _blocks(pl)]
    rects = {pl.id: footprint(pl, _TOL) for pl in blocking}
    for i, a in enumerate(blocking):
        for b in blocking[i + 1:]:
            if _overlap(rects[a.id], rects[b.id]):
                if objs[a.id].field_path.startswith("changes") and not objs[b.id].field_path.startswith("changes"):
                    a, b = b, a  # blame the object a change just placed
                raise fail(b.id, "position", f"{b.id} overlaps {a.id}", [round(b.x_m, 3), round(b.z_m, 3)])
    pieces = [(p, _piece_rect(p)) for p in wall_pieces(spec) if p.y0_m < 1.0]
    for pl in blocking:
        for piece, rect in pieces:
            if _overlap(rects[pl.id], rect):
                raise fail(pl.id, "position", f"{pl.id} intersects the wall from {list(piece.a)} to {list(piece.b)}",
                           [round(pl.x_m, 3), round(pl.z_m, 3)])
    for pl in pls.values():
        if pl.support is None:
            continue
        sup = pls[pl.support]
        lo, hi = local_bounds(sup.category, sup.variant)
        ox, oz = objs[pl.id].on.offset
        if not (lo[0] - _TOL <= ox <= hi[0] + _TOL and lo[2] - _TOL <= oz <= hi[2] + _TOL):
            raise fail(pl.id, "on.offset", f"falls off {sup.id}, whose top spans x {lo[0]:.2f}..{hi[0]:.2f}, "
                                           f"z {lo[2]:.2f}..{hi[2]:.2f}", [ox, oz])
    grid = occupancy(spec)
    sx, sz, _ = spec.spawn
    if not grid.is_free(sx, sz):
        raise SceneSpecError(spec.source, "spawn.position",
                             "a walker cannot stand here (outside the bounds, or within "
                             f"{BODY_RADIUS_M} m of a wall or object)", [sx, sz])
    return grid


def push_to_wall(base: SceneSpec, objects: list[ObjectSpec], obj: ObjectSpec, side: str, source: str,
                 path: str) -> ObjectSpec:
    """Move ``obj`` towards ``side`` until its back touches the nearest wall, facing away from it."""
    import dataclasses

    dx, dz = COMPASS[side]
    yaw = math.degrees(math.atan2(-dx, -dz)) % 360
    moved = dataclasses.replace(obj, yaw_deg=yaw)
    pl = Placement(obj.id, obj.category, obj.variant, obj.position[0], 0.0, obj.position[1], yaw, 0)
    fp = footprint(pl)
    half = float(((fp - np.float64([pl.x_m, pl.z_m])) @ np.float64([dx, dz])).max())
    x0, z0, x1, z1 = base.bounds
    segments = [((x0, z0), (x1, z0), 0.0), ((x1, z0), (x1, z1), 0.0), ((x1, z1), (x0, z1), 0.0),
                ((x0, z1), (x0, z0), 0.0)]
    segments += [(p.a, p.b, p.thickness_m) for p in wall_pieces(base) if p.y0_m < 1.0]
    ox, oz = obj.position
    # rays from points across the object's width (its back edge), so a door gap does not let it through
    px, pz = -dz, dx
    across = float(((fp - np.float64([pl.x_m, pl.z_m])) @ np.float64([px, pz])).max())
    best = math.inf
    for k in np.linspace(-1.0, 1.0, 9):
        sx, sz = ox + px * across * k, oz + pz * across * k
        for (ax, az), (bx, bz), thick in segments:
            # ray (sx, sz) + t (dx, dz) against segment a + u (b - a)
            ex, ez = bx - ax, bz - az
            den = dx * ez - dz * ex
            if abs(den) < 1e-9:
                continue
            t = ((ax - sx) * ez - (az - sz) * ex) / den
            u = ((ax - sx) * dz - (az - sz) * dx) / den
            if t > 0 and -1e-9 <= u <= 1 + 1e-9:
                best = min(best, t - thick / 2)
    if not math.isfinite(best):
        raise SceneSpecError(source, f"{path}.side", f"no wall to the {side} of {obj.id}", side)
    shift = best - half - 0.02
    return dataclasses.replace(moved, position=(ox + dx * shift, oz + dz * shift))
