"""Switching one hook off, falling back to what the paper's RQ2 ablates. Each is a wrapper."""

from __future__ import annotations

from ..errors import ExploreAIError
from .protocol import HOOKS, Brain
from .types import CandidateInfo, CapturePolicy, OrbitDecision, RankContext, Ranked, Task, TraceReview, VerifyDecision

__all__ = ["Ablated", "ablate"]

ANGLES = ("front", "left", "back", "right")


class Ablated:
    """A brain with one hook replaced by its no-LLM fallback (``planning``, ``multiview``, ...)."""

    def __init__(self, brain: Brain, hook: str) -> None:
        if hook not in HOOKS:
            raise ExploreAIError(f"unknown hook {hook!r}; hooks: {', '.join(HOOKS)}")
        self.brain, self.hook = brain, hook
        self.name = f"{brain.name}-without-{hook}"

    def __repr__(self) -> str:
        return f"Ablated({self.brain!r}, {self.hook!r})"

    def interpret(self, query: str, known: tuple[str, ...]) -> Task:
        return self.brain.interpret(query, known)

    def rank(self, candidates: list[CandidateInfo], ctx: RankContext) -> list[Ranked]:
        if self.hook != "planning":
            return self.brain.rank(candidates, ctx)
        # nearest high-confidence detection first, no semantics, no repeat or diversity reasoning
        order = sorted(candidates, key=lambda c: (c.done, c.confidence < 0.5, c.distance_m, c.id))
        out = []
        for i, c in enumerate(order):
            chosen = i == 0 and not c.done
            out.append(Ranked(c.id, -c.distance_m, (("dist", c.distance_m),), chosen,
                              "nearest high-confidence detection" if chosen else "farther"))
        return out

    def capture_policy(self, label: str, reachable: dict[str, bool]) -> CapturePolicy:
        if self.hook != "multiview":
            return self.brain.capture_policy(label, reachable)
        return CapturePolicy(ANGLES, 4, "fixed four-view orbit (no reachability reasoning)")

    def when_blocked(self, label: str, captured: tuple[str, ...], missing: tuple[str, ...],
                     within_reach: tuple[str, ...], first_way: bool) -> OrbitDecision:
        if self.hook != "multiview":
            return self.brain.when_blocked(label, captured, missing, within_reach, first_way)
        # the paper's fallback: a fixed orbit one way round, its views at the four fixed bearings
        return OrbitDecision((), False, "fixed four-view orbit: blocked, no reachability reasoning")

    def record(self, label: str, evidence: dict) -> str:
        return "" if self.hook == "recording" else self.brain.record(label, evidence)

    def verify(self, review: TraceReview) -> VerifyDecision:
        if self.hook == "verification":
            return VerifyDecision(False, "", "self-verification switched off")
        return self.brain.verify(review)


def ablate(brain: Brain, hook: str | None) -> Brain:
    return brain if hook is None else Ablated(brain, hook)
