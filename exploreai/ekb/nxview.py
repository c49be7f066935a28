"""A networkx view of the EKB: records as nodes, links as typed edges."""

from __future__ import annotations

import networkx as nx
from rdflib import RDF, Graph, Literal, URIRef

from .vocab import EKB

__all__ = ["to_networkx", "neighbourhood"]

_NS = str(EKB)


def _short(term: URIRef) -> str:
    text = str(term)
    return text[len(_NS):] if text.startswith(_NS) else text


def to_networkx(graph: Graph) -> nx.MultiDiGraph:
    """Every typed EKB record is a node (``kind`` = its class, literals as attributes);
    every ``ekb:`` link between records is an edge keyed by the property name."""
    g = nx.MultiDiGraph()
    for s, kind in graph.subject_objects(RDF.type):
        if str(kind).startswith(_NS):
            g.add_node(str(s), kind=_short(kind))
    for s, p, o in graph:
        if p == RDF.type or not str(p).startswith(_NS):
            continue
        key = _short(p)
        if isinstance(o, Literal):
            if str(s) in g:
                g.nodes[str(s)][key] = o.toPython()
        elif str(s) in g and str(o) in g:
            g.add_edge(str(s), str(o), key=key, predicate=key)
    return g


def neighbourhood(g: nx.MultiDiGraph, node: str, radius: int = 2) -> nx.MultiDiGraph:
    """The records within ``radius`` links of ``node`` (either direction), e.g. one object's views and path."""
    nodes = nx.ego_graph(g.to_undirected(as_view=True), node, radius=radius).nodes
    return g.subgraph(nodes).copy()
