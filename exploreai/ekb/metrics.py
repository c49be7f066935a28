"""Per-target metrics, coverage over time and model calls, in a DuckDB file beside the graph."""

from __future__ import annotations

import threading
from pathlib import Path

import pandas as pd

from .graph import KnowledgeBase

__all__ = ["TABLES", "metric_frames", "target_rows", "write_metrics", "write_metric_frames", "read_metrics"]

TABLES = ("targets", "coverage", "model_calls")
_TARGET_COLUMNS = ["trace_id", "category", "group_label", "parent", "status", "final_status", "views_confirmed",
                   "views_required", "path_outcome", "path_phases", "returned", "detections", "scans", "failures",
                   "x", "y", "z"]
_COVERAGE_COLUMNS = ["step", "t_s", "traces", "completed", "views", "frames"]
_TARGETS_DDL = """CREATE TABLE IF NOT EXISTS targets (trace_id VARCHAR PRIMARY KEY, category VARCHAR,
    group_label VARCHAR, parent VARCHAR, status VARCHAR, final_status VARCHAR, views_confirmed INTEGER,
    views_required INTEGER, path_outcome VARCHAR, path_phases VARCHAR, returned BOOLEAN, detections INTEGER,
    scans INTEGER, failures INTEGER, x DOUBLE, y DOUBLE, z DOUBLE)"""
_CALL_COLUMNS = ["call_id", "hook", "model", "attempt", "outcome", "fallback", "tokens_in", "tokens_out", "latency_s",
                 "cost_usd", "template"]
_CALLS_DDL = """CREATE TABLE IF NOT EXISTS model_calls (call_id VARCHAR PRIMARY KEY, hook VARCHAR, model VARCHAR,
    attempt INTEGER, outcome VARCHAR, fallback BOOLEAN, tokens_in INTEGER, tokens_out INTEGER, latency_s DOUBLE,
    cost_usd DOUBLE, template VARCHAR)"""
_COVERAGE_DDL = """CREATE TABLE IF NOT EXISTS coverage (step INTEGER, t_s DOUBLE, traces INTEGER, completed INTEGER,
    views INTEGER, frames INTEGER)"""


def target_rows(kb: KnowledgeBase) -> pd.DataFrame:
    parent = {m.id: t.id for t in kb.traces.values() for m in t.members}
    rows = []
    for trace in kb.traces.values():
        rows.append({
            "trace_id": trace.id, "category": trace.category, "group_label": trace.group or None,
            "parent": parent.get(trace.id), "status": trace.status, "final_status": kb.final_status(trace),
            "views_confirmed": len({v.angle for v in trace.views if v.confirmed}),
            "views_required": trace.expected.required if trace.expected else None,
            "path_outcome": trace.path.outcome if trace.path else None,
            "path_phases": ",".join(sorted(trace.path.phases())) if trace.path else None,
            "returned": trace.path.returned if trace.path else None,
            "detections": len(trace.detections), "scans": len(trace.scans), "failures": len(trace.failures),
            "x": trace.position[0], "y": trace.position[1], "z": trace.position[2],
        })
    return pd.DataFrame(rows, columns=_TARGET_COLUMNS)


def metric_frames(kb: KnowledgeBase) -> tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame]:
    """The ``targets``, ``coverage`` and ``model_calls`` tables of ``kb`` as they stand (a snapshot)."""
    calls = pd.DataFrame([{"call_id": c.id, "hook": c.hook, "model": c.model, "attempt": c.attempt,
                           "outcome": c.outcome, "fallback": c.fallback, "tokens_in": c.tokens_in,
                           "tokens_out": c.tokens_out, "latency_s": c.latency_s, "cost_usd": c.cost_usd,
                           "template": c.template} for c in kb.model_calls], columns=_CALL_COLUMNS)
    return target_rows(kb), pd.DataFrame([vars(p) for p in kb.coverage], columns=_COVERAGE_COLUMNS), calls


def write_metrics(path: Path, kb: KnowledgeBase) -> None:
    """Replace ``targets`` and append new ``coverage`` rows, in one transaction."""
    write_metric_frames(path, *metric_frames(kb))


#: one DuckDB connection at a time in this process: a run's metrics are written on a thread
#: (see ``RunWriter``), and DuckDB refuses a read-only connection to a file open for writing
_FILE_LOCK = threading.Lock()


def write_metric_frames(path: Path, targets: pd.DataFrame, coverage: pd.DataFrame,
                        calls: pd.DataFrame | None = None) -> None:
    """:func:`write_metrics` for tables already taken (:func:`metric_frames`)."""
    with _FILE_LOCK:
        _write(path, targets, coverage, calls if calls is not None else pd.DataFrame(columns=_CALL_COLUMNS))


def _write(path: Path, targets: pd.DataFrame, coverage: pd.DataFrame, calls: pd.DataFrame) -> None:
    import duckdb

    con = duckdb.connect(str(path))
    try:
        con.execute("BEGIN")
        con.register("targets_df", targets)
        con.register("coverage_df", coverage)
        con.register("calls_df", calls.astype({"attempt": "int64", "tokens_in": "int64", "tokens_out": "int64",
                                               "fallback": "bool", "latency_s": "float64", "cost_usd": "float64"}))
        con.execute(_TARGETS_DDL)
        con.execute(_COVERAGE_DDL)
        con.execute(_CALLS_DDL)
        con.execute("DELETE FROM targets")
        con.execute("INSERT INTO targets SELECT * FROM targets_df")
        con.execute("DELETE FROM model_calls")
        con.execute("INSERT INTO model_calls SELECT * FROM calls_df")
        con.execute("INSERT INTO coverage SELECT * FROM coverage_df "
                    "WHERE step > (SELECT coalesce(max(step), -1) FROM coverage)")
        con.execute("COMMIT")
    finally:
        con.close()


def read_metrics(path: Path, table: str) -> pd.DataFrame:
    from ..errors import RunFolderError

    if table not in TABLES:
        raise RunFolderError(str(path), f"no metrics table {table!r}; tables: {', '.join(TABLES)}")
    with _FILE_LOCK:
        return _read(path, table)


def _read(path: Path, table: str) -> pd.DataFrame:
    import duckdb

    from ..errors import RunFolderError

    if not path.exists():
        raise RunFolderError(str(path), "missing metrics file")
    try:
        con = duckdb.connect(str(path), read_only=True)
    except duckdb.Error as exc:
        raise RunFolderError(str(path), f"not a DuckDB file ({str(exc).splitlines()[0]})") from None
    try:
        return con.execute(f"SELECT * FROM {table} ORDER BY 1").df()
    except duckdb.Error as exc:
        raise RunFolderError(str(path), f"table {table!r} unreadable ({str(exc).splitlines()[0]})") from None
    finally:
        con.close()
