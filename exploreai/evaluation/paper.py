"""``exploreai paper-tables``: the paper's RQ1, RQ2, RQ3 and DiffEKBs tables regenerated on the embedded world.

One complete run per scene serves four tables: RQ1's complete column, RQ2's ``full`` row, RQ3's
baseline (its EKB is what a reproduction knows; its steps fix the reproduction budget) and the
DiffEKBs baseline. The other runs: target exploration (the scene's queries), one run per
ablated hook (complete, and target on the first query), cold starts and reproductions on the
unchanged and changed versions, and the diff evaluation's injected versions. Every run uses the
paper's run configuration (30 scan cycles, 640x360 with depth, the shipped YOLO detector, the
rules brain) and is scored by the audited scorer against a frozen manifest, or for a changed
version against one drafted from its ground truth. Runs go under ``OUT/runs`` with their scored
row beside them, so an interrupted invocation resumes (a run is kept when its job and the
code that made it are the same: :func:`code_tree`). Tables go to ``OUT/tables.md`` and
``OUT/<table>.csv``, the machine, commit, seeds, configuration and timings to ``OUT/meta.json``;
what the paper reports and this toolkit cannot measure here is listed under "missing", not
filled in.
"""

from __future__ import annotations

import hashlib
import json
import math
import platform
import subprocess
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Callable

__all__ = ["PARTS", "QUERIES", "SCENES", "Job", "PaperResult", "changed_versions", "code_commit", "code_tree", "machine",
           "paper_tables", "plan_explorations", "score_folder"]

SCENES = ("bar", "cabin", "living-room", "road", "city", "parking")
PARTS = ("rq1", "rq2", "rq3", "diff")
TABLES = ("rq1", "rq2_detail", "rq2_aggregate", "rq3", "diff")  # the files' stems
#: two target-exploration queries per scene (issue 5: every query-relevant target completed)
QUERIES = {
    "bar": ("check the shelf bottles", "look at the table sets"),
    "cabin": ("inspect the chairs", "check the lamps and plants"),
    "living-room": ("inspect the sofa and the armchairs", "look at the tv and the paintings"),
    "road": ("inspect cars", "check the traffic cones and the hydrant"),
    "city": ("inspect the trees", "look at the buildings"),
    "parking": ("inspect cars", "check the trucks and buses"),
}
#: injected change kinds for a reproduction version of a scene with no built-in one
INJECT_KINDS = ("remove", "add", "move", "swap", "lose-view", "block")
#: what the paper reports that cannot be measured here, and why
MISSING = (
    ("RQ1 six-model generality and per-model cost tables",
     "they need six hosted LLMs; no provider is reachable here. Run `exploreai ablate SCENE --brain llm:MODEL "
     "--api-base URL` against a server you have, scene by scene."),
    ("RQ3 human rows", "a study with people; nothing here can stand in for it."),
    ("Repetitions and their spread", "one run per cell: the embedded world and the rules brain are deterministic "
     "on one machine, so repeats of a seed repeat the run; `benchmarks/explore.py --seeds 0 1 2 --jitter` gives "
     "the spread over jittered spawns."),
    ("RQ3 target-mode reproduction", "reproduction replays a complete run's plan; reproducing a target run's "
     "evidence is not built yet (issue 20)."),
    ("RQ3 automated 'Time' as LLM decision latency", "the rules brain makes no model calls; the table gives each "
     "run's wall time instead."),
)


@dataclass(frozen=True)
class Job:
    """One run: an exploration (``mode`` ``explore`` or ``cold``) or a reproduction from ``baseline``."""
    key: str  # its folder's name under OUT/runs
    part: str  # rq1, rq2 or rq3 (a complete rq1 run also serves rq2's full row, rq3 and diff)
    scene: str  # the base scene
    app: str  # what is explored: the scene, a built-in version or a spec file
    task: str = "complete"  # complete or target:QUERY
    ablate: str = ""
    mode: str = "explore"  # explore, cold or reproduce
    version: str = "base"
    budget: int = 6000
    cycles: int = 30
    seed: int = 0
    baseline: str = ""  # a reproduction's baseline run folder
    baseline_id: str = ""  # and what identifies that run (its row's hash): another baseline, another job
    manifest: str = ""  # "" for the scene's frozen manifest


