"""The in-memory knowledge base of one run: records in, RDF triples out.

:class:`KnowledgeBase` is pure: it never touches the disk. Each ``add_*`` call appends
triples to the graph and to a pending list that :class:`~exploreai.ekb.store.RunWriter`
flushes at checkpoints, so the on-disk EKB is append-only. Statuses never change in place:
a trace keeps its first-pass ``ekb:status`` and ``finish`` adds ``ekb:finalStatus``.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Iterable

import pyoxigraph as ox
from oxrdflib._converter import from_ox, to_ox
from rdflib import RDF, XSD, Graph, Literal, URIRef

from .oxterms import OxTerms
from .records import (CoveragePoint, Failure, ModelCall, ObjectTrace, Recovery, RunInfo, Scan, Skip, View)
from .vocab import EKB, PREFIXES, run_iri, thing_iri

__all__ = ["KnowledgeBase", "new_graph", "TERM_PROPERTIES"]

Triple = tuple[URIRef, URIRef, object]

TERM_PROPERTIES = {"sem": EKB.semScore, "vis": EKB.visScore, "prom": EKB.promScore, "dist": EKB.distScore,
                   "repeat": EKB.repeatScore, "diversity": EKB.diversityScore}


def new_graph() -> Graph:
    """An empty graph on the pyoxigraph store, with the EKB prefixes bound."""
    g = Graph(store="Oxigraph")
    for prefix, ns in PREFIXES.items():
        g.bind(prefix, ns, override=True)
    return g


def _lit(value, terms: OxTerms) -> ox.Literal:
    """A record field's value as a typed literal (an rdflib ``Literal`` keeps its own type)."""
    if isinstance(value, Literal):
        return terms.term(value)
    if isinstance(value, bool):
        return ox.Literal("true" if value else "false", datatype=terms.iri(str(XSD.boolean)))
    if isinstance(value, int):
        return ox.Literal(str(value), datatype=terms.iri(str(XSD.integer)))
    if isinstance(value, float):
        return ox.Literal(str(value), datatype=terms.iri(str(XSD.double)))  # rdflib's lexical form too
    return ox.Literal(str(value))


def _shortfall(trace: ObjectTrace) -> tuple[str, ...]:
    """Expected angles without a confirmed view, when the first pass is short of ``required``.

    Views are only ever added (recovery appends), so a trace that is not short now never becomes
    short; ``lost-views`` starts from these few traces instead of scanning every trace.
    """
    if trace.expected is None:
        return ()
    confirmed = {v.angle for v in trace.views if v.confirmed}
    if len(confirmed & set(trace.expected.angles)) >= trace.expected.required:
        return ()
    return tuple(a for a in trace.expected.angles if a not in confirmed)


