"""Frozen records of one exploration run: the paper's object trace ⟨id, c, p̂, D, S, N, V, R, F⟩.

The exploration engine creates these; :class:`~exploreai.ekb.graph.KnowledgeBase` turns
them into RDF. Units: metres, degrees, seconds; boxes are pixels ``(x0, y0, x1, y1)``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..sides import ANGLES

__all__ = [
    "ANGLES", "FAILURE_KINDS", "TRACE_STATUSES",
    "RunInfo", "FrameRec", "DetectionRec", "Scan", "SelectedTarget", "Skip", "Waypoint", "NavigationPath",
    "View", "ExpectedViews", "Recovery", "Failure", "ModelCall", "ObjectTrace", "CoveragePoint",
]

FAILURE_KINDS = ("path_failure", "target_lost", "blocked", "budget_exhausted", "occluded", "no_confirmation",
                 "missing_view")
TRACE_STATUSES = ("completed", "partial", "failed", "recovered")


@dataclass(frozen=True)
class RunInfo:
    """Run-level metadata: what was explored, how, with which models and configuration."""

    run_id: str
    app_id: str
    scene: str
    version: str = "base"
    task_mode: str = "complete"  # complete | target
    query: str = ""
    target_categories: tuple[str, ...] = ()
    grouped: bool = True
    brain: str = "rules"
    model: str = ""
    detector: str = ""
    weights_sha256: str = ""
    score_weights: tuple[float, float, float, float, float] = (0.40, 0.25, 0.15, 0.10, 0.10)
    max_scan_cycles: int = 30
    step_budget: int = 0
    seed: int = 0
    started_at: str = ""  # ISO 8601
    config_json: str = "{}"  # the full run configuration, as recorded
    risk_notes: str = ""
    build_sha256: str = ""  # the explored build's checksum, as the app reported it (a world: its scene's)
    width: int = 0  # the frames' size in pixels and the camera's horizontal field of view
    height: int = 0
    hfov_deg: float = 0.0
    reproduced_from: str = ""  # the baseline run a reproduction planned from (its run id and folder)
    transport: str = ""  # where the app ran when not in this process (a bridge's tcp://HOST:PORT)


@dataclass(frozen=True)
class FrameRec:
    id: str
    path: str  # relative to the run folder
    x_m: float
    y_m: float
    z_m: float
    yaw_deg: float
    pitch_deg: float
    step: int
    t_s: float = 0.0


@dataclass(frozen=True)
class DetectionRec:
    id: str
    frame: str  # FrameRec id
    label: str
    confidence: float
    box: tuple[float, float, float, float]


@dataclass(frozen=True)
class Scan:
    """A stationary sweep: frames and the detections they produced."""

    id: str
    cycle: int
    frames: tuple[FrameRec, ...]
    detections: tuple[DetectionRec, ...]
    t_s: float = 0.0


@dataclass(frozen=True)
class SelectedTarget:
    reason: str
    score: float
    cycle: int
    terms: tuple[tuple[str, float], ...] = ()  # score terms, e.g. (("sem", 1.0), ("vis", 0.6), ...)


@dataclass(frozen=True)
class Skip:
    id: str
    candidate: str  # run-local candidate / trace id
    category: str
    reason: str
    cycle: int


@dataclass(frozen=True)
class Waypoint:
    x_m: float
    z_m: float
    yaw_deg: float
    phase: str  # far | near | orbit | return
    step: int


@dataclass(frozen=True)
class NavigationPath:
    waypoints: tuple[Waypoint, ...]
    outcome: str  # reached | failed | blocked
    returned: bool = False  # the capture path was reversed back to the scan state

    def phases(self) -> set[str]:
        return {w.phase for w in self.waypoints}


@dataclass(frozen=True)
class View:
    """One saved view of a trace: the side it was taken for, where the camera stood and looked,
    and the target's box in the saved frame, so a reviewer (or the audited scorer) can check
    what the frame shows. ``yaw_deg`` is the heading the target was seen along (the camera's
    heading for a captured view; for a group member, the heading from the camera to the
    member); ``camera`` is the camera's pose ``(x, y, z, yaw, pitch)``; ``t_s`` is seconds since
    the run started and ``step`` the app's input count."""

    angle: str  # front | left | back | right
    yaw_deg: float
    t_s: float
    confirmed: bool  # the detector confirmed the target in this view
    confidence: float = 0.0
    crop_path: str = ""
    frame_path: str = ""
    signature: tuple[float, ...] = ()  # appearance signature (see perception)
    recovered: bool = False  # captured by self-verification
    step: int = 0
    camera: tuple[float, float, float, float, float] | None = None  # (x, y, z, yaw, pitch) of the frame
    box: tuple[float, float, float, float] | None = None  # the target's box in the frame (pixels)


@dataclass(frozen=True)
class ExpectedViews:
    angles: tuple[str, ...]  # the reachable angles the capture policy expects
    required: int  # 4 free-standing, 2 wall-adjacent (or fewer when fewer are reachable)
    reason: str


@dataclass(frozen=True)
class Recovery:
    attempted: bool
    result: str  # recovered | unresolved | not_attempted
    side: str = ""
    views_added: tuple[str, ...] = ()
    reason: str = ""
    path: "NavigationPath | None" = None  # the recovery's own walk (approach, capture, return)


@dataclass(frozen=True)
class Failure:
    kind: str
    detail: str = ""
    step: int = 0


@dataclass(frozen=True)
class ModelCall:
    id: str
    hook: str  # task | rank | capture | blocked | record | verify
    model: str
    prompt: str
    response: str
    tokens_in: int = 0
    tokens_out: int = 0
    latency_s: float = 0.0
    cost_usd: float = 0.0
    attempt: int = 1  # 1 for the first try of a decision, 2.. for its retries
    digest: str = ""  # the inputs' digest (hook + messages): the replay cassette's key
    template: str = ""  # the prompt template and its version, e.g. "rank@v1"
    outcome: str = "accepted"  # accepted, or the failure kind (timeout, invalid_json, unknown_id, ...)
    error: str = ""  # what was wrong, when not accepted (secrets redacted)
    fallback: bool = False  # the decision's last try failed: the rules brain decided instead


@dataclass(frozen=True)
class ObjectTrace:
    """One object (or functional group) as the run documented it."""

    id: str
    category: str
    position: tuple[float, float, float]  # estimated p̂ (x, y, z)
    status: str  # completed | partial | failed
    extent_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    detections: tuple[str, ...] = ()  # supporting DetectionRec ids (D)
    scans: tuple[str, ...] = ()  # Scan ids whose evidence exposed it (S)
    selected: SelectedTarget | None = None
    path: NavigationPath | None = None  # N
    views: tuple[View, ...] = ()  # V
    expected: ExpectedViews | None = None
    recovery: Recovery | None = None  # R
    failures: tuple[Failure, ...] = ()  # F
    group: str = ""  # functional group label, e.g. "table set"
    members: tuple["ObjectTrace", ...] = ()  # member objects of a grouped trace
    rationale: str = ""  # the evidence record (why it matters, what supports it)
    model_calls: tuple[str, ...] = field(default=())  # ModelCall ids behind its decisions
    reproduces: str = ""  # in a reproduction: the baseline trace it re-obtains (its id)


@dataclass(frozen=True)
class CoveragePoint:
    """Coverage over time (one row per checkpoint or step of the run)."""

    step: int
    t_s: float
    traces: int
    completed: int
    views: int
    frames: int
