"""The run folder: append-only checkpoints, lossless round trip, clear errors."""

import json

import pytest
from rdflib import URIRef

from exploreai import load
from exploreai.ekb import RunWriter
from exploreai.ekb.records import ExpectedViews, ObjectTrace, RunInfo
from exploreai.ekb.graph import KnowledgeBase
from exploreai.ekb.vocab import EKB, ontology_text
from exploreai.errors import RunFolderError
from tests.fixtures.ekb import living_room_fixture


@pytest.fixture
def run_dir(tmp_path):
    folder = tmp_path / "run"
    RunWriter(folder).checkpoint(living_room_fixture())
    return folder


def triples(graph):
    return set(graph)


def test_round_trip_is_lossless(run_dir, tmp_path):
    for media in ("scans/s0f0.png", "views/sofa_front.png", "run.mp4"):  # what a run folder holds beside the graph
        (run_dir / media).parent.mkdir(parents=True, exist_ok=True)
        (run_dir / media).write_bytes(b"media")
    first = load(run_dir)
    copy = first.save(tmp_path / "copy")
    for media in ("scans/s0f0.png", "views/sofa_front.png", "run.mp4"):
        assert (copy / media).read_bytes() == b"media", media
    second = load(copy)
    assert len(first.graph) > 1000
    assert triples(first.graph) == triples(second.graph)
    assert first.metrics("targets").equals(second.metrics("targets"))
    assert first.metrics("coverage").equals(second.metrics("coverage"))
    assert json.loads((copy / "run.json").read_text())["run_id"] == "fixture-living-room"


def test_checkpoints_append_and_a_killed_run_loads_to_its_last_checkpoint(tmp_path):
    kb = KnowledgeBase(RunInfo("r1", "world:bar", "bar"))
    writer = RunWriter(tmp_path / "r1")
    kb.add_trace(ObjectTrace("a", "chair", (1.0, 0.0, 1.0), "completed", expected=ExpectedViews(("front",), 1, "x")))
    writer.checkpoint(kb)
    kb.add_trace(ObjectTrace("b", "table", (2.0, 0.0, 2.0), "partial"))
    writer.checkpoint(kb)
    kb.add_trace(ObjectTrace("c", "sofa", (3.0, 0.0, 3.0), "partial"))  # never checkpointed: the run dies here
    (tmp_path / "r1" / "graph" / "0003.ttl.tmp").write_text("@prefix ekb: <urn:exploreai:ekb:> .\n<urn:x> ekb:")
    chunks = sorted(p.name for p in (tmp_path / "r1" / "graph").glob("*.ttl"))
    assert chunks == ["0001.ttl", "0002.ttl"]
    ekb = load(tmp_path / "r1")
    assert sorted(ekb.traces()["trace_id"]) == ["a", "b"]
    assert len(ekb.metrics("targets")) == 2


def test_iris_are_stable_and_derived_from_run_and_trace_ids():
    a, b = living_room_fixture("run-x"), living_room_fixture("run-x")
    assert triples(a.graph) == triples(b.graph)
    assert (URIRef("urn:exploreai:run:run-x/trace/sofa"), EKB.category, None) in a.graph
    other = living_room_fixture("run-y")
    assert not {s for s, _, _ in a.graph} & {s for s, _, _ in other.graph}


def test_every_term_used_is_declared_in_the_ontology():
    from rdflib import Graph

    onto = Graph().parse(data=ontology_text(), format="turtle")
    declared = {str(s) for s in onto.subjects()}
    used = set()
    for s, p, o in living_room_fixture().graph:
        used.add(str(p))
        if str(p).endswith("#type"):
            used.add(str(o))
    ours = {u for u in used if u.startswith(str(EKB))}
    assert ours and ours <= declared, sorted(ours - declared)


@pytest.mark.parametrize("breakage, file, words", [
    (lambda d: (d / "run.json").unlink(), "run.json", "missing"),
    (lambda d: (d / "run.json").write_text("{oops"), "run.json", "invalid JSON"),
    (lambda d: (d / "graph" / "0001.ttl").write_text("@prefix ekb: <urn:exploreai:ekb:> .\n<urn:a> ekb:x ."),
     "0001.ttl", "bad Turtle"),
    (lambda d: [p.unlink() for p in (d / "graph").glob("*.ttl")], "graph", "no graph chunks"),
])
def test_malformed_run_folders_name_the_file(run_dir, breakage, file, words):
    breakage(run_dir)
    with pytest.raises(RunFolderError) as err:
        load(run_dir)
    message = str(err.value)
    assert "\n" not in message and file in message and words in message


def test_missing_metrics_file_is_named(run_dir):
    (run_dir / "metrics.duckdb").unlink()
    with pytest.raises(RunFolderError, match="metrics.duckdb: missing"):
        load(run_dir).metrics("targets")


def test_not_a_folder(tmp_path):
    with pytest.raises(RunFolderError, match="no such directory"):
        load(tmp_path / "nope")


def test_record_values_become_typed_literals():
    # the KB builds pyoxigraph terms itself (not through rdflib): check the types and lexical forms
    from rdflib import XSD, Literal

    from exploreai.ekb.vocab import run_iri

    kb = living_room_fixture()
    run = dict(kb.graph.predicate_objects(run_iri(kb.run.run_id)))
    assert run[EKB.grouped] == Literal(kb.run.grouped, datatype=XSD.boolean)
    assert run[EKB.maxScanCycles] == Literal(kb.run.max_scan_cycles, datatype=XSD.integer)
    assert str(run[EKB.scene]) == kb.run.scene and run[EKB.scene].datatype == XSD.string
    assert run[EKB.startedAt].datatype == XSD.dateTime  # as the ontology declares (was a plain string)
    x = next(o for _, _, o in kb.graph.triples((None, EKB.x, None)))
    assert x.datatype == XSD.double and isinstance(x.toPython(), float)
    assert str(x) == str(x.toPython())  # rdflib's lexical form of a double


def test_chunk_reads_back_as_written(run_dir):
    from exploreai.ekb.store import read_graph

    assert triples(read_graph(run_dir)) == triples(living_room_fixture().graph)


def test_a_background_writer_lags_the_metrics_one_checkpoint_at_most(tmp_path):
    kb = KnowledgeBase(RunInfo("r1", "world:bar", "bar"))
    writer = RunWriter(tmp_path / "r1", background=True)
    for k, label in enumerate(("chair", "table", "sofa")):
        kb.add_trace(ObjectTrace(f"t{k}", label, (float(k), 0.0, 1.0), "partial"))
        writer.checkpoint(kb)
        # the checkpoint before this one is on disk in full (a read waits for a write in flight);
        # this one may be too, and nothing later exists yet
        assert len(load(tmp_path / "r1").metrics("targets")) in (k, k + 1)
    writer.close()
    assert sorted(load(tmp_path / "r1").metrics("targets")["trace_id"]) == ["t0", "t1", "t2"]


def test_a_failed_background_metrics_write_is_raised_naming_the_file(tmp_path):
    kb = KnowledgeBase(RunInfo("r1", "world:bar", "bar"))
    writer = RunWriter(tmp_path / "r1", background=True)
    (tmp_path / "r1").mkdir()
    (tmp_path / "r1" / "metrics.duckdb").write_text("not a database")
    writer.checkpoint(kb)
    with pytest.raises(RunFolderError, match="metrics.duckdb: metrics write failed"):
        writer.close()
