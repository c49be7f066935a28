"""Changed versions of a Doom map: ``doom:freedoom2/MAP01@NAME`` is the PWAD
``data/doom/freedoom2/MAP01@NAME.wad`` (the map's lumps, edited) over its IWAD."""

from __future__ import annotations

from pathlib import Path

from ..errors import AppError

__all__ = ["VERSIONS_DIR", "version_wad", "base_iwad"]

VERSIONS_DIR = Path(__file__).resolve().parents[2] / "data" / "doom"


def version_wad(wad: str, map_name: str, version: str) -> Path:
    path = VERSIONS_DIR / Path(wad).stem / f"{map_name}@{version}.wad"
    if not path.is_file():
        have = sorted(p.stem for p in (VERSIONS_DIR / Path(wad).stem).glob(f"{map_name}@*.wad"))
        raise AppError(f"doom:{wad}/{map_name}@{version}: no such version ({path} not found; "
                       f"versions: {', '.join(have) or 'none'})")
    return path


def base_iwad(pwad: Path) -> Path:
    """The IWAD an edited map's PWAD goes over: its folder names it (freedoom1, freedoom2)."""
    from .app import _iwad

    return _iwad(Path(pwad).parent.name)
