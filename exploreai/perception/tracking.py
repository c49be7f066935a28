"""From detections to candidate objects: association across frames and position estimates.

Each detection becomes a *sighting*: a bearing ray from the tracked camera pose through the
box, and a point estimate — from the depth image where the app offers one, otherwise from
where the box's bottom edge meets the ground plane (or, for objects that do not stand on the
floor, a range from the box height and the category's typical height). Sightings of the same label whose
points fall close together are one candidate with a stable run-local id. With two or more
bearings far enough apart, an RGB-only candidate's position is re-estimated by least-squares
triangulation of its rays, which also places objects that do not stand on the floor.
"""

from __future__ import annotations

import math
import statistics
from dataclasses import dataclass, field

import numpy as np

from ..app.types import Observation, Pose
from ..rays import Ray, camera_axes, crossing, pixel_ray
from .types import Detection

__all__ = ["Sighting", "Candidate", "Tracker", "HEIGHT_PRIOR_M", "SURFACE_TO_CENTRE_M", "TYPICAL_LENGTH_M", "ELEVATED"]

#: Typical heights of the categories (metres), a tester's common knowledge: used to range a
#: sighting when neither depth nor a ground contact is available.
HEIGHT_PRIOR_M = {"chair": 0.9, "stool": 0.75, "table": 0.75, "sofa": 0.85, "shelf": 1.95, "bottle": 0.3,
                  "glass": 0.17, "bar_counter": 1.05, "cabinet": 1.0, "bed": 0.8, "lamp": 1.0, "plant": 1.0,
                  "tv": 0.6, "picture_frame": 0.65, "car": 1.4, "truck": 2.8, "bus": 3.0, "traffic_cone": 0.55,
                  "traffic_light": 3.8, "bench": 0.8, "tree": 4.0, "hydrant": 0.8, "street_sign": 2.2, "building": 11.0}
#: Typical distance from an object's visible front surface to its centre (metres): about a
#: quarter of length + width. Depth and ground contacts hit the surface; this moves them in.
SURFACE_TO_CENTRE_M = {"chair": 0.25, "stool": 0.18, "table": 0.4, "sofa": 0.6, "shelf": 0.35, "bottle": 0.03,
                       "glass": 0.03, "bar_counter": 0.9, "cabinet": 0.35, "bed": 0.9, "lamp": 0.15, "plant": 0.25,
                       "tv": 0.1, "picture_frame": 0.02, "car": 1.5, "truck": 2.5, "bus": 3.4, "traffic_cone": 0.12,
                       "traffic_light": 0.15, "bench": 0.5, "tree": 0.8, "hydrant": 0.12, "street_sign": 0.05,
                       "building": 3.5}
#: a category's typical length along the floor (metres): what a tester knows of buses and bottles.
#: A run estimates a big object's position from whichever part it saw, so the tolerances scale
#: with it (a bus documented from both ends gives traces metres apart). Unknown categories: 0.5 m.
TYPICAL_LENGTH_M = {
    "chair": 0.6, "stool": 0.4, "sofa": 2.2, "bench": 1.7, "table": 1.0, "shelf": 1.6, "cabinet": 1.4,
    "bar_counter": 3.2, "bed": 2.1, "lamp": 0.45, "plant": 0.6, "tv": 1.1, "picture_frame": 0.9, "bottle": 0.08,
    "glass": 0.08, "car": 4.5, "truck": 6.4, "bus": 11.0, "traffic_cone": 0.45, "traffic_light": 2.3,
    "hydrant": 0.45, "street_sign": 1.0, "tree": 2.6, "building": 8.4, "barrier": 2.0,
}
#: Categories that usually stand on something else or hang on a wall: no ground contact.
ELEVATED = {"bottle", "glass", "tv", "picture_frame"}
#: small objects stand close together (bottles on a shelf, glasses on a counter): merge them only
#: when their estimates nearly coincide, and never by projection into a neighbour's box
SMALL_MERGE_M = {"bottle": 0.12, "glass": 0.12}
#: a box cut by the frame edge and smaller than this share of the frame cannot start a candidate
SLIVER_AREA = 0.02


def _median_point(points: list) -> tuple[float, float, float]:
    """Per-axis median of 3-D points (as ``np.median(..., axis=0)``, without its per-call overhead)."""
    return tuple(float(statistics.median(axis)) for axis in zip(*points))


@dataclass(frozen=True)
class Sighting:
    frame: int  # index of the observation in the tracker's history
    pose: Pose
    detection: Detection
    bearing_xz: tuple[float, float]  # unit ground-plane direction from the camera to the box centre
    point: tuple[float, float, float] | None  # point estimate (depth or ground contact)
    width_m: float  # rough object width from the box and the range
    method: str  # depth | ground | size | none
    frame_size: tuple[int, int]  # (width, height) pixels
    height_m: float = 0.0  # the box's height at its range, when measured (depth or ground) and not cut by the frame


