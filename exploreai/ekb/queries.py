"""SPARQL over an EKB: read-only raw queries and presets that answer testers' questions.

Presets return pandas DataFrames; ``{category}``-style parameters are validated and
escaped before they reach the query. Raw queries are parsed first: an update (INSERT,
DELETE, LOAD, CLEAR, ...) is refused with :class:`~exploreai.errors.ReadOnlyQueryError`.
"""

from __future__ import annotations

import gc
import re
from dataclasses import dataclass
from typing import Callable

import pandas as pd
from rdflib import Graph

from ..errors import QueryError, ReadOnlyQueryError
from ..sides import ANGLES

__all__ = ["PRESETS", "Preset", "run_query", "run_preset", "check_read_only"]

_PREFIX = "PREFIX ekb: <urn:exploreai:ekb:>\n"


@dataclass(frozen=True)
class Preset:
    name: str
    description: str
    query: str  # with an optional {filter} placeholder
    params: tuple[str, ...] = ()
    post: Callable[[pd.DataFrame], pd.DataFrame] | None = None  # shaping done in pandas


def _missing_angles(df: pd.DataFrame) -> pd.DataFrame:
    """Expected angles minus confirmed ones, in front/left/back/right order."""

    def angles(text) -> set[str]:
        return set(text.split(",")) if isinstance(text, str) else set()

    df = df.copy()
    df["missing"] = [",".join(a for a in ANGLES if a in angles(e) - angles(c))
                     for e, c in zip(df["expected"], df["confirmed"])]
    return df.drop(columns=["expected", "confirmed"])


