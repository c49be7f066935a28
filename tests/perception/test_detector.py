"""The committed detector: its recall and precision on frames of layouts it never trained on, and
the shelves, bottles, chairs and cars in fixed frames of the built-in scenes (IoU >= 0.5 with the oracle)."""


import pytest

from exploreai.app import Pose
from exploreai.oracle import WorldOracle
from exploreai.perception import YoloDetector, default_weights, iou
from exploreai.training.dataset import frame_boxes
from exploreai.world.app import load_world
from tests.fixtures.detection import recall_and_precision

# (scene, pose, categories that must be found)
FRAMES = [
    ("bar", Pose(5.0, 1.6, 8.3, 0.0, -10.0), {"shelf", "bottle"}),
    ("bar", Pose(4.75, 1.6, 0.6, 20.0, -8.0), {"chair"}),
    ("parking", Pose(4.0, 1.6, 15.0, 90.0, 0.0), {"car"}),
]


@pytest.fixture(scope="module")
def detector():
    return YoloDetector(default_weights()).load()


def test_weights_are_committed_with_a_model_card():
    assert default_weights().exists()
    card = (default_weights().parent / "MODEL_CARD.md").read_text()
    assert "mAP50" in card and "seed" in card


# Held-out frames. The shipped weights (data/detector/MODEL_CARD.md) were trained on `detector
# dataset` frames, whose randomised layouts are seed-indexed (training/dataset.py): a dataset of
# --seed S trains on layouts from S * 10,000 and validates (picks its best epoch) on layouts from
# 1,000,000 + S * 10,000, some 230 and 60 layouts of 3,000 frames; its places of the wider
# generator are drawn from 3,000,000 + those layout seeds. The shipped weights saw the datasets of
# seeds 0 and 1 (layouts 0.., 10,000.., 1,000,000.., 1,010,000..), then of seed 7 with 70 % of
# its layouts places (session 20: layouts and places from 70,000 and 3,070,000, validation from
# 1,070,000 and 4,070,000), and the six built-in scenes. So the frames below come from seeds no
# split draws: random_layout from 5,000,000 and random_place from 6,000,000, the ranges
# benchmarks/detector.py holds out. They are its own draws (its first 320 frames of each), so the
# figures are the model card's (n=1668 / 324 and 1917 / 280).
from exploreai.training.dataset import HELD_OUT_SEEDS as HELD_OUT  # noqa: E402
#: measured here (onnxruntime, conf 0.25, the surer label kept where two cover one box) on the
#: 320 frames: boxes (>= 0.002 of the frame, 0.0004-0.002), recall of each, precision of all boxes
#: the detector gives (matched one to one, surest first, same label and IoU >= 0.5)
MEASURED = {"layouts": {"boxes": (1668, 324), "recall": (1377 / 1668, 123 / 324), "precision": 1497 / 1738},
            "places": {"boxes": (1917, 280), "recall": (1545 / 1917, 94 / 280), "precision": 1628 / 1895}}


def held_out_frames(kind: str, n: int = 320):
    """benchmarks/detector.py's held-out frames: 8 sampled poses (rng seed 11) in each layout in turn."""
    from exploreai.training.dataset import held_out_frames as frames

    return frames(n, places=kind == "places")


@pytest.mark.parametrize("kind", sorted(HELD_OUT))
def test_recall_and_precision_on_held_out_layouts(detector, kind):
    boxes, recall, precision = recall_and_precision(detector, held_out_frames(kind))
    want = MEASURED[kind]
    # the frames and their labels are rendered, so exactly the same everywhere
    assert boxes == want["boxes"]
    # the detections are those measured to within the float noise of another CPU or onnxruntime
    # build (confidences within 0.02 even between backends, see below): a box that crosses conf
    # 0.25 or IoU 0.5 moves large-box recall and precision by about 0.0006, small-box recall by
    # about 0.003; 0.01 and 0.02 allow some 15 and 6 such flips, while the weights before the
    # shipped ones (model card: 0.767 / 0.312 on the layouts) fail
    assert recall[0] == pytest.approx(want["recall"][0], abs=0.01), recall
    assert recall[1] == pytest.approx(want["recall"][1], abs=0.02), recall
    assert precision == pytest.approx(want["precision"], abs=0.01), precision


