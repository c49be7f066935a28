"""Why the same commit and seed give different runs on different machines (issue 18), measured.

    python benchmarks/determinism.py --perturb living-room [--eps 1e-6 1e-7] [--rng 0]
    python benchmarks/determinism.py --hashseed living-room [--hashseeds 1 2]
    python benchmarks/determinism.py --numerics living-room
    python benchmarks/determinism.py --isa [--frames 20] [--repeats 2]
    python benchmarks/determinism.py --export
    python benchmarks/determinism.py --against OTHER_MACHINES_WORK_DIR
    [--json] [--work /tmp/exploreai-determinism] [--reuse]

An exploration is a chaotic system: the detector's boxes and confidences feed position
estimates, approach poses and thresholded decisions, and every later step follows from them.
Each check below runs its explorations and detector passes in subprocesses of their own, one at
a time, and compares them bit for bit:

``--perturb SCENE``
    Sensitivity. The complete exploration as is, and again with every detection's box
    coordinates and confidence multiplied by ``(1 + e)``, ``e`` uniform in ``[-EPS, EPS]``
    (default 1e-6: 8 to 16 float32 ulps, the size of the last-bits differences another CPU's
    kernels give the network's outputs) from a seeded RNG. The perturbation is applied after the
    detector's own thresholds (conf, NMS, area, cross-label), so it is a lower bound on what a
    real last-bits difference does. Reports steps, traces and score of both, the first step at
    which the camera poses differ (exactly, and by more than 1 mm or 0.01 degrees), the first
    detect call whose detections differ in kind (count, label or a box moved by 0.5 px), and how
    many of the trace rows (trace id, status, confirmed views, x and z in mm) the runs share.
``--hashseed SCENE``
    The same exploration under ``PYTHONHASHSEED=1`` and ``=2``: anything that iterates a set or
    dict of strings in hash order would show here.
``--numerics SCENE``
    The same exploration with numpy's SIMD dispatch capped below AVX2 (``NPY_DISABLE_CPU_FEATURES
    =X86_V3``: its sorts and float32 sin, cos, exp and log change with it), OpenBLAS on its
    Sandybridge kernels (``OPENBLAS_CORETYPE``) and one BLAS thread,
    against as is: a local proxy for numpy and OpenBLAS choosing other kernels on another CPU
    (an AVX-512 machine runs numpy's X86_V4 loops and OpenBLAS's SkylakeX kernels, which cannot
    run here). The rendered frames of ``--isa`` are also compared under these settings.
``--isa``
    The network itself. Renders ``--frames`` frames of ``city`` (turns of 18 degrees, a step
    forward every fifth), then runs the shipped detector on them under: onnxruntime as shipped;
    onnxruntime without its layout optimisation (the NCHWc block size it picks is 8 with AVX2
    and 16 with AVX-512: a proxy for what another ISA changes); torch as is, with
    ``ATEN_CPU_CAPABILITY=default``, with ``ONEDNN_MAX_CPU_ISA=SSE41``, on two threads (ultralytics sets torch to
    ``min(8, CPUs - 1)`` threads: one here, eight on a 16-core machine); and a
    candidate reproducible configuration (``repro``: torch, oneDNN off, ``MKL_CBWR=COMPATIBLE``,
    ``ATEN_CPU_CAPABILITY=default``, one thread), the same pinned to AVX2 code paths
    (``repro-avx2``: ``MKL_CBWR=AVX2,STRICT``, ``ATEN_CPU_CAPABILITY=avx2``), and their variants
    under other ISA settings. (``repro`` on two threads is left out: it differs from one thread,
    and took about 8 s a call here, MKL and ATen's threads oversubscribing two cores.)
    Reports, per pair, how many frames and detections differ (bitwise; matched by label and IoU,
    the largest confidence and box differences, detections present in one only) and the median
    ms per ``detect`` call at the render size (640x360).
``--export``
    Exports the shipped ``.pt`` to ONNX twice (the export each machine makes on first use and
    caches under ``~/.cache/exploreai/detector``) and compares them with the cached one: the
    files, the computation graphs (nodes and weights, without the export's date and shape
    annotations) and the detections on the ``--frames`` city frames.

``--against DIR``
    Another machine's ``--work`` folder, copied here: its frames, detections per configuration
    and run records against this one's (run the same checks on both first). This is the real
    cross-CPU test the local proxies above stand in for.

What it found (issue 18; a 2-core AMD EPYC with AVX2 and FMA, no AVX-512; numpy 2.4.6 with
OpenBLAS 0.3.31, onnxruntime 1.32, torch 2.14.1 with MKL 2024.2 and oneDNN 3.12):

* A run is reproducible on one machine: across processes, with ``PYTHONHASHSEED`` 1 and 2, and
  for every detector configuration run twice, bit for bit.
* It is not stable against last bits. ``--perturb living-room`` at 1e-6 and at 1e-7 (one float32
  ulp) moves the camera from step 82 and re-rolls the run (2,187 steps against 2,201 and 2,184;
  4 and 17 of 22 trace rows the same). The network's own ISA-dependent differences are of that
  size (``--isa``: up to 9e-7 in confidence and 2e-4 px in a box, in half the frames).
* What differs between CPUs, found with the proxies: (1) onnxruntime's MLAS kernels are chosen
  by the CPU and cannot be pinned (its layout pass alone changes the last bits); (2) numpy's
  default ``argsort`` is a SIMD sort whose order of ties depends on the SIMD level, and the
  frontier goals sort grid distances, full of ties: a discrete flip (``city`` re-rolled from
  step 89 under ``--numerics`` with nothing else different); (3) numpy's float32 sin/cos, used to
  build lathed assets and the wood texture, round differently per SIMD level; (4) OpenBLAS,
  whose kernels are chosen by the CPU, transforms every vertex of the world (``@``) and does
  the engine's small fits (``np.linalg.svd``, ``solve``, ``@``). With (2)-(4) written without
  BLAS, LAPACK, SIMD transcendental functions and unstable sorts, ``living-room`` and ``city``
  ran bit-identical under ``--numerics``; ``repro`` and ``repro-avx2`` are bit-identical under
  every ISA setting that can be varied here, at about 4x and 2x onnxruntime's single-thread
  time per call. An AVX-512 machine is the test these proxies cannot replace: ``--against``.

Only the package's public API and subprocesses are used; everything is written under ``--work``.
Timings share the machine with whatever else runs on it: compare them within one report only.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import statistics
import subprocess
import sys
import time
from collections import Counter
from pathlib import Path

HERE = Path(__file__).resolve()
POSE_TOL_M, YAW_TOL_DEG, BOX_TOL_PX = 1e-3, 1e-2, 0.5

#: the numerics proxy: numpy below AVX2, OpenBLAS's pre-FMA kernels, one BLAS thread
NUMERICS_ENV = {"NPY_DISABLE_CPU_FEATURES": "X86_V3", "OPENBLAS_CORETYPE": "Sandybridge",
                "OPENBLAS_NUM_THREADS": "1"}
#: the candidate reproducible detector configuration (with --threads 1 --no-mkldnn, torch backend)
REPRO_ENV = {"MKL_CBWR": "COMPATIBLE", "ATEN_CPU_CAPABILITY": "default"}
#: the same pinned to AVX2 code paths: reproducible on any CPU with AVX2 (an AVX-512 one too)
REPRO_AVX2_ENV = {"MKL_CBWR": "AVX2,STRICT", "ATEN_CPU_CAPABILITY": "avx2"}

#: (name, backend, extra environment, child flags)
ISA_CONFIGS = (
    ("onnx", "onnx", {}, []),
    ("onnx-prepost-sse", "onnx", {"ATEN_CPU_CAPABILITY": "default", "OPENCV_CPU_DISABLE": "AVX,AVX2,FMA3",
                                  **NUMERICS_ENV}, []),
    ("onnx-no-layout", "onnx", {}, ["--ort-opt", "extended"]),
    ("torch", "torch", {}, []),
    ("torch-aten-default", "torch", {"ATEN_CPU_CAPABILITY": "default"}, []),
    ("torch-onednn-sse41", "torch", {"ONEDNN_MAX_CPU_ISA": "SSE41"}, []),
    ("onnx-1-thread", "onnx", {}, ["--threads", "1"]),
    ("torch-2-threads", "torch", {}, ["--threads", "2"]),
    ("repro", "torch", REPRO_ENV, ["--threads", "1", "--no-mkldnn"]),
    ("repro-aten-avx2", "torch", {**REPRO_ENV, "ATEN_CPU_CAPABILITY": "avx2"}, ["--threads", "1", "--no-mkldnn"]),
    ("repro-mkl-avx2", "torch", {**REPRO_ENV, "MKL_CBWR": "AVX2"}, ["--threads", "1", "--no-mkldnn"]),
    ("repro-mkl-auto", "torch", {"ATEN_CPU_CAPABILITY": "default"}, ["--threads", "1", "--no-mkldnn"]),
    ("repro-sse", "torch", {**REPRO_ENV, "ONEDNN_MAX_CPU_ISA": "SSE41", **NUMERICS_ENV,
                            "OPENCV_CPU_DISABLE": "AVX,AVX2,FMA3"}, ["--threads", "1", "--no-mkldnn"]),
    # the same idea pinned to AVX2 code paths (every x86-64 CPU since about 2015 has them): faster
    ("repro-avx2", "torch", REPRO_AVX2_ENV, ["--threads", "1", "--no-mkldnn"]),
    ("repro-avx2-sse", "torch", {**REPRO_AVX2_ENV, "ONEDNN_MAX_CPU_ISA": "SSE41", **NUMERICS_ENV,
                                 "OPENCV_CPU_DISABLE": "AVX,AVX2,FMA3"}, ["--threads", "1", "--no-mkldnn"]),
)
#: which pairs the report compares: (reference, other, what it shows)
ISA_PAIRS = (
    ("onnx", "onnx-prepost-sse", "onnx: pre/post-processing (cv2, numpy, ATen) below AVX2"),
    ("onnx", "onnx-no-layout", "onnx: NCHWc layout off (block size is ISA-dependent)"),
    ("onnx", "torch", "backend: onnx vs torch"),
    ("torch", "torch-aten-default", "torch: ATEN_CPU_CAPABILITY=default vs avx2"),
    ("torch", "torch-onednn-sse41", "torch: ONEDNN_MAX_CPU_ISA=SSE41 vs unset"),
    ("onnx", "onnx-1-thread", "onnx: 1 thread vs default (2 here)"),
    ("torch", "torch-2-threads", "torch: 2 threads vs default (1 here)"),
    ("repro", "repro-aten-avx2", "repro: ATEN_CPU_CAPABILITY=avx2"),
    ("repro", "repro-mkl-avx2", "repro: MKL_CBWR=AVX2"),
    ("repro", "repro-mkl-auto", "repro: MKL_CBWR unset"),
    ("repro", "repro-sse", "repro: numpy/OpenBLAS/cv2/oneDNN below AVX2"),
    ("torch", "repro", "repro vs torch default"),
    ("repro-avx2", "repro-avx2-sse", "repro-avx2: numpy/OpenBLAS/cv2/oneDNN below AVX2"),
    ("repro", "repro-avx2", "repro-avx2 vs repro"),
)


# --------------------------------------------------------------------------- children

def child_run(args) -> None:
    """One complete exploration; writes its record (steps, score, traces, poses, detections)."""
    import numpy as np

    import exploreai
    from exploreai.app import Wrapper
    from exploreai.perception import Detection
    from exploreai.runner import explore, make_detector

    class Trail(Wrapper):
        """Keeps every observation's pose (and whether the motion was refused)."""

        def __init__(self, app) -> None:
            super().__init__(app)
            self.poses: list = []

        def _keep(self, obs):
            p = obs.pose
            self.poses.append([p.x_m, p.y_m, p.z_m, p.yaw_deg, p.pitch_deg, bool(obs.blocked)])
            return obs

        def reset(self, *, seed=None):
            return self._keep(self.app.reset(seed=seed))

        def act(self, action):
            return self._keep(self.app.act(action))

    class Logged:
        """The detector, each call's detections kept; with ``eps``, each value times (1 + e)."""

        def __init__(self, detector, eps: float, rng: int) -> None:
            self.detector, self.eps = detector, eps
            self.rng = np.random.default_rng(rng)
            self.name = getattr(detector, "name", "")
            self.calls: list = []
            self.steps: list = []  # the step of each call's observation

        @property
        def classes(self):
            return self.detector.classes

        def detect(self, obs):
            dets = self.detector.detect(obs)
            if self.eps:
                out = []
                for d in dets:
                    e = self.rng.uniform(-self.eps, self.eps, 5)
                    out.append(Detection(d.label, d.confidence * (1 + e[0]),
                                         tuple(v * (1 + ei) for v, ei in zip(d.box, e[1:]))))
                dets = out
            self.calls.append([[d.label, d.confidence, *d.box] for d in dets])
            self.steps.append(obs.step)
            return dets

    world = exploreai.make(f"world:{args.scene}", depth=True)
    app = Trail(world)
    detector = Logged(make_detector("yolo", world), args.child_eps, args.rng)
    t0 = time.perf_counter()
    try:
        result = explore(app, out=Path(args.out).with_suffix(""), detector=detector, video=False, replace=True)
    finally:
        world.close()
    wall = time.perf_counter() - t0
    s = result.summary()
    traces = exploreai.load(result.folder).traces()
    rows = [[str(r.trace_id), str(r.category), str(r.status), int(r.views_confirmed),
             int(round(float(r.x) * 1000)), int(round(float(r.z) * 1000))] for r in traces.itertuples()]
    record = {"scene": args.scene, "eps": args.child_eps, "rng": args.rng, "steps": result.steps,
              "object": s.get("object"), "view": s.get("view"), "traces": rows, "poses": app.poses,
              "detections": detector.calls, "detect_steps": detector.steps, "wall_s": round(wall, 1),
              "env": {k: os.environ.get(k) for k in ("PYTHONHASHSEED", *NUMERICS_ENV) if k in os.environ}}
    Path(args.out).write_text(json.dumps(record))


