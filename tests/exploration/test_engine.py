"""The first end-to-end loop: sweep, select, approach, orbit, return, rescan, recover, EKB on disk."""

import math

from exploreai import load
from exploreai.app import make
from exploreai.brain import RulesBrain
from exploreai.evaluation import load_manifest, manifest_path, score
from exploreai.evaluation.oracle_detector import OracleDetector
from exploreai.exploration.engine import ExploreConfig, Explorer
from exploreai.oracle import oracle_for
from exploreai.runfolder import FolderSink
from exploreai.sides import CLOCKWISE, DIAGONAL_OFFSET_DEG


def test_a_short_run_writes_a_scorable_ekb(tmp_path):
    app = make("world:living-room", width=192, height=108)
    sink = FolderSink(tmp_path / "run")
    explorer = Explorer(app, OracleDetector(oracle_for(app)), RulesBrain(),
                        ExploreConfig(run_id="short", max_scan_cycles=3), sink=sink)
    kinds = [e.kind for e in explorer.steps()]
    sink.close()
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
    # the first sweep and the rescan after each of the three traces, 12 level frames each
    assert kinds.count("sweep") == 4 and len(sweeps) == 4 * 12 and (sweeps["p"].astype(float) == 0.0).all()


def test_a_shelf_orbit_documents_its_bottles_from_their_sides(tmp_path):
    """Members are seen in every orbit position's frame: a shelf's end bottles get a side view too."""
    from rdflib import RDF

    from exploreai.ekb.vocab import EKB

    # with depth (as runs have it by default), so the north wall behind bar's shelf_1 is on the map
    app = make("world:bar", width=320, height=180, depth=True)
    oracle = oracle_for(app)
    explorer = Explorer(app, OracleDetector(oracle), RulesBrain(),
                        ExploreConfig(run_id="shelf", query="check the shelf bottles", max_scan_cycles=1))
    kb = explorer.run()
    shelves = [t for t in kb.traces.values() if t.category == "shelf" and t.members]
    assert len(shelves) == 1, "the first cycle documents one shelf set"
    shelf = shelves[0]
    assert math.dist((shelf.position[0], shelf.position[2]), (2.2, 9.69)) < 0.2  # shelf_1
    # the wall is behind it: two of front, left and right suffice, and it has all three
    assert (shelf.expected.angles, shelf.expected.required) == (("front", "left", "right"), 2)
    assert shelf.status == "completed" and {v.angle for v in shelf.views} & set(CLOCKWISE) == {"front", "left", "right"}
    assert {v.angle for v in shelf.views} - set(CLOCKWISE) <= set(DIAGONAL_OFFSET_DEG)  # half-way views from its frames
    bottles = [m for m in shelf.members if m.category == "bottle"]
    # each of the shelf's six bottles is one member (its centre within 0.1 m), seen from the front;
    # the shelf faces south, so its right lies west: an orbit frame from the south-west sees the
    # bottles at the east end (x 2.7) more than 45 degrees off their front, from their right, and
    # one from the south-east those at the west end (x 1.7) from their left; the middle ones get both
    truth = {o.id: (o.position[0], o.position[1] + o.size_m[1] / 2, o.position[2])
             for o in oracle.objects() if o.id.startswith("bottle_1_")}
    seen = {oid: [m for m in bottles if math.dist(m.position, p) < 0.1] for oid, p in truth.items()}
    assert {oid: len(ms) for oid, ms in seen.items()} == dict.fromkeys(truth, 1)
    sides = {oid: {v.angle for v in ms[0].views if v.angle in CLOCKWISE} for oid, ms in seen.items()}
    assert sides == {"bottle_1_1": {"front", "right"}, "bottle_1_2": {"front", "left", "right"},
                     "bottle_1_3": {"front", "left"}, "bottle_1_4": {"front", "right"},
                     "bottle_1_5": {"front", "left", "right"}, "bottle_1_6": {"front", "left"}}, sides
    # round, each bottle also has the half-way views in front of the wall (group._member_views)
    halves = {oid: {v.angle for v in ms[0].views if v.angle not in CLOCKWISE} for oid, ms in seen.items()}
    assert halves == dict.fromkeys(truth, {"front-left", "front-right"}), halves
    scans = [str(s) for s in kb.graph.subjects(RDF.type, EKB.Scan)]
    assert any("/scan/g" in s for s in scans)  # the near-view scan holding them
    # each member has its own capture policy (from the sides the shelf's orbit stood on): the
    # shelf's, here; one short of it is partial, left for RecoverMissingTrace, not called complete
    for m in bottles:
        assert (m.expected.angles, m.expected.required) == (("front", "left", "right"), 2), (m.id, m.expected)
        enough = len({v.angle for v in m.views} & set(m.expected.angles)) >= m.expected.required
        assert m.status == ("completed" if enough else "partial"), (m.id, m.status, m.views, m.expected)
    assert all(ms[0].status == "completed" for ms in seen.values())
    # at most one member that is no bottle of the shelf: the tracker splits bottle_1_4 into a second
    # estimate 0.3 m off (seen from one side, so partial); a tracker fault, not counted on here
    assert len(bottles) - len(truth) <= 1, [(m.id, m.position) for m in bottles]


