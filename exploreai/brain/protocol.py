"""The decisions the paper gives the LLM, one method each. A brain's only I/O is its model client's."""

from __future__ import annotations

from typing import Protocol, runtime_checkable

from .types import CandidateInfo, CapturePolicy, OrbitDecision, RankContext, Ranked, Task, TraceReview, VerifyDecision

__all__ = ["Brain", "HOOKS"]

HOOKS = ("planning", "multiview", "recording", "verification")  # the ablatable hooks (plus task interpretation)


@runtime_checkable
class Brain(Protocol):
    name: str

    def interpret(self, query: str, known: tuple[str, ...]) -> Task:
        """Task interpretation: mode, categories in scope, grouping policy, risk notes."""
        ...

    def rank(self, candidates: list[CandidateInfo], ctx: RankContext) -> list[Ranked]:
        """Target selection: candidates best first, the chosen one ``selected``, skips with reasons."""
        ...

    def capture_policy(self, label: str, reachable: dict[str, bool]) -> CapturePolicy:
        """Which views count as sufficient evidence, given which orbit sides could be reached."""
        ...

    def when_blocked(self, label: str, captured: tuple[str, ...], missing: tuple[str, ...],
                     within_reach: tuple[str, ...], first_way: bool) -> OrbitDecision:
        """Capture policy mid-orbit, where the way round is blocked: which of the missing sides
        ``within_reach`` (within 40° of where the orbit stopped) to capture from here at an angle,
        and, on the ``first_way`` round, whether to go back and try the other way round."""
        ...

    def record(self, label: str, evidence: dict) -> str:
        """The evidence rationale written into the EKB for a trace."""
        ...

    def verify(self, review: TraceReview) -> VerifyDecision:
        """Self-verification: retry an incomplete trace (from which side) or give up."""
        ...

    def verify_all(self, reviews: list[TraceReview]) -> list[VerifyDecision]:
        """Self-verification of every incomplete trace at once (the EKB reviewed before it is
        saved), one decision per review, in order."""
        ...

    def drain_calls(self) -> list:
        """The model calls (:class:`~exploreai.ekb.ModelCall`) made since the last drain; the
        engine writes them into the EKB and links them to the traces they decided. A brain that
        calls no model returns none."""
        ...

    def prompt_templates(self) -> dict[str, tuple[str, str]]:
        """The prompt templates the brain uses, hook -> (version, text), written into the run's EKB."""
        ...
