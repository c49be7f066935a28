"""Association and position estimates, fed with perfect (oracle) boxes so geometry is isolated."""

import math
import statistics

import pytest

from exploreai.app import Action, make
from exploreai.evaluation.oracle_detector import OracleDetector
from exploreai.oracle import oracle_for
from exploreai.perception import Detection, Tracker
from exploreai.app.types import Observation, Pose
import numpy as np


def sweep(scene, depth):
    app = make(f"world:{scene}", depth=depth)
    oracle = oracle_for(app)
    detector = OracleDetector(oracle)
    tracker = Tracker()
    obs = app.reset()
    for move in [None] * 12 + [Action.forward(1.0)] + [None] * 12:
        if move is not None:
            obs = app.act(move)
            continue
        tracker.update(obs, detector.detect(obs))
        obs = app.act(Action.turn(30))
    return tracker, {o.id: o for o in oracle.objects()}


def errors(tracker, objects):
    """Per detected object: distance to the nearest candidate of its label (the benchmark's measure)."""
    out = []
    for o in objects.values():
        same = [c for c in tracker.candidates if c.label == o.category]
        if same:
            out.append(min(math.hypot(c.position[0] - o.position[0], c.position[2] - o.position[2]) for c in same))
    return out


@pytest.mark.parametrize("depth, limit", [(True, 0.3), (False, 0.6)])
def test_positions_in_the_living_room(depth, limit):
    tracker, objects = sweep("living-room", depth)
    errs = errors(tracker, objects)
    assert len({c.label for c in tracker.candidates}) >= 7
    assert statistics.median(errs) < limit
    assert len(tracker.candidates) <= len(objects) + 4  # few duplicates
    if depth:
        assert {c.method for c in tracker.candidates} == {"depth"}


def test_ids_are_stable_across_frames():
    tracker, objects = sweep("living-room", True)
    for label in ("tv", "lamp", "shelf"):
        found = [c for c in tracker.candidates if c.label == label]
        assert len(found) == 1, label  # seen whole in several frames of both sweeps: one candidate
        assert len(found[0].frames) >= 2
    tv = next(c for c in tracker.candidates if c.label == "tv")
    assert tv.prominence > 0.005 and tv.confidence == 1.0


def test_triangulation_places_an_elevated_object():
    """Bearings from two places meet at the object, whatever its height."""
    from exploreai.perception.tracking import Candidate, Sighting

    target = (2.0, 5.0)
    sightings = []
    for i, x in enumerate((0.0, 4.0)):
        dx, dz = target[0] - x, target[1]
        n = math.hypot(dx, dz)
        pose = Pose(x, 1.6, 0.0, math.degrees(math.atan2(dx, dz)), 0.0)
        sightings.append(Sighting(i, pose, Detection("bottle", 0.9, (150.0, 80.0, 170.0, 100.0)), (dx / n, dz / n),
                                  None, 0.1, "none", (320, 180)))
    c = Candidate("c0", "bottle", sightings)
    Tracker()._estimate(c)
    assert c.method == "triangulated"
    assert (c.position[0], c.position[2]) == pytest.approx(target, abs=1e-6)


def test_two_objects_in_one_frame_stay_apart():
    tracker = Tracker()
    obs = Observation(rgb=np.zeros((180, 320, 3), np.uint8), pose=Pose(0, 1.6, 0, 0), hfov_deg=90.0)
    dets = [Detection("chair", 0.9, (100.0, 90.0, 120.0, 140.0)), Detection("chair", 0.8, (102.0, 92.0, 121.0, 141.0))]
    tracker.update(obs, dets)
    assert len(tracker.candidates) == 2


def test_a_sliver_at_the_frame_edge_starts_no_candidate():
    """A small box cut by the frame edge is not evidence of a new object, but it supports a known one."""
    tracker = Tracker()
    depth = np.full((180, 320), 3.0, np.float32)
    obs = Observation(rgb=np.zeros((180, 320, 3), np.uint8), pose=Pose(0, 1.6, 0, 0), hfov_deg=90.0, depth_m=depth)
    tracker.update(obs, [Detection("cabinet", 0.9, (306.0, 0.0, 320.0, 27.0))])
    assert tracker.candidates == []
    tracker.update(obs, [Detection("cabinet", 0.9, (200.0, 60.0, 300.0, 140.0))])  # seen whole
    assert len(tracker.candidates) == 1
    tracker.update(obs, [Detection("cabinet", 0.9, (296.0, 60.0, 320.0, 100.0))])  # cut, but the known one
    assert len(tracker.candidates) == 1 and len(tracker.candidates[0].sightings) == 2


