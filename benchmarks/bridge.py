"""The bridge's overhead per step against in-process, and a whole run both ways.

    python benchmarks/bridge.py [--scene living-room] [--sizes 640x360 192x108] [--steps 400]
                                [--run] [--out runs/bridge] [--json]

Per size, the same fixed input sequence (turns, short moves, a look) is sent to the world
in-process and to the world served by ``exploreai serve`` in another process (frames and depth as
raw bytes over loopback TCP); the figure is the median wall time per step of each, and their
difference. ``--run`` also explores the scene both ways (the oracle detector, so the detector's
own cost does not hide the bridge's; complete mode, seed 0) and compares completeness, steps and
wall time: the bridge must change nothing but the time.
"""

from __future__ import annotations

import argparse
import json
import re
import statistics
import subprocess
import sys
import time
from pathlib import Path


def _inputs(n: int):
    from exploreai.app import Action

    cycle = [Action.turn(10), Action.turn(10), Action.forward(0.3), Action.turn(-15), Action.look(5), Action.look(-5),
             Action.back(0.3), Action.strafe_left(0.2), Action.strafe_right(0.2)]
    return [cycle[i % len(cycle)] for i in range(n)]


def _per_step_ms(app, n: int) -> tuple[float, int]:
    app.reset(seed=0)
    times, nbytes = [], 0
    for action in _inputs(n):
        t0 = time.perf_counter()
        obs = app.act(action)
        times.append((time.perf_counter() - t0) * 1000)
        nbytes = obs.rgb.nbytes + (obs.depth_m.nbytes if obs.depth_m is not None else 0)
    return statistics.median(times), nbytes


def _serve(scene: str, width: int, height: int, once: bool = True):
    cmd = [sys.executable, "-m", "exploreai", "serve", scene, "--width", str(width), "--height", str(height)]
    proc = subprocess.Popen(cmd + (["--once"] if once else []), stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                            text=True)
    line = proc.stdout.readline()
    m = re.search(r"tcp://[0-9.]+:\d+", line)
    if not m:
        proc.kill()
        raise SystemExit(f"exploreai serve did not start: {line!r}")
    return proc, m.group(0)


def step_overhead(scene: str, width: int, height: int, steps: int) -> dict:
    from exploreai.app import make
    from exploreai.bridge import BridgeApp

    with make(f"world:{scene}", width=width, height=height, depth=True) as app:
        _per_step_ms(app, 20)  # warm: the scene loaded, the renderer compiled
        local, nbytes = _per_step_ms(app, steps)
    proc, address = _serve(scene, width, height)
    try:
        with BridgeApp(address) as app:
            _per_step_ms(app, 20)
            bridged, _ = _per_step_ms(app, steps)
    finally:
        proc.wait(timeout=30)
    return {"size": f"{width}x{height}", "steps": steps, "bytes_per_step": nbytes, "in_process_ms": round(local, 2),
            "bridge_ms": round(bridged, 2), "overhead_ms": round(bridged - local, 2),
            "overhead_pct": round(100 * (bridged - local) / local, 1)}


def whole_run(scene: str, out: Path) -> dict:
    from exploreai.runner import explore

    kw = dict(detector="oracle", video=False, seed=0, replace=True)
    local = explore(scene, out=out / "local", **kw).summary()
    proc, address = _serve(scene, 640, 360)
    try:
        bridged = explore(f"bridge:{address}", out=out / "bridged", **kw).summary()
    finally:
        proc.wait(timeout=60)
    keys = ("traces", "steps", "object", "view", "wall_s")
    return {"in_process": {k: local[k] for k in keys}, "bridge": {k: bridged[k] for k in keys},
            "same_result": all(local[k] == bridged[k] for k in keys if k != "wall_s")}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", default="living-room")
    ap.add_argument("--sizes", nargs="+", default=["640x360", "192x108"])
    ap.add_argument("--steps", type=int, default=400)
    ap.add_argument("--run", action="store_true", help="also explore the scene in-process and over the bridge")
    ap.add_argument("--out", type=Path, default=Path("runs/bridge"))
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    rows = []
    for size in args.sizes:
        w, h = (int(v) for v in size.lower().split("x"))
        rows.append(step_overhead(args.scene, w, h, args.steps))
    result = {"scene": args.scene, "per_step": rows}
    if args.run:
        result["run"] = whole_run(args.scene, args.out)
    if args.json:
        print(json.dumps(result, indent=2))
        return
    print(f"{'size':>9} {'bytes/step':>11} {'in-process':>11} {'bridge':>8} {'overhead':>9}")
    for r in rows:
        print(f"{r['size']:>9} {r['bytes_per_step']:>11,} {r['in_process_ms']:>9.2f}ms {r['bridge_ms']:>6.2f}ms "
              f"{r['overhead_ms']:>+7.2f}ms ({r['overhead_pct']:+.0f}%)")
    if args.run:
        r = result["run"]
        for side in ("in_process", "bridge"):
            s = r[side]
            print(f"{side:>10}: {s['traces']} traces, {s['steps']} steps, object {s['object']:.3f} view "
                  f"{s['view']:.3f}, {s['wall_s']:.1f} s")
        print("same completeness and steps:", r["same_result"])


if __name__ == "__main__":
    main()
