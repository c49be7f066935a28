"""DiffEKBs on hand-made runs: each regression category on a changed version, noise not flagged."""

from __future__ import annotations

import json

import pytest

from exploreai.diff import Tolerance, diff
from exploreai.ekb import EKB
from exploreai.errors import RunFolderError

from .builder import build

FOUR = ("front", "right", "back", "left")

BASE = [
    {"id": "sofa", "category": "sofa", "x": 0.0, "z": 0.0, "sides": FOUR, "width": 1.8},
    {"id": "armchair", "category": "chair", "x": 3.0, "z": 0.0, "sides": FOUR, "asset": "chair/armchair"},
    {"id": "ladder", "category": "chair", "x": 6.0, "z": 0.0, "sides": FOUR, "asset": "chair/ladder"},
    {"id": "table", "category": "table", "x": 3.0, "z": 3.0, "sides": FOUR, "width": 1.0},
    {"id": "lamp", "category": "lamp", "x": 6.0, "z": 3.0, "sides": ("front", "left")},
    {"id": "shelf", "category": "shelf", "x": 0.0, "z": 3.0, "sides": ("front", "left"), "width": 1.2},
    {"id": "plant", "category": "plant", "x": 9.0, "z": 9.0, "sides": ("front", "left")},
]


def _moved(objs, **changes):
    out = []
    for o in objs:
        o = dict(o)
        o["x"] += 0.08  # every estimate a little off: within the tolerance
        o["z"] -= 0.05
        if o["id"] in changes:
            if changes[o["id"]] is None:
                continue
            o.update(changes[o["id"]])
        out.append(o)
    return out


def run(objs, run_id, **kw) -> EKB:
    return EKB.from_kb(build(objs, run_id, **kw))


@pytest.fixture(scope="module")
def base():
    return run(BASE, "v1")


def by_object(report):
    return {(f.category, f.baseline or f.candidate) for f in report.regressions}


def test_an_unchanged_rerun_flags_nothing(base):
    again = run(_moved(BASE), "v1-again", seed=5)
    report = diff(base, again)
    assert report.regressions == () and report.exit_code == 0
    assert report.frame().empty


def test_each_category_on_a_changed_version(base):
    cand = _moved(BASE,
                  sofa=None,                                                  # removed, its place looked at
                  armchair={"asset": "chair/ladder"},                         # another variant, same category
                  ladder={"x": 6.0, "z": -2.5},                               # moved 2.5 m
                  table={"category": "cabinet", "asset": "cabinet/low"},      # another category
                  lamp={"sides": ("front",), "expected": ("front",),          # left walled off now
                        "reason": "wall-adjacent: left not reachable, 2 views suffice"},
                  shelf={"sides": (), "expected": (), "outcome": "failed",    # seen, cannot be walked to
                         "failures": (("path_failure", "could not reach 1.0,2.0"),)},
                  plant=None)                                                 # never faced: unreachable region
    cand.append({"id": "stool", "category": "stool", "x": 6.0, "z": 6.0, "sides": FOUR})  # added
    report = diff(base, run(cand, "v2", version="v2", blind=(9.0, 9.0, 2.0), faced=((0.0, 0.0),)))
    assert by_object(report) == {("missing", "sofa"), ("wrong_object", "armchair"), ("moved", "ladder"),
                                 ("wrong_object", "table"), ("lost_view", "lamp"), ("unreachable", "shelf"),
                                 ("unreachable", "plant"), ("added", "stool")}
    found = {f.baseline or f.candidate: f for f in report.regressions}
    assert found["lamp"].sides == ("left",) and "wall-adjacent" in found["lamp"].evidence
    assert found["ladder"].distance_m == pytest.approx(2.5, abs=0.01)
    assert found["table"].candidate_category == "cabinet"
    assert "appearance distance" in found["armchair"].evidence
    assert "could not walk to it" in found["shelf"].evidence
    assert "not reached" in found["plant"].evidence and "faced its place" in found["sofa"].evidence
    assert report.exit_code == 1 and report.counts() == {"missing": 1, "wrong_object": 2, "moved": 1,
                                                         "lost_view": 1, "unreachable": 2, "added": 1}


def test_a_side_missed_by_chance_is_a_note_not_a_regression(base):
    cand = _moved(BASE, sofa={"sides": ("front", "right", "back"),  # left still held reachable: not captured
                              "expected": FOUR, "status": "partial"})
    report = diff(base, run(cand, "v1-noisy"))
    assert report.regressions == ()
    notes = [(f.category, f.baseline, f.sides) for f in report.notes]
    assert notes == [("not_captured", "sofa", ("left",))]


