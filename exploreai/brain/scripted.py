"""A scripted model for offline runs: it reads each prompt's DATA and answers as the rules brain
would, in the JSON a model sends (reasons included, so replies are sized like a real model's).

Given to :class:`~exploreai.brain.client.LiteLLMClient` as its ``responder``, every call still
goes through litellm (``mock_response``): the request is built, the reply parsed, the tokens
counted with the model's tokenizer, the cost priced from the offline map. With it the LLM brain
must decide as the rules brain does; tests and ``benchmarks/llm_cost.py`` rely on that.
"""

from __future__ import annotations

import json

from .prompts import data_of
from .rules import RulesBrain
from .types import TraceReview

__all__ = ["rules_answer", "RulesResponder"]


def rules_answer(hook: str, data: dict, rules: RulesBrain | None = None) -> dict:
    """The answer the rules brain gives to one call's DATA."""
    rules = rules or RulesBrain()
    if hook == "task":
        t = rules.interpret(data["request"], tuple(data["labels"]))
        if t.mode == "complete":
            return {"mode": "complete", "notes": t.risk_notes}
        return {"mode": "target", "categories": list(t.categories),
                "groups": [[name, *cats] for name, cats in t.groups], "notes": t.risk_notes}
    if hook == "rank":
        cols = data["cols"]
        rows = [dict(zip(cols, r)) for r in data["rows"]]
        best = max(rows, key=lambda r: r["score"])  # the rows come in the rules' order: ties keep it
        why = (f"{best['label']}: in scope, seen in {best['frames']} frames, {best['dist_m']:.1f} m away"
               + (", not yet documented" if not best["tries"] else f", retry {best['tries']}"))
        return {"pick": best["id"], "why": why}
    if hook == "capture":
        p = rules.capture_policy(data["label"], {a: True for a in data["reachable"]})
        return {"views": list(p.angles), "need": p.required, "why": p.reason}
    if hook == "blocked":
        d = rules.when_blocked(data["label"], tuple(data["captured"]), tuple(data["missing"]),
                               tuple(data["within_reach"]), data["first_way"])
        return {"at_angle": list(d.at_angle), "other_way": d.other_way, "why": d.reason}
    if hook == "record":
        evidence = {k: v for k, v in data.items() if k != "label"}
        return {"rationale": rules.record(data["label"], evidence)}
    if hook == "verify":
        out = []
        for row in data["rows"]:
            r = dict(zip(data["cols"], row))
            d = rules.verify(TraceReview(r["trace"], r["label"], r["status"], tuple(r["missing"] or ()),
                                         r["failure"], data["budget_left"], r.get("seen", 0),
                                         data.get("typical_seen", 0.0)))
            out.append({"trace": r["trace"], "retry": d.retry, "side": d.side, "why": d.reason})
        return {"decisions": out}
    if hook == "tour":  # ask="plan": the rows in the rules' order
        cols = data["cols"]
        rows = sorted((dict(zip(cols, r)) for r in data["rows"]), key=lambda r: -r["score"])  # stable: ties keep
        return {"order": [r["n"] for r in rows], "why": f"{rows[0]['label']} first: the best rules score"}
    if hook == "policy":
        return {"free": 4, "wall": 2, "at_angle": True, "other_way": True, "labels": {},
                "why": "four views free-standing, two against walls"}
    if hook == "review":
        retry: dict[str, list[int]] = {}
        for n, label, missing, failure in data["rows"]:
            d = rules.verify(TraceReview(str(n), label, "", tuple(s for s in missing.split(",") if s),
                                         failure or "missing_view", data["budget_left"]))
            if d.retry:
                retry.setdefault(d.side, []).append(n)
        return {"retry": retry, "why": "retry the missing sides while budget lasts"}
    raise KeyError(hook)


class RulesResponder:
    """``(hook, messages) -> reply``: the rules brain's answer as a model's JSON reply. ``script``
    may override single calls: ``{(hook, n): reply}`` for the n-th call of ``hook`` (1-based), a
    reply being a string (sent as is) or an exception instance (raised by litellm)."""

    def __init__(self, script: dict | None = None) -> None:
        self.script = dict(script or {})
        self.counts: dict[str, int] = {}
        self.rules = RulesBrain()

    def __call__(self, hook: str, messages: list[dict]):
        n = self.counts[hook] = self.counts.get(hook, 0) + 1
        if (hook, n) in self.script:
            return self.script[(hook, n)]
        return json.dumps(rules_answer(hook, data_of(messages), self.rules))
