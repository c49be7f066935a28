"""Train the YOLO detector with ultralytics, offline, from a model yaml (no pretrained weights)."""

from __future__ import annotations

import json
import shutil
from dataclasses import asdict, dataclass
from pathlib import Path

from ..errors import ExploreAIError

__all__ = ["TrainConfig", "TrainResult", "train_detector"]


@dataclass(frozen=True)
class TrainConfig:
    model: str = "yolo11n.yaml"  # a model yaml (trained from scratch) or a .pt to fine-tune
    epochs: int = 30
    imgsz: int = 512
    batch: int = 16
    time_h: float | None = None  # wall-clock budget in hours; overrides epochs (ultralytics `time`)
    workers: int = 2
    seed: int = 0
    device: str = "cpu"
    patience: int = 100
    close_mosaic: int = 5
    cache: bool = True  # decoded images in RAM (a few hundred MB for ~2k frames)
    optimizer: str = "auto"  # ultralytics' choice, or SGD / AdamW / ...
    lr0: float | None = None  # initial learning rate (ultralytics' default when None)
    warmup_epochs: float = 3.0  # 0 for fine-tuning: warm-up's bias lr (0.1) would wreck trained weights


@dataclass(frozen=True)
class TrainResult:
    weights: Path
    metrics: dict
    epochs_run: int
    config: TrainConfig


def train_detector(data: str | Path, out: str | Path, config: TrainConfig = TrainConfig()) -> TrainResult:
    """Train on a YOLO dataset folder (with ``data.yaml``); best weights land in ``out/best.pt``."""
    data_yaml = Path(data) / "data.yaml"
    if not data_yaml.exists():
        raise ExploreAIError(f"{data_yaml}: no data.yaml (make one with `exploreai detector dataset`)")
    from ultralytics import YOLO

    out = Path(out).resolve()
    model = YOLO(config.model)
    # From a yaml there is nothing to load; from a .pt the weights must be kept (ultralytics'
    # ``pretrained=False`` would silently rebuild the model from scratch).
    fine_tune = str(config.model).endswith(".pt")
    kwargs = dict(data=str(data_yaml), epochs=config.epochs, imgsz=config.imgsz, batch=config.batch,
                  workers=config.workers, seed=config.seed, device=config.device, project=str(out), name="run",
                  exist_ok=True, pretrained=fine_tune, amp=False, warmup_epochs=config.warmup_epochs, plots=False, patience=config.patience,
                  close_mosaic=config.close_mosaic, cache="ram" if config.cache else False, verbose=False)
    if config.time_h is not None:
        kwargs["time"] = config.time_h
    if config.optimizer != "auto":
        kwargs["optimizer"] = config.optimizer
    if config.lr0 is not None:
        kwargs["lr0"] = config.lr0
    model.train(**kwargs)
    run = out / "run"
    best = run / "weights" / "best.pt"
    if not best.exists():
        best = run / "weights" / "last.pt"
    target = out / "best.pt"
    shutil.copyfile(best, target)
    metrics = {k: float(v) for k, v in (model.trainer.metrics or {}).items()}
    epochs_run = int(getattr(model.trainer, "epoch", -1)) + 1
    (out / "train.json").write_text(json.dumps({"config": asdict(config), "metrics": metrics,
                                                "epochs_run": epochs_run}, indent=2))
    return TrainResult(target, metrics, epochs_run, config)
