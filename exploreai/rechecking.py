"""Re-checking a diff's findings in the two versions' apps: the runs :mod:`exploreai.diff.recheck` plans.

``recheck(report, base_app, cand_app, out)`` reproduces the objects a diff's findings concern in
both apps (:func:`exploreai.reproduction.reproduce` with a plan of just those objects) and returns
the report judged from what those runs saw. ``run_job`` is one such run (a process of its own in
``exploreai evaluate-diff``).
"""

from __future__ import annotations

import json
from pathlib import Path

from .diff.recheck import RecheckJob, finish, jobs_for
from .diff.report import DiffReport

__all__ = ["recheck", "run_job"]


def run_job(job: RecheckJob) -> dict:
    """Run one re-check (a process of its own, where run in parallel); writes the run folder and,
    in it, ``recheck.json`` (each known object's outcome); returns the folder and its steps."""
    from .reproduction import reproduce

    result = reproduce(job.plan.folder, job.app, out=job.out, budget=job.budget, seed=job.seed, video=False,
                       replace=True, spawn=dict(job.spawn) or None, plan=job.plan)
    (Path(job.out) / "recheck.json").write_text(json.dumps({"outcomes": result.outcomes,
                                                            "steps": result.run.steps}) + "\n")
    return {"out": job.out, "steps": result.run.steps}


def recheck(report: DiffReport, base_app: str, cand_app: str, out: str | Path, *, seed: int = 0,
            spawn: dict | None = None, log=None) -> DiffReport:
    """Re-check ``report``'s findings in the baseline's app ``base_app`` and the candidate's
    ``cand_app`` (app ids, built-in scenes or versions, spec files), writing the re-check runs under
    ``out``; returns the judged report (see the module docstring)."""
    checks, jobs = jobs_for(report, base_app, cand_app, out, seed, spawn)
    for _, job in jobs:
        done = run_job(job)
        if log is not None:
            log(f"  re-check {Path(job.out).name}: {len(job.plan.known)} objects, {done['steps']} steps")
    return finish(report, checks, jobs)
