"""Complete exploration of Freedoom's MAP01-MAP03, scored against their frozen manifests.

    python benchmarks/doom_maps.py [--maps MAP01 MAP02 MAP03] [--seeds 0 1 2 --jitter]
                                   [--detector yolo|oracle] [--jobs 2] [--out runs/doom] [--json]

One run per (map, seed): ``exploreai.explore`` on ``doom:freedoom2/MAPnn`` (640x360, depth, the
rules brain, 30 scan cycles, 6,000 steps), scored by heading against ``manifests/freedoom2/`` (a
Doom run's views cannot be re-rendered against ground truth: every Doom figure is heading-only).
``--jitter``: each seed's start is walked up to 0.5 m along x and z from the spawn and turned up to
30° (``exploreai.evaluation.jitter``; without it, the seed changes nothing: no monsters, no
randomness left). Reports per run object completeness, traces, steps and wall time, then per map
and over the maps the mean and the min-max over seeds. Only MAP01-MAP03: the other maps stay
untouched for later evaluation (issue 22).
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

MANIFESTS = Path(__file__).resolve().parent.parent / "manifests" / "freedoom2"


def run_one(job: dict) -> dict:
    import exploreai  # noqa: F401  (the offline environment first)
    from exploreai.doom.app import DoomApp
    from exploreai.evaluation.jitter import SPAWN_JITTER
    from exploreai.runner import explore

    t0 = time.perf_counter()
    app = DoomApp(f"freedoom2/{job['map']}", width=640, height=360, depth=True,
                  **(SPAWN_JITTER if job["jitter"] else {}))
    try:
        result = explore(app, out=job["out"], detector=job["detector"], video=False, replace=True, seed=job["seed"],
                         manifest=MANIFESTS / f"{job['map']}.yaml")
    finally:
        app.close()
    s = result.score.summary()
    return {"map": job["map"], "seed": job["seed"], "jitter": job["jitter"], "targets": s["targets"],
            "completed": s["completed"], "object": s["object"], "traces": s["traces"], "steps": result.steps,
            "wall_s": round(time.perf_counter() - t0, 1)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--maps", nargs="+", default=["MAP01", "MAP02", "MAP03"], choices=["MAP01", "MAP02", "MAP03"])
    ap.add_argument("--seeds", nargs="+", type=int, default=[0])
    ap.add_argument("--jitter", action="store_true", help="walk each seed's start up to 0.5 m and turn it up to 30°")
    ap.add_argument("--detector", default="yolo", choices=("yolo", "oracle"))
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--out", type=Path, default=Path("runs/doom"))
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    jobs = [{"map": m, "seed": s, "jitter": args.jitter, "detector": args.detector,
             "out": str(args.out / f"{m}-{args.detector}-s{s}{'j' if args.jitter else ''}")}
            for m in args.maps for s in args.seeds]
    t0 = time.perf_counter()
    if args.jobs > 1:
        with ProcessPoolExecutor(args.jobs) as pool:
            rows = list(pool.map(run_one, jobs))
    else:
        rows = [run_one(j) for j in jobs]
    wall = time.perf_counter() - t0
    if args.json:
        print(json.dumps({"rows": rows, "wall_s": round(wall, 1)}, indent=2))
        return
    for r in rows:
        print(f"{r['map']} seed {r['seed']}{' jittered' if r['jitter'] else ''}: object {r['object']:.3f} "
              f"({r['completed']} of {r['targets']}), {r['traces']} traces, {r['steps']} steps, {r['wall_s']} s")

    def spread(vals):
        return f"{statistics.mean(vals):.3f} [{min(vals):.3f}-{max(vals):.3f}]"

    for m in args.maps:
        sel = [r for r in rows if r["map"] == m]
        print(f"{m}: object {spread([r['object'] for r in sel])}  steps {statistics.mean(r['steps'] for r in sel):,.0f}")
    per_seed = [sum(r["completed"] for r in rows if r["seed"] == s) for s in args.seeds]
    total = sum(r["targets"] for r in rows if r["seed"] == args.seeds[0])
    print(f"targets completed over the maps, per seed: {per_seed} of {total}; "
          f"mean {statistics.mean(per_seed):.1f}; {args.detector} detector; {wall:.0f} s with {args.jobs} job(s)")


if __name__ == "__main__":
    main()
