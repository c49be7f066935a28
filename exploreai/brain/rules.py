"""The deterministic rules brain: offline, free, and meant to be good, not a strawman."""

from __future__ import annotations

import re

from ..sides import ANGLES
from .types import (CandidateInfo, CapturePolicy, OrbitDecision, RankContext, Ranked, ScoreWeights, Task,
                    TraceReview, VerifyDecision)

__all__ = ["RulesBrain", "SYNONYMS", "GROUPS", "COMPLETE_GROUPS", "score_terms", "with_neighbours"]


#: words a tester uses -> detectable categories
SYNONYMS: dict[str, tuple[str, ...]] = {
    "car": ("car",), "cars": ("car",), "vehicle": ("car", "truck", "bus"), "vehicles": ("car", "truck", "bus"),
    "truck": ("truck",), "trucks": ("truck",), "bus": ("bus",), "buses": ("bus",), "chair": ("chair",),
    "chairs": ("chair",), "armchair": ("chair",), "armchairs": ("chair",), "seat": ("chair", "stool", "sofa", "bench"), "seats": ("chair", "stool", "sofa", "bench"),
    "seating": ("chair", "stool", "sofa", "bench"), "stool": ("stool",), "stools": ("stool",),
    "table": ("table",), "tables": ("table",), "sofa": ("sofa",), "sofas": ("sofa",), "couch": ("sofa",),
    "shelf": ("shelf",), "shelves": ("shelf",), "bookcase": ("shelf",), "bottle": ("bottle",),
    "bottles": ("bottle",), "glass": ("glass",), "glasses": ("glass",), "counter": ("bar_counter",),
    "bar": ("bar_counter",), "cabinet": ("cabinet",), "cabinets": ("cabinet",), "bed": ("bed",), "beds": ("bed",),
    "lamp": ("lamp",), "lamps": ("lamp",), "plant": ("plant",), "plants": ("plant",), "tv": ("tv",),
    "tvs": ("tv",), "television": ("tv",), "picture": ("picture_frame",), "pictures": ("picture_frame",),
    "painting": ("picture_frame",), "paintings": ("picture_frame",), "frame": ("picture_frame",),
    "frames": ("picture_frame",), "cone": ("traffic_cone",), "cones": ("traffic_cone",),
    "light": ("traffic_light", "lamp"), "lights": ("traffic_light", "lamp"), "bench": ("bench",),
    "benches": ("bench",), "tree": ("tree",), "trees": ("tree",), "hydrant": ("hydrant",), "hydrants": ("hydrant",),
    "sign": ("street_sign",), "signs": ("street_sign",), "building": ("building",), "buildings": ("building",),
    "furniture": ("chair", "stool", "table", "sofa", "shelf", "cabinet", "bed"),
}
#: functional groups: phrase -> (group name, anchor category, member categories)
GROUPS: dict[str, tuple[str, str, tuple[str, ...]]] = {
    "table set": ("table set", "table", ("chair",)), "table sets": ("table set", "table", ("chair",)),
    "shelf bottles": ("shelf set", "shelf", ("bottle",)), "bottles on the shelves": ("shelf set", "shelf", ("bottle",)),
    "shelf set": ("shelf set", "shelf", ("bottle",)), "counter": ("counter set", "bar_counter", ("stool", "glass")),
}
#: in complete exploration a surface's group also holds what stands on it (the dining table's
#: bottle and glass, the tv on its stand, a desk's lamp): one close orbit documents them all
ON_TOP = ("bottle", "glass", "tv", "lamp")
COMPLETE_GROUPS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("table set", ("table", "chair", *ON_TOP)), ("shelf set", ("shelf", "bottle")),
    ("counter set", ("bar_counter", "stool", "glass", "bottle")), ("cabinet set", ("cabinet", *ON_TOP)))
_COMPLETE = re.compile(r"^\s*(complete|explore|everything|all|document everything)\b", re.I)
_SMALL = {"bottle", "glass", "traffic_cone", "hydrant"}


