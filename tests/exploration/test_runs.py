"""Whole runs through the public entry points: determinism, target mode, grouped mode, video, CLI."""

import json
import subprocess
import sys

import pytest
from rdflib import URIRef

import exploreai
from exploreai.ekb.vocab import EKB
from exploreai.errors import ExploreAIError
from exploreai.runner import explore, parse_task

# values that depend on the wall clock, not on what the agent did
CLOCK = {EKB.tSeconds, EKB.startedAt, EKB.endedAt, EKB.wallSeconds, EKB.latencySeconds}


def small(out, **kw):
    kw = {"detector": "oracle", "width": 192, "height": 108, "max_scan_cycles": 2, **kw}
    return explore("living-room", out=out, **kw)


def triples(ekb) -> set:
    return {(s, p, o) for s, p, o in ekb.graph if p not in CLOCK}


def test_same_seed_same_brain_same_app_gives_the_same_ekb(tmp_path):
    a = small(tmp_path / "a", run_id="same", video=False)
    b = small(tmp_path / "b", run_id="same", video=False)
    ta, tb = triples(a.ekb), triples(b.ekb)
    assert len(ta) > 500 and ta == tb
    assert a.steps == b.steps
    # the clock values exist and are the only difference allowed
    assert any(p == EKB.tSeconds for _, p, _ in a.ekb.graph)


def test_a_run_writes_folder_video_and_score(tmp_path):
    result = small(tmp_path / "run")
    assert result.video == tmp_path / "run" / "run.mp4" and result.video.stat().st_size > 10_000
    s = result.summary()
    # two cycles document the bookcase and the coffee table (2 of the manifest's 10 targets)
    assert s["targets"] == 10 and s["traces"] == len(result.ekb.traces()) == 2
    assert (s["completed"], s["object"]) == (2, 0.2)
    assert set(s) >= {"object", "view", "path", "log", "steps", "wall_s"}
    assert result.ekb.run["grouped"] is True
    with pytest.raises(ExploreAIError, match="not empty"):
        small(tmp_path / "run")


def test_target_mode_scores_only_the_query_relevant_targets(tmp_path):
    result = small(tmp_path / "t", task="target:inspect the armchairs", max_scan_cycles=3, video=False)
    run = result.ekb.run
    assert run["taskMode"] == "target" and run["query"] == "inspect the armchairs"
    assert run["targetCategory"] == ["chair"]
    assert result.score.targets == 2  # the two armchairs of the living-room manifest
    assert result.score.completed == 2 and result.score.object == 1.0  # both documented in three cycles
    assert sorted(result.ekb.traces()["category"]) == ["chair", "chair"]  # and nothing outside the query


def test_task_text():
    assert parse_task("complete") == "" and parse_task("target:inspect cars") == "inspect cars"
    with pytest.raises(ExploreAIError, match="after 'target:'"):
        parse_task("target:")


def test_unknown_detector_and_hook_are_refused_naming_the_choices(tmp_path):
    cmd = [sys.executable, "-m", "exploreai", "explore", "living-room", "--out", str(tmp_path / "x")]
    out = subprocess.run(cmd + ["--detector", "magic"], capture_output=True, text=True)
    assert out.returncode == 2 and "'magic' is not one of 'yolo', 'oracle'" in " ".join(out.stderr.split())
    out = subprocess.run(cmd + ["--ablate", "perception", "--detector", "oracle"], capture_output=True, text=True)
    assert out.returncode == 2 and "'perception' is not one of 'planning', 'multiview'" in " ".join(out.stderr.split())
    assert not (tmp_path / "x").exists()  # refused before anything was made
    # the Python API names them too, in one line
    with pytest.raises(ExploreAIError, match=r"detector 'magic': choose one of yolo, oracle"):
        exploreai.explore("living-room", out=tmp_path / "y", detector="magic")
    with pytest.raises(ExploreAIError, match=r"unknown hook 'perception'; hooks: planning, multiview"):
        exploreai.explore("living-room", out=tmp_path / "z", detector="oracle", ablate="perception", width=96,
                          height=54)


