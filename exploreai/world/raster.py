"""A z-buffer rasteriser that answers the same question as the ray cast, faster.

For every pixel of a pinhole camera it finds the nearest triangle hit by the ray through the
pixel's centre and that ray's parameter: the planar depth (the renderer's rays have a forward
part of 1). That is what open3d's Embree ``cast_rays`` answers for the renderer's ray tensor,
and this module reproduces it by projecting triangles instead of tracing rays:

1. each triangle goes to camera space, is clipped against a near plane 1 mm ahead (a triangle
   reaching behind the camera leaves at most a quad, i.e. two triangles) and is projected;
2. a row band of the image at a time (the bands run in parallel) fills, per triangle and row, the
   pixel centres inside its three edges, keeping the one whose inverse depth, exact from the
   triangle's plane and the pixel's ray, is largest.

The scenes have a few thousand triangles and most cover a few pixels, so this is several times
cheaper than one ray per pixel through a BVH. Pixel centres that fall exactly on a shared edge
may go to either neighbour, as with any caster. ``tests/test_render.py`` checks agreement with
the Embree reference.
"""

from __future__ import annotations

import math

import numpy as np

from .kernels import compiled

__all__ = ["rasterise", "face_normals"]

prange = range  # numba.prange once a kernel is compiled (see kernels.compiled)

NEAR_M = 1e-3
_MISS = np.uint32(0xFFFFFFFF)
_BAND = 24  # image rows per parallel work item