def score_terms(c: CandidateInfo, ctx: RankContext, maxima: dict[str, float]) -> dict[str, float]:
    """The paper's normalised terms sem, vis, prom, dist, repeat (and diversity in complete mode)."""
    task = ctx.task
    in_scope = c.label in task.categories
    sem = 1.0 if in_scope else 0.0
    vis = c.support / maxima["support"] if maxima["support"] else 0.0
    prom = c.prominence / maxima["prom"] if maxima["prom"] else 0.0
    dist = c.distance_m / maxima["dist"] if maxima["dist"] else 0.0
    repeat = 1.0 if c.done else min(1.0, 0.5 * c.attempts + 0.5 * c.failures)
    terms = {"sem": sem, "vis": vis, "prom": prom, "dist": dist, "repeat": repeat}
    if task.mode == "complete":
        recent = ctx.completed_labels[-5:]
        terms["diversity"] = recent.count(c.label) / len(recent) if recent else 0.0
    return terms


def with_neighbours(side: str) -> tuple[str, ...]:
    """``side`` and the two sides next to it, in ``ANGLES`` order: the views a stuck orbit still expects."""
    i = ANGLES.index(side)
    return tuple(a for a in ANGLES if a in (side, ANGLES[(i + 1) % 4], ANGLES[(i - 1) % 4]))


