"""The baseline testers: each runs on a small scene within a small budget and leaves an EKB the
audited scorer scores; a checkpoint is what a run with that budget would have left."""

import pytest

from exploreai.errors import ExploreAIError
from exploreai.exploration.baselines import EXPLORERS

SMALL = dict(detector="oracle", width=192, height=108, replace=True)


@pytest.mark.parametrize("explorer", EXPLORERS)
def test_each_baseline_leaves_a_scoreable_ekb(tmp_path, explorer):
    from exploreai.runner import explore_baseline

    r = explore_baseline("living-room", out=tmp_path / explorer, explorer=explorer, frame_budget=150, **SMALL)
    assert 0 < r.steps <= 150
    assert r.ekb.run["brain"] == f"explorer:{explorer}"
    assert r.ekb.run["endReason"] in ("finished", "budget_exhausted")
    assert r.score is not None and r.score.traces >= 1 and r.score.view > 0  # the audit credited some side
    views = r.ekb.query("""PREFIX ekb: <urn:exploreai:ekb:>
        SELECT ?v ?step ?cx ?x0 WHERE { ?t ekb:hasView ?v . ?v ekb:step ?step ; ekb:cameraX ?cx ; ekb:boxX0 ?x0 }""")
    assert len(views) >= r.score.traces and views["step"].astype(int).max() <= r.steps


def test_a_checkpoint_is_the_run_with_that_budget(tmp_path):
    from exploreai.runner import explore_baseline

    whole = explore_baseline("living-room", out=tmp_path / "whole", explorer="random", frame_budget=160,
                             checkpoints={80: tmp_path / "at80"}, **SMALL)
    short = explore_baseline("living-room", out=tmp_path / "short", explorer="random", frame_budget=80, **SMALL)
    from exploreai.ekb import load
    from exploreai.runner import score_run

    at80 = load(tmp_path / "at80")
    assert at80.run["stepBudget"] == 80 and at80.run["endReason"] == "budget_exhausted"
    assert score_run(at80).summary() == short.score.summary()
    assert sorted(at80.traces()["trace_id"]) == sorted(short.ekb.traces()["trace_id"])
    assert whole.steps == 160


def test_an_unknown_explorer_is_refused_before_anything_runs(tmp_path):
    from exploreai.runner import explore_baseline

    with pytest.raises(ExploreAIError, match="explorer 'monkey': choose one of agent, random, sweep, frontier"):
        explore_baseline("living-room", out=tmp_path / "r", explorer="monkey")
    assert not (tmp_path / "r").exists()


def test_the_cli_runs_a_baseline(tmp_path):
    import json

    from typer.testing import CliRunner

    from exploreai.cli import app

    result = CliRunner().invoke(app, ["explore", "living-room", "--explorer", "frontier", "--detector", "oracle",
                                      "--budget", "120", "--width", "192", "--height", "108", "--out",
                                      str(tmp_path / "r"), "--json"])
    assert result.exit_code == 0, result.output
    summary = json.loads(result.output)
    assert summary["steps"] <= 120 and summary["object"] > 0
