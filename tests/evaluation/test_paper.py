"""``exploreai paper-tables``: the tables from rows (pure), and one small real invocation end to end."""

import csv
import io
import json

import pytest

from exploreai.errors import ExploreAIError
from exploreai.evaluation import paper_tables as t
from exploreai.evaluation.paper import QUERIES, SCENES, paper_tables, plan_explorations, score_folder


def _row(scene, part="rq1", task="complete", condition="full", **scores):
    base = {"object": 1.0, "view": 1.0, "path": 1.0, "log": 1.0, "targets": 4, "completed": 4, "steps": 100,
            "wall_s": 1.0, "mode": "explore", "version": "base"}
    return {**base, "scene": scene, "part": part, "task": task, "condition": condition, **scores}


def test_rq1_macro_is_the_mean_over_scenes_and_target_columns_the_mean_over_queries():
    rows = [_row("bar", object=0.5, view=0.6), _row("road", object=1.0, view=0.8),
            _row("bar", task="target", object=1.0, completed=4), _row("bar", task="target", object=0.0, completed=0),
            _row("road", task="target", object=1.0)]
    table = t.rq1_table(rows, ["bar", "road"])
    by = {r[0]: r for r in table.rows}
    assert by["bar"][1:3] == (0.5, 0.6)
    assert by["bar"][5] == 0.5 and by["bar"][9] == "1/2"
    # macro of the target object: mean over scenes of the per-scene means (0.5 and 1.0), not over the 3 runs
    assert by["**macro**"][1] == pytest.approx(0.75) and by["**macro**"][5] == pytest.approx(0.75)
    assert by["**macro**"][9] == "2/3"


def test_rq2_aggregate_is_the_mean_of_the_four_components_full_first():
    rows = [_row("cabin", part="rq2", condition="without planning", object=0.2, view=0.4, path=1.0, log=1.0),
            _row("cabin", part="rq2"), _row("cabin", part="rq2", task="target", condition="without planning",
                                          object=0.0, view=0.0, path=0.0, log=0.0)]
    agg = t.rq2_aggregate_table(rows, ["cabin"])
    assert [r[0] for r in agg.rows] == ["full", "without planning"]
    assert agg.rows[0][1:] == (1.0, None)  # no full target run given: blank, not invented
    assert agg.rows[1][1:] == (pytest.approx(0.65), 0.0)
    detail = t.rq2_detail_table(rows, "cabin")
    assert detail.rows[1] == ("without planning", 0.2, 0.4, 1.0, 1.0)
    assert "—" in t.markdown(agg)


def test_rq3_groups_versions_and_contexts():
    rows = [_row("bar", part="rq3", mode="cold", version="base", object=0.4, steps=90),
            _row("bar", part="rq3", mode="reproduce", version="base", object=0.9, steps=80),
            _row("bar", part="rq3", mode="cold", version="missing-stool", object=0.2),
            _row("road", part="rq3", mode="cold", version="injected", object=0.6)]
    table = t.rq3_table(rows)
    got = {(r[1], r[2]): r for r in table.rows}
    assert got[("no element change", "without EKB")][3:5] == (1, 0.4)
    assert got[("element change", "without EKB")][3:5] == (2, pytest.approx(0.4))
    assert ("element change", "with EKB") not in got  # no such run: no row


def test_diff_table_leaves_undefined_ratios_blank_and_csv_round_trips():
    rows = [{"category": "Lost view", "injected": 0, "tp": 0, "fp": 0, "fn": 0, "precision": 1.0, "recall": 1.0,
             "unobservable": 2},
            {"category": "Overall", "injected": 4, "tp": 3, "fp": 1, "fn": 1, "precision": 0.75, "recall": 0.75,
             "unobservable": 2}]
    table = t.diff_table(rows, unchanged_flags=1, benign_flags=0)
    assert table.rows[0][5] == "— / —" and table.rows[1][5] == "0.750 / 0.750"
    parsed = list(csv.reader(io.StringIO(t.csv_text(table))))
    assert parsed[0] == list(table.columns) and parsed[2][:5] == ["Overall", "4", "3", "1", "1"]
    assert "unchanged re-run: 1" in t.markdown(table)


def test_the_plan_runs_each_complete_run_once_and_every_query():
    jobs = plan_explorations(list(SCENES), ["rq1", "rq2"])
    keys = [j.key for j in jobs]
    assert len(keys) == len(set(keys))
    assert sum(j.task == "complete" and not j.ablate for j in jobs) == len(SCENES)
    assert sum(j.task != "complete" and not j.ablate for j in jobs) == sum(len(q) for q in QUERIES.values())
    assert sum(bool(j.ablate) for j in jobs) == 4 * 2 * len(SCENES)
    assert jobs[0].key == "bar-complete"  # the longest first
    only_rq2 = plan_explorations(["bar"], ["rq2"], hooks=("planning",))
    assert sorted(j.key for j in only_rq2) == ["bar-complete", "bar-complete-without-planning", "bar-target0",
                                               "bar-target0-without-planning"]


