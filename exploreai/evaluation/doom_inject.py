"""Injected changes to a Doom map, with their ground truth: ``exploreai inject doom:freedoom2/MAP01``.

The changes are drawn among the map's frozen manifest targets (the things a tester can reach and
see), round-robin over the kinds asked for, each at least :data:`SEPARATION_M` from the others
(where they stood and where they stand):

- ``remove``: the thing is taken out: a ``missing`` regression where it stood;
- ``move``: the thing is moved 1.5-3 m within its own sector (the same floor, so it stays in the
  region the tester can walk), to a spot clear of the walls and :data:`CLEAR_OF_THINGS_M` from
  every other thing a tester documents (where a like thing stood, a move would not show):
  ``moved``, from and to;
- ``swap``: the thing becomes one of another category (a stimpack a box of shells):
  ``wrong_object`` (``swap_kind: category``).

The version is written as ``doom:<ref>@<version>`` (:func:`exploreai.doom.edit.write_version`)
and checked through the oracle: the removed thing is gone, the moved one stands where it was
sent, the swapped one is of its new class. The ground truth is the world's format
(``docs/regressions.md``), so ``exploreai diff`` reports are scored by the same
:func:`~exploreai.evaluation.diffscore.score_diff`.
"""

from __future__ import annotations

import json
import math
import random
from dataclasses import dataclass
from pathlib import Path

from ..errors import InjectionError
from .inject import INJECTION_FORMAT
from .inject_check import Expected

__all__ = ["DOOM_KINDS", "SEPARATION_M", "SWAP_TO", "DoomInjection", "inject_doom", "write_doom_injection"]

DOOM_KINDS = ("move", "swap", "remove")
SEPARATION_M = 2.0
MOVE_M = (1.5, 3.0)
CLEAR_OF_THINGS_M = 1.5  # twice the manifests' 0.75 m tolerance
#: what a swapped thing becomes: a class of another category (editor numbers in doom.edit.DOOMEDNUM)
SWAP_TO = {"health": "ShellBox", "armour": "Medikit", "ammunition": "GreenArmor", "weapon": "Medikit",
           "powerup": "ClipBox", "key": "Medikit", "barrel": "Column", "light": "ExplosiveBarrel",
           "column": "ExplosiveBarrel", "tree": "ExplosiveBarrel"}
_SWAP_CATEGORY = {"ShellBox": "ammunition", "Medikit": "health", "GreenArmor": "armour", "ClipBox": "ammunition",
                  "Column": "column", "ExplosiveBarrel": "barrel"}


@dataclass(frozen=True)
class DoomInjection:
    ref: str  # freedoom2/MAP01
    version: str
    seed: int
    kinds: tuple[str, ...]
    tolerance_m: float
    changes: tuple[dict, ...]  # the truth's change entries

    @property
    def app_id(self) -> str:
        return f"doom:{self.ref}@{self.version}"

    def truth(self) -> dict:
        return {"format": INJECTION_FORMAT, "base": f"doom:{self.ref}", "scene": self.ref, "version": self.version,
                "seed": self.seed, "kinds": list(self.kinds), "tolerance_m": self.tolerance_m,
                "changes": list(self.changes)}


def _strip(ref: str) -> str:
    return ref[len("doom:"):] if ref.startswith("doom:") else ref


def inject_doom(ref: str, seed: int = 0, count: int = 3, kinds=DOOM_KINDS, version: str | None = None) -> DoomInjection:
    """Draw ``count`` changes of ``kinds`` among ``ref``'s manifest targets. Writes nothing."""
    from ..doom.app import UNITS_PER_M
    from ..oracle.doom import TARGET_CATEGORIES
    from ..training.doom_dataset import DoomFrames
    from .manifest import load_manifest, manifest_path

    ref = _strip(ref)
    if "@" in ref:
        raise InjectionError("scene", "changes are drawn into a base map, not a changed version", ref)
    if isinstance(count, bool) or not isinstance(count, int) or count < 1:
        raise InjectionError("count", "must be a whole number of changes, at least 1", count)
    order = tuple(k for k in DOOM_KINDS if k in kinds)
    unknown = [k for k in kinds if k not in DOOM_KINDS]
    if unknown or not order:
        raise InjectionError("kinds", f"a Doom map takes {', '.join(DOOM_KINDS)}", ",".join(kinds))
    path = manifest_path(ref)
    if not path.is_file():
        raise InjectionError("scene", f"no frozen manifest at {path} (draft one with `exploreai manifest draft`)", ref)
    manifest = load_manifest(path)
    targets = sorted(manifest.targets, key=lambda t: t.id)
    frames = DoomFrames(ref, 160, 90)  # the map's sectors, to keep a moved thing on its own floor
    try:
        geometry = frames.geometry
        others = [(x / UNITS_PER_M, y / UNITS_PER_M) for c, x, y in frames.things if c in TARGET_CATEGORIES]
    finally:
        frames.close()
    rng = random.Random(f"doom-inject:{ref}:{seed}")
    taken: list[tuple[float, float]] = []
    changes: list[dict] = []
    pool = list(targets)
    rng.shuffle(pool)
    turn = 0
    while len(changes) < count:
        kind = order[turn % len(order)]
        turn += 1
        made = None
        for t in list(pool):
            x, _, z = t.position
            if any(math.dist((x, z), p) < SEPARATION_M for p in taken):
                continue
            if kind == "move":
                to = _move_spot(geometry, rng, x, z, UNITS_PER_M, taken, others)
                if to is None:
                    continue
                made = (t, {"move": t.id, "by": [round(to[0] - x, 3), round(to[1] - z, 3)]},
                        Expected("moved", t.id, t.category, tuple(t.position), (to[0], t.position[1], to[1])), [to])
            elif kind == "swap":
                new = SWAP_TO[t.category]
                made = (t, {"swap": t.id, "to": new}, Expected("wrong_object", t.id, t.category, tuple(t.position),
                                                             swap_kind="category"), [])
                made[1]["to_category"] = _SWAP_CATEGORY[new]
            else:
                made = (t, {"remove": t.id}, Expected("missing", t.id, t.category, tuple(t.position)), [])
            break
        if made is None:
            if turn > count * len(order) + len(order):
                raise InjectionError("count", f"{ref} has room for {len(changes)} such changes among its "
                                              f"{len(targets)} targets, kept {SEPARATION_M:g} m apart", count)
            continue
        t, entry, expected, extra = made
        pool.remove(t)
        taken += [(t.position[0], t.position[2]), *extra]
        changes.append({"index": len(changes), "kind": kind, "benign": False,
                        "detail": {"object": t.id, "asset": t.asset}, "expected": [expected.to_dict()],
                        "changes": [entry]})
    return DoomInjection(ref, version or f"inject-{seed}", seed, order, manifest.tolerance_m, tuple(changes))