def render_frames(n: int, scene: str = "city"):
    import numpy as np

    import exploreai
    from exploreai.app import Action, Control

    app = exploreai.make(f"world:{scene}", depth=True)
    try:
        obs = app.reset(seed=0)
        rgb, depth = [obs.rgb], [obs.depth_m]
        for i in range(1, n):
            action = Action(Control.MOVE_FORWARD, 2.0) if i % 5 == 0 else Action(Control.TURN, 18.0)
            obs = app.act(action)
            rgb.append(obs.rgb)
            depth.append(obs.depth_m)
    finally:
        app.close()
    return np.stack(rgb), np.stack(depth)


def child_render(args) -> None:
    import numpy as np

    rgb, depth = render_frames(args.frames)
    np.savez(args.out, rgb=rgb, depth=depth)


def child_detect(args) -> None:
    """The detector on saved frames under this process's settings; writes detections and timings."""
    import numpy as np

    if args.ort_opt or args.threads:
        import onnxruntime as ort

        made = ort.InferenceSession

        def session(path, sess_options=None, *a, **k):  # ultralytics builds the session: set its options
            so = sess_options or ort.SessionOptions()
            if args.ort_opt:
                so.graph_optimization_level = {"basic": ort.GraphOptimizationLevel.ORT_ENABLE_BASIC,
                                               "extended": ort.GraphOptimizationLevel.ORT_ENABLE_EXTENDED,
                                               "all": ort.GraphOptimizationLevel.ORT_ENABLE_ALL}[args.ort_opt]
            if args.threads:
                so.intra_op_num_threads = args.threads
            return made(path, so, *a, **k)

        ort.InferenceSession = session
    import torch

    if args.threads:
        torch.set_num_threads(args.threads)
    if args.no_mkldnn:
        torch.backends.mkldnn.enabled = False
    import exploreai  # noqa: F401
    from exploreai.perception import YoloDetector

    frames = np.load(args.frames_file)["rgb"]
    det = YoloDetector(backend=args.backend).load()
    if args.threads:  # ultralytics sets torch's threads on load (to min(8, CPUs - 1)): set them after
        torch.set_num_threads(args.threads)
    out = [[[d.label, d.confidence, *d.box] for d in det.detect_frame(f)] for f in frames]
    ms = []
    for _ in range(args.repeats):
        for f in frames:
            t0 = time.perf_counter()
            det.detect_frame(f)
            ms.append((time.perf_counter() - t0) * 1000)
    info = {"backend": det.backend, "torch_capability": torch.backends.cpu.get_cpu_capability(),
            "torch_threads": torch.get_num_threads(), "mkldnn": torch.backends.mkldnn.enabled}
    Path(args.out).write_text(json.dumps({"dets": out, "ms": ms, "info": info}))