@dataclass(frozen=True)
class PaperResult:
    out: Path
    tables: tuple  # of paper_tables.Table
    missing: tuple[tuple[str, str], ...]
    meta: dict


def machine() -> str:
    """The machine a figure ran on, as reports name it."""
    import os

    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{cpu}, {os.cpu_count()} CPUs, {platform.system()} {platform.release()}, Python {platform.python_version()}"


def code_commit() -> str:
    """The commit of the checkout this package runs from (``+dirty`` with uncommitted changes to
    the package, the detector's data or the manifests), or the package version when it is no git
    checkout."""
    return _code()[0]


def code_tree() -> str:
    """What a run's result depends on: the git trees of ``exploreai/``, ``data/`` and
    ``manifests/`` (a commit of docs or tests alone keeps them), and for uncommitted changes there
    a hash of their content (two different edits are two codes); the package version when it is
    no git checkout."""
    return _code()[1]


_WATCHED = ("exploreai", "data", "manifests")


def _code() -> tuple[str, str]:
    import hashlib

    here = Path(__file__).resolve().parents[2]

    def git(*args: str) -> str:
        return subprocess.run(["git", "-C", str(here), *args], capture_output=True, text=True, timeout=30,
                              check=True).stdout

    try:
        head = git("rev-parse", "--short=12", "HEAD").strip()
        trees = "-".join(git("rev-parse", "--short=12", f"HEAD:{p}").strip() for p in _WATCHED)
        changed = git("diff", "HEAD", "--binary", "--", *_WATCHED)
        untracked = git("ls-files", "--others", "--exclude-standard", "--", *_WATCHED).split()
    except (OSError, subprocess.SubprocessError):
        from .. import __version__

        return f"exploreai {__version__}", f"exploreai {__version__}"
    if not changed and not untracked:
        return head, trees
    h = hashlib.sha256(changed.encode())
    for name in sorted(untracked):
        h.update(name.encode() + b"\0" + (here / name).read_bytes())
    return head + "+dirty", f"{trees}+dirty-{h.hexdigest()[:12]}"


def plan_explorations(scenes: list[str], parts: list[str], *, budget: int = 6000, seed: int = 0,
                      hooks: tuple[str, ...] | None = None) -> list[Job]:
    """The runs that need no other run first: complete and target runs, and the ablations.
    The complete runs are planned whatever the parts: every table starts from them."""
    from ..brain import HOOKS

    hooks = HOOKS if hooks is None else hooks
    jobs = [Job(f"{s}-complete", "rq1", s, s, budget=budget, seed=seed) for s in scenes]
    if "rq1" in parts or "rq2" in parts:  # rq2's full row needs the first query's run
        jobs += [Job(f"{s}-target{k}", "rq1", s, s, task=f"target:{q}", budget=budget, seed=seed)
                 for s in scenes for k, q in enumerate(QUERIES.get(s, ())[:None if "rq1" in parts else 1])]
    if "rq2" in parts:
        for hook in hooks:
            for s in scenes:
                jobs.append(Job(f"{s}-complete-without-{hook}", "rq2", s, s, ablate=hook, budget=budget, seed=seed))
                if QUERIES.get(s):
                    jobs.append(Job(f"{s}-target0-without-{hook}", "rq2", s, s, task=f"target:{QUERIES[s][0]}",
                                    ablate=hook, budget=budget, seed=seed))
    # the longest first, so two workers end together: complete runs, then the scenes with most targets
    order = {s: i for i, s in enumerate(("bar", "cabin", "city", "parking", "living-room", "road"))}
    return sorted(jobs, key=lambda j: (j.task != "complete", order.get(j.scene, -1)))


