"""Switching one hook off, falling back to what the paper's RQ2 ablates: one small wrapper per hook.

``ablate(brain, "planning")`` wraps ``brain`` in :class:`WithoutPlanning`; every other decision
is still the wrapped brain's. The wrappers are chosen from :data:`ABLATIONS` by hook name.
"""

from __future__ import annotations

from ..errors import ExploreAIError
from ..sides import ANGLES
from .protocol import HOOKS, Brain
from .types import CandidateInfo, CapturePolicy, OrbitDecision, RankContext, Ranked, Task, TraceReview, VerifyDecision

__all__ = ["BrainWrapper", "WithoutPlanning", "WithoutMultiview", "WithoutRecording", "WithoutVerification",
           "ABLATIONS", "ablate"]


class BrainWrapper:
    """Forwards every hook to the wrapped brain; a subclass overrides the hook it replaces."""

    hook = ""  # the hook this wrapper switches off

    def __init__(self, brain: Brain) -> None:
        self.brain = brain
        self.name = f"{brain.name}-without-{self.hook}"

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.brain!r})"

    def interpret(self, query: str, known: tuple[str, ...]) -> Task:
        return self.brain.interpret(query, known)

    def rank(self, candidates: list[CandidateInfo], ctx: RankContext) -> list[Ranked]:
        return self.brain.rank(candidates, ctx)

    def capture_policy(self, label: str, reachable: dict[str, bool]) -> CapturePolicy:
        return self.brain.capture_policy(label, reachable)

    def when_blocked(self, label: str, captured: tuple[str, ...], missing: tuple[str, ...],
                     within_reach: tuple[str, ...], first_way: bool) -> OrbitDecision:
        return self.brain.when_blocked(label, captured, missing, within_reach, first_way)

    def record(self, label: str, evidence: dict) -> str:
        return self.brain.record(label, evidence)

    def verify(self, review: TraceReview) -> VerifyDecision:
        return self.brain.verify(review)

    def verify_all(self, reviews: list[TraceReview]) -> list[VerifyDecision]:
        return self.brain.verify_all(reviews)

    def drain_calls(self) -> list:
        return self.brain.drain_calls()

    def prompt_templates(self) -> dict[str, tuple[str, str]]:
        return self.brain.prompt_templates()

    def __getattr__(self, name: str):  # the wrapped brain's model, settings, counters
        if name == "brain":
            raise AttributeError(name)
        return getattr(self.brain, name)


class WithoutPlanning(BrainWrapper):
    """The nearest high-confidence detection first: no semantics, no repeat or diversity reasoning."""

    hook = "planning"

    def rank(self, candidates: list[CandidateInfo], ctx: RankContext) -> list[Ranked]:
        order = sorted(candidates, key=lambda c: (c.done, c.confidence < 0.5, c.distance_m, c.id))
        out = []
        for i, c in enumerate(order):
            chosen = i == 0 and not c.done
            out.append(Ranked(c.id, -c.distance_m, (("dist", c.distance_m),), chosen,
                              "nearest high-confidence detection" if chosen else "farther"))
        return out


class WithoutMultiview(BrainWrapper):
    """The paper's fallback capture policy: a fixed 4-view orbit one way round, its views at the
    four fixed bearings, with no reachability reasoning."""

    hook = "multiview"

    def capture_policy(self, label: str, reachable: dict[str, bool]) -> CapturePolicy:
        return CapturePolicy(ANGLES, 4, "fixed four-view orbit (no reachability reasoning)")

    def when_blocked(self, label: str, captured: tuple[str, ...], missing: tuple[str, ...],
                     within_reach: tuple[str, ...], first_way: bool) -> OrbitDecision:
        return OrbitDecision((), False, "fixed four-view orbit: blocked, no reachability reasoning")


class WithoutRecording(BrainWrapper):
    """No evidence rationale is written."""

    hook = "recording"

    def record(self, label: str, evidence: dict) -> str:
        return ""


class WithoutVerification(BrainWrapper):
    """No trace is retried before the EKB is saved."""

    hook = "verification"

    def verify(self, review: TraceReview) -> VerifyDecision:
        return VerifyDecision(False, "", "self-verification switched off")

    def verify_all(self, reviews: list[TraceReview]) -> list[VerifyDecision]:
        return [self.verify(r) for r in reviews]


ABLATIONS: dict[str, type[BrainWrapper]] = {w.hook: w for w in (WithoutPlanning, WithoutMultiview,
                                                                  WithoutRecording, WithoutVerification)}


def ablate(brain: Brain, hook: str | None) -> Brain:
    """``brain`` with ``hook`` switched off (``brain`` itself for None)."""
    if hook is None:
        return brain
    if hook not in ABLATIONS:
        raise ExploreAIError(f"unknown hook {hook!r}; hooks: {', '.join(HOOKS)}")
    return ABLATIONS[hook](brain)
