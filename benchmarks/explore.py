"""Complete exploration of the built-in scenes, scored against their frozen manifests.

    python benchmarks/explore.py [--scenes bar cabin ...] [--detector yolo|oracle]
                                 [--ablate none planning multiview recording verification]
                                 [--seeds 0 1 2] [--jitter] [--jobs 2]
                                 [--width 640 --height 360] [--out runs/bench] [--json]
                                 [--orbit-stride auto|DEG] [--no-return]

One run per (scene, ablation, seed): object / view / path / log completeness, traces, steps and
wall time, then per scene and macro the mean and the min-max over seeds. Scores are the audited
scorer's (a side counts only where re-rendering the view's pose shows the target in its box,
from that side); ``heading_object`` / ``heading_view`` are the old heading-only figures of the
same runs. ``--jitter`` moves each seed's spawn up to 0.5 m along x and z and turns it up to 30°
(seed s draws its own jitter); without it every seed starts from the scene's spawn, and the
engine is deterministic, so seeds repeat one run. ``--jobs`` runs that many at once (processes):
the timing shares are then not comparable with single-job figures. Acceptance (issue 5): with
the shipped YOLO detector and the rules brain, macro object and view >= 0.95 (cabin >= 0.90 / 0.85),
path and log >= 0.95.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from exploreai.app import Timed, make
from exploreai.evaluation.jitter import JITTER_DEG, JITTER_M, SPAWN_JITTER
from exploreai.evaluation.paper import QUERIES, SCENES, machine  # shared with `exploreai paper-tables`
from exploreai.perception import TimedDetector
from exploreai.runner import explore, make_detector

KEYS = ("object", "view", "path", "log")
HEADING_KEYS = ("heading_object", "heading_view")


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
    ap.add_argument("--seeds", nargs="+", type=int, default=[0], help="one run per seed (the app's reset seed)")
    ap.add_argument("--jitter", action="store_true",
                    help=f"jitter each seed's spawn (up to {JITTER_M} m along x and z, {JITTER_DEG:.0f} degrees)")
    ap.add_argument("--jobs", type=int, default=1, help="runs at once (processes; timing shares then differ)")
    ap.add_argument("--orbit-stride", default="10", help="the engine's orbit stride in degrees, or auto "
                    "(derived per orbit; default 10: the paper's step-by-step orbit)")
    ap.add_argument("--no-return", action="store_true", help="go on from each orbit instead of returning to the "
                    "scan state (ExploreConfig.return_to_scan off)")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    if args.targets:
        return target_runs(args)

    jobs = [{"scene": scene, "ablation": ablation, "seed": seed, "args": vars(args)}
            for ablation in args.ablate for scene in args.scenes for seed in args.seeds]
    rows = []
    with ProcessPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        for row in (pool.map(run_one, jobs) if args.jobs > 1 else map(run_one, jobs)):
            rows.append(row)
            if not args.json:
                print(" ".join(f"{k}={v}" for k, v in row.items()), flush=True)
    per_scene, macro, spread, timing = {}, {}, {}, {}
    for ablation in args.ablate:
        mine = [r for r in rows if r["ablate"] == ablation]
        per_scene[ablation] = {scene: _spread([r for r in mine if r["scene"] == scene]) for scene in args.scenes}
        macro[ablation] = {k: round(statistics.mean(r[k] for r in mine), 4) for k in KEYS + HEADING_KEYS}
        by_seed = [[r for r in mine if r["seed"] == seed] for seed in args.seeds]
        spread[ablation] = {k: [round(min(statistics.mean(r[k] for r in rs) for rs in by_seed), 4),
                                round(max(statistics.mean(r[k] for r in rs) for rs in by_seed), 4)]
                            for k in KEYS + HEADING_KEYS}
        wall = sum(r["wall_s"] for r in mine)
        views = sum(r["views"] for r in mine)
        timing[ablation] = {"wall_s": round(wall, 1), **{f"{k}_share": round(sum(r[f"{k}_s"] for r in mine) / wall, 3)
                                                         for k in ("render", "detect", "engine")},
                            "frames_per_view": round(sum(r["frames"] for r in mine) / views, 1) if views else None}
    report = {"detector": args.detector, "resolution": [args.width, args.height], "grouped": not args.ungrouped,
              "depth": not args.rgb_only, "video": args.video, "seeds": args.seeds, "jitter": args.jitter,
              "jobs": args.jobs, "orbit_stride_deg": args.orbit_stride, "return_to_scan": not args.no_return,
              "machine": machine(), "scorer": "audited", "runs": rows, "per_scene": per_scene,
              "macro": macro, "macro_min_max_over_seeds": spread, "timing": timing}
    if args.json:
        print(json.dumps(report, indent=2))
        return
    print(f"on {report['machine']}; seeds {args.seeds}{' jittered' if args.jitter else ''}; audited scorer")
    for ablation, scenes in per_scene.items():
        for scene, st in scenes.items():
            print(f"  {ablation:<13} {scene:<12} " + "  ".join(
                f"{k} {st[k]['mean']:.3f} [{st[k]['min']:.3f}-{st[k]['max']:.3f}]" for k in ("object", "view")) +
                f"  heading-only {st['heading_object']['mean']:.3f} / {st['heading_view']['mean']:.3f}")
    print(f"macro over {len(args.scenes)} scenes ({args.detector} detector), mean [min-max over seeds]:")
    for ablation, m in macro.items():
        print(f"  {ablation:<13} " + "  ".join(f"{k} {m[k]:.3f} [{spread[ablation][k][0]:.3f}-{spread[ablation][k][1]:.3f}]"
                                            for k in KEYS + HEADING_KEYS))
    for ablation, t in timing.items():
        print(f"  {ablation:<13} wall {t['wall_s']:.0f} s  render {t['render_share']:.0%}  detect "
              f"{t['detect_share']:.0%}  engine {t['engine_share']:.0%}  frames per credited view {t['frames_per_view']}")


def _spread(rows: list[dict]) -> dict:
    """Mean, min and max over a scene's seeds."""
    return {k: {"mean": round(statistics.mean(r[k] for r in rows), 4), "min": min(r[k] for r in rows),
                "max": max(r[k] for r in rows)} for k in KEYS + HEADING_KEYS + ("steps",)}


