"""The audited scorer: views are credited by what their frames show, and the ways to game the
heading-only scorer are refused (one spot with four headings, a box on the wrong object, a
member never in frame, a trace at the wrong height)."""

import math

import numpy as np
import pytest

from exploreai.app.types import Pose
from exploreai.ekb import EKB, ExpectedViews, KnowledgeBase, NavigationPath, ObjectTrace, RunInfo, View, Waypoint
from exploreai.evaluation import load_manifest, score
from exploreai.evaluation.audit import MIN_IOU, audit
from exploreai.evaluation.manifest import manifest_path
from exploreai.oracle import WorldOracle
from exploreai.sides import heading_to, side_bearing

W, H = 640, 360


@pytest.fixture(scope="module")
def manifest():
    return load_manifest(manifest_path("living-room"))


@pytest.fixture(scope="module")
def oracle():
    return WorldOracle.from_scene("living-room", width=W, height=H)


def _target(manifest, tid):
    return next(t for t in manifest.targets if t.id == tid)


def _looking_at(t, side: str, dist: float) -> Pose:
    """A camera standing ``dist`` from the target's centre on ``side``, aimed at its middle."""
    cx, cz = t.position[0], t.position[2]
    b = math.radians(side_bearing(t.yaw_deg, side))
    x, z = cx + dist * math.sin(b), cz + dist * math.cos(b)
    y = 1.6
    pitch = math.degrees(math.atan2((t.position[1] + t.size[1] / 2) - y, dist))
    return Pose(x, y, z, heading_to(x, z, cx, cz), pitch)


def _box_of(oracle, obj_id: str, pose: Pose):
    iid = next(o.instance_id for o in oracle.objects() if o.id == obj_id)
    rows, cols = np.nonzero(oracle.instance_ids(pose) == iid)
    assert len(rows), f"{obj_id} not in frame"
    return (float(cols.min()), float(rows.min()), float(cols.max() + 1), float(rows.max() + 1))


def _view(side: str, pose: Pose, box, i: int = 0, yaw: float | None = None) -> View:
    return View(side, pose.yaw_deg if yaw is None else yaw, 1.0 + i, True, 0.9, f"views/{i}.png",
                f"views/{i}_frame.png", (), False, step=10 + i,
                camera=(pose.x_m, pose.y_m, pose.z_m, pose.yaw_deg, pose.pitch_deg), box=box)


def _trace(tid: str, category: str, t, views, y: float | None = None, members=()) -> ObjectTrace:
    path = NavigationPath((Waypoint(1, 1, 0, "far", 1), Waypoint(2, 2, 0, "orbit", 2),
                           Waypoint(1, 1, 0, "return", 3)), "reached", True)
    cy = t.position[1] + t.size[1] / 2 if y is None else y
    return ObjectTrace(tid, category, (t.position[0], cy, t.position[2]), "completed", views=tuple(views),
                       path=path, expected=ExpectedViews(t.views, t.required, "test"), members=tuple(members))


def _ekb(*traces) -> EKB:
    kb = KnowledgeBase(RunInfo("audit-test", "world:living-room", "living-room", width=W, height=H, hfov_deg=90.0))
    for tr in traces:
        kb.add_trace(tr)
    return EKB.from_kb(kb)


def test_honest_views_from_four_sides_are_credited(manifest, oracle):
    sofa = _target(manifest, "sofa")
    views = []
    for i, side in enumerate(("front", "right", "back", "left")):
        pose = _looking_at(sofa, side, 1.8)
        views.append(_view(side, pose, _box_of(oracle, "sofa", pose), i))
    a = audit(_ekb(_trace("s", "sofa", sofa, views)), manifest, oracle, check=False)
    row = next(d for d in a.score.detail if d.target == "sofa")
    assert (row.views_captured, row.completed) == (4, True)
    assert sorted(c.side for c in a.credited("sofa")) == ["back", "front", "left", "right"]


def test_one_spot_four_headings_is_refused(manifest, oracle):
    """Four frames turned to four headings from where the sofa's front is seen: the heading-only
    scorer credits four sides; the audit credits the front, and refuses the rest (the sofa is
    not in those frames)."""
    sofa = _target(manifest, "sofa")
    front = _looking_at(sofa, "front", 1.8)
    box = _box_of(oracle, "sofa", front)
    views = [_view(side, Pose(front.x_m, front.y_m, front.z_m, (front.yaw_deg + turn) % 360, front.pitch_deg), box, i)
             for i, (side, turn) in enumerate((("front", 0), ("right", 90), ("back", 180), ("left", 270)))]
    ekb = _ekb(_trace("s", "sofa", sofa, views))
    heading = next(d for d in score(ekb, manifest, check=False).detail if d.target == "sofa")
    assert (heading.views_captured, heading.completed) == (4, True)  # what the audit exists to stop
    a = audit(ekb, manifest, oracle, check=False)
    row = next(d for d in a.score.detail if d.target == "sofa")
    assert (row.views_captured, row.completed) == (1, False)
    refused = [c for c in a.checks if not c.credited]
    assert len(refused) == 3
    # every refused frame stands on the front; none shows the sofa in the recorded box
    assert {c.side for c in refused} == {"front"}
    assert all(c.reason == "the target is not in the frame" or c.iou < MIN_IOU for c in refused)


