"""Match a candidate run's traces to a baseline's: optimal assignment by category, position and
appearance (the paper's DiffEKBs, line 1: the black box gives no stable ids).

Pairs are made in stages (unchanged, swapped, moved: :func:`assign`), each an optimal
assignment whose cost is the pair's distance in 3-D (stacked bottles share x and z) plus their
appearance distance on the sides both runs saw (it breaks ties between neighbours of one
category); a pair outside a stage's bounds is not allowed, and within them as many pairs are
made as can be.
"""

from __future__ import annotations

import math

import numpy as np

from ..perception.signature import SIGNATURE_SIZE, signature_distance
from .policy import Tolerance
from .traces import TraceEvidence

__all__ = ["appearance", "distance", "swap_distance", "assign"]

_FORBIDDEN = 1e6
_APPEARANCE_WEIGHT_M = 1.0  # a full appearance difference costs as much as a 1 m shift


def distance(a: TraceEvidence, b: TraceEvidence) -> float:
    """Distance in metres between two traces' estimates, height included."""
    return math.dist(a.position, b.position)


def appearance(a: TraceEvidence, b: TraceEvidence) -> tuple[float | None, tuple[tuple[str, float], ...]]:
    """The mean signature distance over the sides both traces confirmed (None when they share
    no side with a signature), and each side's distance; ``b``'s sides named as ``a`` names
    them (:meth:`~.traces.TraceEvidence.named_as`), so like is compared with like."""
    b = b.named_as(a)
    per = []
    for side in sorted(a.confirmed & b.confirmed):
        va, vb = a.view(side), b.view(side)
        if va and vb and len(va.signature) == SIGNATURE_SIZE and len(vb.signature) == SIGNATURE_SIZE:
            per.append((side, signature_distance(np.array(va.signature), np.array(vb.signature))))
    if not per:
        return None, ()
    return float(np.mean([d for _, d in per])), tuple(per)


def swap_distance(a: TraceEvidence, b: TraceEvidence) -> float:
    """Distance between two traces of different categories: along the floor, plus the height
    difference their typical heights do not explain (a trace's height is its seen centre's: a
    car where a building stood is some 5 m lower; a glass where a bottle stood on a shelf is not)."""
    from ..perception.tracking import HEIGHT_PRIOR_M

    expected = abs(HEIGHT_PRIOR_M.get(a.category, 0.8) - HEIGHT_PRIOR_M.get(b.category, 0.8)) / 2
    floor = math.dist(a.xz, b.xz)
    return floor + max(0.0, abs(a.position[1] - b.position[1]) - expected)


def _stage_cost(b: TraceEvidence, c: TraceEvidence, policy: Tolerance, stage: str) -> float:
    same = policy.same_kind(b.category, c.category)
    d = distance(b, c) if same else swap_distance(b, c)
    if stage == "same":  # unchanged: one kind, within the tolerance
        ok = same and d <= policy.move_tolerance(b.category)
    elif stage == "swap":  # another category at the same spot
        ok = not same and d <= max(policy.swap_m, policy.move_share * policy.length(b.category))
    else:  # "moved": one kind, further than the tolerance, and not looking like another asset
        ok = same and d <= policy.match_m
    if not ok:
        return _FORBIDDEN
    look, _ = appearance(b, c)
    if stage == "moved" and look is not None and look > policy.signature:
        return _FORBIDDEN
    return d + _APPEARANCE_WEIGHT_M * (look or 0.0)


def _optimal(base, cand, cost_of) -> list[tuple[int, int]]:
    from scipy.optimize import linear_sum_assignment

    if not base or not cand:
        return []
    cost = np.array([[cost_of(b, c) for c in cand] for b in base], dtype=float)
    rows, cols = linear_sum_assignment(cost)
    return [(int(i), int(j)) for i, j in zip(rows, cols) if cost[i, j] < _FORBIDDEN]


