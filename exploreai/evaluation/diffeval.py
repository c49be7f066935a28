"""``exploreai evaluate-diff``: inject changes, explore, diff, and score the diff against the truth.

Per scene: ``runs`` baseline runs of the scene as written, one injected version with
``per_scene`` changes (``exploreai inject``) explored ``runs`` times, and the unchanged scene
explored ``runs`` more times from other seeds. The first run of a version starts from its spawn,
the others from jittered spawns (0.5 m, 30°), each from its own seed. The candidate's diff is
confirmed over every baseline-candidate pair (:mod:`exploreai.diff.confirm`), its findings
re-checked in both versions (:mod:`exploreai.diff.recheck`), and scored against the injection's
ground truth (:mod:`.diffscore`); the unchanged runs' diff, re-checked alike, must flag nothing.
"""

from __future__ import annotations

import json
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path

__all__ = ["JITTER_M", "JITTER_DEG", "SceneResult", "evaluate_diff", "format_table", "merged_score"]

from .jitter import JITTER_DEG, JITTER_M, SPAWN_JITTER


@dataclass(frozen=True)
class SceneResult:
    scene: str
    version: str
    truth: dict
    score: object  # DiffScore
    unchanged_flags: tuple[tuple[str, str, str], ...]
    report_path: str
    runs_s: float


def _explore(job: dict) -> dict:
    """One exploration (a process of its own)."""
    from ..app import make
    from ..runner import explore, make_detector

    t0 = time.perf_counter()
    jitter = SPAWN_JITTER if job["jitter"] else {}
    world = make(f"world:{job['scene']}", width=640, height=360, depth=True, **jitter)
    try:
        explore(world, out=job["out"], detector=make_detector("yolo", world), video=False, replace=True,
                seed=job["seed"], max_scan_cycles=job.get("cycles") or None, step_budget=job.get("budget", 6000))
    finally:
        world.close()
    if job.get("code"):
        (Path(job["out"]) / "made-by.json").write_text(json.dumps(_made_by(job)) + "\n")
    return {"out": job["out"], "wall_s": time.perf_counter() - t0}


def _finished(job: dict) -> bool:
    """A run folder whose run closed (its summary written) on the build this job explores (an
    injection with other changes is another build), so it can be reused."""
    from ..ekb import load
    from ..world.loader import load_spec
    from ..world.spec import scene_sha256

    try:
        if job.get("code") and not job.get("given"):
            if json.loads((Path(job["out"]) / "made-by.json").read_text()) != _made_by(job):
                return False
        run = load(job["out"]).run
        return "wallSeconds" in run and run.get("buildSha256") == scene_sha256(load_spec(job["scene"]))
    except Exception:
        return False


def _made_by(job: dict) -> dict:
    """What a run was made by and with: another code, budget, cap or seed is another run."""
    return {k: job.get(k) for k in ("code", "scene", "seed", "jitter", "cycles", "budget")}


def _jobs(scene: str, spec: str, out: Path, runs: int, cycles: int | None, budget: int,
          base_run: str | None = None, code: str = "") -> list[dict]:
    """The explorations of one scene; ``base_run``: a finished run folder to be the first baseline;
    ``code``: what the runs are made by (a run left by other code is not reused; "" reuses any)."""
    jobs = []
    for role, app, first in (("base", scene, 0), ("cand", spec, 0), ("same", scene, runs)):
        for k in range(runs):
            seed = first + k
            given = (role, k) == ("base", 0) and bool(base_run)
            folder = base_run if given else str(out / "runs" / f"{Path(scene).stem}-{role}-s{seed}")
            jobs.append({"scene": app, "role": role, "given": given, "seed": seed, "jitter": seed > 0,
                         "out": folder, "cycles": cycles, "budget": budget, "code": code})
    return jobs


def _fit(scene: str, seed: int, count: int, kinds):
    """The injection of ``count`` changes, or of as many as the scene has room for (2 m apart)."""
    from ..errors import ExploreAIError
    from .inject import inject

    for n in range(count, 0, -1):
        try:
            return inject(scene, seed=seed, count=n, **({"kinds": kinds} if kinds else {}))
        except ExploreAIError:
            if n == 1:
                raise
    raise AssertionError("unreachable")


