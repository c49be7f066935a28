"""SPARQL over an EKB: read-only raw queries and presets that answer testers' questions.

Presets return pandas DataFrames; ``{category}``-style parameters are validated and
escaped before they reach the query. Raw queries are parsed first: an update (INSERT,
DELETE, LOAD, CLEAR, ...) is refused with :class:`~exploreai.errors.ReadOnlyQueryError`.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import pandas as pd
from rdflib import Graph

from ..errors import QueryError, ReadOnlyQueryError

__all__ = ["PRESETS", "Preset", "run_query", "run_preset", "check_read_only"]

_PREFIX = "PREFIX ekb: <urn:exploreai:ekb:>\n"
_STATUS = "OPTIONAL { ?t ekb:finalStatus ?final } ?t ekb:status ?first . BIND(COALESCE(?final, ?first) AS ?status)"


@dataclass(frozen=True)
class Preset:
    name: str
    description: str
    query: str  # with an optional {filter} placeholder
    params: tuple[str, ...] = ()


PRESETS: dict[str, Preset] = {p.name: p for p in [
    Preset("traces", "every object trace with its status and views", _PREFIX + """
SELECT ?trace_id ?category ?status ?group ?views_confirmed ?views_required ?x ?z WHERE {
  ?t a ekb:ObjectTrace ; ekb:traceId ?trace_id ; ekb:category ?category ; ekb:x ?x ; ekb:z ?z .
  """ + _STATUS + """
  OPTIONAL { ?t ekb:group ?group }
  OPTIONAL { ?t ekb:expects/ekb:required ?views_required }
  { SELECT ?t (COUNT(DISTINCT ?a) AS ?views_confirmed) WHERE {
      ?t a ekb:ObjectTrace . OPTIONAL { ?t ekb:hasView ?v . ?v ekb:confirmed true ; ekb:angle ?a } } GROUP BY ?t }
  {filter}
} ORDER BY ?trace_id""", ("category",)),
    Preset("lost-views", "traces that miss expected views (which shelves lost views?)", _PREFIX + """
SELECT ?trace_id ?category ?status ?views_required ?views_confirmed ?missing WHERE {
  ?t a ekb:ObjectTrace ; ekb:traceId ?trace_id ; ekb:category ?category ; ekb:expects ?e .
  ?e ekb:required ?views_required .
  """ + _STATUS + """
  { SELECT ?t (COUNT(DISTINCT ?a) AS ?views_confirmed) WHERE {
      ?t a ekb:ObjectTrace . OPTIONAL { ?t ekb:hasView ?v . ?v ekb:confirmed true ; ekb:angle ?a } } GROUP BY ?t }
  FILTER(?views_confirmed < ?views_required)
  OPTIONAL { SELECT ?t (GROUP_CONCAT(?ea; separator=",") AS ?missing) WHERE {
      ?t ekb:expects/ekb:expectedAngle ?ea .
      FILTER NOT EXISTS { ?t ekb:hasView ?v2 . ?v2 ekb:angle ?ea ; ekb:confirmed true } } GROUP BY ?t }
  {filter}
} ORDER BY ?trace_id""", ("category",)),
    Preset("failed-paths", "traces whose navigation failed or was blocked", _PREFIX + """
SELECT ?trace_id ?category ?outcome ?failures WHERE {
  ?t a ekb:ObjectTrace ; ekb:traceId ?trace_id ; ekb:category ?category .
  OPTIONAL { ?t ekb:path/ekb:outcome ?outcome }
  OPTIONAL { SELECT ?t (GROUP_CONCAT(DISTINCT ?k; separator=",") AS ?failures) WHERE {
      ?t ekb:hasFailure/ekb:kind ?k . FILTER(?k IN ("path_failure", "blocked", "target_lost")) } GROUP BY ?t }
  FILTER((BOUND(?outcome) && ?outcome != "reached") || BOUND(?failures))
  {filter}
} ORDER BY ?trace_id""", ("category",)),
    Preset("unconfirmed-views", "saved views the detector did not confirm", _PREFIX + """
SELECT ?trace_id ?category ?angle ?yaw ?frame_path WHERE {
  ?t a ekb:ObjectTrace ; ekb:traceId ?trace_id ; ekb:category ?category ; ekb:hasView ?v .
  ?v ekb:confirmed false ; ekb:angle ?angle ; ekb:yaw ?yaw .
  OPTIONAL { ?v ekb:framePath ?frame_path }
  {filter}
} ORDER BY ?trace_id ?angle""", ("category",)),
    Preset("skips", "what the planner skipped, and why", _PREFIX + """
SELECT ?candidate ?category ?reason ?cycle WHERE {
  ?s a ekb:Skip ; ekb:candidate ?candidate ; ekb:category ?category ; ekb:reason ?reason ; ekb:cycle ?cycle .
  {filter}
} ORDER BY ?cycle ?candidate""", ("category",)),
    Preset("recoveries", "self-verification attempts and their outcomes", _PREFIX + """
SELECT ?trace_id ?category ?attempted ?result ?side ?views_added ?reason WHERE {
  ?t a ekb:ObjectTrace ; ekb:traceId ?trace_id ; ekb:category ?category ; ekb:recovery ?r .
  ?r ekb:attempted ?attempted ; ekb:result ?result .
  OPTIONAL { ?r ekb:side ?side } OPTIONAL { ?r ekb:reason ?reason }
  OPTIONAL { SELECT ?r (GROUP_CONCAT(?va; separator=",") AS ?views_added) WHERE { ?r ekb:viewAdded ?va } GROUP BY ?r }
  {filter}
} ORDER BY ?trace_id""", ("category",)),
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
    return pd.DataFrame(rows, columns=names)


def run_preset(graph: Graph, name: str, **params) -> pd.DataFrame:
    if name not in PRESETS:
        raise QueryError(f"no preset {name!r}; presets: {', '.join(PRESETS)}")
    preset = PRESETS[name]
    query = preset.query.replace("{filter}", _filter(preset, {k: v for k, v in params.items() if v is not None}))
    return _frame(graph.query(query))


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
