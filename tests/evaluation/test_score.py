"""Completeness against frozen manifests, reproduced by hand on the fixture run."""

import dataclasses
import json
import subprocess
import sys

import pytest

from exploreai.ekb import EKB, RunWriter
from tests.fixtures.ekb import living_room_fixture
from exploreai.evaluation import load_manifest, score
from exploreai.evaluation.manifest import manifest_path


@pytest.fixture(scope="module")
def manifest():
    return load_manifest(manifest_path("living-room"))


def test_fixture_assumptions_hold(manifest):
    """The hand computation below assumes these manifest entries."""
    req = {t.id: t.required for t in manifest.targets}
    assert req == {"tv_stand": 2, "tv": 2, "sofa": 4, "coffee_table": 2, "armchair_west": 4, "armchair_east": 4,
                   "bookcase": 2, "floor_lamp": 2, "plant": 2, "painting": 2}
    views = {t.id: set(t.views) for t in manifest.targets}
    assert {"front", "left"} <= views["tv_stand"] and {"front", "left"} <= views["bookcase"]
    assert views["floor_lamp"] == {"back", "left"}


def test_complete_exploration_by_hand(manifest):
    s = score(EKB.from_kb(living_room_fixture()), manifest)
    # completed: tv_stand (group trace), tv (member), sofa, coffee_table, bookcase (recovered), floor_lamp
    assert s.completed == 6 and s.targets == 10
    assert s.object == pytest.approx(6 / 10)
    # captured: 2 + 2 + 4 + 2 (3 views, capped at 2) + 2 (armchair_west) + 0 + 2 + 2 + 0 (plant) + 0 (painting)
    assert s.view == pytest.approx(16 / 26)
    # over completed targets: the lamp never returned to the scan state; the coffee table has no rationale
    assert s.path == pytest.approx(5 / 6)
    assert s.log == pytest.approx(5 / 6)
    detail = {d.target: d for d in s.detail}
    assert detail["painting"].trace is None  # observed 2.6 m away: beyond tolerance, stays in the denominator
    assert detail["armchair_east"].trace == "armchair_east" and not detail["armchair_east"].completed


def test_target_exploration_scores_the_query_subset(manifest):
    kb = living_room_fixture()
    run = dataclasses.replace(kb.run, task_mode="target", query="inspect the chairs", target_categories=("chair",))
    kb2 = type(kb)(run)
    for t in kb.traces.values():
        if t.id in ("armchair_west", "armchair_east", "sofa"):
            kb2.add_trace(t)
    s = score(EKB.from_kb(kb2), manifest)
    assert s.mode == "target" and s.targets == 2
    assert s.object == 0.0 and s.view == pytest.approx(2 / 8)


def test_score_cli_json_and_detail(tmp_path):
    folder = tmp_path / "run"
    RunWriter(folder).checkpoint(living_room_fixture())
    out = subprocess.run([sys.executable, "-m", "exploreai", "score", str(folder), "--json", "--heading-only"],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    payload = json.loads(out.stdout)
    assert {"object", "view", "path", "log"} <= set(payload) and payload["scorer"] == "heading-only"
    assert payload["object"] == 0.6 and payload["view"] == round(16 / 26, 4)
    out = subprocess.run([sys.executable, "-m", "exploreai", "score", str(folder), "--detail", "--heading-only"],
                         capture_output=True, text=True)
    assert out.returncode == 0 and "armchair_east" in out.stdout and "object 0.600" in out.stdout
    # the fixture's views record no camera pose: the audit (the default for world runs) credits none
    out = subprocess.run([sys.executable, "-m", "exploreai", "score", str(folder), "--json", "--audit"],
                         capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    payload = json.loads(out.stdout)
    assert payload["scorer"] == "audited" and payload["object"] == 0.0 and payload["view"] == 0.0
    assert payload["views"] and {v["reason"] for v in payload["views"]} == {
        "no camera pose or box recorded (a run from before views recorded them)"}


def test_scoring_refuses_drafts_and_other_scenes(tmp_path):
    from exploreai.errors import ManifestError
    from exploreai.evaluation import draft_manifest

    ekb = EKB.from_kb(living_room_fixture())
    with pytest.raises(ManifestError, match="describes 'bar' but the run explored 'living-room'"):
        score(ekb, load_manifest(manifest_path("bar")))
    with pytest.raises(ManifestError, match="only frozen manifests"):
        score(ekb, draft_manifest("living-room"))


def test_views_count_for_the_side_they_were_taken_from_not_their_label():
    from exploreai.sides import side_seen
    from exploreai.evaluation.score import Observation, sides_captured

    # the painting faces west (yaw 270): a camera west of it looks east (heading 90) and sees its front
    assert side_seen(90.0, 270.0) == "front" and side_seen(0.0, 270.0) == "left"
    assert side_seen(180.0, 0.0) == "front" and side_seen(135.0 + 40.0, 0.0) == "front"
    painting = next(t for t in load_manifest(manifest_path("living-room")).targets if t.id == "painting")
    labelled_wrong = Observation("t", "picture_frame", 6.9, 2.4, "completed", frozenset({"back", "right"}), True, True,
                                 (90.0, 0.0))
    assert sides_captured(labelled_wrong, painting) == {"front", "left"}
    unlabelled_yaw = Observation("t", "picture_frame", 6.9, 2.4, "completed", frozenset({"front"}), True, True)
    assert sides_captured(unlabelled_yaw, painting) == {"front"}  # no headings recorded: labels as they are