def test_the_same_object_radius_grows_with_the_category_and_the_seen_width():
    from exploreai.exploration.state import same_object_m
    from exploreai.perception.tracking import Candidate

    assert same_object_m(Candidate("c0", "chair")) == 0.8
    # a car's estimates from its end and from its side lie more than a metre apart
    assert same_object_m(Candidate("c1", "car")) == 1.5 and same_object_m(Candidate("c2", "bus")) > 3.0
    # neighbouring parked cars (about 2.5 m apart, centre to centre) stay two objects
    assert same_object_m(Candidate("c3", "car")) < 2.5


def _cand(cid, label, x, z, width, n, y=0.4):
    from exploreai.app.types import Pose
    from exploreai.perception import Detection
    from exploreai.perception.tracking import Candidate, Sighting

    s = Sighting(0, Pose(0, 1.6, 0, 0, 0), Detection(label, 0.9, (0, 0, 10, 10)), (0.0, 1.0), None, width, "depth",
                 (640, 360))
    return Candidate(cid, label, [s] * n, (x, y, z), "depth")


def test_group_members_seen_twice_are_one_member_and_neighbours_stay_two():
    from exploreai.exploration.group import distinct as _distinct

    # a counter's stools 0.56 m apart; stool_6 split by the tracker into three estimates 0.1-0.2 m apart
    pool = [_cand("c030", "stool", 8.32, 6.43, 0.4, 5), _cand("c049", "stool", 8.39, 6.43, 0.4, 9),
            _cand("c052", "stool", 8.28, 6.44, 0.4, 2), _cand("c053", "stool", 7.81, 6.45, 0.4, 4),
            _cand("c071", "glass", 8.20, 7.20, 0.09, 3), _cand("c087", "glass", 8.20, 7.19, 0.09, 1),
            _cand("c073", "glass", 7.40, 7.20, 0.09, 3)]
    kept = [c.id for c in _distinct(pool)]
    assert kept == ["c049", "c053", "c071", "c073"]  # the best supported of each object, in id order
    # a shelf's bottles stand one above the other: the same x, z, 0.6 m apart in height
    low, high = _cand("c1", "bottle", 2.7, 9.69, 0.3, 4), _cand("c2", "bottle", 2.7, 9.69, 0.3, 2, y=1.24)
    assert [c.id for c in _distinct([low, high])] == ["c1", "c2"]


