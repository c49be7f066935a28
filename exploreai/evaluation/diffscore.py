"""A diff scored against injected ground truth: per-category TP / FP / FN in the paper's table shape.

Each expected regression of an injection's ground truth (``exploreai inject``: category, object,
position) is a true positive when the diff flagged that category within ``tolerance_m`` (or half
the object's length, where longer: the audit's rule) of where it must appear (the new position
for an added object, the baseline position otherwise); a flagged regression that answers no expected one is a false positive, counted as a *benign flag*
when it lies at a benign change's object. An expected regression whose object the baseline runs
never documented cannot be found by any diff: it is reported as unobservable, outside recall.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["ROWS", "DiffScore", "score_diff", "true_sides"]

#: the table's rows: (label, regression categories)
ROWS = (("Object set (missing/added)", ("missing", "added")),
        ("Wrong object (asset swap)", ("wrong_object",)),
        ("Movement / reachability", ("moved", "unreachable")),
        ("Lost view", ("lost_view",)))


@dataclass(frozen=True)
class Outcome:
    change: int
    kind: str
    category: str
    object: str
    found: bool
    observable: bool
    same_category_swap: bool = False
    finding: str = ""  # the flagged finding's evidence
    flagged_as: str = ""  # missed, but a regression of another category was flagged at the object


@dataclass(frozen=True)
class DiffScore:
    outcomes: tuple[Outcome, ...]
    false_positives: tuple[tuple[str, str, str], ...]  # (category, object category, evidence)
    benign_flags: tuple[tuple[str, str, str], ...]
    barriers_seen: int = 0  # added objects flagged where a change put a barrier (true, but no manifest target;
    #                        under whatever name the detector gave it)

    def table(self) -> list[dict]:
        rows = []
        for label, cats in ROWS + (("Overall", tuple(c for _, cs in ROWS for c in cs)),):
            obs = [o for o in self.outcomes if o.category in cats and o.observable]
            tp = sum(o.found for o in obs)
            fp = sum(c in cats for c, _, _ in self.false_positives + self.benign_flags)
            fn = len(obs) - tp
            other = sum(1 for o in obs if not o.found and o.flagged_as)
            rows.append({"category": label, "injected": len(obs), "tp": tp, "fp": fp, "fn": fn, "flagged_otherwise": other,
                         "precision": tp / (tp + fp) if tp + fp else 1.0, "recall": tp / len(obs) if obs else 1.0,
                         "unobservable": sum(o.category in cats and not o.observable for o in self.outcomes)})
        swaps = [o for o in self.outcomes if o.same_category_swap and o.observable]
        rows.append({"category": "  of which same-category swaps", "injected": len(swaps), "flagged_otherwise": 0,
                     "tp": sum(o.found for o in swaps), "fp": 0, "fn": sum(not o.found for o in swaps),
                     "precision": 1.0, "recall": sum(o.found for o in swaps) / len(swaps) if swaps else 1.0,
                     "unobservable": sum(o.same_category_swap and not o.observable for o in self.outcomes)})
        return rows


def _xz(p) -> tuple[float, float]:
    return (float(p[0]), float(p[2])) if len(p) == 3 else (float(p[0]), float(p[1]))


def true_sides(views, labels, placement) -> frozenset[str]:
    """The sides of the scene's object at ``placement`` (its true place and front) that the views
    labelled ``labels`` were taken from, read from where each camera stood as the audit reads a
    view's side (``docs/evaluation.md``); a run's labels follow its own estimate of the front
    (a table's or a stool's is arbitrary), the injection's ground truth the object's. A view
    without a camera pose keeps its label; without a placement the labels are all there is."""
    from ..sides import angle_diff, heading_to, nearest_side

    if placement is None:
        return frozenset(labels)
    out = set()
    for v in views:
        if v.angle not in labels or not v.confirmed:
            continue
        if v.camera is None:
            out.add(v.angle)
            continue
        bearing = heading_to(placement.x_m, placement.z_m, v.camera[0], v.camera[1])
        out.add(nearest_side(angle_diff(placement.yaw_deg, bearing) % 360.0))
    return frozenset(out)


def _observable(e: dict, base_runs, tolerance_m: float, placement=None) -> bool:
    """Did every baseline run document the object the expectation is about (added: always), and,
    for a lost view, confirm a view from the side it loses?"""
    if e["category"] == "added":
        return True
    where = _xz(e["position"])
    for run in base_runs:
        near = [t for t in run.traces if t.documented and t.category == e["target_category"]
                and math.dist(t.xz, where) <= tolerance_m]
        if not near:
            return False
        if e["category"] == "lost_view" and not any(
                set(e.get("sides", ())) & true_sides(t.views, t.confirmed, placement) for t in near):
            return False
    return True


def score_diff(report, truth: dict, base_runs, spec=None, tolerance_m: float = 1.0) -> DiffScore:
    """Score ``report`` (a :class:`~exploreai.diff.DiffReport`) against an injection's ground truth;
    ``base_runs`` are the baseline runs' :class:`~exploreai.diff.RunEvidence` (observability),
    ``spec`` the base scene (where benign changes' objects stand)."""
    from scipy.optimize import linear_sum_assignment

    from ..world.layout import footprint, placements

    flagged = list(report.regressions)
    expected = [(change, e) for change in truth["changes"] for e in change.get("expected", ())]
    placed = placements(spec) if spec is not None else {}

    def reach(e: dict) -> float:
        """How far from the object's place a finding about it may lie: ``tolerance_m``, or half the
        object's length where longer (the audit's rule: a bus's trace lies wherever its seen part was)."""
        pl = placed.get(e.get("object", ""))
        if pl is None:
            return tolerance_m
        quad = footprint(pl)
        return max(tolerance_m, 0.5 * max(math.dist(quad[k], quad[(k + 1) % 4]) for k in range(4)))

    def lost_sides(e: dict, f) -> frozenset[str]:
        """The true sides of ``e``'s object a lost-view finding's sides were seen from in the baseline."""
        trace = report.baseline_trace(f.baseline) if f.baseline else None
        if trace is None:
            return frozenset(f.sides)
        return true_sides(trace.views, set(f.sides), placed.get(e.get("object", "")))

    def cost(e: dict, f) -> float:
        pos = f.cand_position if f.category == "added" else f.base_position
        if f.category != e["category"] or pos is None:
            return math.inf
        if f.category != "added" and f.object_category != e["target_category"]:
            return math.inf
        if f.category == "lost_view" and not lost_sides(e, f) & set(e.get("sides", ())):
            return math.inf
        d = math.dist(_xz(pos), _xz(e["position"]))
        return d if d <= reach(e) else math.inf

    hit: dict[int, int] = {}  # expected index -> flagged index, one to one, nearest overall
    if expected and flagged:
        c = np.array([[cost(e, f) for f in flagged] for _, e in expected])
        rows, cols = linear_sum_assignment(np.where(np.isinf(c), 1e6, c))
        hit = {int(i): int(j) for i, j in zip(rows, cols) if np.isfinite(c[i, j])}
    used = set(hit.values())
    outcomes = []
    for i, (change, e) in enumerate(expected):
        swap_kind = e.get("swap_kind") or change.get("detail", {}).get("swap_kind", "")
        other = "" if i in hit else _flagged_as(e, flagged, used, reach(e))
        outcomes.append(Outcome(change["index"], change["kind"], e["category"], e.get("object", ""), i in hit,
                                _observable(e, base_runs, reach(e), placed.get(e.get("object", ""))),
                                same_category_swap=e["category"] == "wrong_object" and swap_kind == "variant",
                                finding=flagged[hit[i]].evidence if i in hit else "", flagged_as=other))
    benign_at = benign_places(truth, spec)
    barriers = barrier_places(truth)
    fps, benign, seen = [], [], 0
    for k, f in enumerate(flagged):
        if k in used:
            continue
        pos = f.cand_position if f.category == "added" else f.base_position
        row = (f.category, f.object_category, f.evidence)
        if pos is not None and any(math.dist(_xz(pos), b) <= tolerance_m for b in benign_at):
            benign.append(row)  # a benign change must not be flagged, whatever it added
        elif f.category == "added" and pos is not None and _at_barrier(f.object_category, _xz(pos), barriers,
                                                                       tolerance_m):
            seen += 1
        else:
            fps.append(row)
    return DiffScore(tuple(outcomes), tuple(fps), tuple(benign), seen)


def _at_barrier(category: str, xz: tuple[float, float], barriers, tolerance_m: float) -> bool:
    """An added object where a change put a barrier: the barrier itself, seen (true, though no
    target), under its own name anywhere along its stack (2 m), or taken by the detector for
    something else (crates read as a cabinet or a shelf) within the matching tolerance of one."""
    reach = tolerance_m + 1.0 if category == "barrier" else tolerance_m
    return any(math.dist(xz, b) <= reach for b in barriers)


def _flagged_as(e: dict, flagged, used: set[int], tolerance_m: float) -> str:
    """The category of a regression flagged at the expected object's place under another name
    (a boxed-in object read as missing), if any: the object was caught, the category was not."""
    for k, f in enumerate(flagged):
        pos = f.cand_position if f.category == "added" else f.base_position
        if k not in used and pos is not None and f.object_category == e["target_category"] \
                and math.dist(_xz(pos), _xz(e["position"])) <= tolerance_m:
            return f.category
    return ""


def benign_places(truth: dict, spec) -> list[tuple[float, float]]:
    """Where each benign change touched the scene: its object's place before and after, a barrier's spot."""
    where = {o.id: tuple(o.position) for o in spec.objects} if spec is not None else {}
    out = []
    for c in truth["changes"]:
        if not c.get("benign"):
            continue
        d = c.get("detail", {})
        for key in ("from", "to", "at", "position"):
            if isinstance(d.get(key), (list, tuple)) and len(d[key]) in (2, 3):
                out.append(_xz(d[key]))
        if c.get("object") in where:
            out.append(where[c["object"]])
    return out


def barrier_places(truth: dict) -> list[tuple[float, float]]:
    """Where the changes put barriers (blocks, boxing in, a benign barrier)."""
    out = []
    for c in truth["changes"]:
        for entry in c.get("changes", ()):
            for kind, body in entry.items():
                if kind == "block" and "at" in body:
                    out.append(_xz(body["at"]))
                elif kind == "add" and body.get("category") == "barrier":
                    out.append(_xz(body["position"]))
    return out
