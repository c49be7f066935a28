"""The shipped Doom detector (data/detector/doom-yolo11n.pt, its model card beside it) on frames of a
map it never trained on: freedoom2's MAP03, drawn as benchmarks/doom_detector.py draws them."""

import pytest

vizdoom = pytest.importorskip("vizdoom")

from exploreai.perception import YoloDetector  # noqa: E402
from exploreai.perception.detector import doom_weights, weights_for  # noqa: E402
from exploreai.training.doom_dataset import DOOM_CLASSES, doom_held_out_frames  # noqa: E402
from tests.fixtures.detection import recall_and_precision  # noqa: E402

#: measured here (onnxruntime, conf 0.25, the surer label kept where two cover one box) on 60 frames
#: of MAP03 (rng seed 11): boxes (>= 0.002 of the frame, 0.0004-0.002), recall of each, and the
#: precision of every box the detector gives (matched one to one, surest first, same label, IoU >= 0.5)
MEASURED = {"boxes": (85, 65), "recall": (46 / 85, 25 / 65), "precision": 0.7172}


def test_doom_weights_are_committed_with_a_model_card_and_doom_apps_get_them():
    assert doom_weights().exists()
    card = (doom_weights().parent / "DOOM_MODEL_CARD.md").read_text()
    assert "mAP50" in card and "freedoom1" in card and "held-out" in card
    assert weights_for("doom:freedoom2/MAP01") == doom_weights()
    assert weights_for("world:bar") != doom_weights()
    assert YoloDetector(doom_weights()).classes == DOOM_CLASSES


def test_recall_and_precision_on_a_map_never_trained_on():
    boxes, recall, precision = recall_and_precision(YoloDetector(doom_weights()).load(),
                                                    doom_held_out_frames(60, maps=("freedoom2/MAP03",)))
    # the frames and their labels are rendered, so the same everywhere; the detections to within the
    # float noise of another CPU or onnxruntime build: two boxes either way (1 / 85 of large-box
    # recall is 0.012, 1 / 65 of small-box 0.015); the weights before the shipped ones (the first
    # 9 epochs, the model card: 0.529 / 0.246, precision 0.813) fail
    assert boxes == MEASURED["boxes"]
    assert recall[0] == pytest.approx(MEASURED["recall"][0], abs=0.025), recall
    assert recall[1] == pytest.approx(MEASURED["recall"][1], abs=0.031), recall
    assert precision == pytest.approx(MEASURED["precision"], abs=0.03), precision
