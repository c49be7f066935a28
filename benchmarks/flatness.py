"""The orbit's "no sides" judgement, calibrated: how long a run of flat frames each object gives.

    python benchmarks/flatness.py [--places 14] [--seed 91000] [--per-place 10] [--doom-things 25] [--json]

Orbits objects every 10° with the oracle's boxes (ground truth, so perception is out of it) and
measures :func:`exploreai.exploration.views.flatness` in each frame: Freedoom things on freedoom1's
E1M1, E1M2 and E2M2 (a level view, 1.5–3 m away, as Doom's orbit stands), and the objects of the six
built-in scenes and of ``--places`` random places (``exploreai.training.places``, from ``--seed``;
1.2–2.5 m beyond their half-width, the camera at 1.6 m pitched at their middle, as the world's orbit
looks). Reports, per source, how many objects give a run of consecutive flat frames (``>= FLAT``)
of 40° or more (:data:`~exploreai.exploration.views.BILLBOARD_SPREAD_DEG`, where the orbit stops
and one view completes the trace) and the longest such run. Goal: every sprite that shows long
enough passes, no world object does. The random places' seeds are not those the generalisation
benchmark scores (70000+, 80007+).
"""

from __future__ import annotations

import argparse
import json
import math
import random

import numpy as np

STEP_DEG = 10


def _box(mask: np.ndarray) -> tuple[int, int, int, int]:
    ys, xs = np.nonzero(mask)
    return int(xs.min()), int(ys.min()), int(xs.max()) + 1, int(ys.max()) + 1


def _longest_run(flat: list[bool]) -> int:
    """The longest run of consecutive flat frames round the circle, in degrees."""
    best = cur = 0
    for f in flat + flat:
        cur = cur + 1 if f else 0
        best = max(best, cur)
    return min(best, len(flat)) * STEP_DEG


def _orbit(frame, position, radius: float, b0: float, pitch: float, min_px: int = 40) -> list[bool] | None:
    """Flat or not in each frame of one orbit; None where the object showed in fewer than 9."""
    from exploreai.exploration.views import FLAT, flatness

    flat, seen = [], 0
    for k in range(360 // STEP_DEG):
        b = b0 + STEP_DEG * k
        x = position[0] + radius * math.sin(math.radians(b))
        z = position[2] + radius * math.cos(math.radians(b))
        obs, mask = frame(x, z, (b + 180) % 360, pitch)
        if mask.sum() < min_px:
            flat.append(False)
            continue
        seen += 1
        f = flatness(obs, _box(mask))
        flat.append(f is not None and f >= FLAT)
    return flat if seen >= 9 else None


def doom_runs(per_map: int, rng: random.Random) -> list[dict]:
    from exploreai.app.types import Pose
    from exploreai.doom.app import DoomApp
    from exploreai.oracle.doom import TARGET_CATEGORIES, DoomOracle

    rows = []
    for ref in ("freedoom1/E1M1", "freedoom1/E1M2", "freedoom1/E2M2"):
        app = DoomApp(ref)
        app.reset(seed=0)
        oracle = DoomOracle.for_app(app)
        try:
            things = [o for o in oracle.objects() if o.category in TARGET_CATEGORIES]
            rng.shuffle(things)
            for o in things[:per_map]:
                def frame(x, z, yaw, pitch, o=o):
                    obs = app.place(Pose(x, 0.0, z, yaw))
                    return obs, oracle.instance_ids(obs.pose) == o.instance_id

                run = _orbit(frame, o.position, rng.choice([1.5, 2.0, 2.5, 3.0]), rng.uniform(0, 360), 0.0)
                if run is not None:
                    rows.append({"source": "doom", "where": ref, "category": o.category, "run_deg": _longest_run(run)})
        finally:
            app.close()
            oracle.close()
    return rows


def world_runs(worlds, per_world: int | None, rng: random.Random) -> list[dict]:
    from exploreai.app.types import Observation, Pose
    from exploreai.oracle.world import WorldOracle

    rows = []
    for source, name, world in worlds:
        oracle = WorldOracle(world, 640, 360)
        objects = oracle.objects()
        rng.shuffle(objects)
        for o in objects[:per_world]:
            ext = max(o.size_m[0], o.size_m[2]) / 2
            radius = rng.uniform(max(1.2, 0.75 + ext), 2.5 + ext)
            pitch = math.degrees(math.atan2(o.position[1] + o.size_m[1] / 2 - 1.6, radius))

            def frame(x, z, yaw, pitch, o=o):
                pose = Pose(x, 1.6, z, yaw, pitch)
                res = oracle.frame(pose)
                return Observation(res.rgb, pose, 90.0, 0, False, res.depth_m), res.instance_ids == o.instance_id

            run = _orbit(frame, o.position, radius, rng.uniform(0, 360), pitch)
            if run is not None:
                rows.append({"source": source, "where": name, "category": o.category, "run_deg": _longest_run(run)})
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--places", type=int, default=14)
    ap.add_argument("--seed", type=int, default=91000)
    ap.add_argument("--per-place", type=int, default=10, help="objects orbited per random place")
    ap.add_argument("--doom-things", type=int, default=25, help="things orbited per Doom map")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()

    import exploreai  # noqa: F401  (the offline environment first)
    from exploreai.exploration.views import BILLBOARD_SPREAD_DEG
    from exploreai.training.places import KINDS, random_place
    from exploreai.world import builtin_scenes
    from exploreai.world.app import load_world

    rng = random.Random(args.seed)
    rows = doom_runs(args.doom_things, rng)
    rows += world_runs([("scenes", s, load_world(s)) for s in builtin_scenes()], None, rng)
    places = [random_place(args.seed + i, KINDS[i % len(KINDS)]) for i in range(args.places)]
    rows += world_runs([("places", p.name, load_world(p)) for p in places], args.per_place, rng)
    report = {}
    for source in ("doom", "scenes", "places"):
        sel = [r for r in rows if r["source"] == source]
        if sel:
            passing = [r for r in sel if r["run_deg"] >= BILLBOARD_SPREAD_DEG]
            named = sorted({f"{r['where']}:{r['category']}" for r in (passing if source != "doom" else [])})
            report[source] = {"objects": len(sel), "judged_unsided": len(passing),
                              "longest_run_deg": max(r["run_deg"] for r in sel), "unsided": named}
    print(json.dumps({"report": report, "rows": rows} if args.json else report, indent=2))


if __name__ == "__main__":
    main()