def test_a_group_member_documented_already_on_its_own_is_not_a_member_again():
    """Room 80049: a chair documented on its own at (7.35, 3.01), then seen 0.1 m from there in the
    table's orbit: the same chair (the old test, positions rounded to 0.1 m, kept it as a second,
    partial trace); the next chair round the table, 0.6 m on, is another."""
    from exploreai.exploration.group import documented_already
    from exploreai.exploration.state import Spot

    spots = [Spot("chair", 7.35, 3.01, 0.8), Spot("table", 7.76, 2.99, 0.8)]
    assert documented_already(_cand("c012", "chair", 7.31, 3.11, 0.58, 4), spots)
    assert not documented_already(_cand("c070", "chair", 7.35, 3.61, 0.58, 4), spots)
    assert not documented_already(_cand("c004", "bottle", 7.31, 3.11, 0.08, 4), spots)  # another label


def test_recovery_skips_a_partial_trace_whose_object_another_trace_completed():
    from exploreai.ekb.records import ObjectTrace, Recovery
    from exploreai.exploration.recover import documented_twin as _documented_twin

    partial = ObjectTrace("t008-m2", "stool", (8.39, 0.4, 6.43), "partial", (0.4, 0.0, 0.4))
    done = ObjectTrace("t102-m8", "stool", (8.30, 0.4, 6.40), "completed", (0.4, 0.0, 0.4))
    neighbour = ObjectTrace("t102-m4", "stool", (7.81, 0.4, 6.45), "completed", (0.4, 0.0, 0.4))
    group = ObjectTrace("t102", "bar_counter", (7.0, 0.5, 7.3), "completed", (3.2, 0.0, 3.2), members=(done,))
    assert _documented_twin(partial, [group]) == done  # found among the group's members
    assert _documented_twin(partial, [neighbour, partial]) is None  # a neighbour is not the same stool
    recovered = ObjectTrace("t200", "stool", (8.35, 0.4, 6.45), "partial", (0.4, 0.0, 0.4),
                            recovery=Recovery(True, "recovered"))
    assert _documented_twin(partial, [recovered]) == recovered
    assert _documented_twin(partial, [ObjectTrace("t3", "chair", (8.39, 0.4, 6.43), "completed", (0.4, 0, 0.4))]) is None


def test_a_trace_is_placed_where_its_orbit_circled_when_the_view_rays_cross_elsewhere():
    from exploreai.exploration.document import trace_position

    scanned = (9.7, 0.5, 3.3)
    # the rays cross near the orbit's centre: the crossing is the better estimate
    assert trace_position(scanned, (10.2, 2.6), (10.1, 2.66), 0.46) == (10.2, 0.5, 2.6)
    # they cross 0.7 m from it (one view showed the neighbouring chair): the orbit's centre
    assert trace_position(scanned, (9.52, 3.08), (10.09, 2.66), 0.46) == (10.09, 0.5, 2.66)
    # a big object's crossing may stray half its width; no crossing, or one 3 m off: the scans'
    assert trace_position(scanned, (9.0, 3.0), (10.0, 3.0), 2.4) == (9.0, 0.5, 3.0)
    assert trace_position(scanned, None, (10.0, 3.0), 0.5) == scanned
    assert trace_position(scanned, (20.0, 3.0), None, 0.5) == scanned
    # rays that agree (three or more crossing within centimetres) all showed one object: the
    # orbit circled a poor estimate of it (a table's depth taken on the chair in front of it)
    assert trace_position(scanned, (9.52, 3.08), (10.09, 2.66), 0.46, agreed=True) == (9.52, 0.5, 3.08)


