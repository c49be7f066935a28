"""The LLM brain: every hook of :class:`~exploreai.brain.Brain` answered by a model through a
:class:`~exploreai.brain.client.ModelClient` (litellm, or a replay of a recorded run).

A planner, not a controller: one ranking call per rescan over a compact table of the eligible
candidates (the rules brain's top ``top_k``, with their rules scores); a capture-policy call per
trace; a blocked-orbit call; an evidence record; a verification call over the incomplete traces (a table, ``VERIFY_ROWS`` a
call); never a call per frame. ``ask="choices"`` calls the model only where its answer changes
what the tester does: two or more eligible candidates; one to three sides reachable; a blocked
orbit with a side within reach or the other way still to try; an incomplete trace with views
missing, unless the budget already decides. Evidence rationales change no
action, so under ``choices`` the rules template writes them; ``ask="all"`` calls the model at
every hook, as the paper's tester does. ``ask="plan"`` (the default) asks where ``choices`` does, but
for decisions the run reuses: a *tour* (the eligible candidates, the rules' top ``tour_k``, put in
order once and followed over the rescans until none of it is left eligible), one capture *policy*
for the run (views needed free-standing and against a wall, what a blocked orbit does, exceptions
by category; applied by the engine to every trace), and a *review* of the incomplete traces by
row number (only those to retry are named).

Each try is a :class:`~exploreai.ekb.ModelCall` (hook, prompt, reply, tokens, latency, cost,
outcome). A reply that is not JSON, of the wrong shape, naming an id that is not a candidate or a
label the detector lacks, a refusal, a timeout, a rate limit, a provider error: tried again (up to
``max_attempts``, with exponential backoff for the transport's failures), then the rules brain
decides that call and the last try is marked ``fallback``. A run never dies of a model error.
"""

from __future__ import annotations

import time
from dataclasses import replace

from ..ekb.records import ModelCall
from ..errors import ModelCallError
from ..sides import ANGLES
from .answers import TRANSPORT_KINDS, json_schema, parse
from .client import ModelClient, redact
from .prompts import TEMPLATES, digest, messages, render, retry_note
from .rules import COMPLETE_GROUPS, RulesBrain, with_neighbours
from .types import (CandidateInfo, CapturePolicy, OrbitDecision, RankContext, Ranked, Task, TraceReview,
                    VerifyDecision)

__all__ = ["LLMBrain", "ASK", "MODE_HOOKS", "VERIFY_ROWS", "REVIEW_ROWS"]

ASK = ("plan", "choices", "all")
#: the templates each mode can use
MODE_HOOKS = {"plan": ("task", "tour", "policy", "review"), "choices": ("task", "rank", "capture", "blocked", "verify"),
              "all": ("task", "rank", "capture", "blocked", "record", "verify")}
_COLS = ("id", "label", "dist_m", "frames", "tries", "fails", "score")
_TOUR_COLS = ("n", "label", "dist_m", "frames", "score")
_VERIFY_COLS = ("trace", "label", "status", "missing", "failure", "seen")  # seen: frames its target was detected in
VERIFY_ROWS = 30  # incomplete traces per verification call
REVIEW_ROWS = 60  # ask="plan": per review call (its rows are shorter)