class RulesBrain:
    """Rules for every hook; the default brain."""

    name = "rules"

    def __init__(self, weights: ScoreWeights | None = None, max_retries: int = 2) -> None:
        self.weights = weights or ScoreWeights()
        self.max_retries = max_retries

    def drain_calls(self) -> list:
        return []  # no model is called

    def prompt_templates(self) -> dict[str, tuple[str, str]]:
        return {}

    # task interpretation -------------------------------------------------------------------
    def interpret(self, query: str, known: tuple[str, ...]) -> Task:
        text = (query or "").strip()
        if not text or _COMPLETE.match(text):
            small = sorted(set(known) & _SMALL)
            notes = "dense scenes hide small objects; approach them closely" if small else ""
            return Task("complete", text, tuple(known), True, COMPLETE_GROUPS, notes)
        lower = text.lower()
        groups, cats = [], []
        for phrase, (name, anchor, members) in GROUPS.items():
            if phrase in lower and name not in [g[0] for g in groups]:
                groups.append((name, (anchor, *members)))
                cats += [anchor, *members]
        for word in re.findall(r"[a-z]+", lower):
            cats += SYNONYMS.get(word, ())
            for stem in (word, word[:-1], word[:-2]):  # a category named directly: "trucks", "buses"
                if stem in known:
                    cats.append(stem)
        cats = [c for c in dict.fromkeys(cats) if c in known]
        if not cats:
            return Task("target", text, (), False, (), f"no detectable category matches {text!r}")
        notes = "; ".join(f"{c} is small: needs close views" for c in cats if c in _SMALL)
        return Task("target", text, tuple(cats), bool(groups), tuple(groups), notes)

    # target selection ----------------------------------------------------------------------
    def rank(self, candidates: list[CandidateInfo], ctx: RankContext) -> list[Ranked]:
        if not candidates:
            return []
        maxima = {"support": max(c.support for c in candidates), "prom": max(c.prominence for c in candidates),
                  "dist": max(c.distance_m for c in candidates)}
        w = ctx.weights
        scored = []
        for c in candidates:
            terms = score_terms(c, ctx, maxima)
            score = (w.sem * terms["sem"] + w.vis * terms["vis"] + w.prom * terms["prom"] - w.dist * terms["dist"]
                     - w.repeat * terms["repeat"] - w.diversity * terms.get("diversity", 0.0))
            scored.append((score, c, terms))
        scored.sort(key=lambda s: (-s[0], s[1].id))
        out, chosen = [], False
        for score, c, terms in scored:
            skip = self._skip_reason(c, ctx)
            if skip is None and not chosen:
                chosen = True
                reason = (f"{c.label}: in scope, seen in {c.support} frames, {c.distance_m:.1f} m away"
                          + (", not yet documented" if not c.attempts else f", retry {c.attempts}"))
                out.append(Ranked(c.id, round(score, 4), tuple((k, round(v, 4)) for k, v in terms.items()), True,
                                  reason))
            else:
                out.append(Ranked(c.id, round(score, 4), tuple((k, round(v, 4)) for k, v in terms.items()), False,
                                  skip or "ranked lower"))
        return out

    def _skip_reason(self, c: CandidateInfo, ctx: RankContext) -> str | None:
        if c.done:
            return "already documented (a partial trace is finished by self-verification, not re-traced)"
        if c.label not in ctx.task.categories:
            return "outside the task scope"
        if c.failures >= self.max_retries + (1 if ctx.second_look else 0):
            return f"failed {c.failures} times; left to self-verification"
        if c.support <= 1 and c.confidence < 0.35 and not ctx.second_look:
            return "weak evidence: a single low-confidence detection"
        return None

    # capture policy ------------------------------------------------------------------------
    def capture_policy(self, label: str, reachable: dict[str, bool]) -> CapturePolicy:
        sides = tuple(a for a in ANGLES if reachable.get(a))
        if len(sides) == 4:
            return CapturePolicy(ANGLES, 4, "free-standing: all four sides reachable")
        blocked = [a for a in ANGLES if not reachable.get(a)]
        if not sides:
            return CapturePolicy((), 0, "no side reachable")
        if len(sides) == 1:
            # one side is not "wall-adjacent", it is an orbit that got stuck: the paper's policy
            # still wants two views, so the neighbouring sides stay expected for verification
            side = sides[0]
            expected = with_neighbours(side)
            return CapturePolicy(expected, 2, f"only {side} reached on the orbit: 2 views required, "
                                              f"{' or '.join(a for a in expected if a != side)} still to capture")
        return CapturePolicy(sides, 2, f"wall-adjacent: {', '.join(blocked)} not reachable, 2 views suffice")

    def when_blocked(self, label: str, captured: tuple[str, ...], missing: tuple[str, ...],
                     within_reach: tuple[str, ...], first_way: bool) -> OrbitDecision:
        # a side seen from up to 40° off its bearing is still that side (along a wall, the way a
        # tester photographs a shelf's end); the other way round may reach what stays out of
        # reach, or a side taken at an angle from its own bearing, so go back and try it while
        # this is the first way round
        rest = tuple(s for s in missing if s not in within_reach)
        parts = [f"blocked with {', '.join(missing)} missing"]
        if within_reach:
            parts.append(f"{', '.join(within_reach)} captured at an angle from here")
        if first_way:
            parts.append("trying the other way round" + (f" for {', '.join(rest)}" if rest else "")
                         + (f"; {', '.join(within_reach)} again at their own bearing" if within_reach else ""))
        elif rest:
            parts.append(f"{', '.join(rest)} not reached at their own bearing either way round")
        return OrbitDecision(within_reach, first_way, "; ".join(parts))

    # evidence recording --------------------------------------------------------------------
    def record(self, label: str, evidence: dict) -> str:
        parts = [f"{label} documented for observable-regression checks"]
        if evidence.get("support"):
            parts.append(f"detected in {evidence['support']} frames (best confidence {evidence.get('confidence', 0):.2f})")
        if evidence.get("group"):
            parts.append(f"part of the {evidence['group']}")
        if evidence.get("views"):
            parts.append(f"views {', '.join(evidence['views'])} captured")
        if evidence.get("missing"):
            parts.append(f"missing {', '.join(evidence['missing'])}")
        return "; ".join(parts)

    # self-verification ---------------------------------------------------------------------
    def verify_all(self, reviews: list[TraceReview]) -> list[VerifyDecision]:
        return [self.verify(r) for r in reviews]

    def verify(self, review: TraceReview) -> VerifyDecision:
        if review.failure == "budget_exhausted" or review.budget_left <= 0:
            return VerifyDecision(False, "", "budget exhausted")
        if not review.missing_angles and review.failure not in ("target_lost", "path_failure", "blocked",
                                                                "no_confirmation"):
            return VerifyDecision(False, "", "nothing missing")
        if not review.missing_angles and review.failure in ("path_failure", "blocked"):
            # the walk there found no way (kept bumping, or the map walled it off): in the six
            # scenes' YOLO runs 1 such retry in 56 reached its target (most are far false
            # estimates past the walkable ground, seen in a frame or two), each costing a long
            # walk; one seen about as often as the objects documented here is retried, the map
            # by now knowing more of the place
            if not review.well_seen:
                return VerifyDecision(False, "", f"{review.failure.replace('_', ' ')}: no way there was found; "
                                                 "not retried")
            return VerifyDecision(True, "front", f"{review.failure.replace('_', ' ')}, but seen in {review.support} "
                                                 f"frames (the completed traces' median {review.typical_support:g}): "
                                                 "approach again")
        if review.missing_angles:  # recovery visits every missing side, this one first
            side = review.missing_angles[0]
            return VerifyDecision(True, side, f"{side} view missing")
        return VerifyDecision(True, "front", f"{review.failure.replace('_', ' ')}: rescan and approach again")
