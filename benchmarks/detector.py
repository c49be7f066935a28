"""The shipped detector on freshly rendered held-out frames, and position estimates on the six scenes.

    python benchmarks/detector.py [--weights data/detector/exploreai-yolo11n.pt] [--frames 320] [--json]

Held-out frames come from randomised layouts whose seeds no training or validation split uses.
Reports mAP50 and mAP50-95 (COCO-style, 101-point, mean over classes present), recall at the
operating point (conf 0.25, IoU 0.5) for boxes >= 0.002 of the frame and for the small ones
down to 0.0004 (the model with per-class NMS; and as exploration runs it, with the surer label
kept where two labels cover one box), inference ms per frame (onnxruntime, the default backend,
and torch on the same weights), and the median error of the estimated positions p̂ of
detected targets in the six built-in scenes, RGB-only and with depth.
Goals (issue 4): mAP50 >= 0.90, recall >= 0.95 on boxes >= 0.002, <= 30 ms per frame,
median p̂ error <= 0.5 m.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import time

import numpy as np

import exploreai  # noqa: F401
from exploreai.app import Action, make
from exploreai.oracle import oracle_for
from exploreai.perception import Tracker, YoloDetector, default_weights, iou
from exploreai.training.dataset import DETECTOR_CLASSES, held_out_frames



def average_precision(recall: np.ndarray, precision: np.ndarray) -> float:
    mrec = np.concatenate([[0.0], recall, [1.0]])
    mpre = np.concatenate([[1.0], precision, [0.0]])
    mpre = np.flip(np.maximum.accumulate(np.flip(mpre)))
    x = np.linspace(0, 1, 101)
    return float(np.trapezoid(np.interp(x, mrec, mpre), x))


def evaluate(frames, predictions, conf_op: float = 0.25, classes=DETECTOR_CLASSES, per_class: dict | None = None) -> dict:
    """COCO-style mAP over ``classes`` present in ``frames``; ``per_class`` (a dict) gets each class's AP50."""
    thresholds = np.linspace(0.5, 0.95, 10)
    aps = {t: [] for t in thresholds}
    for cls in classes:
        gts = [[b for b in boxes if b.category == cls] for _, boxes in frames]
        n_gt = sum(len(g) for g in gts)
        if n_gt == 0:
            continue
        preds = sorted(((p.confidence, i, p.box) for i, ps in enumerate(predictions) for p in ps if p.label == cls),
                       reverse=True)
        for t in thresholds:
            used = [set() for _ in frames]
            tp = np.zeros(len(preds))
            for k, (_, i, box) in enumerate(preds):
                best, best_j = t, None
                for j, g in enumerate(gts[i]):
                    if j in used[i]:
                        continue
                    o = iou(box, (g.x0, g.y0, g.x1, g.y1))
                    if o >= best:
                        best, best_j = o, j
                if best_j is not None:
                    used[i].add(best_j)
                    tp[k] = 1
            ctp = np.cumsum(tp)
            recall = ctp / n_gt
            precision = ctp / np.maximum(np.arange(1, len(preds) + 1), 1)
            aps[t].append(average_precision(recall, precision) if len(preds) else 0.0)
        if per_class is not None:
            per_class[cls] = {"AP50": round(aps[thresholds[0]][-1], 4), "boxes": n_gt}
    # no class with a box among the frames: nothing to average (0, not NaN, which JSON cannot carry)
    map50 = float(np.mean(aps[thresholds[0]])) if aps[thresholds[0]] else 0.0
    map5095 = float(np.mean([np.mean(v) for v in aps.values()])) if aps[thresholds[0]] else 0.0
    found = {"large": [0, 0], "small": [0, 0]}
    for (rgb, boxes), preds in zip(frames, predictions):
        h, w = rgb.shape[:2]
        ops = [p for p in preds if p.confidence >= conf_op]
        for g in boxes:
            size = "large" if g.area_ratio(w, h) >= 0.002 else "small"
            found[size][1] += 1
            if any(p.label == g.category and iou(p.box, (g.x0, g.y0, g.x1, g.y1)) >= 0.5 for p in ops):
                found[size][0] += 1
    return {"mAP50": round(map50, 4), "mAP50-95": round(map5095, 4),
            "recall_large": round(found["large"][0] / max(found["large"][1], 1), 4), "boxes_large": found["large"][1],
            "recall_small": round(found["small"][0] / max(found["small"][1], 1), 4), "boxes_small": found["small"][1],
            "classes_evaluated": len(aps[thresholds[0]])}


