"""ConstructEKB and RecoverMissingTrace (the paper's Algorithms 1 and 2), as a loop over skills.

``Explorer(app, detector, brain, config, sink).steps()`` yields an :class:`Event` after every
decision so a notebook can pause and look; ``run()`` drives it to the end. The loop: a seed sweep,
then rank → select or skip → document (approach, centre, orbit, reverse) → group → return to the
scan state → rescan (or, with ``return_to_scan`` off, on from where the orbit began, sweeping only
where no sweep was made near), until nothing is left (or a budget is spent: the step budget, a cap on scan
cycles where one is set); then the
RecoverMissingTrace pass. Each skill (:mod:`.scan`, :mod:`.document`, :mod:`.group`,
:mod:`.recover`) returns records and images; the loop folds them into one :class:`RunState`, the
EKB, and the :class:`~exploreai.exploration.sink.Sink` the runner owns. The engine opens no file.

The explorer sees the app only through an opaque facade (``info``, ``reset``, ``act``,
``close``) and the detector only through ``detect``: nothing it holds leads to the world.
"""

from __future__ import annotations

import json
import logging
import time
from dataclasses import dataclass, field, replace
from functools import partial
from typing import Iterator

from ..app import App, AppInfo, StepLimit, WallClockLimit, opaque
from ..brain import Brain, RankContext, ScoreWeights, TraceReview, ablate
from ..ekb import CoveragePoint, Failure, KnowledgeBase, ObjectTrace, Recovery, RunInfo, SelectedTarget, Skip
from ..errors import ActionError, AppError, BudgetExhausted
from ..perception import Detector, Tracker, opaque_detector
from .config import ExploreConfig, run_info
from .document import document
from .group import group_members
from .motion import Driver
from .navigate import move_to_frontier
from .recover import documented_twin, recover_trace
from .scan import sweep
from .sink import NullSink, Sink
from .state import Kit, RunState, Spot, same_object_m

__all__ = ["ExploreConfig", "Event", "Explorer"]

_log = logging.getLogger(__name__)


#: how much a candidate that came to nothing counts as failed (three failures: no second walk
#: from the main loop, nor in a second look). Reaching the place and finding nothing (a door
#: jamb's depth, a far sign's background), or finding no way there (an estimate beyond the
#: walkable ground): in the six scenes' YOLO runs no retry of a failed walk ever reached its
#: target, and road's and city's retries of far false signs cost a third of their steps
FAILED_WALK_WEIGHT = 3


@dataclass(frozen=True)
class Event:
    kind: str  # sweep | select | trace | return | recover | budget | done
    detail: dict


def _event(kind: str, detail: dict) -> Event:
    """The event, logged (selections and returns at DEBUG, the rest at INFO)."""
    _log.log(logging.DEBUG if kind in ("select", "return") else logging.INFO, "%s %s", kind, detail)
    return Event(kind, detail)