def assign(base: list[TraceEvidence], cand: list[TraceEvidence], policy: Tolerance) -> list[tuple[int, int]]:
    """Index pairs (baseline, candidate), made in stages, each an optimal assignment among the
    traces still unmatched: the same kind within the tolerance (unchanged) first, then another
    category at the same spot (swapped), then the same kind within reach (moved). The plainest
    reading wins: a neighbour is never taken for a moved object while its own is there."""
    pairs: list[tuple[int, int]] = []
    for stage in ("same", "swap", "moved"):
        b_paired, c_paired = {p for p, _ in pairs}, {q for _, q in pairs}
        b_left = [i for i in range(len(base)) if i not in b_paired]
        c_left = [j for j in range(len(cand)) if j not in c_paired]
        found = _optimal([base[i] for i in b_left], [cand[j] for j in c_left],
                         lambda b, c, s=stage: _stage_cost(b, c, policy, s))
        pairs += [(b_left[i], c_left[j]) for i, j in found]
    return sorted(pairs)


def assign_far(base: list[TraceEvidence], cand: list[TraceEvidence], policy: Tolerance) -> list[tuple[int, int]]:
    """Among traces left unmatched, the one baseline and the one candidate trace of a category
    (no other of that category left on either side) that look alike on the sides both saw
    (appearance within the policy's signature distance), however far apart: an object that
    moved across the room, not one removed and another added. Where several are left, which
    went where is a guess: they stay missing and added."""
    def alone(t: TraceEvidence, pool: list[TraceEvidence]) -> bool:
        return sum(policy.same_kind(t.category, o.category) for o in pool) == 1

    def cost(b: TraceEvidence, c: TraceEvidence) -> float:
        look, _ = appearance(b, c)
        ok = policy.same_kind(b.category, c.category) and alone(b, base) and alone(c, cand) \
            and look is not None and look <= policy.signature
        return distance(b, c) if ok else _FORBIDDEN

    return _optimal(base, cand, cost)


def _radius(a: TraceEvidence, b: TraceEvidence, policy: Tolerance) -> float:
    """How near two traces of one kind must be to be one object: a share of its typical length
    (a bus documented from both ends), at least 0.3 m, so neighbours in a row (chairs round a
    table, bottles on a shelf) stay apart."""
    return max(0.3, policy.merge_share * policy.length(a.category))


def merge_duplicates(traces: list[TraceEvidence], policy: Tolerance) -> tuple[list[TraceEvidence], list[tuple[str, str]]]:
    """One trace per object: a run that documented an object twice (from two sweeps) keeps the
    better-documented trace, with the sides the other confirmed added to it. Returns the kept
    traces and ``(duplicate, kept)`` id pairs."""
    from dataclasses import replace

    from ..sides import ANGLES

    order = sorted(traces, key=lambda t: (-len(t.confirmed), t.status != "completed", t.trace_id))
    clusters: list[list[TraceEvidence]] = []
    for t in order:
        home = next((c for c in clusters if policy.same_kind(c[0].category, t.category)
                     and distance(c[0], t) <= _radius(c[0], t, policy)), None)
        if home is None:
            clusters.append([t])
        else:
            home.append(t)
    kept, dups = [], []
    for c in clusters:
        o = c[0]
        c = [o] + [t.named_as(o) for t in c[1:]]  # a second estimate can take the front elsewhere
        extra, seen = [], set(o.confirmed)
        for t in c[1:]:
            for v in t.views:
                if v.confirmed and v.angle not in seen:
                    extra.append(v)
                    seen.add(v.angle)
            dups.append((t.trace_id, o.trace_id))
        expected = tuple(a for a in ANGLES if any(a in t.expected for t in c))
        # where the object is: the mean of its traces (each saw part of it)
        centre = tuple(float(np.mean([t.position[k] for t in c])) for k in range(3))
        kept.append(replace(o, views=o.views + tuple(extra), expected=expected, position=centre)
                    if len(c) > 1 else o)
    return sorted(kept, key=lambda t: t.trace_id), dups
