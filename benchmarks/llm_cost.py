"""Tokens and cost of the LLM brain per run, complete and target mode, on the built-in scenes.

    python benchmarks/llm_cost.py [--scenes bar cabin ...] [--modes complete target] [--seeds 0 1 2 --jitter]
                                  [--ask plan choices all] [--jobs 2] [--out runs/llm-cost] [--reuse] [--json]

No key and no network here: each run's brain is ``llm:gpt-5-mini`` with a scripted model that
answers as the rules brain would (``exploreai.brain.scripted.RulesResponder``), through litellm's
real code path (``mock_response``). The prompts are the ones the run built, the replies sized
like a real model's (JSON with a reason). Each run's recorded calls are then re-counted with each
of the paper's six models' tokenizers (litellm's ``token_counter``) and priced from litellm's
offline price map: the same decisions, priced for each model. A rules run of the same scene and
mode is made beside each, to show the scripted LLM brain's completeness equals the rules
brain's. Target mode uses each scene's first query of ``benchmarks/explore.py``.

Issue 21's goal: <= 3,000 tokens for a complete ``bar`` run (the paper: 17.8K with GPT-5.4).
"""

from __future__ import annotations

import argparse
import json
import os
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from exploreai.evaluation.paper import QUERIES, SCENES  # shared with `exploreai paper-tables`

#: the paper's six models, its exact API strings
MODELS = ("gpt-5.4", "gpt-5-mini-2025-08-07", "gemini-2.5-pro", "gemini-3.1-flash-lite", "claude-opus-4-8",
          "claude-haiku-4-5-20251001")
RUN_MODEL = "gpt-5-mini"


def _query(scene: str) -> str:
    return QUERIES[scene][0]


def run_one(job: tuple) -> dict:
    scene, mode, brain_kind, out, reuse, seed, jitter = job
    from exploreai import explore, load
    from exploreai.app import make
    from exploreai.brain import make_brain
    from exploreai.brain.scripted import RulesResponder
    from exploreai.evaluation.jitter import SPAWN_JITTER

    tag = "" if seed == 0 and not jitter else f"-s{seed}{'j' if jitter else ''}"
    folder = Path(out) / f"{scene}-{mode}-{brain_kind}{tag}"
    task = "complete" if mode == "complete" else f"target:{_query(scene)}"
    t0 = time.perf_counter()
    if reuse and (folder / "bench.json").exists():
        ekb = load(folder)
        obj, view, steps = (json.loads((folder / "bench.json").read_text())[k] for k in ("object", "view", "steps"))
    else:
        brain = "rules" if brain_kind == "rules" else make_brain(f"llm:{RUN_MODEL}", responder=RulesResponder(),
                                                                 ask=brain_kind)
        app = make(f"world:{scene}", width=640, height=360, depth=True, **SPAWN_JITTER) if jitter else scene
        try:
            result = explore(app, out=folder, task=task, brain=brain, video=False, replace=True, seed=seed)
        finally:
            if jitter:
                app.close()
        ekb, obj, view, steps = result.ekb, result.score.object, result.score.view, result.steps
        (folder / "bench.json").write_text(json.dumps({"object": obj, "view": view, "steps": steps}))
    row = {"scene": scene, "mode": mode, "brain": brain_kind, "seed": seed, "jitter": jitter, "task": task,
           "object": obj, "view": view,
           "steps": steps, "traces": len(ekb.traces()), "wall_s": round(time.perf_counter() - t0, 1),
           **ekb.model_usage()}
    row["per_model"] = reprice(ekb) if row["model_calls"] else {}
    return row


def reprice(ekb) -> dict:
    """The run's calls re-counted with each model's tokenizer and priced from the offline map."""
    os.environ.setdefault("LITELLM_LOCAL_MODEL_COST_MAP", "True")
    import litellm

    from exploreai.brain.client import price
    from exploreai.brain.prompts import unrender

    calls = ekb.query("""PREFIX ekb: <urn:exploreai:ekb:>
        SELECT ?p ?r WHERE { ?c a ekb:ModelCall ; ekb:prompt ?p ; ekb:response ?r }""")
    out = {}
    for model in MODELS:
        t_in = t_out = 0
        for prompt, reply in calls.itertuples(index=False):
            t_in += litellm.token_counter(model=model, messages=unrender(prompt))
            t_out += litellm.token_counter(model=model, text=reply, count_response_tokens=True) if reply else 0
        out[model] = {"tokens_in": t_in, "tokens_out": t_out, "tokens": t_in + t_out,
                      "cost_usd": round(price(model, t_in, t_out), 5)}
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scenes", nargs="+", default=list(SCENES))
    ap.add_argument("--modes", nargs="+", default=["complete", "target"], choices=["complete", "target"])
    ap.add_argument("--ask", nargs="+", default=["plan", "choices", "all"], choices=["plan", "choices", "all"])
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--out", type=Path, default=Path("runs/llm-cost"))
    ap.add_argument("--reuse", action="store_true", help="read runs already in --out instead of running them")
    ap.add_argument("--seeds", nargs="+", type=int, default=[0], help="one run per seed (the app's reset)")
    ap.add_argument("--jitter", action="store_true", help="jitter each seed's spawn (benchmarks/explore.py's)")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    jobs = [(s, m, b, str(args.out), args.reuse, seed, args.jitter) for s in args.scenes for m in args.modes
            for seed in args.seeds for b in ["rules", *args.ask]]
    with ProcessPoolExecutor(args.jobs) as pool:
        rows = list(pool.map(run_one, jobs))
    if args.json:
        print(json.dumps(rows, indent=2))
        return
    by = {(r["scene"], r["mode"], r["brain"], r["seed"]): r for r in rows}
    print(f"{'scene':12} {'mode':8} {'ask':7} {'seed':4} {'obj/view (rules)':>22} {'calls':>5} {'dec':>4} {'fb':>3} "
          + " ".join(f"{m[:14]:>14}" for m in MODELS))
    for r in rows:
        if r["brain"] == "rules":
            continue
        base = by[(r["scene"], r["mode"], "rules", r["seed"])]
        same = "=" if (r["object"], r["view"]) == (base["object"], base["view"]) else "≠"
        print(f"{r['scene']:12} {r['mode']:8} {r['brain']:7} {'s' + str(r['seed']):4} {r['object']:.3f}/{r['view']:.3f} {same} "
              f"({base['object']:.3f}/{base['view']:.3f}) {r['model_calls']:5d} {r['decisions']:4d} {r['fallbacks']:3d} "
              + " ".join(f"{r['per_model'][m]['tokens'] / 1000:6.1f}K ${r['per_model'][m]['cost_usd']:.3f}"
                         for m in MODELS))
    for mode in args.modes:
        for ask in args.ask:
            mine = [r for r in rows if r["mode"] == mode and r["brain"] == ask]
            if mine:
                print(f"mean {mode} {ask}: " + ", ".join(
                    f"{m}: {sum(r['per_model'][m]['tokens'] for r in mine) / len(mine) / 1000:.1f}K "
                    f"${sum(r['per_model'][m]['cost_usd'] for r in mine) / len(mine):.4f}" for m in MODELS))


if __name__ == "__main__":
    main()