@pytest.mark.parametrize("kwargs, named", [({"scenes": ["nowhere"]}, "--scenes: 'nowhere' is not one of"),
                                           ({"scenes": []}, "--scenes: none given"),
                                           ({"scenes": ["road", "road"]}, "--scenes: 'road' is given twice"),
                                           ({"parts": ["rq9"]}, "--parts: 'rq9'"),
                                           ({"hooks": ("sleep",)}, "--hooks: 'sleep'"),
                                           ({"hooks": ("planning", "planning")}, "--hooks: 'planning' is given twice"),
                                           ({"budget": 0}, "--budget: must be a whole number, at least 1 .got 0"),
                                           ({"jobs": 0}, "--jobs: .* .got 0"),
                                           ({"reproduction_fraction": 0.0}, "reproduction_fraction: must be in")])
def test_bad_arguments_are_refused_before_any_run(tmp_path, kwargs, named):
    with pytest.raises(ExploreAIError, match=named):
        paper_tables(tmp_path / "out", **kwargs)
    assert not (tmp_path / "out").exists()


def test_a_kept_row_is_reused_only_for_the_same_job_and_code(tmp_path, monkeypatch):
    import exploreai.runner
    from exploreai.evaluation import paper

    calls = []

    class Fake:
        steps = 7

        class ekb:
            @staticmethod
            def traces():
                return []

    def fake_explore(app, **kw):
        calls.append((app, kw["step_budget"]))
        return Fake()

    monkeypatch.setattr(exploreai.runner, "explore", fake_explore)
    monkeypatch.setattr(paper, "score_folder", lambda folder, manifest=None: {
        "object": 0.5, "view": 0.5, "path": 1.0, "log": 1.0, "targets": 2, "completed": 1, "last_credited_step": 3})
    (tmp_path / "road-complete").mkdir()
    job = paper.Job("road-complete", "rq1", "road", "road", budget=50)
    first = paper.run_job(job, tmp_path, "code-a")
    assert calls == [("road", 50)] and first["object"] == 0.5 and not first.get("reused")
    assert paper.run_job(job, tmp_path, "code-a")["reused"] and len(calls) == 1  # same job, same code: kept
    paper.run_job(job, tmp_path, "code-b")  # other code: run again
    paper.run_job(paper.Job("road-complete", "rq1", "road", "road", budget=60), tmp_path, "code-b")  # other job
    assert calls == [("road", 50), ("road", 50), ("road", 60)]
    (tmp_path / "road-complete" / "paper-row.json").write_text("{not json")
    paper.run_job(paper.Job("road-complete", "rq1", "road", "road", budget=60), tmp_path, "code-b")
    assert len(calls) == 4  # a damaged row is no row


def test_a_small_invocation_end_to_end_then_resumed(tmp_path):
    out = tmp_path / "tables"
    kw = dict(scenes=["road"], budget=300, hooks=("verification",), diff_changes=2, diff_runs=1, jobs=2,
              log=lambda m: None)
    first = paper_tables(out, **kw)
    names = [tb.name for tb in first.tables]
    assert names == ["rq1", "rq2_detail", "rq2_aggregate", "rq3", "diff"]
    for name in names:
        assert (out / f"{name}.csv").read_text().count("\n") >= 2
    md = (out / "tables.md").read_text()
    assert "Step budget 300, not the paper's 6,000" in md and "### Missing" in md and "RQ3 human rows" in md
    assert "rules brain" in md and "seed 0" in md
    meta = json.loads((out / "meta.json").read_text())
    assert meta["commit"] and meta["machine"] and meta["seed"] == 0 and meta["config"]["step_budget"] == 300
    assert meta["runs"] == 5 + 4  # complete, 2 targets, 2 ablations; cold and reproduce on base and injected
    # a table's cell is the run's own audited score, read back from its folder
    rq1 = {r[0]: r for r in first.tables[0].rows}
    again = score_folder(out / "runs" / "road-target1")
    assert rq1["road"][5] == pytest.approx((again["object"] + score_folder(out / "runs" / "road-target0")["object"]) / 2)
    rows = json.loads((out / "rows.json").read_text())
    rq3 = [r for r in rows if r["part"] == "rq3"]
    assert {r["budget"] for r in rq3} == {100}  # a third of the complete run's 300 steps
    assert all(r["steps"] <= 100 for r in rq3)
    complete = next(r for r in rows if r["key"] == "road-complete")
    assert {r["baseline_id"] for r in rq3 if r["mode"] == "reproduce"} == {complete["row_id"]}
    assert meta["diff"]["explorations"] == 2  # the candidate and the unchanged re-run: the baseline is road-complete
    diff_runs = sorted(p.name for p in (out / "diff" / "runs").iterdir())
    assert diff_runs == ["road-cand-s0", "road-same-s1"]
    second = paper_tables(out, **kw)
    assert second.meta["runs_kept_from_earlier"] == second.meta["runs"]
    assert second.tables == first.tables
    # the diff's own runs carry what made them: another budget would not keep them
    from exploreai.evaluation import diffeval

    made = json.loads((out / "diff" / "runs" / "road-cand-s0" / "made-by.json").read_text())
    assert made["budget"] == 300 and made["cycles"] == 30
    job = {**made, "role": "cand", "given": False, "out": str(out / "diff" / "runs" / "road-cand-s0")}
    assert diffeval._finished(job)
    assert not diffeval._finished({**job, "budget": 6000})
