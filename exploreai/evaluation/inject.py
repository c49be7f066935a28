"""Injected changes with ground truth: a derived scene version whose regressions are known.

:func:`inject` draws changes of the kinds asked for (round-robin, so each kind appears once the
count allows), measures what each really does (:mod:`~exploreai.evaluation.inject_check`: objects
removed, added, swapped, moved; targets cut off from the spawn; sides lost per ``draft_manifest``)
and keeps it only when that is what its kind promises and it stays clear of the others.
:func:`write_injection` writes the version (``docs/scene-format.md``) and its ground truth beside it
(``docs/regressions.md``). Same arguments, same seed: byte-identical files.

>>> injection = inject("living-room", seed=0, count=1, kinds=("remove",))  # doctest: +SKIP
>>> injection.changes[0].expected[0].category  # doctest: +SKIP
'missing'
"""

from __future__ import annotations

import json
import logging
import os
import random
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Iterable

import yaml

from ..errors import InjectionError, SceneSpecError
from ..world.loader import load_spec, scene_ref_path
from ..world.spec import SceneSpec
from .inject_check import BENIGN_SHIFT_M, Context, Expected, Outcome, Proposal, evaluate
from .inject_kinds import DRAWERS
from .inject_scene import build, derived_text
from .manifest import draft_manifest

__all__ = ["INJECTION_FORMAT", "KINDS", "CATEGORIES", "BENIGN_SHIFT_M", "Expected", "InjectedChange", "Injection",
           "inject", "write_injection", "parse_kinds", "truth_path", "check_out"]

INJECTION_FORMAT = "exploreai-injection/1"
#: kinds of change, in the order they are drawn round-robin (those that need the most room first)
KINDS = ("block", "lose-view", "move", "swap", "add", "remove", "benign")
#: the regression categories a change's ``expected`` entries name
CATEGORIES = ("missing", "added", "wrong_object", "moved", "unreachable", "lost_view")
log = logging.getLogger(__name__)

MAX_MEASURED = 12  # candidates measured for one change before its kind counts as full
BLOCK_CHOICES = 3  # blocks measured to keep the one with the fewest side effects


@dataclass(frozen=True)
class InjectedChange:
    """One injected change: its ``changes:`` entries in the spec, what it did, and the regressions
    a tester must flag (none for a benign change, which touched ``object``)."""

    index: int
    kind: str
    changes: tuple[dict, ...]
    detail: dict
    expected: tuple[Expected, ...]
    benign: bool = False
    object: str | None = None

    def to_dict(self) -> dict:
        d = {"index": self.index, "kind": self.kind, "benign": self.benign}
        if self.benign:
            d["object"] = self.object
        d.update(detail=self.detail, expected=[e.to_dict() for e in self.expected], changes=list(self.changes))
        return d


@dataclass(frozen=True)
class Injection:
    """A derived version of ``scene`` and its ground truth. ``base`` is what the spec's ``base:``
    names: the built-in ref, or the base spec file's absolute path (written relative to the output)."""

    scene: str
    base: str
    version: str
    title: str
    seed: int
    kinds: tuple[str, ...]
    tolerance_m: float
    changes: tuple[InjectedChange, ...]

    def base_from(self, folder: str | Path | None = None) -> str:
        """``base`` as a file in ``folder`` names it."""
        if folder is None or not Path(self.base).is_absolute() or not self.base.endswith((".yaml", ".yml")):
            return self.base
        return Path(os.path.relpath(self.base, Path(folder).resolve())).as_posix()

    def spec_text(self, folder: str | Path | None = None) -> str:
        entries = [entry for change in self.changes for entry in change.changes]
        kinds = ", ".join(f"{k} {sum(c.kind == k for c in self.changes)}" for k in self.kinds
                          if any(c.kind == k for c in self.changes))
        notes = [f"{len(self.changes)} changes injected into {self.scene} (seed {self.seed}): {kinds}.",
                 "The regressions each must produce: the .truth.json beside this file (docs/regressions.md)."]
        return derived_text(self.base_from(folder), self.version, entries, self.title, notes)

    def truth(self, folder: str | Path | None = None) -> dict:
        return {"format": INJECTION_FORMAT, "base": self.base_from(folder), "scene": self.scene,
                "version": self.version, "seed": self.seed, "kinds": list(self.kinds),
                "tolerance_m": self.tolerance_m, "changes": [c.to_dict() for c in self.changes]}


def parse_kinds(text: str | Iterable[str]) -> tuple[str, ...]:
    """``"remove,add"`` (or a sequence) as kinds in draw order; an unknown kind is an error."""
    names = [k.strip() for k in (text.split(",") if isinstance(text, str) else text)]
    for name in names:
        if name not in KINDS:
            raise InjectionError("kinds", f"unknown kind; known: {', '.join(KINDS)}", name)
    if not names:
        raise InjectionError("kinds", "name at least one kind", text)
    return tuple(k for k in KINDS if k in names)


def _base_of(spec: SceneSpec) -> str:
    """A built-in version by its ref, anything else by its file's absolute path."""
    try:
        if scene_ref_path(spec.ref).resolve() == Path(spec.source).resolve():
            return spec.ref
    except SceneSpecError:
        pass
    if not Path(spec.source).is_file():
        raise InjectionError("scene", "give a built-in scene or a spec file (a spec in memory has no file to "
                                      "derive from)", spec.source)
    return str(Path(spec.source).resolve())