def position_errors(detector: YoloDetector, scene: str, depth: bool) -> list[float]:
    """Sweeps at three places (spawn, 1.5 m ahead, 3 m back the other way); one-to-one matching within 2 m."""
    from scipy.optimize import linear_sum_assignment

    app = make(f"world:{scene}", depth=depth)
    objects = oracle_for(app).objects()
    tracker = Tracker()
    obs = app.reset()
    for moves in ([], [Action.forward(1.5)], [Action.turn(180), Action.forward(2.0), Action.forward(1.0)]):
        for m in moves:
            obs = app.act(m)
        for _ in range(12):
            tracker.update(obs, detector.detect(obs))
            obs = app.act(Action.turn(30))
    cands = tracker.candidates
    cost = np.full((len(objects), len(cands)), 1e6)
    for i, o in enumerate(objects):
        for j, c in enumerate(cands):
            if c.label == o.category:
                d = math.hypot(c.position[0] - o.position[0], c.position[2] - o.position[2])
                if d <= 2.0:
                    cost[i, j] = d
    rows, cols = linear_sum_assignment(cost) if cands else ([], [])
    return [float(cost[i, j]) for i, j in zip(rows, cols) if cost[i, j] < 1e6]


def inference_ms(detector: YoloDetector, frames: list) -> float:
    """Median wall time of one ``detect_frame`` (whole frame in, boxes out), after 5 warm-up frames."""
    times = []
    for rgb, _ in frames[:65]:
        t0 = time.perf_counter()
        detector.detect_frame(rgb)
        times.append((time.perf_counter() - t0) * 1000)
    return round(statistics.median(times[5:]), 1)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--weights", default=str(default_weights()))
    ap.add_argument("--imgsz", type=int, default=384)
    ap.add_argument("--frames", type=int, default=320)
    ap.add_argument("--places", action="store_true",
                    help="held-out frames from the wider generator of places (issue 17) instead of random_layout")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()

    # the model's own mAP, with the standard per-class NMS (no cross-label suppression)
    detector = YoloDetector(args.weights, imgsz=args.imgsz, conf=0.001, cross_label_iou=None).load()
    frames = held_out_frames(args.frames, places=args.places)
    predictions = [detector.detect_frame(rgb) for rgb, _ in frames]
    report = {"weights": args.weights, "sha256": detector.sha256(), "imgsz": args.imgsz, "frames": len(frames)}
    report.update(evaluate(frames, predictions))
    op = YoloDetector(args.weights, imgsz=args.imgsz, conf=0.25).load()
    report["backend"] = op.backend
    report["inference_ms"] = inference_ms(op, frames)
    report["inference_ms_torch"] = inference_ms(YoloDetector(args.weights, imgsz=args.imgsz, conf=0.25,
                                                             backend="torch").load(), frames)
    # recall of the detector as exploration runs it (conf 0.25, the surer label kept where two cover one box)
    runtime = evaluate(frames, [op.detect_frame(rgb) for rgb, _ in frames])
    report["runtime_recall_large"], report["runtime_recall_small"] = runtime["recall_large"], runtime["recall_small"]
    pos = {}
    for mode, depth in (("rgb", False), ("depth", True)):
        per_scene, pooled = {}, []
        for scene in ("bar", "cabin", "living-room", "road", "city", "parking"):
            errs = position_errors(op, scene, depth)
            per_scene[scene] = {"matched": len(errs), "median_m": round(statistics.median(errs), 3) if errs else None}
            pooled += errs
        pos[mode] = {"median_m": round(statistics.median(pooled), 3) if pooled else None, "matched": len(pooled),
                     "scenes": per_scene}
    report["position"] = pos
    if args.json:
        print(json.dumps(report, indent=2))
        return
    print(f"{args.weights} (sha256 {report['sha256'][:12]}), imgsz {args.imgsz}, {len(frames)} held-out frames")
    print(f"mAP50 {report['mAP50']:.3f}   mAP50-95 {report['mAP50-95']:.3f}   "
          f"({report['classes_evaluated']} classes)")
    print(f"recall @conf 0.25, IoU 0.5: boxes >= 0.002 {report['recall_large']:.3f} (n={report['boxes_large']}), "
          f"0.0004-0.002 {report['recall_small']:.3f} (n={report['boxes_small']})")
    print(f"as run (cross-label suppression): recall boxes >= 0.002 {report['runtime_recall_large']:.3f}, "
          f"0.0004-0.002 {report['runtime_recall_small']:.3f}")
    print(f"inference {report['inference_ms']:.1f} ms/frame ({report['backend']}; torch "
          f"{report['inference_ms_torch']:.1f} ms)")
    for mode, p in pos.items():
        scenes = ", ".join(f"{s} {v['median_m']} ({v['matched']})" for s, v in p["scenes"].items())
        print(f"position p̂ {mode:>5}: median {p['median_m']} m over {p['matched']} targets — {scenes}")


if __name__ == "__main__":
    main()