def test_the_nearest_depth_sightings_place_a_candidate():
    """A far sighting whose depth hit a door jamb does not outvote close-ups, even ones cut by the frame bottom."""
    from exploreai.perception.tracking import Candidate, Sighting

    def seen(i, x, z, point, box):
        return Sighting(i, Pose(x, 1.6, z, 0.0, 0.0), Detection("chair", 0.9, box), (0.0, 1.0), point, 0.5, "depth",
                        (320, 180))

    far = seen(0, 0.0, 0.0, (0.0, 0.5, 3.6), (150.0, 80.0, 170.0, 100.0))  # whole, 3.6 m away, on the jamb
    near = [seen(1, 0.0, 4.0, (0.05, 0.4, 5.2), (120.0, 100.0, 200.0, 180.0)),  # cut at the bottom only
            seen(2, 0.0, 4.2, (-0.05, 0.4, 5.3), (110.0, 90.0, 210.0, 180.0))]
    c = Candidate("c0", "chair", [far, *near])
    Tracker()._estimate(c)
    assert c.method == "depth"
    assert (c.position[0], c.position[2]) == pytest.approx((0.0, 5.25), abs=1e-6)


def test_bottles_one_above_another_stay_apart():
    # bar's shelf_1 holds two rows of three bottles, 0.6 m apart in height at the same x, z: with
    # depth the tracker tells them apart in 3-D (it had merged each column into one candidate)
    app = make("world:bar", depth=True)
    oracle = oracle_for(app)
    detector = OracleDetector(oracle)
    tracker = Tracker()
    app.reset()
    # first close and level (only the upper row in view), then from further back (both rows)
    for x, z, pitch in ((2.2, 8.9, 0.0), (2.2, 7.9, -12.0), (2.0, 7.4, -12.0), (2.5, 7.6, -12.0)):
        pose = Pose(x, 1.6, z, 0.0, pitch)
        obs = app.place(pose)  # frames from chosen poses, as an app would show them
        tracker.update(obs, [d for d in detector.detect(obs) if d.label == "bottle"])
    on_shelf = [c for c in tracker.candidates if 1.5 < c.position[0] < 2.9 and abs(c.position[2] - 9.69) < 0.4]
    rows = sorted(round(c.position[1], 1) for c in on_shelf)
    assert len(on_shelf) == 6, rows
    assert rows[:3] == pytest.approx([0.7] * 3, abs=0.2) and rows[3:] == pytest.approx([1.3] * 3, abs=0.2)


def test_the_lower_quartile_is_numpys_to_the_bit():
    from exploreai.perception.tracking import _lower_quartile

    rng = np.random.default_rng(1)
    for _ in range(2000):
        a = (rng.random(int(rng.integers(1, 300))) * 9).astype(np.float32)
        if rng.random() < 0.3:
            a = np.round(a, 1)  # ties, as on a flat wall
        assert _lower_quartile(a) == float(np.percentile(a, 25))


def test_a_candidate_knows_the_height_its_whole_ranged_sightings_show():
    """living-room's floor lamp is 1.7 m tall, where a lamp's typical height is 1.0 m: the tracker
    measures it (the trace's extent records it)."""
    from exploreai.app import Pose, make
    from exploreai.evaluation.oracle_detector import OracleDetector
    from exploreai.oracle import oracle_for

    with make("world:living-room", width=320, height=180, depth=True) as app:
        detector = OracleDetector(oracle_for(app))
        tracker = Tracker()
        for x, z in ((4.0, 3.0), (4.5, 2.6)):  # looking at the lamp (6.4, 5.4) from 3-4 m
            yaw = math.degrees(math.atan2(6.4 - x, 5.4 - z)) % 360
            obs = app.place(Pose(x, 1.6, z, yaw, 0.0))
            tracker.update(obs, [d for d in detector.detect(obs) if d.label == "lamp"])
        lamp = next(c for c in tracker.candidates if c.label == "lamp")
        # within 30% of the true 1.7 m (the range of a thin lamp is the box's near depth quartile,
        # which reaches past its pole: measured 1.96 m here), and well above the 1.0 m prior
        assert abs(lamp.height_m - 1.7) < 0.3 * 1.7, lamp.height_m
    # a box the frame cuts measures nothing (its height is only a lower bound)
    cut = Tracker().sighting(obs, Detection("lamp", 0.9, (100.0, 0.0, 120.0, 90.0)))
    assert cut.height_m == 0.0