# Each preset starts from the few nodes that can answer it (failures, missing angles, skips,
# unconfirmed views) and aggregates over the trace's own links, with no correlated subqueries,
# so pyoxigraph answers within 100 ms on runs of ten thousand traces (benchmarks/ekb_scale.py).
# In failed-paths the trace's own values after the sub-select are OPTIONAL on purpose: pyoxigraph
# then looks them up per row (a for-loop left join) instead of hash-joining every trace (7x slower
# for its ~5% of rows); lost-views keeps about a third of the rows, where the hash join is faster.
# The full per-trace listing is a table, not a question: it lives in DuckDB (`EKB.traces()`).
PRESETS: dict[str, Preset] = {p.name: p for p in [
    Preset("lost-views", "traces that miss expected views (which shelves lost views?)", _PREFIX + """
SELECT ?trace_id ?category (COALESCE(?final, ?first) AS ?status) ?views_required
       (COUNT(DISTINCT ?a) AS ?views_confirmed) ?expected (GROUP_CONCAT(DISTINCT ?a; separator=",") AS ?confirmed)
  WHERE {
  { SELECT DISTINCT ?t WHERE { ?t ekb:missingAngle ?m } }
  ?t ekb:expects ?e ; ekb:traceId ?trace_id ; ekb:category ?category ; ekb:status ?first .
  ?e ekb:required ?views_required ; ekb:expectedAngles ?expected .
  OPTIONAL { ?t ekb:finalStatus ?final }
  OPTIONAL { ?t ekb:confirmedAngle ?a . ?e ekb:expectedAngle ?a }
  {filter}
} GROUP BY ?t ?trace_id ?category ?first ?final ?views_required ?expected
  HAVING (COUNT(DISTINCT ?a) < ?views_required) ORDER BY ?trace_id""", ("category",), _missing_angles),
    Preset("failed-paths", "traces whose navigation failed or was blocked (the first pass's or the recovery's walk)",
           _PREFIX + """
SELECT ?trace_id ?category ?outcome ?recovery_outcome (GROUP_CONCAT(DISTINCT ?k; separator=",") AS ?failures) WHERE {
  { SELECT DISTINCT ?t WHERE {
      ?t a ekb:ObjectTrace .
      { ?t ekb:path ?p . ?p ekb:outcome ?o . FILTER(?o != "reached") }
      UNION { ?t ekb:recovery/ekb:path ?p . ?p ekb:outcome ?o . FILTER(?o != "reached") }
      UNION { ?t ekb:hasFailure ?f . ?f ekb:kind ?fk . FILTER(?fk IN ("path_failure", "blocked", "target_lost")) } } }
  ?t ekb:traceId ?trace_id ; ekb:category ?category .
  OPTIONAL { ?t ekb:path/ekb:outcome ?outcome }
  OPTIONAL { ?t ekb:recovery/ekb:path/ekb:outcome ?recovery_outcome }
  OPTIONAL { ?t ekb:hasFailure/ekb:kind ?k . FILTER(?k IN ("path_failure", "blocked", "target_lost")) }
  {filter}
} GROUP BY ?t ?trace_id ?category ?outcome ?recovery_outcome ORDER BY ?trace_id""", ("category",)),
    Preset("unconfirmed-views", "saved views the detector did not confirm", _PREFIX + """
SELECT ?trace_id ?category ?angle ?yaw ?frame_path WHERE {
  ?v ekb:confirmed false ; ekb:angle ?angle ; ekb:yaw ?yaw .
  ?t ekb:hasView ?v ; ekb:traceId ?trace_id ; ekb:category ?category .
  OPTIONAL { ?v ekb:framePath ?frame_path }
  {filter}
} ORDER BY ?trace_id ?angle""", ("category",)),
    Preset("skips", "what the planner skipped, and why", _PREFIX + """
SELECT ?candidate ?category ?reason ?cycle WHERE {
  ?s a ekb:Skip ; ekb:candidate ?candidate ; ekb:category ?category ; ekb:reason ?reason ; ekb:cycle ?cycle .
  {filter}
} ORDER BY ?cycle ?candidate""", ("category",)),
    Preset("recoveries", "self-verification attempts and their outcomes", _PREFIX + """
SELECT ?trace_id ?category ?attempted ?result ?side (GROUP_CONCAT(DISTINCT ?va; separator=",") AS ?views_added)
       ?reason WHERE {
  ?r ekb:attempted ?attempted ; ekb:result ?result .
  ?t ekb:recovery ?r ; ekb:traceId ?trace_id ; ekb:category ?category .
  OPTIONAL { ?r ekb:side ?side } OPTIONAL { ?r ekb:reason ?reason } OPTIONAL { ?r ekb:viewAdded ?va }
  {filter}
} GROUP BY ?r ?trace_id ?category ?attempted ?result ?side ?reason ORDER BY ?trace_id""", ("category",)),
    Preset("model-calls", "model calls per decision hook: count, tokens, cost, latency", _PREFIX + """
SELECT ?hook (COUNT(?c) AS ?calls) (SUM(?tin) AS ?tokens_in) (SUM(?tout) AS ?tokens_out) (SUM(?cost) AS ?cost_usd)
       (AVG(?lat) AS ?mean_latency_s) WHERE {
  ?c a ekb:ModelCall ; ekb:hook ?hook ; ekb:tokensIn ?tin ; ekb:tokensOut ?tout ; ekb:costUsd ?cost ;
     ekb:latencySeconds ?lat .
} GROUP BY ?hook ORDER BY ?hook"""),
]}

_CATEGORY = re.compile(r"^[A-Za-z][A-Za-z0-9_ -]{0,63}$")


def _filter(preset: Preset, params: dict) -> str:
    unknown = set(params) - set(preset.params)
    if unknown:
        allowed = ", ".join(preset.params) or "none"
        raise QueryError(f"preset {preset.name!r} takes no parameter {sorted(unknown)[0]!r} (parameters: {allowed})")
    category = params.get("category")
    if category is None:
        return ""
    if not _CATEGORY.match(str(category)):
        raise QueryError(f"category must be a plain name (got {category!r})")
    return f'FILTER(?category = "{category}")'


