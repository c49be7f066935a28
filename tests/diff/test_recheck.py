"""Re-checking a diff's findings in both versions (exploreai.diff.recheck): the verdicts, from
hand-made findings and re-check outcomes, and the plan of just the objects concerned."""

from __future__ import annotations

from dataclasses import replace

import pytest

from exploreai.diff import Finding, Tolerance
from exploreai.diff.recheck import Check, Seen, _judge_one, judge, plan_checks, recheck_summary, stand_of
from exploreai.exploration.revisit import stand_failure
from exploreai.diff.traces import SideView, TraceEvidence

from .builder import look, write

POLICY = Tolerance()


def _trace(category="chair", sides=("front", "left", "back", "right"), asset="chair-a", reason="", failures=()):
    views = tuple(SideView(s, True, look(asset, s)) for s in sides)
    return TraceEvidence("t1", category, (1.0, 0.4, 2.0), "completed", views=views, expected_reason=reason,
                         failures=failures)


def _finding(category, **kw):
    base = dict(object_category="chair", baseline="t007", candidate="", evidence="the diff's evidence",
                base_position=(1.0, 0.4, 2.0))
    return Finding(category, **{**base, **kw})


SEEN = Seen("confirmed", _trace())
GONE = Seen("missing")


def test_a_missing_object_holds_only_when_the_baseline_shows_it_and_the_candidate_does_not():
    f = _finding("missing")
    held = _judge_one(f, SEEN, GONE, POLICY)
    assert held.flagged and held.category == "missing" and "[re-checked:" in held.evidence
    # the candidate's version shows it from the baseline's stands: exploration noise
    refuted = _judge_one(f, SEEN, SEEN, POLICY)
    assert not refuted.flagged and refuted.category == "refuted" and "shows it" in refuted.evidence
    # the baseline's own version does not show it again (a hallucination, an estimate far off)
    again = _judge_one(f, GONE, GONE, POLICY)
    assert again.category == "refuted" and "baseline's version itself" in again.evidence
    # no way to its stands in the candidate's version: unreachable, whatever the diff said
    blocked = _judge_one(f, SEEN, Seen("unreachable"), POLICY)
    assert blocked.flagged and blocked.category == "unreachable"
    unreachable = _judge_one(_finding("unreachable"), SEEN, GONE, POLICY)
    assert unreachable.flagged and unreachable.category == "missing"  # walked there and it was gone


def test_a_budget_that_ran_out_leaves_the_diffs_word():
    f = _finding("missing")
    kept = _judge_one(f, SEEN, Seen("not_reached"), POLICY)
    assert kept.flagged and kept.category == "missing" and "not re-checked" in kept.evidence
    report = judge(_report([f]), [Check(0, "k0", "baseline")], {("baseline", "baseline"): {"k0": Seen("not_reached")}})
    assert report.findings[0].flagged and "not re-checked" in report.findings[0].evidence


def test_an_added_object_must_be_shown_again_and_absent_from_the_baseline():
    f = _finding("added", baseline="", candidate="t020", base_position=None, cand_position=(4.0, 0.4, 1.0))
    assert _judge_one(f, SEEN, GONE, POLICY).flagged
    assert _judge_one(f, SEEN, SEEN, POLICY).category == "refuted"  # the baseline's version has it too
    assert _judge_one(f, GONE, GONE, POLICY).category == "refuted"  # the candidate's own version does not
    assert _judge_one(f, SEEN, Seen("moved"), POLICY).category == "refuted"  # one of its kind stands near there


def test_a_swap_to_another_category_and_a_same_category_swap():
    f = _finding("wrong_object", candidate="t030", candidate_category="ladder")
    assert _judge_one(f, SEEN, GONE, POLICY).flagged
    assert _judge_one(f, SEEN, SEEN, POLICY).category == "refuted"  # the chair is there after all
    same = _finding("wrong_object", candidate="t030", candidate_category="chair")
    other_look = Seen("confirmed", _trace(asset="chair-b"))
    held = _judge_one(same, SEEN, other_look, POLICY)
    assert held.flagged and "from the same stands the views still differ" in held.evidence
    agreed = _judge_one(same, SEEN, Seen("confirmed", _trace(asset="chair-a")), POLICY)
    assert agreed.category == "refuted" and "agree" in agreed.evidence


