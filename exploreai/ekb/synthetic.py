"""Fixture builders: EKBs with known contents, for tests, notebooks and benchmarks.

:func:`living_room_fixture` is a small run over the ``living-room`` scene whose answers are
known by construction (every case the scorer and the presets must handle appears once);
:func:`synthetic_kb` builds a large random EKB for scale benchmarks.
"""

from __future__ import annotations

import random
from dataclasses import replace

from .graph import KnowledgeBase
from .records import (ANGLES, CoveragePoint, DetectionRec, ExpectedViews, Failure, FrameRec, ModelCall,
                      NavigationPath, ObjectTrace, Recovery, RunInfo, Scan, SelectedTarget, Skip, View, Waypoint)

__all__ = ["living_room_fixture", "synthetic_kb"]

_YAW = {"front": 0.0, "right": 90.0, "back": 180.0, "left": 270.0}


def _views(angles: str, confirmed: bool = True, recovered: bool = False, object_yaw: float = 0.0) -> tuple[View, ...]:
    """Views of an object whose front faces ``object_yaw``: each camera stands on the named side
    and looks back at the object, so its heading is the side's bearing + 180°."""
    return tuple(View(a, (object_yaw + _YAW[a] + 180.0) % 360.0, 10.0 + i, confirmed, 0.8 if confirmed else 0.1,
                      f"views/{a}.jpg", f"frames/{a}.jpg", (0.1 * i, 0.2, 0.3), recovered)
                 for i, a in enumerate(angles.split()))


def _path(x: float, z: float, outcome: str = "reached", returned: bool = True) -> NavigationPath:
    w = [Waypoint(3.5, 0.8, 0.0, "far", 1), Waypoint((3.5 + x) / 2, (0.8 + z) / 2, 0.0, "far", 2),
         Waypoint(x - 1.0, z - 1.0, 45.0, "near", 3)]
    if outcome == "reached":
        w += [Waypoint(x - 1.2, z, 90.0, "orbit", 4), Waypoint(x, z - 1.2, 0.0, "orbit", 5)]
        if returned:
            w += [Waypoint(3.5, 0.8, 180.0, "return", 6)]
    return NavigationPath(tuple(w), outcome, returned and outcome == "reached")


