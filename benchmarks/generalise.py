"""Generalisation: complete (and target) exploration of randomised places nobody tuned on.

    python benchmarks/generalise.py [--layouts 24] [--seed 70000] [--kinds room cafe ...] [--jobs 2]
                                    [--runs 0 1 2 --jitter] [--targets] [--detector yolo|oracle]
                                    [--cycles 30] [--budget 6000] [--brain rules|scripted:plan]
                                    [--out runs/generalise] [--json]

Draws ``--layouts`` places from the wider generator (``exploreai.training.places``: rooms, cafés,
offices, garages, outdoor lots, plazas and streets, round-robin), place ``i`` from seed
``--seed + i``; drafts each one's manifest from ground truth with the manifest tool and freezes it;
explores it with the shipped detector and the rules brain (640×360, depth), once per ``--runs``
seed (with ``--jitter`` each seed's spawn moves up to 0.5 m and turns up to 30°), and scores each run
against the frozen manifest with the audited scorer (``exploreai.evaluation.audit``; the
heading-only figures are reported beside it). ``--targets`` also runs one target query per place, for a category
present in it, and reports the share of the query's targets completed. Reports mean, worst and
per-kind completeness, per-category misses, steps and wall time.

Goal (issue 17): mean >= 0.95 / 0.95 and worst >= 0.85 in complete mode, >= 0.95 of query targets in
target mode, on seeds never used in tuning (docs/exploration.md lists the ones that were).
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from collections import Counter
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

#: a word the rules brain maps to exactly one category, per category (for the target query)
QUERY_WORDS = {"car": "cars", "truck": "trucks", "bus": "buses", "chair": "chairs", "stool": "stools",
               "table": "tables", "sofa": "sofas", "shelf": "shelves", "bottle": "bottles", "glass": "glasses",
               "cabinet": "cabinets", "bed": "beds", "lamp": "lamps", "plant": "plants", "tv": "tvs",
               "picture_frame": "paintings", "traffic_cone": "cones", "bench": "benches", "tree": "trees",
               "hydrant": "hydrants", "street_sign": "signs", "building": "buildings", "bar_counter": "counter",
               "traffic_light": "traffic lights"}


def _query_category(manifest, seed: int) -> str | None:
    """A category of the place's targets to query: the one with the most targets (ties by name)."""
    counts = Counter(t.category for t in manifest.targets if t.category in QUERY_WORDS)
    if not counts:
        return None
    return sorted(counts.items(), key=lambda kv: (-kv[1], kv[0]))[0][0]


def _brain(name: str):
    """``rules``, or ``scripted:ASK``: the LLM brain (``llm:gpt-5-mini``, asked under ``ASK``) with the
    scripted model that answers as the rules brain would (offline; ``benchmarks/llm_cost.py``'s)."""
    if name == "rules":
        return "rules"
    from exploreai.brain import make_brain
    from exploreai.brain.scripted import RulesResponder

    return make_brain("llm:gpt-5-mini", responder=RulesResponder(), ask=name.partition(":")[2])


def run_place(job: dict) -> dict:
    """One place and run seed: draft and freeze its manifest, explore it (complete, then the target
    query), score (audited, and heading-only beside it)."""
    import exploreai  # noqa: F401  (the offline environment first)
    from exploreai.evaluation.audit import audit
    from exploreai.evaluation.manifest import draft_manifest, freeze, save_manifest
    from exploreai.oracle import WorldOracle
    from exploreai.runner import explore
    from exploreai.training.places import random_place
    from exploreai.world.app import WorldApp, load_world

    spec = random_place(job["seed"], job["kind"])
    manifest = freeze(draft_manifest(spec), notes="drafted by benchmarks/generalise.py, not reviewed")
    save_manifest(manifest, Path(job["out"]) / f"{spec.name}.manifest.yaml")  # to look at afterwards
    oracle = WorldOracle(load_world(spec), 640, 360)
    run_seed = job.get("run", 0)
    suffix = f"-s{run_seed}{'j' if job.get('jitter') else ''}" if job.get("jitter") or run_seed else ""
    from exploreai.evaluation.jitter import SPAWN_JITTER

    jitter = SPAWN_JITTER if job.get("jitter") else {}
    row = {"seed": job["seed"], "run": run_seed, "kind": job["kind"], "targets": len(manifest.targets)}
    modes = [("complete", "complete")]
    category = _query_category(manifest, job["seed"])
    if job["targets"] and category is not None:
        modes.append(("target", f"target:inspect the {QUERY_WORDS[category]}"))
    for mode, task in modes:
        t0 = time.perf_counter()
        app = WorldApp(spec, width=640, height=360, depth=True, **jitter)
        try:
            result = explore(app, out=Path(job["out"]) / f"{spec.name}-{mode}{suffix}", task=task,
                             brain=_brain(job.get("brain", "rules")), detector=job["detector"], video=False,
                             replace=True, seed=run_seed,
                             max_scan_cycles=job["cycles"] or None, step_budget=job["budget"])
        finally:
            app.close()
        audited = audit(result.ekb, manifest, oracle)
        s = audited.score
        summary = s.summary()
        missed = Counter(d.category for d in s.detail if not d.completed)
        if mode == "complete":
            heading = audited.heading_only.summary()
            row.update({k: summary[k] for k in ("object", "view", "path", "log")},
                       heading_object=heading["object"], heading_view=heading["view"],
                       steps=result.steps, traces=summary["traces"], wall_s=round(time.perf_counter() - t0, 1),
                       missed=dict(missed))
        else:
            row.update(query=task, query_category=category, query_targets=summary["targets"],
                       query_completed=summary["completed"], query_steps=result.steps)
    return row


