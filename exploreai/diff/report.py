"""A diff's report: a table, JSON, and an RDF graph linking baseline and candidate traces.

:func:`diff` loads two run folders (or takes loaded EKBs), checks they are runs of one scene,
and returns a :class:`DiffReport`. Its graph is queryable with SPARQL like any EKB
(:data:`DIFF_PRESETS`: "which shelves lost views since the baseline").
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass
from pathlib import Path

import pandas as pd
from rdflib import RDF, Graph, Literal, URIRef

from ..ekb.artifact import EKB, load
from ..ekb.graph import new_graph
from ..ekb.vocab import EKB as NS
from ..ekb.vocab import safe_id, thing_iri
from ..errors import RunFolderError
from ..sides import ANGLES
from .classify import Finding, diff_runs
from .policy import Tolerance
from .traces import RunEvidence, read_run

__all__ = ["DIFF_FORMAT", "DiffReport", "diff", "DIFF_PRESETS"]

DIFF_FORMAT = "exploreai-diff/1"

DIFF_PRESETS = {
    "lost-views-since": ("objects of a category that lost views since the baseline", """
PREFIX ekb: <urn:exploreai:ekb:>
SELECT ?baseline_trace ?category ?side ?evidence WHERE {{
  ?r a ekb:Regression ; ekb:regressionCategory "lost_view" ; ekb:objectCategory ?category ;
     ekb:baselineTrace/ekb:traceId ?baseline_trace ; ekb:lostSide ?side ; ekb:evidence ?evidence .
  {filter}
}} ORDER BY ?baseline_trace ?side"""),
    "regressions": ("every flagged regression with its traces", """
PREFIX ekb: <urn:exploreai:ekb:>
SELECT ?kind ?category ?baseline_trace ?candidate_trace ?evidence WHERE {{
  ?r a ekb:Regression ; ekb:regressionCategory ?kind ; ekb:objectCategory ?category ; ekb:evidence ?evidence .
  OPTIONAL {{ ?r ekb:baselineTrace/ekb:traceId ?baseline_trace }}
  OPTIONAL {{ ?r ekb:candidateTrace/ekb:traceId ?candidate_trace }}
  {filter}
}} ORDER BY ?kind ?category"""),
}


@dataclass(frozen=True)
class DiffReport:
    base: RunEvidence
    cand: RunEvidence
    policy: Tolerance
    findings: tuple[Finding, ...]
    pairs: int = 1  # run pairs a regression had to hold in (see :mod:`.confirm`)
    merged: tuple[dict, dict] = ({}, {})  # per run, trace id -> the trace with its duplicates' views merged in
    rechecks: tuple[str, ...] = ()  # the re-check runs' folders (:mod:`.recheck`), where findings were re-checked

    def _trace(self, side: int, trace_id: str):
        run = (self.base, self.cand)[side]
        return self.merged[side].get(trace_id) or run.trace(trace_id)

    def baseline_trace(self, trace_id: str):
        """The baseline's trace ``trace_id`` as the diff compared it (its duplicates' views merged in)."""
        try:
            return self._trace(0, trace_id)
        except StopIteration:
            return None

    @property
    def regressions(self) -> tuple[Finding, ...]:
        return tuple(f for f in self.findings if f.flagged)

    @property
    def notes(self) -> tuple[Finding, ...]:
        return tuple(f for f in self.findings if not f.flagged)

    @property
    def exit_code(self) -> int:
        """0 when nothing regressed, 1 when something did (the CLI's exit status)."""
        return 1 if self.regressions else 0

    def counts(self) -> dict[str, int]:
        out: dict[str, int] = {}
        for f in self.regressions:
            out[f.category] = out.get(f.category, 0) + 1
        return out

    # ------------------------------------------------------------------ evidence
    def frames(self, f: Finding) -> dict[str, dict[str, str]]:
        """Per side, the baseline's and the candidate's saved frame (absolute paths; '' where a
        run has no confirmed view of that side)."""
        out = {}
        b = self._trace(0, f.baseline) if f.baseline else None
        c = self._trace(1, f.candidate) if f.candidate else None
        if b is not None and c is not None:
            c = c.named_as(b)  # side by side as the baseline names them (a finding's sides do)
        for side in ANGLES:
            vb = b.view(side) if b else None
            vc = c.view(side) if c else None
            out[side] = {"baseline": str(Path(self.base.folder) / vb.frame_path) if vb and vb.frame_path else "",
                         "candidate": str(Path(self.cand.folder) / vc.frame_path) if vc and vc.frame_path else ""}
        return out

    def rows(self, notes: bool = False) -> list[dict]:
        rows = []
        for f in (self.findings if notes else self.regressions):
            d = asdict(f)
            d["sides"] = list(f.sides)
            d["frames"] = self.frames(f)
            rows.append(d)
        return rows

    def frame(self, notes: bool = False) -> pd.DataFrame:
        """One row per regression (with ``notes``, the unflagged findings too)."""
        cols = ["category", "object_category", "baseline", "candidate", "evidence", "sides", "distance_m",
                "appearance", "flagged"]
        rows = self.rows(notes)
        df = pd.DataFrame(rows, columns=cols + ["frames"]) if rows else pd.DataFrame(columns=cols + ["frames"])
        return df[cols + ["frames"]]

    def to_dict(self) -> dict:
        return {"format": DIFF_FORMAT, "scene": self.base.scene,
                "baseline": {"run": self.base.run_id, "version": self.base.version, "folder": self.base.folder},
                "candidate": {"run": self.cand.run_id, "version": self.cand.version, "folder": self.cand.folder},
                "policy": self.policy.record(), "run_pairs": self.pairs, "rechecks": list(self.rechecks),
                "regressed": bool(self.regressions), "counts": self.counts(),
                "regressions": self.rows(), "notes": [r for r in self.rows(notes=True) if not r["flagged"]]}

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), indent=2) + "\n"

    # ------------------------------------------------------------------ graph
    def graph(self) -> Graph:
        """The diff as RDF: one ``ekb:Regression`` (or ``ekb:DiffNote``) per finding, linked to
        the baseline's and candidate's trace IRIs (which carry their trace id and category, so
        the graph answers questions on its own and joins with either run's EKB)."""
        g = new_graph()
        d = URIRef(f"urn:exploreai:diff:{safe_id(self.base.run_id)}..{safe_id(self.cand.run_id)}")
        g.add((d, RDF.type, NS.Diff))
        g.add((d, NS.baselineRun, Literal(self.base.run_id)))
        g.add((d, NS.candidateRun, Literal(self.cand.run_id)))
        g.add((d, NS.policyJson, Literal(json.dumps(self.policy.record(), sort_keys=True))))
        for i, f in enumerate(self.findings):
            r = URIRef(f"{d}/finding/{i}")
            g.add((d, NS.hasFinding, r))
            g.add((r, RDF.type, NS.Regression if f.flagged else NS.DiffNote))
            g.add((r, NS.regressionCategory, Literal(f.category)))
            g.add((r, NS.objectCategory, Literal(f.object_category)))
            g.add((r, NS.evidence, Literal(f.evidence)))
            for side in f.sides:
                g.add((r, NS.lostSide if f.category == "lost_view" else NS.findingSide, Literal(side)))
            if f.distance_m is not None:
                g.add((r, NS.distanceM, Literal(float(f.distance_m))))
            same_id = self.base.run_id == self.cand.run_id
            for prop, run, tid, role in ((NS.baselineTrace, self.base, f.baseline, "baseline"),
                                         (NS.candidateTrace, self.cand, f.candidate, "candidate")):
                if tid:
                    # two runs may share an id (the id is the --out folder's name): keep them apart
                    t = thing_iri(f"{run.run_id}@{role}" if same_id else run.run_id, "trace", tid)
                    tr = run.trace(tid)
                    g.add((r, prop, t))
                    g.add((t, RDF.type, NS.ObjectTrace))
                    g.add((t, NS.traceId, Literal(tid)))
                    g.add((t, NS.run, Literal(run.run_id)))
                    g.add((t, NS.category, Literal(tr.category)))
        return g

    def nx(self):
        """The diff graph as networkx (findings and the traces they link, as nodes)."""
        from ..ekb.nxview import to_networkx

        return to_networkx(self.graph())

    def query(self, sparql: str):
        from ..ekb.queries import run_query

        return run_query(self.graph(), sparql)

    def preset(self, name: str, category: str | None = None) -> pd.DataFrame:
        from ..ekb.queries import run_query
        from ..errors import QueryError

        if name not in DIFF_PRESETS:
            raise QueryError(f"no diff preset {name!r}; presets: {', '.join(DIFF_PRESETS)}")
        if category is not None and not category.replace("_", "").isalnum():
            raise QueryError(f"category must be a word (got {category!r})")
        flt = f'FILTER(?category = "{category}")' if category else ""
        return run_query(self.graph(), DIFF_PRESETS[name][1].format(filter=flt))


