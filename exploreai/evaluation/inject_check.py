"""What a drawn change really does, measured: the objects it removes, adds, swaps and moves, the
targets a walker can no longer reach, and the sides a target loses (``draft_manifest``'s views of
every target near the change, before and after). A change whose effects are not what its kind
promises, or that comes too close to another change, is refused, so the ground truth is exact.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from ..errors import SceneSpecError
from ..sides import CLOCKWISE, nearest_side, side_bearing
from ..training.dataset import DETECTOR_CLASSES
from ..world.layout import Placement, footprint, local_bounds
from .inject_scene import SceneState, build, footprint_cells, reachable
from .manifest import ORBIT_GAPS_M, ManifestTarget, draft_manifest

__all__ = ["Expected", "Proposal", "Context", "Outcome", "Diff", "evaluate", "views_of", "BENIGN_SHIFT_M", "MAIN_CATEGORY"]

log = logging.getLogger(__name__)

BENIGN_SHIFT_M = 0.15  # a shift this small must not be flagged
#: the regression each kind must produce (benign: none)
MAIN_CATEGORY = {"remove": "missing", "add": "added", "swap": "wrong_object", "move": "moved",
                 "block": "unreachable", "lose-view": "lost_view"}
_ALLOWED = {"remove": {"missing"}, "add": {"added"}, "swap": {"wrong_object"}, "move": {"moved"},
            "block": {"unreachable", "lost_view", "added"}, "lose-view": {"lost_view", "added"}, "benign": set()}
_CATEGORY_ORDER = ("missing", "added", "wrong_object", "moved", "unreachable", "lost_view")


@dataclass(frozen=True)
class Expected:
    """One regression a change must produce: ``category`` of ``object`` (a ``target_category``)
    at ``position`` (x, y, z metres; where it stood in the base, or where it was added)."""

    category: str
    object: str
    target_category: str
    position: tuple[float, float, float]
    to: tuple[float, float, float] | None = None  # moved: where it stands now
    sides: tuple[str, ...] | None = None  # lost_view: the sides no longer reachable (the base's names)
    swap_kind: str | None = None  # wrong_object: "category" or "variant"

    def to_dict(self) -> dict:
        d = {"category": self.category, "object": self.object, "target_category": self.target_category,
             "position": list(self.position)}
        for key in ("to", "sides", "swap_kind"):
            value = getattr(self, key)
            if value is not None:
                d[key] = list(value) if isinstance(value, tuple) else value
        return d


@dataclass(frozen=True)
class Proposal:
    """A drawn change: its scene-format entries and what the kind means it to do to ``primary``."""

    kind: str
    changes: tuple[dict, ...]
    detail: dict
    primary: str | None = None  # lose-view: must lose a side; benign: the object it touches


@dataclass(frozen=True)
class Context:
    """The version so far, and what the next change must keep clear of."""

    state: SceneState
    targets: Mapping[str, ManifestTarget]  # the base's manifest targets
    tolerance_m: float
    taken: tuple[tuple[float, float], ...] = ()  # (x, z) of every object the changes so far affected
    touched: frozenset[str] = frozenset()
    pocket: np.ndarray | None = field(default=None, repr=False)  # cells the block cut off
    done: tuple[str, ...] = ()  # kinds so far, in order

    @property
    def separation_m(self) -> float:
        return max(2.0, 2 * self.tolerance_m)

    @property
    def orbit_m(self) -> float:
        return ORBIT_GAPS_M[self.state.spec.environment][-1]

    def clear_of(self, xz: tuple[float, float]) -> bool:
        """Far enough from every earlier change, and not in the block's cut-off region."""
        if any(math.dist(xz, q) < self.separation_m for q in self.taken):
            return False
        return self.pocket is None or not _in_mask(self.pocket, self.state, xz)


@dataclass(frozen=True)
class Outcome:
    state: SceneState
    expected: tuple[Expected, ...]
    points: tuple[tuple[float, float], ...]
    touched: frozenset[str]
    pocket: np.ndarray | None = field(default=None, repr=False)


def _in_mask(mask: np.ndarray, state: SceneState, xz: tuple[float, float]) -> bool:
    r, c = state.grid.cell(*xz)
    return 0 <= r < mask.shape[0] and 0 <= c < mask.shape[1] and bool(mask[r, c])


def _pos(pl: Placement) -> tuple[float, float, float]:
    return (round(pl.x_m, 3), round(pl.y_m, 3), round(pl.z_m, 3))


def _half(pl: Placement) -> float:
    lo, hi = local_bounds(pl.category, pl.variant)
    return float(max(hi[0] - lo[0], hi[2] - lo[2])) / 2


def views_of(state: SceneState, ids) -> dict[str, tuple[str, ...]]:
    """Each object's reachable sides in ``state`` (as ``draft_manifest`` finds them; () if none)."""
    missing = sorted(i for i in ids if i not in state.views)
    if missing:
        got = {t.id: t.views for t in draft_manifest(state.spec, only=set(missing)).targets}
        for i in missing:
            state.views[i] = got.get(i, ())
    return {i: state.views[i] for i in ids}


