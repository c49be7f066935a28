"""Decisions: the hooks the paper gives the LLM, the rules brain, ablations. No I/O here."""

from .ablation import ABLATIONS, BrainWrapper, ablate
from .protocol import HOOKS, Brain
from .rules import RulesBrain
from .types import (CandidateInfo, CapturePolicy, OrbitDecision, RankContext, Ranked, ScoreWeights, Task,
                    TraceReview, VerifyDecision)

__all__ = ["ABLATIONS", "Brain", "BrainWrapper", "CandidateInfo", "CapturePolicy", "HOOKS", "OrbitDecision", "RankContext", "Ranked",
           "RulesBrain", "ScoreWeights", "Task", "TraceReview", "VerifyDecision", "ablate", "BRAINS", "make_brain"]

BRAINS = {"rules": RulesBrain}


def make_brain(name: str = "rules", **kwargs) -> Brain:
    if name not in BRAINS:
        from ..errors import ExploreAIError

        raise ExploreAIError(f"unknown brain {name!r}; brains: {', '.join(BRAINS)}")
    return BRAINS[name](**kwargs)