# --------------------------------------------------------------------------- parent

def spawn(flags: list[str], env: dict | None = None) -> None:
    full = {**os.environ, **(env or {})}
    subprocess.run([sys.executable, str(HERE), *flags], env=full, check=True, stdout=subprocess.DEVNULL)


def run_scene(work: Path, name: str, scene: str, env: dict | None = None, eps: float = 0.0, rng: int = 0,
              reuse: bool = False) -> dict:
    out = work / f"run-{scene}-{name}.json"
    if reuse and out.exists():  # a record this script wrote earlier, under the same name (same settings)
        return json.loads(out.read_text())
    spawn(["--child-run", scene, "--out", str(out), "--child-eps", repr(eps), "--rng", str(rng)], env)
    return json.loads(out.read_text())


def _coarse(call: list) -> list:
    return sorted((d[0], *(round(v / BOX_TOL_PX) for v in d[2:])) for d in call)


def _step(run: dict, call: int | None) -> int | None:
    steps = run.get("detect_steps") or []
    return steps[call] if call is not None and call < len(steps) else None


def compare_runs(a: dict, b: dict) -> dict:
    """Where and how much two run records differ."""
    pa, pb = a["poses"], b["poses"]
    first_exact = next((i for i, (x, y) in enumerate(zip(pa, pb)) if x != y), None)
    first_coarse = next((i for i, (x, y) in enumerate(zip(pa, pb))
                         if max(abs(x[0] - y[0]), abs(x[1] - y[1]), abs(x[2] - y[2])) > POSE_TOL_M
                         or abs(x[3] - y[3]) > YAW_TOL_DEG or abs(x[4] - y[4]) > YAW_TOL_DEG or x[5] != y[5]), None)
    if first_exact is None and len(pa) != len(pb):
        first_exact = min(len(pa), len(pb))
    if first_coarse is None and len(pa) != len(pb):
        first_coarse = min(len(pa), len(pb))
    da, db = a["detections"], b["detections"]
    det_exact = next((i for i, (x, y) in enumerate(zip(da, db)) if x != y), None)
    det_coarse = next((i for i, (x, y) in enumerate(zip(da, db)) if _coarse(x) != _coarse(y)), None)
    ta, tb = [tuple(r) for r in a["traces"]], [tuple(r) for r in b["traces"]]
    shared = len(set(ta) & set(tb))
    # trace ids count traces in order of finding: one extra early trace renumbers every later one
    ca, cb = Counter(r[1:] for r in ta), Counter(r[1:] for r in tb)
    loose = lambda rows: Counter((*r[1:4], round(r[4], -1), round(r[5], -1)) for r in rows)  # noqa: E731
    return {"identical": pa == pb and da == db and ta == tb and a["steps"] == b["steps"],
            "steps": [a["steps"], b["steps"]], "traces": [len(ta), len(tb)], "shared_trace_rows": shared,
            "only_a": len(ta) - shared, "only_b": len(tb) - shared,
            "shared_rows_ids_ignored": sum((ca & cb).values()),
            "shared_rows_ids_ignored_1cm": sum((loose(ta) & loose(tb)).values()),
            "object": [a["object"], b["object"]], "view": [a["view"], b["view"]],
            "first_pose_diff_step": first_exact, "first_pose_diff_over_tol_step": first_coarse,
            "detect_calls": [len(da), len(db)], "first_detection_diff_call": det_exact,
            "first_detection_kind_diff_call": det_coarse,
            "first_detection_diff_step": _step(a, det_exact), "first_detection_kind_diff_step": _step(a, det_coarse),
            "wall_s": [a["wall_s"], b["wall_s"]]}


