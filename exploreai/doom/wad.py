"""A WAD's checksum: the build a ``doom:`` run explored."""

from __future__ import annotations

import functools
import hashlib
from pathlib import Path

__all__ = ["wad_sha256", "iwad"]


def iwad(name: str) -> Path:
    """One of the IWADs ViZDoom ships (freedoom1, freedoom2)."""
    import vizdoom

    return Path(vizdoom.__file__).resolve().parent / f"{name}.wad"


@functools.lru_cache(maxsize=32)
def _sha(path: str, size: int, mtime_ns: int) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def wad_sha256(path: Path) -> str:
    st = Path(path).stat()
    return _sha(str(path), st.st_size, st.st_mtime_ns)