def _move_spot(geometry, rng: random.Random, x: float, z: float, upm: float, taken,
               others) -> tuple[float, float] | None:
    """A spot 1.5-3 m from ``(x, z)`` in the same sector, clear of its walls, away from other changes
    and from the map's other things."""
    home = geometry.sector_at(x * upm, z * upm)
    for _ in range(200):
        d, a = rng.uniform(*MOVE_M), rng.uniform(0, 2 * math.pi)
        nx, nz = x + d * math.cos(a), z + d * math.sin(a)
        if home >= 0 and geometry.sector_at(nx * upm, nz * upm) == home and geometry.standable(nx * upm, nz * upm) \
                and not any(math.dist((nx, nz), p) < SEPARATION_M for p in taken) \
                and not any(math.dist((nx, nz), p) < CLEAR_OF_THINGS_M for p in others if math.dist(p, (x, z)) > 0.05):
            return (round(nx, 3), round(nz, 3))
    return None


def write_doom_injection(injection: DoomInjection, out: str | Path) -> tuple[str, Path]:
    """Write the version (the PWAD, in the versions folder) and its ground truth at ``out``
    (a ``.truth.json``), checked through the oracle; returns the version's app id and the truth's path."""
    from ..doom.edit import write_version
    from ..oracle.doom import DoomOracle

    out = Path(out)
    if not out.name.endswith(".truth.json"):
        raise InjectionError("out", "a Doom map's injection writes its ground truth: name a .truth.json", str(out))
    if out.exists():
        try:
            fmt = json.loads(out.read_text()).get("format")
        except (ValueError, AttributeError, UnicodeDecodeError, OSError):
            fmt = None
        if fmt != INJECTION_FORMAT:
            raise InjectionError("out", "exists and is not injection ground truth (not overwriting it)", str(out))
        if fmt == INJECTION_FORMAT and json.loads(out.read_text()).get("version") != injection.version:
            raise InjectionError("out", "holds the ground truth of another version (not overwriting it)", str(out))
    from ..doom.app import parse_ref
    from ..doom.versions import versions_dir

    base_ref = parse_ref(injection.ref)
    wad = versions_dir() / Path(base_ref.wad).stem / f"{base_ref.map}@{injection.version}.wad"
    if wad.exists() and not out.exists():
        raise InjectionError("version", f"{wad} exists (written by hand or by another injection): name another "
                                        f"version, or remove it", injection.version)
    base = DoomOracle(injection.ref, 160, 90)
    try:
        things = {o.id: (o.position[0], o.position[2]) for o in base.objects()}
    finally:
        base.close()
    entries = [e for c in injection.changes for e in c["changes"]]
    written = write_version(injection.ref, injection.version, things=things,
                            remove=[e["remove"] for e in entries if "remove" in e],
                            move={e["move"]: tuple(e["by"]) for e in entries if "move" in e},
                            swap={e["swap"]: e["to"] for e in entries if "swap" in e})
    try:
        _check(injection, things)
    except InjectionError:
        written.unlink(missing_ok=True)  # no version without its ground truth
        raise
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(injection.truth(), indent=2) + "\n")
    return injection.app_id, out


def _check(injection: DoomInjection, things: dict) -> None:
    """The version's things, through its oracle: each change did what its truth says."""
    from ..oracle.doom import DoomOracle

    oracle = DoomOracle(f"{injection.ref}@{injection.version}", 160, 90)
    try:
        now = oracle.objects()
    finally:
        oracle.close()
    at = [((o.position[0], o.position[2]), o.variant) for o in now]
    for change in injection.changes:
        e = change["changes"][0]
        tid = change["detail"]["object"]
        asset = change["detail"]["asset"]
        x, z = things[tid]
        here = [a for p, a in at if math.dist(p, (x, z)) < 0.05]
        if "remove" in e or "move" in e:
            ok = asset not in here
            if "move" in e:
                to = (x + e["by"][0], z + e["by"][1])
                ok = ok and any(a == asset and math.dist(p, to) < 0.1 for p, a in at)
        else:
            ok = e["to"] in here and asset not in here
        if not ok:
            raise InjectionError("changes", f"change {change['index']} ({change['kind']} {tid}) is not what the "
                                            f"written map holds", e)
