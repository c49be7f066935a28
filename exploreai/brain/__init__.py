"""Decisions: the hooks the paper gives the LLM, the rules brain, the LLM brain, ablations.

The only I/O is the LLM brain's model client (``client.py``); litellm and pydantic are imported
when an LLM brain is built, never by ``import exploreai``."""

from .ablation import ABLATIONS, BrainWrapper, ablate
from .protocol import HOOKS, Brain
from .rules import RulesBrain
from .types import (CandidateInfo, CapturePolicy, OrbitDecision, RankContext, Ranked, ScoreWeights, Task,
                    TraceReview, VerifyDecision)

__all__ = ["ABLATIONS", "Brain", "BrainWrapper", "CandidateInfo", "CapturePolicy", "HOOKS", "OrbitDecision", "RankContext", "Ranked",
           "RulesBrain", "ScoreWeights", "Task", "TraceReview", "VerifyDecision", "ablate", "BRAINS", "make_brain"]

#: the brains ``make_brain`` builds, by name (``llm:`` and ``replay:`` take an argument after the colon)
BRAINS = ("rules", "llm:MODEL", "replay:RUN_DIR")


def make_brain(name: str = "rules", *, api_base: str | None = None, ask: str = "plan", responder=None,
               **kwargs) -> Brain:
    """A brain by name: ``rules``; ``llm:MODEL`` (any litellm model string, e.g. ``gpt-5-mini``,
    ``claude-haiku-4-5``, ``gemini/gemini-2.5-flash``, or ``openai/NAME`` with ``api_base`` for a
    local OpenAI-compatible server; ``responder`` scripts its replies offline); ``replay:RUN_DIR``
    (a recorded run's decisions, no network)."""
    from ..errors import ExploreAIError

    kind, _, arg = name.partition(":")
    if kind == "rules" and not arg:
        return RulesBrain(**kwargs)
    if kind == "llm" and arg.strip():
        from .client import LiteLLMClient
        from .llm import LLMBrain

        return LLMBrain(LiteLLMClient(arg.strip(), api_base=api_base, responder=responder), ask=ask, **kwargs)
    if kind == "replay" and arg.strip():
        from .replay import replay_brain

        return replay_brain(arg.strip())
    raise ExploreAIError(f"brain {name!r}: choose {', '.join(BRAINS[:-1])} (a litellm model string) or {BRAINS[-1]}")