def test_a_bigger_object_on_the_old_ones_place_is_a_swap_not_a_hidden_object():
    f = _finding("wrong_object", object_category="car", candidate="t030", candidate_category="truck")
    car = Seen("confirmed", _trace(category="car", asset="sedan"))
    truck = Seen("confirmed", _trace(category="truck", asset="pickup"))
    hidden = Seen("unreachable")  # looking for the car from its stands: something nearer than its place
    held = _judge_one(f, car, hidden, POLICY, partner=(truck, Seen("missing")))
    assert held.flagged and held.category == "wrong_object" and "on its place" in held.evidence
    # the truck stood there in the baseline's version too (or nothing says): a way shut, not a swap
    assert _judge_one(f, car, hidden, POLICY, partner=(truck, truck)).category == "unreachable"
    assert _judge_one(f, car, hidden, POLICY).category == "unreachable"
    assert _judge_one(f, car, hidden, POLICY, partner=(truck, Seen("not_reached"))).category == "unreachable"
    # one of the truck's kind about there before (lost, moved), or no way to look: no evidence of a swap
    for before in ("lost", "moved", "unreachable"):
        assert _judge_one(f, car, hidden, POLICY, partner=(truck, Seen(before))).category == "unreachable"


def test_a_move_holds_unless_the_object_is_at_its_old_place():
    f = _finding("moved", candidate="t040", cand_position=(5.0, 0.4, 2.0))
    assert _judge_one(f, SEEN, Seen("missing"), POLICY).flagged
    assert _judge_one(f, SEEN, Seen("moved", _trace()), POLICY).flagged
    assert _judge_one(f, SEEN, Seen("confirmed", _trace()), POLICY).category == "refuted"
    # one of its kind found at its old place and not made out up close: it did not move
    assert _judge_one(f, SEEN, Seen("lost", lost_at_m=0.3), POLICY).category == "refuted"
    # ... but found metres off (the search radius is 3 m or more): that may be another object, or itself moved
    assert _judge_one(f, SEEN, Seen("lost", lost_at_m=2.6), POLICY).flagged


def test_a_lost_view_keeps_the_sides_lost_in_the_candidates_version_only():
    f = _finding("lost_view", sides=("back", "right"), candidate="t050")
    cand = Seen("confirmed", _trace(sides=("front", "left", "right"), reason="against a wall: 2 views"))
    held = _judge_one(f, SEEN, cand, POLICY)
    assert held.flagged and held.sides == ("back",) and "against a wall" in held.evidence
    assert _judge_one(f, SEEN, SEEN, POLICY).category == "refuted"  # every side re-taken
    assert _judge_one(f, SEEN, GONE, POLICY).category == "refuted"  # the object was not found to look at
    # no way to its stands in the candidate's version (the candidate run documented it): the sides are lost
    blocked = _judge_one(f, SEEN, Seen("unreachable"), POLICY)
    assert blocked.flagged and blocked.sides == ("back", "right") and "no way to them" in blocked.evidence
    # a side the baseline's version does not show again is not evidence either
    base_short = Seen("confirmed", _trace(sides=("front", "left", "right")))
    assert _judge_one(f, base_short, cand, POLICY).category == "refuted"


def test_a_side_missed_by_chance_is_rechecked_and_stays_a_note_without_evidence(runs):
    from exploreai.diff import diff

    base, cand = runs
    report = diff(base, cand)
    note = _finding("not_captured", flagged=False, sides=("back",), candidate="t060")
    report = replace(report, findings=report.findings + (note,))
    checks, _ = plan_checks(report)
    assert len(report.findings) - 1 in {c.finding for c in checks}
    views = (("front", 1.0, 0.5), ("back", 1.0, 3.5))
    base_seen = Seen("confirmed", _at(_trace(sides=("front", "back")), (1.0, 0.5), (1.0, 3.5)))
    # the candidate's re-check stood there and just did not make it out: noise, a note still
    short = Seen("confirmed", _at(_trace(sides=("front",)), (1.0, 0.5)))
    kept = _judge_one(note, base_seen, short, POLICY, views)
    assert not kept.flagged and kept.category == "not_captured" and "nothing shuts" in kept.evidence
    # re-taken there in the candidate's version too: a note
    assert not _judge_one(note, base_seen, base_seen, POLICY, views).flagged