@dataclass
class Candidate:
    """A candidate object: one label, its sightings, a position estimate and score inputs."""

    id: str
    label: str
    sightings: list[Sighting] = field(default_factory=list)
    position: tuple[float, float, float] = (0.0, 0.0, 0.0)
    method: str = "none"  # depth | triangulated | ground | size | none

    @property
    def frames(self) -> set[int]:
        return {s.frame for s in self.sightings}

    @property
    def prominence(self) -> float:
        """Largest box area ratio among its sightings (prom(o) before normalisation)."""
        return max((s.detection.area_ratio(*s.frame_size) for s in self.sightings), default=0.0)

    @property
    def confidence(self) -> float:
        return max((s.detection.confidence for s in self.sightings), default=0.0)

    @property
    def width_m(self) -> float:
        return float(statistics.median([s.width_m for s in self.sightings])) if self.sightings else 0.0

    @property
    def height_m(self) -> float:
        """The object's height as its whole, ranged sightings show it (median); 0 when none does."""
        seen = [s.height_m for s in self.sightings if s.height_m > 0]
        return float(statistics.median(seen)) if seen else 0.0


def box_depth(obs: Observation, box, label: str | None = None) -> float | None:
    """Range (planar depth) of what a box shows: the near quartile of the depth in the box's
    central part (the object, not the background through its gaps); None without depth.

    With the box's ``label``: a thin object (a floor lamp's pole, a street sign's post, a table
    seen past its top) leaves that central part to what lies behind it. Where, row by row,
    something nearer spans the box (the nearest depth of ``THIN_ROW_SHARE`` of the rows of the
    box's middle within half the label's typical length of their median, at least 0.3 m) and the
    central part lies beyond it by more than that length (at least 0.5 m: no one object's surface
    spreads further in depth), the central part shows something else: the rows' median is the
    range. On held-out places (``benchmarks/ranging.py``) lamps were ranged over 0.5 m too far in
    53 % of their boxes by the central part alone and in 17 % this way; street signs in 55 % and 7 %."""
    if obs.depth_m is None:
        return None
    x0, y0, x1, y1 = box
    ix0, ix1 = int(x0 + 0.3 * (x1 - x0)), int(math.ceil(x1 - 0.3 * (x1 - x0)))
    iy0, iy1 = int(y0 + 0.3 * (y1 - y0)), int(math.ceil(y1 - 0.3 * (y1 - y0)))
    patch = obs.depth_m[max(iy0, 0):max(iy1, iy0 + 1), max(ix0, 0):max(ix1, ix0 + 1)]
    finite = patch[np.isfinite(patch)]
    if not finite.size:
        return None
    central = _lower_quartile(finite)
    if label is None:
        return central
    length = max(TYPICAL_LENGTH_M.get(label, 0.5), 0.5)
    rows = _row_nearest(obs.depth_m, box)
    if rows is None or central - rows[0] <= length:
        return central
    near, mins = rows
    return near if np.mean(np.abs(mins - near) <= max(0.3, length / 2)) >= THIN_ROW_SHARE else central


#: the share of a box's middle rows whose nearest depth must agree for a thin object's range. At
#: 0.6, more boxes of trees, plants and shelves took the range of something in front of part of
#: them (``benchmarks/ranging.py``: 17 % of all boxes ranged over 0.5 m too near, against 16 %)
#: while lamps gained (11 % too far, against 17 %)
THIN_ROW_SHARE = 0.8


def _row_nearest(depth: np.ndarray, box) -> tuple[float, np.ndarray] | None:
    """The nearest depth of each row of the box's middle (15-85 % of its height, its whole width)
    where something was measured, and their median; None where no row was."""
    x0, y0, x1, y1 = box
    h, w = depth.shape
    ya, yb = int(y0 + 0.15 * (y1 - y0)), int(math.ceil(y0 + 0.85 * (y1 - y0)))
    xa, xb = max(int(x0), 0), min(int(math.ceil(x1)), w)
    band = depth[max(ya, 0):max(min(yb, h), ya + 1), xa:max(xb, xa + 1)]
    if not band.size:
        return None
    mins = band.min(axis=1)
    mins = mins[np.isfinite(mins)]
    return (float(np.median(mins)), mins) if mins.size else None


