"""Replaying a run's decisions from its recorded model calls, with no network.

:func:`replay_brain` reads a run folder's ModelCalls into a cassette keyed by hook and the inputs'
digest and returns an :class:`~exploreai.brain.llm.LLMBrain` with the recorded settings whose
client answers from the cassette: each try gets the reply (or the failure) recorded for the
same hook and messages, in order. A call whose inputs are not in the recording is not guessed:
it fails as ``replay_mismatch`` with what differed (the hook, the first differing line against
the call recorded at that place), the rules brain decides it, and the run reports it.
"""

from __future__ import annotations

import json
from collections import defaultdict, deque
from dataclasses import dataclass
from pathlib import Path

from ..errors import ModelCallError, RunFolderError
from .client import Completion
from .prompts import digest, render

__all__ = ["Recorded", "ReplayClient", "read_calls", "replay_brain"]


@dataclass(frozen=True)
class Recorded:
    id: str
    hook: str
    model: str
    prompt: str
    response: str
    tokens_in: int
    tokens_out: int
    latency_s: float
    cost_usd: float
    digest: str
    outcome: str
    error: str


_CALLS = """PREFIX ekb: <urn:exploreai:ekb:>
SELECT ?id ?hook ?model ?prompt ?response ?tin ?tout ?lat ?cost ?digest ?outcome ?error WHERE {
  ?c a ekb:ModelCall ; ekb:hook ?hook ; ekb:model ?model ; ekb:prompt ?prompt ; ekb:response ?response ;
     ekb:tokensIn ?tin ; ekb:tokensOut ?tout ; ekb:latencySeconds ?lat ; ekb:costUsd ?cost ;
     ekb:inputDigest ?digest ; ekb:outcome ?outcome .
  OPTIONAL { ?c ekb:hasFailure ?f . OPTIONAL { ?f ekb:detail ?error } }
  BIND(STRAFTER(STR(?c), "/call/") AS ?id)
}"""


def read_calls(run_dir: str | Path) -> tuple[list[Recorded], dict]:
    """A run folder's model calls in the order they were made, and the run's brain settings."""
    from ..ekb.artifact import load

    ekb = load(run_dir)
    rows = ekb.query(_CALLS).to_dict("records")
    calls = sorted((Recorded(str(r["id"]), str(r["hook"]), str(r["model"]), str(r["prompt"]), str(r["response"]),
                             int(r["tin"]), int(r["tout"]), float(r["lat"]), float(r["cost"]), str(r["digest"]),
                             str(r["outcome"]), r["error"] if isinstance(r.get("error"), str) else "")
                    for r in rows), key=lambda c: c.id)
    try:
        settings = json.loads(ekb.run.get("configJson") or "{}").get("brain", {})
    except json.JSONDecodeError:
        settings = {}
    if not calls or not settings.get("model"):
        raise RunFolderError(str(run_dir), "no model calls recorded: only a run made with an llm brain replays")
    return calls, settings


class ReplayClient:
    replaying = True

    def __init__(self, calls: list[Recorded], source: str = "") -> None:
        self.source = source
        self.model = calls[0].model if calls else ""
        self._queue: dict[tuple[str, str], deque[Recorded]] = defaultdict(deque)
        self._order: dict[str, list[Recorded]] = defaultdict(list)
        for c in calls:
            self._queue[(c.hook, c.digest)].append(c)
            self._order[c.hook].append(c)
        self._seen: dict[str, int] = defaultdict(int)

    def __repr__(self) -> str:
        return f"ReplayClient({self.source!r})"

    def call(self, hook: str, messages: list[dict], schema: dict) -> Completion:
        at = self._seen[hook]
        self._seen[hook] += 1
        queue = self._queue.get((hook, digest(hook, messages)))
        if not queue:
            raise ModelCallError("replay_mismatch", self._difference(hook, at, render(messages)))
        rec = queue.popleft()
        if rec.outcome != "accepted" and not rec.response:  # the transport failed: fail the same way
            raise ModelCallError(rec.outcome, rec.error)
        return Completion(rec.response, rec.tokens_in, rec.tokens_out, rec.latency_s, rec.cost_usd)

    def _difference(self, hook: str, at: int, prompt: str) -> str:
        recorded = self._order[hook]
        if at >= len(recorded):
            return f"{hook} call {at + 1}: the recording has only {len(recorded)} {hook} calls"
        old = recorded[at].prompt.splitlines()
        new = prompt.splitlines()
        for i, (a, b) in enumerate(zip(old, new)):
            if a != b:
                j = next((k for k, (x, y) in enumerate(zip(a, b)) if x != y), min(len(a), len(b)))
                return (f"{hook} call {at + 1} (recorded {recorded[at].id}), line {i + 1}: recorded "
                        f"...{a[max(0, j - 40):j + 60]!r} now ...{b[max(0, j - 40):j + 60]!r}")
        return f"{hook} call {at + 1} (recorded {recorded[at].id}): {len(old)} lines recorded, {len(new)} now"


def replay_brain(run_dir: str | Path):
    """The LLM brain of a recorded run, answering from its recording."""
    from .llm import LLMBrain

    calls, settings = read_calls(run_dir)
    client = ReplayClient(calls, str(run_dir))
    client.model = settings["model"]
    brain = LLMBrain(client, ask=settings.get("ask", "choices"), top_k=settings.get("top_k", 6),
                     tour_k=settings.get("tour_k", 8), max_attempts=settings.get("max_attempts", 3))
    brain.replay_of = str(run_dir)
    return brain