def test_a_side_missed_whose_stand_is_now_shut_off_is_a_lost_view():
    note = _finding("not_captured", flagged=False, sides=("back",), candidate="t060")
    views = (("front", 1.0, 0.5), ("back", 1.0, 3.5))
    base_seen = Seen("confirmed", _at(_trace(sides=("front", "back")), (1.0, 0.5), (1.0, 3.5)))
    for kind, x, z, why in (("occluded", 1.02, 3.45, "hidden from it: something stands 0.6 m off"),
                            ("blocked", 0.95, 3.5, "no way to it (blocked)")):
        failure = stand_failure(kind, "back", x, z, why, 9)  # the re-check's record, as revisit writes it
        assert stand_of(failure.kind, failure.detail) == ("back", x, z, why)
        shut = Seen("confirmed", _at(_trace(sides=("front",), failures=((failure.kind, failure.detail),)), (1.0, 0.5)))
        lost = _judge_one(note, base_seen, shut, POLICY, views)
        assert lost.flagged and lost.category == "lost_view" and lost.sides == ("back",) and why in lost.evidence
        assert recheck_summary(_report([lost]))["held"] == 1  # counted as held, like any re-checked finding
    # a record of another stand is no evidence for this one
    far = stand_failure("blocked", "back", 4.0, 4.0, "no way to it (blocked)", 9)
    elsewhere = Seen("confirmed", _at(_trace(sides=("front",), failures=((far.kind, far.detail),)), (1.0, 0.5)))
    assert not _judge_one(note, base_seen, elsewhere, POLICY, views).flagged
    # nor is a stand the baseline's version did not show the side from again
    front_only = Seen("confirmed", _at(_trace(sides=("front",)), (1.0, 0.5)))
    assert not _judge_one(note, front_only, shut, POLICY, views).flagged


def _report(findings):
    from exploreai.diff.report import DiffReport

    return DiffReport(None, None, POLICY, tuple(findings))


def test_judge_replaces_only_the_checked_findings_and_counts_them():
    a, b, c = _finding("missing"), _finding("added", baseline="", candidate="t2", cand_position=(3, 0, 3)), \
        _finding("moved", baseline="t9")
    report = judge(_report([a, b, c]), [Check(0, "k0", "baseline"), Check(1, "c0", "candidate")],
                   {("baseline", "baseline"): {"k0": SEEN}, ("baseline", "candidate"): {"k0": SEEN},
                    ("candidate", "candidate"): {"c0": SEEN}, ("candidate", "baseline"): {"c0": GONE}},
                   ("r1", "r2"))
    assert [f.category for f in report.findings] == ["refuted", "added", "moved"]
    assert report.findings[2] == c  # not re-checked: as the diff made it
    assert report.rechecks == ("r1", "r2")
    assert recheck_summary(report) == {"held": 1, "refuted": 1, "not_rechecked": 0}
    assert len(report.regressions) == 2


@pytest.fixture()
def runs(tmp_path):
    objects = [dict(id="t001", category="chair", x=1.0, z=2.0, sides=("front", "left", "back", "right")),
               dict(id="t002", category="chair", x=1.6, z=2.0, sides=("front", "left", "back", "right")),
               dict(id="t003", category="table", x=4.0, z=4.0, sides=("front", "back"))]
    base = write(tmp_path / "base", objects, "base")
    moved = [replace_obj(o, x=o["x"] + 0.05) for o in objects[:1]] + [dict(id="t009", category="plant", x=6.0, z=1.0,
                                                                           sides=("front", "left"))]
    cand = write(tmp_path / "cand", moved, "cand")
    return base, cand


def replace_obj(o, **kw):
    return {**o, **kw}


def test_the_plan_holds_just_the_objects_concerned_and_the_rest_as_context(runs):
    from exploreai.diff import diff

    base, cand = runs
    report = diff(base, cand)
    cats = sorted((f.category, f.object_category) for f in report.regressions)
    # the table's place: no candidate frame faced it
    assert cats == [("added", "plant"), ("missing", "chair"), ("unreachable", "table")]
    checks, plans = plan_checks(report)
    assert sorted(plans) == ["baseline", "candidate"]
    assert sorted(k.category for k in plans["baseline"].known) == ["chair", "table"]
    # the chair still there is context (a detection nearer it is it), not checked
    assert [k.category for k in plans["baseline"].context] == ["chair"]
    assert [k.category for k in plans["candidate"].known] == ["plant"]
    assert all(not p.discover for p in plans.values())
    assert {report.findings[c.finding].category for c in checks} == {"added", "missing", "unreachable"}


