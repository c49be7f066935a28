"""EKB at scale: a synthetic run of 10,000 objects and 40,000 views.

    python benchmarks/ekb_scale.py [--objects 10000] [--views 4] [--json]

Prints build time, checkpoint (save) and load time, each preset's latency on the
pyoxigraph store next to rdflib's in-memory store for the same graph, and the time of the
full per-trace listing (``EKB.traces()``, read from the run's DuckDB file).
Goal (issue 3): every preset <= 100 ms on pyoxigraph.
"""

from __future__ import annotations

import argparse
import json
import random
import statistics
import tempfile
import time
from pathlib import Path

import exploreai  # noqa: F401
from exploreai.ekb import (ANGLES, PRESETS, DetectionRec, ExpectedViews, Failure, FrameRec, KnowledgeBase, ModelCall,
                           NavigationPath, ObjectTrace, Recovery, RunInfo, RunWriter, Scan, SelectedTarget, Skip, View,
                           Waypoint, load)
from exploreai.ekb.queries import run_preset


def synthetic_kb(n_objects: int = 10_000, views_per_object: int = 4, seed: int = 0,
                 categories: tuple[str, ...] = ("chair", "table", "shelf", "bottle", "sofa", "lamp", "plant", "car")
                 ) -> KnowledgeBase:
    """A large random EKB (``n_objects`` traces, ``views_per_object`` views each) for benchmarks."""
    rng = random.Random(seed)
    kb = KnowledgeBase(RunInfo(f"synthetic-{n_objects}", "world:synthetic", "synthetic", seed=seed))
    frames = tuple(FrameRec(f"f{i}", f"scans/f{i}.jpg", 0.0, 1.6, 0.0, 10.0 * i, 0.0, i) for i in range(36))
    dets = tuple(DetectionRec(f"d{i}", frames[i % 36].id, rng.choice(categories), rng.random(),
                              (0.0, 0.0, 10.0, 10.0)) for i in range(n_objects))
    kb.add_scan(Scan("s0", 0, frames, dets))
    for i in range(n_objects):
        cat = rng.choice(categories)
        confirmed = rng.random() > 0.1
        n_views = views_per_object if rng.random() > 0.2 else rng.randint(0, views_per_object - 1)
        views = tuple(View(ANGLES[k % 4], 90.0 * k, float(i), confirmed or k > 0, 0.7, f"views/{i}_{k}.jpg",
                           f"frames/{i}_{k}.jpg", (0.1, 0.2, 0.3)) for k in range(n_views))
        outcome = "reached" if rng.random() > 0.05 else "failed"
        status = "completed" if n_views == views_per_object and outcome == "reached" else "partial"
        path = NavigationPath((Waypoint(0.0, 0.0, 0.0, "far", 1), Waypoint(1.0, 1.0, 0.0, "near", 2),
                               Waypoint(1.5, 1.0, 90.0, "orbit", 3), Waypoint(0.0, 0.0, 180.0, "return", 4)),
                              outcome, outcome == "reached")
        failures = (Failure("path_failure", "synthetic", i),) if outcome != "reached" else ()
        recovery = Recovery(True, rng.choice(["recovered", "unresolved"]), "east", ("back",), "synthetic") \
            if status == "partial" and rng.random() < 0.5 else None
        kb.add_trace(ObjectTrace(f"t{i}", cat, (rng.uniform(0, 100), 0.0, rng.uniform(0, 100)), status,
                                 detections=(f"d{i}",), scans=("s0",), path=path, views=views,
                                 expected=ExpectedViews(ANGLES, 4, "free-standing"), failures=failures,
                                 recovery=recovery,
                                 selected=SelectedTarget("synthetic", rng.random(), 0, (("sem", 1.0),)),
                                 rationale="synthetic"))
        if i % 100 == 0:
            kb.add_skip(Skip(f"k{i}", f"c{i}", cat, "synthetic skip", 0))
            kb.add_model_call(ModelCall(f"m{i}", rng.choice(["rank", "verify", "record"]), "rules", "p", "r", 10, 5))
    kb.finish()
    return kb


def timed(fn, repeats: int = 3) -> tuple[float, object]:
    times, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--objects", type=int, default=10_000)
    ap.add_argument("--views", type=int, default=4)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--skip-rdflib", action="store_true", help="only time pyoxigraph")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()

    t0 = time.perf_counter()
    kb = synthetic_kb(args.objects, args.views)
    build_s = time.perf_counter() - t0
    triples = len(kb.graph)
    views = sum(len(t.views) for t in kb.traces.values())
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        RunWriter(Path(tmp) / "run").checkpoint(kb)
        save_s = time.perf_counter() - t0
        t0 = time.perf_counter()
        ekb = load(Path(tmp) / "run")
        load_s = time.perf_counter() - t0
        # the full per-trace listing is a DuckDB table read, not a SPARQL preset
        listing_s, listing = timed(ekb.traces, args.repeats)
    rows = []
    memory = None
    if not args.skip_rdflib:
        from rdflib import Graph

        memory = Graph()
        memory.addN((s, p, o, memory) for s, p, o in ekb.graph)
    for name in PRESETS:
        ox_s, df = timed(lambda: ekb.preset(name), args.repeats)
        row = {"preset": name, "rows": len(df), "pyoxigraph_ms": round(ox_s * 1000, 1)}
        if memory is not None:
            try:
                mem_s, mdf = timed(lambda: run_preset(memory, name), 1)
                row["rdflib_memory_ms"] = round(mem_s * 1000, 1)
                row["same_rows"] = len(mdf) == len(df)
            except Exception as exc:  # rdflib's own engine fails on some aggregates over unbound values
                row["rdflib_memory_ms"] = None
                row["rdflib_error"] = f"{type(exc).__name__}: {str(exc).splitlines()[0]}"
        rows.append(row)
    report = {"objects": args.objects, "views": views, "triples": triples, "build_s": round(build_s, 2),
              "save_s": round(save_s, 2), "load_s": round(load_s, 2), "presets": rows,
              "traces_listing": {"rows": len(listing), "duckdb_ms": round(listing_s * 1000, 1)},
              "goal_met": all(r["pyoxigraph_ms"] <= 100 for r in rows)}
    if args.json:
        print(json.dumps(report, indent=2))
        return
    print(f"{args.objects} objects, {views} views, {triples} triples")
    print(f"build {build_s:.2f} s   save (checkpoint) {save_s:.2f} s   load {load_s:.2f} s")
    print(f"{'preset':<18} {'rows':>6} {'pyoxigraph ms':>14} {'rdflib memory ms':>17}")
    for r in rows:
        mem = r.get("rdflib_memory_ms")
        mem_text = f"{mem:>17.1f}" if mem is not None else f"{'error':>17}  ({r.get('rdflib_error', 'skipped')})"
        print(f"{r['preset']:<18} {r['rows']:>6} {r['pyoxigraph_ms']:>14.1f} {mem_text}")
    print(f"traces listing (DuckDB targets table): {len(listing)} rows in {listing_s * 1000:.1f} ms")
    print(f"goal (every preset <= 100 ms on pyoxigraph): {'met' if report['goal_met'] else 'NOT met'}")


if __name__ == "__main__":
    main()
