"""A diff scored against injected ground truth: TP / FP / FN per category, benign flags, barriers."""

from __future__ import annotations

from exploreai.diff import diff, read_run
from exploreai.evaluation.diffscore import score_diff

from .test_diff import BASE, _moved, run

TRUTH = {"changes": [
    {"index": 0, "kind": "remove", "benign": False, "expected": [
        {"category": "missing", "object": "sofa", "target_category": "sofa", "position": [0.0, 0.0, 0.0]}]},
    {"index": 1, "kind": "swap", "benign": False, "expected": [
        {"category": "wrong_object", "object": "armchair", "target_category": "chair", "position": [3.0, 0.0, 0.0],
         "swap_kind": "variant"}]},
    {"index": 2, "kind": "move", "benign": False, "expected": [
        {"category": "moved", "object": "ladder", "target_category": "chair", "position": [6.0, 0.0, 0.0],
         "to": [6.0, 0.0, -2.5]}]},
    {"index": 3, "kind": "remove", "benign": False, "expected": [  # never documented by the baseline
        {"category": "missing", "object": "ghost", "target_category": "tv", "position": [20.0, 0.0, 20.0]}]},
    {"index": 4, "kind": "benign", "benign": True, "object": "table", "expected": [],
     "detail": {"how": "shift", "from": [3.0, 3.0], "to": [3.1, 3.0]}},
    {"index": 5, "kind": "lose-view", "benign": False, "expected": [
        {"category": "lost_view", "object": "lamp", "target_category": "lamp", "position": [6.0, 0.0, 3.0],
         "sides": ["left"]}],
     "changes": [{"add": {"id": "barrier_1", "category": "barrier", "variant": "crates", "position": [5.0, 3.0]}}]},
]}


def test_score_counts_each_category():
    base = run(BASE, "b")
    cand = _moved(BASE, sofa=None, ladder={"x": 6.0, "z": -2.5},  # the swap is missed
                  table={"category": "cabinet"},  # flagged at a benign change: a benign flag
                  lamp={"sides": ("front",), "expected": ("front",), "reason": "boxed in"})
    cand += [{"id": "crates", "category": "barrier", "x": 5.1, "z": 3.1, "sides": ("front",)},  # the barrier seen
             {"id": "stray", "category": "stool", "x": 12.0, "z": 0.0, "sides": ("front",)}]  # a false flag
    report = diff(base, run(cand, "c", faced=((0.0, 0.0),)))
    score = score_diff(report, TRUTH, [read_run(base)])
    rows = {r["category"]: r for r in score.table()}
    assert (rows["Object set (missing/added)"]["tp"], rows["Object set (missing/added)"]["fp"],
            rows["Object set (missing/added)"]["fn"], rows["Object set (missing/added)"]["unobservable"]) == (1, 1, 0, 1)
    assert (rows["Wrong object (asset swap)"]["tp"], rows["Wrong object (asset swap)"]["fn"],
            rows["Wrong object (asset swap)"]["fp"]) == (0, 1, 1)
    assert (rows["Movement / reachability"]["tp"], rows["Lost view"]["tp"]) == (1, 1)
    assert rows["Overall"]["injected"] == 4 and rows["Overall"]["tp"] == 3
    assert rows["  of which same-category swaps"]["injected"] == 1 and rows["  of which same-category swaps"]["tp"] == 0
    assert [c for c, _, _ in score.benign_flags] == ["wrong_object"]
    assert [(c, o) for c, o, _ in score.false_positives] == [("added", "stool")]
    assert score.barriers_seen == 1


def test_crates_the_detector_calls_a_cabinet_are_the_barrier_seen_not_a_false_flag():
    base = run(BASE, "b")
    cand = _moved(BASE, lamp={"sides": ("front",), "expected": ("front",), "reason": "boxed in"})
    cand += [{"id": "crates", "category": "cabinet", "x": 5.3, "z": 2.6, "sides": ("front",)},  # 0.5 m off: the crates
             {"id": "far", "category": "cabinet", "x": 5.0, "z": 5.5, "sides": ("front",)}]  # 2.5 m off: a false flag
    score = score_diff(diff(base, run(cand, "c")), TRUTH, [read_run(base)])
    assert score.barriers_seen == 1
    assert [(c, o) for c, o, _ in score.false_positives] == [("added", "cabinet")]


def test_a_lost_side_is_scored_by_where_the_baseline_stood_not_by_its_name():
    from types import SimpleNamespace

    from exploreai.diff.traces import SideView
    from exploreai.evaluation.diffscore import true_sides

    # the object faces north (yaw 0); the run took its front at the west, so its "left" view was
    # taken from the south: the object's back
    lamp = SimpleNamespace(x_m=0.0, z_m=0.0, yaw_deg=0.0)
    views = (SideView("front", True, camera=(-1.5, 0.0, 90.0)), SideView("left", True, camera=(0.0, -1.5, 0.0)))
    assert true_sides(views, {"left"}, lamp) == {"back"}
    assert true_sides(views, {"front", "left"}, lamp) == {"left", "back"}
    assert true_sides(views, {"left"}, None) == {"left"}  # no placement: the names are all there is
    assert true_sides((SideView("left", True),), {"left"}, lamp) == {"left"}  # no camera recorded


def test_a_long_objects_finding_may_lie_half_its_length_off_as_in_the_audit():
    from exploreai.world.loader import load_spec

    # parking's city bus stands at (26, 15), 12 m long: a run's trace lies where the part it saw was
    truth = {"changes": [{"index": 0, "kind": "move", "benign": False, "expected": [
        {"category": "moved", "object": "city_bus", "target_category": "bus", "position": [26.0, 0.0, 15.0],
         "to": [15.4, 0.0, 27.7]}]}]}
    bus = [{"id": "bus", "category": "bus", "x": 28.2, "z": 14.0, "sides": ("front", "left"), "width": 3.0}]
    base = run(bus, "pb")
    report = diff(base, run([dict(bus[0], x=15.8, z=26.7)], "pc"))
    assert [f.category for f in report.regressions] == ["moved"]
    score = score_diff(report, truth, [read_run(base)], load_spec("parking"))
    assert [(o.found, o.observable) for o in score.outcomes] == [(True, True)]
    # without the scene (no length known) the plain tolerance holds: 2.4 m off is too far
    assert [(o.found, o.observable) for o in score_diff(report, truth, [read_run(base)]).outcomes] == [(False, False)]