def print_runs(title: str, names: tuple[str, str], c: dict) -> None:
    print(title)
    for i, n in enumerate(names):
        print(f"  {n:<12} steps {c['steps'][i]:>5}  traces {c['traces'][i]:>3}  object {c['object'][i]}  "
              f"view {c['view'][i]}  detect calls {c['detect_calls'][i]}  ({c['wall_s'][i]} s)")
    if c["identical"]:
        print("  bit-identical: every pose, every detection, every trace row")
        return
    print(f"  poses first differ at step {c['first_pose_diff_step']} (by > {POSE_TOL_M * 1000:g} mm or "
          f"{YAW_TOL_DEG} deg: step {c['first_pose_diff_over_tol_step']})")
    print(f"  detections first differ at call {c['first_detection_diff_call']}, step "
          f"{c['first_detection_diff_step']} (in count, label or a box moved >= {BOX_TOL_PX} px: call "
          f"{c['first_detection_kind_diff_call']}, step {c['first_detection_kind_diff_step']})")
    print(f"  trace rows (id, status, views, x, z mm): {c['shared_trace_rows']} shared, {c['only_a']} only in "
          f"{names[0]}, {c['only_b']} only in {names[1]}; ids ignored: {c['shared_rows_ids_ignored']} shared "
          f"({c['shared_rows_ids_ignored_1cm']} with x, z to 1 cm)")


