"""Reproduction with an EKB against a cold start at the same step budget (the paper's RQ3 table).

    python benchmarks/reproduce.py [--scenes bar cabin ...] [--fraction 0.3333] [--inject 6]
                                   [--seeds 0 1 2] [--jobs 2] [--reuse] [--out runs/reproduce] [--json]

Per scene: a cold complete run of the base version (the baseline: its EKB is what a
reproduction knows; its steps S fix the budget B = ceil(fraction × S), a third by default,
as the paper's RQ3 fixes a budget below a cold run's); then, on the unchanged version and on
each changed one, a cold start and a reproduction from the baseline's EKB, both capped at B steps.
Changed versions: the scene's built-in derived versions, and for a scene with none (road,
city) ``--inject`` changes drawn by ``exploreai inject`` (seed 0; remove, add, move, swap,
lose-view, block). The base versions are scored against their frozen manifests; changed versions
against manifests drafted from their ground truth by the manifest tool (written to ``--out``),
all with the audited scorer. Columns: object / view completeness, steps, wall seconds, and the
steps at which the last credited view was taken (when the run reached its final completeness).
Goal (issue 20): with the EKB >= 0.98 / 0.97 on unchanged and changed versions at <= 1/3 of a
cold complete run's steps.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from exploreai.evaluation.paper import SCENES, changed_versions, score_folder


def run_job(job: dict) -> dict:
    """One run (a process of its own with ``--jobs``): cold or reproduction, scored."""
    from exploreai.reproduction import reproduce
    from exploreai.runner import explore

    from exploreai.app import make
    from exploreai.evaluation.jitter import SPAWN_JITTER
    from exploreai.runner import _app_id

    t0 = time.perf_counter()
    out = Path(job["out"])
    seed = job.get("seed", 0)
    spawn = SPAWN_JITTER if seed else {}  # seed 0: the scene's own spawn, as the baseline's
    if job["mode"] == "cold":
        world = make(_app_id(job["app"]), width=640, height=360, depth=True, **spawn)
        try:
            result = explore(world, out=out, step_budget=job["budget"], max_scan_cycles=job.get("cycles", 30),
                             video=False, replace=True, manifest=job.get("manifest"), seed=seed)
        finally:
            world.close()
        steps, extra = result.steps, {}
    else:
        rep = reproduce(job["baseline"], job["app"], out=out, budget=job["budget"], video=False, replace=True,
                        seed=seed, spawn=spawn)
        steps = rep.run.steps
        extra = {"outcomes": rep.summary()["outcomes"], "added": len(rep.added)}
    wall = time.perf_counter() - t0
    return {"scene": job["scene"], "version": job["version"], "mode": job["mode"], "seed": seed, "budget": job["budget"],
            "steps": steps, "wall_s": round(wall, 1), **score_folder(out, job.get("manifest")), **extra}


def _finished(folder: Path) -> bool:
    """A run folder whose run ended (its EKB records the end)."""
    if not (folder / "run.json").exists():
        return False
    from exploreai import load

    return "endedAt" in load(folder).run


def _reused(job: dict) -> dict:
    """The row of a baseline run kept from an earlier invocation (its steps read off its EKB)."""
    from exploreai import load
    from exploreai.exploration.plan import baseline_steps

    out = Path(job["out"])
    ekb = load(out)
    return {"scene": job["scene"], "version": "base", "mode": "cold", "seed": 0, "budget": job["budget"],
            "steps": baseline_steps(ekb), "wall_s": round(float(ekb.run["wallSeconds"]), 1), **score_folder(out, None),
            "reused": True}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenes", nargs="+", default=list(SCENES))
    ap.add_argument("--fraction", type=float, default=1 / 3, help="the budget as a fraction of the cold run's steps")
    ap.add_argument("--inject", type=int, default=6, help="changes to inject where a scene has no derived version")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--seeds", nargs="+", type=int, default=[0],
                    help="run seeds of the cold starts and reproductions (the baseline is seed 0's); a seed "
                         "above 0 also jitters the spawn (exploreai.evaluation.jitter)")
    ap.add_argument("--out", type=Path, default=Path("runs/reproduce"))
    ap.add_argument("--reuse", action="store_true",
                    help="keep a finished baseline run already in --out (same scene, made by this benchmark)")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    pool = ProcessPoolExecutor(max_workers=max(1, args.jobs))
    base_jobs = [{"scene": s, "version": "base", "mode": "cold-full", "app": s, "budget": 6000,
                  "out": str(args.out / f"{s}-baseline")} for s in args.scenes]
    for j in base_jobs:
        j["mode"] = "cold"
    todo = [j for j in base_jobs if not (args.reuse and _finished(Path(j["out"])))]
    done = dict(zip((j["out"] for j in todo), pool.map(run_job, todo)))
    baselines = [done[j["out"]] if j["out"] in done else _reused(j) for j in base_jobs]
    for b in baselines:
        b["mode"] = "baseline"
    jobs = []
    for b, bj in zip(baselines, base_jobs):
        scene = b["scene"]
        budget = max(1, math.ceil(args.fraction * b["steps"]))
        for name, ref, manifest in [("base", scene, None)] + changed_versions(scene, args.out, args.inject):
            for seed in args.seeds:
                for mode in ("cold", "reproduce"):
                    tail = f"-s{seed}j" if seed else ""
                    jobs.append({"scene": scene, "version": name, "mode": mode, "app": ref, "budget": budget,
                                 "manifest": manifest, "baseline": bj["out"], "seed": seed,
                                 "out": str(args.out / f"{scene}@{name}-{mode}{tail}")})
    rows = baselines + list(pool.map(run_job, jobs))
    pool.shutdown()
    report = {"fraction": args.fraction, "rows": rows, "wall_s": round(time.perf_counter() - t0, 1)}
    for kind, pick in (("unchanged", lambda r: r["version"] == "base"), ("changed", lambda r: r["version"] != "base")):
        for mode in ("cold", "reproduce"):
            mine = [r for r in rows if r["mode"] == mode and pick(r)]
            if mine:
                report[f"{kind}_{mode}"] = {k: round(statistics.mean(r[k] for r in mine), 4)
                                            for k in ("object", "view", "steps")}
                by_seed = [[r for r in mine if r["seed"] == s] for s in args.seeds]
                report[f"{kind}_{mode}"]["min_max_over_seeds"] = {
                    k: [round(min(statistics.mean(r[k] for r in rs) for rs in by_seed if rs), 4),
                        round(max(statistics.mean(r[k] for r in rs) for rs in by_seed if rs), 4)]
                    for k in ("object", "view")}
    if args.json:
        print(json.dumps(report, indent=2))
        return
    print(f"budget: {args.fraction:.3f} of each scene's cold complete run")
    print(f"{'scene':<12} {'version':<15} {'mode':<10} {'seed':>4} {'budget':>6} {'object':>7} {'view':>6} {'steps':>6} "
          f"{'last view':>9} {'wall s':>7}  outcomes")
    for r in rows:
        print(f"{r['scene']:<12} {r['version']:<15} {r['mode']:<10} {r.get('seed', 0):>4} {r['budget']:>6} {r['object']:>7.3f} "
              f"{r['view']:>6.3f} {r['steps']:>6} {r['last_credited_step']:>9} {r['wall_s']:>7.1f}  "
              f"{r.get('outcomes', '')}")
    for key in ("unchanged_cold", "unchanged_reproduce", "changed_cold", "changed_reproduce"):
        if key in report:
            m = report[key]
            spread = m["min_max_over_seeds"]
            print(f"mean {key:<20} object {m['object']:.3f} [{spread['object'][0]:.3f}-{spread['object'][1]:.3f}]  "
                  f"view {m['view']:.3f} [{spread['view'][0]:.3f}-{spread['view'][1]:.3f}]  steps {m['steps']:.0f}")
    print(f"wall {report['wall_s']:.0f} s")


if __name__ == "__main__":
    main()
