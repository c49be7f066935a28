"""Re-checking a diff's findings in the two versions themselves, from the same stands.

A diff of two explorations compares two samples: an injected change moves the candidate's whole
exploration (other sweeps, other approach stands), so objects near a change go undocumented, a
side is reached in one run and not the other, a detector's hallucination is documented once. A
finding is evidence only when the two *versions* differ where it says, so each is looked at
again, in both apps, the same way: a reproduction (:mod:`exploreai.reproduction`) of just the
objects concerned walks to the stands a run saw them from, glances, re-takes their views there
and reports each object's fate (``confirmed``, ``missing``, ``unreachable``, ...). Through the
black-box boundary only: the apps are driven and seen, nothing else.

- a baseline object reported gone (``missing``, ``unreachable``, a ``not_checked`` note) holds
  when the baseline's version shows it again from its stands and the candidate's does not (its
  category then comes from the candidate's re-check: no way to the stands is ``unreachable``);
- ``added``: the candidate's version shows it again from the candidate run's stands and the
  baseline's version, looked at from there, does not;
- ``wrong_object``: another category — the baseline's version shows the object and the
  candidate's no object of its category there; the same category looking different — both show
  it, and its views re-taken *from the same stands* in both still differ beyond the policy's
  signature distance (like compared with like);
- ``moved``: the baseline's version shows it and the candidate's not at its old place;
- ``lost_view``: the view from the baseline's stand of that side re-taken in the baseline's
  version and not in the candidate's (whatever side each re-check reads it as: the stands are
  the same), the object found there;
- a ``not_captured`` note (a side the candidate held reachable and did not capture: noise, or a
  side shut off in a way the candidate's map did not show) becomes a ``lost_view`` only on
  evidence: the baseline's version shows the side again from its stand, and in the candidate's
  that stand gives no way there or the object is hidden from it (the re-check's record of that
  stand, :mod:`exploreai.exploration.revisit`); a side just not made out there stays a note
  (re-checked without that evidence, such sides flagged 10 false lost views for 2 true ones).

A finding the re-check contradicts becomes a ``refuted`` note saying why; one it could not look
at (the re-check's budget ran out first, no known object for it) stands as the diff made it.

This module plans the re-check runs and judges what they saw, from run folders only (the
black-box side); :mod:`exploreai.rechecking` runs them in the apps.
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass, replace
from pathlib import Path

from ..sides import ANGLES
from .classify import Finding
from .match import appearance
from .report import DiffReport
from .traces import TraceEvidence, read_run

__all__ = ["Check", "Seen", "RecheckJob", "plan_checks", "observed", "judge", "app_of", "jobs_for", "finish",
           "recheck_summary", "budget_for", "stand_of",
           "RECHECK_FIXED_STEPS", "RECHECK_STEPS_PER_OBJECT"]

#: the re-check's budget: the first sweep where it starts (some 40 inputs) and the walk out ...
RECHECK_FIXED_STEPS = 400
#: ... and per object: a walk between stands (a reproduction's bar run spends ~25 steps per known
#: object over 82 objects; a re-check's objects lie apart, each a walk of its own) and its views
RECHECK_STEPS_PER_OBJECT = 300

#: the findings a re-check looks at (a lost view flagged only as following from a swap or move is not)
_GONE = ("missing", "unreachable", "not_checked")
_CHECKED = _GONE + ("wrong_object", "moved", "lost_view", "added", "not_captured")
#: a known object this near a finding's place (along the floor; for a long one, as near as a diff
#: merges two traces into one object: a diff's and a plan's estimates merge them differently) is its object
_KNOWN_WITHIN_M = 1.0
#: a re-check's view taken this near a known view's stand is a view from that stand (revisit walks to
#: within 0.15 m of it, or 0.45 m where the map's clearance does not admit the very stand)
_SAME_STAND_M = 0.6


@dataclass(frozen=True)
class Check:
    finding: int  # its index in the report's findings
    known: str  # the known object's id in the plan of its run
    run: str  # "baseline" | "candidate": whose run the object is known from
    views: tuple[tuple[str, float, float], ...] = ()  # the known object's views: side and camera x, z
    partner: bool = False  # what a swap or a move was matched to, looked for in the baseline's version too


@dataclass(frozen=True)
class Seen:
    """What one re-check made of one known object: its outcome and its documented trace there."""

    outcome: str  # confirmed | covered | moved | missing | unreachable | lost | not_reached | '' (not looked at)
    trace: TraceEvidence | None = None
    lost_at_m: float | None = None  # lost: how far from the known place what it made nothing of up close was

    @property
    def present(self) -> bool:
        """Found where it was known, and documented (a view at least)."""
        return self.outcome in ("confirmed", "covered") and self.trace is not None

    @property
    def sides(self) -> frozenset[str]:
        return self.trace.confirmed if self.trace is not None else frozenset()


@dataclass(frozen=True)
class RecheckJob:
    """One re-check run: a plan (a few known objects of one run) reproduced in one app."""

    app: str  # an app id or a built-in scene / spec path
    plan: object  # exploreai.exploration.reproduce.Plan
    out: str
    budget: int
    seed: int = 0
    spawn: tuple[tuple[str, float], ...] = ()  # the world's spawn overrides (a jittered start)


def _known_for(plan, category: str, position, policy) -> str | None:
    from ..exploration.reproduce import gap

    if position is None:
        return None
    near = [(gap(k.position, tuple(position), category), k.trace_id) for k in plan.known if k.category == category]
    best = min(near, default=None)
    within = max(_KNOWN_WITHIN_M, policy.merge_share * policy.length(category))
    return best[1] if best is not None and best[0] <= within else None


def _subplan(plan, ids: set[str]):
    chosen = tuple(k for k in plan.known if k.trace_id in ids)
    return replace(plan, known=chosen, context=tuple(k for k in plan.known if k.trace_id not in ids), discover=False)


def _named_for(views: tuple[tuple[str, float, float], ...], xz: tuple[float, float],
               trace: TraceEvidence | None) -> tuple[tuple[str, float, float], ...]:
    """A known object's views (side, camera x, z) with their sides named as the diff's baseline
    trace names them (the plan may have kept another estimate of the object as its primary,
    with another front): a finding's sides are that trace's names."""
    from ..sides import stands_named_from

    names = stands_named_from(views, xz, trace.front_deg if trace is not None else None)
    return tuple((names.get(s, s), x, z) for s, x, z in views)


def plan_checks(report: DiffReport) -> tuple[list[Check], dict[str, object]]:
    """Which findings can be re-checked, on which known object of which run, and per run the plan
    of just those objects (the run's others kept as context: a detection nearer one of them is
    that one)."""
    from ..exploration.plan import plan_from_run

    plans = {"baseline": plan_from_run(report.base.folder), "candidate": None}
    checks: list[Check] = []
    for i, f in enumerate(report.findings):
        if f.category not in _CHECKED or (f.category == "lost_view" and not f.flagged):
            continue
        if f.category == "added":
            if plans["candidate"] is None:
                plans["candidate"] = plan_from_run(report.cand.folder)
            k = _known_for(plans["candidate"], f.object_category, f.cand_position, report.policy)
            run = "candidate"
        else:
            k = _known_for(plans["baseline"], f.object_category, f.base_position, report.policy)
            run = "baseline"
        if k is not None:
            known = next(o for o in plans[run].known if o.trace_id == k)
            views = known.views if run != "baseline" else _named_for(known.views, known.xz,
                                                                     report.baseline_trace(f.baseline))
            checks.append(Check(i, k, run, views))
        swapped = f.category == "wrong_object" and f.candidate_category and f.candidate_category != f.object_category
        if (swapped or f.category == "moved") and f.cand_position is not None:
            # what it was matched to: was that there in the baseline's version too (then nothing was
            # swapped or moved: the object is gone, and another stands there or about)?
            if plans["candidate"] is None:
                plans["candidate"] = plan_from_run(report.cand.folder)
            p = _known_for(plans["candidate"], f.candidate_category or f.object_category, f.cand_position,
                           report.policy)
            if p is not None:
                checks.append(Check(i, p, "candidate", partner=True))
    subplans = {}
    for run in ("baseline", "candidate"):
        ids = {c.known for c in checks if c.run == run}
        if ids:
            subplans[run] = _subplan(plans[run], ids)
    return checks, subplans


def app_of(run_folder: str | Path) -> str:
    """The app a run explored (its run record's ``appId``), for a re-check of that version."""
    from ..ekb import load
    from ..errors import RunFolderError

    app = str(load(run_folder).run.get("appId", ""))
    if not app:
        raise RunFolderError(str(run_folder), "its run records no appId: name the app (--base-app / --cand-app)")
    return app


def budget_for(plan) -> int:
    return RECHECK_FIXED_STEPS + RECHECK_STEPS_PER_OBJECT * len(plan.known)


def observed(folder: str | Path, plan) -> dict[str, Seen]:
    """Per known object of ``plan``, what the re-check run in ``folder`` made of it: its outcome and
    the run's documented trace of its category nearest its place (its own, or the group's member
    that covered it)."""
    from ..ekb import load
    from ..exploration.reproduce import gap

    folder = Path(folder)
    outcomes = json.loads((folder / "recheck.json").read_text())["outcomes"]
    run = read_run(load(folder))
    out = {}
    for k in plan.known:
        docs = [t for t in run.traces if t.documented and t.category == k.category]
        near = min(docs, key=lambda t: gap(t.position, k.position, k.category), default=None)
        if near is not None and gap(near.position, k.position, k.category) > max(k.near_m, k.same_m):
            near = None
        outcome = outcomes.get(k.trace_id, "")
        lost_at = min((gap(t.position, k.position, k.category) for t in run.traces
                       if not t.documented and t.category == k.category), default=None) if outcome == "lost" else None
        out[k.trace_id] = Seen(outcome, near, lost_at)
    return out


def _refuted(f: Finding, why: str) -> Finding:
    return replace(f, category="refuted", flagged=False, evidence=f"{f.category} refuted by a re-check: {why} "
                                                                  f"(the diff said: {f.evidence})")


def _held(f: Finding, why: str, **changes) -> Finding:
    return replace(f, flagged=True, evidence=f"{f.evidence} [re-checked: {why}]", **changes)


def _reason(seen: Seen) -> str:
    t = seen.trace
    if t is None:
        return seen.outcome or "not looked at"
    failures = "; ".join(d for k, d in t.failures if k != "missing_view")
    return t.expected_reason or t.recovery_reason or failures or "not re-taken"


def _from_stand(seen: Seen, side: str, views: tuple[tuple[str, float, float], ...]) -> bool:
    """Did the re-check take a confirmed view of the object from where the known run's view of
    ``side`` was taken (whatever side the re-check read it as: the stands are the same, the
    labels come from each run's own estimate of the object's front)? Where the known views carry
    no stands, the side's label decides."""
    stands = [(x, z) for s, x, z in views if s == side]
    if seen.trace is None:
        return False
    if not stands:
        return side in seen.sides
    return any(v.confirmed and v.camera is not None and
               any(math.dist((v.camera[0], v.camera[1]), p) <= _SAME_STAND_M for p in stands)
               for v in seen.trace.views)


_STAND = re.compile(r"^(\w+) view from its known stand \((-?[\d.]+),(-?[\d.]+)\): (.*)$")


def stand_of(kind: str, detail: str) -> tuple[str, float, float, str] | None:
    """A re-check's record of a known stand that gave no view (``blocked``: no way to it;
    ``occluded``: the object hidden from it; :func:`exploreai.exploration.revisit.stand_failure`):
    side, stand x, z and why; None for any other failure."""
    m = _STAND.match(detail) if kind in ("blocked", "occluded") else None
    return (m[1], float(m[2]), float(m[3]), m[4]) if m else None


def _refusal(seen: Seen, side: str, views: tuple[tuple[str, float, float], ...]) -> str:
    """Why the re-check took no view from where the known run's view of ``side`` was taken: its
    record of that stand (no way there, hidden from there), else ''."""
    if seen.trace is None:
        return ""
    stands = [(x, z) for s, x, z in views if s == side]
    for kind, detail in seen.trace.failures:
        rec = stand_of(kind, detail)
        if rec and any(math.dist(rec[1:3], p) <= _SAME_STAND_M for p in stands):
            return rec[3]
    return ""


def _judge_noise(f: Finding, own: Seen, other: Seen, views) -> Finding:
    """A ``not_captured`` note: a lost view where the candidate's version shuts off the stand the
    baseline's version still shows the side from; else the note, with what the re-check saw."""
    shown = tuple(s for s in ANGLES if s in f.sides and _from_stand(own, s, views))
    if not shown or not other.present:
        what = "not shown again by the baseline's version" if not shown else "not found by the candidate's version"
        return replace(f, evidence=f"{f.evidence} [re-checked: {what} from its stands]")
    why = {s: _refusal(other, s, views) for s in shown if not _from_stand(other, s, views)}
    lost = tuple(s for s in shown if why.get(s))
    if not lost:
        return replace(f, evidence=f"{f.evidence} [re-checked: nothing shuts its stands off in the candidate's version]")
    reasons = "; ".join(f"{s}: {why[s]}" for s in lost)
    return _held(replace(f, category="lost_view", evidence=f"{', '.join(lost)} held reachable by the candidate's run "
                                                            f"and not captured"),
                 f"{', '.join(lost)} re-taken in the baseline's version from its stands; in the candidate's: "
                 f"{reasons}", sides=lost)


def _judge_one(f: Finding, own: Seen, other: Seen, policy, views: tuple[tuple[str, float, float], ...] = (),
               partner: tuple[Seen, Seen] | None = None) -> Finding:
    """``own``: the object in the version its run explored (the baseline's for a baseline object,
    the candidate's for an added one); ``other``: in the other version; ``views``: the known
    object's views (side, camera x, z), where a lost side's stand is; ``partner``: what a swap was
    matched to, in the candidate's version and in the baseline's."""
    if other.outcome in ("", "not_reached"):  # not looked at in time: the diff's word stands
        return replace(f, evidence=f"{f.evidence} [not re-checked: the re-check's budget ran out]")
    if other.outcome in ("confirmed", "covered") and other.trace is None:  # found, its trace elsewhere
        return replace(f, evidence=f"{f.evidence} [not re-checked: the other version's re-check found it but "
                                   f"documented it away from its place]")
    if f.category == "added":
        if not own.present:
            return _refuted(f, f"the candidate's version does not show it again from the stands it was seen from "
                               f"({own.outcome})")
        if other.present or other.outcome in ("moved", "lost"):  # lost: one of its kind there, not made out up close
            return _refuted(f, "the baseline's version shows one there too, looked at from the candidate's stands "
                               f"({other.outcome})")
        if other.outcome == "missing":
            return _held(f, "shown again by the candidate's version; none in the baseline's, looked at from there")
        return replace(f, evidence=f"{f.evidence} [not re-checked: the baseline's version gave no way there]")
    if f.category == "not_captured":
        return _judge_noise(f, own, other, views)
    if not own.present:
        return _refuted(f, f"the baseline's version itself does not show it again from its stands ({own.outcome})")
    if f.category in _GONE:
        if other.present:
            return _refuted(f, "the candidate's version shows it from the baseline's stands")
        if other.outcome in ("moved", "lost"):  # one of its kind found about its place: not gone
            return _refuted(f, f"the candidate's version shows a {f.object_category} about its place "
                               f"({other.outcome}: found {'further off' if other.outcome == 'moved' else 'and not made out up close'})")
        if other.outcome == "unreachable":
            return _held(f, "the baseline's version shows it from its stands; the candidate's gives no way there",
                         category="unreachable")
        return _held(f, f"the baseline's version shows it from its stands; the candidate's does not "
                        f"({other.outcome})", category="missing" if other.outcome == "missing"
                     else ("missing" if f.category == "not_checked" else f.category))
    if f.category == "wrong_object":
        if f.candidate_category and f.candidate_category != f.object_category:
            if other.outcome in ("moved", "lost"):
                return _refuted(f, f"the candidate's version shows a {f.object_category} about its place ({other.outcome})")
            if other.outcome == "unreachable":
                there, before = partner or (Seen(""), Seen(""))
                if there.present and before.outcome == "missing":
                    # the new object stands on the old one's place (a truck where a car was hides it)
                    return _held(f, f"the baseline's version shows the {f.object_category}; the candidate's shows the "
                                    f"{f.candidate_category} on its place, which the baseline's does not")
                # what stands there hides it or shuts the way (a barrier taken for an object)
                return _held(f, f"the baseline's version shows the {f.object_category}; in the candidate's its place "
                                f"cannot be reached or is hidden", category="unreachable")
            if other.present:
                return _refuted(f, f"the candidate's version shows the {f.object_category} from the baseline's stands")
            return _held(f, f"the baseline's version shows the {f.object_category}, the candidate's none "
                            f"({other.outcome})")
        if not other.present:
            return _held(f, f"the candidate's version does not show it from the baseline's stands ({other.outcome})")
        look, per = appearance(own.trace, other.trace)
        if look is None:
            return replace(f, evidence=f"{f.evidence} [not re-checked: no side re-taken in both versions]")
        sides = ", ".join(f"{s} {v:.2f}" for s, v in per)
        if look > policy.signature:
            return _held(f, f"from the same stands the views still differ: {look:.2f} > {policy.signature:.2f} ({sides})")
        return _refuted(f, f"from the same stands the views agree: {look:.2f} <= {policy.signature:.2f} ({sides})")
    if f.category == "moved":
        if other.present:
            return _refuted(f, "the candidate's version shows it at its baseline place")
        if other.outcome == "lost" and other.lost_at_m is not None and \
                other.lost_at_m <= policy.move_tolerance(f.object_category):
            # one of its kind found at its old place (within the move tolerance), not made out up close
            return _refuted(f, f"the candidate's version shows a {f.object_category} at its baseline place "
                               f"({other.lost_at_m:.1f} m off; found and not made out up close)")
        if other.outcome == "unreachable":
            return _refuted(f, "the candidate's re-check could not look at its baseline place")
        return _held(f, f"the candidate's version does not show it at its baseline place ({other.outcome})")
    # lost_view: the sides the baseline's version still shows and the candidate's does not
    shown = tuple(s for s in ANGLES if s in f.sides and _from_stand(own, s, views))
    if not shown:
        return _refuted(f, f"the baseline's version does not show {', '.join(f.sides)} again from its stand")
    if other.outcome == "unreachable":  # the candidate run documented it; no way to its stands now
        return _held(f, f"{', '.join(shown)} re-taken in the baseline's version from its stands; the candidate's "
                        f"gives no way to them ({_reason(other)})", sides=shown)
    if not other.present:
        return _refuted(f, f"the candidate's re-check did not find the object to look at its sides ({other.outcome})")
    lost = tuple(s for s in shown if not _from_stand(other, s, views))
    if not lost:
        return _refuted(f, f"{', '.join(shown)} shown again by the candidate's version from the baseline's stands")
    refusals = "; ".join(f"{s}: {r}" for s in lost if (r := _refusal(other, s, views)))
    why = f"{', '.join(lost)} re-taken in the baseline's version from its stands, not in the candidate's " \
          f"({refusals or _reason(other)})"
    return _held(f, why, sides=lost)


def judge(report: DiffReport, checks: list[Check], seen: dict[tuple[str, str], dict[str, Seen]],
          folders: tuple[str, ...] = ()) -> DiffReport:
    """The report with each re-checked finding held (its evidence extended), re-categorised from
    the re-check, or refuted. ``seen[(run, app)]``: per known id, what the re-check of ``run``'s
    objects made of it in ``app`` ("baseline" or "candidate" version)."""
    findings = list(report.findings)
    partners = {c.finding: c for c in checks if c.partner}
    for c in checks:
        if c.partner:
            continue
        own_app = "baseline" if c.run == "baseline" else "candidate"
        other_app = "candidate" if own_app == "baseline" else "baseline"
        own = seen.get((c.run, own_app), {}).get(c.known, Seen(""))
        other = seen.get((c.run, other_app), {}).get(c.known, Seen(""))
        if own.outcome in ("", "not_reached"):
            findings[c.finding] = replace(findings[c.finding], evidence=f"{findings[c.finding].evidence} "
                                                                       "[not re-checked: the re-check's budget ran out]")
            continue
        p = partners.get(c.finding)
        there = seen.get(("candidate", "candidate"), {}).get(p.known, Seen("")) if p is not None else Seen("")
        before = seen.get(("candidate", "baseline"), {}).get(p.known, Seen("")) if p is not None else Seen("")
        findings[c.finding] = _judge_one(findings[c.finding], own, other, report.policy, c.views,
                                         (there, before) if p is not None else None)
        f = findings[c.finding]
        if p is not None and f.flagged and f.category in ("wrong_object", "moved") and "[re-checked:" in f.evidence:
            if there.present and before.present:
                what = "swapped" if f.category == "wrong_object" else "moved"
                findings[c.finding] = replace(f, category="missing", evidence=(
                    f"{f.evidence} [and the {f.candidate_category or f.object_category} it was matched to stood "
                    f"there in the baseline's version too: nothing {what}, the {f.object_category} is gone]"))
    return replace(report, findings=tuple(findings), rechecks=tuple(folders))


def jobs_for(report: DiffReport, base_app: str, cand_app: str, out: str | Path, seed: int = 0,
             spawn: dict | None = None) -> tuple[list[Check], list[tuple[tuple[str, str], RecheckJob]]]:
    """The re-check runs a report needs: per run with findings to re-check, its objects in both
    versions (seeds ``seed`` and ``seed + 1``: two starts, as two testers would make)."""
    checks, plans = plan_checks(report)
    jobs = []
    apps = {"baseline": base_app, "candidate": cand_app}
    for n, (run, plan) in enumerate(sorted(plans.items())):
        for m, (which, app) in enumerate(sorted(apps.items())):
            jobs.append(((run, which), RecheckJob(app, plan, str(Path(out) / f"{run}-objects-in-{which}"),
                                                  budget_for(plan), seed + 2 * n + m,
                                                  tuple(sorted((spawn or {}).items())))))
    return checks, jobs


def finish(report: DiffReport, checks: list[Check], jobs: list[tuple[tuple[str, str], RecheckJob]]) -> DiffReport:
    seen = {key: observed(job.out, job.plan) for key, job in jobs}
    return judge(report, checks, seen, tuple(job.out for _, job in jobs))


def recheck_summary(report: DiffReport) -> dict[str, int]:
    """How many findings the re-check held and refuted."""
    held = sum(1 for f in report.findings if f.flagged and "[re-checked:" in f.evidence)
    refuted = sum(1 for f in report.findings if f.category == "refuted")
    unchecked = sum(1 for f in report.findings if f.flagged and "[not re-checked" in f.evidence)
    return {"held": held, "refuted": refuted, "not_rechecked": unchecked}