def perturb(args, work: Path) -> dict:
    base = run_scene(work, "base", args.perturb, reuse=args.reuse)
    out = {}
    for eps in args.eps:
        pert = run_scene(work, f"eps{eps:g}-rng{args.rng}", args.perturb, eps=eps, rng=args.rng, reuse=args.reuse)
        out[f"{eps:g}"] = c = compare_runs(base, pert)
        if not args.json:
            print_runs(f"--perturb {args.perturb}: every detection value times (1 + e), |e| <= {eps:g} "
                       f"(rng {args.rng})", ("as is", "perturbed"), c)
    return out


def hashseed(args, work: Path) -> dict:
    runs = [run_scene(work, f"hash{h}", args.hashseed, {"PYTHONHASHSEED": str(h)}, reuse=args.reuse)
            for h in args.hashseeds]
    c = compare_runs(runs[0], runs[1])
    if not args.json:
        print_runs(f"--hashseed {args.hashseed}: PYTHONHASHSEED={args.hashseeds[0]} vs {args.hashseeds[1]}",
                   tuple(f"hash {h}" for h in args.hashseeds[:2]), c)
    return c


def numerics(args, work: Path) -> dict:
    base = run_scene(work, "base", args.numerics, reuse=args.reuse)
    capped = run_scene(work, "numerics", args.numerics, NUMERICS_ENV, reuse=args.reuse)
    c = compare_runs(base, capped)
    if not args.json:
        print_runs(f"--numerics {args.numerics}: " + " ".join(f"{k}={v}" for k, v in NUMERICS_ENV.items()),
                   ("as is", "capped"), c)
    return c