def _in_base_frame(views: tuple[str, ...], yaw_now: float, yaw_base: float) -> set[str]:
    """Side names of an object turned from ``yaw_base`` to ``yaw_now``, as the base would name them."""
    return {nearest_side((side_bearing(yaw_now, s) - yaw_base) % 360) for s in views}


def _zone(old: SceneState, new: SceneState, old_ids, new_ids) -> np.ndarray:
    """Cells a change touches: the footprints it vacates or fills, and cells it connects or cuts off."""
    zone = old.reach ^ new.reach
    for state, ids in ((old, old_ids), (new, new_ids)):
        for i in ids:
            window, mask = footprint_cells(state.grid, footprint(state.placements[i]))
            if mask.size:
                zone[window] |= mask
    return zone


def _influenced(ctx: Context, new: SceneState, zone: np.ndarray, skip: set[str]) -> list[str]:
    """Targets whose orbit (where a draft looks from) reaches into ``zone``: only their views can change."""
    import cv2

    if not zone.any():
        return []
    dist = cv2.distanceTransform((~zone).astype(np.uint8), cv2.DIST_L2, 5) * new.grid.res_m
    out = []
    for i in sorted(ctx.targets):
        pl = new.placements.get(i)
        if pl is None or i in skip or i in ctx.touched:
            continue
        r, c = new.grid.cell(pl.x_m, pl.z_m)
        r, c = min(max(r, 0), dist.shape[0] - 1), min(max(c, 0), dist.shape[1] - 1)
        if dist[r, c] <= _half(pl) + ctx.orbit_m + 0.15:
            out.append(i)
    return out


@dataclass(frozen=True)
class Diff:
    """Two states of the version, object by object (ids in spec order)."""

    old: SceneState
    new: SceneState
    gone: tuple[str, ...]
    added: tuple[str, ...]
    swapped: tuple[str, ...]  # another category or variant
    posed: tuple[str, ...]  # moved or turned

    @classmethod
    def of(cls, old: SceneState, new: SceneState) -> "Diff":
        opl, npl = old.placements, new.placements
        both = [i for i in opl if i in npl]
        return cls(old, new, tuple(i for i in opl if i not in npl), tuple(i for i in npl if i not in opl),
                   tuple(i for i in both if (opl[i].category, opl[i].variant) != (npl[i].category, npl[i].variant)),
                   tuple(i for i in both if _pos(opl[i]) != _pos(npl[i]) or opl[i].yaw_deg != npl[i].yaw_deg))

    def shift_m(self, i: str) -> float:
        return math.dist(_pos(self.old.placements[i]), _pos(self.new.placements[i]))


def _refuse(p: Proposal, why: str) -> None:
    log.debug("refused %s %s: %s", p.kind, p.changes[0], why)


def _moved(ctx: Context, p: Proposal, d: Diff) -> list[str] | str:
    """Targets moved beyond twice the tolerance (by a move); or why a shift is one the kind may not make."""
    limit = {"benign": BENIGN_SHIFT_M, "lose-view": 0.8 * ctx.tolerance_m, "swap": 0.5 * ctx.tolerance_m}
    moved = []
    for i in d.posed:
        if i not in ctx.targets:
            continue  # a non-target may go anywhere: nothing tracks it
        if p.kind == "move" and d.shift_m(i) >= 2 * ctx.tolerance_m:
            moved.append(i)
        elif d.shift_m(i) > limit.get(p.kind, 0.0) + 1e-9:
            return f"{i} shifts {d.shift_m(i):.2f} m"
    return moved


def _cut_off(d: Diff, moved: list[str]) -> tuple[list[str], list[str]]:
    """(objects a walker from the spawn could reach before and cannot now, new or moved ones it
    cannot reach): a flood fill of each state's grid."""
    opl, npl = d.old.placements, d.new.placements
    tracked = [i for i in opl if i in npl and npl[i].category in DETECTOR_CLASSES and i not in moved]
    landed = [i for i in d.added if npl[i].category in DETECTOR_CLASSES] + moved
    before = reachable(d.old.grid, d.old.reach, [opl[i] for i in tracked])
    after = reachable(d.new.grid, d.new.reach, [npl[i] for i in tracked + landed])
    return [i for i in tracked if before[i] and not after[i]], [i for i in landed if not after[i]]


def _lost_sides(d: Diff, influenced: list[str]) -> dict[str, tuple[str, ...]] | str:
    """Each influenced target's sides seen before and not now (named as in the base), or why not."""
    v_after, v_before = views_of(d.new, influenced), views_of(d.old, influenced)
    lost = {}
    for i in influenced:
        kept = _in_base_frame(v_after[i], d.new.placements[i].yaw_deg, d.old.placements[i].yaw_deg)
        sides = tuple(s for s in CLOCKWISE if s in v_before[i] and s not in kept)
        if sides and not v_after[i]:
            return f"{i} loses every side (it would read as missing)"
        if sides:
            lost[i] = sides
    return lost