def test_sides_are_compared_as_the_baseline_names_them(base):
    # the candidate took the sofa's front a quarter turn round (at the baseline's right), so its
    # names are the baseline's turned: its "right" (the side it held shut) is the baseline's back
    turned = {"front": "right", "right": "back", "back": "left", "left": "front"}
    cand = _moved(BASE, sofa={"front_deg": 90.0, "sides": ("front", "back", "left"), "expected": ("front", "back", "left"),
                              "reason": "wall-adjacent: right not reachable", "status": "completed",
                              "look_as": turned})
    report = diff(base, run(cand, "v1-turned"))
    lost = [f for f in report.regressions if f.category == "lost_view"]
    assert [(f.baseline, f.sides) for f in lost] == [("sofa", ("back",))]
    assert "its front is the baseline's right" in lost[0].evidence
    assert not [f for f in report.findings if f.category == "wrong_object"]  # like compared with like


def test_a_swap_is_matched_along_the_floor_less_the_heights_the_categories_explain():
    # a trace's height is its seen centre's: a car where a building stood lies some 3 m lower
    block = [{"id": "block", "category": "building", "x": 12.0, "y": 3.8, "z": 33.1, "sides": ("front",), "width": 8.0}]
    car = [{"id": "car", "category": "car", "x": 12.3, "y": 0.8, "z": 34.2, "sides": ("front",), "width": 2.0}]
    report = diff(run(block, "city1"), run(car, "city2"))
    assert [(f.category, f.object_category, f.candidate_category) for f in report.regressions] == \
        [("wrong_object", "building", "car")]
    assert report.regressions[0].distance_m == pytest.approx(1.14, abs=0.01)


def test_a_second_trace_named_from_another_front_is_merged_under_the_first_ones_names():
    from exploreai.diff import read_run
    from exploreai.diff.match import merge_duplicates

    # one table twice: the first took the front at the north, the second at the east (its "front"
    # view stood east: the first one's right), and each held its own front reachable
    table = [{"id": "t1", "category": "table", "x": 0.0, "z": 0.0, "sides": ("front", "left"), "width": 1.0},
             {"id": "t2", "category": "table", "x": 0.1, "z": 0.0, "sides": ("front",), "width": 1.0,
              "front_deg": 90.0}]
    kept, dups = merge_duplicates(list(read_run(run(table, "dup")).traces), Tolerance())
    assert dups == [("t2", "t1")]
    assert sorted(kept[0].confirmed) == ["front", "left", "right"] and kept[0].expected == ("front", "left", "right")


def test_the_side_by_side_frames_pair_sides_as_the_baseline_names_them(base):
    turned = {"front": "right", "right": "back", "back": "left", "left": "front"}
    cand = _moved(BASE, sofa={"front_deg": 90.0, "sides": ("front", "back", "left"), "expected": ("front", "back", "left"),
                              "reason": "wall-adjacent: right not reachable", "look_as": turned})
    report = diff(base, run(cand, "v1-turned-frames"))
    lost = next(f for f in report.regressions if f.category == "lost_view")
    frames = report.frames(lost)
    # the candidate's "front" view stood at the baseline's right: it is shown beside the baseline's right
    assert frames["right"]["candidate"].endswith("sofa_front_frame.png")
    assert frames["back"]["candidate"] == ""  # the side it lost

    cand = _moved(BASE) + [{"id": "table-again", "category": "table", "x": 3.3, "z": 3.1, "sides": ("back",),
                            "width": 1.0}]
    report = diff(base, run(cand, "v1-dup"))
    assert report.regressions == ()
    assert [(f.category, f.candidate) for f in report.notes] == [("duplicate", "table-again")]


def test_neighbours_in_a_row_are_not_taken_for_each_other(base):
    row = [{"id": f"stool{i}", "category": "stool", "x": 0.7 * i, "z": 6.0, "sides": FOUR} for i in range(5)]
    cand = [dict(o) for o in row if o["id"] != "stool2"]  # the middle one removed
    report = diff(run(row, "row1"), run(cand, "row2", faced=((1.4, 6.0),)))
    assert by_object(report) == {("missing", "stool2")}


def test_two_scenes_are_refused(base):
    with pytest.raises(RunFolderError, match="is a run of 'other'.*of 'toy'"):
        diff(base, run(BASE, "elsewhere", scene="other"))


def test_report_outputs_and_diff_graph(base):
    cand = _moved(BASE, lamp={"sides": ("front",), "expected": ("front",), "reason": "wall-adjacent"},
                  shelf={"sides": ("front",), "expected": ("front",), "reason": "boxed in"})
    report = diff(base, run(cand, "v3", version="v3"))
    data = json.loads(report.to_json())
    assert data["format"] == "exploreai-diff/1" and data["regressed"] is True
    assert data["policy"]["move_m"] == Tolerance().move_m
    assert [(r["category"], r["baseline"]) for r in data["regressions"]] == [("lost_view", "lamp"),
                                                                           ("lost_view", "shelf")]
    assert set(data["regressions"][0]["frames"]) == set(FOUR)
    df = report.preset("lost-views-since", category="shelf")
    assert df.to_dict("records") == [{"baseline_trace": "shelf", "category": "shelf", "side": "left",
                                      "evidence": "left no longer reachable: boxed in"}]
    assert len(report.preset("regressions")) == 2


