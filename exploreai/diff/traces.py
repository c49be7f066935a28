"""What a diff reads from one EKB: each trace's evidence and where the run's camera looked.

Everything here comes from the run's own records (the black-box side): a trace's category,
estimated position, status, expected and confirmed sides with their appearance signatures
and frames, its path and recovery outcomes and failures; and every camera pose the run saved
(scan frames and views), so a diff can tell "looked there and it was gone" from "never got
there".
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np

from ..ekb.artifact import EKB
from ..errors import RunFolderError
from ..sides import ANGLES, SIDE_OFFSET_DEG, front_of, turned_labels

__all__ = ["SideView", "TraceEvidence", "RunEvidence", "read_run"]

_TRACES = """PREFIX ekb: <urn:exploreai:ekb:>
SELECT ?t ?trace_id ?category ?x ?y ?z ?ex ?ez ?first ?final ?parent ?outcome ?e ?required ?expected ?reason
       ?r_result ?r_reason ?r_outcome WHERE {
  ?t a ekb:ObjectTrace ; ekb:traceId ?trace_id ; ekb:category ?category ; ekb:x ?x ; ekb:z ?z ; ekb:status ?first .
  OPTIONAL { ?t ekb:y ?y } OPTIONAL { ?t ekb:extentX ?ex } OPTIONAL { ?t ekb:extentZ ?ez }
  OPTIONAL { ?t ekb:finalStatus ?final }
  OPTIONAL { ?parent ekb:member ?t }
  OPTIONAL { ?t ekb:path/ekb:outcome ?outcome }
  OPTIONAL { ?t ekb:expects ?e . OPTIONAL { ?e ekb:required ?required } OPTIONAL { ?e ekb:reason ?reason }
             OPTIONAL { SELECT ?e (GROUP_CONCAT(?ea; separator=",") AS ?expected) WHERE { ?e ekb:expectedAngle ?ea }
                        GROUP BY ?e } }
  OPTIONAL { ?t ekb:recovery ?r . ?r ekb:result ?r_result . OPTIONAL { ?r ekb:reason ?r_reason }
             OPTIONAL { ?r ekb:path/ekb:outcome ?r_outcome } }
}"""

_VIEWS = """PREFIX ekb: <urn:exploreai:ekb:>
SELECT ?t ?v ?angle ?confirmed ?signature ?frame ?crop ?cx ?cz ?cyaw ?recovered ?step WHERE {
  ?t ekb:hasView ?v . ?v ekb:angle ?angle ; ekb:confirmed ?confirmed .
  OPTIONAL { ?v ekb:signature ?signature } OPTIONAL { ?v ekb:framePath ?frame } OPTIONAL { ?v ekb:cropPath ?crop }
  OPTIONAL { ?v ekb:cameraX ?cx ; ekb:cameraZ ?cz ; ekb:cameraYaw ?cyaw }
  OPTIONAL { ?v ekb:recovered ?recovered } OPTIONAL { ?v ekb:step ?step }
}"""

_FAILURES = """PREFIX ekb: <urn:exploreai:ekb:>
SELECT ?t ?kind ?detail WHERE { ?t ekb:hasFailure ?f . ?f ekb:kind ?kind . OPTIONAL { ?f ekb:detail ?detail } }"""

_FRAMES = """PREFIX ekb: <urn:exploreai:ekb:>
SELECT ?x ?z ?yaw ?step WHERE { ?s a ekb:Scan ; ekb:hasFrame ?f . ?f ekb:x ?x ; ekb:z ?z ; ekb:yaw ?yaw .
                                OPTIONAL { ?f ekb:step ?step } }"""

_SEEN_FROM = """PREFIX ekb: <urn:exploreai:ekb:>
SELECT ?t ?x ?z WHERE { ?t ekb:supportedBy ?d . ?d ekb:inFrame ?f . ?f ekb:x ?x ; ekb:z ?z }"""


@dataclass(frozen=True)
class SideView:
    """One saved view of a trace, as a diff compares it."""

    angle: str
    confirmed: bool
    signature: tuple[float, ...] = ()
    frame_path: str = ""  # relative to the run folder
    crop_path: str = ""
    camera: tuple[float, float, float] | None = None  # the camera's x, z and yaw
    recovered: bool = False


@dataclass(frozen=True)
class TraceEvidence:
    """One trace of a run: what it is, where, and which sides it showed."""

    trace_id: str
    category: str
    position: tuple[float, float, float]
    status: str  # the final status (after recovery)
    parent: str = ""  # the group trace it is a member of
    path_outcome: str = ""  # reached | failed | blocked ('' for a member: its group walked)
    expected: tuple[str, ...] = ()  # sides its own capture policy held reachable
    required: int = 0
    expected_reason: str = ""
    views: tuple[SideView, ...] = ()
    failures: tuple[tuple[str, str], ...] = ()  # (kind, detail)
    recovery: str = ""  # recovered | unresolved | not_attempted | ''
    recovery_reason: str = ""
    recovery_path: str = ""
    seen_from_m: float = 0.0  # the furthest distance a supporting detection was made from
    width_m: float = 0.0  # the larger of its estimated extents along x and z
    has_policy: bool = False  # it records a capture policy (expected views), possibly with no side reachable
    renamed: tuple[tuple[str, str], ...] = ()  # its own side names -> the names it was given (:meth:`named_as`)

    @property
    def confirmed(self) -> frozenset[str]:
        return frozenset(v.angle for v in self.views if v.confirmed)

    @property
    def documented(self) -> bool:
        """A trace that shows its object: at least one confirmed view (a failed trace is a
        candidate the run could not confirm, not evidence of an object)."""
        return bool(self.confirmed)

    def view(self, angle: str) -> SideView | None:
        """The confirmed view of a side (the first one), else None."""
        return next((v for v in self.views if v.confirmed and v.angle == angle), None)

    @property
    def xz(self) -> tuple[float, float]:
        return self.position[0], self.position[2]

    @cached_property
    def front_deg(self) -> float | None:
        """The bearing of the front this trace's run named its sides from, as its confirmed views'
        cameras imply (:func:`~exploreai.sides.front_of`); None where no view records its camera."""
        stands = [(v.angle, v.camera[0], v.camera[1]) for v in self.views
                  if v.confirmed and v.camera is not None and v.angle in SIDE_OFFSET_DEG]
        return front_of(self.xz, stands) if stands else None

    def named_as(self, other: "TraceEvidence") -> "TraceEvidence":
        """This trace with its sides named from ``other``'s front: each run (each trace) names an
        object's sides from its own estimate of the front, which for a table, a stool or a
        hydrant is arbitrary, so the same side can be one run's ``left`` and another's ``back``.
        Views and expected sides are renamed by the quarter turn between the two fronts; a trace
        whose views record no camera keeps its names."""
        if self.front_deg is None or other.front_deg is None:
            return self
        names = turned_labels(self.front_deg, other.front_deg)
        if all(k == v for k, v in names.items()):
            return self
        return replace(self, views=tuple(replace(v, angle=names.get(v.angle, v.angle)) for v in self.views),
                       expected=tuple(a for a in ANGLES if any(names.get(e, e) == a for e in self.expected)),
                       renamed=tuple(sorted(names.items())))


@dataclass(frozen=True)
class RunEvidence:
    """A run as a diff reads it."""

    run_id: str
    scene: str
    version: str
    folder: str
    traces: tuple[TraceEvidence, ...]
    cameras: np.ndarray  # (n, 3): x, z, yaw of every saved frame and view camera
    hfov_deg: float = 90.0

    def trace(self, trace_id: str) -> TraceEvidence:
        return next(t for t in self.traces if t.trace_id == trace_id)

    def looked_at(self, xz: tuple[float, float], within_m: float) -> float | None:
        """The distance of the nearest camera that had ``xz`` inside its field of view and within
        ``within_m``; None when no saved frame looked there (occlusion unknown: the black box
        gives no map, so this is an upper bound on what was seen)."""
        if len(self.cameras) == 0:
            return None
        dx, dz = xz[0] - self.cameras[:, 0], xz[1] - self.cameras[:, 1]
        dist = np.hypot(dx, dz)
        bearing = np.degrees(np.arctan2(dx, dz))
        off = np.abs((bearing - self.cameras[:, 2] + 180.0) % 360.0 - 180.0)
        ok = (dist <= within_m) & (off <= self.hfov_deg / 2)
        return float(dist[ok].min()) if ok.any() else None


def _py(v):
    return None if v is None else v.toPython()


def read_run(ekb: EKB) -> RunEvidence:
    """Every trace of ``ekb`` with its evidence; raises :class:`RunFolderError` for a graph with
    no run record (a corrupt or foreign EKB) or a value that is not what the schema says."""
    run = ekb.run
    where = str(ekb.folder) if ekb.folder is not None else "<memory>"
    if not run.get("scene"):
        raise RunFolderError(where, "the EKB has no run record (ekb:scene): not an exploreai run, or corrupt")

    def num(value, what: str) -> float:
        try:
            return float(value.toPython())
        except (TypeError, ValueError, AttributeError):
            raise RunFolderError(where, f"{what}: not a number (got {str(value)!r})") from None

    g = ekb.graph
    views: dict[str, list[SideView]] = {}
    cams: list[tuple[float, float, float, float]] = []  # step, x, z, yaw
    for r in g.query(_VIEWS):
        what = f"view {r.v}"
        try:
            sig = tuple(float(x) for x in str(r.signature).split()) if r.signature is not None else ()
        except ValueError:
            raise RunFolderError(where, f"{what}: ekb:signature: not numbers (got {str(r.signature)[:40]!r})") from None
        cam = (num(r.cx, f"{what}: ekb:cameraX"), num(r.cz, f"{what}: ekb:cameraZ"),
               num(r.cyaw, f"{what}: ekb:cameraYaw")) if r.cx is not None else None
        views.setdefault(str(r.t), []).append(SideView(
            str(r.angle), bool(r.confirmed.toPython()), sig, str(_py(r.frame) or ""), str(_py(r.crop) or ""), cam,
            bool(_py(r.recovered) or False)))
        if cam is not None:
            cams.append((num(r.step, f"{what}: ekb:step") if r.step is not None else math.inf, *cam))
    failures: dict[str, list[tuple[str, str]]] = {}
    for r in g.query(_FAILURES):
        failures.setdefault(str(r.t), []).append((str(r.kind), str(_py(r.detail) or "")))
    seen: dict[str, list[tuple[float, float]]] = {}
    for r in g.query(_SEEN_FROM):
        seen.setdefault(str(r.t), []).append((num(r.x, "frame: ekb:x"), num(r.z, "frame: ekb:z")))
    traces = []
    for r in g.query(_TRACES):
        t, what = str(r.t), f"trace {r.trace_id}"
        x, z = num(r.x, f"{what}: ekb:x"), num(r.z, f"{what}: ekb:z")
        y = num(r.y, f"{what}: ekb:y") if r.y is not None else 0.0
        far = max((math.dist((x, z), p) for p in seen.get(t, ())), default=0.0)
        expected = tuple(a for a in ANGLES if a in str(_py(r.expected) or "").split(","))
        traces.append(TraceEvidence(
            str(r.trace_id), str(r.category), (x, y, z), str(_py(r.final) or _py(r.first)),
            parent=_trace_id(g, r.parent), path_outcome=str(_py(r.outcome) or ""), expected=expected,
            required=int(num(r.required, f"{what}: ekb:required")) if r.required is not None else 0,
            expected_reason=str(_py(r.reason) or ("no side reachable" if r.e is not None and not expected else "")),
            views=tuple(views.get(t, ())), failures=tuple(failures.get(t, ())),
            recovery=str(_py(r.r_result) or ""), recovery_reason=str(_py(r.r_reason) or ""),
            recovery_path=str(_py(r.r_outcome) or ""), seen_from_m=far,
            width_m=max(num(r.ex, f"{what}: ekb:extentX") if r.ex is not None else 0.0,
                        num(r.ez, f"{what}: ekb:extentZ") if r.ez is not None else 0.0),
            has_policy=r.e is not None))
    for r in g.query(_FRAMES):
        cams.append((num(r.step, "frame: ekb:step") if r.step is not None else math.inf,
                     num(r.x, "frame: ekb:x"), num(r.z, "frame: ekb:z"), num(r.yaw, "frame: ekb:yaw")))
    cams.sort(key=lambda c: c[0])  # in the order the run took them (the report's map draws the path)
    cameras = np.array([c[1:] for c in cams], dtype=float).reshape(-1, 3)
    hfov = run.get("hfovDeg", 90.0)
    return RunEvidence(str(ekb.run_id), str(run.get("scene")), str(run.get("sceneVersion", "base")), where,
                       tuple(sorted(traces, key=lambda t: t.trace_id)), cameras,
                       float(hfov) if isinstance(hfov, (int, float)) and hfov > 0 else 90.0)


def _trace_id(graph, iri) -> str:
    if iri is None:
        return ""
    from ..ekb.vocab import EKB as NS

    value = graph.value(iri, NS.traceId)
    return "" if value is None else str(value)
