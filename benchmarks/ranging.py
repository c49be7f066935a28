"""Ranging: how far off a box's range is from the object it boxes, per category.

    python benchmarks/ranging.py [--frames 300] [--seed 5] [--json]

Renders frames of held-out places of the wider generator (``training.dataset.HELD_OUT_SEEDS``:
never drawn by the dataset or the generalisation benchmark), poses from ``sample_poses`` (mostly
aimed at an object, 2-28 m off outdoors), 640×360 with depth; for every oracle box (the object's
visible pixels) compares the range ``perception.tracking.box_depth`` gives it with the near
quartile of the object's own pixels' depth: with the box's label (the tracker's, since session 29:
a thin object's rows) and without it (the box's central part alone, as before). Reports, per
category, the median absolute error and the shares ranged more than 0.5 m too far and too near.
"""

from __future__ import annotations

import argparse
import json
import random
from collections import defaultdict

import numpy as np


def measure(frames: int, seed: int) -> dict:
    import exploreai  # noqa: F401  (the offline environment first)
    from exploreai.app.types import Observation
    from exploreai.oracle import WorldOracle
    from exploreai.perception.tracking import box_depth
    from exploreai.training.dataset import HELD_OUT_SEEDS, frame_boxes, sample_poses
    from exploreai.training.places import KINDS, random_place
    from exploreai.world.app import load_world

    rng = random.Random(seed)
    layout, seen = HELD_OUT_SEEDS["places"] + 500, 0
    errors: dict[str, dict[str, list[float]]] = defaultdict(lambda: defaultdict(list))
    while seen < frames:
        world = load_world(random_place(layout, KINDS[layout % len(KINDS)]))
        oracle = WorldOracle(world, 640, 360)
        instance = {o.id: o.instance_id for o in oracle.objects()}
        for pose in sample_poses(world, rng, min(8, frames - seen)):
            res = oracle.frame(pose)
            seen += 1
            obs = Observation(res.rgb, pose, 90.0, depth_m=res.depth_m)
            for box in frame_boxes(res.instance_ids, oracle):
                own = res.depth_m[(res.instance_ids == instance[box.object_id]) & np.isfinite(res.depth_m)]
                if own.size < 20:
                    continue
                truth = float(np.percentile(own, 25))
                xyxy = (box.x0, box.y0, box.x1, box.y1)
                ranged = (("central part", box_depth(obs, xyxy)), ("with label", box_depth(obs, xyxy, box.category)))
                for name, r in ranged:
                    if r is not None:
                        errors[box.category][name].append(r - truth)
                        errors["all"][name].append(r - truth)
        layout += 1
    table = {}
    for cat, by in sorted(errors.items(), key=lambda kv: (kv[0] == "all", kv[0])):
        table[cat] = {"boxes": len(by["central part"])}
        for name, e in by.items():
            a = np.array(e)
            table[cat][name] = {"median_abs_m": round(float(np.median(np.abs(a))), 3),
                                "too_far": round(float(np.mean(a > 0.5)), 3),
                                "too_near": round(float(np.mean(a < -0.5)), 3)}
    return {"frames": seen, "seed": seed, "categories": table}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=300)
    ap.add_argument("--seed", type=int, default=5, help="the pose sampler's seed")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    result = measure(args.frames, args.seed)
    if args.json:
        print(json.dumps(result, indent=1))
        return
    print(f"{result['frames']} frames; range error against the object's own near depth "
          f"(median |error| m, share > 0.5 m too far / too near)")
    print(f"{'category':14s} {'boxes':>5s}  {'central part (before)':>24s}  {'with label':>24s}")
    for cat, row in result["categories"].items():
        cells = [f"{row[n]['median_abs_m']:5.2f} {row[n]['too_far']:5.2f} / {row[n]['too_near']:4.2f}"
                 for n in ("central part", "with label")]
        print(f"{cat:14s} {row['boxes']:5d}  {cells[0]:>24s}  {cells[1]:>24s}")


if __name__ == "__main__":
    main()
