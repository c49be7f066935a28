"""The shipped Doom detector on frames of maps it never trained on (issue 22).

    python benchmarks/doom_detector.py [--weights data/detector/doom-yolo11n.pt] [--per-map 120] [--json]

The detector trains on Freedoom's first game (freedoom1, E1-E3; E4 validates). Its benchmark maps
are freedoom2's MAP01-MAP03 (the maps the engine is tuned and reported on), never rendered for
training; poses are drawn as the dataset draws them (inside the map's sectors, most turned towards a
thing 1-12 m away), boxes from the label buffer. Reports mAP50 and mAP50-95 (COCO-style, 101-point,
mean over the classes present), AP50 per class and mAP50 per map, recall at the operating point
(conf 0.25, IoU 0.5) for boxes >= 0.002 of the frame and the small ones down to 0.0004, and
inference ms per frame.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import exploreai  # noqa: F401
from detector import evaluate, inference_ms  # benchmarks/detector.py
from exploreai.perception import YoloDetector
from exploreai.perception.detector import doom_weights
from exploreai.training.doom_dataset import DOOM_CLASSES, HELD_OUT_MAPS, doom_held_out_frames


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--weights", default=str(doom_weights()))
    ap.add_argument("--imgsz", type=int, default=384)
    ap.add_argument("--per-map", type=int, default=120)
    ap.add_argument("--maps", nargs="+", default=list(HELD_OUT_MAPS))
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()

    model = YoloDetector(args.weights, imgsz=args.imgsz, conf=0.001, cross_label_iou=None).load()
    op = YoloDetector(args.weights, imgsz=args.imgsz, conf=0.25).load()
    report = {"weights": args.weights, "sha256": model.sha256(), "imgsz": args.imgsz, "maps": {}}
    pooled_frames, pooled_preds = [], []
    for ref in args.maps:
        frames = doom_held_out_frames(args.per_map, maps=(ref,))
        preds = [model.detect_frame(rgb) for rgb, _ in frames]
        r = evaluate(frames, preds, classes=DOOM_CLASSES)
        report["maps"][ref] = {"frames": len(frames), "mAP50": r["mAP50"], "boxes": sum(len(b) for _, b in frames),
                               "classes": r["classes_evaluated"]}
        pooled_frames += frames
        pooled_preds += preds
    per_class: dict = {}
    report.update(evaluate(pooled_frames, pooled_preds, classes=DOOM_CLASSES, per_class=per_class))
    report["per_class"] = per_class
    report["frames"] = len(pooled_frames)
    runtime = evaluate(pooled_frames, [op.detect_frame(rgb) for rgb, _ in pooled_frames], classes=DOOM_CLASSES)
    report["runtime_recall_large"], report["runtime_recall_small"] = runtime["recall_large"], runtime["recall_small"]
    report["backend"], report["inference_ms"] = op.backend, inference_ms(op, pooled_frames)
    if args.json:
        print(json.dumps(report, indent=2))
        return
    print(f"{args.weights} (sha256 {report['sha256'][:12]}), imgsz {args.imgsz}, {len(pooled_frames)} frames "
          f"of maps never trained on")
    print(f"mAP50 {report['mAP50']:.3f}   mAP50-95 {report['mAP50-95']:.3f}   ({report['classes_evaluated']} classes)")
    for ref, m in report["maps"].items():
        print(f"  {ref}: mAP50 {m['mAP50']:.3f} ({m['frames']} frames, {m['boxes']} boxes, {m['classes']} classes)")
    print("  AP50 per class: " + ", ".join(f"{c} {v['AP50']:.3f} ({v['boxes']})" for c, v in per_class.items()))
    print(f"recall @conf 0.25, IoU 0.5: boxes >= 0.002 {report['recall_large']:.3f} (n={report['boxes_large']}), "
          f"0.0004-0.002 {report['recall_small']:.3f} (n={report['boxes_small']}); as run: "
          f"{report['runtime_recall_large']:.3f} / {report['runtime_recall_small']:.3f}")
    print(f"inference {report['inference_ms']:.1f} ms/frame ({report['backend']})")


if __name__ == "__main__":
    main()
