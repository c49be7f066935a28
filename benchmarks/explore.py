"""Complete exploration of the built-in scenes, scored against their frozen manifests.

    python benchmarks/explore.py [--scenes bar cabin ...] [--detector yolo|oracle]
                                 [--ablate none planning multiview recording verification]
                                 [--width 640 --height 360] [--out runs/bench] [--json]

One run per (scene, ablation): object / view / path / log completeness, traces, steps and wall
time, then the macro average per ablation. Acceptance (issue 5): with the shipped YOLO detector
and the rules brain, macro object and view >= 0.95 (cabin >= 0.90 / 0.85), path and log >= 0.95.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path

from exploreai.app import Timed, make
from exploreai.perception import TimedDetector
from exploreai.runner import explore, make_detector

SCENES = ("bar", "cabin", "living-room", "road", "city", "parking")
#: two target-exploration queries per scene (issue 5: every query-relevant target completed)
QUERIES = {
    "bar": ("check the shelf bottles", "look at the table sets"),
    "cabin": ("inspect the chairs", "check the lamps and plants"),
    "living-room": ("inspect the sofa and the armchairs", "look at the tv and the paintings"),
    "road": ("inspect cars", "check the traffic cones and the hydrant"),
    "city": ("inspect the trees", "look at the buildings"),
    "parking": ("inspect cars", "check the trucks and buses"),
}
KEYS = ("object", "view", "path", "log")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenes", nargs="+", default=list(SCENES))
    ap.add_argument("--detector", default="yolo", choices=("yolo", "oracle"))
    ap.add_argument("--ablate", nargs="+", default=["none"],
                    help="none and/or hooks to switch off: planning multiview recording verification")
    ap.add_argument("--width", type=int, default=640)
    ap.add_argument("--height", type=int, default=360)
    ap.add_argument("--cycles", type=int, default=30, help="a cap on scan cycles (0: none)")
    ap.add_argument("--budget", type=int, default=6000, help="the step budget (a hard cap)")
    ap.add_argument("--ungrouped", action="store_true")
    ap.add_argument("--rgb-only", action="store_true", help="do not use the depth image")
    ap.add_argument("--out", type=Path, default=Path("runs/bench"))
    ap.add_argument("--targets", action="store_true", help="target exploration: the two QUERIES of each scene")
    ap.add_argument("--video", action="store_true", help="also write each run's 5 FPS video (as `explore` does)")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    if args.targets:
        return target_runs(args)

    rows = []
    for ablation in args.ablate:
        for scene in args.scenes:
            folder = args.out / f"{scene}-{args.detector}-{ablation}"
            t0 = time.perf_counter()
            # time the app (rendering) and the detector separately; the rest is the engine itself
            # (planning, tracking, EKB records, PNG and video writing)
            world = make(f"world:{scene}", width=args.width, height=args.height, depth=not args.rgb_only)
            app, detector = Timed(world), TimedDetector(make_detector(args.detector, world))
            try:
                result = explore(app, out=folder, detector=detector, grouped=not args.ungrouped,
                                 ablate=None if ablation == "none" else ablation, max_scan_cycles=args.cycles or None,
                                 step_budget=args.budget, video=args.video, replace=True)
            finally:
                world.close()
            wall = time.perf_counter() - t0
            s = result.summary()
            views = sum(t.views_captured for t in result.score.detail)
            row = {"scene": scene, "ablate": ablation, **{k: s[k] for k in KEYS}, "targets": s["targets"],
                   "completed": s["completed"], "traces": s["traces"], "steps": s["steps"],
                   "wall_s": round(wall, 1), "render_s": round(app.seconds, 1), "detect_s": round(detector.seconds, 1),
                   "engine_s": round(wall - app.seconds - detector.seconds, 1), "frames": app.calls,
                   "detections": detector.calls, "views": views,
                   "frames_per_view": round(app.calls / views, 1) if views else None}
            rows.append(row)
            if not args.json:
                print(" ".join(f"{k}={v}" for k, v in row.items()), flush=True)
    macro, timing = {}, {}
    for ablation in args.ablate:
        mine = [r for r in rows if r["ablate"] == ablation]
        macro[ablation] = {k: round(statistics.mean(r[k] for r in mine), 4) for k in KEYS}
        wall = sum(r["wall_s"] for r in mine)
        views = sum(r["views"] for r in mine)
        timing[ablation] = {"wall_s": round(wall, 1), **{f"{k}_share": round(sum(r[f"{k}_s"] for r in mine) / wall, 3)
                                                         for k in ("render", "detect", "engine")},
                            "frames_per_view": round(sum(r["frames"] for r in mine) / views, 1) if views else None}
    report = {"detector": args.detector, "resolution": [args.width, args.height], "grouped": not args.ungrouped,
              "depth": not args.rgb_only, "video": args.video, "runs": rows, "macro": macro, "timing": timing}
    if args.json:
        print(json.dumps(report, indent=2))
        return
    print(f"macro over {len(args.scenes)} scenes ({args.detector} detector):")
    for ablation, m in macro.items():
        print(f"  {ablation:<13} " + "  ".join(f"{k} {m[k]:.3f}" for k in KEYS))
    for ablation, t in timing.items():
        print(f"  {ablation:<13} wall {t['wall_s']:.0f} s  render {t['render_share']:.0%}  detect "
              f"{t['detect_share']:.0%}  engine {t['engine_share']:.0%}  frames per credited view {t['frames_per_view']}")


def target_runs(args) -> None:
    rows = []
    for scene in args.scenes:
        for k, query in enumerate(QUERIES[scene]):
            folder = args.out / f"{scene}-{args.detector}-target{k}"
            result = explore(scene, out=folder, task=f"target:{query}", detector=args.detector, width=args.width,
                             height=args.height, max_scan_cycles=args.cycles or None, step_budget=args.budget, video=False,
                             depth=not args.rgb_only, replace=True)
            s = result.summary()
            row = {"scene": scene, "query": query, "categories": result.ekb.run.get("targetCategory"),
                   **{key: s[key] for key in KEYS}, "targets": s["targets"], "completed": s["completed"],
                   "all_completed": s["completed"] == s["targets"], "traces": s["traces"], "steps": s["steps"]}
            rows.append(row)
            if not args.json:
                print(" ".join(f"{key}={v}" for key, v in row.items()), flush=True)
    report = {"detector": args.detector, "runs": rows, "all_completed": sum(r["all_completed"] for r in rows),
              "queries": len(rows)}
    print(json.dumps(report, indent=2) if args.json else
          f"{report['all_completed']}/{len(rows)} queries with every query-relevant target completed")


if __name__ == "__main__":
    main()
