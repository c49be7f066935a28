"""DiffEKBs (the paper's Algorithm 3): each baseline object's fate in the candidate run.

For every documented baseline trace (one with a confirmed view) the best candidate trace is
found (:mod:`.match`), then:

- none: **missing** when the candidate looked at its place from as near as the baseline first
  saw it and documented nothing there, **unreachable** when no candidate frame faced it
  (the place was never reached: a passage blocked on the way), or, when the candidate has only
  an unconfirmed candidate there, whatever that candidate's failure says (a path that failed:
  unreachable; the target not found up close: missing);
- another category, or the same category with a different appearance on the sides both runs
  saw: **wrong_object**;
- a shift beyond the tolerance: **moved**;
- a side the baseline confirmed that the candidate's own capture policy holds unreachable (a
  wall, a barrier): **lost_view**, with the candidate's reason. A side the candidate held
  reachable and just did not capture is exploration noise: it is noted (``not_captured``),
  never flagged.

Candidate traces left over with a confirmed view are **added**. A second trace of an object
that is matched already (a run may document an object twice) is a duplicate, noted only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..sides import ANGLES
from .match import appearance, assign, assign_far, distance, merge_duplicates, swap_distance
from .policy import Tolerance
from .traces import RunEvidence, TraceEvidence

__all__ = ["Finding", "diff_runs"]


@dataclass(frozen=True)
class Finding:
    """One regression (or, with ``flagged`` False, a note that is not one)."""

    category: str  # missing | added | wrong_object | moved | unreachable | lost_view (notes: not_captured,
    #                duplicate, not_checked, unconfirmed)
    object_category: str
    baseline: str  # baseline trace id ('' for added)
    candidate: str  # candidate trace id ('' for missing / unreachable without a candidate)
    evidence: str
    flagged: bool = True
    sides: tuple[str, ...] = ()
    base_position: tuple[float, float, float] | None = None
    cand_position: tuple[float, float, float] | None = None
    distance_m: float | None = None
    appearance: float | None = None
    candidate_category: str = ""


def _absent(b: TraceEvidence, cand: RunEvidence, leftovers: list[TraceEvidence], used: set[str],
            policy: Tolerance) -> Finding:
    """A baseline object with no documented candidate: missing or unreachable, and why. An
    unconfirmed candidate trace at its place explains one baseline object at most (``used``)."""
    near = [c for c in leftovers if c.trace_id not in used and policy.same_kind(c.category, b.category)
            and distance(b, c) <= policy.move_tolerance(b.category)]
    base = dict(object_category=b.category, baseline=b.trace_id, base_position=b.position)
    if near:
        c = min(near, key=lambda c: distance(b, c))
        used.add(c.trace_id)
        kinds = {k for k, _ in c.failures}
        detail = "; ".join(d for _, d in c.failures) or c.status
        at = dict(candidate=c.trace_id, cand_position=c.position)
        if "target_lost" in kinds or "no_confirmation" in kinds:  # it walked there: nothing up close
            return Finding("missing", evidence=f"the candidate walked to a {c.category} seen here and did not find it "
                                               f"up close ({detail})", **at, **base)
        if kinds & {"path_failure", "blocked"} or c.path_outcome == "blocked":
            return Finding("unreachable", evidence=f"the candidate saw a {c.category} here but could not walk to it "
                                                   f"({detail})", **at, **base)
        if "budget_exhausted" in kinds:  # the run ended first: nothing was checked
            return Finding("not_checked", flagged=False, evidence=f"the candidate saw a {c.category} here; its budget "
                                                                  f"ran out before it walked there ({detail})",
                           **at, **base)
        return Finding("missing", evidence=f"the candidate's {c.category} seen here was never confirmed ({detail})",
                       **at, **base)
    reach = max(b.seen_from_m, policy.look_min_m)
    seen = cand.looked_at(b.xz, reach)
    if seen is None:
        return Finding("unreachable", candidate="",
                       evidence=f"no candidate frame faced its place within {reach:.1f} m "
                                f"(the baseline saw it from {b.seen_from_m:.1f} m): the place was not reached",
                       **base)
    return Finding("missing", candidate="",
                   evidence=f"the candidate faced its place from {seen:.1f} m and documented no {b.category}", **base)


def _compare(b: TraceEvidence, c: TraceEvidence, policy: Tolerance) -> list[Finding]:
    c = c.named_as(b)  # its sides as the baseline names them: each run took the front from its own estimate
    d = distance(b, c) if policy.same_kind(b.category, c.category) else swap_distance(b, c)
    look, per_side = appearance(b, c)
    common = dict(object_category=b.category, baseline=b.trace_id, candidate=c.trace_id, base_position=b.position,
                  cand_position=c.position, distance_m=round(d, 3), candidate_category=c.category,
                  appearance=None if look is None else round(look, 3))
    out = []
    if not policy.same_kind(b.category, c.category):
        out.append(Finding("wrong_object", evidence=f"a {c.category} stands where the baseline had a {b.category} "
                                                    f"({d:.2f} m away)", **common))
    elif look is not None and len(per_side) >= policy.min_common_sides and look > policy.signature:
        sides = ", ".join(f"{s} {v:.2f}" for s, v in per_side)
        out.append(Finding("wrong_object", sides=tuple(s for s, _ in per_side),
                           evidence=f"the {b.category} looks different: appearance distance {look:.2f} > "
                                    f"{policy.signature:.2f} ({sides})", **common))
    dx, dz = c.position[0] - b.position[0], c.position[2] - b.position[2]
    tol = policy.move_tolerance(b.category)
    if math.hypot(dx, dz) > tol:  # along the floor: a trace's height is an estimate from its boxes
        out.append(Finding("moved", evidence=f"moved {math.hypot(dx, dz):.2f} m (by {dx:+.2f}, {dz:+.2f}) beyond "
                                             f"the {tol:.2f} m tolerance", **common))
    if not c.documented:
        return out  # no side to compare (the leftovers pass handles unconfirmed candidates)
    reachable = set(b.expected) if b.expected else set(ANGLES)
    gone = [s for s in ANGLES if s in b.confirmed & reachable and s not in c.confirmed]
    lost = [s for s in gone if (c.expected or c.has_policy) and s not in c.expected]
    noise = [s for s in gone if s not in lost]
    if lost:
        # an object swapped or moved has other sides to show: its lost sides follow from that change
        primary = bool(out)
        out.append(Finding("lost_view", sides=tuple(lost), flagged=not primary,
                           evidence=("with the change above, " if primary else "")
                           + f"{', '.join(lost)} no longer reachable: {c.expected_reason or 'not expected'}"
                           + _renamed(c), **common))
    if noise:
        why = c.recovery_reason or "; ".join(dt for k, dt in c.failures if k == "missing_view") or c.status
        out.append(Finding("not_captured", flagged=False, sides=tuple(noise),
                           evidence=f"{', '.join(noise)} held reachable by the candidate but not captured ({why}): "
                                    f"exploration noise, not a regression" + _renamed(c), **common))
    return out


def _renamed(c: TraceEvidence) -> str:
    """Where the candidate named the sides from another front: how its names read in the baseline's."""
    names = dict(c.renamed)
    return f" (the candidate took the front elsewhere: its front is the baseline's {names['front']})" \
        if names.get("front", "front") != "front" else ""