def _measure(ctx: Context, kind: str, rng: random.Random) -> tuple[Outcome, Proposal] | None:
    """The first candidate that measures up; for a block, the one of the first few that costs its
    neighbours the fewest views (a block's side effects are the largest)."""
    kept: list[tuple[Outcome, Proposal]] = []
    for n, proposal in enumerate(DRAWERS[kind](ctx, rng)):
        if n >= MAX_MEASURED or len(kept) == (BLOCK_CHOICES if kind == "block" else 1):
            break
        outcome = evaluate(ctx, proposal)
        if outcome is not None:
            kept.append((outcome, proposal))
    if not kept:
        log.debug("no %s change fits after %d changes", kind, len(ctx.done))
        return None
    return min(kept, key=lambda k: len(k[0].expected))


def _record(index: int, proposal: Proposal, outcome: Outcome) -> InjectedChange:
    detail = dict(proposal.detail)
    if proposal.kind == "lose-view":
        detail["sides"] = next(list(e.sides) for e in outcome.expected if e.object == proposal.primary)
    if proposal.kind == "block":
        detail["unreachable"] = [e.object for e in outcome.expected if e.category == "unreachable"]
    benign = proposal.kind == "benign"
    return InjectedChange(index, proposal.kind, proposal.changes, detail, outcome.expected, benign,
                          detail.get("object") if benign else None)


def inject(spec: str | Path | SceneSpec, seed: int = 0, count: int = len(KINDS), kinds: Iterable[str] = KINDS, *,
           version: str | None = None, title: str | None = None) -> Injection:
    """Draw ``count`` changes of ``kinds`` (round-robin; at most one block) into a derived version
    of ``spec`` (a built-in ref, a spec file or a spec loaded from one), each measured and kept
    only when its ground truth is exact. Writes nothing."""
    if isinstance(count, bool) or not isinstance(count, int) or count < 1:
        raise InjectionError("count", "must be a whole number of changes, at least 1", count)
    order = parse_kinds(kinds)
    base_spec = spec if isinstance(spec, SceneSpec) else load_spec(spec)
    state = build(_base_of(base_spec), ())
    manifest = draft_manifest(state.spec)
    state.views.update({t.id: t.views for t in manifest.targets})
    ctx = Context(state, {t.id: t for t in manifest.targets}, manifest.tolerance_m)
    made: list[InjectedChange] = []
    full: set[str] = set()
    turn = 0
    while len(made) < count:
        queue = [order[(turn + j) % len(order)] for j in range(len(order))]
        for kind in [k for k in queue if k not in full and not (k == "block" and "block" in ctx.done)]:
            got = _measure(ctx, kind, random.Random(f"{seed}:{len(made)}:{kind}"))
            if got is None:
                full.add(kind)
                continue
            outcome, proposal = got
            made.append(_record(len(made), proposal, outcome))
            ctx = replace(ctx, state=outcome.state, taken=ctx.taken + outcome.points,
                          touched=ctx.touched | outcome.touched, done=ctx.done + (kind,),
                          pocket=ctx.pocket if outcome.pocket is None else outcome.pocket)
            turn = order.index(kind) + 1
            break
        else:
            if set(order) - full == {"block"}:
                raise InjectionError("count", f"a version takes one block, and no other kind asked for fits in "
                                              f"{base_spec.ref}", count)
            raise InjectionError("count", f"{base_spec.ref} has room for {len(made)} such changes, kept apart "
                                          f"by {ctx.separation_m:g} m", count)
    if count >= len(order):
        for kind in order:
            if kind not in ctx.done:
                raise InjectionError("kinds", f"no {kind!r} change fits in {base_spec.ref} beside the others", kind)
    version = version or f"inject-{seed}"
    title = title or f"{base_spec.title or base_spec.ref}, {len(made)} injected changes (seed {seed})"
    return Injection(base_spec.ref, _base_of(base_spec), version, title, seed, order, manifest.tolerance_m,
                     tuple(made))


def truth_path(out_path: str | Path) -> Path:
    """The ground truth beside a spec: same stem, ``.truth.json``."""
    out = Path(out_path)
    return out.with_name(out.stem + ".truth.json")


def check_out(out_path: str | Path, base: str | None = None) -> Path:
    """Refuse an output that would overwrite anything but an earlier injection (or the base itself)."""
    out = Path(out_path)
    if out.suffix not in (".yaml", ".yml"):
        raise InjectionError("out", "must be a .yaml spec file", str(out))
    if base is not None and Path(base).is_absolute() and out.resolve() == Path(base).resolve():
        raise InjectionError("out", "is the base spec itself", str(out))
    if out.is_dir():
        raise InjectionError("out", "is a folder", str(out))
    if out.exists():
        try:
            data = yaml.safe_load(out.read_text())
        except (yaml.YAMLError, UnicodeDecodeError, OSError):
            data = None
        if not (isinstance(data, dict) and "base" in data and "changes" in data):
            raise InjectionError("out", "exists and is not a derived spec (not overwriting it)", str(out))
    truth = truth_path(out)
    if truth.is_dir():
        raise InjectionError("out", f"{truth.name} beside it is a folder", str(out))
    if truth.exists():
        try:
            fmt = json.loads(truth.read_text()).get("format")
        except (ValueError, AttributeError, UnicodeDecodeError, OSError):
            fmt = None
        if fmt != INJECTION_FORMAT:
            raise InjectionError("out", f"{truth.name} beside it exists and is not injection ground truth "
                                        "(not overwriting it)", str(out))
    return out


def write_injection(injection: Injection, out_path: str | Path) -> tuple[Path, Path]:
    """Write the version to ``out_path`` and its ground truth beside it; returns both paths."""
    out = check_out(out_path, injection.base)
    truth = truth_path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(injection.spec_text(out.parent))
    truth.write_text(json.dumps(injection.truth(out.parent), indent=2) + "\n")
    return out, truth
