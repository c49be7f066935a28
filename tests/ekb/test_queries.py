"""Presets return the rows a tester expects on a fixture whose answers are known."""

import pytest

from exploreai.ekb import EKB, PRESETS
from tests.fixtures.ekb import living_room_fixture
from exploreai.errors import QueryError, ReadOnlyQueryError


@pytest.fixture(scope="module")
def ekb():
    return EKB.from_kb(living_room_fixture())


def test_lost_views(ekb):
    rows = ekb.preset("lost-views").set_index("trace_id")
    assert sorted(rows.index) == ["armchair_east", "armchair_west", "unconfirmed_probe"]
    assert rows.loc["armchair_west", "views_confirmed"] == 2
    assert set(rows.loc["armchair_west", "missing"].split(",")) == {"back", "right"}
    assert list(ekb.preset("lost-views", category="chair")["trace_id"]) == ["armchair_east", "armchair_west"]
    assert ekb.preset("lost-views", category="shelf").empty  # the bookcase recovered its missing view


def test_failed_paths_unconfirmed_views_and_skips(ekb):
    failed = ekb.preset("failed-paths")
    assert list(failed["trace_id"]) == ["armchair_east"] and failed["failures"][0] == "path_failure"
    unconfirmed = ekb.preset("unconfirmed-views")
    assert list(unconfirmed[["trace_id", "angle"]].itertuples(index=False, name=None)) == [("unconfirmed_probe", "front")]
    skips = ekb.preset("skips")
    assert list(skips["candidate"]) == ["cand_plant", "cand_frame"]
    assert "hidden behind the armchair" in skips["reason"][0]


def test_recoveries_and_statuses(ekb):
    rec = ekb.preset("recoveries").set_index("trace_id")
    assert rec.loc["bookcase", "result"] == "recovered" and rec.loc["bookcase", "views_added"] == "left"
    assert rec.loc["armchair_west", "result"] == "unresolved"
    traces = ekb.traces().set_index("trace_id")
    assert traces.loc["bookcase", "status"] == "recovered"
    assert traces.loc["armchair_east", "status"] == "failed"
    assert len(traces) == 11  # 10 top-level traces + the grouped member tv


def test_model_calls_per_hook(ekb):
    calls = ekb.preset("model-calls").set_index("hook")
    assert calls.loc["rank", "calls"] == 2
    assert calls.loc["rank", "tokens_in"] == 101 + 102
    assert calls["calls"].sum() == 4


def test_raw_sparql_select_and_ask(ekb):
    df = ekb.query("PREFIX ekb: <urn:exploreai:ekb:> SELECT ?id WHERE { ?t ekb:traceId ?id ; ekb:category 'sofa' }")
    assert list(df["id"]) == ["sofa"]
    assert ekb.query("PREFIX ekb: <urn:exploreai:ekb:> ASK { ?t ekb:category 'bed' }") is False


@pytest.mark.parametrize("update", [
    "INSERT DATA { <urn:a> <urn:b> <urn:c> }",
    "PREFIX ekb: <urn:exploreai:ekb:> DELETE WHERE { ?t ekb:category ?c }",
    "CLEAR ALL",
])
def test_updates_are_refused(ekb, update):
    before = len(ekb.graph)
    with pytest.raises(ReadOnlyQueryError, match="read-only"):
        ekb.query(update)
    assert len(ekb.graph) == before


def test_bad_queries_and_params(ekb):
    with pytest.raises(QueryError, match="syntax"):
        ekb.query("SELEKT ?x WHERE { ?x ?y ?z }")
    with pytest.raises(QueryError, match="no preset"):
        ekb.preset("everything")
    with pytest.raises(QueryError, match="plain name"):
        ekb.preset("lost-views", category='x") } DROP ALL #')
    with pytest.raises(QueryError, match="takes no parameter"):
        ekb.preset("model-calls", category="chair")
    assert set(PRESETS) >= {"lost-views", "failed-paths", "unconfirmed-views", "skips", "recoveries", "model-calls"}


def test_networkx_view(ekb):
    g = ekb.nx()
    sofa = "urn:exploreai:run:fixture-living-room/trace/sofa"
    assert g.nodes[sofa]["kind"] == "ObjectTrace" and g.nodes[sofa]["category"] == "sofa"
    views = [v for _, v, k in g.out_edges(sofa, keys=True) if k == "hasView"]
    assert len(views) == 4 and all(g.nodes[v]["kind"] == "View" for v in views)
    member = "urn:exploreai:run:fixture-living-room/trace/tv"
    assert g.has_edge("urn:exploreai:run:fixture-living-room/trace/media_set", member, key="member")
    from exploreai.ekb.nxview import neighbourhood

    around = neighbourhood(g, sofa, radius=1)
    # the trace, its run, and what it links to: the scan and detection that exposed it, its four
    # views, its expected views, its navigation path and its selection
    run = "urn:exploreai:run:fixture-living-room"
    assert set(around) == {run, sofa, f"{run}/scan/s0", f"{run}/detection/d0", f"{sofa}/expected",
                           f"{sofa}/path", f"{sofa}/selected"} | {f"{sofa}/view/{v}" for v in
                                                                  ("0-front", "1-left", "2-back", "3-right")}


def test_lost_views_counts_only_expected_angles():
    from exploreai.ekb import KnowledgeBase
    from exploreai.ekb.records import ExpectedViews, ObjectTrace, RunInfo, View

    kb = KnowledgeBase(RunInfo("r", "world:x", "x"))
    views = (View("front", 0.0, 1.0, True), View("back", 180.0, 2.0, True))
    kb.add_trace(ObjectTrace("t", "shelf", (0.0, 0.0, 0.0), "partial", views=views,
                             expected=ExpectedViews(("back", "left"), 2, "wall")))
    rows = EKB.from_kb(kb).preset("lost-views")
    assert list(rows["trace_id"]) == ["t"] and rows["views_confirmed"][0] == 1 and rows["missing"][0] == "left"


def test_a_failed_recovery_walk_is_its_traces_failed_path_not_an_anonymous_row():
    """A recovery's own walk is a path too: where it failed, the row names the trace it was for."""
    from exploreai.ekb import EKB, KnowledgeBase, NavigationPath, ObjectTrace, Recovery, RunInfo, Waypoint

    kb = KnowledgeBase(RunInfo("r", "world:x", "x"))
    walked = NavigationPath((Waypoint(0, 0, 0, "far", 1), Waypoint(1, 1, 0, "orbit", 2)), "reached", True)
    kb.add_trace(ObjectTrace("t0", "chair", (1.0, 0.0, 1.0), "partial", path=walked))
    kb.add_trace(ObjectTrace("t1", "table", (3.0, 0.0, 1.0), "completed", path=walked))
    kb.add_recovery("t0", Recovery(True, "unresolved", "back", (), "back missing",
                                   NavigationPath((Waypoint(1, 1, 0, "far", 3),), "failed")))
    failed = EKB.from_kb(kb).preset("failed-paths")
    assert failed[["trace_id", "category", "outcome", "recovery_outcome"]].values.tolist() == \
        [["t0", "chair", "reached", "failed"]]