def main() -> None:
    from exploreai.training.places import KINDS

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--layouts", type=int, default=24)
    ap.add_argument("--seed", type=int, default=70000, help="place i is drawn from seed SEED + i")
    ap.add_argument("--kinds", nargs="+", default=list(KINDS), choices=list(KINDS))
    ap.add_argument("--jobs", type=int, default=1, help="places explored at once (processes)")
    ap.add_argument("--runs", nargs="+", type=int, default=[0], help="run seeds: each place is explored once per seed")
    ap.add_argument("--jitter", action="store_true", help="jitter each run seed's spawn (0.5 m, 30 degrees)")
    ap.add_argument("--targets", action="store_true", help="also one target query per place")
    ap.add_argument("--detector", default="yolo", choices=("yolo", "oracle"))
    ap.add_argument("--brain", default="rules", choices=("rules", "scripted:plan", "scripted:choices"),
                    help="the rules brain, or the LLM brain with a scripted model answering as rules would")
    ap.add_argument("--cycles", type=int, default=30, help="a cap on scan cycles (0: none)")
    ap.add_argument("--budget", type=int, default=6000, help="the step budget")
    ap.add_argument("--out", type=Path, default=Path("runs/generalise"))
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()

    jobs = [{"seed": args.seed + i, "kind": args.kinds[i % len(args.kinds)], "targets": args.targets,
             "detector": args.detector, "brain": args.brain, "out": str(args.out), "cycles": args.cycles,
             "budget": args.budget, "run": run, "jitter": args.jitter}
            for i in range(args.layouts) for run in args.runs]
    t0 = time.perf_counter()
    rows = []
    with ProcessPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        for row in pool.map(run_place, jobs):
            rows.append(row)
            if not args.json:
                print(json.dumps(row), flush=True)
    report = summarise(rows, args, time.perf_counter() - t0)
    print(json.dumps(report, indent=2) if args.json else format_report(report))


def summarise(rows: list[dict], args, wall_s: float) -> dict:
    def stats(sel: list[dict]) -> dict:
        return {"places": len({r["seed"] for r in sel}), "runs": len(sel),
                "object": round(statistics.mean(r["object"] for r in sel), 4),
                "view": round(statistics.mean(r["view"] for r in sel), 4),
                "heading_object": round(statistics.mean(r["heading_object"] for r in sel), 4),
                "heading_view": round(statistics.mean(r["heading_view"] for r in sel), 4),
                "worst_object": round(min(r["object"] for r in sel), 4),
                "worst_view": round(min(r["view"] for r in sel), 4),
                "steps": round(statistics.mean(r["steps"] for r in sel)),
                "wall_s": round(statistics.mean(r["wall_s"] for r in sel), 1)}

    missed = Counter()
    for r in rows:
        missed.update(r["missed"])
    by_run = [[r for r in rows if r["run"] == run] for run in args.runs]
    spread = {k: [round(min(statistics.mean(r[k] for r in rs) for rs in by_run), 4),
                  round(max(statistics.mean(r[k] for r in rs) for rs in by_run), 4)] for k in ("object", "view")}
    report = {"seeds": sorted({r["seed"] for r in rows}), "runs_per_place": args.runs, "jitter": args.jitter,
              "scorer": "audited", "machine": _machine_name(), "detector": args.detector, "all": stats(rows),
              "min_max_over_runs": spread,
              "kinds": {k: stats([r for r in rows if r["kind"] == k]) for k in dict.fromkeys(r["kind"] for r in rows)},
              "missed_by_category": dict(missed.most_common()), "wall_s": round(wall_s, 1), "runs": rows}
    queried = [r for r in rows if "query_targets" in r]
    if queried:
        report["target"] = {"queries": len(queried),
                            "share_completed": round(sum(r["query_completed"] for r in queried)
                                                     / max(1, sum(r["query_targets"] for r in queried)), 4),
                            "all_completed": sum(r["query_completed"] == r["query_targets"] for r in queried)}
    return report


def _machine_name() -> str:
    from exploreai.evaluation.paper import machine

    return machine()


def format_report(report: dict) -> str:
    a = report["all"]
    mm = report["min_max_over_runs"]
    lines = [f"{a['places']} places x {len(report['runs_per_place'])} runs{' (jittered)' if report['jitter'] else ''}, "
             f"seeds {report['seeds'][0]}..{report['seeds'][-1]} ({report['detector']} detector, audited scorer), "
             f"{report['wall_s']:.0f} s on {report['machine']}",
             f"mean object {a['object']:.3f} [{mm['object'][0]:.3f}-{mm['object'][1]:.3f}]  view {a['view']:.3f} "
             f"[{mm['view'][0]:.3f}-{mm['view'][1]:.3f}]   worst run object {a['worst_object']:.3f}  "
             f"view {a['worst_view']:.3f}   steps {a['steps']}   (heading-only {a['heading_object']:.3f} / "
             f"{a['heading_view']:.3f})"]
    for kind, k in report["kinds"].items():
        lines.append(f"  {kind:<7} {k['places']:>2} places  object {k['object']:.3f}  view {k['view']:.3f}  "
                     f"worst {k['worst_object']:.3f} / {k['worst_view']:.3f}  steps {k['steps']}")
    lines.append("missed targets by category: " + ", ".join(f"{c} {n}" for c, n in report["missed_by_category"].items()))
    if "target" in report:
        t = report["target"]
        lines.append(f"target queries: {t['share_completed']:.3f} of query targets completed; "
                     f"{t['all_completed']}/{t['queries']} queries complete")
    return "\n".join(lines)


if __name__ == "__main__":
    main()