def test_one_of_its_kind_about_its_place_is_not_gone():
    for outcome in ("moved", "lost"):  # found further off, or found and not made out up close
        assert _judge_one(_finding("missing"), SEEN, Seen(outcome, _trace()), POLICY).category == "refuted"
    swap = _finding("wrong_object", candidate="t030", candidate_category="ladder")
    assert _judge_one(swap, SEEN, Seen("moved", _trace()), POLICY).category == "refuted"
    # a move needs its old place looked at and found empty
    moved = _finding("moved", candidate="t040")
    assert _judge_one(moved, SEEN, Seen("covered", _trace()), POLICY).category == "refuted"
    assert _judge_one(moved, SEEN, Seen("unreachable"), POLICY).category == "refuted"


def _at(trace, *cameras):
    """``trace`` with its views taken from ``cameras`` (x, z) in order."""
    views = tuple(replace(v, camera=(x, z, 0.0)) for v, (x, z) in zip(trace.views, cameras))
    return replace(trace, views=views)


def test_a_lost_side_is_the_view_from_its_stand_whatever_each_run_labels_it():
    views = (("front", 1.0, 0.5), ("back", 1.0, 3.5))
    f = _finding("lost_view", sides=("back",), candidate="t050")
    base = Seen("confirmed", _at(_trace(sides=("front", "back")), (1.0, 0.5), (1.0, 3.5)))
    # the candidate's re-check took a view from the back's stand and read it as its right
    relabelled = Seen("confirmed", _at(_trace(sides=("front", "right")), (1.0, 0.5), (1.1, 3.4)))
    assert _judge_one(f, base, relabelled, POLICY, views).category == "refuted"
    # no view from that stand in the candidate's version: lost, though a "back" was taken elsewhere
    elsewhere = Seen("confirmed", _at(_trace(sides=("front", "back")), (1.0, 0.5), (2.5, 2.0)))
    held = _judge_one(f, base, elsewhere, POLICY, views)
    assert held.flagged and held.sides == ("back",)


def test_a_swap_whose_new_object_stood_there_before_is_a_missing_object():
    f = _finding("wrong_object", candidate="t030", candidate_category="cabinet", cand_position=(1.0, 0.4, 2.0))
    checks = [Check(0, "k0", "baseline"), Check(0, "c0", "candidate", partner=True)]
    seen = {("baseline", "baseline"): {"k0": SEEN}, ("baseline", "candidate"): {"k0": GONE},
            ("candidate", "candidate"): {"c0": SEEN}}
    swapped = judge(_report([f]), checks, {**seen, ("candidate", "baseline"): {"c0": GONE}})
    assert swapped.findings[0].category == "wrong_object"  # the cabinet is new: a swap
    gone = judge(_report([f]), checks, {**seen, ("candidate", "baseline"): {"c0": SEEN}})
    assert gone.findings[0].category == "missing" and "stood there in the baseline's version too" in \
        gone.findings[0].evidence
    # a move matched to one of its kind that stood there before: the object is gone, nothing moved
    moved = _finding("moved", candidate="t040", cand_position=(3.0, 0.4, 2.0))
    seen = {("baseline", "baseline"): {"k0": SEEN}, ("baseline", "candidate"): {"k0": GONE},
            ("candidate", "candidate"): {"c0": SEEN}, ("candidate", "baseline"): {"c0": SEEN}}
    assert judge(_report([moved]), checks, seen).findings[0].category == "missing"


def test_found_but_documented_elsewhere_and_unchecked_findings_keep_the_diffs_word():
    # the candidate's re-check found it (confirmed) but its documented trace lies away from its place
    kept = _judge_one(_finding("missing"), SEEN, Seen("confirmed", None), POLICY)
    assert kept.flagged and kept.category == "missing" and "not re-checked" in kept.evidence
    # "lost" (one of its kind seen there, not made out up close) reads alike for an added object
    added = _finding("added", baseline="", candidate="t020", base_position=None, cand_position=(4.0, 0.4, 1.0))
    assert _judge_one(added, SEEN, Seen("lost"), POLICY).category == "refuted"
    # a swap the re-check did not get to is not turned into a missing object by its partner's check
    f = _finding("wrong_object", candidate="t030", candidate_category="cabinet", cand_position=(1.0, 0.4, 2.0))
    checks = [Check(0, "k0", "baseline"), Check(0, "c0", "candidate", partner=True)]
    seen = {("baseline", "baseline"): {"k0": SEEN}, ("baseline", "candidate"): {"k0": Seen("not_reached")},
            ("candidate", "candidate"): {"c0": SEEN}, ("candidate", "baseline"): {"c0": SEEN}}
    out = judge(_report([f]), checks, seen).findings[0]
    assert out.category == "wrong_object" and "not re-checked" in out.evidence
