"""The rules brain and the ablation wrappers: pure decisions, checked by hand."""

import pytest

from exploreai.errors import ExploreAIError

from exploreai.brain import (HOOKS, CandidateInfo, RankContext, RulesBrain, ScoreWeights, TraceReview, ablate,
                             make_brain)

KNOWN = ("chair", "stool", "table", "sofa", "shelf", "bottle", "glass", "bar_counter", "car", "truck", "bus")


@pytest.fixture
def brain():
    return RulesBrain()


@pytest.mark.parametrize("query, mode, cats, grouped", [
    ("", "complete", KNOWN, True),
    ("explore this bar scene", "complete", KNOWN, True),
    ("inspect cars", "target", ("car",), False),
    ("check the shelf bottles", "target", ("shelf", "bottle"), True),
    ("look at the table sets", "target", ("table", "chair"), True),
    ("check the vehicles", "target", ("car", "truck", "bus"), False),
])
def test_task_interpretation(brain, query, mode, cats, grouped):
    task = brain.interpret(query, KNOWN)
    assert (task.mode, task.categories, task.grouped) == (mode, cats, grouped)


def test_unmatched_query_is_a_target_task_with_a_risk_note(brain):
    task = brain.interpret("inspect the zebras", KNOWN)
    assert task.mode == "target" and task.categories == () and "zebras" in task.risk_notes


def cand(id, label, dist, support, prom, **kw):
    return CandidateInfo(id, label, dist, support, prom, kw.pop("confidence", 0.9), **kw)


def test_ranking_uses_the_papers_weights_on_normalised_terms(brain):
    task = brain.interpret("inspect chairs", KNOWN)
    a, b = cand("a", "chair", 2.0, 4, 0.10), cand("b", "chair", 4.0, 2, 0.05)
    ranked = brain.rank([b, a], RankContext(task, scan_frames=12))
    assert [r.candidate for r in ranked] == ["a", "b"]
    # a: 0.40 + 0.25 * 1 + 0.15 * 1 - 0.10 * 0.5 = 0.75; b: 0.40 + 0.125 + 0.075 - 0.10 = 0.5
    assert ranked[0].score == pytest.approx(0.75) and ranked[1].score == pytest.approx(0.5)
    assert ranked[0].selected and not ranked[1].selected
    assert dict(ranked[0].terms) == {"sem": 1.0, "vis": 1.0, "prom": 1.0, "dist": 0.5, "repeat": 0.0}


def test_weights_come_from_the_configuration():
    task = RulesBrain().interpret("inspect chairs", KNOWN)
    heavy_dist = RulesBrain(ScoreWeights(dist=2.0))
    a, b = cand("a", "chair", 4.0, 4, 0.10), cand("b", "chair", 1.0, 2, 0.05)
    assert heavy_dist.rank([a, b], RankContext(task, 12, weights=heavy_dist.weights))[0].candidate == "b"


def test_diversity_in_complete_mode(brain):
    task = brain.interpret("", KNOWN)
    chair, table = cand("c", "chair", 2.0, 4, 0.10), cand("t", "table", 2.0, 4, 0.09)
    ctx = RankContext(task, 12, completed_labels=("chair", "chair", "chair"))
    ranked = brain.rank([chair, table], ctx)
    assert ranked[0].candidate == "t"  # the same category again and again is discouraged
    assert dict(ranked[1].terms)["diversity"] == 1.0


def test_skip_reasons(brain):
    task = brain.interpret("inspect chairs", KNOWN)
    ranked = brain.rank([cand("done", "chair", 1, 5, 0.1, done=True), cand("car", "car", 1, 5, 0.1),
                         cand("bad", "chair", 1, 5, 0.1, failures=2, attempts=2),
                         cand("weak", "chair", 1, 1, 0.1, confidence=0.2), cand("ok", "chair", 3, 2, 0.01)],
                        RankContext(task, 12))
    reasons = {r.candidate: r.reason for r in ranked}
    assert "already documented" in reasons["done"] and "outside the task scope" in reasons["car"]
    assert "left to self-verification" in reasons["bad"] and "weak evidence" in reasons["weak"]
    assert [r.candidate for r in ranked if r.selected] == ["ok"]


def test_a_second_look_reconsiders_weak_evidence_and_one_more_failure(brain):
    task = brain.interpret("inspect chairs", KNOWN)
    pool = [cand("weak", "chair", 1, 1, 0.1, confidence=0.2), cand("bad", "chair", 1, 5, 0.1, failures=2, attempts=2),
            cand("hopeless", "chair", 1, 5, 0.1, failures=3, attempts=3), cand("done", "chair", 1, 5, 0.1, done=True)]
    first = brain.rank(pool, RankContext(task, 12))
    assert not any(r.selected for r in first)
    again = {r.candidate: r for r in brain.rank(pool, RankContext(task, 12, second_look=True))}
    assert again["weak"].reason != "weak evidence: a single low-confidence detection"
    assert "left to self-verification" not in again["bad"].reason
    assert "left to self-verification" in again["hopeless"].reason and "already documented" in again["done"].reason
    assert sum(r.selected for r in again.values()) == 1