def _match(a: list, b: list) -> tuple[int, float, float]:
    """Detections of one frame matched by label and IoU: (unmatched, max |dconf|, max |dbox| px)."""
    from exploreai.perception import iou

    left, dconf, dbox, unmatched = list(b), 0.0, 0.0, 0
    for d in a:
        cands = [(iou(tuple(d[2:]), tuple(e[2:])), k) for k, e in enumerate(left) if e[0] == d[0]]
        best = max(cands, default=(0.0, -1))
        if best[0] < 0.5:
            unmatched += 1
            continue
        e = left.pop(best[1])
        dconf = max(dconf, abs(d[1] - e[1]))
        dbox = max(dbox, max(abs(x - y) for x, y in zip(d[2:], e[2:])))
    return unmatched + len(left), dconf, dbox


def compare_dets(a: list, b: list) -> dict:
    frames = sum(x != y for x, y in zip(a, b))
    n = sum(len(x) for x in a)
    same = sum(sum(d in y for d in x) for x, y in zip(a, b))
    unmatched, dconf, dbox = 0, 0.0, 0.0
    for x, y in zip(a, b):
        u, c, bx = _match(x, y)
        unmatched, dconf, dbox = unmatched + u, max(dconf, c), max(dbox, bx)
    return {"identical": frames == 0, "frames_differ": frames, "frames": len(a),
            "detections": [n, sum(len(y) for y in b)],
            "bitwise_same_detections": same, "only_in_one": unmatched, "max_dconf": dconf, "max_dbox_px": dbox}