def run_one(job: dict) -> dict:
    """One complete exploration of a scene (a process of its own with ``--jobs``)."""
    args = argparse.Namespace(**job["args"])
    scene, ablation, seed = job["scene"], job["ablation"], job["seed"]
    folder = args.out / f"{scene}-{args.detector}-{ablation}" if args.seeds == [0] and not args.jitter else \
        args.out / f"{scene}-{args.detector}-{ablation}-s{seed}{'j' if args.jitter else ''}"
    t0 = time.perf_counter()
    # time the app (rendering) and the detector separately; the rest is the engine itself
    # (planning, tracking, EKB records, PNG and video writing)
    jitter = SPAWN_JITTER if args.jitter else {}
    world = make(f"world:{scene}", width=args.width, height=args.height, depth=not args.rgb_only, **jitter)
    app, detector = Timed(world), TimedDetector(make_detector(args.detector, world))
    try:
        result = explore(app, out=folder, detector=detector, grouped=not args.ungrouped,
                         ablate=None if ablation == "none" else ablation, max_scan_cycles=args.cycles or None,
                         step_budget=args.budget, video=args.video, replace=True, seed=seed,
                         orbit_stride_deg=None if args.orbit_stride == "auto" else float(args.orbit_stride),
                         return_to_scan=not args.no_return)
    finally:
        world.close()
    wall = time.perf_counter() - t0
    s = result.summary()
    views = sum(t.views_captured for t in result.score.detail)
    return {"scene": scene, "ablate": ablation, "seed": seed, **{k: s[k] for k in KEYS + HEADING_KEYS},
            "targets": s["targets"], "completed": s["completed"], "traces": s["traces"], "steps": s["steps"],
            "wall_s": round(wall, 1), "render_s": round(app.seconds, 1), "detect_s": round(detector.seconds, 1),
            "engine_s": round(wall - app.seconds - detector.seconds, 1), "frames": app.calls,
            "detections": detector.calls, "views": views,
            "frames_per_view": round(app.calls / views, 1) if views else None}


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