def _frame(result) -> pd.DataFrame:
    names = [str(v) for v in result.vars]
    rows = [[None if v is None else v.toPython() for v in row] for row in result]
    return _typed(pd.DataFrame(rows, columns=names))


_XSD = "http://www.w3.org/2001/XMLSchema#"
_CASTS = {_XSD + "integer": int, _XSD + "int": int, _XSD + "long": int, _XSD + "double": float,
          _XSD + "float": float, _XSD + "decimal": float, _XSD + "boolean": lambda v: v in ("true", "1")}


def _ox_store(graph: Graph):
    """The pyoxigraph store behind an oxrdflib graph, or None for other stores."""
    inner = getattr(graph.store, "_inner", None)
    import pyoxigraph

    return inner if isinstance(inner, pyoxigraph.Store) else None


def _ox_select(store, query: str) -> pd.DataFrame:
    """Run a SELECT on pyoxigraph directly: no rdflib term objects per value (10× faster on big results)."""

    # No cyclic garbage is made here, and a full collection over a big heap (a notebook holding
    # other graphs) can cost more than the query: keep the collector out of the loop.
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        return _ox_rows(store, query)
    finally:
        if was_enabled:
            gc.enable()


def _ox_rows(store, query: str) -> pd.DataFrame:
    import pyoxigraph

    result = store.query(query, use_default_graph_as_union=True)
    names = [v.value for v in result.variables]
    rows = []
    for solution in result:
        row = []
        for term in solution:
            if term is None:
                row.append(None)
            elif isinstance(term, pyoxigraph.Literal):
                cast = _CASTS.get(term.datatype.value)
                row.append(cast(term.value) if cast else term.value)
            else:
                row.append(term.value)
        rows.append(row)
    return _typed(pd.DataFrame(rows, columns=names))


def _typed(df: pd.DataFrame) -> pd.DataFrame:
    """Nullable dtypes: integer columns stay integers and missing values are <NA>, not NaN."""
    return df.convert_dtypes() if len(df) else df


def run_preset(graph: Graph, name: str, **params) -> pd.DataFrame:
    if name not in PRESETS:
        raise QueryError(f"no preset {name!r}; presets: {', '.join(PRESETS)}")
    preset = PRESETS[name]
    query = preset.query.replace("{filter}", _filter(preset, {k: v for k, v in params.items() if v is not None}))
    store = _ox_store(graph)
    df = _ox_select(store, query) if store is not None else _frame(graph.query(query))
    return preset.post(df) if preset.post else df


def check_read_only(sparql: str) -> None:
    """Raise unless ``sparql`` is a query (SELECT, ASK, CONSTRUCT, DESCRIBE)."""
    from rdflib.plugins.sparql.parser import parseQuery, parseUpdate

    try:
        parseQuery(sparql)
        return
    except Exception as query_error:  # pyparsing raises its own exception types
        try:
            parseUpdate(sparql)
        except Exception:
            raise QueryError(f"SPARQL syntax error: {str(query_error).splitlines()[0]}") from None
    raise ReadOnlyQueryError("EKB queries are read-only: SPARQL updates (INSERT, DELETE, LOAD, CLEAR, DROP, ...) "
                             "are refused; build a new run instead")


def run_query(graph: Graph, sparql: str) -> pd.DataFrame | bool:
    """A read-only SPARQL query: SELECT → DataFrame, ASK → bool, CONSTRUCT/DESCRIBE → triples."""
    check_read_only(sparql)
    try:
        result = graph.query(sparql)
    except Exception as exc:
        raise QueryError(f"query failed: {str(exc).splitlines()[0]}") from None
    if result.type == "ASK":
        return bool(result.askAnswer)
    if result.type in ("CONSTRUCT", "DESCRIBE"):
        rows = [(s.toPython(), p.toPython(), o.toPython()) for s, p, o in result.graph]
        return pd.DataFrame(rows, columns=["subject", "predicate", "object"])
    return _frame(result)