def test_a_box_on_the_wrong_object_is_refused(manifest, oracle):
    """The camera stands on the coffee table's front, but the box drawn is the sofa's."""
    table, sofa = _target(manifest, "coffee_table"), _target(manifest, "sofa")
    pose = _looking_at(table, "front", 1.5)
    wrong = _box_of(oracle, "sofa", pose)
    right = _box_of(oracle, "coffee_table", pose)
    assert sofa.category != table.category
    a = audit(_ekb(_trace("t", "table", table, [_view("front", pose, wrong)])), manifest, oracle, check=False)
    (c,) = a.checks
    assert not c.credited and c.iou < MIN_IOU and "holds something else" in c.reason
    b = audit(_ekb(_trace("t", "table", table, [_view("front", pose, right)])), manifest, oracle, check=False)
    (c,) = b.checks
    assert c.credited and c.iou > 0.99 and c.side == "front"


def test_a_member_is_credited_only_where_it_is_in_frame(manifest, oracle):
    """A tv (member of the tv stand's group) whose views are the stand's low, close frames: the
    tv is above the frame's top edge. The heading-only scorer lets it inherit the group's
    sides; the audit credits none."""
    stand, tv = _target(manifest, "tv_stand"), _target(manifest, "tv")
    stand_views, tv_views = [], []
    for i, side in enumerate(("left", "right")):
        pose = _looking_at(stand, side, 1.2)
        pose = Pose(pose.x_m, 0.5, pose.z_m, pose.yaw_deg, -30.0)  # low and pitched down: the tv is out of frame
        box = _box_of(oracle, "tv_stand", pose)
        stand_views.append(_view(side, pose, box, i))
        tv_views.append(_view(side, pose, box, 10 + i))  # the member "seen" in the same frame, same box
    tv_id = next(o.instance_id for o in oracle.objects() if o.id == "tv")
    assert not any((oracle.instance_ids(Pose(*v.camera)) == tv_id).any() for v in tv_views)
    member = _trace("s-m0", "tv", tv, tv_views)
    group = _trace("s", "cabinet", stand, stand_views, members=[member])
    ekb = _ekb(group)
    heading = {d.target: d for d in score(ekb, manifest, check=False).detail}
    assert heading["tv"].completed
    a = audit(ekb, manifest, oracle, check=False)
    rows = {d.target: d for d in a.score.detail}
    assert rows["tv"].views_captured == 0 and not rows["tv"].completed
    assert {c.reason for c in a.checks if c.target == "tv"} == {"the target is not in the frame"}
    # the stand's own views are fine: its left and right
    assert rows["tv_stand"].views_captured == 2 and rows["tv_stand"].completed


def test_a_trace_at_the_wrong_height_is_not_matched(manifest, oracle):
    """A tv trace placed on the floor under the real tv (same x, z): matched on the ground plane
    by the heading-only scorer, not by the audit's 3-D match."""
    tv = _target(manifest, "tv")
    views = []
    for i, side in enumerate(("left", "right")):
        pose = _looking_at(tv, side, 1.8)
        views.append(_view(side, pose, _box_of(oracle, "tv", pose), i))
    ekb = _ekb(_trace("floor-tv", "tv", tv, views, y=0.05 - 0.5))
    assert next(d for d in score(ekb, manifest, check=False).detail if d.target == "tv").trace == "floor-tv"
    a = audit(ekb, manifest, oracle, check=False)
    assert next(d for d in a.score.detail if d.target == "tv").trace is None
    honest = audit(_ekb(_trace("tv", "tv", tv, views)), manifest, oracle, check=False)
    assert next(d for d in honest.score.detail if d.target == "tv").completed


def test_an_old_run_without_poses_is_refused_with_its_reason(manifest, oracle):
    sofa = _target(manifest, "sofa")
    views = [View(s, 0.0, 1.0, True, 0.9) for s in ("front", "right", "back", "left")]
    a = audit(_ekb(_trace("s", "sofa", sofa, views)), manifest, oracle, check=False)
    assert a.score.completed == 0
    assert {c.reason for c in a.checks} == {"no camera pose or box recorded (a run from before views recorded them)"}
