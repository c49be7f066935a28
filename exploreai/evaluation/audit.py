"""The audited scorer: a side counts only where a saved view's frame shows the target from that side.

The heading-only scorer (:func:`~exploreai.evaluation.score.score`) credits a confirmed view from
its camera heading. This one runs on the evaluation side, where ground truth is allowed: it
re-renders each confirmed view's recorded camera pose with the world's instance ids and credits
a side of a target only when

(a) the bearing from the object's centre to the camera lies within ±45° of that side's normal
    (the nearest of the four sides, from where the camera stood, not where it looked);
(b) the target is what the view's box holds: the IoU of the recorded box with the box of the
    target's visible pixels is at least :data:`MIN_IOU`, those pixels cover at least the
    paper's minimum box area (:data:`MIN_AREA`) of the frame, and at least :data:`MIN_VISIBLE`
    of the target's silhouette in that frame is not hidden behind something else;
(c) the trace is matched in 3-D: as the heading-only scorer on the ground plane, and its height
    within the object's vertical extent widened by :data:`HEIGHT_SLACK_M`.

A group member is credited only for views in which it itself passes the same test (the
heading-only scorer lets a member inherit its group's headings). Every refused view keeps its
reason, so ``exploreai score RUN --audit`` can say why.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ..app.types import Pose
from ..ekb.artifact import EKB
from ..sides import SIDE_OFFSET_DEG, angle_diff, heading_to, nearest_side
from .manifest import Manifest, ManifestTarget
from .score import Observation, Score, TargetScore, check_manifest_fits, match, observations, totals

__all__ = ["MIN_IOU", "MIN_AREA", "MIN_VISIBLE", "HEIGHT_SLACK_M", "ViewCheck", "Audit", "audit", "view_records",
           "check_view", "height_fits", "oracle_for_run"]

#: the recorded box against the box of the target's visible pixels (the issue's bar: 0.5)
MIN_IOU = 0.5
#: the target's visible pixels as a share of the frame: the paper's minimum box area
MIN_AREA = 0.0004
#: the share of the target's silhouette in the frame that nothing else hides
MIN_VISIBLE = 0.25
#: how far a trace's height may lie outside the object's vertical extent (the box rays' height
#: is the box centre's, on the object; a box cut by the frame's edge moves it towards that edge)
HEIGHT_SLACK_M = 0.25

_VIEWS = """PREFIX ekb: <urn:exploreai:ekb:>
SELECT ?trace_id ?v ?angle ?yaw ?frame ?cx ?cy ?cz ?cyaw ?cp ?x0 ?y0 ?x1 ?y1 ?recovered ?step WHERE {
  ?t a ekb:ObjectTrace ; ekb:traceId ?trace_id ; ekb:hasView ?v .
  ?v ekb:confirmed true ; ekb:angle ?angle ; ekb:yaw ?yaw .
  OPTIONAL { ?v ekb:framePath ?frame }
  OPTIONAL { ?v ekb:recovered ?recovered }
  OPTIONAL { ?v ekb:step ?step }
  OPTIONAL { ?v ekb:cameraX ?cx ; ekb:cameraY ?cy ; ekb:cameraZ ?cz ; ekb:cameraYaw ?cyaw ; ekb:cameraPitch ?cp }
  OPTIONAL { ?v ekb:boxX0 ?x0 ; ekb:boxY0 ?y0 ; ekb:boxX1 ?x1 ; ekb:boxY1 ?y1 }
}"""


@dataclass(frozen=True)
class RecordedView:
    """A confirmed view as the EKB holds it."""

    iri: str
    trace_id: str
    angle: str  # the agent's label
    yaw_deg: float
    frame_path: str
    camera: tuple[float, float, float, float, float] | None
    box: tuple[float, float, float, float] | None
    recovered: bool = False
    step: int = 0


@dataclass(frozen=True)
class ViewCheck:
    """One confirmed view of a matched trace, checked against the frame the pose renders."""

    target: str
    trace: str
    view: str  # the view's IRI
    angle: str  # what the agent called it
    side: str  # the target's side the camera stood on ("" when it was not checked)
    credited: bool
    reason: str  # "credited", or why not
    iou: float = 0.0
    visible: float = 0.0  # the share of the target's silhouette in the frame that is not hidden
    area: float = 0.0  # the target's visible pixels as a share of the frame
    frame_path: str = ""
    box: tuple[float, float, float, float] | None = None
    recovered: bool = False


@dataclass(frozen=True)
class Audit:
    """The audited score, the heading-only score of the same run, and every view's check."""

    score: Score
    heading_only: Score
    checks: tuple[ViewCheck, ...]

    def credited(self, target: str) -> tuple[ViewCheck, ...]:
        return tuple(c for c in self.checks if c.target == target and c.credited)

    def refused(self) -> tuple[ViewCheck, ...]:
        return tuple(c for c in self.checks if not c.credited)


