"""Reproduction with an EKB in hand (issue 20): the tour, the plan read from a run, and real runs
of the living room (shipped YOLO detector) on the unchanged version and on a changed one."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from exploreai.errors import ExploreAIError, RunFolderError
from exploreai.exploration.reproduce import Known, tour_order, visit_order
from exploreai.exploration.revisit import front_of

CHANGED = """base: living-room
version: changed
title: Living room, changed for the reproduction test
changes:
  - remove: plant
  - move: {object: armchair_east, by: [0.0, -1.2]}
  - add: {id: new_plant, category: plant, variant: tall, position: [6.4, 0.6]}
"""


def _length(start, points, order):
    stops = [start] + [points[i] for i in order]
    return sum(math.dist(a, b) for a, b in zip(stops, stops[1:]))


def test_the_tour_visits_every_place_once_and_is_no_longer_than_nearest_neighbour():
    import random

    rng = random.Random(3)
    points = [(rng.uniform(0, 20), rng.uniform(0, 20)) for _ in range(25)]
    order = tour_order((0.0, 0.0), points)
    assert sorted(order) == list(range(len(points)))
    # the plain nearest-neighbour tour, for comparison: 2-opt only ever shortens it
    left, nn, here = set(range(len(points))), [], (0.0, 0.0)
    while left:
        i = min(left, key=lambda k: math.dist(here, points[k]))
        nn.append(i)
        left.discard(i)
        here = points[i]
    assert _length((0, 0), points, order) <= _length((0, 0), points, nn) + 1e-9
    # a crossing pair of legs is undone: the four corners of a square in a crossed order
    square = [(0.0, 1.0), (1.0, 0.0), (1.0, 1.0), (0.0, 0.0)]
    assert _length((0.0, 0.0), square, tour_order((0.0, 0.0), square)) == pytest.approx(3.0)


def test_members_are_visited_right_after_their_group():
    table = Known("t1", "table", (5.0, 0.7, 5.0), 1.0)
    chair = Known("t1-m0", "chair", (5.6, 0.8, 5.0), 0.5, parent="t1")
    lamp = Known("t2", "lamp", (1.0, 1.0, 1.0), 0.4)
    orphan = Known("t9-m0", "chair", (9.0, 0.8, 9.0), 0.5, parent="t9")  # its group was not kept
    order = [k.trace_id for k in visit_order((0.0, 0.0), (chair, table, lamp, orphan))]
    assert order == ["t2", "t1", "t1-m0", "t9-m0"]


def test_estimates_of_one_object_become_one_known_object():
    from exploreai.exploration.plan import merge_known

    chair = Known("t1", "chair", (1.0, 0.5, 1.0), 0.5, ("front", "left"), ((1.0, 2.0),), views=(("front", 1.0, 2.0),))
    # the same chair as a member of a table's group, 0.3 m off and seen at another height
    again = Known("t2-m0", "chair", (1.3, 0.9, 1.0), 0.5, ("back",), ((1.0, 0.0),), "t2", (("back", 1.0, 0.0),))
    neighbour = Known("t3", "chair", (2.2, 0.5, 1.0), 0.5, ("front",))  # the next chair, 1.2 m away
    bottles = [Known(f"b{i}", "bottle", (5.0, 0.4 + 0.4 * i, 5.0), 0.08, ("front",)) for i in range(2)]  # shelves
    merged = merge_known([chair, again, neighbour, *bottles])
    assert [k.trace_id for k in merged] == ["t1", "b0", "b1", "t3"]
    assert merged[0].sides == ("back", "front", "left") and merged[0].stands == ((1.0, 2.0), (1.0, 0.0))
    assert merged[0].views == (("front", 1.0, 2.0), ("back", 1.0, 0.0))


def test_a_second_estimate_named_from_another_front_is_renamed_when_merged():
    from exploreai.exploration.plan import merge_known

    # the baseline took the chair's front at the north (its front view's camera stands north of it)
    chair = Known("t1", "chair", (1.0, 0.5, 1.0), 0.5, ("front", "left"), ((1.0, 2.0), (0.0, 1.0)),
                  views=(("front", 1.0, 2.0), ("left", 0.0, 1.0)))
    # a second estimate took it at the east: its "front" view stood east, the first one's right
    again = Known("t2", "chair", (1.1, 0.5, 1.0), 0.5, ("front",), ((2.0, 1.0),), views=(("front", 2.0, 1.0),))
    merged = merge_known([chair, again])
    assert [k.trace_id for k in merged] == ["t1"]
    assert merged[0].sides == ("front", "left", "right")
    assert merged[0].views == (("front", 1.0, 2.0), ("left", 0.0, 1.0), ("right", 2.0, 1.0))


def test_half_way_views_are_kept_by_their_names_when_estimates_merge():
    from exploreai.exploration.plan import merge_known

    # two estimates of a round lamp, the second's views half-way between its sides too
    lamp = Known("t1", "lamp", (1.0, 0.0, 1.0), 0.4, ("front",), ((1.0, 2.0),), views=(("front", 1.0, 2.0),))
    again = Known("t2", "lamp", (1.1, 0.0, 1.0), 0.4, ("front",), ((2.0, 1.0), (1.7, 1.7)),
                  views=(("front", 2.0, 1.0), ("front-left", 1.7, 1.7)))
    merged = merge_known([lamp, again])
    assert [k.trace_id for k in merged] == ["t1"]
    # the second took its front at the east, the first's right: its front-left is the first's front-right
    assert merged[0].views == (("front", 1.0, 2.0), ("right", 2.0, 1.0), ("front-right", 1.7, 1.7))


def test_the_front_is_read_from_the_stands_of_the_views():
    # an object at the origin whose front faces east (90°): the front view's camera stands east of it
    views = (("front", 2.0, 0.0), ("left", 0.0, -2.0), ("back", -2.0, 0.0))
    assert front_of((0.0, 0.0), views) == pytest.approx(90.0, abs=1e-6)


# ---------------------------------------------------------------- real runs
@pytest.fixture(scope="module")
def baseline(tmp_path_factory):
    from exploreai.runner import explore

    out = tmp_path_factory.mktemp("reproduce") / "baseline"
    result = explore("living-room", out=out, video=False)
    return result


def test_a_folder_that_is_no_run_or_a_run_of_another_scene_is_refused(baseline, tmp_path):
    from exploreai.reproduction import reproduce

    with pytest.raises(RunFolderError, match="run.json"):
        reproduce(tmp_path, "living-room", out=tmp_path / "out")
    with pytest.raises(RunFolderError, match="no such folder"):
        reproduce(tmp_path / "nowhere", "living-room", out=tmp_path / "out")
    with pytest.raises(ExploreAIError, match="the baseline explored scene 'living-room', not 'bar'"):
        reproduce(baseline.folder, "bar", out=tmp_path / "out")
    from exploreai.world.app import WorldApp

    with WorldApp("cabin", width=160, height=90) as app:  # an app of the caller's, left open for it to close
        with pytest.raises(ExploreAIError, match="not 'cabin'"):
            reproduce(baseline.folder, app, out=tmp_path / "out")
        assert app.reset(seed=0) is not None
    assert not (tmp_path / "out").exists()  # refused before anything was written


def test_the_plan_holds_what_the_baseline_documented(baseline):
    from exploreai.exploration.plan import baseline_steps, plan_from_run

    plan = plan_from_run(baseline.folder)
    assert plan.scene == "living-room" and plan.run_id == baseline.ekb.run_id
    assert baseline_steps(baseline.ekb) == baseline.steps
    rows = baseline.ekb.traces()
    documented = set(rows[rows["views_confirmed"] > 0]["trace_id"])
    assert {k.trace_id for k in plan.known} <= documented  # duplicates of one object merged into one
    assert len(plan.known) >= 8  # the living room's ten objects
    assert all(k.views and k.stands for k in plan.known)  # every known object has stands to re-take its views
    assert {d[0] for d in plan.dead_ends} <= set(rows[rows["views_confirmed"] == 0]["category"])
    assert plan.walked  # the ways the baseline walked


def test_reproduction_of_the_unchanged_version_in_a_third_of_the_steps(baseline, tmp_path):
    from exploreai.reproduction import reproduce

    budget = math.ceil(baseline.steps / 3)
    rep = reproduce(baseline.folder, out=tmp_path / "again", budget=budget, video=False)
    run = rep.run
    assert run.steps <= budget
    assert run.ekb.run["reproducedFrom"].startswith(baseline.ekb.run_id)
    assert run.score is not None
    # every real object the baseline documented (matched to a manifest target by the audit) is
    # documented again, none found missing or unreachable; what the baseline took for an object and
    # is not there (a detector's false chair by the coffee table) may be reported missing
    traces = baseline.ekb.traces().set_index("trace_id")
    real = [traces.loc[t.trace] for t in baseline.score.detail if t.trace is not None]
    for row in real:
        k = min((k for k in rep.plan.known if k.category == row.category),
                key=lambda k: math.dist(k.xz, (row.x, row.z)))
        assert rep.outcomes[k.trace_id] in ("confirmed", "covered", "moved"), (k, rep.outcomes[k.trace_id])
    # completeness: the baseline's targets completed again, within one (a detector box at one
    # stand can hold less of the target than the audit asks: the sofa's end, here)
    assert run.score.completed >= baseline.score.completed - 1
    assert run.score.view >= baseline.score.view - 0.1
    # the views are this run's own: frames written in its folder, taken at its own steps
    frames = _view_frames(run.ekb)
    assert frames and all((tmp_path / "again" / p).exists() for p in frames)
    assert max(_view_steps(run.ekb)) <= run.steps


def _view_steps(ekb) -> list[int]:
    q = "PREFIX ekb: <urn:exploreai:ekb:> SELECT ?s WHERE { ?v a ekb:View ; ekb:step ?s }"
    return [int(r.s.toPython()) for r in ekb.graph.query(q)]


def _view_frames(ekb) -> list[str]:
    q = "PREFIX ekb: <urn:exploreai:ekb:> SELECT ?p WHERE { ?v a ekb:View ; ekb:framePath ?p }"
    return [str(r.p) for r in ekb.graph.query(q)]


def test_on_a_changed_version_removed_is_missing_moved_is_found_added_is_documented(baseline, tmp_path):
    from exploreai.exploration.plan import plan_from_run
    from exploreai.reproduction import reproduce

    spec = tmp_path / "lr-changed.yaml"
    spec.write_text(CHANGED)
    plan = plan_from_run(baseline.folder)

    def known(category, x, z):
        return min((k for k in plan.known if k.category == category), key=lambda k: math.dist(k.xz, (x, z)))

    plant, armchair = known("plant", 0.6, 5.4), known("chair", 5.6, 3.8)
    rep = reproduce(baseline.folder, str(spec), out=tmp_path / "changed", budget=math.ceil(baseline.steps / 3),
                    video=False)
    rows = rep.run.ekb.traces()
    # the removed plant: reported missing, with no view (nothing invented)
    assert rep.outcomes[plant.trace_id] == "missing"
    gone = rows[rows["trace_id"].str.endswith("-r" + plant.trace_id)]
    assert len(gone) == 1 and int(gone["views_confirmed"].iloc[0]) == 0 and gone["status"].iloc[0] == "failed"
    failure = rep.run.ekb.graph.query(
        "PREFIX ekb: <urn:exploreai:ekb:> SELECT ?k ?b WHERE { ?t ekb:traceId \"%s\" ; ekb:hasFailure/ekb:kind ?k ; "
        "ekb:reproduces ?b }" % gone["trace_id"].iloc[0])
    # what a diff reads as missing, linked to the baseline trace it stands for
    assert [(str(r.k), str(r.b)) for r in failure] == [("target_lost", plant.trace_id)]
    # the armchair moved 1.2 m: found and documented where it stands now
    assert rep.outcomes[armchair.trace_id] == "moved"
    # the new plant by the south wall: documented as an object the baseline never had
    added = rows[rows["trace_id"].isin(rep.added)]
    assert any(abs(r.x - 6.4) < 0.8 and abs(r.z - 0.6) < 0.8 and r.category == "plant" for r in added.itertuples())


def test_a_diffs_findings_rechecked_in_both_versions(baseline, tmp_path):
    """exploreai.diff.recheck on real runs: the changed version's regressions hold, each with the
    re-check's word; an unchanged version explored from another start flags nothing once its
    findings are looked at again in both versions."""
    from exploreai.diff import diff
    from exploreai.rechecking import recheck
    from exploreai.evaluation.jitter import SPAWN_JITTER
    from exploreai.runner import explore

    spec = tmp_path / "lr-changed.yaml"
    spec.write_text(CHANGED)
    cand = explore(str(spec), out=tmp_path / "cand", video=False)
    report = recheck(diff(baseline.folder, cand.folder), "living-room", str(spec), tmp_path / "rc-changed",
                     seed=100, spawn=SPAWN_JITTER)
    flagged = [(f.category, f.object_category, f.base_position or f.cand_position) for f in report.regressions]

    def at(f, x, z):
        p = f.base_position if f.base_position is not None else f.cand_position
        return math.dist((p[0], p[2]), (x, z)) < 1.0

    # the removed plant and the plant added across the room: one plant gone from its place, read
    # as moved (one of its kind left on each side, alike: which went where cannot be told) or as
    # missing there; either way re-checked: the baseline's version shows it from its stands, the
    # candidate's does not
    plant = [f for f in report.regressions if f.object_category == "plant" and at(f, 0.6, 5.4)]
    assert plant and plant[0].category in ("moved", "missing") and "[re-checked:" in plant[0].evidence, flagged
    # the armchair moved 1.2 m
    chair = [f for f in report.regressions if f.object_category == "chair" and at(f, 5.6, 3.8)]
    assert chair and chair[0].category == "moved" and "[re-checked:" in chair[0].evidence, flagged
    assert report.rechecks and all(Path(r, "run.json").exists() for r in report.rechecks)
    for f in report.findings:
        if f.category == "refuted":
            assert not f.flagged and "refuted by a re-check" in f.evidence
    # the unchanged version from a jittered start: whatever a single pair of runs differs in is not
    # a difference of the versions
    world = make_world("living-room", **SPAWN_JITTER)
    try:
        again = explore(world, out=tmp_path / "again", video=False, seed=1)
    finally:
        world.close()
    same = recheck(diff(baseline.folder, again.folder), "living-room", "living-room", tmp_path / "rc-same",
                   seed=104, spawn=SPAWN_JITTER)
    assert not same.regressions, [(f.category, f.object_category, f.evidence) for f in same.regressions]


def make_world(scene, **kw):
    from exploreai.app import make

    return make(f"world:{scene}", width=640, height=360, depth=True, **kw)