def test_view_rays_agree_only_when_three_or_more_cross_at_one_point():
    from types import SimpleNamespace

    from exploreai.app import Pose
    from exploreai.rays import crossing, view_ray

    def ray(x, z, aim_at, miss_m=0.0):
        """A view from (x, z) whose box centre lies on the ray to ``aim_at`` (shifted sideways by ``miss_m``)."""
        yaw = math.degrees(math.atan2(aim_at[0] - x, aim_at[1] - z))
        d = math.dist((x, z), aim_at)
        u = 320 + miss_m / d * 320  # hfov 90°: tan(offset) = u offset / half width
        obs = SimpleNamespace(pose=Pose(x, 1.6, z, yaw, 0.0), size=(640, 360), hfov_deg=90.0)
        return view_ray(obs, SimpleNamespace(centre=(u, 180.0)))

    one = (2.0, 3.0)
    three = [ray(0.0, 3.0, one), ray(2.0, 1.0, one), ray(4.0, 3.0, one)]
    c = crossing(three)
    assert math.dist(c.xz, one) < 0.02 and c.rays == 3 and c.agreed
    assert not crossing(three[:2]).agreed  # two rays always cross: they cannot tell
    # one box a neighbour's, 0.5 m to the side: the rays no longer meet
    assert not crossing(three[:2] + [ray(4.0, 3.0, one, miss_m=0.5)]).agreed
    # rays from nearly one heading cross anywhere along their common line: no crossing
    assert crossing([ray(0.0, 3.0, one), ray(0.2, 3.1, one)]) is None


def test_stepping_round_aims_30_degrees_short_of_the_side_and_centres_again_after_any_input(monkeypatch):
    from types import SimpleNamespace

    import exploreai.exploration.recover as recover
    from exploreai.exploration.centre import Target
    from exploreai.sides import heading_to

    target = Target("chair", 0.0, 0.0, 0.46)
    goals = []

    class Refused:  # turns towards the goal, then every move is refused: the camera has moved, the body not
        def __init__(self, turns):
            self.pose, self.steps, self.turns = SimpleNamespace(xz=(0.0, 1.2)), 0, turns

        def go_to(self, x, z, within_m, phase, max_replans):
            goals.append((x, z))
            self.steps += self.turns
            return "failed"

    monkeypatch.setattr(recover, "centre_on", lambda driver, detector, target, phase: "centred again")
    kit = SimpleNamespace(detector=None)
    old = SimpleNamespace(box=(0, 0, 1, 1))
    # seen from the north (bearing 0), the side sought lies at 70°: step round to 40°
    assert recover.step_round(kit, Refused(1), target, 0.0, 70.0, old) == "centred again"
    assert abs(heading_to(0.0, 0.0, *goals[-1]) - 40.0) < 1e-6 and abs(math.dist(goals[-1], (0, 0)) - 1.2) < 1e-9
    # the other way round: from 350° towards 280°, to 310°
    recover.step_round(kit, Refused(1), target, 350.0, 280.0, old)
    assert abs(heading_to(0.0, 0.0, *goals[-1]) - 310.0) < 1e-6
    # no input given (no way planned): the view from where it stands is kept
    assert recover.step_round(kit, Refused(0), target, 0.0, 70.0, old) is old


def test_with_no_cycle_cap_a_run_ends_when_nothing_is_left_and_a_cap_still_stops_it():
    app = make("world:parking", width=160, height=90, depth=True)
    explorer = Explorer(app, OracleDetector(oracle_for(app)), RulesBrain(),
                        ExploreConfig(run_id="free", max_scan_cycles=None))
    events = list(explorer.steps())
    kinds = [e.kind for e in events]
    assert "budget" not in kinds and kinds[-1] == "done"  # ended by itself, not by a budget
    cycles = max(e.detail["cycle"] for e in events if e.kind == "sweep")
    assert explorer.driver.steps < ExploreConfig().step_budget and cycles >= 3
    capped = Explorer(app, OracleDetector(oracle_for(app)), RulesBrain(), ExploreConfig(run_id="capped",
                                                                                          max_scan_cycles=2))
    capped_cycles = max(e.detail["cycle"] for e in capped.steps() if e.kind == "sweep")
    assert capped_cycles == 2 and capped.driver.steps < explorer.driver.steps
    app.close()