def _thin_boxes(categories=("lamp", "street_sign"), frames=48):
    """Oracle boxes of floor lamps and street signs seen from 3-15 m in held-out places of the wider
    generator (seeds the generalisation benchmark never draws), with the depth image and the
    near quartile of the object's own pixels (what the box's range should be)."""
    import random

    from exploreai.oracle import WorldOracle
    from exploreai.training.dataset import HELD_OUT_SEEDS, frame_boxes
    from exploreai.training.places import random_place
    from exploreai.world.app import load_world

    rng, out = random.Random(3), []
    for seed, kind in ((HELD_OUT_SEEDS["places"] + 700 + i, kind) for i in range(6) for kind in ("plaza", "street")):
        world = load_world(random_place(seed, kind))
        oracle = WorldOracle(world, 640, 360)
        objects = [o for o in oracle.objects() if o.category in categories]
        inst = {o.id: o.instance_id for o in objects}
        for o in objects[:3]:
            for _ in range(12):
                d, b = rng.uniform(3.0, 15.0), rng.uniform(0, 2 * math.pi)
                x, z = o.position[0] + d * math.sin(b), o.position[2] + d * math.cos(b)
                if world.grid.is_free(x, z):
                    break
            else:
                continue
            yaw = math.degrees(math.atan2(o.position[0] - x, o.position[2] - z)) + rng.uniform(-25, 25)
            res = oracle.frame(Pose(x, 1.6, z, yaw % 360, rng.uniform(-12, 8)))
            for box in frame_boxes(res.instance_ids, oracle):
                if box.object_id in inst:
                    own = res.depth_m[res.instance_ids == inst[box.object_id]]
                    xyxy = (box.x0, box.y0, box.x1, box.y1)
                    out.append((box.category, xyxy, res.depth_m, float(np.percentile(own, 25))))
        if len(out) >= frames:
            break
    return out


def test_a_thin_objects_box_is_ranged_by_the_object_not_by_what_its_middle_shows():
    """A floor lamp's pole or a street sign's post fills little of its box: the box's middle shows
    the ground or the wall behind, metres further (session 29: lamps ranged 1-2 m too far, their
    traces failing at the near view). Ranged with its label, the box takes the nearest surface that
    spans its rows; without it (the category unknown), the middle's range as before."""
    from exploreai.perception.tracking import box_depth

    boxes = _thin_boxes()
    assert len(boxes) >= 30
    far_labelled = far_unlabelled = 0
    for label, box, depth, truth in boxes:
        obs = Observation(np.zeros(depth.shape + (3,), np.uint8), Pose(0, 1.6, 0, 0, 0), 90.0, depth_m=depth)
        far_labelled += box_depth(obs, box, label) - truth > 0.5
        far_unlabelled += box_depth(obs, box) - truth > 0.5
    assert far_unlabelled / len(boxes) > 0.3  # the failure this guards against is common
    assert far_labelled / len(boxes) < 0.15


def test_something_in_front_of_part_of_a_box_does_not_range_it():
    """A box whose middle shows the object 5 m off, with a chair 2 m off across its lower rows:
    the middle's range stands; so it does where the rows agree on no nearer surface."""
    from exploreai.perception.tracking import box_depth

    depth = np.full((180, 320), 5.0, np.float32)
    depth[:, :100] = depth[:, 220:] = 12.0  # a wall behind, either side of the object
    depth[130:170, 100:220] = 2.0  # the chair in front of the box's lower rows
    obs = Observation(np.zeros((180, 320, 3), np.uint8), Pose(0, 1.6, 0, 0, 0), 90.0, depth_m=depth)
    assert box_depth(obs, (100, 40, 220, 170), "table") == pytest.approx(5.0)
    depth[40:170, 100:220] = 12.0  # the box's middle shows the wall; two things at its edges,
    depth[40:105, 100:110] = 3.0  # 3 m off across its upper rows, 6 m off across its lower ones,
    depth[105:170, 210:220] = 6.0  # agree on no surface: the middle's range stands
    assert box_depth(obs, (100, 40, 220, 170), "table") == pytest.approx(12.0)
    depth[40:170, 100:220] = 12.0
    depth[40:170, 158:162] = 3.0  # now a post alone at 3 m, the wall behind it
    assert box_depth(obs, (100, 40, 220, 170), "street_sign") == pytest.approx(3.0)
    assert box_depth(obs, (100, 40, 220, 170)) == pytest.approx(12.0)