def _f(v):
    return None if v is None else v.toPython()


def view_records(ekb: EKB) -> dict[str, list[RecordedView]]:
    """Every trace's confirmed views, by trace id."""
    out: dict[str, list[RecordedView]] = {}
    for r in ekb.graph.query(_VIEWS):
        cam = None if r.cx is None else tuple(float(_f(getattr(r, k))) for k in ("cx", "cy", "cz", "cyaw", "cp"))
        box = None if r.x0 is None else tuple(float(_f(getattr(r, k))) for k in ("x0", "y0", "x1", "y1"))
        out.setdefault(str(r.trace_id), []).append(RecordedView(
            str(r.v), str(r.trace_id), str(r.angle), float(_f(r.yaw)), str(_f(r.frame) or ""), cam, box,
            bool(_f(r.recovered)), int(_f(r.step) or 0)))
    for views in out.values():
        views.sort(key=lambda v: v.iri)
    return out


def height_fits(o: Observation, t: ManifestTarget) -> bool:
    """(c): the trace's height within the object's vertical extent, widened by ``HEIGHT_SLACK_M``."""
    if o.y is None:
        return False
    y0 = t.position[1]
    return y0 - HEIGHT_SLACK_M <= o.y <= y0 + t.size[1] + HEIGHT_SLACK_M