def living_room_fixture(run_id: str = "fixture-living-room") -> KnowledgeBase:
    """A run over ``living-room`` with hand-known completeness against its frozen manifest.

    Per manifest target (views required): sofa (4) completed; coffee_table (2) completed
    with 3 views but no rationale (log incomplete); armchair_west (4) 2 of 4 views, recovery
    unresolved; armchair_east (4) path failed, no views; tv_stand (2) via the grouped
    ``media_set`` trace, tv (2) as its member; bookcase (2) recovered its second view;
    floor_lamp (2) completed but never returned to the scan state (path incomplete);
    plant (2) never observed; painting (2) observed 2.6 m off (unmatched). A spurious tv
    trace matches nothing.
    """
    kb = KnowledgeBase(RunInfo(run_id, "world:living-room", "living-room", started_at="2026-12-14T00:00:00",
                               detector="fixture", brain="rules", seed=7, config_json='{"fixture": true}'))
    frames = tuple(FrameRec(f"s0f{i}", f"scans/s0f{i}.jpg", 3.5, 1.6, 0.8, 30.0 * i, 0.0, i) for i in range(12))
    dets = []
    positions = {"sofa": (3.5, 2.2), "coffee_table": (3.5, 3.8), "armchair_west": (1.4, 3.8),
                 "armchair_east": (5.6, 3.8), "media_set": (3.5, 5.6), "tv": (3.5, 5.6), "bookcase": (0.3, 1.6),
                 "floor_lamp": (6.4, 5.4), "painting": (6.9, 5.0), "ghost_tv": (1.0, 5.5),
                 "unconfirmed_probe": (2.0, 2.0)}
    # which way each object faces in the living-room spec (the manifest's yaw_deg)
    yaws = {"media_set": 180.0, "tv": 180.0, "sofa": 0.0, "armchair_west": 90.0, "armchair_east": 270.0,
            "bookcase": 90.0, "painting": 270.0}
    labels = {"sofa": "sofa", "coffee_table": "table", "armchair_west": "chair", "armchair_east": "chair",
              "media_set": "cabinet", "tv": "tv", "bookcase": "shelf", "floor_lamp": "lamp",
              "painting": "picture_frame", "ghost_tv": "tv", "unconfirmed_probe": "stool"}
    for i, name in enumerate(positions):
        dets.append(DetectionRec(f"d{i}", frames[i % 12].id, labels[name], 0.9, (10.0, 20.0, 60.0, 90.0)))
    kb.add_scan(Scan("s0", 0, frames, tuple(dets)))
    det = {name: (f"d{i}",) for i, name in enumerate(positions)}

    def trace(name: str, status: str, views: str, required: int, reachable: str, **kw) -> ObjectTrace:
        x, z = positions[name]
        defaults = dict(detections=det[name], scans=("s0",),
                        selected=SelectedTarget(f"{labels[name]} is task-relevant and visible", 0.7, 0,
                                                (("sem", 1.0), ("vis", 0.5), ("prom", 0.3), ("dist", 0.4),
                                                 ("repeat", 0.0))),
                        path=_path(x, z), views=_views(views, object_yaw=yaws.get(name, 0.0)) if views else (),
                        expected=ExpectedViews(tuple(reachable.split()), required, "capture policy"),
                        rationale=f"{labels[name]} documented for regression checks")
        defaults.update(kw)
        return ObjectTrace(name, labels[name], (x, 0.0, z), status, (1.0, 1.0, 1.0), **defaults)

    kb.add_trace(trace("sofa", "completed", "front left back right", 4, "front left back right"))
    kb.add_trace(trace("coffee_table", "completed", "front left right", 2, "front left right", rationale=""))
    kb.add_trace(trace("armchair_west", "partial", "front left", 4, "front left back right",
                       failures=(Failure("missing_view", "back and right blocked by the sofa", 40),),
                       recovery=Recovery(True, "unresolved", "east", (), "no matching candidate from the east side")))
    kb.add_trace(trace("armchair_east", "failed", "", 4, "front left back right",
                       path=_path(5.6, 3.8, outcome="failed"),
                       failures=(Failure("path_failure", "blocked between the coffee table and the wall", 55),)))
    tv = trace("tv", "completed", "", 2, "front left right", path=None, selected=None, expected=None)
    kb.add_trace(trace("media_set", "completed", "front left", 2, "front left right", group="tv set",
                       members=(tv,)))
    kb.add_trace(trace("bookcase", "partial", "front", 2, "front left right"))
    kb.add_recovery("bookcase", Recovery(True, "recovered", "left", ("left",), "rescanned from the south-west"),
                    _views("left", recovered=True, object_yaw=yaws["bookcase"]))
    lamp = trace("floor_lamp", "completed", "back left", 2, "back left", path=_path(6.4, 5.4, returned=False))
    kb.add_trace(lamp)
    kb.add_trace(trace("painting", "completed", "front left", 2, "front left right"))
    kb.add_trace(trace("ghost_tv", "completed", "front left", 2, "front left right"))
    probe = trace("unconfirmed_probe", "partial", "", 2, "front left", detections=(), scans=(), path=None,
                  selected=None)
    kb.add_trace(replace(probe, views=_views("front", confirmed=False)))
    kb.add_skip(Skip("k0", "cand_plant", "plant", "hidden behind the armchair from every scan view", 1))
    kb.add_skip(Skip("k1", "cand_frame", "picture_frame", "already covered by trace painting", 2))
    for i, hook in enumerate(("task", "rank", "rank", "verify")):
        kb.add_model_call(ModelCall(f"c{i}", hook, "rules", f"{hook} prompt", f"{hook} answer", 100 + i, 20 + i,
                                    0.01, 0.0))
    for step in range(0, 60, 10):
        kb.add_coverage(CoveragePoint(step, step * 0.5, step // 10, step // 15, step // 5, step * 2))
    kb.finish("2026-12-14T00:05:00", 300.0)
    return kb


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
