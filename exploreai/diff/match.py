"""Match a candidate run's traces to a baseline's: optimal assignment by category, position and
appearance (the paper's DiffEKBs, line 1: the black box gives no stable ids).

The cost of pairing a baseline trace with a candidate trace is their distance in 3-D (stacked
bottles share x and z), plus a fraction of their appearance distance on the sides both runs
saw (it breaks ties between neighbours of one category), plus a penalty when the categories
differ; a pair beyond the policy's reach is not allowed. Leaving a trace unmatched costs the
reach, so a pair is made whenever it is cheaper than calling one object missing and another
added.
"""

from __future__ import annotations

import math

import numpy as np

from ..perception.signature import SIGNATURE_SIZE, signature_distance
from .policy import Tolerance
from .traces import TraceEvidence

__all__ = ["appearance", "distance", "assign"]

_FORBIDDEN = 1e6
_APPEARANCE_WEIGHT_M = 1.0  # a full appearance difference costs as much as a 1 m shift


def distance(a: TraceEvidence, b: TraceEvidence) -> float:
    """Distance in metres between two traces' estimates, height included."""
    return math.dist(a.position, b.position)


def appearance(a: TraceEvidence, b: TraceEvidence) -> tuple[float | None, tuple[tuple[str, float], ...]]:
    """The mean signature distance over the sides both traces confirmed (None when they share
    no side with a signature), and each side's distance."""
    per = []
    for side in sorted(a.confirmed & b.confirmed):
        va, vb = a.view(side), b.view(side)
        if va and vb and len(va.signature) == SIGNATURE_SIZE and len(vb.signature) == SIGNATURE_SIZE:
            per.append((side, signature_distance(np.array(va.signature), np.array(vb.signature))))
    if not per:
        return None, ()
    return float(np.mean([d for _, d in per])), tuple(per)


def _stage_cost(b: TraceEvidence, c: TraceEvidence, policy: Tolerance, stage: str) -> float:
    d = distance(b, c)
    same = policy.same_kind(b.category, c.category)
    if stage == "same":  # unchanged: one kind, within the tolerance
        ok = same and d <= policy.move_m
    elif stage == "swap":  # another category at the same spot
        ok = not same and d <= policy.swap_m
    else:  # "moved": one kind, further than the tolerance
        ok = same and d <= policy.match_m
    if not ok:
        return _FORBIDDEN
    look, _ = appearance(b, c)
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
        b_left = [i for i in range(len(base)) if i not in {p for p, _ in pairs}]
        c_left = [j for j in range(len(cand)) if j not in {q for _, q in pairs}]
        found = _optimal([base[i] for i in b_left], [cand[j] for j in c_left],
                         lambda b, c, s=stage: _stage_cost(b, c, policy, s))
        pairs += [(b_left[i], c_left[j]) for i, j in found]
    return sorted(pairs)


def assign_far(base: list[TraceEvidence], cand: list[TraceEvidence], policy: Tolerance) -> list[tuple[int, int]]:
    """Among traces left unmatched, pairs of one category that look alike on the sides both saw
    (appearance within the policy's signature distance), however far apart: an object that
    moved across the room, not one removed and another added. Nearest first (optimal)."""
    def cost(b: TraceEvidence, c: TraceEvidence) -> float:
        look, _ = appearance(b, c)
        ok = policy.same_kind(b.category, c.category) and look is not None and look <= policy.signature
        return distance(b, c) if ok else _FORBIDDEN

    return _optimal(base, cand, cost)


def _radius(a: TraceEvidence, b: TraceEvidence, policy: Tolerance) -> float:
    """How near two traces of one kind must be to be one object: half the larger one's width
    (a table documented twice from two sides), at least 0.3 m, at most the move tolerance, so
    neighbours in a row (chairs round a table, bottles on a shelf) stay apart."""
    return min(policy.move_m, max(0.3, max(a.width_m, b.width_m) / 2))


def merge_duplicates(traces: list[TraceEvidence], policy: Tolerance) -> tuple[list[TraceEvidence], list[tuple[str, str]]]:
    """One trace per object: a run that documented an object twice (from two sweeps) keeps the
    better-documented trace, with the sides the other confirmed added to it. Returns the kept
    traces and ``(duplicate, kept)`` id pairs."""
    from dataclasses import replace

    from ..sides import ANGLES

    order = sorted(traces, key=lambda t: (-len(t.confirmed), t.status != "completed", t.trace_id))
    kept: list[TraceEvidence] = []
    dups: list[tuple[str, str]] = []
    for t in order:
        home = next((k for k, o in enumerate(kept) if policy.same_kind(o.category, t.category)
                     and distance(o, t) <= _radius(o, t, policy)), None)
        if home is None:
            kept.append(t)
            continue
        o = kept[home]
        extra = tuple(v for v in t.views if v.confirmed and v.angle not in o.confirmed)
        expected = tuple(a for a in ANGLES if a in set(o.expected) | set(t.expected))
        kept[home] = replace(o, views=o.views + extra, expected=expected)
        dups.append((t.trace_id, o.trace_id))
    return sorted(kept, key=lambda t: t.trace_id), dups
