"""A loaded EKB: the graph (pyoxigraph store), SPARQL presets, a networkx view, DuckDB metrics."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import networkx as nx
import pandas as pd
from rdflib import Graph, Literal

from ..errors import RunFolderError
from .graph import KnowledgeBase
from .metrics import read_metrics, target_rows
from .nxview import to_networkx
from .queries import PRESETS, run_preset, run_query
from .store import FORMAT, _atomic_write, _README, copy_media, read_graph, read_run_json, write_graph_chunk
from .vocab import EKB as NS
from .vocab import run_iri

__all__ = ["EKB", "load"]

_USAGE = """PREFIX ekb: <urn:exploreai:ekb:>
SELECT (COUNT(?c) AS ?model_calls) (SUM(IF(?a = 1, 1, 0)) AS ?decisions) (SUM(?tin) AS ?tokens_in)
       (SUM(?tout) AS ?tokens_out) (SUM(?cost) AS ?cost_usd) (SUM(IF(?fb, 1, 0)) AS ?fallbacks)
       (SUM(IF(?o = "replay_mismatch", 1, 0)) AS ?replay_mismatches) WHERE {
  ?c a ekb:ModelCall ; ekb:tokensIn ?tin ; ekb:tokensOut ?tout ; ekb:costUsd ?cost .
  OPTIONAL { ?c ekb:attempt ?a } OPTIONAL { ?c ekb:fellBack ?fb } OPTIONAL { ?c ekb:outcome ?o }
}"""


class EKB:
    """One run's knowledge base, read-only. Create with :func:`load` or :meth:`from_kb`."""

    def __init__(self, graph: Graph, folder: Path | None = None, meta: dict | None = None,
                 targets: pd.DataFrame | None = None) -> None:
        self.graph = graph
        self.folder = folder
        self.meta = meta or {}
        self._targets = targets  # per-trace table; read from metrics.duckdb when None
        self._nx: nx.MultiDiGraph | None = None

    @classmethod
    def from_kb(cls, kb: KnowledgeBase) -> "EKB":
        """A read-only view of a knowledge base still in memory (e.g. mid-run in a notebook)."""
        return cls(kb.graph, None, {"format": FORMAT, "run_id": kb.run.run_id}, target_rows(kb))

    def __repr__(self) -> str:
        where = f" at {self.folder}" if self.folder else ""
        return f"EKB({self.meta.get('run_id', '?')!r}, {len(self.graph)} triples{where})"

    @property
    def run_id(self) -> str:
        return str(self.meta.get("run_id", ""))

    @property
    def run(self) -> dict:
        """Run-level values (app, scene, task, brain, totals) as a dict of property → value(s)."""
        out: dict = {}
        for p, o in self.graph.predicate_objects(run_iri(self.run_id)):
            if isinstance(o, Literal) and str(p).startswith(str(NS)):
                key = str(p)[len(str(NS)):]
                value = o.toPython()
                if key == "targetCategory":
                    out.setdefault(key, []).append(value)
                else:
                    out[key] = value
        return out

    def query(self, sparql: str) -> pd.DataFrame | bool:
        """Run a read-only SPARQL query (updates are refused)."""
        return run_query(self.graph, sparql)

    def model_usage(self) -> dict:
        """The run's model calls in total: calls (tries), decisions (first tries), tokens in and out,
        cost in US dollars, decisions that fell back to the rules brain, replay mismatches."""
        df = self.query(_USAGE)
        row = df.iloc[0].to_dict() if len(df) else {}
        out = {k: int(row.get(k) or 0) for k in ("model_calls", "decisions", "tokens_in", "tokens_out", "fallbacks",
                                                 "replay_mismatches")}
        out["cost_usd"] = float(row.get("cost_usd") or 0.0)
        return out

    def preset(self, name: str, **params) -> pd.DataFrame:
        """A named query, e.g. ``preset("lost-views", category="shelf")``; see ``PRESETS``."""
        return run_preset(self.graph, name, **params)

    presets = PRESETS

    def traces(self, category: str | None = None) -> pd.DataFrame:
        """Every object trace, one row each (the ``targets`` table): ``status`` is the final status
        (after recovery), ``first_status`` the first pass's; views, path outcome, position, counts."""
        df = self.metrics("targets").rename(columns={"status": "first_status", "final_status": "status"})
        if category is not None:
            df = df[df["category"] == category]
        return df.sort_values("trace_id").reset_index(drop=True)

    def metrics(self, table: str = "targets") -> pd.DataFrame:
        """DuckDB metrics: ``targets`` (per trace) or ``coverage`` (over time)."""
        if table == "targets" and self._targets is not None:
            return self._targets.copy()
        if self.folder is None:
            raise RunFolderError("<memory>", "metrics live in the run folder; checkpoint the run first")
        return read_metrics(self.folder / "metrics.duckdb", table)

    def nx(self) -> nx.MultiDiGraph:
        """The networkx view (built once): objects, views, paths, failures, ... as nodes."""
        if self._nx is None:
            self._nx = to_networkx(self.graph)
        return self._nx

    def save(self, dest: str | Path) -> Path:
        """Write this EKB as a new run folder (one graph chunk, metrics and media copied)."""
        dest = Path(dest)
        if dest.exists() and any(dest.iterdir()):
            raise RunFolderError(str(dest), "exists and is not empty; save into a new folder")
        dest.mkdir(parents=True, exist_ok=True)
        _atomic_write(dest / "run.json", json.dumps(self.meta, indent=2) + "\n")
        _atomic_write(dest / "README.md", _README)
        write_graph_chunk(dest, list(self.graph))
        if self.folder is not None:
            if (self.folder / "metrics.duckdb").exists():
                shutil.copy2(self.folder / "metrics.duckdb", dest / "metrics.duckdb")
            copy_media(self.folder, dest)
        return dest


def load(run_dir: str | Path) -> EKB:
    """Load a run folder written by exploreai (no app needed)."""
    folder = Path(run_dir)
    meta = read_run_json(folder)
    return EKB(read_graph(folder), folder, meta)
