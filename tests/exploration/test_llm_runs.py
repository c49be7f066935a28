"""Whole runs with the LLM brain, offline: a scripted model on litellm's real code path (its
answers the rules brain's), failures of every class on the way, a replay of the recording."""

import re
from pathlib import Path

import pytest
from rdflib import Literal, URIRef

from exploreai import explore, load
from exploreai.brain import make_brain
from exploreai.brain.scripted import RulesResponder

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")

KEY = "sk-planted-9876543210abcdefQRS"
SMALL = dict(detector="oracle", width=192, height=108, max_scan_cycles=2, video=False)


def llm(script=None, ask="all"):
    return make_brain("llm:gpt-5-mini", responder=RulesResponder(script), ask=ask, sleep=lambda s: None)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    import litellm

    base = tmp_path_factory.mktemp("llm")
    rules = explore("living-room", out=base / "rules", **SMALL)
    scripted = explore("living-room", out=base / "llm", brain=llm(), **SMALL)
    auth = litellm.AuthenticationError(message=f"Incorrect API key provided: {KEY}", llm_provider="openai",
                                       model="gpt-5-mini")
    failing = {("task", 1): litellm.Timeout(message="timed out", model="gpt-5-mini", llm_provider="openai"),
               ("task", 2): '{"mode": "target", "categories": ["unicorn"]}',
               ("rank", 1): litellm.RateLimitError(message="slow down", llm_provider="openai", model="gpt-5-mini"),
               ("rank", 3): "this is not JSON", ("rank", 4): '{"pick": "c-not-a-row", "why": "x"}',
               ("capture", 1): '{"views": ["up"], "need": 2}', ("capture", 3): "I'm sorry, I can't do that.",
               ("blocked", 1): auth, ("blocked", 2): auth, ("blocked", 3): auth}  # every try fails: rules decide
    import os

    os.environ["OPENAI_API_KEY"] = KEY
    try:
        failed = explore("living-room", out=base / "failing", brain=llm(failing), **SMALL)
    finally:
        del os.environ["OPENAI_API_KEY"]
    replayed = explore("living-room", out=base / "replay", brain=make_brain(f"replay:{base / 'llm'}"), **SMALL)
    elsewhere = explore("living-room@rearranged", out=base / "elsewhere", brain=make_brain(f"replay:{base / 'llm'}"),
                        **SMALL)
    plan = explore("living-room", out=base / "plan", brain=llm(ask="plan"), **SMALL)
    plan_replay = explore("living-room", out=base / "plan-replay", brain=make_brain(f"replay:{base / 'plan'}"), **SMALL)
    return {"rules": rules, "llm": scripted, "failing": failed, "replay": replayed, "elsewhere": elsewhere,
            "plan": plan, "plan-replay": plan_replay}


def outcome(result):
    t = result.ekb.traces()
    return sorted(zip(t["trace_id"], t["status"])), result.steps, result.score.object, result.score.view


def test_the_llm_brain_answering_as_rules_explores_as_rules(runs):
    assert outcome(runs["llm"]) == outcome(runs["rules"])
    usage = runs["llm"].ekb.model_usage()
    assert usage["model_calls"] == usage["decisions"] > 5 and usage["fallbacks"] == 0
    assert usage["tokens_in"] > 0 and usage["cost_usd"] > 0
    assert runs["rules"].ekb.model_usage()["model_calls"] == 0


def test_every_call_is_in_the_ekb_linked_to_its_trace_with_the_templates_and_in_duckdb(runs):
    ekb = runs["llm"].ekb
    per_hook = ekb.preset("model-calls")
    assert set(per_hook["hook"]) >= {"task", "rank", "capture", "record"}
    linked = ekb.query("""PREFIX ekb: <urn:exploreai:ekb:>
        SELECT ?t (COUNT(?c) AS ?n) WHERE { ?t a ekb:ObjectTrace ; ekb:decidedBy ?c . ?c a ekb:ModelCall } GROUP BY ?t""")
    selected = ekb.query("""PREFIX ekb: <urn:exploreai:ekb:> SELECT ?t WHERE { ?t ekb:selectedAs ?s }""")
    assert len(linked) >= len(selected) > 0  # every selected trace's ranking and capture calls hang off it
    templates = ekb.query("""PREFIX ekb: <urn:exploreai:ekb:>
        SELECT ?h ?v ?text WHERE { ?r ekb:usedTemplate ?p . ?p ekb:hook ?h ; ekb:templateVersion ?v ; ekb:templateText ?text }""")
    assert set(templates["h"]) == {"task", "rank", "capture", "blocked", "record", "verify"}
    assert all("DATA: {data}" in t for t in templates["text"])
    table = ekb.metrics("model_calls")
    assert len(table) == ekb.model_usage()["model_calls"] and int(table["tokens_in"].sum()) == ekb.run["tokensIn"]


def test_a_run_completes_through_every_failure_class_with_each_recorded(runs):
    failed = runs["failing"]
    assert outcome(failed) == outcome(runs["rules"])  # retries and the rules fallback decided as rules would
    ekb = failed.ekb
    assert ekb.run.get("endedAt")
    rows = ekb.query("""PREFIX ekb: <urn:exploreai:ekb:>
        SELECT ?hook ?outcome ?kind ?fb WHERE { ?c a ekb:ModelCall ; ekb:hook ?hook ; ekb:outcome ?outcome ;
        ekb:fellBack ?fb . OPTIONAL { ?c ekb:hasFailure ?f . ?f ekb:kind ?kind } }""")
    bad = rows[rows["outcome"] != "accepted"]
    assert set(bad["outcome"]) == {"timeout", "unknown_category", "rate_limit", "invalid_json", "unknown_id", "schema",
                                   "refusal", "provider_error"}
    assert (bad["kind"] == bad["outcome"]).all()  # each failure is a Failure node on its call
    assert ekb.model_usage()["fallbacks"] == 1 and rows[rows["fb"].astype(bool)]["hook"].tolist() == ["blocked"]


