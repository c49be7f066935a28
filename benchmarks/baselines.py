"""The engine against the testers a user would run instead, at equal frame budgets.

    python benchmarks/baselines.py [--budget-frames 1000 3000 6000] [--scenes bar cabin ...]
                                   [--explorers agent random sweep frontier] [--detector yolo]
                                   [--jobs 2] [--out runs/baselines] [--plot docs/frames/baselines.png] [--json]
                                   [--orbit-stride auto|DEG] [--no-return]

Per scene, the ExploreAI engine (rules brain) runs once per budget, with that step budget. Each
baseline (``exploreai.exploration.baselines``: random, sweep, frontier) runs once with the
largest budget; its EKB as it stood after each smaller budget is written as a run folder of its
own, which is exactly what a run with that budget would have left (a baseline never plans on its
budget). Everything is scored by the audited scorer against the frozen manifests. A frame is one
input sent to the app (each renders one); a baseline that runs out of places to go (sweep,
frontier) stops early and the frames it used are reported.

Also, per explorer and budget, frames per credited object-view (frames used over views the
audit credited, summed over the scenes), and for the engine where its frames went, by the phase
of each step recorded in the EKB's paths (far: walking to a target or a frontier, near: centring,
orbit, return, recover) and the sweeps' frames (scan).

Issue 23's goals: the engine >= 2x the best baseline's view completeness at the smallest budget
and ahead at every budget; <= 20 frames per credited object-view at the same completeness.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from exploreai.evaluation.paper import SCENES  # shared with `exploreai paper-tables`
EXPLORERS = ("agent", "random", "sweep", "frontier")

_PHASES = """PREFIX ekb: <urn:exploreai:ekb:>
SELECT ?phase (COUNT(DISTINCT ?step) AS ?n) WHERE { ?w a ekb:Waypoint ; ekb:phase ?phase ; ekb:step ?step }
GROUP BY ?phase"""
_SCAN_FRAMES = """PREFIX ekb: <urn:exploreai:ekb:>
SELECT (COUNT(DISTINCT ?f) AS ?n) WHERE { ?s a ekb:Scan ; ekb:hasFrame ?f }"""


def _row(scene: str, explorer: str, budget: int, folder: Path, steps: int, wall_s: float) -> dict:
    from exploreai.ekb import load
    from exploreai.runner import audit_run

    ekb = load(folder)
    audit = audit_run(ekb)
    s = audit.score
    credited = sum(d.views_captured for d in s.detail)
    row = {"scene": scene, "explorer": explorer, "budget": budget, "frames": steps, "object": round(s.object, 4),
           "view": round(s.view, 4), "targets": s.targets, "completed": s.completed, "credited_views": credited,
           "traces": s.traces, "wall_s": round(wall_s, 1), "folder": str(folder)}
    if explorer == "agent":
        phases = {str(r["phase"]): int(r["n"]) for _, r in ekb.query(_PHASES).iterrows()}
        scans = ekb.query(_SCAN_FRAMES)
        phases["scan_frames"] = int(scans["n"][0]) if len(scans) else 0
        # steps on no trace's path and in no sweep: walks to frontiers and back to scan states
        phases["other"] = max(0, steps - sum(phases.values()))
        row["phases"] = phases
    return row


def run_agent(scene: str, budget: int, out: Path, detector: str, engine: dict | None = None) -> list[dict]:
    from exploreai.runner import explore

    t0 = time.perf_counter()
    folder = out / scene / f"agent-{budget}"
    r = explore(scene, out=folder, detector=detector, step_budget=budget, video=False, replace=True, **(engine or {}))
    return [_row(scene, "agent", budget, folder, r.steps, time.perf_counter() - t0)]


def run_baseline(scene: str, explorer: str, budgets: list[int], out: Path, detector: str) -> list[dict]:
    from exploreai.ekb import load
    from exploreai.runner import explore_baseline

    top = max(budgets)
    folders = {b: out / scene / f"{explorer}-{b}" for b in budgets}
    t0 = time.perf_counter()
    r = explore_baseline(scene, out=folders[top], explorer=explorer, detector=detector, frame_budget=top,
                         replace=True, checkpoints={b: folders[b] for b in budgets if b != top})
    wall = time.perf_counter() - t0
    rows = []
    for b in budgets:
        steps = r.steps if b == top else min(r.steps, b)
        rows.append(_row(scene, explorer, b, folders[b], steps, wall if b == top else float("nan")))
        if b != top:
            assert load(folders[b]).run["stepBudget"] == b
    return rows


def _job(args):
    kind, scene, explorer, budgets, out, detector, engine = args
    if kind == "agent":
        return run_agent(scene, budgets[0], Path(out), detector, engine)
    return run_baseline(scene, explorer, budgets, Path(out), detector)


def summarise(rows: list[dict], budgets: list[int], explorers: list[str]) -> list[dict]:
    table = []
    for e in explorers:
        for b in budgets:
            rs = [r for r in rows if r["explorer"] == e and r["budget"] == b]
            if not rs:
                continue
            credited = sum(r["credited_views"] for r in rs)
            frames = sum(r["frames"] for r in rs)
            table.append({"explorer": e, "budget": b, "scenes": len(rs),
                          "object": round(statistics.mean(r["object"] for r in rs), 3),
                          "view": round(statistics.mean(r["view"] for r in rs), 3),
                          "frames_used": frames, "credited_views": credited,
                          "frames_per_view": round(frames / credited, 1) if credited else None})
    return table


def plot(table: list[dict], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.0), dpi=120)
    for e in dict.fromkeys(r["explorer"] for r in table):
        rs = sorted((r for r in table if r["explorer"] == e), key=lambda r: r["budget"])
        ax.plot([r["frames_used"] / r["scenes"] for r in rs], [r["view"] for r in rs], marker="o",
                label="ExploreAI engine" if e == "agent" else e, linewidth=2.4 if e == "agent" else 1.4)
    ax.set_xlabel("frames rendered per scene (mean over the scenes; each point one budget)")
    ax.set_ylabel("view completeness (audited, macro)")
    ax.set_ylim(0, 1.02)
    ax.grid(alpha=0.3)
    ax.legend()
    ax.set_title("Completeness against frames, the six built-in scenes")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--budget-frames", type=int, nargs="+", default=[1000, 3000, 6000])
    ap.add_argument("--scenes", nargs="+", default=list(SCENES))
    ap.add_argument("--explorers", nargs="+", default=list(EXPLORERS), choices=EXPLORERS)
    ap.add_argument("--detector", default="yolo")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--out", type=Path, default=Path("runs/baselines"))
    ap.add_argument("--plot", type=Path, default=None)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--orbit-stride", default="10", help="the engine's orbit stride in degrees, or auto "
                    "(derived per orbit; default 10: the paper's step-by-step orbit)")
    ap.add_argument("--no-return", action="store_true", help="the engine goes on from each orbit instead of "
                    "returning to the scan state (ExploreConfig.return_to_scan off)")
    ap.add_argument("--report", type=Path, default=None, help="print the table of an earlier results.json (runs nothing)")
    args = ap.parse_args()
    if args.report:
        result = json.loads(args.report.read_text())
        if args.plot:
            plot(result["table"], args.plot)
        report(result)
        return
    budgets = sorted(set(args.budget_frames))
    engine = {"orbit_stride_deg": None if args.orbit_stride == "auto" else float(args.orbit_stride),
              "return_to_scan": not args.no_return}
    jobs = []
    for scene in args.scenes:
        for e in args.explorers:
            if e == "agent":
                jobs += [("agent", scene, e, [b], str(args.out), args.detector, engine) for b in budgets]
            else:
                jobs.append(("baseline", scene, e, budgets, str(args.out), args.detector, None))
    jobs.sort(key=lambda j: -max(j[3]) * (3 if j[2] == "random" else 1))  # the longest first
    t0 = time.perf_counter()
    rows: list[dict] = []
    with ProcessPoolExecutor(args.jobs) as pool:
        for got in pool.map(_job, jobs):
            rows += got
    wall = time.perf_counter() - t0
    table = summarise(rows, budgets, args.explorers)
    result = {"budgets": budgets, "scenes": args.scenes, "detector": args.detector, "jobs": args.jobs, "engine": engine,
              "wall_s": round(wall, 1), "table": table, "rows": rows}
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "results.json").write_text(json.dumps(result, indent=2) + "\n")
    if args.plot:
        plot(table, args.plot)
    if args.json:
        print(json.dumps(result, indent=2))
        return
    report(result)


def report(result: dict) -> None:
    """The table, per-scene figures and the engine's frames by phase, from a results.json."""
    table, rows, budgets = result["table"], result["rows"], result["budgets"]
    wall, jobs = result["wall_s"], result["jobs"]
    print(f"{'explorer':>9} {'budget':>6} {'object':>7} {'view':>6} {'frames':>8} {'views':>6} {'frames/view':>11}")
    for r in table:
        fpv = "-" if r["frames_per_view"] is None else f"{r['frames_per_view']:.1f}"
        print(f"{r['explorer']:>9} {r['budget']:>6} {r['object']:>7.3f} {r['view']:>6.3f} {r['frames_used']:>8} "
              f"{r['credited_views']:>6} {fpv:>11}")
    agent = [r for r in rows if r["explorer"] == "agent" and r["budget"] == max(budgets)]
    if agent:
        total: dict[str, int] = {}
        for r in agent:
            for k, v in r["phases"].items():
                total[k] = total.get(k, 0) + v
        frames = sum(r["frames"] for r in agent)
        print(f"engine's frames at {max(budgets)} by phase (of {frames}): " +
              ", ".join(f"{k} {v} ({v / frames:.0%})" for k, v in sorted(total.items(), key=lambda kv: -kv[1])))
    print(f"wall time {wall / 60:.1f} min with {jobs} jobs")


if __name__ == "__main__":
    main()
