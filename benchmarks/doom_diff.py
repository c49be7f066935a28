"""DiffEKBs on Doom maps: injected changes (``exploreai inject doom:...``), the base and the changed
version explored, diffed, and the report scored against the injection's ground truth (issue 22).

    python benchmarks/doom_diff.py --out runs/doom-diff [--maps MAP01 MAP03] [--count 3 6]
                                   [--detector oracle|yolo] [--jobs 2] [--seed 0]

Per map: one run of the base map and one of the version, each from the spawn with seed 0 (one
run a version, as the paper's Table does; reruns would confirm a regression over more pairs).
Prints the paper's regression table (TP / FP / FN per category) per map and pooled, with the
runs' steps and wall times. Versions go to ``$EXPLOREAI_DOOM_VERSIONS`` (default under OUT).
"""

from __future__ import annotations

import argparse
import json
import os
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path


def _explore(job: dict) -> dict:
    import exploreai

    t0 = time.perf_counter()
    result = exploreai.explore(job["app"], out=job["out"], detector=job["detector"], video=False, seed=0, replace=True)
    return {"out": job["out"], "wall_s": time.perf_counter() - t0, "steps": result.steps}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--maps", nargs="+", default=["MAP01", "MAP03"])
    ap.add_argument("--count", nargs="+", type=int, default=[3, 6], help="changes per map, in the order of --maps")
    ap.add_argument("--detector", default="oracle")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    out = Path(args.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    os.environ.setdefault("EXPLOREAI_DOOM_VERSIONS", str(out / "versions"))

    from exploreai.diff import diff
    from exploreai.diff.traces import read_run
    from exploreai.ekb import load
    from exploreai.evaluation.diffeval import SceneResult, format_table
    from exploreai.evaluation.diffscore import score_diff
    from exploreai.evaluation.doom_inject import inject_doom, write_doom_injection

    plan, jobs = {}, []
    counts = args.count + [args.count[-1]] * (len(args.maps) - len(args.count))
    for name, count in zip(args.maps, counts):
        ref = f"freedoom2/{name}"
        injection = inject_doom(ref, seed=args.seed, count=count, version=f"inject-{args.seed}")
        app_id, truth = write_doom_injection(injection, out / f"{name}.truth.json")
        print(f"{ref}: {len(injection.changes)} changes -> {app_id}")
        runs = {"base": str(out / f"{name}-base"), "cand": str(out / f"{name}-inject-{args.seed}")}
        plan[name] = (json.loads(truth.read_text()), runs)
        jobs += [{"app": f"doom:{ref}", "out": runs["base"], "detector": args.detector},
                 {"app": app_id, "out": runs["cand"], "detector": args.detector}]
    walls = {}
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        for done in pool.map(_explore, jobs):
            walls[done["out"]] = done
            print(f"  {Path(done['out']).name}: {done['steps']} steps, {done['wall_s']:.0f} s")
    results = []
    for name, (truth, runs) in plan.items():
        report = diff(runs["base"], runs["cand"])
        score = score_diff(report, truth, [read_run(load(runs["base"]))])
        results.append(SceneResult(name, truth["version"], truth, score, (), "", sum(walls[r]["wall_s"] for r in runs.values())))
        print(f"\n{name} ({args.detector} detector): found {sum(o.found for o in score.outcomes)} of "
              f"{len(score.outcomes)} injected ({sum(o.observable for o in score.outcomes)} observable: the base run "
              f"documented the thing), {len(score.false_positives)} false flags")
        for o in score.outcomes:
            print(f"  {o.kind:<7} {o.object:<16} {'found' if o.found else 'missed'}"
                  f"{'' if o.observable else ' (not documented in the base run)'}"
                  f"{f' (flagged as {o.flagged_as})' if o.flagged_as else ''}")
        for f in score.false_positives:
            print(f"  false flag: {f[0]} {f[1]}: {f[2]}")
    print()
    print(format_table(results))


if __name__ == "__main__":
    main()
