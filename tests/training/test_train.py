"""The training pipeline end to end on a tiny dataset (one epoch, tiny images), so it cannot rot."""

import json

import pytest

from exploreai.perception import DetectorError, YoloDetector
from exploreai.training import build_dataset
from exploreai.training.train import TrainConfig, train_detector
from exploreai.app import make


def test_tiny_training_run_produces_loadable_weights(tmp_path, monkeypatch):
    monkeypatch.setenv("EXPLOREAI_CACHE", str(tmp_path / "cache"))  # where the ONNX export of the weights goes
    build_dataset(tmp_path / "ds", 10, seed=5, frames_per_layout=5, builtin_share=0.0, val_fraction=0.2)
    result = train_detector(tmp_path / "ds", tmp_path / "train",
                            TrainConfig(epochs=1, imgsz=64, batch=4, workers=0, cache=False))
    assert result.weights.exists() and result.epochs_run == 1
    assert "metrics/mAP50(B)" in result.metrics
    assert json.loads((tmp_path / "train" / "train.json").read_text())["config"]["imgsz"] == 64
    detector = YoloDetector(result.weights, imgsz=64, conf=0.0)
    assert "chair" in detector.classes and len(detector.classes) == 24
    assert detector.backend == "onnx" and list((tmp_path / "cache" / "detector").glob("best-*.onnx"))
    with make("world:living-room", width=160, height=90) as app:
        dets = detector.detect(app.reset())
    # at conf 0.0 even a one-epoch model gives boxes (2 here), each of a class, inside the 160x90 frame
    assert dets and all(d.label in detector.classes for d in dets)
    assert all(0 <= d.box[0] < d.box[2] <= 160 and 0 <= d.box[1] < d.box[3] <= 90 for d in dets)
    # a user's weights come with a label mapping: rename or drop classes
    mapped = YoloDetector(result.weights, imgsz=64, label_map={"chair": "seat", "bus": None})
    assert "seat" in mapped.classes and "chair" not in mapped.classes and "bus" not in mapped.classes
    with pytest.raises(DetectorError, match="not classes of this model"):
        YoloDetector(result.weights, label_map={"dining table": "table"}).load()
    with pytest.raises(DetectorError, match="not found"):
        YoloDetector(tmp_path / "missing.pt").load()