def diff_runs(base: RunEvidence, cand: RunEvidence, policy: Tolerance = Tolerance()) -> list[Finding]:
    """Every finding of ``cand`` against ``base`` (regressions and notes), baseline order."""
    b_docs, b_dups = merge_duplicates([t for t in base.traces if t.documented], policy)
    c_docs, c_dups = merge_duplicates([t for t in cand.traces if t.documented], policy)
    pairs = assign(b_docs, c_docs, policy)
    b_paired, c_paired = {i for i, _ in pairs}, {j for _, j in pairs}
    b_left = [i for i in range(len(b_docs)) if i not in b_paired]
    c_left = [j for j in range(len(c_docs)) if j not in c_paired]
    far = assign_far([b_docs[i] for i in b_left], [c_docs[j] for j in c_left], policy)
    pairs += [(b_left[i], c_left[j]) for i, j in far]
    matched_c = {c_docs[j].trace_id for _, j in pairs}
    partner = {b_docs[i].trace_id: c_docs[j] for i, j in pairs}
    leftovers = [t for t in cand.traces if not t.documented]
    used: set[str] = set()
    out: list[Finding] = []
    for run, dups, side in ((base, b_dups, "baseline"), (cand, c_dups, "candidate")):
        for dup, kept in dups:
            t = run.trace(dup)
            ids = (dup, "") if side == "baseline" else ("", dup)
            out.append(Finding("duplicate", t.category, *ids, flagged=False, base_position=t.position if ids[0] else None,
                               cand_position=t.position if ids[1] else None,
                               evidence=f"a second {side} trace of the {t.category} {kept} (merged into it)"))
    for b in b_docs:
        if b.trace_id in partner:
            out += _compare(b, partner[b.trace_id], policy)
            continue
        out.append(_absent(b, cand, leftovers, used, policy))
    for c in c_docs:
        if c.trace_id in matched_c:
            continue
        reach = max(c.seen_from_m, policy.look_min_m)
        seen = base.looked_at(c.xz, reach)
        where = f"the baseline faced this place from {seen:.1f} m" if seen is not None else \
            "the baseline never faced this place"
        out.append(Finding("added", c.category, "", c.trace_id, cand_position=c.position,
                           evidence=f"a {c.category} with no baseline counterpart ({where})"))
    return out