def _iou(a, b) -> float:
    ix = max(0.0, min(a[2], b[2]) - max(a[0], b[0]))
    iy = max(0.0, min(a[3], b[3]) - max(a[1], b[1]))
    inter = ix * iy
    union = (a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter
    return inter / union if union > 0 else 0.0


def _side_of(t: ManifestTarget, camera) -> str:
    """(a): the side whose normal lies within ±45° of the bearing from the object's centre to the camera."""
    bearing = heading_to(t.position[0], t.position[2], camera[0], camera[2])
    rel = angle_diff(t.yaw_deg or 0.0, bearing) % 360.0
    side = nearest_side(rel)
    return side if abs(angle_diff(SIDE_OFFSET_DEG[side], rel)) <= 45.0 else ""


def check_view(oracle, t: ManifestTarget, instance_id: int, v: RecordedView) -> tuple[str, str, dict]:
    """(a) and (b) for one view: ``(side, reason, figures)``; ``reason`` is "credited" when it passes."""
    if v.camera is None or v.box is None:
        return "", "no camera pose or box recorded (a run from before views recorded them)", {}
    if t.yaw_deg is None:
        return "", "the manifest gives no yaw for the target (sides cannot be told apart)", {}
    side = _side_of(t, v.camera)
    x, y, z, yaw, pitch = v.camera
    pose = Pose(x, y, z, yaw, pitch)
    ids = oracle.instance_ids(pose)
    mine = ids == instance_id
    n = int(mine.sum())
    h, w = ids.shape
    if n == 0:
        return side, "the target is not in the frame", {}
    rows, cols = np.nonzero(mine)
    seen = (float(cols.min()), float(rows.min()), float(cols.max() + 1), float(rows.max() + 1))
    iou = _iou(v.box, seen)
    solo = int(oracle.silhouette(t.id, pose).sum())
    figures = {"iou": iou, "visible": n / solo if solo else 0.0, "area": n / float(w * h)}
    if figures["area"] < MIN_AREA:
        return side, f"the target covers {figures['area']:.5f} of the frame (< {MIN_AREA})", figures
    if figures["visible"] < MIN_VISIBLE:
        return side, f"{figures['visible']:.0%} of the target is visible (< {MIN_VISIBLE:.0%}): hidden behind others", \
            figures
    if iou < MIN_IOU:
        return side, f"the box holds something else (IoU {iou:.2f} with the target's pixels < {MIN_IOU})", figures
    if side not in t.views:
        return side, f"shows the {side}, which the manifest does not expect (not reachable)", figures
    return side, "credited", figures


def audit(ekb: EKB, manifest: Manifest, oracle, check: bool = True) -> Audit:
    """Score a run by what its frames show (see the module's docstring). ``oracle`` is the
    scene version's ground truth at the run's resolution and field of view (see :func:`oracle_for_run`)."""
    from .score import score as heading_score

    if check:
        check_manifest_fits(ekb, manifest)
    heading = heading_score(ekb, manifest, check=False)
    targets = manifest.targets
    if heading.mode == "target":
        wanted = set(ekb.run.get("targetCategory", []))
        targets = tuple(t for t in targets if t.category in wanted)
    ids = {o.id: o.instance_id for o in oracle.objects()}
    obs = observations(ekb, inherit_views=False)
    scoped = replace(manifest, targets=targets)
    matched = match(scoped, obs, fits=height_fits)
    views = view_records(ekb)
    checks, detail = [], []
    for t in targets:
        o, dist = matched.get(t.id, (None, None))
        sides: set[str] = set()
        for v in views.get(o.trace_id, []) if o else []:
            side, reason, fig = check_view(oracle, t, ids[t.id], v)
            ok = reason == "credited"
            if ok:
                sides.add(side)
            checks.append(ViewCheck(t.id, o.trace_id, v.iri, v.angle, side, ok, reason, fig.get("iou", 0.0),
                                    fig.get("visible", 0.0), fig.get("area", 0.0), v.frame_path, v.box, v.recovered))
        captured = min(len(sides & set(t.views)), t.required) if o else 0
        completed = o is not None and captured >= t.required
        detail.append(TargetScore(t.id, t.category, o.trace_id if o else None,
                                  None if dist is None else round(dist, 3), captured, t.required, completed,
                                  bool(o and completed and o.path_ok), bool(o and completed and o.log_ok)))
    return Audit(totals(tuple(detail), len(obs), heading.mode), heading, tuple(checks))


def oracle_for_run(ekb: EKB, scene=None):
    """The ground truth of the scene version a run explored, at its frames' size and field of
    view. ``scene`` overrides where the spec comes from (a spec file the run explored)."""
    from ..oracle import WorldOracle
    from ..errors import ManifestError

    run = ekb.run
    ref = scene
    if ref is None:
        app_id = str(run.get("appId", ""))
        if not app_id.startswith("world:"):
            raise ManifestError(ekb.folder or "<run>", "appId", f"is {app_id!r}: only world apps have ground truth")
        ref = app_id.split(":", 1)[1]
    width, height = int(run.get("frameWidth", 0)), int(run.get("frameHeight", 0))
    if not (width and height):
        width, height = _frame_size(ekb)
    return WorldOracle.from_scene(str(ref), width=width, height=height, hfov_deg=float(run.get("hfovDeg", 90.0)))


def _frame_size(ekb: EKB) -> tuple[int, int]:
    """An older run's frame size, read off one saved view frame (640×360 when there is none)."""
    import cv2

    for views in view_records(ekb).values():
        for v in views:
            if v.frame_path and ekb.folder is not None and (Path(ekb.folder) / v.frame_path).exists():
                img = cv2.imread(str(Path(ekb.folder) / v.frame_path))
                if img is not None:
                    return int(img.shape[1]), int(img.shape[0])
    return 640, 360
