"""What a reproduction knows: a baseline run folder's EKB read into a :class:`~.reproduce.Plan`.

Each documented object's category, place, width, confirmed sides and the camera stands of its
views; the candidates the run found nothing at; the ways its walks took. Only the baseline's own
records are read (the EKB, through the diff's evidence reader): the black-box side.
"""

from __future__ import annotations

import math
from pathlib import Path

from ..errors import RunFolderError

__all__ = ["plan_from_run", "merge_known", "baseline_steps", "load_run"]

_WALKS = """PREFIX ekb: <urn:exploreai:ekb:>
SELECT ?p ?i ?x ?z ?phase WHERE { ?p a ekb:NavigationPath ; ekb:hasWaypoint ?w .
  ?w ekb:index ?i ; ekb:x ?x ; ekb:z ?z . OPTIONAL { ?w ekb:phase ?phase } }"""

_STEPS = """PREFIX ekb: <urn:exploreai:ekb:>
SELECT (MAX(?s) AS ?m) WHERE { ?x ekb:step ?s }"""


def load_run(run_dir: str | Path):
    from ..ekb import load

    folder = Path(run_dir)
    if not folder.is_dir():
        raise RunFolderError(str(folder), "no such folder (give the baseline run's folder)")
    return load(folder)  # raises RunFolderError for a folder that is no run


def baseline_steps(ekb) -> int:
    """The inputs a run spent: the largest step any of its records carries."""
    rows = list(ekb.graph.query(_STEPS))
    value = rows[0][0] if rows else None
    return int(value.toPython()) if value is not None else 0


def merge_known(known: list) -> list:
    """One known object per object: estimates of one category nearer each other (in 3-D: bottles
    stand one above the other) than :attr:`~.reproduce.Known.same_m` are one object (a chair
    documented as a member of two tables' groups, or once more by itself from a later sweep).
    The best-documented one is kept, with the others' sides and stands added."""
    from dataclasses import replace

    from .reproduce import gap

    order = sorted(known, key=lambda k: (-len(k.sides), k.parent != "", k.trace_id))
    kept: list = []
    for k in order:
        i = next((i for i, o in enumerate(kept) if o.category == k.category
                  and gap(o.position, k.position, k.category) < max(o.same_m, k.same_m)), None)
        if i is None:
            kept.append(k)
            continue
        o = kept[i]
        views, sides = _named_as(k, o)
        kept[i] = replace(o, sides=tuple(sorted(set(o.sides) | set(sides))),
                          stands=tuple(dict.fromkeys(o.stands + k.stands)), views=tuple(dict.fromkeys(o.views + views)))
    return kept


def _named_as(k, o) -> tuple[tuple[tuple[str, float, float], ...], tuple[str, ...]]:
    """``k``'s views and sides named from ``o``'s front: each estimate of an object took its front
    where its own views put it (a table's is arbitrary), so one side can be two estimates' two names."""
    from ..sides import front_of, stands_named_from

    names = stands_named_from(k.views, k.xz, front_of(o.xz, o.views) if o.views else None)
    return tuple((names.get(s, s), x, z) for s, x, z in k.views), tuple(names.get(s, s) for s in k.sides)


def plan_from_run(run_dir: str | Path):
    """What a reproduction of the run in ``run_dir`` knows (see the module docstring). Duplicate
    traces of one object (two estimates of a car, from its end and its side) become one known
    object; a member of a group is known by itself, so a changed group is still checked member by
    member."""
    from ..diff.match import merge_duplicates
    from ..diff.policy import Tolerance
    from ..diff.traces import read_run
    from .reproduce import Known, Plan

    ekb = load_run(run_dir)
    traces, _ = merge_duplicates(list(read_run(ekb).traces), Tolerance())
    known, dead = [], []
    for t in traces:
        if t.documented:
            stands = tuple(dict.fromkeys((round(v.camera[0], 2), round(v.camera[1], 2))
                                         for v in t.views if v.confirmed and v.camera is not None))
            views = tuple(dict.fromkeys((v.angle, round(v.camera[0], 2), round(v.camera[1], 2))
                                        for v in t.views if v.confirmed and v.camera is not None))
            known.append(Known(t.trace_id, t.category, t.position, t.width_m, tuple(sorted(t.confirmed)), stands,
                               t.parent, views))
        elif not t.parent:
            dead.append((t.category, t.position[0], t.position[2]))
    known = merge_known(known)
    walked = []
    paths: dict[str, list[tuple[int, float, float]]] = {}
    for r in ekb.graph.query(_WALKS):
        paths.setdefault(str(r.p), []).append((int(r.i.toPython()), float(r.x.toPython()), float(r.z.toPython())))
    for points in paths.values():
        points.sort()
        walked += [((a[1], a[2]), (b[1], b[2])) for a, b in zip(points, points[1:])
                   if math.dist((a[1], a[2]), (b[1], b[2])) <= 1.5]  # a stride, not a jump across the map
    run = ekb.run
    return Plan(str(run.get("runId", "")), str(Path(run_dir).resolve()), str(run.get("scene", "")),
                str(run.get("sceneVersion", "base")), tuple(known), tuple(dead), tuple(walked))
