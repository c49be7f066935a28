"""What one run knows as it goes: one explicit state record the loop holds, and the skills' kit.

:class:`RunState` is the only mutable thing the loop keeps between phases: where it swept from,
what it tried, what is documented, the scan cycle. Each skill (sweep, document, group, recover)
takes what it needs from it and returns records; the loop folds those back in.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import NamedTuple

from ..app import StepLimit
from ..brain import Brain, CandidateInfo, Task
from ..ekb import KnowledgeBase, Scan
from ..perception import Detector, Tracker
from ..perception.tracking import SURFACE_TO_CENTRE_M, Candidate
from .motion import Driver

__all__ = ["Kit", "Spot", "RunState", "same_object_m", "SWEEP_SPACING_M"]

#: where the tester does not walk back to a scan state after each trace (a reproduction; a run
#: with ``ExploreConfig.return_to_scan`` off), it sweeps all round wherever it documents an object
#: and no sweep was made within this distance: what the sweeps so far never saw (an added object,
#: the far side of a room) is seen from the places it visits
SWEEP_SPACING_M = 3.0


@dataclass(frozen=True)
class Kit:
    """What every skill uses and none changes: the detector, the brain, the capture settings, the clock."""

    detector: Detector
    brain: Brain
    orbit_steps: int = 36
    approach_margin_m: float = 0.9  # approach radius beyond the target's half width
    orbit_stride_deg: float | None = 10.0  # the longest arc between orbit frames (None: derived per orbit)
    t0: float = field(default_factory=time.perf_counter)

    def clock(self) -> float:
        """Seconds since the run started."""
        return time.perf_counter() - self.t0


class Spot(NamedTuple):
    """A place where an object of ``label`` was documented (or failed): any estimate of that label
    within ``same_m`` is the same object."""

    label: str
    x_m: float
    z_m: float
    same_m: float


def same_object_m(c: Candidate) -> float:
    """How near another estimate of the same label must lie to be this object again: 0.8 m, or half
    its seen width for a big one (a bed), or a quarter of its typical length and width (a bus's
    estimates from its end and from its side lie metres apart; neighbouring buses stand farther)."""
    return max(0.8, 0.5 * c.width_m, SURFACE_TO_CENTRE_M.get(c.label, 0.0))


@dataclass
class RunState:
    """The loop's state between phases (see the module docstring)."""

    kit: Kit
    task: Task
    kb: KnowledgeBase
    driver: Driver
    tracker: Tracker
    budget: StepLimit  # the app's step budget (``steps_left``)
    anchors: frozenset[str]  # the categories that anchor a functional group in this run
    scans: list[Scan] = field(default_factory=list)
    scan_states: list[tuple[float, float]] = field(default_factory=list)  # where sweeps were made
    tried_frontiers: list[tuple[float, float]] = field(default_factory=list)
    attempts: dict[str, int] = field(default_factory=dict)  # candidate id -> times selected
    failures: dict[str, int] = field(default_factory=dict)  # candidate id -> failure weight
    failed_spots: list[Spot] = field(default_factory=list)
    documented: list[Spot] = field(default_factory=list)
    skipped: set[tuple[str, str]] = field(default_factory=set)  # (candidate, reason) already recorded
    rank_calls: tuple[str, ...] = ()  # the model calls of the ranking in hand (linked to the trace it chooses)
    completed_labels: list[str] = field(default_factory=list)
    # (tracker frame, label, box) -> (detection id, scan id): links a candidate's sightings to the EKB
    det_ids: dict[tuple, tuple[str, str]] = field(default_factory=dict)
    cycle: int = 0
    scouted: int = 0
    second_look: bool = False
    ranked: list = field(default_factory=list)  # the last ranking (score terms of every candidate)
    end: str = "finished"  # how the run ended: finished | budget_exhausted | app_failed

    def candidate_info(self, c: Candidate) -> CandidateInfo:
        """What the planner is told about a candidate. Failures are remembered by place, not by
        candidate id: a rescan that re-creates the same object under a new id must not make the
        planner walk into the same dead end."""
        radius = same_object_m(c)

        def near(spots: list[Spot]) -> int:
            return sum(s.label == c.label and math.hypot(s.x_m - c.position[0], s.z_m - c.position[2])
                       < max(radius, s.same_m) for s in spots)

        failed_here = max(self.failures.get(c.id, 0), near(self.failed_spots))
        return CandidateInfo(c.id, c.label, math.dist(self.driver.pose.xz, (c.position[0], c.position[2])),
                             len(c.frames), c.prominence, c.confidence, self.attempts.get(c.id, 0),
                             failed_here, near(self.documented) > 0)

    def support(self, c: Candidate, extra: dict | None = None) -> tuple[tuple[str, ...], tuple[str, ...]]:
        """The EKB ids of the detections behind a candidate's sightings, and of their scans (also
        looked up in ``extra``: ids of a scan not folded in yet)."""
        known = {**self.det_ids, **extra} if extra else self.det_ids
        ids = [known[k] for k in ((s.frame, s.detection.label, s.detection.box) for s in c.sightings) if k in known]
        return tuple(dict.fromkeys(i[0] for i in ids)), tuple(dict.fromkeys(i[1] for i in ids))

    def typical_support(self) -> float:
        """The median number of frames behind this run's completed traces (0 before one is): how
        often the sweeps see an object that turns out real, in this place, with this detector."""
        seen = sorted(len(t.detections) for t in self.kb.traces.values() if t.status == "completed")
        return float(seen[len(seen) // 2] + seen[(len(seen) - 1) // 2]) / 2 if seen else 0.0

    def swept_near(self) -> bool:
        """Whether a sweep was made within :data:`SWEEP_SPACING_M` of where the tester stands."""
        return any(math.dist(p, self.driver.pose.xz) < SWEEP_SPACING_M for p in self.scan_states)

    def nearest_scan_state(self) -> tuple[float, float]:
        return min(self.scan_states, key=lambda p: math.dist(p, self.driver.pose.xz))

