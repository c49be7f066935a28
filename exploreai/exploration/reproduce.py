"""Reproduction with an EKB in hand (the paper's RQ3): a run planned from a baseline run's traces.

A tester who explored version 1 knows where each object stood, where it was seen from and which
ways were walkable. :class:`Reproducer` re-obtains each of them for real through the black-box
boundary, in an order that keeps walking short (a tour over the baseline positions): a sweep
where it starts, then per known object a match among the candidates the detector has given so
far, else a walk to where the baseline saw it from and a glance there (a full sweep where none was
made near), then the engine's own documenting skill (approach, centre, orbit, group members).
Stale knowledge is noticed rather than replayed: no detection of the object near its old place
after a sweep there records it missing (``target_lost``), a way the world now refuses is
re-planned on the learned map and, failing that, recorded unreachable, and candidates the
baseline never had are documented after the tour (``added``). Then the RecoverMissingTrace pass,
as in any run. Nothing of the baseline is copied into the new EKB as seen: each trace's views
are this run's frames, and ``reproduces`` names the baseline trace it stands for.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import partial
from typing import Iterator

from ..app import App
from ..brain import Brain
from ..ekb import Failure, ObjectTrace, Recovery, SelectedTarget, Skip
from ..errors import BudgetExhausted
from ..perception import Detector
from ..perception.tracking import ELEVATED, HEIGHT_PRIOR_M, TYPICAL_LENGTH_M, Candidate
from .centre import Target
from .engine import FAILED_WALK_WEIGHT, Event, ExploreConfig, Explorer, _event
from .navigate import approach, approach_radius
from .revisit import revisit
from .scan import look
from .sink import Sink
from .state import SWEEP_SPACING_M, RunState, Spot

__all__ = ["Known", "Plan", "Reproducer", "gap", "tour_order", "visit_order", "REVISIT_M", "SWEEP_SPACING_M"]

#: a member of a group documented from its members' stands is taken to be a candidate within this
#: distance of its baseline place (the tracker's estimates of an unmoved object spread by up to
#: ~0.45 m in the six scenes' runs); an object standing alone, within its same-place tolerance
#: (``Known.near_m``), has its views re-taken from the baseline's stands
#: (:mod:`~exploreai.exploration.revisit`), and further off it is orbited afresh
REVISIT_M = 0.5


@dataclass(frozen=True)
class Known:
    """One object the baseline run documented (a confirmed view at least)."""

    trace_id: str
    category: str
    position: tuple[float, float, float]
    width_m: float
    sides: tuple[str, ...] = ()  # the sides the baseline confirmed
    stands: tuple[tuple[float, float], ...] = ()  # where its cameras stood for those views
    parent: str = ""  # the group trace it was a member of (documented with it, checked after it)
    views: tuple[tuple[str, float, float], ...] = ()  # per confirmed view: its side and camera x, z

    @property
    def xz(self) -> tuple[float, float]:
        return self.position[0], self.position[2]

    @property
    def near_m(self) -> float:
        """Within this distance a candidate of its category is taken to be it, unmoved."""
        return max(0.8, 0.5 * self.width_m)

    @property
    def same_m(self) -> float:
        """Two estimates of its category nearer each other than this (in 3-D) are one object: half its
        typical length and 0.2 m, at least 0.3 m (a counter's stools stand 0.56 m apart)."""
        return max(0.3, 0.5 * TYPICAL_LENGTH_M.get(self.category, 0.5) + 0.2)

    @property
    def search_m(self) -> float:
        """How far from its old place a sweep there looks for it (a moved object)."""
        return max(3.0, 1.5 * self.width_m)


@dataclass(frozen=True)
class Plan:
    """What a reproduction knows from its baseline run."""

    run_id: str
    folder: str
    scene: str
    version: str
    known: tuple[Known, ...]
    # candidates the baseline tried and found nothing at (a false detection): (label, x, z)
    dead_ends: tuple[tuple[str, float, float], ...] = ()
    # the ways its walks took, as (from, to) segments: free ground unless this run learns otherwise
    walked: tuple[tuple[tuple[float, float], tuple[float, float]], ...] = ()
    # objects known but not to be checked (a re-check of a few): a candidate nearer one of them is that one
    context: tuple[Known, ...] = ()
    # after the tour, document the candidates no known object accounts for (a re-check does not)
    discover: bool = True


def gap(a: tuple[float, float, float], b: tuple[float, float, float], category: str) -> float:
    """How far apart two estimates of one category lie: along the floor, and in 3-D for what stands
    on something or hangs (bottles one shelf above another; a chair's estimated height varies with
    the side it was seen from, so floor objects are compared on the floor)."""
    return math.dist(a, b) if category in ELEVATED else math.dist((a[0], a[2]), (b[0], b[2]))


def tour_order(start: tuple[float, float], points: list[tuple[float, float]]) -> list[int]:
    """An open tour from ``start`` over ``points`` (indices): nearest neighbour, then 2-opt until
    no exchange of two legs makes it shorter."""
    left, order, here = set(range(len(points))), [], start
    while left:
        nxt = min(left, key=lambda i: (math.dist(here, points[i]), i))
        order.append(nxt)
        left.discard(nxt)
        here = points[nxt]
    stops = [start] + [points[i] for i in order]
    improved = True
    while improved:
        improved = False
        for i in range(1, len(stops) - 1):
            for j in range(i + 1, len(stops)):
                a, b = stops[i - 1], stops[i]
                c, d = stops[j], stops[j + 1] if j + 1 < len(stops) else None
                before = math.dist(a, b) + (math.dist(c, d) if d else 0.0)
                after = math.dist(a, c) + (math.dist(b, d) if d else 0.0)
                if after < before - 1e-9:
                    stops[i:j + 1] = stops[i:j + 1][::-1]
                    order[i - 1:j] = order[i - 1:j][::-1]
                    improved = True
    return order


def visit_order(start: tuple[float, float], known: tuple[Known, ...]) -> list[Known]:
    """The tour over the objects that stand alone (and members whose group was not kept), each
    group's members right after it (most are documented with it; the rest are checked one by one)."""
    ids = {k.trace_id for k in known}
    tops = [k for k in known if not k.parent or k.parent not in ids]
    out: list[Known] = []
    for i in tour_order(start, [k.xz for k in tops]):
        out.append(tops[i])
        members = [m for m in known if m.parent == tops[i].trace_id]
        out += sorted(members, key=lambda m: (math.dist(m.xz, tops[i].xz), m.trace_id))
    return out


class Reproducer(Explorer):
    """A run that re-obtains a baseline's objects (see the module docstring). ``outcomes`` maps each
    known object's baseline trace id to what became of it: ``confirmed`` (documented near its
    old place), ``moved`` (found further off), ``covered`` (documented by another trace: a group
    member), ``missing``, ``unreachable``, ``lost`` (found, then not made out up close) or
    ``not_reached`` (the budget ran out first); ``added`` lists the traces of objects it never had."""

    def __init__(self, app: App, detector: Detector, brain: Brain, plan: Plan,
                 config: ExploreConfig = ExploreConfig(), sink: Sink | None = None) -> None:
        super().__init__(app, detector, brain, config, sink)
        self.plan = plan
        self._member_stands: dict[str, tuple[tuple[float, float], ...]] = {}
        for m in plan.known:
            if m.parent:
                self._member_stands[m.parent] = self._member_stands.get(m.parent, ()) + m.stands
        self._seen_groups: set[str] = set()  # groups documented from their members' stands
        self.outcomes: dict[str, str] = {}
        self.added: list[str] = []
        self._looks = 0

    def _steps(self) -> Iterator[Event]:
        plan = self.plan
        state = self._begin(reproduced_from=f"{plan.run_id} {plan.folder}")
        for a, b in plan.walked:
            state.driver.map.remember(a, b)
        for label, x, z in plan.dead_ends:
            state.failed_spots += [Spot(label, x, z, 0.8)] * FAILED_WALK_WEIGHT
        self._sweep(state)
        yield _event("sweep", {"cycle": 0, "candidates": len(state.tracker.candidates)})
        pending = visit_order(state.driver.pose.xz, plan.known)
        try:
            while pending:
                yield from self._reproduce(state, pending.pop(0), pending)
            if plan.discover:
                yield from self._added(state)
            yield from self._recover(state)
        except BudgetExhausted as exc:
            for k in pending:  # never got there: recorded as not checked, so a diff says so
                self._unseen(state, k, Failure("budget_exhausted", f"not reached before the budget ran out ({exc})",
                                               state.driver.steps), "not_reached")
            yield self._budget_spent(state, exc)
        yield from self._finish(state)

    # ---------------------------------------------------------------- one known object
    def _reproduce(self, state: RunState, k: Known, pending: list[Known]) -> Iterator[Event]:
        twin = self._covered(state, k)
        if twin:
            self.outcomes[k.trace_id] = "covered"
            yield _event("reproduce", {"baseline": k.trace_id, "outcome": "covered"})
            return
        seen_with_group = k.parent in self._seen_groups
        cand = self._match(state, k, REVISIT_M if seen_with_group else k.near_m, pending)
        if cand is None and seen_with_group:
            # its group was documented from the stands its members were seen from, and it was not
            # among them: gone from there (or never there: a member the baseline took a neighbour for)
            trace = self._unseen(state, k, Failure(
                "target_lost", f"not among the members of its group seen from the stands {k.trace_id} was seen from",
                state.driver.steps), "missing")
            state.kb.add_recovery(trace.id, Recovery(False, "not_attempted", "", (),
                                                     "looked for from its group's stands"))
            yield _event("reproduce", {"baseline": k.trace_id, "outcome": "missing", "trace": trace.id})
            return
        if cand is None:
            outcome = self._go_look(state, k)
            if outcome != "reached":
                trace = self._unseen(state, k, Failure("path_failure" if outcome == "failed" else "blocked",
                                                       f"no way to where the baseline saw {k.trace_id} from "
                                                       f"({k.xz[0]:.1f},{k.xz[1]:.1f})", state.driver.steps),
                                     "unreachable")
                yield _event("reproduce", {"baseline": k.trace_id, "outcome": "unreachable", "trace": trace.id})
                return
            cand = self._match(state, k, k.near_m, pending) or self._match(state, k, k.search_m, pending)
            if cand is None and not state.swept_near():
                self._sweep_here(state)
                cand = self._match(state, k, k.search_m, pending)
            veil = self._hidden(state, k) if cand is None else None
            if veil is not None:
                x, z = state.driver.pose.xz
                trace = self._unseen(state, k, Failure(
                    "blocked", f"{k.trace_id}'s place ({k.xz[0]:.1f},{k.xz[1]:.1f}) is hidden from ({x:.1f},{z:.1f}), "
                    f"where the baseline saw it from: something stands {veil:.1f} m off, nearer than its place "
                    f"({math.dist((x, z), k.xz):.1f} m)", state.driver.steps), "unreachable")
                yield _event("reproduce", {"baseline": k.trace_id, "outcome": "unreachable", "trace": trace.id})
                return
            if cand is None:
                x, z = state.driver.pose.xz
                trace = self._unseen(state, k, Failure(
                    "target_lost", f"no {k.category} within {k.search_m:.1f} m of where {k.trace_id} stood "
                    f"({k.xz[0]:.1f},{k.xz[1]:.1f}), looked at from ({x:.1f},{z:.1f})", state.driver.steps), "missing")
                # self-verification would only look in the same place again
                state.kb.add_recovery(trace.id, Recovery(False, "not_attempted", "", (),
                                                         "looked for where the baseline had it, after a sweep there"))
                yield _event("reproduce", {"baseline": k.trace_id, "outcome": "missing", "trace": trace.id})
                return
        state.attempts[cand.id] = state.attempts.get(cand.id, 0) + 1
        shift = math.dist((cand.position[0], cand.position[2]), k.xz)
        selected = SelectedTarget(f"reproduce {k.trace_id}: {k.category} {shift:.1f} m from its baseline place",
                                  1.0, state.cycle, ())
        state.cycle += 1  # one cycle per trace, as in a run: its near-view scan's id is the cycle's
        # where it stands as before (within the same-place tolerance it was matched by), its views
        # are re-taken from the baseline's stands, centred on it again at each; moved further, the
        # stands no longer face its sides, and it is orbited. The tolerance, not the tracker's
        # spread (REVISIT_M): a thin lamp's estimate from one glance can be 0.7 m out, and orbiting
        # it afresh from there (its approach goal behind the sofa) spent the third of a cold run's
        # steps a reproduction has (session 28: living room's changed version, its new plant
        # left undocumented)
        skill = None if shift > k.near_m or not k.views else \
            partial(revisit, views=k.views, known_xz=k.xz, extra=self._member_stands.get(k.trace_id, ()))
        if skill is not None and k.trace_id in self._member_stands:
            self._seen_groups.add(k.trace_id)
        trace = self._document(state, cand, selected, reverse=False, reproduces=k.trace_id, skill=skill)
        found = math.dist((trace.position[0], trace.position[2]), k.xz)
        outcome = "lost" if not trace.views else ("moved" if found > k.near_m else "confirmed")
        self.outcomes[k.trace_id] = outcome
        yield _event("reproduce", {"baseline": k.trace_id, "outcome": outcome, "trace": trace.id,
                                  "status": trace.status, "shift_m": round(found, 2),
                                  "views": [v.angle for v in trace.views if v.confirmed]})
        if trace.status == "partial":  # short of a side: self-verification now, while standing beside it
            yield from self._recover_one(state, trace.id, state.kb.traces[trace.id], lambda: state.driver.pose.xz)
        if trace.views and not state.swept_near():
            self._sweep_here(state)
        self.sink.checkpoint(state.kb)

    def _covered(self, state: RunState, k: Known) -> bool:
        """Already documented in this run (a member of a group documented before, a neighbour): a
        trace of its category with views within :attr:`Known.same_m` of it."""
        return any(t.category == k.category and t.views and gap(t.position, k.position, k.category) < k.same_m
                   for t in state.kb.traces.values())

    def _match(self, state: RunState, k: Known, within_m: float, pending: list[Known]) -> Candidate | None:
        """The nearest candidate of ``k``'s category within ``within_m`` of its baseline place that
        is not documented, not a baseline dead end, and not nearer another known object of its
        category still to come or known as context (that one is its own)."""
        others = tuple(pending) + self.plan.context

        def fits(c: Candidate) -> bool:
            d = math.dist((c.position[0], c.position[2]), k.xz)
            if c.label != k.category or d > within_m:
                return False
            info = state.candidate_info(c)
            if info.done or info.failures >= FAILED_WALK_WEIGHT:
                return False
            return not any(o.category == k.category and o.trace_id != k.trace_id
                           and math.dist((c.position[0], c.position[2]), o.xz) < d for o in others)

        fitting = [c for c in state.tracker.candidates if fits(c)]
        return min(fitting, key=lambda c: (math.dist((c.position[0], c.position[2]), k.xz), c.id), default=None)

    def _go_look(self, state: RunState, k: Known) -> str:
        """Walk to where the baseline's camera stood to see ``k`` (the nearest of its stands; the
        body stood there, where ``k``'s estimated place may lie off the walkable ground), else to a
        free point at approach radius from that place, and glance at it; the walk's outcome."""
        driver = state.driver
        outcome = "blocked"
        for stand in sorted(k.stands, key=lambda p: math.dist(p, driver.pose.xz))[:2]:
            outcome = driver.go_to(*stand, within_m=0.45, phase="far", max_replans=6)
            if outcome == "reached":
                break
        if outcome != "reached":
            aim = HEIGHT_PRIOR_M.get(k.category, 0.8) / 2
            target = Target(k.category, k.xz[0], k.xz[1], max(k.width_m, 0.3), aim)
            towards = min(k.stands, key=lambda p: math.dist(p, driver.pose.xz), default=None)
            outcome, _ = approach(driver, target, approach_radius(driver, target, state.kit.approach_margin_m),
                                  towards=towards)
        if outcome != "reached":
            return outcome
        self._looks += 1
        looked = look(state.kit, driver, state.tracker, f"l{self._looks}", state.cycle, k.xz,
                      aim_y_m=k.position[1] if k.category in ELEVATED else HEIGHT_PRIOR_M.get(k.category, 0.8) / 2)
        self._fold_scan(state, looked)
        return outcome

    def _hidden(self, state: RunState, k: Known) -> float | None:
        """Facing ``k``'s place from where the tester stands (the baseline's stand, after a look
        there found nothing): the depth of what hides it, else None (:func:`~.occlusion.hidden_by`)."""
        from .occlusion import cover_from_here

        y = k.position[1] if k.category in ELEVATED else HEIGHT_PRIOR_M.get(k.category, 0.8) / 2
        return cover_from_here(state.driver, k.xz, y, max(k.width_m, 0.3))

    def _sweep_here(self, state: RunState) -> None:
        state.scan_states.append(state.driver.pose.xz)
        state.cycle += 1
        self._sweep(state)

    def _unseen(self, state: RunState, k: Known, failure: Failure, outcome: str) -> ObjectTrace:
        """A failed trace where the baseline had ``k``: no views (nothing is claimed as seen), the
        failure saying why (a diff reads ``target_lost`` as missing, a path failure as unreachable)."""
        tid = f"t{len(state.kb.traces):03d}-r{k.trace_id}"
        trace = ObjectTrace(tid, k.category, k.position, "failed", (k.width_m, 0.0, k.width_m),
                            selected=SelectedTarget(f"reproduce {k.trace_id}", 1.0, state.cycle, ()),
                            failures=(failure,), reproduces=k.trace_id)
        state.kb.add_trace(trace)
        self.outcomes[k.trace_id] = outcome
        return trace

    @staticmethod
    def _estimate_of(state: RunState, c: Candidate) -> str | None:
        """The trace of this run a candidate lies within: its category's, within three quarters of
        its seen extent or half its typical length and 0.4 m (a big object's second estimate: a
        sofa seen end-on), or, for something that stands on the floor, another floor object's within
        half its typical length (another label for it: a bed taken for a sofa, a table for a chair;
        what stands on things, a bottle on a table, is not judged so)."""
        cx, cz = c.position[0], c.position[2]
        reach = 0.5 * TYPICAL_LENGTH_M.get(c.label, 0.5) + 0.4
        for t in state.kb.traces.values():
            if not t.views:
                continue
            d = math.dist((t.position[0], t.position[2]), (cx, cz))
            if t.category == c.label and d < max(0.8, 0.75 * max(t.extent_m[0], t.extent_m[2]), reach):
                return t.id
            if t.category != c.label and c.label not in ELEVATED and t.category not in ELEVATED and \
                    d < 0.5 * TYPICAL_LENGTH_M.get(t.category, 0.5):
                return t.id
        return None

    # ---------------------------------------------------------------- what the baseline never had
    def _added(self, state: RunState) -> Iterator[Event]:
        """Document the candidates the sweeps gave that no known object accounts for, best first
        (the brain's ranking, as in any run), until none is worth a walk."""
        kb = state.kb
        for _ in range(4 * len(state.tracker.candidates) + 1):
            infos = []
            for c in state.tracker.candidates:
                twin = self._estimate_of(state, c)
                if twin is None:
                    infos.append(state.candidate_info(c))
                elif (c.id, "estimate") not in state.skipped:
                    state.skipped.add((c.id, "estimate"))
                    kb.add_skip(Skip(f"k{len(state.skipped)}", c.id, c.label,
                                     f"lies within {twin}, documented in this run (another estimate or label of it)",
                                     state.cycle))
            ranked = self._rank(state, infos, False)
            chosen = next((r for r in ranked if r.selected), None)
            if chosen is None:
                return
            cand = next(c for c in state.tracker.candidates if c.id == chosen.candidate)
            state.attempts[cand.id] = state.attempts.get(cand.id, 0) + 1
            state.cycle += 1
            selected = SelectedTarget(f"not in the baseline: {chosen.reason}", chosen.score, state.cycle, chosen.terms)
            trace = self._document(state, cand, selected, reverse=False)
            if trace.views:
                self.added.append(trace.id)
            self.sink.checkpoint(kb)
            yield _event("trace", {"trace": trace.id, "status": trace.status, "added": True,
                                  "views": [v.angle for v in trace.views if v.confirmed]})