def test_a_planted_api_key_never_reaches_the_run_folder(runs):
    folder = runs["failing"].folder
    hits = [p for p in Path(folder).rglob("*") if p.is_file() and KEY.encode() in p.read_bytes()]
    assert not hits
    assert "***" in " ".join(runs["failing"].ekb.query("""PREFIX ekb: <urn:exploreai:ekb:>
        SELECT ?d WHERE { ?c ekb:hasFailure ?f . ?f ekb:kind "provider_error" ; ekb:detail ?d }""")["d"])


_VOLATILE = {"startedAt", "endedAt", "wallSeconds", "tSeconds", "configJson"}


def normalised(folder, run_id):
    out = set()
    for s, p, o in load(folder).graph:
        if str(p).rsplit(":", 1)[-1] in _VOLATILE:
            continue
        s, o = (URIRef(str(x).replace(f"run:{run_id}/", "run:R/").replace(f"run:{run_id}", "run:R"))
                if isinstance(x, URIRef) else x for x in (s, o))
        if isinstance(o, Literal) and str(o) == run_id:
            o = Literal("R")
        out.add((s, p, o))
    return out


def test_a_replayed_run_reproduces_the_original_ekb(runs):
    original, replay = runs["llm"], runs["replay"]
    assert replay.ekb.model_usage()["replay_mismatches"] == 0
    assert normalised(replay.folder, replay.ekb.run_id) == normalised(original.folder, original.ekb.run_id)
    assert re.search(r'"replay_of": "[^"]+llm"', replay.ekb.run["configJson"])


def test_plan_makes_few_calls_of_its_own_hooks_and_its_replay_reproduces_the_ekb(runs):
    plan, every = runs["plan"].ekb, runs["llm"].ekb
    hooks = plan.preset("model-calls")
    assert set(hooks["hook"]) <= {"task", "tour", "policy", "review"} and {"task", "tour", "policy"} <= set(hooks["hook"])
    assert plan.model_usage()["fallbacks"] == 0 and plan.run["tokensIn"] < every.run["tokensIn"] / 2
    assert outcome(runs["plan"]) == outcome(runs["rules"])  # two picks, both the rules' first in order
    replay = runs["plan-replay"]
    assert replay.ekb.model_usage()["replay_mismatches"] == 0
    assert normalised(replay.folder, replay.ekb.run_id) == normalised(runs["plan"].folder, plan.run_id)


def test_a_replay_on_another_version_reports_each_call_it_cannot_answer_and_completes(runs):
    other = runs["elsewhere"]
    assert other.ekb.run.get("endedAt") and len(other.ekb.traces()) > 0
    usage = other.ekb.model_usage()
    assert usage["replay_mismatches"] >= 1 and usage["fallbacks"] == usage["replay_mismatches"]
    detail = other.ekb.query("""PREFIX ekb: <urn:exploreai:ekb:>
        SELECT ?d WHERE { ?c ekb:hasFailure ?f . ?f ekb:kind "replay_mismatch" ; ekb:detail ?d }""")["d"]
    assert all(re.match(r"\w+ call \d+", d) for d in detail)  # which hook, which of its calls, what differed


def test_the_cli_runs_the_llm_brain_offline_and_prints_its_cost(tmp_path):
    from typer.testing import CliRunner

    from exploreai.cli import app

    res = CliRunner().invoke(app, ["explore", "living-room", "--out", str(tmp_path / "cli"), "--brain",
                                   "llm:claude-haiku-4-5", "--mock-model", "rules", "--detector", "oracle",
                                   "--width", "192", "--height", "108", "--cycles", "1", "--no-video"])
    assert res.exit_code == 0, res.output
    assert re.search(r"model claude-haiku-4-5: \d+ calls for \d+ decisions, [\d,]+ tokens in / [\d,]+ out, "
                     r"\$0\.\d{4}; 0 decisions fell back to rules", res.output)
    bad = CliRunner().invoke(app, ["explore", "living-room", "--out", str(tmp_path / "x"), "--brain", "gpt-5"])
    assert bad.exit_code == 2 and "choose rules, llm:MODEL" in bad.output
    q = CliRunner().invoke(app, ["query", str(tmp_path / "cli"), "--preset", "model-calls"])
    assert q.exit_code == 0 and "tour" in q.output  # ask="plan", the default


def test_ablate_prints_the_rq2_table_for_an_llm_brain(tmp_path):
    import json

    from typer.testing import CliRunner

    from exploreai.cli import app

    res = CliRunner().invoke(app, ["ablate", "living-room", "--out", str(tmp_path), "--brain", "llm:gpt-5-mini",
                                   "--mock-model", "rules", "--detector", "oracle", "--hooks", "recording",
                                   "--cycles", "1", "--json"])
    assert res.exit_code == 0, res.output
    full, without = json.loads(res.output)
    assert (full["config"], without["config"]) == ("full", "without recording")
    assert full["log"] > 0 == without["log"] and full["object"] == without["object"] and full["tokens"] > 0
    bad = CliRunner().invoke(app, ["ablate", "living-room", "--hooks", "perception"])
    assert bad.exit_code == 2 and "not a hook" in bad.output