def test_cli_explore_prints_a_json_summary(tmp_path):
    out = subprocess.run([sys.executable, "-m", "exploreai", "explore", "parking", "--out", str(tmp_path / "p"),
                          "--detector", "oracle", "--cycles", "1", "--width", "192", "--height", "108",
                          "--no-video", "--json"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    summary = json.loads(out.stdout)
    # one cycle at 192x108 with oracle boxes documents one of parking's five vehicles (a truck)
    assert summary["targets"] == 5 and summary["traces"] == 1 and summary["completed"] == 1
    assert (summary["object"], summary["view"]) == (0.2, 0.2)
    assert exploreai.load(tmp_path / "p").run["scene"] == "parking"


def test_a_spent_step_budget_is_its_own_failure_and_the_run_still_loads(tmp_path):
    from exploreai.runner import prepare

    # find the inputs during which the first target is being documented, then spend the budget there
    run = prepare("living-room", out=tmp_path / "probe", detector="oracle", width=192, height=108,
                  max_scan_cycles=1, video=False)
    marks = {}
    for event in run.explorer.steps():
        if event.kind in ("select", "trace") and event.kind not in marks:
            marks[event.kind] = run.explorer.driver.steps
    run.close()
    assert marks["trace"] - marks["select"] > 20
    result = small(tmp_path / "b", step_budget=(marks["select"] + marks["trace"]) // 2, max_scan_cycles=5,
                   video=False)
    kinds = set(result.ekb.query("PREFIX ekb: <urn:exploreai:ekb:> SELECT ?k WHERE { ?f ekb:kind ?k }")["k"])
    assert "budget_exhausted" in kinds
    recoveries = result.ekb.preset("recoveries")
    budget = (marks["select"] + marks["trace"]) // 2
    # the one trace begun (the first target, cut off mid-capture) is the one recovery row
    assert recoveries["reason"].tolist() == [f"budget exhausted (step budget of {budget} inputs is spent)"]
    assert recoveries["result"].tolist() == ["not_attempted"]


def test_a_run_that_fails_midway_still_closes_its_folder(tmp_path):
    # an app error ends the run: the images and metrics already queued for the folder are written
    # and their threads end, so the folder loads up to its last checkpoint
    import threading

    from exploreai.app import make
    from exploreai.app.wrappers import Wrapper
    from exploreai.errors import AppError

    class Crashes(Wrapper):
        def __init__(self, app, after):
            super().__init__(app)
            self.after, self.n = after, 0

        def act(self, action):
            self.n += 1
            if self.n > self.after:
                raise AppError("the app went away")
            return self.app.act(action)

    from exploreai.evaluation.oracle_detector import OracleDetector
    from exploreai.oracle import oracle_for

    world = make("world:living-room", width=192, height=108, depth=True)
    with pytest.raises(AppError, match="went away"):
        explore(Crashes(world, after=150), out=tmp_path / "run", detector=OracleDetector(oracle_for(world)),
                max_scan_cycles=2, video=False)
    assert not [t for t in threading.enumerate() if t.name in ("exploreai-png", "exploreai-metrics")]
    ekb = exploreai.load(tmp_path / "run")
    # the first trace (the bookcase: 3 sides and 2 half-way views) was checkpointed before the crash at input 151
    assert ekb.metrics("coverage")[["traces", "completed", "views"]].values.tolist() == [[1, 1, 5]]
    images = [str(p) for p in ekb.query("""PREFIX ekb: <urn:exploreai:ekb:> SELECT ?p WHERE {
        { ?f ekb:imagePath ?p } UNION { ?v ekb:cropPath ?p } UNION { ?v ekb:framePath ?p } }""")["p"]]
    # two sweeps' 12 frames each (the crash came during the second cycle) and 5 views (crop + frame)
    assert len(images) == 24 + 2 * 5 and all(p.endswith(".png") for p in images)
    missing = [p for p in images if not (tmp_path / "run" / p).exists()]
    assert not missing, missing


def test_bad_arguments_are_refused_before_an_earlier_run_folder_is_replaced(tmp_path):
    exploreai.explore("living-room", out=tmp_path / "r", detector="oracle", max_scan_cycles=1, width=96, height=54,
                      video=False)
    with pytest.raises(ExploreAIError, match="unknown hook 'perception'"):
        exploreai.explore("living-room", out=tmp_path / "r", detector="oracle", ablate="perception", replace=True)
    with pytest.raises(ExploreAIError, match="detector 'magic'"):
        exploreai.explore("living-room", out=tmp_path / "r", detector="magic", replace=True)
    with pytest.raises(ExploreAIError, match="orbit_stride_deg must be a positive number of degrees, not -30"):
        exploreai.explore("living-room", out=tmp_path / "r", detector="oracle", orbit_stride_deg=-30, replace=True)
    assert (tmp_path / "r" / "run.json").exists()  # the earlier run is still there


def test_closing_keeps_the_first_error_and_notes_the_rest():
    from exploreai.runfolder import close_all

    closed = []

    def fails(name):
        def close():
            closed.append(name)
            raise OSError(f"{name} failed")
        return close

    with pytest.raises(OSError, match="images failed") as err:
        close_all(fails("images"), lambda: closed.append("metrics"), fails("video"))
    assert closed == ["images", "metrics", "video"]  # every writer was closed
    assert any("video failed" in note for note in err.value.__notes__)
    assert close_all(lambda: 1, lambda: None) == [1, None]


def test_the_shipped_detector_documents_parking_against_its_frozen_manifest(tmp_path):
    """End to end with the shipped YOLO weights (not the oracle's boxes): a complete exploration of
    parking at the defaults (640x360 with depth, 30 cycles, 6,000 inputs), seed 0, documents all
    five vehicles of the frozen manifest from every side it asks for (heading-only scorer, measured
    in session 27: 1.000 / 1.000 in 2,704 steps; before, the 12 m bus got three sides, 0.800 /
    0.950 in 3,862: a view took the box nearest the image centre, not the one where the bus's
    estimate projects; docs/exploration.md). About 30 s on two cores."""
    result = explore("parking", out=tmp_path / "yolo", detector="yolo", seed=0, width=640, height=360, depth=True,
                     max_scan_cycles=30, step_budget=6000, video=False)
    assert result.ekb.run["detector"] == "yolo:exploreai-yolo11n.pt" and result.ekb.run["seed"] == 0
    s = result.score
    assert (s.mode, s.targets, s.completed) == ("complete", 5, 5)
    assert (s.object, s.view) == (1.0, 1.0)
    assert {d.target: d.views_captured for d in s.detail} == {
        "sedan": 4, "hatchback": 4, "box_truck": 4, "pickup": 4, "city_bus": 4}
    assert result.steps < 6000  # ended by itself, not by the step budget