def isa(args, work: Path) -> dict:
    import numpy as np

    frames = work / "city-frames.npz"
    spawn(["--child-render", "--frames", str(args.frames), "--out", str(frames)])
    capped = work / "city-frames-numerics.npz"
    spawn(["--child-render", "--frames", str(args.frames), "--out", str(capped)], NUMERICS_ENV)
    fa, fb = np.load(frames), np.load(capped)
    render = {"rgb_pixels_differ": int((fa["rgb"] != fb["rgb"]).any(axis=-1).sum()),
              "depth_pixels_differ": int((fa["depth"] != fb["depth"]).sum()), "frames": int(len(fa["rgb"])),
              "size": list(fa["rgb"].shape[1:3][::-1])}
    results = {}
    for name, backend, env, flags in ISA_CONFIGS:
        if args.configs and name not in args.configs:
            continue
        out = work / f"detect-{name}.json"
        spawn(["--child-detect", str(frames), "--out", str(out), "--backend", backend,
               "--repeats", str(args.repeats), *flags], env)
        results[name] = json.loads(out.read_text())
    pairs = [{"a": a, "b": b, "what": what, **compare_dets(results[a]["dets"], results[b]["dets"])}
             for a, b, what in ISA_PAIRS if a in results and b in results]
    timing = {n: {"median_ms": round(statistics.median(r["ms"]), 1), "mean_ms": round(statistics.mean(r["ms"]), 1),
                  **r["info"]} for n, r in results.items()}
    if not args.json:
        print(f"--isa: {render['frames']} frames of city at {render['size'][0]}x{render['size'][1]}")
        print(f"  render under {' '.join(f'{k}={v}' for k, v in NUMERICS_ENV.items())}: "
              f"{render['rgb_pixels_differ']} RGB and {render['depth_pixels_differ']} depth pixels differ")
        for p in pairs:
            verdict = "bit-identical" if p["identical"] else (
                f"{p['frames_differ']}/{p['frames']} frames differ; {p['bitwise_same_detections']}/"
                f"{p['detections'][0]} detections bitwise the same, {p['only_in_one']} in one only, "
                f"max |dconf| {p['max_dconf']:.2e}, max |dbox| {p['max_dbox_px']:.2e} px")
            print(f"  {p['what']:<58} {verdict}")
        print("  ms per detect call (median over frames x repeats):")
        for n, t in timing.items():
            print(f"    {n:<20} {t['median_ms']:>7.1f}  ({t['backend']}, aten {t['torch_capability']}, "
                  f"{t['torch_threads']} torch threads, mkldnn {t['mkldnn']})")
    return {"render_numerics": render, "pairs": pairs, "timing": timing}


def _graph_digest(path: Path) -> str:
    """The checksum of what an ONNX file computes: nodes and weights, without its metadata (the
    export's date) and its value_info (shape annotations, which vary between exports)."""
    import onnx

    model = onnx.load(str(path))
    del model.metadata_props[:]
    del model.graph.value_info[:]
    return hashlib.sha256(model.SerializeToString()).hexdigest()


def export(args, work: Path) -> dict:
    from exploreai.perception import YoloDetector, default_weights
    from exploreai.perception.export import export_onnx, onnx_weights

    weights = default_weights()
    paths = {"cached": onnx_weights(weights)}
    for k in (1, 2):
        paths[f"export{k}"] = export_onnx(weights, work / f"export{k}" / "model.onnx")
    files = {k: hashlib.sha256(p.read_bytes()).hexdigest() for k, p in paths.items()}
    graphs = {k: _graph_digest(p) for k, p in paths.items()}
    rgb, _ = render_frames(args.frames)
    dets = {k: [[[d.label, d.confidence, *d.box] for d in YoloDetector(p).load().detect_frame(f)] for f in rgb]
            for k, p in paths.items()}
    report = {"files_identical": len(set(files.values())) == 1, "graphs_identical": len(set(graphs.values())) == 1,
              "detections_identical": all(d == dets["cached"] for d in dets.values()),
              "file_sha256": files, "graph_sha256": graphs}
    if not args.json:
        same = lambda ok: "bit-identical" if ok else "differ"  # noqa: E731
        short = lambda d: ", ".join(f"{k} {v[:12]}" for k, v in d.items())  # noqa: E731
        print(f"--export: files {same(report['files_identical'])} ({short(files)}); computation graphs "
              + ("identical" if report["graphs_identical"] else f"differ ({short(graphs)})")
              + f"; detections on {len(rgb)} city frames {same(report['detections_identical'])}")
    return report