def _lower_quartile(a: np.ndarray) -> float:
    """``np.percentile(a, 25)`` (linear interpolation) to the bit, by partitioning instead of
    sorting: a tenth of its cost on a box's depth pixels (called for every detection)."""
    idx = 0.25 * (a.size - 1)
    lo = int(idx)
    hi = min(lo + 1, a.size - 1)
    part = np.partition(a, (lo, hi)) if hi != lo else np.partition(a, lo)
    t = idx - lo
    x, y = part[lo], part[hi]
    diff = y - x  # in the array's dtype, as numpy's interpolation
    return float(x + diff * t) if t < 0.5 else float(y - diff * (1 - t))


class Tracker:
    """Associates detections over a sequence of observations into candidates."""

    def __init__(self, merge_radius_m: float = 0.6, min_parallax_deg: float = 8.0) -> None:
        self.merge_radius_m = merge_radius_m
        self.min_parallax_deg = min_parallax_deg
        self.candidates: list[Candidate] = []
        self.frames = 0
        self._next = 0

    def sighting(self, obs: Observation, det: Detection) -> Sighting:
        w, h = obs.size
        pose = obs.pose
        x0, y0, x1, y1 = det.box
        ray = pixel_ray(pose, (x0 + x1) / 2, (y0 + y1) / 2, w, h, obs.hfov_deg)
        bx, bz = ray[0], ray[2]
        norm = math.hypot(bx, bz) or 1.0
        point, depth, method = None, None, "none"
        if obs.depth_m is not None:
            depth = box_depth(obs, det.box, det.label)
            if depth is not None:
                p = np.array([pose.x_m, pose.y_m, pose.z_m]) + depth * ray
                point = (float(p[0]), float(p[1]), float(p[2]))
                method = "depth"
        if point is None and det.label not in ELEVATED:
            foot = pixel_ray(pose, (x0 + x1) / 2, y1, w, h, obs.hfov_deg)
            if foot[1] < -1e-3:
                s = pose.y_m / -foot[1]
                if s < 200:
                    depth = s
                    point = (pose.x_m + s * foot[0], 0.0, pose.z_m + s * foot[2])
                    method = "ground"
        t = math.tan(math.radians(obs.hfov_deg) / 2)
        if point is None and det.label in HEIGHT_PRIOR_M and y1 - y0 > 1 and y1 < h - 1 and y0 > 1:
            # range from the box height and the category's typical height (box not cut by the frame)
            depth = HEIGHT_PRIOR_M[det.label] / ((y1 - y0) / (w / 2) * t)
            p = np.array([pose.x_m, pose.y_m, pose.z_m]) + depth * ray
            point, method = (float(p[0]), float(p[1]), float(p[2])), "size"
        width = (x1 - x0) / w * 2 * t * depth if depth else 0.0
        # what the object's height is, seen from here (a floor lamp is twice a desk lamp's): only a
        # box the frame does not cut, ranged by depth or by its ground contact (not by a size prior)
        height = (y1 - y0) / (w / 2) * t * depth if depth and method in ("depth", "ground") and y0 > 1 and \
            y1 < h - 1 else 0.0
        if point is not None and method in ("depth", "ground"):
            push = SURFACE_TO_CENTRE_M.get(det.label, 0.0)
            point = (point[0] + push * bx / norm, point[1], point[2] + push * bz / norm)
        return Sighting(self.frames, pose, det, (bx / norm, bz / norm), point, width, method, (w, h), height)

    def update(self, obs: Observation, detections: list[Detection]) -> list[Candidate]:
        """Add one observation's detections; returns the candidates they were assigned to."""
        sightings = [self.sighting(obs, d) for d in detections]
        taken: set[str] = set()
        assigned = []
        order = sorted(range(len(sightings)), key=lambda i: -sightings[i].detection.confidence)
        for i in order:
            s = sightings[i]
            best, best_d = None, math.inf
            for c in self.candidates:
                if c.label != s.detection.label or c.id in taken:
                    continue
                d = self._distance(c, s)
                small = SMALL_MERGE_M.get(s.detection.label)
                radius = max(small or self.merge_radius_m, 0.5 * max(c.width_m, s.width_m))
                if self._truncated(s) or all(self._truncated(x) for x in c.sightings):
                    radius *= 2.5  # cut by the frame edge: the point is off-centre, be lenient
                if d < radius or (small is None and self._projects_into(c, s, obs)):
                    if d < best_d:
                        best, best_d = c, d
            if best is None and self._sliver(s):
                continue  # a sliver cut by the frame edge is no evidence of a new object (the
                # overlapping neighbour frame of a sweep shows it whole); it may support a known one
            if best is None:
                best = Candidate(f"c{self._next:03d}", s.detection.label)
                self._next += 1
                self.candidates.append(best)
            best.sightings.append(s)
            taken.add(best.id)
            self._estimate(best)
            assigned.append(best)
        self.frames += 1
        return assigned

    @staticmethod
    def _truncated(s: Sighting) -> bool:
        x0, y0, x1, y1 = s.detection.box
        w, h = s.frame_size
        return x0 <= 2 or y0 <= 2 or x1 >= w - 2 or y1 >= h - 2

    @staticmethod
    def _sliver(s: Sighting) -> bool:
        x0, y0, x1, y1 = s.detection.box
        w, h = s.frame_size
        return Tracker._truncated(s) and (x1 - x0) * (y1 - y0) < SLIVER_AREA * w * h

    @staticmethod
    def _cut_at_side(s: Sighting) -> bool:
        x0, _, x1, _ = s.detection.box
        return x0 <= 2 or x1 >= s.frame_size[0] - 2

    def _projects_into(self, c: Candidate, s: Sighting, obs: Observation) -> bool:
        """The candidate's centre falls inside the box, at a consistent range (large objects seen in part)."""
        pose = s.pose
        px, py, pz = c.position[0] - pose.x_m, c.position[1] - pose.y_m, c.position[2] - pose.z_m
        (rx, rz), (ux, uy, uz), (fx, fy, fz) = camera_axes(pose)
        depth = px * fx + py * fy + pz * fz
        if depth <= 0.1:
            return False
        w, h = obs.size
        t = math.tan(math.radians(obs.hfov_deg) / 2)
        u = ((px * rx + pz * rz) / depth / t + 1) * w / 2
        v = h / 2 - (px * ux + py * uy + pz * uz) / depth / t * (w / 2)
        x0, y0, x1, y1 = s.detection.box
        mx, my = 0.1 * (x1 - x0), 0.1 * (y1 - y0)
        if not (x0 - mx <= u <= x1 + mx and y0 - my <= v <= y1 + my):
            return False
        if s.point is None:
            return True
        srange = math.hypot(s.point[0] - pose.x_m, s.point[2] - pose.z_m)
        crange = math.hypot(px, pz)
        return abs(srange - crange) < max(1.0, 0.35 * srange)

    def _distance(self, c: Candidate, s: Sighting) -> float:
        if s.point is not None:
            if s.method == "depth" and c.method == "depth" and s.detection.label in SMALL_MERGE_M:
                # small objects stand one above another (bottles on a shelf's rows): with depth
                # both points are 3-D, and only the 3-D distance tells them apart
                return math.dist(c.position, s.point)
            return math.hypot(c.position[0] - s.point[0], c.position[2] - s.point[2])
        # no point: distance of the candidate from the sighting's bearing ray
        px, pz = c.position[0] - s.pose.x_m, c.position[2] - s.pose.z_m
        along = px * s.bearing_xz[0] + pz * s.bearing_xz[1]
        if along <= 0:
            return math.inf
        return abs(px * s.bearing_xz[1] - pz * s.bearing_xz[0])

    def _estimate(self, c: Candidate) -> None:
        """Depth points if any (the nearest sightings'); else triangulated bearings when they
        spread; else ground contacts. Sightings cut by the frame edge are used only while no whole
        one exists."""
        whole = [s for s in c.sightings if not self._truncated(s)]
        sightings = whole or c.sightings
        # depth: the nearest sightings decide (a far one may have hit a door jamb or the edge of
        # what hides the object). A close-up cut by the frame's top or bottom still measures the
        # object; one cut at a side is used only while no other exists (its point is off-centre)
        ranged = [(math.hypot(s.point[0] - s.pose.x_m, s.point[2] - s.pose.z_m), s) for s in c.sightings
                  if s.method == "depth"]
        ranged = [(r, s) for r, s in ranged if not self._cut_at_side(s)] or ranged
        if ranged:
            nearest = min(r for r, _ in ranged)
            near = [s for r, s in ranged if r <= max(2.0, 1.5 * nearest)]
            c.position, c.method = _median_point([s.point for s in near]), "depth"
            return
        tri = self._triangulate(c, sightings)
        if tri is not None:
            c.position, c.method = (tri[0], 0.0, tri[1]), "triangulated"
            return
        for method in ("ground", "size"):
            pts = [s.point for s in sightings if s.method == method]
            if pts:
                c.position, c.method = _median_point(pts), method
                return

    def _triangulate(self, c: Candidate, sightings: list[Sighting] | None = None) -> tuple[float, float] | None:
        """Least-squares intersection of the sightings' ground-plane bearing rays, where they
        spread at least ``min_parallax_deg``."""
        rays = [Ray((s.pose.x_m, s.pose.z_m), s.bearing_xz, math.degrees(math.atan2(*s.bearing_xz)))
                for s in (sightings or c.sightings)]
        found = crossing(rays, min_spread_deg=self.min_parallax_deg)
        return found.xz if found is not None else None
