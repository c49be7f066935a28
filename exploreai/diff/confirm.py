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


def _same(f: Finding, g: Finding, tolerance_m: float) -> bool:
    if f.category != g.category or f.object_category != g.object_category:
        return False
    a, b = _where(f), _where(g)
    if a is None or b is None or math.hypot(a[0] - b[0], a[2] - b[2]) > tolerance_m:
        return False
    return f.category != "lost_view" or bool(set(f.sides) & set(g.sides))


def confirm(reports: list):
    """``reports``: :class:`~exploreai.diff.report.DiffReport` of every baseline-candidate run pair."""
    # the first report, its regressions kept only where every other report has them too
    first, others = reports[0], reports[1:]
    if not others:
        return first
    tol = first.policy.move_m
    findings = []
    for f in first.findings:
        if not f.flagged:
            findings.append(f)
            continue
        matches = [next((g for g in r.regressions if _same(f, g, tol)), None) for r in others]
        held = sum(m is not None for m in matches) + 1
        if held == len(reports):
            sides = set(f.sides)
            for m in matches:
                sides &= set(m.sides) if f.category == "lost_view" else sides
            findings.append(replace(f, sides=tuple(s for s in f.sides if s in sides),
                                    evidence=f"{f.evidence} [in all {len(reports)} run pairs]"))
        else:
            findings.append(replace(f, category="unconfirmed", flagged=False,
                                    evidence=f"{f.category} in {held} of {len(reports)} run pairs, not confirmed: "
                                             f"{f.evidence}"))
    return replace(first, findings=tuple(findings), pairs=len(reports))
