"""Telling a regression from exploration noise: confirm each finding over re-runs.

One exploration is one sample: a path can fail by chance, a side go uncaptured, a detector
hallucinate an object that a second look does not find. A regression is confirmed when the
diff of every baseline run against every candidate run reports it (same category, the same
place within the tolerance, a lost side lost in each); what only some pairs report is kept as
an ``unconfirmed`` note with the count. With one run of each version this is the plain diff.
"""

from __future__ import annotations

import math
from dataclasses import replace

from .classify import Finding

__all__ = ["confirm"]


def _where(f: Finding) -> tuple[float, float, float] | None:
    return f.cand_position if f.category == "added" else f.base_position


#: categories that name one fate of an object in different words: gone from where it was looked
#: for, or gone from a place the run could not reach, is one change seen from two runs
_FAMILY = {"missing": "absent", "unreachable": "absent"}


def _same(f: Finding, g: Finding, tolerance_m: float) -> bool:
    if _FAMILY.get(f.category, f.category) != _FAMILY.get(g.category, g.category) \
            or f.object_category != g.object_category:
        return False
    a, b = _where(f), _where(g)
    if a is None or b is None or math.hypot(a[0] - b[0], a[2] - b[2]) > tolerance_m:
        return False
    return f.category != "lost_view" or bool(set(f.sides) & set(g.sides))


def confirm(reports: list):
    """``reports``: :class:`~exploreai.diff.report.DiffReport` of every baseline-candidate run pair,
    the first one's runs first. Each regression of the first report is confirmed when every other
    report has a matching one (each matches once); a lost view keeps the sides lost in all.
    Regressions only later pairs show become ``unconfirmed`` notes too."""
    first, others = reports[0], reports[1:]
    if not others:
        return first
    n, policy = len(reports), first.policy
    pools = [list(r.regressions) for r in others]
    findings = []
    for f in first.findings:
        if not f.flagged:
            findings.append(f)
            continue
        tol = policy.move_tolerance(f.object_category)
        matches = []
        for pool in pools:
            m = next((g for g in pool if _same(f, g, tol)), None)
            if m is not None:
                pool.remove(m)
            matches.append(m)
        held = 1 + sum(m is not None for m in matches)
        sides = set(f.sides)
        for m in matches:
            if m is not None and f.category == "lost_view":
                sides &= set(m.sides)
        if held == n and (f.category != "lost_view" or sides):
            findings.append(replace(f, sides=tuple(s for s in f.sides if s in sides) if f.category == "lost_view"
                                    else f.sides, evidence=f"{f.evidence} [in all {n} run pairs]"))
        else:
            why = "no side lost in every pair" if held == n else f"in {held} of {n} run pairs"
            findings.append(replace(f, category="unconfirmed", flagged=False,
                                    evidence=f"{f.category} {why}, not confirmed: {f.evidence}"))
    noted: list[Finding] = []
    for k, pool in enumerate(pools, start=2):
        for g in pool:
            if any(_same(g, h, policy.move_tolerance(g.category)) for h in noted):
                continue
            noted.append(g)
            r = others[k - 2]
            findings.append(replace(g, category="unconfirmed", flagged=False, baseline="", candidate="",
                                    evidence=f"{g.category} in run pair {k} ({r.base.run_id} vs {r.cand.run_id}) "
                                             f"but not the first, not confirmed: {g.evidence}"))
    return replace(first, findings=tuple(findings), pairs=n)