def evaluate_diff(scenes: list[str], per_scene: int, seed: int, out: str | Path, runs: int = 1, jobs: int = 2,
                  kinds: tuple[str, ...] | None = None, log=print, cycles: int | None = None, budget: int = 6000,
                  base_runs: dict[str, str] | None = None, code: str = "", recheck: bool = True) -> list[SceneResult]:
    """``recheck``: each diff's findings re-checked in both versions (:mod:`exploreai.diff.recheck`,
    from jittered starts, seeds 100 + 10 × the scene's index on), the unchanged runs' diff too;
    ``cycles``: the explorations' cap on scan cycles (None: none); ``base_runs``: scene →
    a finished run folder of the scene as written, explored from its own spawn with seed 0 and
    the same ``cycles`` and ``budget`` (it is then the first baseline, not run again); ``code``:
    what the runs are made by (an earlier evaluation's run is reused only when made by the same;
    "": any)."""
    from ..diff import diff
    from ..diff.html import write_html
    from ..diff.traces import read_run
    from ..ekb import load
    from .diffscore import score_diff
    from ..world.loader import load_spec
    from .inject import write_injection

    out = Path(out)
    (out / "specs").mkdir(parents=True, exist_ok=True)
    plan = {}
    for i, scene in enumerate(scenes):
        spec_path = out / "specs" / f"{scene}-injected.yaml"
        injection = _fit(scene, seed + i, per_scene, kinds)
        log(f"{scene}: {len(injection.changes)} changes injected (at most {per_scene} asked)")
        write_injection(injection, spec_path)
        truth = json.loads(spec_path.with_suffix(".truth.json").read_text())
        plan[scene] = (str(spec_path), truth, _jobs(scene, str(spec_path), out, runs, cycles, budget,
                                                    (base_runs or {}).get(scene), code))
    todo = [j for _, _, js in plan.values() for j in js]
    todo.sort(key=lambda j: j["scene"] != "bar" and "bar" not in j["scene"])  # the longest runs first
    log(f"{len(todo)} explorations ({len(scenes)} scenes x {runs} runs x base / injected / unchanged), {jobs} at once")
    walls: dict[str, float] = {}
    for j in [j for j in todo if _finished(j)]:  # an earlier evaluation's runs are reused
        walls[j["out"]] = 0.0
        log(f"  {Path(j['out']).name}: reused")
    unfinished = [j["out"] for j in todo if j.get("given") and j["out"] not in walls]
    if unfinished:
        from ..errors import ExploreAIError

        raise ExploreAIError(f"base_runs: {unfinished[0]} is no finished run of its scene as written")
    todo = [j for j in todo if j["out"] not in walls]
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        for done in pool.map(_explore, todo):
            walls[done["out"]] = done["wall_s"]
            log(f"  {Path(done['out']).name}: {done['wall_s']:.0f} s")
    diffs = {}
    for scene, (spec, truth, js) in plan.items():
        folders = {role: [Path(j["out"]) for j in js if j["role"] == role] for role in ("base", "cand", "same")}
        diffs[scene] = (diff(folders["base"][0], folders["cand"][0], base_reruns=folders["base"][1:],
                             cand_reruns=folders["cand"][1:]),
                        diff(folders["base"][0], folders["same"][0], base_reruns=folders["base"][1:],
                             cand_reruns=folders["same"][1:]))
    if recheck:
        diffs = _recheck_all(diffs, plan, out, jobs, log, walls)
    results = []
    for scene, (spec, truth, js) in plan.items():
        folders = {role: [Path(j["out"]) for j in js if j["role"] == role] for role in ("base", "cand", "same")}
        report, same = diffs[scene]
        html = write_html(report, out / "reports" / scene)
        base_runs = [read_run(load(f)) for f in folders["base"]]
        results.append(SceneResult(scene, truth.get("version", ""), truth,
                                   score_diff(report, truth, base_runs, load_spec(scene)),
                                   tuple((f.category, f.object_category, f.evidence) for f in same.regressions),
                                   str(html), sum(walls[j["out"]] for j in js)))
    return results


def _recheck_all(diffs: dict, plan: dict, out: Path, jobs: int, log, walls: dict) -> dict:
    """Every scene's two diffs re-checked, ``jobs`` re-check runs at a time; ``walls["rechecks"]``:
    their wall seconds."""
    from ..diff.recheck import finish, jobs_for
    from ..rechecking import run_job

    todo, pending = [], {}
    for i, (scene, (report, same)) in enumerate(diffs.items()):
        spec = plan[scene][0]
        for k, (name, rep, cand_app) in enumerate((("injected", report, spec), ("unchanged", same, scene))):
            checks, js = jobs_for(rep, scene, cand_app, out / "rechecks" / scene / name,
                                  seed=100 + 10 * i + 4 * k, spawn=SPAWN_JITTER)
            pending[(scene, name)] = (rep, checks, js)
            todo += [job for _, job in js]
    log(f"{len(todo)} re-check runs ({sum(j.budget for j in todo)} steps at most), {jobs} at once")
    t0 = time.perf_counter()
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        for done in pool.map(run_job, todo):
            log(f"  {Path(done['out']).parent.parent.name}/{Path(done['out']).parent.name}/"
                f"{Path(done['out']).name}: {done['steps']} steps")
    walls["rechecks"] = time.perf_counter() - t0
    judged = {key: finish(rep, checks, js) for key, (rep, checks, js) in pending.items()}
    return {scene: (judged[(scene, "injected")], judged[(scene, "unchanged")]) for scene in diffs}


def merged_score(results: list[SceneResult]):
    """One :class:`~.diffscore.DiffScore` summed over the scenes' results."""
    from .diffscore import DiffScore

    return DiffScore(tuple(o for r in results for o in r.score.outcomes),
                     tuple(f for r in results for f in r.score.false_positives),
                     tuple(f for r in results for f in r.score.benign_flags),
                     sum(r.score.barriers_seen for r in results))


def format_table(results: list[SceneResult]) -> str:
    """The paper's Table (regression detection by category), summed over the scenes."""
    merged = merged_score(results)
    lines = ["| Regression category | Injected | TP | FP | FN | P / R | FN flagged as another category | unobservable |",
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for row in merged.table():
        lines.append(f"| {row['category']} | {row['injected']} | {row['tp']} | {row['fp']} | {row['fn']} | "
                     f"{row['precision']:.3f} / {row['recall']:.3f} | {row['flagged_otherwise']} | {row['unobservable']} |")
    lines.append("")
    lines.append(f"benign changes flagged: {len(merged.benign_flags)}; "
                 f"unchanged-version flags: {sum(len(r.unchanged_flags) for r in results)}; "
                 f"added barriers flagged where a change put them (true, not targets): {merged.barriers_seen}")
    return "\n".join(lines)
