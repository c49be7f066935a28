"""rdflib terms to pyoxigraph terms, fast: the EKB's write path.

A run emits tens of thousands of triples that go to the in-memory pyoxigraph store and to the
Turtle chunks. oxrdflib converts each term through a generic chain of checks; the EKB's terms
are only IRIs (a few hundred distinct ones, repeated) and literals, so :class:`OxTerms` keeps
a table of the IRIs it has made and builds literals directly. ``tests/ekb`` checks the result
against oxrdflib's own conversion.
"""

from __future__ import annotations

import pyoxigraph as ox
from rdflib import BNode, Literal, URIRef

__all__ = ["OxTerms", "serialize_turtle"]


class OxTerms:
    """Converts rdflib terms and triples to pyoxigraph ones, remembering the IRIs."""

    def __init__(self) -> None:
        self._iris: dict[str, ox.NamedNode] = {}

    def iri(self, value: str) -> ox.NamedNode:
        node = self._iris.get(value)
        if node is None:
            node = self._iris[value] = ox.NamedNode(value)
        return node

    def term(self, t):
        if isinstance(t, URIRef):
            return self.iri(str(t))
        if isinstance(t, Literal):
            dt = t.datatype
            return ox.Literal(str(t), language=t.language, datatype=self.iri(str(dt)) if dt else None)
        if isinstance(t, BNode):
            return ox.BlankNode(str(t))
        raise TypeError(f"not an RDF term: {t!r}")

    def triple(self, s, p, o) -> ox.Triple:
        return ox.Triple(self.term(s), self.term(p), self.term(o))


def serialize_turtle(triples: list[ox.Triple], prefixes: dict[str, str]) -> bytes:
    """Turtle for ``triples`` with the ``prefixes`` declared."""
    return ox.serialize(triples, format=ox.RdfFormat.TURTLE, prefixes=prefixes)