def test_reruns_confirm_regressions_and_drop_noise(base):
    # both candidate runs lost the sofa; only the first also failed its path to the shelf (chance)
    first = _moved(BASE, sofa=None, shelf={"sides": (), "expected": (), "outcome": "failed",
                                           "failures": (("path_failure", "could not reach 1.0,2.0"),)})
    second = _moved(BASE, sofa=None)
    single = diff(base, run(first, "c1", faced=((0.0, 0.0),)))
    assert by_object(single) == {("missing", "sofa"), ("unreachable", "shelf")}
    both = diff(base, run(first, "c1", faced=((0.0, 0.0),)), cand_reruns=[run(second, "c2", faced=((0.0, 0.0),))])
    assert both.pairs == 2 and by_object(both) == {("missing", "sofa")}
    assert [(f.category, f.baseline) for f in both.notes] == [("unconfirmed", "shelf")]
    assert "unreachable in 1 of 2 run pairs" in both.notes[0].evidence
    # a second baseline run without a phantom the first one documented: the phantom is not "missing"
    phantom = BASE + [{"id": "ghost", "category": "tv", "x": 4.5, "z": 1.5, "sides": ("front",)}]
    again = diff(run(phantom, "b1"), run(_moved(BASE), "c3", faced=((4.5, 1.5),)), base_reruns=[base])
    assert again.regressions == () and [f.category for f in again.notes] == ["unconfirmed"]


def test_the_diff_graph_uses_only_declared_terms_and_draws_as_networkx(base):
    from rdflib import Graph

    from exploreai.ekb.vocab import EKB as NS
    from exploreai.ekb.vocab import ontology_text

    cand = _moved(BASE, sofa=None, ladder={"x": 6.0, "z": -2.5})
    report = diff(base, run(cand, "v4", faced=((0.0, 0.0),)))
    declared = {str(s) for s in Graph().parse(data=ontology_text(), format="turtle").subjects()}
    used = {str(p) for _, p, _ in report.graph()} | {str(o) for _, p, o in report.graph() if str(p).endswith("#type")}
    ours = {u for u in used if u.startswith(str(NS))}
    assert ours and ours <= declared, sorted(ours - declared)
    g = report.nx()
    kinds = sorted(d["kind"] for _, d in g.nodes(data=True))
    assert kinds == ["Diff", "ObjectTrace", "ObjectTrace", "ObjectTrace", "Regression", "Regression"]
    assert sorted(k for _, _, k in g.edges(keys=True)) == ["baselineTrace", "baselineTrace", "candidateTrace",
                                                           "hasFinding", "hasFinding"]


def test_a_candidate_that_walked_there_and_lost_it_reads_missing(base):
    """The engine writes a failed path with `target_lost` when it reached the place and saw nothing."""
    cand = _moved(BASE, sofa={"sides": (), "expected": (), "outcome": "failed",
                              "failures": (("target_lost", "no detection of the target after the approach"),)},
                  shelf={"sides": (), "expected": (), "outcome": "failed",
                         "failures": (("budget_exhausted", "step budget 6000 spent"),)})
    report = diff(base, run(cand, "lost"))
    assert by_object(report) == {("missing", "sofa")}
    assert [(f.category, f.baseline) for f in report.notes] == [("not_checked", "shelf")]


def test_confirmation_is_one_to_one_and_sees_later_pairs(base):
    row = [{"id": f"chair{i}", "category": "chair", "x": 0.7 * i, "z": 8.0, "sides": FOUR} for i in range(3)]
    both_gone = [o for o in row if o["id"] == "chair2"]
    one_gone = [o for o in row if o["id"] != "chair0"]
    b = run(row, "row-b")
    first = run(both_gone, "row-c1", faced=((0.0, 8.0), (0.7, 8.0)))
    second = run(one_gone, "row-c2", faced=((0.0, 8.0),))
    report = diff(b, first, cand_reruns=[second])
    assert by_object(report) == {("missing", "chair0")}  # chair1 is missing in one pair only
    assert [(f.category, f.baseline) for f in report.notes] == [("unconfirmed", "chair1")]
    swapped = diff(b, second, cand_reruns=[first])  # the same runs the other way round
    assert by_object(swapped) == {("missing", "chair0")}
    assert [f.category for f in swapped.notes] == ["unconfirmed"] and "run pair 2" in swapped.notes[0].evidence
