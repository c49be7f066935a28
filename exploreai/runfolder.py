"""The run folder on disk: where a run's images, video and EKB checkpoints are written.

:class:`FolderSink` is the :class:`~exploreai.exploration.sink.Sink` the runner hands the
explorer: PNGs and the 5 FPS video are encoded on background threads, and each checkpoint
first waits for the images handed over before it, so the graph never names a missing file.
:func:`claim_folder` decides whether an ``--out`` folder may be used (or replaced).
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np

from .ekb import KnowledgeBase, RunWriter
from .errors import RunFolderError

__all__ = ["FolderSink", "claim_folder", "close_all", "is_run_folder"]


def close_all(*closers):
    """Call every closer, even after one fails; raise the first error, the later ones noted on it.
    Returns the closers' results."""
    results, first = [], None
    for close in closers:
        try:
            results.append(close())
        except Exception as exc:
            results.append(None)
            if first is None:
                first = exc
            else:
                first.add_note(f"closing also failed: {type(exc).__name__}: {exc}")
    if first is not None:
        raise first
    return results


def is_run_folder(folder: Path) -> bool:
    """True for a folder an exploreai run wrote (its ``run.json`` says so)."""
    from .ekb.store import read_run_json

    try:
        read_run_json(folder)
    except RunFolderError:
        return False
    return True


def claim_folder(folder: str | Path, replace: bool = False) -> Path:
    """The folder a run may write: new, or empty, or (with ``replace``) an earlier run folder,
    which is deleted first. Anything else is refused, so ``--out ~/Documents`` erases nothing."""
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise RunFolderError(str(folder), "exists and is not a folder; choose a new --out")
    if folder.is_dir() and any(folder.iterdir()):
        if not replace:
            raise RunFolderError(str(folder), "the run folder exists and is not empty; choose a new --out")
        if not is_run_folder(folder):
            raise RunFolderError(str(folder), "exists and is not an exploreai run folder (no run.json): "
                                              "not replaced; choose a new --out or empty it")
        shutil.rmtree(folder)
    return folder


class FolderSink:
    """Writes a run folder: images at their run-relative paths, the video, EKB checkpoints."""

    def __init__(self, folder: str | Path, video_fps: float | None = None) -> None:
        from .media import ImageWriter, VideoWriter

        self.folder = Path(folder)
        self.run, self.images = RunWriter(self.folder, background=True), ImageWriter()
        self.video = VideoWriter(self.folder / "run.mp4", video_fps) if video_fps else None

    def image(self, path: str, rgb: np.ndarray) -> None:
        self.images.write(self.folder / path, rgb)

    def frame(self, rgb: np.ndarray) -> None:
        """One frame of the run's video (every frame the app rendered, via a wrapper)."""
        if self.video is not None:
            self.video.write(rgb)

    def checkpoint(self, kb: KnowledgeBase) -> None:
        self.images.flush()
        self.run.checkpoint(kb)

    def close(self) -> Path | None:
        """Wait for every image, metrics write and video frame; the video's path, if one was made.
        Each writer is closed even if another fails (the first failure is raised)."""
        video = self.video if self.video is not None and self.video.frames else None
        *_, path = close_all(self.images.close, self.run.close, video.close if video else (lambda: None))
        return path

    def __repr__(self) -> str:
        return f"FolderSink({str(self.folder)!r})"