def test_without_the_return_a_run_goes_on_from_the_orbit_and_sweeps_only_where_none_was_made_near():
    import json
    import math as m

    from exploreai.exploration.state import SWEEP_SPACING_M

    def run(back: bool):
        app = make("world:living-room", width=192, height=108)
        explorer = Explorer(app, OracleDetector(oracle_for(app)), RulesBrain(),
                            ExploreConfig(run_id="short", max_scan_cycles=3, return_to_scan=back))
        events = list(explorer.steps())
        return events, explorer

    paper, paper_run = run(True)
    onward, onward_run = run(False)
    assert [e.kind for e in onward].count("select") == 3
    assert "return" in [e.kind for e in paper] and "return" not in [e.kind for e in onward]
    # each sweep after the first stood at least SWEEP_SPACING_M from every sweep before it
    states = onward_run.state.scan_states
    assert all(min(m.dist(p, q) for q in states[:i]) >= SWEEP_SPACING_M for i, p in enumerate(states) if i)
    assert len(onward_run.state.scans) < len(paper_run.state.scans)
    assert json.loads(onward_run.kb.run.config_json) == {"orbit_stride_deg": 10.0, "return_to_scan": False}
    assert json.loads(paper_run.kb.run.config_json) == {"orbit_stride_deg": 10.0, "return_to_scan": True}


def test_a_well_seen_target_whose_near_stands_are_taken_is_approached_again_from_further_back():
    """Room 80091's portrait hangs over a double bed's headboard: every stand at the approach
    radius is on the bed or behind the wall, so the first walk there found no way. A trace of a
    target seen about as often as the documented ones (``further``) is approached from 1.6 and 2.2
    times as far, looking over the bed, and documented; otherwise the retry finds no way again."""
    from dataclasses import replace

    from exploreai.brain import VerifyDecision
    from exploreai.ekb import Failure, NavigationPath, ObjectTrace
    from exploreai.exploration.motion import Driver
    from exploreai.exploration.recover import recover_trace
    from exploreai.exploration.scan import sweep
    from exploreai.exploration.state import Kit
    from exploreai.perception import Tracker
    from exploreai.training.places import random_place
    from exploreai.world.app import WorldApp

    spec = replace(random_place(80091, "room"), spawn=(3.6, 3.6, 180.0))
    frame = next(o for o in spec.objects if o.category == "picture_frame")
    assert math.dist(frame.position, (3.568, 0.115)) < 1e-6  # over the bed's headboard
    trace = ObjectTrace("t017-c013", "picture_frame", (3.57, 1.11, 0.15), "failed", (0.5, 0.75, 0.5),
                        path=NavigationPath((), "blocked"),
                        failures=(Failure("blocked", "could not reach 4.5,-0.6", 0),))
    decision = VerifyDecision(True, "front", "blocked, but seen in 45 frames: approach again")
    outcomes = {}
    for further in (False, True):
        with WorldApp(spec, width=320, height=180, depth=True) as app:
            driver = Driver.start(app)
            kit = Kit(OracleDetector(oracle_for(app)), RulesBrain())
            sweep(kit, driver, Tracker(), 0)
            done = recover_trace(kit, driver, trace, decision, lambda: (3.6, 3.6), further=further)
            outcomes[further] = done
    assert outcomes[False].recovery.result == "unresolved" and not outcomes[False].views
    assert outcomes[True].recovery.result == "recovered"
    assert "front" in {v.angle for v in outcomes[True].views if v.confirmed}


def test_the_typical_support_is_the_median_of_the_completed_traces_frames():
    from types import SimpleNamespace

    from exploreai.exploration.state import RunState

    def trace(status, n):
        return SimpleNamespace(status=status, detections=tuple(f"d{i}" for i in range(n)))

    kb = SimpleNamespace(traces={})
    state = RunState(None, None, kb, None, None, None, frozenset())
    assert state.typical_support() == 0.0  # nothing completed yet: no measure
    kb.traces = {"a": trace("completed", 10), "b": trace("failed", 2), "c": trace("completed", 30),
                 "d": trace("partial", 40), "e": trace("completed", 21), "f": trace("completed", 25)}
    assert state.typical_support() == 23.0  # the median of 10, 21, 25, 30; failed and partial ones aside
