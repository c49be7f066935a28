"""Hand-made runs for the diff tests: a few objects with known sides, appearances and paths.

Each object is a dict: ``id``, ``category``, ``x``, ``z`` (and ``y``), ``asset`` (its look: the
same asset gives the same signatures, another asset others), ``sides`` confirmed, ``expected``
(the sides its capture policy held reachable) and ``reason``, ``outcome`` of its path and
``failures``; ``front_deg``, where the run took its front (its sides are named from there), and
``look_as``, the side of the asset each named side shows (a run that named them otherwise).
Every run has one scan whose cameras face every object from 2 m, except where a
``blind`` region says no frame faced it.
"""

from __future__ import annotations

import math
import zlib

import numpy as np

from exploreai.ekb import (DetectionRec, ExpectedViews, Failure, FrameRec, KnowledgeBase, NavigationPath,
                           ObjectTrace, RunInfo, RunWriter, Scan, View, Waypoint)
from exploreai.perception.signature import SIGNATURE_SIZE

_BEARING = {"front": 0.0, "right": 90.0, "back": 180.0, "left": 270.0}


def look(asset: str, side: str, noise: float = 0.0, seed: int = 0) -> tuple[float, ...]:
    """A signature for an asset's side: a fixed random histogram pair, plus a little noise."""
    rng = np.random.default_rng(zlib.crc32(f"{asset}/{side}".encode()))
    colour, edges = rng.random(48) ** 12, rng.random(8) ** 4
    if noise:
        jitter = np.random.default_rng(seed)
        colour = colour * (1 + noise * jitter.random(48))
        edges = edges * (1 + noise * jitter.random(8))
    out = np.concatenate([colour / colour.sum(), edges / edges.sum()])
    assert out.shape == (SIGNATURE_SIZE,)
    return tuple(float(v) for v in out)


def trace(o: dict, seed: int = 0) -> ObjectTrace:
    x, z, y = o["x"], o["z"], o.get("y", 0.5)
    views = []
    front = o.get("front_deg", 0.0)  # where this run took the object's front: its sides are named from there
    for i, side in enumerate(o.get("sides", ())):
        b = math.radians(_BEARING[side] + front)
        cx, cz = x + 1.5 * math.sin(b), z + 1.5 * math.cos(b)
        facing = (_BEARING[side] + front + 180) % 360
        views.append(View(side, facing, 1.0 + i, True, 0.9, f"views/{o['id']}_{side}.png",
                          f"views/{o['id']}_{side}_frame.png", look(o.get("asset", o["category"]),
                                                                     o.get("look_as", {}).get(side, side),
                                                                     o.get("noise", 0.02), seed + i),
                          step=10 + i, camera=(cx, 1.6, cz, facing, 0.0),
                          box=(200.0, 100.0, 400.0, 300.0)))
    expected = tuple(o.get("expected", o.get("sides", ())))
    outcome = o.get("outcome", "reached")
    status = o.get("status", "completed" if views and outcome == "reached" else ("partial" if views else "failed"))
    path = NavigationPath((Waypoint(0.0, -3.0, 0.0, "far", 1), Waypoint(x, z - 1.5, 0.0, "near", 2)), outcome,
                          returned=outcome == "reached")
    return ObjectTrace(o["id"], o["category"], (x, y, z), status, (o.get("width", 0.6), 0.8, o.get("width", 0.6)),
                       detections=(f"d-{o['id']}",), scans=("s0",), path=path, views=tuple(views),
                       expected=ExpectedViews(expected, min(len(expected), o.get("required", 4)),
                                              o.get("reason", "free-standing: 4 views")) if expected else None,
                       failures=tuple(Failure(k, d, 5) for k, d in o.get("failures", ())))


def build(objects: list[dict], run_id: str, scene: str = "toy", version: str = "base", seed: int = 0,
          blind: tuple[float, float, float] | None = None, faced: tuple[tuple[float, float], ...] = ()) -> KnowledgeBase:
    """A run over ``objects``; ``blind=(x, z, r)``: no camera faced anything within r of (x, z);
    ``faced``: places a camera faced from 2 m where no object is (a removed object's place)."""
    kb = KnowledgeBase(RunInfo(run_id, f"world:{scene}", scene, version=version, started_at="2026-12-17T00:00:00",
                               detector="fixture", width=640, height=360, hfov_deg=90.0))
    frames, dets = [], []
    for o in objects:
        if blind and math.dist((o["x"], o["z"]), blind[:2]) <= blind[2]:
            continue
        fid = f"f-{o['id']}"
        frames.append(FrameRec(fid, f"scans/{fid}.png", o["x"], 1.6, o["z"] - 2.0, 0.0, 0.0, 1))
        dets.append(DetectionRec(f"d-{o['id']}", fid, o["category"], 0.9, (200.0, 100.0, 400.0, 300.0)))
    frames += [FrameRec(f"f-place{i}", f"scans/f-place{i}.png", x, 1.6, z - 2.0, 0.0, 0.0, 1)
               for i, (x, z) in enumerate(faced)]
    if blind:  # a camera elsewhere, facing away from the blind region
        frames.append(FrameRec("f-away", "scans/f-away.png", blind[0], 1.6, blind[1] - blind[2] - 3.0, 180.0, 0.0, 1))
    kb.add_scan(Scan("s0", 0, tuple(frames), tuple(dets)))
    for o in objects:
        kb.add_trace(trace(o, seed))
    kb.finish()
    return kb


def write(folder, objects: list[dict], run_id: str, **kw):
    RunWriter(folder).checkpoint(build(objects, run_id, **kw))
    return folder