def test_capture_policy_from_what_the_orbit_reached(brain):
    free = brain.capture_policy("chair", {a: True for a in ("front", "left", "back", "right")})
    assert (free.angles, free.required) == (("front", "left", "back", "right"), 4)
    wall = brain.capture_policy("shelf", {"front": True, "left": True, "right": True, "back": False})
    assert (wall.angles, wall.required) == (("front", "left", "right"), 2) and "back" in wall.reason
    stuck = brain.capture_policy("tv", {"front": True, "left": False, "right": False, "back": False})
    assert (stuck.angles, stuck.required) == (("front", "left", "right"), 2)  # one view never completes a trace
    assert brain.capture_policy("tv", {}).required == 0


def review(**kw):
    base = dict(trace="t", label="chair", status="partial", missing_angles=("back",), failure="", budget_left=500)
    base.update(kw)
    return TraceReview(**base)


def test_verification_decisions(brain):
    assert brain.verify(review()).retry and brain.verify(review()).side == "back"
    assert brain.verify(review(missing_angles=("left", "back"))).side == "left"  # recovery visits both
    assert not brain.verify(review(budget_left=0)).retry
    assert not brain.verify(review(missing_angles=(), status="completed")).retry
    # a target the near view lost is retried from the far side (a car between its neighbours in a
    # garage is made out from there)
    assert brain.verify(review(missing_angles=(), status="failed", failure="target_lost")).retry
    no_way = brain.verify(review(missing_angles=(), status="failed", failure="path_failure"))
    assert not no_way.retry and "no way" in no_way.reason


def test_a_blocked_walk_is_retried_only_for_a_target_seen_as_often_as_the_documented_ones(brain):
    blocked = dict(missing_angles=(), status="failed", failure="blocked")
    # a false estimate past the walkable ground, seen in two frames where documented objects get 20
    assert not brain.verify(review(**blocked, support=2, typical_support=20.0)).retry
    # a picture frame seen in 37 frames whose wall the map had walled off: approached again
    again = brain.verify(review(**blocked, support=37, typical_support=20.0))
    assert again.retry and "37 frames" in again.reason
    assert brain.verify(review(**blocked, support=10, typical_support=20.0)).retry  # half the median
    assert not brain.verify(review(**blocked, support=9, typical_support=20.0)).retry
    # nothing documented yet: no measure of how often a real object is seen, so not retried
    assert not brain.verify(review(**blocked, support=37, typical_support=0.0)).retry


def test_a_blocked_orbit_captures_what_is_in_reach_and_turns_back_once(brain):
    first = brain.when_blocked("shelf", ("front",), ("right", "back", "left"), ("right",), True)
    assert first.at_angle == ("right",) and first.other_way and "other way round" in first.reason
    second = brain.when_blocked("shelf", ("front", "right"), ("back", "left"), (), False)
    assert second.at_angle == () and not second.other_way and "back, left not reached" in second.reason


def test_ablations_switch_off_one_hook_each(brain):
    task = brain.interpret("inspect chairs", KNOWN)
    cands = [cand("far", "chair", 5.0, 6, 0.2), cand("near_car", "car", 1.0, 1, 0.01)]
    assert ablate(brain, "planning").rank(cands, RankContext(task, 12))[0].candidate == "near_car"
    assert brain.rank(cands, RankContext(task, 12))[0].candidate == "far"
    wall = {"front": True, "left": True, "back": False, "right": False}
    assert ablate(brain, "multiview").capture_policy("shelf", wall).required == 4
    blind = ablate(brain, "multiview").when_blocked("shelf", ("front",), ("right", "back", "left"), ("right",), True)
    assert blind.at_angle == () and not blind.other_way
    assert ablate(brain, "recording").record("chair", {"support": 3}) == ""
    assert not ablate(brain, "verification").verify(review()).retry
    assert ablate(brain, None) is brain
    assert set(HOOKS) == {"planning", "multiview", "recording", "verification"}
    with pytest.raises(ExploreAIError, match="unknown hook 'perception'"):
        ablate(brain, "perception")
    assert make_brain("rules").name == "rules"


def test_one_wrapper_per_hook_from_a_registry_and_every_other_decision_is_the_brains(brain):
    from exploreai.brain import ABLATIONS, BrainWrapper

    assert tuple(ABLATIONS) == HOOKS  # one wrapper per ablatable hook, chosen by its name
    calls = {"interpret": ("inspect chairs", KNOWN), "capture_policy": ("shelf", {"front": True}),
             "when_blocked": ("shelf", ("front",), ("back",), (), True), "record": ("chair", {"support": 2}),
             "verify": (review(),), "verify_all": ([review(), review(missing_angles=())],)}
    overridden = {"planning": {"rank"}, "multiview": {"capture_policy", "when_blocked"}, "recording": {"record"},
                  "verification": {"verify", "verify_all"}}
    for hook, wrapper in ABLATIONS.items():
        ablated = ablate(brain, hook)
        assert isinstance(ablated, wrapper) and isinstance(ablated, BrainWrapper) and ablated.brain is brain
        assert ablated.name == f"rules-without-{hook}" and repr(ablated) == f"{wrapper.__name__}({brain!r})"
        # the wrapper overrides exactly its hook's methods; every other call is the wrapped brain's
        own = {m for m in vars(wrapper) if not m.startswith("_") and m != "hook"}
        assert own == overridden[hook], (hook, own)
        for method, args in calls.items():
            if method not in own:
                assert getattr(ablated, method)(*args) == getattr(brain, method)(*args), (hook, method)
