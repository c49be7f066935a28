"""Render cost of the embedded world: both hit backends against the bare Embree ray cast.

    python benchmarks/render.py [--scene bar] [--frames 24] [--json]

For each resolution it renders ``--frames`` poses spread over the scene (several positions,
eight headings each), timing, interleaved, open3d's bare ``cast_rays`` on the renderer's ray
tensor, the full ``Renderer.render`` with the Embree backend, and with the default rasteriser.
Medians in ms per frame. Goal (issue 2): render <= 2x the bare cast; the rasteriser (session 7)
should beat the bare cast itself.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import exploreai  # noqa: F401  (offline environment)
from exploreai.app import Pose
from exploreai.world.app import load_world
from exploreai.world.render import Renderer


def poses(scene: str, n: int) -> list[Pose]:
    world = load_world(scene)
    x0, z0, x1, z1 = world.spec.bounds
    spots = [world.spec.spawn[:2]]
    for fx, fz in ((0.3, 0.3), (0.7, 0.3), (0.5, 0.5), (0.3, 0.7), (0.7, 0.7)):
        x, z = x0 + fx * (x1 - x0), z0 + fz * (z1 - z0)
        if world.grid.is_free(x, z):
            spots.append((x, z))
    out = []
    for i in range(n):
        x, z = spots[i % len(spots)]
        out.append(Pose(x, world.spec.eye_height_m, z, (i * 45.0) % 360, -10.0 if i % 3 == 0 else 0.0))
    return out


def bench(scene: str, width: int, height: int, frames: int, repeats: int) -> dict:
    world = load_world(scene)
    embree = Renderer(world.geometry, width, height, backend="embree")
    raster = Renderer(world.geometry, width, height)
    ps = poses(scene, frames)
    embree.render(ps[0])  # build the BVH, compile the kernels and buffers outside the timing
    raster.render(ps[0])
    o3d = embree._o3d
    cast_ms, embree_ms, raster_ms = [], [], []
    for _ in range(repeats):
        for pose in ps:
            tensor = o3d.core.Tensor(embree.rays(pose).copy())
            t0 = time.perf_counter()
            embree._scene.cast_rays(tensor)
            t1 = time.perf_counter()
            embree.render(pose)
            t2 = time.perf_counter()
            raster.render(pose)
            t3 = time.perf_counter()
            cast_ms.append((t1 - t0) * 1000)
            embree_ms.append((t2 - t1) * 1000)
            raster_ms.append((t3 - t2) * 1000)
    cast, emb, ras = (statistics.median(v) for v in (cast_ms, embree_ms, raster_ms))
    return {"scene": scene, "width": width, "height": height, "frames": len(raster_ms),
            "triangles": int(len(world.geometry.triangles)), "cast_ms": round(cast, 2),
            "embree_render_ms": round(emb, 2), "raster_render_ms": round(ras, 2),
            "embree_ratio": round(emb / cast, 2), "raster_ratio": round(ras / cast, 2)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default="bar")
    ap.add_argument("--frames", type=int, default=24)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    rows = [bench(args.scene, w, h, args.frames, args.repeats) for w, h in ((640, 360), (1280, 720))]
    if args.json:
        print(json.dumps(rows, indent=2))
        return
    print(f"scene {args.scene}: {rows[0]['triangles']} triangles, median of {rows[0]['frames']} frames")
    print(f"{'resolution':>11} {'cast_rays ms':>13} {'embree render':>14} {'raster render':>14} "
          f"{'ratios to cast':>15}  goal <= 2.0")
    for r in rows:
        print(f"{r['width']:>5}x{r['height']:<5} {r['cast_ms']:>13.2f} {r['embree_render_ms']:>14.2f} "
              f"{r['raster_render_ms']:>14.2f} {r['embree_ratio']:>7.2f} {r['raster_ratio']:>7.2f}")

if __name__ == "__main__":
    main()