def changed_versions(scene: str, out: Path, inject_count: int = 6) -> list[tuple[str, str, str]]:
    """(version name, app ref, drafted manifest path) of a scene's changed versions: its built-in
    derived versions, or for a scene with none ``inject_count`` injected changes (seed 0). The
    injected spec and the drafted manifests are written under ``out/versions`` each time."""
    from ..world import builtin_versions
    from . import draft_manifest, freeze, save_manifest

    found = [(v, f"{scene}@{v}") for v in builtin_versions(scene) if v != "base"]
    if not found and inject_count:
        from ..errors import InjectionError
        from .inject import inject, write_injection

        spec_path = out / "versions" / f"{scene}@injected.yaml"
        spec_path.parent.mkdir(parents=True, exist_ok=True)
        kinds = list(INJECT_KINDS)
        while True:  # a kind that fits nowhere in the scene (city has no side to lose) is left out
            try:
                injection = inject(scene, seed=0, count=inject_count, kinds=kinds, version="injected")
                break
            except InjectionError as exc:
                if exc.value not in kinds or len(kinds) == 1:
                    raise
                kinds.remove(exc.value)
        write_injection(injection, spec_path)  # rewritten each time: what this code draws
        found.append(("injected", str(spec_path)))
    rows = []
    for name, ref in found:
        m_path = out / "versions" / f"{scene}@{name}.manifest.yaml"
        m_path.parent.mkdir(parents=True, exist_ok=True)
        save_manifest(freeze(draft_manifest(ref), notes="drafted from ground truth for a benchmark, not reviewed"),
                      m_path)
        rows.append((name, ref, str(m_path)))
    return rows


def plan_reproductions(complete_rows: dict[str, dict], out: Path, *, fraction: float = 1 / 3, seed: int = 0,
                       inject_count: int = 6) -> list[Job]:
    """Cold starts and reproductions on each scene's unchanged and changed versions, at a budget
    of ``fraction`` of the steps of the scene's complete run (``complete_rows``: scene → its row)."""
    jobs = []
    for scene, row in complete_rows.items():
        budget = max(1, math.ceil(fraction * row["steps"]))
        for name, ref, manifest in [("base", scene, "")] + changed_versions(scene, out, inject_count):
            for mode in ("cold", "reproduce"):  # a reproduction works through its plan, no scan cycles to cap
                jobs.append(Job(f"{scene}@{name}-{mode}", "rq3", scene, ref, mode=mode, version=name, budget=budget,
                                cycles=30 if mode == "cold" else 0, seed=seed, baseline=row["folder"],
                                baseline_id=row["row_id"], manifest=manifest))
    return jobs


def _last_credited_step(ekb, audit) -> int:
    """The step of the last view the audit credited (0 when none was)."""
    steps = {}
    q = """PREFIX ekb: <urn:exploreai:ekb:> SELECT ?v ?s WHERE { ?v a ekb:View ; ekb:step ?s }"""
    for r in ekb.graph.query(q):
        steps[str(r.v)] = int(r.s.toPython())
    credited = [steps.get(c.view, 0) for t in audit.score.detail for c in audit.credited(t.target)]
    return max(credited, default=0)


def score_folder(folder: str | Path, manifest: str | None = None) -> dict:
    """A run folder's audited scores (object, view, path, log, targets, completed) and the step
    of its last credited view."""
    from ..ekb import load
    from ..runner import audit_run

    from ..errors import ExploreAIError

    ekb = load(folder)
    audit = audit_run(ekb, manifest or None)
    if audit is None:
        raise ExploreAIError(f"{folder}: no audited score: manifest {manifest or '(the scene frozen one)'} is "
                             f"missing or describes other content than the run's build")
    s = audit.score.summary()
    return {**{k: round(float(s[k]), 4) for k in ("object", "view", "path", "log")}, "targets": s["targets"],
            "completed": s["completed"], "last_credited_step": _last_credited_step(ekb, audit)}