@pytest.mark.parametrize("scene, pose, wanted", FRAMES, ids=[f"{s}-{'-'.join(sorted(w))}" for s, _, w in FRAMES])
def test_detector_finds_the_objects_in_view(detector, scene, pose, wanted):
    """The scenes exploration runs in (their frames were in the training split, so this is no
    measure of generalisation: the held-out test above is)."""
    oracle = WorldOracle(load_world(scene))
    res = oracle.frame(pose)
    truth = [b for b in frame_boxes(res.instance_ids, oracle) if b.area_ratio(640, 360) >= 0.002]
    dets = detector.detect_frame(res.rgb)
    for category in wanted:
        boxes = [b for b in truth if b.category == category]
        assert boxes, f"the fixed frame shows no {category} (fix the pose)"
        hits = [b for b in boxes
                if any(d.label == category and iou(d.box, (b.x0, b.y0, b.x1, b.y1)) >= 0.5 for d in dets)]
        assert hits, f"no {category} found: {[(d.label, round(d.confidence, 2)) for d in dets]}"


def test_one_box_with_two_labels_keeps_the_surer_label():
    from exploreai.perception import Detection
    from exploreai.perception.detector import suppress_cross_label

    stand = Detection("cabinet", 0.8, (100.0, 100.0, 200.0, 160.0))
    confusion = Detection("table", 0.4, (102.0, 98.0, 203.0, 158.0))
    tv = Detection("tv", 0.7, (120.0, 60.0, 180.0, 100.0))  # on the stand: another object
    twin = Detection("cabinet", 0.5, (101.0, 101.0, 199.0, 161.0))  # same label: NMS's business, kept
    assert suppress_cross_label([confusion, stand, tv, twin], 0.7) == [stand, tv, twin]


def test_onnx_runtime_gives_the_detections_of_the_trained_weights(detector):
    """The default backend runs the .pt's ONNX export; torch on the .pt itself must agree."""
    assert detector.backend == "onnx"
    reference = YoloDetector(default_weights(), backend="torch").load()
    assert reference.backend == "torch"
    for scene, pose, _ in FRAMES:
        rgb = WorldOracle(load_world(scene)).frame(pose).rgb
        fast, slow = detector.detect_frame(rgb), reference.detect_frame(rgb)
        assert len(fast) == len(slow) > 0
        for d in slow:
            assert any(f.label == d.label and iou(f.box, d.box) >= 0.98 and abs(f.confidence - d.confidence) < 0.02
                       for f in fast), f"{scene}: {d} has no counterpart under onnxruntime"


def test_an_unknown_backend_is_refused():
    from exploreai.perception import DetectorError

    with pytest.raises(DetectorError, match="backend must be"):
        YoloDetector(default_weights(), backend="tensorrt")


def test_cli_exports_weights_that_load_as_a_detector(tmp_path, detector):
    import subprocess
    import sys

    out = tmp_path / "model.onnx"
    done = subprocess.run([sys.executable, "-m", "exploreai", "detector", "export", "--weights", str(default_weights()),
                           "--out", str(out)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    exported = YoloDetector(out).load()
    assert exported.backend == "onnx" and exported.classes == detector.classes
    scene, pose, _ = FRAMES[0]
    rgb = WorldOracle(load_world(scene)).frame(pose).rgb
    assert [d.label for d in exported.detect_frame(rgb)] == [d.label for d in detector.detect_frame(rgb)]
    missing = subprocess.run([sys.executable, "-m", "exploreai", "detector", "export", "--weights",
                              str(tmp_path / "none.pt")], capture_output=True, text=True)
    assert missing.returncode != 0 and "none.pt: detector weights not found" in missing.stderr


def test_timed_detector_counts_the_model_load_as_detector_time():
    # the benchmark splits wall time into render, detect and engine: loading the weights (on the
    # first ``classes`` or ``detect``) belongs to detection
    from exploreai.perception import TimedDetector

    timed = TimedDetector(YoloDetector())
    assert "bottle" in timed.classes
    # counted (it is 0.0 until something is timed); how long a load takes is the machine's, not a test's
    assert timed.seconds > 0.0 and timed.calls == 0