class Explorer:
    """One exploration run. ``sink`` receives its images and checkpoints (by default nothing is kept)."""

    def __init__(self, app: App, detector: Detector, brain: Brain, config: ExploreConfig = ExploreConfig(),
                 sink: Sink | None = None) -> None:
        self.app, self.detector = opaque(app), opaque_detector(detector)
        self.config = config
        self.brain = ablate(brain, config.ablate)
        self.sink = sink if sink is not None else NullSink()
        self.state: RunState | None = None  # live state for notebooks, set when the run starts

    # live state for notebooks: the EKB so far, the driver (pose, map, waypoints), the tracker
    # (candidates) and the last ranking (score terms of every candidate)
    @property
    def kb(self) -> KnowledgeBase | None:
        return self.state.kb if self.state else None

    @property
    def driver(self) -> Driver | None:
        return self.state.driver if self.state else None

    @property
    def tracker(self) -> Tracker | None:
        return self.state.tracker if self.state else None

    @property
    def ranked(self) -> list:
        return self.state.ranked if self.state else []

    def run(self) -> KnowledgeBase:
        for _ in self.steps():
            pass
        return self.kb

    # ---------------------------------------------------------------- the loop
    def steps(self) -> Iterator[Event]:
        """The run, one event per decision; the sink has the final checkpoint when ``done`` is yielded.

        An app that fails mid-run (a bridge's hang, a dropped connection, a malformed frame) ends
        it: what was recorded is kept and checkpointed with the failure (an ``app_failed`` event,
        then ``done``), and the app's error is raised."""
        self.state, self._kb = None, None
        try:
            yield from self._steps()
        except (BudgetExhausted, ActionError):  # a budget is handled inside; a refused input is ours
            raise
        except AppError as exc:
            if self._kb is not None and not self._kb.finished:
                yield from self._app_failed(exc)
            raise

    @property
    def recorded(self) -> bool:
        """Whether this run has opened its EKB (an app that fails before its handshake leaves none)."""
        return getattr(self, "_kb", None) is not None

    def _steps(self) -> Iterator[Event]:
        cfg = self.config
        state = self._begin()
        kit, kb = state.kit, state.kb
        self._sweep(state)
        yield _event("sweep", {"cycle": 0, "candidates": len(state.tracker.candidates)})
        try:
            while cfg.max_scan_cycles is None or state.cycle < cfg.max_scan_cycles:
                step = self._select(state)
                if step == "stop":
                    break
                if step == "again":
                    continue
                if step == "scout":
                    state.scan_states.append(state.driver.pose.xz)
                    state.cycle += 1
                    self._sweep(state)
                    self.sink.checkpoint(kb)
                    yield _event("sweep", {"cycle": state.cycle, "candidates": len(state.tracker.candidates),
                                          "frontier": [round(v, 2) for v in state.driver.pose.xz]})
                    continue
                yield from self._trace(state, step)
            yield from self._recover(state)
        except BudgetExhausted as exc:
            yield self._budget_spent(state, exc)
        yield from self._finish(state)

    def _begin(self, reproduced_from: str = "") -> RunState:
        """The run's state at its start: the task interpreted, the app reset, the EKB opened."""
        cfg = self.config
        kit = Kit(self.detector, self.brain, cfg.orbit_steps, cfg.approach_margin_m, cfg.orbit_stride_deg)
        task = self.brain.interpret(cfg.query, tuple(self.detector.classes))
        grouped = cfg.grouped and task.grouped
        anchors = frozenset(cats[0] for _, cats in task.groups if cats) if grouped else frozenset()
        limited = StepLimit(self.app, cfg.step_budget)
        app = WallClockLimit(limited, cfg.max_wall_s) if cfg.max_wall_s is not None else limited
        kb = self._kb = KnowledgeBase(run_info(cfg, self.app.info, task, self.brain, self.detector, reproduced_from))
        state = self.state = RunState(kit, task, kb, Driver.start(app, seed=cfg.seed), Tracker(), limited, anchors)
        for hook, (version, text) in self.brain.prompt_templates().items():
            kb.add_prompt_template(hook, version, text)
        self._calls(state)  # the task interpretation's
        state.scan_states.append(state.driver.pose.xz)
        return state

    def _calls(self, state: RunState) -> tuple[str, ...]:
        """The brain's model calls since the last look, into the EKB; their ids."""
        calls = self.brain.drain_calls()
        for call in calls:
            state.kb.add_model_call(call)
        return tuple(c.id for c in calls)

    def _finish(self, state: RunState, end: str = "") -> Iterator[Event]:
        """Close the EKB (the recovery pass or the budget's end behind it) and checkpoint it."""
        self._calls(state)
        end = state.end = end or state.end
        state.kb.finish(time.strftime("%Y-%m-%dT%H:%M:%S"), state.kit.clock(), end)
        self.sink.checkpoint(state.kb)
        yield _event("done", {"traces": len(state.kb.traces), "steps": state.driver.steps, "end": end})

    def _app_failed(self, exc: AppError) -> Iterator[Event]:
        """The app failed: the run's failure, and what it left undone, into the EKB; then closed."""
        state, kb = self.state, self._kb
        steps = state.driver.steps if state is not None else 0
        kind = f"app_{getattr(exc, 'kind', 'error')}"
        kb.add_run_failure(Failure(kind, str(exc), steps))
        for tid, trace in kb.traces.items():
            if trace.status != "completed" and trace.recovery is None:
                kb.add_recovery(tid, Recovery(False, "not_attempted", "", (), f"the app failed ({exc})"))
        yield _event("app_failed", {"kind": kind, "steps": steps, "reason": str(exc)})
        if state is not None:
            yield from self._finish(state, "app_failed")
        else:  # it failed at reset: the run has its header and the failure
            kb.finish(time.strftime("%Y-%m-%dT%H:%M:%S"), 0.0, "app_failed")
            self.sink.checkpoint(kb)
            yield _event("done", {"traces": 0, "steps": 0, "end": "app_failed"})

    def _budget_spent(self, state: RunState, exc: BudgetExhausted) -> Event:
        """What self-verification never reached is recorded as not attempted."""
        state.end = "budget_exhausted"
        for tid, trace in state.kb.traces.items():
            if trace.status != "completed" and trace.recovery is None:
                state.kb.add_recovery(tid, Recovery(False, "not_attempted", "", (), f"budget exhausted ({exc})"))
        return _event("budget", {"steps": state.driver.steps, "reason": str(exc)})

    def _sweep(self, state: RunState) -> None:
        self._fold_scan(state, sweep(state.kit, state.driver, state.tracker, state.cycle, self.config.sweep_steps))

    def _fold_scan(self, state: RunState, swept) -> None:
        """A sweep's (or glance's) scan into the EKB, its images to the sink, its ids to the state."""
        state.det_ids.update(swept.det_ids)
        state.scans.append(swept.scan)
        for path, rgb in swept.images:
            self.sink.image(path, rgb)
        state.kb.add_scan(swept.scan)

    def _select(self, state: RunState):
        """Rank the candidates and record the skips; the chosen one's ranking, or what to do
        instead: ``scout`` (walked to a frontier: sweep there), ``again`` (rank once more), ``stop``."""
        cfg = self.config
        scouting = state.task.mode == "complete" and state.scouted < cfg.explore_sweeps and \
            (cfg.max_scan_cycles is None or state.cycle < cfg.max_scan_cycles // 3)
        ranked = state.ranked = self._rank(state, [state.candidate_info(c) for c in state.tracker.candidates],
                                           state.second_look, scouting)
        chosen = next((r for r in ranked if r.selected), None)
        if scouting:
            state.scouted += 1
        if chosen is not None and not scouting:
            return chosen
        # scouting, or nothing left to inspect from here: sweep from the nearest frontier (a
        # doorway, the unseen part of a hall) as a new scan state, or stop when there is none
        if move_to_frontier(state.driver, state.scan_states, state.tried_frontiers):
            return "scout"
        if scouting:  # nothing left to scout: document from here on
            state.scouted = cfg.explore_sweeps
            return "again"
        if chosen is None and not state.second_look:  # budget to spare: look again first
            state.second_look = True
            return "again"
        return "stop"

    def _rank(self, state: RunState, infos: list, second_look: bool, scouting: bool = False) -> list:
        """The brain's ranking of ``infos``; each new reason a candidate is passed over for is
        recorded as a Skip (once per candidate and reason)."""
        cfg, kb = self.config, state.kb
        ranked = self.brain.rank(infos, RankContext(state.task, cfg.sweep_steps * len(state.scans),
                                                    tuple(state.completed_labels), cfg.weights, second_look, scouting))
        state.rank_calls = self._calls(state)
        labels = {i.id: i.label for i in infos}
        for r in ranked:
            if not r.selected and r.reason != "ranked lower" and (r.candidate, r.reason) not in state.skipped:
                state.skipped.add((r.candidate, r.reason))
                kb.add_skip(Skip(f"k{len(state.skipped)}", r.candidate, labels[r.candidate], r.reason, state.cycle))
        return ranked

    def _trace(self, state: RunState, chosen) -> Iterator[Event]:
        """Document the chosen candidate, fold its trace in, return to the scan state, rescan."""
        kb, driver = state.kb, state.driver
        cand = next(c for c in state.tracker.candidates if c.id == chosen.candidate)
        yield _event("select", {"candidate": cand.id, "label": cand.label, "score": chosen.score,
                               "reason": chosen.reason, "terms": dict(chosen.terms)})
        state.attempts[cand.id] = state.attempts.get(cand.id, 0) + 1
        selected = SelectedTarget(chosen.reason, chosen.score, state.cycle, chosen.terms)
        trace = self._document(state, cand, selected)
        yield _event("trace", {"trace": trace.id, "status": trace.status,
                              "views": [v.angle for v in trace.views if v.confirmed]})
        if not trace.views and state.attempts[cand.id] == 1:
            # Algorithm 1: navigation failed or detector support was lost, so the failed trace is
            # appended and the loop goes on to the next candidate from here, with no capture path
            # to reverse and no rescan (no scan cycle is spent). A candidate failing again (a
            # ranking that ignores failures, as the planning ablation's does) spends its cycle as
            # any trace does, so the loop still ends
            self.sink.checkpoint(kb)
            return
        swept = True
        if self.config.return_to_scan:
            # back to the scan state nearest the target (after scouting, not always the last one)
            driver.go_to(*state.nearest_scan_state(), within_m=0.3, phase="return")
            yield _event("return", {"pose": driver.pose})
            state.cycle += 1
            self._sweep(state)
        else:
            # on from where the orbit's path, walked back, began: a sweep here only where none was
            # made near (a new part of the place); the next target is ranked from here
            state.cycle += 1
            swept = not state.swept_near()
            if swept:
                state.scan_states.append(driver.pose.xz)
                self._sweep(state)
        traces = kb.traces.values()
        kb.add_coverage(CoveragePoint(driver.steps, state.kit.clock(), len(kb.traces),
                                      sum(t.status == "completed" for t in traces), sum(len(t.views) for t in traces),
                                      driver.steps))
        self.sink.checkpoint(kb)
        if swept:
            yield _event("sweep", {"cycle": state.cycle, "candidates": len(state.tracker.candidates)})

    def _document(self, state: RunState, cand, selected: SelectedTarget, reverse: bool = True,
                  reproduces: str = "", skill=None) -> ObjectTrace:
        """Document ``cand`` (approach, centre, orbit; its group's members) and fold the trace into
        the EKB and the run's state; a budget spent on the way still records the trace in hand.
        ``reverse``: walk the orbit's path back (out of the corner an orbit may squeeze into, along
        a way known to be walkable; towards the scan state); ``reproduces``: the
        baseline trace this one re-obtains (reproduction); ``skill``: what takes the views instead
        of :func:`~exploreai.exploration.document.document` (same arguments, less ``reverse``)."""
        kb, driver = state.kb, state.driver
        tid = f"t{len(kb.traces):03d}-{cand.id}"
        take = skill or partial(document, reverse=reverse)
        try:
            doc = take(state.kit, driver, cand, tid, selected, state.support(cand), cand.label in state.anchors)
        except (BudgetExhausted, AppError) as exc:  # the target in hand is recorded, not dropped
            if isinstance(exc, ActionError) and not isinstance(exc, BudgetExhausted):
                raise
            kind = "budget_exhausted" if isinstance(exc, BudgetExhausted) else f"app_{getattr(exc, 'kind', 'error')}"
            kb.add_trace(ObjectTrace(tid, cand.label, cand.position, "failed", selected=selected,
                                     failures=(Failure(kind, str(exc), driver.steps),),
                                     reproduces=reproduces, model_calls=self._trace_calls(state)))
            raise
        for path, rgb in doc.images:
            self.sink.image(path, rgb)
        trace = doc.trace
        if self.config.grouped and state.task.grouped:
            grouped = group_members(state.kit, driver, state.tracker, state.task, doc, cand, state.cycle,
                                    state.documented, state.support)
            state.det_ids.update(grouped.det_ids)
            for path, rgb in grouped.images:
                self.sink.image(path, rgb)
            if grouped.scan is not None:
                kb.add_scan(grouped.scan)
            trace = grouped.trace
            state.documented += [Spot(m.category, m.position[0], m.position[2], 0.8) for m in trace.members]
        trace = replace(trace, reproduces=reproduces or trace.reproduces, model_calls=self._trace_calls(state))
        kb.add_trace(trace)
        if trace.status == "completed":
            state.completed_labels.append(cand.label)
        if trace.views:  # completed or partial: RecoverMissingTrace finishes a partial trace
            same_m = same_object_m(cand)  # a car's estimates from two sides differ
            state.documented += [Spot(cand.label, cand.position[0], cand.position[2], same_m),
                                 Spot(cand.label, trace.position[0], trace.position[2], same_m)]
        else:
            state.failures[cand.id] = state.failures.get(cand.id, 0) + FAILED_WALK_WEIGHT
            state.failed_spots += [Spot(cand.label, cand.position[0], cand.position[2], 0.8)] * FAILED_WALK_WEIGHT
        return trace

    def _trace_calls(self, state: RunState) -> tuple[str, ...]:
        """The calls behind a trace: the ranking that chose it, then those made documenting it."""
        ids, state.rank_calls = state.rank_calls + self._calls(state), ()
        return ids

    # ---------------------------------------------------------------- RecoverMissingTrace
    def _recover(self, state: RunState) -> Iterator[Event]:
        """For each trace that is not complete: ask the verification hook (for all of them at once,
        the EKB reviewed before it is saved), then go to the missing sides (or, for a trace with
        no views, approach from another side and orbit again)."""
        todo = [(tid, t) for tid, t in state.kb.traces.items() if t.status != "completed" and t.recovery is None]
        reviews = {tid: self._review(state, tid, t) for tid, t in todo
                   if documented_twin(t, state.kb.traces.values()) is None}
        decided = dict(zip(reviews, self.brain.verify_all(list(reviews.values())))) if reviews else {}
        calls = self._calls(state)
        for tid in reviews:
            state.kb.link_calls(tid, calls)
        # back to the nearest scan state after each attempt, as after every capture; with
        # return_to_scan off, on from where the attempt ended
        home = state.nearest_scan_state if self.config.return_to_scan else (lambda: state.driver.pose.xz)
        for tid, _ in todo:
            yield from self._recover_one(state, tid, state.kb.traces[tid], home, decided.get(tid))

    @staticmethod
    def _review(state: RunState, tid: str, trace: ObjectTrace) -> TraceReview:
        exp = trace.expected
        confirmed = {v.angle for v in trace.views if v.confirmed}
        missing = tuple(a for a in (exp.angles if exp else ()) if a not in confirmed)
        return TraceReview(tid, trace.category, trace.status, missing, trace.failures[0].kind if trace.failures else "",
                           state.budget.steps_left, len(trace.detections), state.typical_support())

    def _recover_one(self, state: RunState, tid: str, trace: ObjectTrace, home, decision=None) -> Iterator[Event]:
        """Self-verification of one trace short of its views; ``home()``: where to walk afterwards;
        ``decision``: the verification hook's, when it was already asked (else it is asked here)."""
        kb = state.kb
        twin = documented_twin(trace, kb.traces.values())
        if twin is not None:  # the same object, completed by another trace (a member of two groups)
            reason = f"the same {trace.category} is completed by {twin.id}"
            kb.add_recovery(tid, Recovery(False, "not_attempted", "", (), reason))
            yield _event("recover", {"trace": tid, "retry": False, "reason": reason})
            return
        if decision is None:
            decision = self.brain.verify(self._review(state, tid, trace))
        if not decision.retry:
            kb.link_calls(tid, self._calls(state))
            kb.add_recovery(tid, Recovery(False, "not_attempted", "", (), decision.reason))
            yield _event("recover", {"trace": tid, "retry": False, "reason": decision.reason})
            return
        done = recover_trace(state.kit, state.driver, trace, decision, home, self._review(state, tid, trace).well_seen)
        for path, rgb in done.images:
            self.sink.image(path, rgb)
        kb.link_calls(tid, self._calls(state))
        kb.add_recovery(tid, done.recovery, done.views)
        yield _event("recover", {"trace": tid, "retry": True, "side": decision.side,
                                "recovered": done.recovery.result == "recovered",
                                "views_added": list(done.recovery.views_added)})