def face_normals(vertices: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Unit normals ``(M, 3)`` float32 of the triangles (zero for degenerate ones)."""
    v = vertices.astype(np.float64)
    tri = triangles.astype(np.int64)
    n = np.cross(v[tri[:, 1]] - v[tri[:, 0]], v[tri[:, 2]] - v[tri[:, 0]])
    length = np.linalg.norm(n, axis=1, keepdims=True)
    return np.where(length > 0, n / np.where(length > 0, length, 1.0), 0.0).astype(np.float32)


def rasterise(vertices: np.ndarray, triangles: np.ndarray, normals: np.ndarray, basis: np.ndarray,
              origin: np.ndarray, width: int, height: int, hfov_deg: float,
              t_hit: np.ndarray, prim: np.ndarray) -> None:
    """Fill ``t_hit`` ``(H, W)`` float32 (planar depth, inf for a miss) and ``prim`` ``(H, W)``
    uint32 (triangle index, 0xFFFFFFFF for a miss) for a camera at ``origin`` whose rows of
    ``basis`` are its right, up and forward unit vectors."""
    focal = (width / 2) / math.tan(math.radians(hfov_deg) / 2)
    setup = compiled(_setup)
    fill = compiled(_fill)
    m = len(triangles)
    screen = np.empty((2 * m, 3, 2), np.float64)
    plane = np.empty((2 * m, 3), np.float64)  # inverse depth = a*j + b*i + c at pixel (i, j)
    box = np.empty((2 * m, 4), np.int32)  # i0, i1, j0, j1 (inclusive); i0 > i1 when empty
    setup(vertices, triangles, normals, basis.astype(np.float64), origin.astype(np.float64), focal,
          width, height, screen, plane, box)
    inv = np.zeros((height, width), np.float32)
    prim.fill(_MISS)
    fill(screen, plane, box, inv, prim, _BAND)
    with np.errstate(divide="ignore"):
        np.divide(1.0, inv, out=t_hit)


def _setup(vertices, triangles, normals, basis, origin, focal, width, height,
           screen, plane, box):  # pragma: no cover - runs compiled
    """Per triangle: camera space, near clip, projection, screen box and the inverse-depth plane.

    Slot ``2k`` holds triangle ``k`` (or the first half of its clipped quad), slot ``2k+1`` the
    second half or nothing.
    """
    m = triangles.shape[0]
    cx, cy = width / 2.0, height / 2.0
    for k in prange(m):
        box[2 * k, 0] = 1
        box[2 * k, 1] = 0
        box[2 * k + 1, 0] = 1
        box[2 * k + 1, 1] = 0
        cam = np.empty((3, 3))
        for a in range(3):
            v = triangles[k, a]
            px = vertices[v, 0] - origin[0]
            py = vertices[v, 1] - origin[1]
            pz = vertices[v, 2] - origin[2]
            for r in range(3):
                cam[a, r] = basis[r, 0] * px + basis[r, 1] * py + basis[r, 2] * pz
        if cam[0, 2] < NEAR_M and cam[1, 2] < NEAR_M and cam[2, 2] < NEAR_M:
            continue
        # plane n.c = d in camera space; the pixel ray is (X, Y, 1) with X = (j + .5 - cx) / f,
        # Y = (cy - i - .5) / f, so 1/t = (nx X + ny Y + nz) / d is linear in (i, j)
        nx = basis[0, 0] * normals[k, 0] + basis[0, 1] * normals[k, 1] + basis[0, 2] * normals[k, 2]
        ny = basis[1, 0] * normals[k, 0] + basis[1, 1] * normals[k, 1] + basis[1, 2] * normals[k, 2]
        nz = basis[2, 0] * normals[k, 0] + basis[2, 1] * normals[k, 1] + basis[2, 2] * normals[k, 2]
        d = nx * cam[0, 0] + ny * cam[0, 1] + nz * cam[0, 2]
        if abs(d) < 1e-12:
            continue  # the plane passes through the camera: seen edge-on
        a_j = nx / focal / d
        b_i = -ny / focal / d
        c0 = (nx * (0.5 - cx) / focal + ny * (cy - 0.5) / focal + nz) / d
        # Sutherland-Hodgman against z >= NEAR_M: up to 4 vertices
        poly = np.empty((4, 3))
        n_out = 0
        for a in range(3):
            b = (a + 1) % 3
            za, zb = cam[a, 2], cam[b, 2]
            if za >= NEAR_M:
                for r in range(3):
                    poly[n_out, r] = cam[a, r]
                n_out += 1
            if (za >= NEAR_M) != (zb >= NEAR_M):
                s = (NEAR_M - za) / (zb - za)
                for r in range(3):
                    poly[n_out, r] = cam[a, r] + s * (cam[b, r] - cam[a, r])
                n_out += 1
        for half in range(n_out - 2):
            slot = 2 * k + half
            i0, i1, j0, j1 = 1e30, -1e30, 1e30, -1e30
            for q in range(3):
                src = 0 if q == 0 else half + q
                sx = poly[src, 0] / poly[src, 2] * focal + cx
                sy = cy - poly[src, 1] / poly[src, 2] * focal
                screen[slot, q, 0] = sx
                screen[slot, q, 1] = sy
                j0, j1 = min(j0, sx), max(j1, sx)
                i0, i1 = min(i0, sy), max(i1, sy)
            # pixel (i, j) has its centre at (j + .5, i + .5)
            lo_i = max(int(math.ceil(i0 - 0.5)), 0)
            hi_i = min(int(math.floor(i1 - 0.5)), height - 1)
            lo_j = max(int(math.ceil(j0 - 0.5)), 0)
            hi_j = min(int(math.floor(j1 - 0.5)), width - 1)
            if lo_i > hi_i or lo_j > hi_j:
                continue
            box[slot, 0], box[slot, 1], box[slot, 2], box[slot, 3] = lo_i, hi_i, lo_j, hi_j
            plane[slot, 0], plane[slot, 1], plane[slot, 2] = a_j, b_i, c0


def _fill(screen, plane, box, inv, prim, band):  # pragma: no cover - runs compiled
    """Row bands in parallel; per triangle and row, the span of pixel centres inside all edges."""
    height, width = inv.shape
    n_slots = screen.shape[0]
    n_bands = (height + band - 1) // band
    for bnd in prange(n_bands):
        r0 = bnd * band
        r1 = min(r0 + band, height) - 1
        for s in range(n_slots):
            if box[s, 0] > box[s, 1] or box[s, 1] < r0 or box[s, 0] > r1:
                continue
            ax, ay = screen[s, 0, 0], screen[s, 0, 1]
            bx, by = screen[s, 1, 0], screen[s, 1, 1]
            qx, qy = screen[s, 2, 0], screen[s, 2, 1]
            area = (bx - ax) * (qy - ay) - (by - ay) * (qx - ax)
            if area == 0.0:
                continue
            sign = 1.0 if area > 0 else -1.0
            pa, pb, pc = plane[s, 0], plane[s, 1], plane[s, 2]
            for i in range(max(box[s, 0], r0), min(box[s, 1], r1) + 1):
                y = i + 0.5
                lo, hi = box[s, 2] + 0.5, box[s, 3] + 0.5
                empty = False
                for e in range(3):
                    ex, ey = screen[s, e, 0], screen[s, e, 1]
                    fx, fy = screen[s, (e + 1) % 3, 0], screen[s, (e + 1) % 3, 1]
                    # sign * ((f - e) x (p - e)) >= 0  <=>  k * x + c >= 0
                    k = -sign * (fy - ey)
                    c = sign * ((fx - ex) * (y - ey) + (fy - ey) * ex)
                    if k > 0:
                        lo = max(lo, -c / k)
                    elif k < 0:
                        hi = min(hi, -c / k)
                    elif c < 0:
                        empty = True
                if empty or lo > hi:
                    continue
                j_lo = max(int(math.ceil(lo - 0.5)), box[s, 2])
                j_hi = min(int(math.floor(hi - 0.5)), box[s, 3])
                base = pb * i + pc
                for j in range(j_lo, j_hi + 1):
                    z = pa * j + base
                    if z > inv[i, j]:
                        inv[i, j] = z
                        prim[i, j] = s // 2
