"""Completeness of an EKB against a frozen manifest, exactly as the paper defines it.

- object = |{m ∈ M : completed(m)}| / |M|, a target completed when its matched trace holds the
  required reachable views (4, or the reachable subset the wall policy allows);
- view = Σ_m |V_m ∩ E_m| / Σ_m |E_m|, with |V_m ∩ E_m| capped at the required count; a view
  belongs to the side of the object it was taken from (camera heading vs the object's yaw);
- path and log completeness over completed targets (see :func:`score`).

Traces are matched to manifest targets by category and position (optimal assignment within
a distance tolerance), never by reading ids from the scene graph. Failed traces and unmatched
targets stay in the denominators.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from ..ekb.artifact import EKB
from ..sides import side_seen
from .manifest import UNSIDED, Manifest

__all__ = ["Observation", "TargetScore", "Score", "observations", "match", "score", "totals", "check_manifest_fits"]

_TRACES = """PREFIX ekb: <urn:exploreai:ekb:>
SELECT ?t ?trace_id ?category ?x ?y ?z ?status ?parent ?outcome ?returned ?phases ?angles ?yaws
       ?r_outcome ?r_returned ?r_phases ?scans ?detections ?selected ?rationale ?expects ?recovery WHERE {
  ?t a ekb:ObjectTrace ; ekb:traceId ?trace_id ; ekb:category ?category ; ekb:x ?x ; ekb:z ?z ; ekb:status ?first .
  OPTIONAL { ?t ekb:y ?y }
  OPTIONAL { ?t ekb:finalStatus ?final } BIND(COALESCE(?final, ?first) AS ?status)
  OPTIONAL { ?parent ekb:member ?t }
  OPTIONAL { ?t ekb:path ?p . ?p ekb:outcome ?outcome . OPTIONAL { ?p ekb:returned ?returned } }
  OPTIONAL { SELECT ?t (GROUP_CONCAT(DISTINCT ?ph; separator=",") AS ?phases) WHERE {
      ?t ekb:path/ekb:hasWaypoint/ekb:phase ?ph } GROUP BY ?t }
  OPTIONAL { SELECT ?t (GROUP_CONCAT(DISTINCT ?a; separator=",") AS ?angles)
                        (GROUP_CONCAT(STR(?yaw); separator=",") AS ?yaws) WHERE {
      ?t ekb:hasView ?v . ?v ekb:confirmed true ; ekb:angle ?a ; ekb:yaw ?yaw } GROUP BY ?t }
  OPTIONAL { SELECT ?t (COUNT(DISTINCT ?s) AS ?scans) WHERE { ?t ekb:exposedBy ?s } GROUP BY ?t }
  OPTIONAL { SELECT ?t (COUNT(DISTINCT ?d) AS ?detections) WHERE { ?t ekb:supportedBy ?d } GROUP BY ?t }
  OPTIONAL { ?t ekb:selectedAs/ekb:reason ?selected }
  OPTIONAL { ?t ekb:rationale ?rationale }
  OPTIONAL { ?t ekb:expects ?expects }
  OPTIONAL { ?t ekb:recovery/ekb:result ?recovery }
  OPTIONAL { ?t ekb:recovery/ekb:path ?rp . ?rp ekb:outcome ?r_outcome . OPTIONAL { ?rp ekb:returned ?r_returned } }
  OPTIONAL { SELECT ?t (GROUP_CONCAT(DISTINCT ?rph; separator=",") AS ?r_phases) WHERE {
      ?t ekb:recovery/ekb:path/ekb:hasWaypoint/ekb:phase ?rph } GROUP BY ?t }
}"""


@dataclass(frozen=True)
class Observation:
    """A trace as scoring sees it (members inherit their group trace's evidence)."""

    trace_id: str
    category: str
    x: float
    z: float
    status: str
    angles: frozenset[str]  # the labels the agent gave its confirmed views
    path_ok: bool
    log_ok: bool
    yaws: tuple[float, ...] = ()  # camera headings of the confirmed views (what scoring credits)
    y: float | None = None  # the trace's height (the audited scorer matches in 3-D)


@dataclass(frozen=True)
class TargetScore:
    target: str
    category: str
    trace: str | None
    distance_m: float | None
    views_captured: int
    views_required: int
    completed: bool
    path_ok: bool
    log_ok: bool


@dataclass(frozen=True)
class Score:
    object: float
    view: float
    path: float
    log: float
    targets: int
    completed: int
    traces: int
    mode: str
    detail: tuple[TargetScore, ...]

    def summary(self) -> dict:
        return {"object": round(self.object, 4), "view": round(self.view, 4), "path": round(self.path, 4),
                "log": round(self.log, 4), "targets": self.targets, "completed": self.completed,
                "traces": self.traces, "mode": self.mode}

    def rows(self) -> list[dict]:
        return [asdict(t) for t in self.detail]


def _py(v):
    return None if v is None else v.toPython()


def observations(ekb: EKB, inherit_views: bool = True) -> list[Observation]:
    """Every trace as scoring sees it. A group member takes its group's path and log as its own
    (the group's walk documented it); with ``inherit_views`` also the group's views (the
    heading-only scorer), without only its own (the audit)."""
    rows = {}
    for r in ekb.graph.query(_TRACES):
        rows[str(r.t)] = {k: _py(getattr(r, k)) for k in ("trace_id", "category", "x", "y", "z", "status", "outcome",
                                                             "returned", "phases", "angles", "scans", "detections",
                                                             "selected", "rationale", "expects", "recovery",
                                                             "yaws", "r_outcome", "r_returned", "r_phases")}
        rows[str(r.t)]["parent"] = None if r.parent is None else str(r.parent)

    def evidence(row: dict) -> tuple[frozenset, bool, bool]:
        angles = frozenset((row["angles"] or "").split(",")) - {""}
        def walked(outcome, returned, phase_text) -> bool:
            phases = set((phase_text or "").split(","))
            return outcome == "reached" and bool(returned) and "orbit" in phases and bool(phases & {"far", "near"})

        # the first pass's path, or the recovery's own walk when self-verification re-did the trace
        path_ok = walked(row["outcome"], row["returned"], row["phases"]) or \
            walked(row["r_outcome"], row["r_returned"], row["r_phases"])
        verified = row["status"] == "completed" or row["recovery"] is not None
        log_ok = bool(row["scans"]) and bool(row["detections"]) and bool(row["selected"]) and \
            bool(row["rationale"]) and row["expects"] is not None and verified
        return angles, path_ok, log_ok

    def yaws(row: dict) -> tuple[float, ...]:
        return tuple(float(y) for y in (row["yaws"] or "").split(",") if y)

    out = []
    for iri, row in rows.items():
        angles, path_ok, log_ok = evidence(row)
        headings = yaws(row)
        parent = rows.get(row["parent"]) if row["parent"] else None
        if parent is not None:  # a member of a grouped trace: the group's capture documents it
            p_angles, p_path, p_log = evidence(parent)
            path_ok = path_ok or p_path
            log_ok = log_ok or (p_log and bool(row["detections"]))
            if inherit_views:
                angles = angles | p_angles
                headings = headings or yaws(parent)  # its own views' headings when it has them
        out.append(Observation(row["trace_id"], row["category"], float(row["x"]), float(row["z"]), row["status"],
                               angles, path_ok, log_ok, headings, None if row["y"] is None else float(row["y"])))
    return out


def sides_captured(o: Observation, t) -> frozenset[str]:
    """The target's sides a trace's confirmed views show.

    With the object's yaw in the manifest, a view counts for the side it was taken from (its
    camera heading), whatever the agent called it: a black-box agent cannot know which way an
    object faces, so its own front/left/back/right labels are relative to its approach. Without
    a yaw, the labels are compared as they are.
    """
    if t.views == (UNSIDED,):  # no sides: any confirmed view shows all there is to see
        return frozenset({UNSIDED}) if (o.angles or o.yaws) else frozenset()
    if t.yaw_deg is None or not o.yaws:
        return frozenset(o.angles)
    return frozenset(side_seen(y, t.yaw_deg) for y in o.yaws)


def match(manifest: Manifest, obs: list[Observation], fits=None) -> dict[str, tuple[Observation, float]]:
    """Optimal one-to-one assignment of traces to targets of the same category within tolerance
    on the ground plane (and, where given, ``fits(observation, target)``: the audit's height)."""
    from scipy.optimize import linear_sum_assignment

    targets = manifest.targets
    if not targets or not obs:
        return {}
    big = 1e6
    cost = np.full((len(targets), len(obs)), big)
    for i, t in enumerate(targets):
        tol = max(manifest.tolerance_m, 0.5 * max(t.size[0], t.size[2]))
        for j, o in enumerate(obs):
            if o.category != t.category or (fits is not None and not fits(o, t)):
                continue
            d = math.hypot(o.x - t.position[0], o.z - t.position[2])
            if d <= tol:
                cost[i, j] = d
    rows, cols = linear_sum_assignment(cost)
    return {targets[i].id: (obs[j], float(cost[i, j])) for i, j in zip(rows, cols) if cost[i, j] < big}


def check_manifest_fits(ekb: EKB, manifest: Manifest) -> None:
    """Refuse drafts and manifests of another scene or version than the run explored."""
    from ..errors import ManifestError

    run = ekb.run
    if manifest.status != "frozen":
        raise ManifestError(manifest.source, "status", f"is {manifest.status!r}: only frozen manifests score runs "
                                                       "(review the draft, then `exploreai manifest freeze`)")
    scene, version = run.get("scene"), run.get("sceneVersion", "base")
    ref = scene if version == "base" else f"{scene}@{version}"
    if (manifest.scene, manifest.version) != (scene, version):
        raise ManifestError(manifest.source, "scene", f"describes {manifest.ref!r} but the run explored {ref!r}")
    build = run.get("buildSha256", "")
    if build and manifest.scene_sha256 and build != manifest.scene_sha256:
        raise ManifestError(manifest.source, "scene_sha256",
                            f"is {manifest.scene_sha256[:12]}… but the run explored a build of {ref!r} with other "
                            f"content ({build[:12]}…): the scene changed since the manifest was drafted")


def score(ekb: EKB, manifest: Manifest, check: bool = True) -> Score:
    """Score a run. Target-exploration runs count only the query-relevant targets."""
    if check:
        check_manifest_fits(ekb, manifest)
    run = ekb.run
    mode = run.get("taskMode", "complete")
    targets = manifest.targets
    if mode == "target":
        wanted = set(run.get("targetCategory", []))
        targets = tuple(t for t in targets if t.category in wanted)
    scoped = Manifest(manifest.scene, manifest.version, targets, tolerance_m=manifest.tolerance_m)
    obs = observations(ekb)
    matched = match(scoped, obs)
    detail = []
    for t in targets:
        o, dist = matched.get(t.id, (None, None))
        captured = min(len(sides_captured(o, t) & set(t.views)), t.required) if o else 0
        completed = o is not None and captured >= t.required
        detail.append(TargetScore(t.id, t.category, o.trace_id if o else None, None if dist is None else round(dist, 3),
                                  captured, t.required, completed, bool(o and completed and o.path_ok),
                                  bool(o and completed and o.log_ok)))
    return totals(tuple(detail), len(obs), mode)


def totals(detail: tuple[TargetScore, ...], traces: int, mode: str) -> Score:
    """The four completeness figures over per-target results."""
    n = len(detail)
    done = [d for d in detail if d.completed]
    required = sum(d.views_required for d in detail)
    return Score(
        object=len(done) / n if n else 0.0,
        view=sum(d.views_captured for d in detail) / required if required else 0.0,
        path=sum(d.path_ok for d in done) / len(done) if done else 0.0,
        log=sum(d.log_ok for d in done) / len(done) if done else 0.0,
        targets=n, completed=len(done), traces=traces, mode=mode, detail=tuple(detail))