def run_job(job: Job, runs: Path, code: str) -> dict:
    """Run ``job`` into ``runs/job.key`` and return its scored row; a row already there for the
    same job and code (``code``: :func:`code_tree`) is returned as it is (its run kept)."""
    kept = kept_row(job, runs, code)
    if kept is not None:
        return kept
    folder = runs / job.key
    stored = folder / "paper-row.json"
    t0 = time.perf_counter()
    if job.mode == "reproduce":
        from ..reproduction import reproduce

        rep = reproduce(job.baseline, job.app, out=folder, budget=job.budget, video=False, replace=True, seed=job.seed)
        steps, extra = rep.run.steps, {"outcomes": rep.summary()["outcomes"]}
    else:
        from ..runner import explore

        result = explore(job.app, out=folder, task=job.task, ablate=job.ablate or None, step_budget=job.budget,
                         max_scan_cycles=job.cycles or None, seed=job.seed, video=False, replace=True,
                         manifest=job.manifest or None)
        steps, extra = result.steps, {"traces": len(result.ekb.traces())}
    wall = time.perf_counter() - t0
    row = {**asdict(job), "condition": f"without {job.ablate}" if job.ablate else "full", "machine": machine(),
           "task": "complete" if job.task == "complete" else "target", "query": job.task.partition(":")[2],
           "folder": str(folder), "steps": steps, "wall_s": round(wall, 1),
           **score_folder(folder, job.manifest or None), **extra}
    row["row_id"] = hashlib.sha256(json.dumps(row, sort_keys=True, default=str).encode()).hexdigest()[:16]
    stored.write_text(json.dumps({"job": asdict(job), "code": code, "row": row}, indent=1) + "\n")
    return row


def kept_row(job: Job, runs: Path, code: str) -> dict | None:
    """The row an earlier invocation left for ``job`` made by the same code, or None."""
    stored = runs / job.key / "paper-row.json"
    try:
        kept = json.loads(stored.read_text())
        if kept.get("job") == asdict(job) and kept.get("code") == code:
            return {**kept["row"], "reused": True}
    except (OSError, ValueError, AttributeError):
        pass
    return None


def _run_all(jobs: list[Job], runs: Path, code: str, workers: int, log: Callable[[str], None]) -> list[dict]:
    """Each job's row in order: kept ones read here, the others run ``workers`` at once; a failed
    run cancels the runs not started."""
    rows: dict[str, dict] = {}
    for job in jobs:
        kept = kept_row(job, runs, code)
        if kept is not None:
            rows[job.key] = kept
            log(f"  {job.key}: object {kept['object']:.3f} view {kept['view']:.3f}, {kept['steps']} steps, kept")
    todo = [j for j in jobs if j.key not in rows]
    pool = ProcessPoolExecutor(max_workers=workers) if workers > 1 and len(todo) > 1 else None
    results = (run_job(j, runs, code) for j in todo) if pool is None else \
        pool.map(run_job, todo, [runs] * len(todo), [code] * len(todo))
    try:
        for job, row in zip(todo, results):
            rows[job.key] = row
            log(f"  {job.key}: object {row['object']:.3f} view {row['view']:.3f}, {row['steps']} steps, "
                f"{row['wall_s']:.0f} s")
    except BaseException:
        if pool is not None:
            pool.shutdown(wait=False, cancel_futures=True)
            pool = None
        raise
    finally:
        if pool is not None:
            pool.shutdown()
    return [rows[j.key] for j in jobs]