def _load(run) -> EKB:
    """A run to diff; one whose app failed mid-run is refused: what it never reached would read
    as missing objects, regressions that are not."""
    ekb = run if isinstance(run, EKB) else load(run)
    if ekb.run.get("endReason") == "app_failed":
        failure = ekb.query("PREFIX ekb: <urn:exploreai:ekb:> SELECT ?d WHERE { ?r a ekb:Run ; ekb:hasFailure ?f . "
                            "?f ekb:detail ?d }")
        why = f" ({failure['d'][0]})" if len(failure) else ""
        raise RunFolderError(str(ekb.folder or ekb.run_id), f"ended because its app failed{why}: a partial run "
                                                            "cannot be diffed; run it again")
    return ekb


def diff(baseline, candidate, policy: Tolerance = Tolerance(), base_reruns=(), cand_reruns=()) -> DiffReport:
    """Diff two runs (run folders or loaded EKBs) of one scene. With re-runs of either version
    (``base_reruns``, ``cand_reruns``), a regression is reported only when the diff of every
    baseline run against every candidate run has it (:func:`~exploreai.diff.confirm.confirm`).
    Raises :class:`~exploreai.errors.RunFolderError` for a folder that is no run, a corrupt EKB,
    or runs of different scenes."""
    from .confirm import confirm

    bases = [read_run(_load(b)) for b in (baseline, *base_reruns)]
    cands = [read_run(_load(c)) for c in (candidate, *cand_reruns)]
    for run in bases[1:] + cands:
        if run.scene != bases[0].scene:
            raise RunFolderError(run.folder, f"is a run of {run.scene!r}, the baseline {bases[0].folder} of "
                                             f"{bases[0].scene!r}: diff runs of one scene")
    from .match import merge_duplicates

    def merged(run: RunEvidence) -> dict:
        return {t.trace_id: t for t in merge_duplicates([t for t in run.traces if t.documented], policy)[0]}

    reports = [DiffReport(b, c, policy, tuple(diff_runs(b, c, policy)), merged=(merged(b), merged(c)))
               for b in bases for c in cands]
    return confirm(reports)
