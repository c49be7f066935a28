"""Writing a changed version of a Doom map: things removed, moved or swapped, with ``omgifol``."""

from __future__ import annotations

import re
from pathlib import Path

from ..errors import AppError
from .app import UNITS_PER_M, parse_ref
from .versions import versions_dir

__all__ = ["DOOMEDNUM", "write_version"]

#: editor numbers of things a changed version may swap in (Doom's ``mobjinfo`` numbers)
DOOMEDNUM: dict[str, int] = {
    "Stimpack": 2011, "Medikit": 2012, "HealthBonus": 2014, "ArmorBonus": 2015, "GreenArmor": 2018,
    "BlueArmor": 2019, "Clip": 2007, "Shell": 2008, "RocketAmmo": 2010, "ClipBox": 2048, "ShellBox": 2049,
    "Shotgun": 2001, "Chaingun": 2002, "ExplosiveBarrel": 2035, "Column": 2028,
}


_MEDIUM, _MULTIPLAYER = 2, 16  # thing flags: present at skill 3 (ViZDoom's default), only in multiplayer


def write_version(ref: str, version: str, *, things: dict[str, tuple[float, float]], remove=(), move=None,
                  swap=None) -> Path:
    """Write ``doom:<ref>@<version>``: the map's lumps with things removed, moved or swapped, as a PWAD
    over its IWAD (``<versions>/<wad>/<MAP>@<version>.wad``). ``things`` maps a thing's id (the
    oracle's ``<class>_<n>``) to its position in metres (x, z); ``move`` maps ids to offsets in
    metres (dx, dz); ``swap`` ids to a class of :data:`DOOMEDNUM`. Every id must name one thing."""
    import omg

    if not re.fullmatch(r"[A-Za-z0-9_.-]+", version) or version == "base":
        raise AppError(f"doom:{ref}@{version}: a version is letters, digits, '-', '_' or '.', not 'base'")
    base = parse_ref(ref)
    if base.version != "base":
        raise AppError(f"doom:{ref}: changes are made to a base map")
    move, swap = dict(move or {}), dict(swap or {})
    for tid in (*remove, *move, *swap):
        if tid not in things:
            raise AppError(f"doom:{ref}@{version}: no thing {tid!r} in the map (ids as the oracle lists them)")
    for tid, cls in swap.items():
        if cls not in DOOMEDNUM:
            raise AppError(f"doom:{ref}@{version}: swap {tid} to {cls!r}: choose one of {', '.join(DOOMEDNUM)}")
    editor = omg.MapEditor(omg.WAD(str(base.wad)).maps[base.map])

    def find(tid):
        x, z = things[tid]
        hits = [t for t in editor.things if abs(t.x - x * UNITS_PER_M) < 0.5 and abs(t.y - z * UNITS_PER_M) < 0.5]
        if len(hits) > 1:  # things of other skills or of multiplayer only, at the same spot: the one that spawns
            hits = [t for t in hits if t.flags & _MEDIUM and not t.flags & _MULTIPLAYER]
        if len(hits) != 1:
            raise AppError(f"doom:{ref}@{version}: {tid} matches {len(hits)} things at {x:.2f}, {z:.2f}")
        return hits[0]

    gone = {id(find(t)) for t in remove}
    for tid, (dx, dz) in move.items():
        t = find(tid)
        t.x, t.y = int(round(t.x + dx * UNITS_PER_M)), int(round(t.y + dz * UNITS_PER_M))
    for tid, cls in swap.items():
        find(tid).type = DOOMEDNUM[cls]
    editor.things = [t for t in editor.things if id(t) not in gone]
    pwad = omg.WAD()
    pwad.maps[base.map] = editor.to_lumps()
    folder = versions_dir() / Path(base.wad).stem
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{base.map}@{version}.wad"
    pwad.to_file(str(path))
    return path