def _expected(ctx: Context, d: Diff, moved: list[str], unreachable: list[str],
              lost: dict[str, tuple[str, ...]]) -> list[Expected]:
    opl, npl = d.old.placements, d.new.placements
    out = [Expected("missing", i, opl[i].category, _pos(opl[i])) for i in d.gone if i in ctx.targets]
    out += [Expected("added", i, npl[i].category, _pos(npl[i])) for i in d.added if npl[i].category in DETECTOR_CLASSES]
    out += [Expected("wrong_object", i, opl[i].category, _pos(opl[i]),
                     swap_kind="variant" if opl[i].category == npl[i].category else "category")
            for i in d.swapped if i in ctx.targets]
    out += [Expected("moved", i, opl[i].category, _pos(opl[i]), to=_pos(npl[i])) for i in moved]
    out += [Expected("unreachable", i, opl[i].category, _pos(opl[i])) for i in unreachable if i in ctx.targets]
    out += [Expected("lost_view", i, opl[i].category, _pos(opl[i]), sides=s) for i, s in lost.items()]
    return sorted(out, key=lambda e: (_CATEGORY_ORDER.index(e.category), e.object))


def _crowded(ctx: Context, d: Diff, points: list[tuple[float, float]], landed: list[str]) -> str | None:
    """Why the change is too close to an earlier one, or lands an object beside one of its category."""
    if not all(ctx.clear_of(q) for q in points):
        return "too close to an earlier change"
    npl = d.new.placements
    for i in landed:
        if any(npl[j].category == npl[i].category and j not in landed and
               math.dist((npl[i].x_m, npl[i].z_m), (npl[j].x_m, npl[j].z_m)) < ctx.separation_m for j in npl):
            return f"{i} lands beside another {npl[i].category}"
    return None


def evaluate(ctx: Context, p: Proposal) -> Outcome | None:
    """Apply ``p`` to the version so far and measure it; None when it does not load, does something
    its kind must not (or not what it must), or comes within the separation of an earlier change."""
    old = ctx.state
    try:
        d = Diff.of(old, build(old.base, old.changes + p.changes))
    except SceneSpecError as exc:
        return _refuse(p, str(exc))
    moved = _moved(ctx, p, d)
    if isinstance(moved, str):
        return _refuse(p, moved)
    unreachable, stranded = _cut_off(d, moved)
    if (unreachable and p.kind != "block") or stranded:
        return _refuse(p, f"cuts off {unreachable}, strands {stranded}")
    landed = [i for i in d.added if d.new.placements[i].category in DETECTOR_CLASSES] + moved
    if not all(views_of(d.new, landed + [i for i in d.swapped if i in ctx.targets]).values()):
        return _refuse(p, "hides what it is meant to flag")
    skip = set(d.gone) | set(d.swapped) | set(moved) | set(unreachable)
    influenced = _influenced(ctx, d.new, _zone(old, d.new, d.gone + d.swapped + d.posed, d.added + d.swapped + d.posed),
                             skip)
    lost = _lost_sides(d, influenced)
    if isinstance(lost, str) or (p.kind == "lose-view" and p.primary not in lost):
        return _refuse(p, lost if isinstance(lost, str) else f"{p.primary} keeps its sides")
    expected = _expected(ctx, d, moved, unreachable, lost)
    cats = {e.category for e in expected}
    if not cats <= _ALLOWED[p.kind] or (p.kind != "benign" and MAIN_CATEGORY[p.kind] not in cats):
        return _refuse(p, f"would read as {sorted(cats)}")
    opl, npl = old.placements, d.new.placements
    affected = set(d.gone) | set(d.swapped) | set(d.posed) | set(unreachable) | set(lost) | ({p.primary} & set(opl))
    points = [(opl[i].x_m, opl[i].z_m) for i in sorted(affected)] + [(npl[i].x_m, npl[i].z_m)
                                                                      for i in d.added + d.posed]
    crowded = _crowded(ctx, d, points, landed)
    if crowded:
        return _refuse(p, crowded)
    pocket = None
    if p.kind == "block":
        pocket = old.reach & ~d.new.reach
        if pocket.sum() > 0.5 * old.reach.sum() or any(_in_mask(pocket, old, q) for q in ctx.taken):
            return _refuse(p, "cuts off half the scene or an earlier change")
    for i, v in old.views.items():  # what the change cannot reach keeps its views
        if i not in influenced and i not in affected and i in npl:
            d.new.views.setdefault(i, v)
    return Outcome(d.new, tuple(expected), tuple((round(x, 3), round(z, 3)) for x, z in points),
                   frozenset(affected | set(d.added)), pocket)
