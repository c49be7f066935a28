"""Inputs and outputs of the decision hooks. Frozen, typed, unit-bearing."""

from __future__ import annotations

from dataclasses import dataclass, field

__all__ = ["Task", "CandidateInfo", "RankContext", "Ranked", "CapturePolicy", "OrbitDecision", "TraceReview",
           "VerifyDecision", "ScoreWeights"]


@dataclass(frozen=True)
class ScoreWeights:
    """The paper's ranking weights (Table: 0.40, 0.25, 0.15, 0.10, 0.10) plus a diversity weight."""

    sem: float = 0.40
    vis: float = 0.25
    prom: float = 0.15
    dist: float = 0.10
    repeat: float = 0.10
    diversity: float = 0.10  # complete mode only: discourages picking the same category again and again

    def as_tuple(self) -> tuple[float, float, float, float, float]:
        return (self.sem, self.vis, self.prom, self.dist, self.repeat)


@dataclass(frozen=True)
class Task:
    """What the tester was asked to do, as the task-interpretation hook understood it."""

    mode: str  # complete | target
    query: str
    categories: tuple[str, ...]  # detectable categories in scope (all of them in complete mode)
    grouped: bool = True
    groups: tuple[tuple[str, tuple[str, ...]], ...] = ()  # functional groups: (name, (anchor, members...))
    risk_notes: str = ""


@dataclass(frozen=True)
class CandidateInfo:
    """What the planner knows about a candidate object (from perception, never from ground truth)."""

    id: str
    label: str
    distance_m: float
    support: int  # frames in which it was detected
    prominence: float  # largest box area ratio
    confidence: float
    attempts: int = 0  # how often it was selected before
    failures: int = 0  # how often that failed
    done: bool = False  # a trace with views (completed, or partial for self-verification) documents it


@dataclass(frozen=True)
class RankContext:
    task: Task
    scan_frames: int  # frames in the scans the candidates were seen in (vis = support / scan_frames)
    completed_labels: tuple[str, ...] = ()  # categories of completed traces so far, in order
    weights: ScoreWeights = field(default_factory=ScoreWeights)
    # nothing selectable was left and nowhere new to sweep, with budget to spare: a second look
    # at what was passed over (weak evidence, a place that failed once) before the run ends
    second_look: bool = False
    # complete mode's first rescans scout on (a sweep from the next frontier) whatever is chosen:
    # the choice is recorded, not followed
    scouting: bool = False


@dataclass(frozen=True)
class Ranked:
    candidate: str
    score: float
    terms: tuple[tuple[str, float], ...]  # normalised terms, e.g. (("sem", 1.0), ("vis", 0.5), ...)
    selected: bool
    reason: str  # why it was chosen, or why it is skipped


@dataclass(frozen=True)
class CapturePolicy:
    angles: tuple[str, ...]  # the views to capture
    required: int  # 4 free-standing, 2 wall-adjacent
    reason: str


@dataclass(frozen=True)
class OrbitDecision:
    """The capture policy where the orbit's way round is blocked (the paper: the LLM "marks which
    view is missing when a path is blocked, and decides whether an alternate orbit direction
    should be attempted")."""

    at_angle: tuple[str, ...]  # sides to capture from where the orbit stopped, seen at an angle (along a wall)
    other_way: bool  # go back and try the other way round for the sides still missing
    reason: str


#: a trace's target counts as well seen when detected in at least this share of the frames behind
#: the run's completed traces (their median): over 80049–80062 and 80091–80097, failed traces'
#: targets were seen in a median of 2–4 frames a place, completed ones' in 10–35
WELL_SEEN_SHARE = 0.5


@dataclass(frozen=True)
class TraceReview:
    """What self-verification looks at for one trace."""

    trace: str
    label: str
    status: str
    missing_angles: tuple[str, ...]
    failure: str  # the failure kind, or ""
    budget_left: int  # steps
    # the frames the trace's target was detected in, and the median of that over the run's
    # completed traces (what a real object seen here gets; 0 before any was completed)
    support: int = 0
    typical_support: float = 0.0

    @property
    def well_seen(self) -> bool:
        """Whether the target was seen about as often as the objects this run documented
        (``WELL_SEEN_SHARE`` of their median): not a false detection seen in a frame or two."""
        return self.typical_support > 0 and self.support >= WELL_SEEN_SHARE * self.typical_support


@dataclass(frozen=True)
class VerifyDecision:
    retry: bool
    side: str  # front | left | back | right, or "" when not retrying
    reason: str