def paper_tables(out: str | Path, *, scenes: list[str] | None = None, parts: list[str] | None = None,
                 jobs: int = 2, seed: int = 0, budget: int = 6000, hooks: tuple[str, ...] | None = None,
                 diff_changes: int = 6, diff_runs: int = 1, reproduction_fraction: float = 1 / 3,
                 diff_recheck: bool = True, log: Callable[[str], None] = print) -> PaperResult:
    """Regenerate the paper's tables into ``out`` (see the module's doc). ``scenes``: built-in
    scenes (default the six); ``parts``: of :data:`PARTS` (default all); ``budget``: the step
    budget of every exploration (the paper's 6,000; another is recorded and named in the tables);
    ``diff_recheck``: the DiffEKBs table's findings re-checked in both versions (:mod:`exploreai.diff.recheck`)."""
    from ..brain import HOOKS
    from ..errors import ExploreAIError
    from ..world.loader import builtin_scenes
    from . import paper_tables as tables

    scenes = list(SCENES if scenes is None else scenes)
    parts = list(PARTS if parts is None else parts)
    hooks = HOOKS if hooks is None else tuple(hooks)
    for field, given, known in (("scenes", scenes, builtin_scenes()), ("parts", parts, PARTS), ("hooks", hooks, HOOKS)):
        if not given:
            raise ExploreAIError(f"paper-tables --{field}: none given; give one or more of {', '.join(known)}")
        bad = [g for g in given if g not in known]
        if bad:
            raise ExploreAIError(f"paper-tables --{field}: {bad[0]!r} is not one of {', '.join(known)}")
        twice = [g for i, g in enumerate(given) if g in given[:i]]
        if twice:
            raise ExploreAIError(f"paper-tables --{field}: {twice[0]!r} is given twice")
    for field, value in (("budget", budget), ("jobs", jobs), ("diff-changes", diff_changes), ("diff-runs", diff_runs)):
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise ExploreAIError(f"paper-tables --{field}: must be a whole number, at least 1 (got {value!r})")
    if not 0 < reproduction_fraction <= 1:
        raise ExploreAIError(f"paper-tables reproduction_fraction: must be in (0, 1] (got {reproduction_fraction!r})")
    out = Path(out)
    runs = out / "runs"
    runs.mkdir(parents=True, exist_ok=True)
    for stale in ("tables.md", "meta.json", "rows.json", *(f"{n}.csv" for n in TABLES)):  # an earlier invocation's
        (out / stale).unlink(missing_ok=True)
    commit, tree = code_commit(), code_tree()
    started = time.strftime("%Y-%m-%dT%H:%M:%S%z")
    t0 = time.perf_counter()
    timing: dict[str, float] = {}

    first = plan_explorations(scenes, parts, budget=budget, seed=seed, hooks=hooks)
    log(f"{len(first)} explorations (complete, target, ablations), {jobs} at once")
    rows = _run_all(first, runs, tree, jobs, log)
    timing["explorations_s"] = round(time.perf_counter() - t0, 1)
    complete = {r["scene"]: r for r in rows if r["part"] == "rq1" and r["task"] == "complete"}
    # the full row of RQ2 is the complete run (and the first query's target run)
    rows += [{**r, "part": "rq2"} for r in rows if r["part"] == "rq1" and (r["task"] == "complete" or
                                                                           r["key"].endswith("-target0"))]
    found = []
    if "rq1" in parts:
        found.append(tables.rq1_table(rows, scenes))
    if "rq2" in parts:
        detail = "cabin" if "cabin" in scenes else scenes[0]
        found += [tables.rq2_detail_table(rows, detail), tables.rq2_aggregate_table(rows, scenes)]
    if "rq3" in parts:
        t1 = time.perf_counter()
        second = plan_reproductions(complete, out, fraction=reproduction_fraction, seed=seed)
        log(f"{len(second)} reproduction runs (cold and with the EKB), {jobs} at once")
        rows += _run_all(second, runs, tree, jobs, log)
        found.append(tables.rq3_table(rows, reproduction_fraction))
        timing["reproduction_s"] = round(time.perf_counter() - t1, 1)
    diff_meta = {}
    if "diff" in parts:
        from .diffeval import evaluate_diff, merged_score

        t1 = time.perf_counter()
        given = {s: r["folder"] for s, r in complete.items()} if seed == 0 else {}  # its baselines are seed 0's
        results = evaluate_diff(scenes, diff_changes, seed, out / "diff", runs=diff_runs, jobs=jobs, cycles=30,
                                budget=budget, base_runs=given, code=tree, recheck=diff_recheck,
                                log=lambda m: log(f"  {m}"))
        merged = merged_score(results)
        found.append(tables.diff_table(merged.table(), sum(len(r.unchanged_flags) for r in results),
                                       len(merged.benign_flags)))
        diff_meta = {"changes_asked_per_scene": diff_changes, "runs_per_version": diff_runs, "recheck": diff_recheck,
                     "injection_seeds": {s: seed + i for i, s in enumerate(scenes)},
                     "run_seeds": {"baseline": list(range(diff_runs)), "candidate": list(range(diff_runs)),
                                   "unchanged re-run": list(range(diff_runs, 2 * diff_runs)),
                                   "jittered": "every seed above 0 (0.5 m, 30 degrees)"},
                     "explorations": 3 * diff_runs * len(scenes) - (len(given) if given else 0),
                     "changes": {r.scene: len(r.truth.get("changes", ())) for r in results},
                     "reports": {r.scene: r.report_path for r in results}}
        timing["diff_s"] = round(time.perf_counter() - t1, 1)
    found = [replace(t, notes=t.notes + (f"The rules brain, the shipped YOLO detector, one run per cell, seed "
                                          f"{seed} (the paper: GPT-5.4, five repetitions).",)) for t in found]
    if budget != 6000:
        found = [replace(t, notes=t.notes + (f"Step budget {budget}, not the paper's 6,000: not the paper's "
                                              f"protocol.",)) for t in found]
    timing["wall_s"] = round(time.perf_counter() - t0, 1)
    meta = {"command": "exploreai paper-tables", "started": started, "machine": machine(), "commit": commit, "code_tree": tree,
            "seed": seed, "scenes": scenes, "parts": parts, "hooks": list(hooks),
            "config": {"step_budget": budget, "max_scan_cycles": 30, "resolution": [640, 360], "depth": True,
                       "detector": "yolo (shipped weights)", "brain": "rules", "scorer": "audited",
                       "reproduction_budget_fraction": reproduction_fraction, "workers": jobs},
            "diff": diff_meta, "timing": timing, "runs": len({r["key"] for r in rows}),
            "runs_kept_from_earlier": len({r["key"] for r in rows if r.get("reused")}),
            "runs_note": "runs: this invocation's own (complete, target, ablation, reproduction); the DiffEKBs "
                         "explorations are counted under diff. rows.json lists each complete run and first-query "
                         "target run twice, as rq1 and as rq2's full row.",
            "seeds": {"runs": seed, "reproduction_injection": 0},
            "missing": [{"table": t, "why": w} for t, w in MISSING]}
    _write(out, found, meta, rows)
    return PaperResult(out, tuple(found), MISSING, meta)


def _write(out: Path, found: list, meta: dict, rows: list[dict]) -> None:
    from . import paper_tables as tables

    lines = ["# The paper's tables, regenerated on the embedded world", "",
             f"`exploreai paper-tables`, commit {meta['commit']}, seed {meta['seed']}, {meta['started']}; "
             f"{meta['machine']}; {meta['config']['workers']} runs at once; "
             f"wall time {meta['timing']['wall_s'] / 60:.1f} min ({meta['runs']} runs, "
             f"{meta['runs_kept_from_earlier']} kept from an earlier invocation).", ""]
    for t in found:
        lines.append(tables.markdown(t))
        (out / f"{t.name}.csv").write_text(tables.csv_text(t))
    lines += ["### Missing", "", "What the paper reports that is not measured here:", ""]
    lines += [f"- **{t}**: {w}" for t, w in MISSING]
    (out / "tables.md").write_text("\n".join(lines) + "\n")
    (out / "meta.json").write_text(json.dumps(meta, indent=2) + "\n")
    (out / "rows.json").write_text(json.dumps(rows, indent=1, default=str) + "\n")
