"""The EKB vocabulary (``ekb:``) and stable IRIs for run-local things.

Every IRI is derived from the run id and the record ids, so two runs can live in one graph
and the same run always yields the same IRIs. The classes and properties are declared in
``ontology.ttl`` beside this module (documented in ``docs/ekb-schema.md``).
"""

from __future__ import annotations

from importlib import resources
from urllib.parse import quote

from rdflib import Namespace, URIRef

__all__ = ["EKB", "PREFIXES", "run_iri", "thing_iri", "ontology_text", "safe_id"]

EKB = Namespace("urn:exploreai:ekb:")
PREFIXES = {"ekb": str(EKB), "xsd": "http://www.w3.org/2001/XMLSchema#",
            "rdfs": "http://www.w3.org/2000/01/rdf-schema#", "rdf": "http://www.w3.org/1999/02/22-rdf-syntax-ns#"}


def safe_id(text: str) -> str:
    """Percent-encode anything outside ``[A-Za-z0-9._~-]`` so ids embed in IRIs."""
    return quote(str(text), safe="-._~")


def run_iri(run_id: str) -> URIRef:
    return URIRef(f"urn:exploreai:run:{safe_id(run_id)}")


def thing_iri(run_id: str, *parts: str) -> URIRef:
    """``urn:exploreai:run:<run>/<kind>/<id>/...`` for a record inside a run."""
    return URIRef(f"{run_iri(run_id)}/" + "/".join(safe_id(p) for p in parts))


def ontology_text() -> str:
    return (resources.files("exploreai.ekb") / "ontology.ttl").read_text()