def against(args, work: Path) -> dict:
    """This work folder's records against another machine's (copied here): the same frames,
    the same detector configurations, the same runs."""
    import numpy as np

    other, out = args.against, {"frames": None, "detect": {}, "runs": {}}
    mine, theirs = work / "city-frames.npz", other / "city-frames.npz"
    if mine.exists() and theirs.exists():
        a, b = np.load(mine), np.load(theirs)
        out["frames"] = {"rgb_pixels_differ": int((a["rgb"] != b["rgb"]).any(axis=-1).sum()),
                         "depth_pixels_differ": int((a["depth"] != b["depth"]).sum())}
    for f in sorted(work.glob("detect-*.json")):
        if (other / f.name).exists():
            out["detect"][f.stem[len("detect-"):]] = compare_dets(json.loads(f.read_text())["dets"],
                                                                  json.loads((other / f.name).read_text())["dets"])
    for f in sorted(work.glob("run-*.json")):
        if (other / f.name).exists():
            out["runs"][f.stem[len("run-"):]] = compare_runs(json.loads(f.read_text()),
                                                             json.loads((other / f.name).read_text()))
    if not args.json:
        print(f"--against {other}:")
        if out["frames"]:
            print(f"  city frames: {out['frames']['rgb_pixels_differ']} RGB and "
                  f"{out['frames']['depth_pixels_differ']} depth pixels differ")
        for name, p in out["detect"].items():
            print(f"  detect {name:<18} " + ("bit-identical" if p["identical"] else
                  f"{p['frames_differ']}/{p['frames']} frames differ, max |dconf| {p['max_dconf']:.2e}, "
                  f"max |dbox| {p['max_dbox_px']:.2e} px, {p['only_in_one']} in one only"))
        for name, c in out["runs"].items():
            print_runs(f"  run {name}", ("here", "there"), c)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--perturb", metavar="SCENE", help="a run as is and with each detection value times (1 + e)")
    ap.add_argument("--eps", type=float, nargs="+", default=[1e-6], help="--perturb: one perturbed run per value")
    ap.add_argument("--rng", type=int, default=0, help="--perturb: the seed of the e draws")
    ap.add_argument("--hashseed", metavar="SCENE", help="a run under two PYTHONHASHSEED values")
    ap.add_argument("--hashseeds", type=int, nargs=2, default=[1, 2])
    ap.add_argument("--numerics", metavar="SCENE", help="a run as is and with numpy/OpenBLAS kernels below AVX2")
    ap.add_argument("--isa", action="store_true", help="the detector on city frames under ISA and backend settings")
    ap.add_argument("--configs", nargs="+", help="--isa: only these configurations")
    ap.add_argument("--frames", type=int, default=20, help="--isa, --export: frames of city")
    ap.add_argument("--repeats", type=int, default=2, help="--isa: timed passes over the frames")
    ap.add_argument("--export", action="store_true", help="two fresh ONNX exports against the cached one")
    ap.add_argument("--against", type=Path, metavar="DIR",
                    help="compare the records under --work with another machine's --work folder")
    ap.add_argument("--work", type=Path, default=Path("/tmp/exploreai-determinism"))
    ap.add_argument("--reuse", action="store_true", help="reuse run records already under --work (same names)")
    ap.add_argument("--json", action="store_true")
    # children (one process each)
    ap.add_argument("--child-run", metavar="SCENE", help=argparse.SUPPRESS)
    ap.add_argument("--child-render", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--child-detect", metavar="FRAMES", help=argparse.SUPPRESS)
    ap.add_argument("--out", help=argparse.SUPPRESS)
    ap.add_argument("--child-eps", type=float, default=0.0, help=argparse.SUPPRESS)
    ap.add_argument("--backend", default="onnx", help=argparse.SUPPRESS)
    ap.add_argument("--threads", type=int, default=0, help=argparse.SUPPRESS)
    ap.add_argument("--no-mkldnn", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--ort-opt", choices=("basic", "extended", "all"), help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child_run:
        args.scene = args.child_run
        return child_run(args)
    if args.child_render:
        return child_render(args)
    if args.child_detect:
        args.frames_file = args.child_detect
        return child_detect(args)
    args.work.mkdir(parents=True, exist_ok=True)
    checks = {"perturb": perturb, "hashseed": hashseed, "numerics": numerics, "isa": isa, "export": export,
              "against": against}
    chosen = [k for k in checks if getattr(args, k)]
    if not chosen:
        ap.error("choose at least one of --perturb SCENE, --hashseed SCENE, --numerics SCENE, --isa, --export, "
                 "--against DIR")
    report = {}
    for k in chosen:
        report[k] = checks[k](args, args.work)
    if args.json:
        print(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