class KnowledgeBase:
    """The EKB being built during a run (or by a fixture builder)."""

    def __init__(self, run: RunInfo) -> None:
        self.run = run
        self.graph = new_graph()
        self.traces: dict[str, ObjectTrace] = {}
        self.coverage: list[CoveragePoint] = []
        self.model_calls: list[ModelCall] = []
        self.run_failures: list[Failure] = []
        self.finished = False
        self._pending: list[ox.Triple] = []
        self._ox = OxTerms()
        store = getattr(self.graph.store, "_inner", None)  # oxrdflib's pyoxigraph store
        self._ox_store = store if isinstance(store, ox.Store) else None
        self._ox_graph = to_ox(self.graph) if self._ox_store is not None else None
        self._emit(self._run_triples())

    # ------------------------------------------------------------------ plumbing
    @property
    def iri(self) -> URIRef:
        return run_iri(self.run.run_id)

    def _iri(self, *parts: str) -> URIRef:
        return thing_iri(self.run.run_id, *parts)

    def _emit(self, triples: Iterable[Triple]) -> None:
        """Add record triples (objects may be IRIs, literals or plain values; empty ones are
        skipped), as pyoxigraph terms built directly: rdflib's per-term conversion cost more than
        the rest of the write path."""
        terms = self._ox
        batch = [ox.Triple(terms.term(s), terms.term(p), terms.term(o) if isinstance(o, URIRef) else _lit(o, terms))
                 for s, p, o in triples if o is not None and o != ""]
        if self._ox_store is not None:  # straight into oxrdflib's store
            self._ox_store.extend([ox.Quad(t.subject, t.predicate, t.object, self._ox_graph) for t in batch])
        else:
            self.graph.addN((from_ox(t.subject), from_ox(t.predicate), from_ox(t.object), self.graph) for t in batch)
        self._pending.extend(batch)

    def pending(self) -> list[ox.Triple]:
        """Triples (pyoxigraph terms) added since the last :meth:`mark_flushed`."""
        return list(self._pending)

    def mark_flushed(self) -> None:
        self._pending.clear()

    # ------------------------------------------------------------------ records
    def _run_triples(self) -> list[Triple]:
        r, s = self.run, self.iri
        out = [(s, RDF.type, EKB.Run), (s, EKB.runId, r.run_id), (s, EKB.appId, r.app_id), (s, EKB.scene, r.scene),
               (s, EKB.sceneVersion, r.version), (s, EKB.taskMode, r.task_mode), (s, EKB.query, r.query),
               (s, EKB.grouped, r.grouped), (s, EKB.brain, r.brain), (s, EKB.model, r.model),
               (s, EKB.detector, r.detector), (s, EKB.weightsSha256, r.weights_sha256),
               (s, EKB.scoreWeights, ",".join(f"{w:g}" for w in r.score_weights)),
               (s, EKB.maxScanCycles, r.max_scan_cycles), (s, EKB.stepBudget, r.step_budget),
               (s, EKB.seed, r.seed), (s, EKB.configJson, r.config_json), (s, EKB.riskNotes, r.risk_notes),
               (s, EKB.buildSha256, r.build_sha256), (s, EKB.frameWidth, r.width or None),
               (s, EKB.frameHeight, r.height or None), (s, EKB.hfovDeg, float(r.hfov_deg) if r.hfov_deg else None),
               (s, EKB.reproducedFrom, r.reproduced_from or None), (s, EKB.appTransport, r.transport or None)]
        if r.started_at:
            out.append((s, EKB.startedAt, Literal(r.started_at, datatype=XSD.dateTime)))
        out += [(s, EKB.targetCategory, c) for c in r.target_categories]
        return out

    def add_scan(self, scan: Scan) -> URIRef:
        s = self._iri("scan", scan.id)
        out: list[Triple] = [(self.iri, EKB.hasScan, s), (s, RDF.type, EKB.Scan), (s, EKB.cycle, scan.cycle),
                             (s, EKB.tSeconds, float(scan.t_s))]
        for f in scan.frames:
            fi = self._iri("frame", f.id)
            out += [(s, EKB.hasFrame, fi), (fi, RDF.type, EKB.Frame), (fi, EKB.imagePath, f.path), (fi, EKB.x, f.x_m),
                    (fi, EKB.y, f.y_m), (fi, EKB.z, f.z_m), (fi, EKB.yaw, f.yaw_deg), (fi, EKB.pitch, f.pitch_deg),
                    (fi, EKB.step, f.step), (fi, EKB.tSeconds, float(f.t_s))]
        for d in scan.detections:
            di = self._iri("detection", d.id)
            x0, y0, x1, y1 = (float(v) for v in d.box)
            out += [(s, EKB.hasDetection, di), (di, RDF.type, EKB.Detection), (di, EKB.label, d.label),
                    (di, EKB.confidence, float(d.confidence)), (di, EKB.inFrame, self._iri("frame", d.frame)),
                    (di, EKB.boxX0, x0), (di, EKB.boxY0, y0), (di, EKB.boxX1, x1), (di, EKB.boxY1, y1)]
        self._emit(out)
        return s

    def add_skip(self, skip: Skip) -> URIRef:
        s = self._iri("skip", skip.id)
        self._emit([(self.iri, EKB.hasSkip, s), (s, RDF.type, EKB.Skip), (s, EKB.candidate, skip.candidate),
                    (s, EKB.category, skip.category), (s, EKB.reason, skip.reason), (s, EKB.cycle, skip.cycle)])
        return s

    def add_model_call(self, call: ModelCall) -> URIRef:
        """One call of a decision hook to a model; a try that failed carries its Failure."""
        s = self._iri("call", call.id)
        self.model_calls.append(call)
        out: list[Triple] = [
            (self.iri, EKB.hasModelCall, s), (s, RDF.type, EKB.ModelCall), (s, EKB.hook, call.hook),
            (s, EKB.model, call.model), (s, EKB.prompt, call.prompt), (s, EKB.response, call.response),
            (s, EKB.tokensIn, call.tokens_in), (s, EKB.tokensOut, call.tokens_out),
            (s, EKB.latencySeconds, float(call.latency_s)), (s, EKB.costUsd, float(call.cost_usd)),
            (s, EKB.attempt, call.attempt), (s, EKB.inputDigest, call.digest or None),
            (s, EKB.promptTemplate, call.template or None), (s, EKB.outcome, call.outcome),
            (s, EKB.fellBack, call.fallback)]
        if call.outcome != "accepted":
            fi = self._iri("call", call.id, "failure")
            out += [(s, EKB.hasFailure, fi), (fi, RDF.type, EKB.Failure), (fi, EKB.kind, call.outcome),
                    (fi, EKB.detail, call.error or None)]
        self._emit(out)
        return s

    def add_prompt_template(self, name: str, version: str, text: str) -> URIRef:
        """A prompt template the run's brain used (the paper releases its prompts with its artifact)."""
        s = self._iri("template", f"{name}@{version}")
        self._emit([(self.iri, EKB.usedTemplate, s), (s, RDF.type, EKB.PromptTemplate), (s, EKB.hook, name),
                    (s, EKB.templateVersion, version), (s, EKB.templateText, text)])
        return s

    def link_calls(self, trace_id: str, call_ids: tuple[str, ...]) -> None:
        """Model calls behind a later decision on a recorded trace (its self-verification)."""
        if not call_ids:
            return
        trace = self.traces[trace_id]
        self.traces[trace_id] = replace(trace, model_calls=trace.model_calls + tuple(call_ids))
        t = self._iri("trace", trace_id)
        self._emit([(t, EKB.decidedBy, self._iri("call", c)) for c in call_ids])

    def _view_triples(self, trace_iri: URIRef, trace_id: str, index: int, v: View) -> list[Triple]:
        vi = self._iri("trace", trace_id, "view", f"{index}-{v.angle}")
        return [(trace_iri, EKB.hasView, vi), (vi, RDF.type, EKB.View), (vi, EKB.angle, v.angle),
                (vi, EKB.yaw, float(v.yaw_deg)), (vi, EKB.tSeconds, float(v.t_s)), (vi, EKB.confirmed, v.confirmed),
                (vi, EKB.confidence, float(v.confidence)), (vi, EKB.cropPath, v.crop_path),
                (vi, EKB.framePath, v.frame_path), (vi, EKB.recovered, v.recovered),
                (vi, EKB.signature, " ".join(f"{x:.5g}" for x in v.signature)), (vi, EKB.step, int(v.step)),
                # one hop from the trace, for fast queries (views never change, so this stays true)
                (trace_iri, EKB.confirmedAngle, v.angle if v.confirmed else None)] + self._camera_triples(vi, v)

    @staticmethod
    def _camera_triples(vi: URIRef, v: View) -> list[Triple]:
        """Where the view's camera stood and looked, and the target's box in its frame."""
        out: list[Triple] = []
        if v.camera is not None:
            x, y, z, yaw, pitch = (float(c) for c in v.camera)
            out += [(vi, EKB.cameraX, x), (vi, EKB.cameraY, y), (vi, EKB.cameraZ, z), (vi, EKB.cameraYaw, yaw),
                    (vi, EKB.cameraPitch, pitch)]
        if v.box is not None:
            out += [(vi, p, float(b)) for p, b in zip((EKB.boxX0, EKB.boxY0, EKB.boxX1, EKB.boxY1), v.box)]
        return out

    def add_trace(self, trace: ObjectTrace, parent: URIRef | None = None) -> URIRef:
        """Append an object trace with everything hanging off it (members become traces too)."""
        if trace.id in self.traces:
            raise ValueError(f"trace {trace.id!r} was already added")
        self.traces[trace.id] = trace
        t = self._iri("trace", trace.id)
        x, y, z = (float(v) for v in trace.position)
        ex, ey, ez = (float(v) for v in trace.extent_m)
        out: list[Triple] = [
            (self.iri, EKB.hasTrace, t), (t, RDF.type, EKB.ObjectTrace), (t, EKB.traceId, trace.id),
            (t, EKB.category, trace.category), (t, EKB.x, x), (t, EKB.y, y), (t, EKB.z, z), (t, EKB.extentX, ex),
            (t, EKB.extentY, ey), (t, EKB.extentZ, ez), (t, EKB.status, trace.status),
            (t, EKB.group, trace.group or None), (t, EKB.rationale, trace.rationale or None),
            (t, EKB.reproduces, trace.reproduces or None)]
        if parent is not None:
            out.append((parent, EKB.member, t))
        out += [(t, EKB.supportedBy, self._iri("detection", d)) for d in trace.detections]
        out += [(t, EKB.exposedBy, self._iri("scan", s)) for s in trace.scans]
        out += [(t, EKB.decidedBy, self._iri("call", c)) for c in trace.model_calls]
        if trace.selected is not None:
            si = self._iri("trace", trace.id, "selected")
            sel = trace.selected
            out += [(t, EKB.selectedAs, si), (si, RDF.type, EKB.SelectedTarget), (si, EKB.reason, sel.reason),
                    (si, EKB.score, float(sel.score)), (si, EKB.cycle, sel.cycle)]
            extra = []
            for name, value in sel.terms:
                if name in TERM_PROPERTIES:
                    out.append((si, TERM_PROPERTIES[name], float(value)))
                else:
                    extra.append(f"{name}={value:g}")
            if extra:
                out.append((si, EKB.scoreTerms, ";".join(extra)))
        if trace.path is not None:
            out += self._path_triples(t, ("trace", trace.id, "path"), trace.path)
        for i, v in enumerate(trace.views):
            out += self._view_triples(t, trace.id, i, v)
        if trace.expected is not None:
            ei = self._iri("trace", trace.id, "expected")
            out += [(t, EKB.expects, ei), (ei, RDF.type, EKB.ExpectedViews), (ei, EKB.required, trace.expected.required),
                    (ei, EKB.reason, trace.expected.reason)]
            out += [(ei, EKB.expectedAngle, a) for a in trace.expected.angles]
            out.append((ei, EKB.expectedAngles, ",".join(trace.expected.angles)))  # the same, as one value
            out += [(t, EKB.missingAngle, a) for a in _shortfall(trace)]
        if trace.recovery is not None:
            out += self._recovery_triples(t, trace.id, trace.recovery)
        for i, f in enumerate(trace.failures):
            fi = self._iri("trace", trace.id, "failure", str(i))
            out += [(t, EKB.hasFailure, fi), (fi, RDF.type, EKB.Failure), (fi, EKB.kind, f.kind),
                    (fi, EKB.detail, f.detail), (fi, EKB.step, f.step)]
        self._emit(out)
        for member in trace.members:
            self.add_trace(member, parent=t)
        return t

    def _path_triples(self, owner: URIRef, parts: tuple[str, ...], path) -> list[Triple]:
        pi = self._iri(*parts)
        out: list[Triple] = [(owner, EKB.path, pi), (pi, RDF.type, EKB.NavigationPath), (pi, EKB.outcome, path.outcome),
                             (pi, EKB.returned, path.returned)]
        for i, w in enumerate(path.waypoints):
            wi = self._iri(*parts, f"w{i:04d}")
            out += [(pi, EKB.hasWaypoint, wi), (wi, RDF.type, EKB.Waypoint), (wi, EKB["index"], i),
                    (wi, EKB.x, float(w.x_m)), (wi, EKB.z, float(w.z_m)), (wi, EKB.yaw, float(w.yaw_deg)),
                    (wi, EKB.phase, w.phase), (wi, EKB.step, w.step)]
        return out

    def _recovery_triples(self, t: URIRef, trace_id: str, rec: Recovery) -> list[Triple]:
        ri = self._iri("trace", trace_id, "recovery")
        out = [(t, EKB.recovery, ri), (ri, RDF.type, EKB.Recovery), (ri, EKB.attempted, rec.attempted),
               (ri, EKB.result, rec.result), (ri, EKB.side, rec.side), (ri, EKB.reason, rec.reason)]
        if rec.path is not None:
            out += self._path_triples(ri, ("trace", trace_id, "recovery", "path"), rec.path)
        return out + [(ri, EKB.viewAdded, a) for a in rec.views_added]

    def add_recovery(self, trace_id: str, recovery: Recovery, views: tuple[View, ...] = ()) -> None:
        """Record a self-verification pass on a trace, with the views it captured."""
        trace = self.traces[trace_id]
        if trace.recovery is not None:
            raise ValueError(f"trace {trace_id!r} already has a recovery record")
        t = self._iri("trace", trace_id)
        out = self._recovery_triples(t, trace_id, recovery)
        for i, v in enumerate(views, start=len(trace.views)):
            out += self._view_triples(t, trace_id, i, v)
        self.traces[trace_id] = replace(trace, recovery=recovery, views=trace.views + tuple(views))
        self._emit(out)

    def add_run_failure(self, failure: Failure) -> URIRef:
        """A failure of the run itself, not of one trace (the app hung, disconnected, sent garbage)."""
        self.run_failures.append(failure)
        fi = self._iri("failure", str(len(self.run_failures) - 1))
        self._emit([(self.iri, EKB.hasFailure, fi), (fi, RDF.type, EKB.Failure), (fi, EKB.kind, failure.kind),
                    (fi, EKB.detail, failure.detail), (fi, EKB.step, failure.step)])
        return fi

    def add_coverage(self, point: CoveragePoint) -> None:
        self.coverage.append(point)

    def final_status(self, trace: ObjectTrace) -> str:
        if trace.recovery is not None and trace.recovery.result == "recovered":
            return "recovered"
        return trace.status

    def finish(self, ended_at: str = "", wall_s: float = 0.0, end: str = "finished") -> None:
        """Close the run: final statuses, end time, how it ended (``finished``, ``budget_exhausted``,
        ``app_failed``) and model-usage totals."""
        if self.finished:
            return
        out: list[Triple] = []
        for tid, trace in self.traces.items():
            out.append((self._iri("trace", tid), EKB.finalStatus, self.final_status(trace)))
        s = self.iri
        if ended_at:
            out.append((s, EKB.endedAt, Literal(ended_at, datatype=XSD.dateTime)))
        out += [(s, EKB.wallSeconds, float(wall_s)), (s, EKB.endReason, end),
                (s, EKB.tokensIn, sum(c.tokens_in for c in self.model_calls)),
                (s, EKB.tokensOut, sum(c.tokens_out for c in self.model_calls)),
                (s, EKB.costUsd, float(sum(c.cost_usd for c in self.model_calls)))]
        self._emit(out)
        self.finished = True
