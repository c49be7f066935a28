"""The target's faces from depth: which way it faces, so the orbit can square up to it.

Angles are relative to the face the target showed when capture began: where the app gives
depth, the visible surface is fitted with a line (RANSAC over the box's middle rows) and the
orbit's sides are squared up to that face, as a tester squares up to an object before
photographing its four sides. Where no face dominates, the corner fit (:func:`square_axis`) finds
the pair of perpendicular directions the surface lines up along.
"""

from __future__ import annotations

import math

import numpy as np

from ..app import Observation
from ..perception import Detection
from ..rays import pixel_ray
from ..sides import heading_to, nearest_quarter

__all__ = ["ANGLED", "ROUND", "surface_points", "face_bearing", "square_axis", "SQUARE_AXIS_CONTRAST", "SIGHT_MASK_DEG"]


def surface_points(obs: Observation, det: Detection) -> np.ndarray | None:
    """Ground-plane points (x, z) of the box's middle rows, from depth: the target's visible surface."""
    if obs.depth_m is None:
        return None
    w, h = obs.size
    x0, y0, x1, y1 = (float(v) for v in det.box)
    if x1 - x0 < 6:
        return None
    us = np.linspace(x0 + 1, x1 - 1, 48)
    pts = []
    for v in np.linspace(y0 + 0.3 * (y1 - y0), y0 + 0.7 * (y1 - y0), 5):
        row = int(min(max(v, 0), h - 1))
        for u in us:
            d = float(obs.depth_m[row, int(min(max(u, 0), w - 1))])
            if math.isfinite(d) and d > 0:
                ray = pixel_ray(obs.pose, u, row, w, h, obs.hfov_deg)
                pts.append((obs.pose.x_m + d * ray[0], obs.pose.z_m + d * ray[2], d))
    if len(pts) < 20:
        return None
    p = np.array(pts)
    near = p[p[:, 2] <= np.percentile(p[:, 2], 60) + 0.3][:, :2]  # the object, not the wall behind it
    return near if len(near) >= 15 else None


#: categories often set at an angle to the walls (a car parked askew, an armchair turned into a
#: corner), where the corner fit is worth its risk; the rest are squared to the walls in built
#: scenes, and a box of theirs often holds other things (a table's chairs, a bed's nightstand)
#: that would line up at a false angle, so for them the Manhattan prior is the better guess
ANGLED = frozenset({"car", "truck", "bus", "chair", "sofa", "bench"})
#: categories whose objects are round (turned any way, they look alike: a floor lamp, a potted plant,
#: a tree, a bottle): which way the maker turned one nobody can see, so a face fitted to one is noise
#: and its views are taken half-way between its sides too (views.diagonal_views)
ROUND = frozenset({"lamp", "plant", "tree", "bottle", "glass", "traffic_cone"})


def face_bearing(obs: Observation, det: Detection, rng_seed: int = 0, corner: bool = True) -> float | None:
    """Compass bearing of the outward normal of one of the target's faces, from depth.

    Back-projects the box's middle rows into the ground plane. One face dominating the view
    (a shelf's front, a car's side seen square on) is fitted with a line by RANSAC. Where none
    dominates (a car seen at its corner shows two faces) and ``corner`` is set, the surface is
    searched for the pair of perpendicular directions its points line up along
    (:func:`square_axis`). The normal returned
    points at the camera. None without depth, or where neither finds a clear answer (a chair's
    legs, a plant, a round bin).
    """
    near = surface_points(obs, det)
    if near is None:
        return None
    rng = np.random.default_rng(rng_seed)
    best, best_n = None, 0
    for _ in range(80):
        i, j = rng.choice(len(near), 2, replace=False)
        d = near[j] - near[i]
        n = np.hypot(*d)
        if n < 0.1:
            continue
        normal = np.array([-d[1], d[0]]) / n
        inliers = np.abs((near[:, 0] - near[i, 0]) * normal[0] + (near[:, 1] - near[i, 1]) * normal[1]) < 0.03
        if inliers.sum() > best_n:
            best_n, best = int(inliers.sum()), inliers
    camera = np.array(obs.pose.xz)
    if best is not None and best_n >= max(20, 0.5 * len(near)):
        pts_in = near[best]
        centre = pts_in.mean(axis=0)
        c = pts_in - centre  # the principal direction in closed form (no LAPACK: its kernels vary by CPU)
        sxx, syy = float(np.sum(c[:, 0] * c[:, 0])), float(np.sum(c[:, 1] * c[:, 1]))
        sxy = float(np.sum(c[:, 0] * c[:, 1]))
        theta = 0.5 * math.atan2(2 * sxy, sxx - syy)
        direction = np.array([math.cos(theta), math.sin(theta)])
        if np.ptp(c[:, 0] * direction[0] + c[:, 1] * direction[1]) >= 0.3:  # a long enough stretch of surface
            normal = np.array([-direction[1], direction[0]])
            if normal[0] * (camera[0] - centre[0]) + normal[1] * (camera[1] - centre[1]) < 0:
                normal = -normal
            return math.degrees(math.atan2(normal[0], normal[1])) % 360
    towards = heading_to(*near.mean(axis=0), *camera)
    axis = square_axis(near, sight_deg=towards) if corner else None
    if axis is None:
        return None
    # of the four normals of that pair of directions, the one facing the camera
    return nearest_quarter(axis, towards)


#: how much more sharply the points line up along the best pair of directions than along a typical one
SQUARE_AXIS_CONTRAST = 1.5


#: bearings this near the line of sight (mod 90°) are no candidates for the corner fit
SIGHT_MASK_DEG = 8.0


def square_axis(points: np.ndarray, bin_m: float = 0.04, sight_deg: float | None = None) -> float | None:
    """The bearing (mod 90°) along which ground points line up with their perpendicular: the
    orientation of an object's box-like footprint seen as one face or as an L of two.

    For every candidate bearing the points are projected on it and on its perpendicular and
    binned at ``bin_m``; points along the object's faces fall in a few bins (a high sum of squared
    counts). None where no bearing stands out (a round object: every bearing looks alike).

    With ``sight_deg`` (the bearing of the line of sight), bearings within ``SIGHT_MASK_DEG`` of it
    (mod 90°) are not candidates: the points one pixel column measures on a slatted or open
    object (a bench's seat and backrest, a chair's legs) lie along the camera's ray, and line up
    along it whatever the object's orientation. A peak there is the camera's, not the object's.
    """
    if len(points) < 15 or np.ptp(points, axis=0).max() < 0.3:
        return None
    angles = np.radians(np.arange(90.0))
    scores = np.empty(len(angles))
    for k, b in enumerate(angles):
        total = 0.0
        for ax in ((math.sin(b), math.cos(b)), (math.cos(b), -math.sin(b))):
            r = points[:, 0] * ax[0] + points[:, 1] * ax[1]
            counts = np.bincount(((r - r.min()) / bin_m).astype(int))
            total += float((counts.astype(float) ** 2).sum())
        scores[k] = total
    allowed = scores.copy()
    if sight_deg is not None:
        off = np.abs((np.arange(90.0) - sight_deg + 45.0) % 90.0 - 45.0)
        allowed[off <= SIGHT_MASK_DEG] = -np.inf
    best = int(np.argmax(allowed))
    if allowed[best] < SQUARE_AXIS_CONTRAST * float(np.median(scores)):
        return None
    return float(best)
