import numpy as np
import pytest

from exploreai.app import Pose
from exploreai.evaluation.oracle_detector import OracleDetector
from exploreai.oracle import WorldOracle
from exploreai.perception import SIGNATURE_SIZE, signature, signature_distance
from exploreai.perception.signature import crop
from exploreai.world.app import load_world


def chair_signature(scene: str, pose: Pose, object_id: str) -> np.ndarray:
    oracle = WorldOracle(load_world(scene), 640, 360)
    res = oracle.frame(pose)
    inst = next(o.instance_id for o in oracle.objects() if o.id == object_id)
    ys, xs = np.nonzero(res.instance_ids == inst)
    return signature(crop(res.rgb, (xs.min(), ys.min(), xs.max() + 1, ys.max() + 1)))


def test_signature_is_compact_and_normalised():
    sig = signature(np.random.default_rng(0).integers(0, 255, (40, 30, 3), dtype=np.uint8))
    assert sig.shape == (SIGNATURE_SIZE,) and sig.dtype == np.float32
    assert sig[:48].sum() == pytest.approx(1.0) and sig[48:].sum() == pytest.approx(1.0)


def test_a_swapped_asset_is_further_than_the_same_asset_seen_again():
    # chair_2_1 is a ladder chair in `bar` and an armchair in `bar@swapped-assets`
    here = Pose(4.8, 1.6, 2.0, 90.0, -25.0)  # west of table 2, looking at the chair on its west side
    nearby = Pose(4.85, 1.6, 2.05, 91.0, -25.0)
    same = signature_distance(chair_signature("bar", here, "chair_2_1"), chair_signature("bar", nearby, "chair_2_1"))
    swapped = signature_distance(chair_signature("bar", here, "chair_2_1"),
                                 chair_signature("bar@swapped-assets", here, "chair_2_1"))
    assert 0 <= same < 0.15
    assert swapped > 2 * same and swapped > 0.2


def test_distance_checks_shapes():
    with pytest.raises(ValueError):
        signature_distance(np.zeros(3), np.zeros(SIGNATURE_SIZE))
