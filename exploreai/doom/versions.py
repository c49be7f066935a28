"""Changed versions of a Doom map: ``doom:freedoom2/MAP01@NAME`` is the PWAD
``<versions>/freedoom2/MAP01@NAME.wad`` (the map's lumps, edited with ``omgifol``) over its IWAD;
``<versions>`` is ``$EXPLOREAI_DOOM_VERSIONS`` or ``~/.cache/exploreai/doom``."""

from __future__ import annotations

import os
from pathlib import Path

from ..errors import AppError

__all__ = ["versions_dir", "version_wad", "base_iwad"]

def versions_dir() -> Path:
    """Where changed versions of Doom maps are written and found."""
    env = os.environ.get("EXPLOREAI_DOOM_VERSIONS")
    return Path(env) if env else Path.home() / ".cache" / "exploreai" / "doom"


def version_wad(wad: str, map_name: str, version: str) -> Path:
    path = versions_dir() / Path(wad).stem / f"{map_name}@{version}.wad"
    if not path.is_file():
        have = sorted(p.stem for p in (versions_dir() / Path(wad).stem).glob(f"{map_name}@*.wad"))
        raise AppError(f"doom:{wad}/{map_name}@{version}: no such version ({path} not found; "
                       f"versions: {', '.join(have) or 'none'})")
    return path


def base_iwad(pwad: Path) -> Path:
    """The IWAD an edited map's PWAD goes over: its folder names it (freedoom1, freedoom2)."""
    from .wad import iwad

    return iwad(Path(pwad).parent.name)