class LLMBrain:
    def __init__(self, client: ModelClient, *, ask: str = "plan", top_k: int = 4, tour_k: int = 8,
                 max_attempts: int = 3, backoff_s: float = 1.0, sleep=time.sleep, rules: RulesBrain | None = None) -> None:
        if ask not in ASK:
            raise ValueError(f"ask={ask!r}: choose one of {', '.join(ASK)}")
        self.client, self.ask, self.top_k, self.tour_k = client, ask, top_k, tour_k
        self.max_attempts, self.backoff_s, self.sleep = max_attempts, backoff_s, sleep
        self.rules = rules or RulesBrain()
        self.model = client.model
        self.name = f"llm:{client.model}"
        self._calls: list[ModelCall] = []
        self._n = 0
        self.decisions = 0  # decisions the model was asked for
        self.fallbacks = 0  # of them, decided by the rules brain after the model's tries failed
        self.mismatches: list[str] = []  # replay: calls whose inputs differed from the recording
        self.replay_of = ""  # replay: the run folder the answers come from
        self._known: tuple[str, ...] = ()  # the detector's labels (from task interpretation)
        self._scope: tuple[str, ...] = ()  # the task's categories
        self._tour: list[tuple[str, int]] = []  # ask="plan": the stops still to inspect, in the model's order,
        # each with the candidate's attempts when the tour was planned (an attempt since: the stop is done)
        self._tour_call, self._tour_len, self._tour_why = "", 0, ""  # ask="plan": the call that planned it
        self._policy = None  # ask="plan": the run's capture policy, once asked

    def __repr__(self) -> str:
        return f"LLMBrain({self.client!r}, ask={self.ask!r})"

    @property
    def settings(self) -> dict:
        """What decides which calls are made (a replay must use the same)."""
        rows = {"tour_k": self.tour_k} if self.ask == "plan" else {"top_k": self.top_k}
        out = {"model": self.model, "ask": self.ask, **rows, "max_attempts": self.max_attempts}
        return out | ({"replay_of": self.replay_of} if self.replay_of else {})

    # ------------------------------------------------------------------ the run's side
    def drain_calls(self) -> list[ModelCall]:
        """The calls made since the last drain (the engine writes them into the EKB)."""
        out, self._calls = self._calls, []
        return out

    def prompt_templates(self) -> dict[str, tuple[str, str]]:
        return {h: (TEMPLATES[h].version, TEMPLATES[h].text()) for h in MODE_HOOKS[self.ask]}

    # ------------------------------------------------------------------ one decision
    def _ask(self, hook: str, data: dict, decide, fallback):
        """``decide(answer)`` on the model's validated answer, else ``fallback()``."""
        self.decisions += 1
        msgs = messages(hook, data)
        schema = json_schema(hook)
        for attempt in range(1, self.max_attempts + 1):
            key = digest(hook, msgs)
            try:
                done = self.client.call(hook, msgs, schema)
            except ModelCallError as exc:
                self._record(hook, msgs, key, attempt, "", None, exc)
                if exc.kind == "replay_mismatch":
                    self.mismatches.append(exc.detail)
                    break
                if exc.kind in TRANSPORT_KINDS and attempt < self.max_attempts and not self.client.replaying:
                    self.sleep(self.backoff_s * 2 ** (attempt - 1))
                continue
            try:
                value = decide(parse(hook, done.text))
            except ModelCallError as exc:
                self._record(hook, msgs, key, attempt, done.text, done, exc)
                msgs = msgs + [{"role": "assistant", "content": done.text[:400]}, retry_note(exc.kind, exc.detail)]
                continue
            self._record(hook, msgs, key, attempt, done.text, done, None)
            return value
        self.fallbacks += 1
        self._calls[-1] = replace(self._calls[-1], fallback=True)
        return fallback()

    def _record(self, hook, msgs, key, attempt, text, done, exc: ModelCallError | None) -> None:
        self._n += 1
        self._calls.append(ModelCall(
            f"m{self._n:04d}", hook, self.model, redact(render(msgs)), redact(text),
            done.tokens_in if done else 0, done.tokens_out if done else 0, round(done.latency_s, 4) if done else 0.0,
            done.cost_usd if done else 0.0, attempt, key, TEMPLATES[hook].name,
            "accepted" if exc is None else exc.kind, "" if exc is None else redact(exc.detail)))

    # ------------------------------------------------------------------ task interpretation
    def interpret(self, query: str, known: tuple[str, ...]) -> Task:
        text = (query or "").strip()
        self._known = tuple(known)
        self._tour, self._tour_call, self._policy = [], "", None  # a new run plans afresh

        def decide(a) -> Task:
            if a.mode == "complete":
                groups = _groups(a.groups, known) if a.groups is not None else COMPLETE_GROUPS
                return Task("complete", text, tuple(known), True, groups, a.notes)
            cats = tuple(dict.fromkeys(a.categories))
            bad = [c for c in cats if c not in known]
            if bad:
                raise ModelCallError("unknown_category", f"categories {bad} are not labels the detector knows")
            groups = _groups(a.groups or [], known)
            return Task("target", text, cats, bool(groups), groups, a.notes)

        task = self._ask("task", {"request": text, "labels": list(known)}, decide,
                         lambda: self.rules.interpret(query, known))
        self._scope = task.categories
        return task

    # ------------------------------------------------------------------ target selection
    def rank(self, candidates: list[CandidateInfo], ctx: RankContext) -> list[Ranked]:
        ranked = self.rules.rank(candidates, ctx)
        if self.ask == "plan":
            return self._follow_tour(ranked, candidates, ctx)
        eligible = [r for r in ranked if r.selected or r.reason == "ranked lower"][: self.top_k]
        if len(eligible) < (1 if self.ask == "all" else 2):
            return ranked
        info = {c.id: c for c in candidates}
        rows = [[r.candidate, info[r.candidate].label, round(info[r.candidate].distance_m, 1), info[r.candidate].support,
                 info[r.candidate].attempts, info[r.candidate].failures, round(r.score, 3)] for r in eligible]
        task = ctx.task
        data = {"cols": list(_COLS), "rows": rows}
        if task.mode != "complete":
            data = {"request": task.query, "scope": list(task.categories), **data}
        ids = {r.candidate for r in eligible}

        def decide(a) -> list[Ranked]:
            if a.pick is not None and a.pick not in ids:
                raise ModelCallError("unknown_id", f"pick {a.pick!r} is not one of the rows' ids")
            out = []
            for r in ranked:
                if r.candidate == a.pick:
                    out.append(replace(r, selected=True, reason=a.why.strip()[:200] or r.reason))
                elif r.selected:
                    out.append(replace(r, selected=False, reason="ranked lower"))
                else:
                    out.append(r)
            return out

        return self._ask("rank", data, decide, lambda: ranked)

    def _follow_tour(self, ranked: list[Ranked], candidates: list[CandidateInfo], ctx: RankContext) -> list[Ranked]:
        """The next stop of the model's tour still among the rules' top ``tour_k`` eligible (a stop
        that has become far, or lost support, from where the tester now stands is dropped) and not
        attempted since; a new tour when none is left. (A pick the engine does not follow up, a
        scouting rescan's, stays.)"""
        eligible = [r for r in ranked if r.selected or r.reason == "ranked lower"]
        info = {c.id: c for c in candidates}
        ok = {r.candidate for r in eligible[: self.tour_k]}
        self._tour = [(c, n) for c, n in self._tour if c in ok and info[c].attempts <= n]
        if not self._tour:
            if len(eligible) < 2 or ctx.scouting:  # no choice, or the choice would not be followed
                return ranked
            rows_of = eligible[: self.tour_k]
            rows = [[n, info[r.candidate].label, round(info[r.candidate].distance_m, 1), info[r.candidate].support,
                     round(r.score, 3)] for n, r in enumerate(rows_of, 1)]  # by row number: shorter than ids
            data = {"cols": list(_TOUR_COLS), "rows": rows}
            if ctx.task.mode != "complete":
                data = {"request": ctx.task.query, "scope": list(ctx.task.categories), **data}

            def decide(a) -> tuple[list[str], str]:
                bad = [n for n in a.order if not 1 <= n <= len(rows_of)]
                if bad:
                    raise ModelCallError("unknown_id", f"order: rows {bad[:3]} are not rows 1-{len(rows_of)}")
                return [rows_of[n - 1].candidate for n in dict.fromkeys(a.order)], a.why.strip()[:200]

            got = self._ask("tour", data, decide, lambda: None)
            if got is None:  # the model failed: the rules decide this pick, the next rescan asks again
                return ranked
            order, self._tour_why = got
            self._tour_call, self._tour_len = self._calls[-1].id, len(order)
            self._tour = [(c, info[c].attempts) for c in order]
            if not self._tour:  # nothing worth inspecting now, the model says
                return [replace(r, selected=False, reason="the model's tour: none worth inspecting now")
                        if r.selected else r for r in ranked]
        pick = self._tour[0][0]
        k = self._tour_len - len(self._tour) + 1
        why = f"the model's tour ({self._tour_call}), stop {k} of {self._tour_len}" + \
            (f": {self._tour_why}" if k == 1 and self._tour_why else "")
        return [replace(r, selected=True, reason=why) if r.candidate == pick else
                replace(r, selected=False, reason="ranked lower") if r.selected else r for r in ranked]

    # ------------------------------------------------------------------ capture policy
    def capture_policy(self, label: str, reachable: dict[str, bool]) -> CapturePolicy:
        reached = [a for a in ANGLES if reachable.get(a)]
        if self.ask == "plan":
            return self._apply_policy(label, reached)
        if self.ask != "all" and len(reached) in (0, 4):
            return self.rules.capture_policy(label, reachable)

        def decide(a) -> CapturePolicy:
            views = tuple(s for s in ANGLES if s in a.views)
            if reached and not views:
                raise ModelCallError("schema", "views: empty although sides were reached")
            if a.need > len(views):
                raise ModelCallError("schema", f"need: {a.need} views required but only {len(views)} chosen")
            return CapturePolicy(views, a.need, a.why.strip()[:200] or "the model's capture policy")

        return self._ask("capture", {"label": label, "reachable": reached}, decide,
                         lambda: self.rules.capture_policy(label, reachable))

    def when_blocked(self, label: str, captured: tuple[str, ...], missing: tuple[str, ...],
                     within_reach: tuple[str, ...], first_way: bool) -> OrbitDecision:
        rules = lambda: self.rules.when_blocked(label, captured, missing, within_reach, first_way)  # noqa: E731
        if self.ask == "plan":
            p = self._run_policy()
            if p is None:
                return rules()
            at = within_reach if p["at_angle"] else ()
            other = first_way and p["other_way"]
            return OrbitDecision(at, other, f"blocked with {', '.join(missing)} missing; the model's policy: "
                                            + (f"{', '.join(at)} at an angle" if at else "nothing at an angle")
                                            + ("; the other way round" if other else ""))
        if self.ask != "all" and not within_reach and not first_way:
            return rules()

        def decide(a) -> OrbitDecision:
            bad = [s for s in a.at_angle if s not in within_reach]
            if bad:
                raise ModelCallError("schema", f"at_angle: {bad} are not within reach ({list(within_reach)})")
            if a.other_way and not first_way:
                raise ModelCallError("schema", "other_way: the other way round was already tried")
            at = tuple(s for s in within_reach if s in a.at_angle)
            return OrbitDecision(at, a.other_way, a.why.strip()[:200] or "the model's decision")

        data = {"label": label, "captured": list(captured), "missing": list(missing),
                "within_reach": list(within_reach), "first_way": first_way}
        return self._ask("blocked", data, decide, rules)

    def _run_policy(self) -> dict | None:
        """The run's capture policy, asked once (None: the model failed, the rules decide)."""
        if self._policy is None:
            def decide(a) -> dict:
                bad = [k for k in a.labels if self._known and k not in self._known]
                if bad:
                    raise ModelCallError("unknown_category", f"labels: {bad[:3]} are not labels the detector knows")
                return {"free": a.free, "wall": a.wall, "at_angle": a.at_angle, "other_way": a.other_way,
                        "labels": {k: (v.free, v.wall) for k, v in a.labels.items()}, "why": a.why.strip()[:120]}

            self._policy = self._ask("policy", {"labels": list(self._scope)}, decide, lambda: False)
        return self._policy or None

    def _apply_policy(self, label: str, reached: list[str]) -> CapturePolicy:
        p = self._run_policy()
        if p is None or not reached:
            return self.rules.capture_policy(label, {a: True for a in reached})
        free, wall = p["labels"].get(label, (p["free"], p["wall"]))
        if len(reached) == 4:
            return CapturePolicy(ANGLES, free, f"the model's policy: free-standing, {free} views")
        views = tuple(reached)
        if len(reached) == 1 and wall > 1:  # a stuck orbit: the neighbouring sides stay expected
            views = with_neighbours(reached[0])
        need = min(wall, len(views))
        rest = [a for a in views if a not in reached]
        return CapturePolicy(views, need, f"the model's policy: {', '.join(reached)} reachable, {need} views"
                                          + (f" ({' or '.join(rest)} still to capture)" if rest else ""))

    # ------------------------------------------------------------------ evidence recording
    def record(self, label: str, evidence: dict) -> str:
        if self.ask != "all":  # the rationale changes no action: the rules template writes it
            return self.rules.record(label, evidence)
        data = {"label": label, **{k: (round(v, 2) if isinstance(v, float) else v) for k, v in evidence.items()}}
        return self._ask("record", data, lambda a: a.rationale.strip(), lambda: self.rules.record(label, evidence))

    # ------------------------------------------------------------------ self-verification
    def verify(self, review: TraceReview) -> VerifyDecision:
        return self.verify_all([review])[0]

    def verify_all(self, reviews: list[TraceReview]) -> list[VerifyDecision]:
        """One call per ``VERIFY_ROWS`` incomplete traces (a table), the rest decided by the rules:
        those the budget decides and, under ``choices``, those with no view missing."""
        out: list[VerifyDecision | None] = [None] * len(reviews)
        asked = []
        for i, r in enumerate(reviews):
            forced = r.failure == "budget_exhausted" or r.budget_left <= 0
            if forced or (self.ask != "all" and not r.missing_angles):
                out[i] = self.rules.verify(r)
            else:
                asked.append(i)
        per, rows = (REVIEW_ROWS, self._review_rows) if self.ask == "plan" else (VERIFY_ROWS, self._verify_rows)
        for start in range(0, len(asked), per):
            chunk = asked[start:start + per]
            for i, d in zip(chunk, rows([reviews[i] for i in chunk])):
                out[i] = d
        return out

    def _review_rows(self, reviews: list[TraceReview]) -> list[VerifyDecision]:
        """ask="plan": the table by row number; the model names only the rows to retry."""
        def decide(a) -> list[VerifyDecision]:
            named = [n for rows in a.retry.values() for n in rows]
            bad = [n for n in named if not 1 <= n <= len(reviews)]
            if bad:
                raise ModelCallError("unknown_id", f"retry: rows {bad[:3]} are not rows 1-{len(reviews)}")
            twice = sorted({n for n in named if named.count(n) > 1})
            if twice:
                raise ModelCallError("schema", f"retry: rows {twice[:3]} listed more than once")
            sides = {n: side for side, rows in a.retry.items() for n in rows}
            wrong = [n for n, side in sides.items() if side not in reviews[n - 1].missing_angles]
            if wrong:
                raise ModelCallError("schema", f"retry: row {wrong[0]} misses only "
                                               f"{','.join(reviews[wrong[0] - 1].missing_angles)}")
            why = a.why.strip()[:200] or "the model's review"
            return [VerifyDecision(True, sides[n], f"{sides[n]} view: {why}")
                    if n in sides else VerifyDecision(False, "", "not retried: the model's review")
                    for n in range(1, len(reviews) + 1)]

        data = {"budget_left": reviews[0].budget_left,
                "rows": [[n, r.label, ",".join(r.missing_angles), "" if r.failure == "missing_view" else r.failure]
                         for n, r in enumerate(reviews, 1)]}
        return self._ask("review", data, decide, lambda: [self.rules.verify(r) for r in reviews])

    def _verify_rows(self, reviews: list[TraceReview]) -> list[VerifyDecision]:
        ids = [r.trace for r in reviews]

        def decide(a) -> list[VerifyDecision]:
            got = {d.trace: d for d in a.decisions}
            unknown = [t for t in got if t not in ids]
            if unknown:
                raise ModelCallError("unknown_id", f"traces {unknown[:3]} are not rows")
            lacking = [t for t in ids if t not in got]
            if lacking:
                raise ModelCallError("schema", f"decisions: no decision for {lacking[:3]}")
            bad = [t for t, d in got.items() if d.retry and not d.side]
            if bad:
                raise ModelCallError("schema", f"side: a retry needs the side to approach from ({bad[:3]})")
            return [VerifyDecision(got[t].retry, got[t].side if got[t].retry else "",
                                   got[t].why.strip()[:200] or "the model's decision") for t in ids]

        data = {"budget_left": reviews[0].budget_left, "typical_seen": reviews[0].typical_support,
                "cols": list(_VERIFY_COLS),
                "rows": [[r.trace, r.label, r.status, list(r.missing_angles), r.failure, r.support] for r in reviews]}
        return self._ask("verify", data, decide, lambda: [self.rules.verify(r) for r in reviews])


def _groups(raw: list[list[str]], known: tuple[str, ...]) -> tuple[tuple[str, tuple[str, ...]], ...]:
    out = []
    for g in raw:
        if len(g) < 2:
            raise ModelCallError("schema", f"groups: {g!r} needs a name and an anchor")
        bad = [c for c in g[1:] if c not in known]
        if bad:
            raise ModelCallError("unknown_category", f"group {g[0]!r}: {bad} are not labels the detector knows")
        out.append((g[0], tuple(g[1:])))
    return tuple(out)
