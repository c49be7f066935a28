"""The first end-to-end loop: sweep, select, approach, orbit, return, rescan, recover, EKB on disk."""

from exploreai import load
from exploreai.app import make
from exploreai.brain import RulesBrain
from exploreai.evaluation import load_manifest, manifest_path, score
from exploreai.evaluation.oracle_detector import OracleDetector
from exploreai.exploration.engine import ExploreConfig, Explorer
from exploreai.oracle import oracle_for


def test_a_short_run_writes_a_scorable_ekb(tmp_path):
    app = make("world:living-room", width=192, height=108)
    explorer = Explorer(app, OracleDetector(oracle_for(app)), RulesBrain(),
                        ExploreConfig(run_id="short", max_scan_cycles=3), out=tmp_path / "run")
    kinds = [e.kind for e in explorer.steps()]
    assert kinds[0] == "sweep" and kinds[-1] == "done"
    assert kinds.count("select") == 3 and "trace" in kinds
    ekb = load(tmp_path / "run")
    traces = ekb.traces()
    assert traces["parent"].isna().sum() == 3  # one trace per selection, plus any group members
    assert ekb.run["scene"] == "living-room" and ekb.run["brain"] == "rules"
    s = score(ekb, load_manifest(manifest_path("living-room")))
    assert s.targets == 10 and s.traces == len(traces)
    assert len(ekb.metrics("coverage")) == 3
    assert list((tmp_path / "run" / "scans").glob("*.png"))
    # every sweep looks level, whatever tilt the capture before it left (a tilted sweep sees far
    # objects only at the frame's edge); near-view scans of group members keep their tilt
    pitches = ekb.query("""PREFIX ekb: <urn:exploreai:ekb:>
        SELECT ?s ?p WHERE { ?scan ekb:hasFrame ?f . ?f ekb:pitch ?p . BIND(STR(?scan) AS ?s) }""")
    sweeps = pitches[pitches["s"].str.contains("/scan/s")]
    assert len(sweeps) >= 3 * 12 and (sweeps["p"].astype(float) == 0.0).all()


def test_a_shelf_orbit_documents_its_bottles_from_their_sides(tmp_path):
    """Members are seen in every orbit position's frame: a shelf's end bottles get a side view too."""
    from rdflib import RDF

    from exploreai.ekb.vocab import EKB

    app = make("world:bar", width=320, height=180)
    explorer = Explorer(app, OracleDetector(oracle_for(app)), RulesBrain(),
                        ExploreConfig(run_id="shelf", query="check the shelf bottles", max_scan_cycles=1))
    kb = explorer.run()
    shelves = [t for t in kb.traces.values() if t.category == "shelf" and t.members]
    assert shelves, "the first cycle documents a shelf set"
    bottles = [m for m in shelves[0].members if m.category == "bottle"]
    assert len(bottles) >= 4
    sides = [{v.angle for v in m.views} for m in bottles]
    assert sum("front" in s for s in sides) >= len(sides) // 2, sides
    assert sum(len(s) >= 2 for s in sides) >= 2, sides  # the bottles at the shelf's ends, seen along the wall
    scans = [str(s) for s in kb.graph.subjects(RDF.type, EKB.Scan)]
    assert any("/scan/g" in s for s in scans)  # the near-view scan holding them
    # each member has its own capture policy (from the sides the shelf's orbit stood on); one
    # short of it is partial, left for RecoverMissingTrace, not called complete
    for m in bottles:
        assert m.expected is not None and m.expected.required in (2, 4), m.expected
        assert not m.expected.angles or set(m.expected.angles) <= {"front", "right", "back", "left"}
        enough = len({v.angle for v in m.views} & set(m.expected.angles)) >= m.expected.required
        assert m.status == ("completed" if enough else "partial"), (m.id, m.status, m.views, m.expected)
    assert any(m.status == "partial" for m in bottles) or all(len(s) >= 2 for s in sides)


def test_the_same_object_radius_grows_with_the_category_and_the_seen_width():
    from exploreai.exploration.engine import same_object_m
    from exploreai.perception.tracking import Candidate

    assert same_object_m(Candidate("c0", "chair")) == 0.8
    # a car's estimates from its end and from its side lie more than a metre apart
    assert same_object_m(Candidate("c1", "car")) == 1.5 and same_object_m(Candidate("c2", "bus")) > 3.0
    # neighbouring parked cars (about 2.5 m apart, centre to centre) stay two objects
    assert same_object_m(Candidate("c3", "car")) < 2.5
