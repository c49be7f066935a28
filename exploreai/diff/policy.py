"""The tolerance policy of a diff: what counts as the same object, as moved, as another asset.

Recorded in every report, so a flagged regression can be traced back to the thresholds that
flagged it. The defaults are derived, not fitted to a scene:

- ``move_m`` is the manifests' matching tolerance (0.75 m): the audit's own bound on how far a
  trace's estimate may lie from the object it documents;
- ``match_m`` is how far a same-category object may have moved and still be the same object;
- ``signature`` is the appearance distance beyond which a side shows another asset of the same
  category, set between the distances measured for the same asset seen in two runs and for
  another variant (``docs/regressions.md`` gives the measurement).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

from ..perception.tracking import TYPICAL_LENGTH_M

__all__ = ["Tolerance", "REGRESSION_CATEGORIES", "TYPICAL_LENGTH_M"]

#: what a diff can report about a baseline object (``added``: a candidate object with no baseline one)
REGRESSION_CATEGORIES = ("missing", "added", "wrong_object", "moved", "unreachable", "lost_view")




@dataclass(frozen=True)
class Tolerance:
    move_m: float = 0.75  # a position shift beyond this is a move (the manifests' tolerance)
    match_m: float = 4.0  # the furthest a same-category object is matched to its baseline self
    swap_m: float = 0.75  # an object of another category this close is the same object, swapped
    signature: float = 0.60  # the mean side-signature distance beyond which an asset differs (measured)
    min_common_sides: int = 1  # sides seen in both runs needed to compare appearance
    look_min_m: float = 2.0  # a camera this close that faced the place would have seen the object
    groups: tuple[tuple[str, ...], ...] = ()  # categories treated as one (a detector's confusions)
    move_share: float = 0.25  # ... and beyond this share of the object's typical length
    merge_share: float = 0.6  # two traces of one kind nearer than this share of its length are one object

    def length(self, category: str) -> float:
        return TYPICAL_LENGTH_M.get(category, 0.5)

    def move_tolerance(self, category: str) -> float:
        """How far an estimate may shift before the object counts as moved: ``move_m``, or a
        quarter of a long object's length (a bus's trace lies wherever its seen part was)."""
        return max(self.move_m, self.move_share * self.length(category))

    def same_kind(self, a: str, b: str) -> bool:
        return a == b or any(a in g and b in g for g in self.groups)

    def record(self) -> dict:
        d = asdict(self)
        d["groups"] = [list(g) for g in self.groups]
        return d

    @classmethod
    def from_record(cls, d: dict) -> "Tolerance":
        d = dict(d)
        d["groups"] = tuple(tuple(g) for g in d.get("groups", ()))
        return cls(**d)
