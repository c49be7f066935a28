"""Where a run's frames, views and checkpoints go: the engine hands them over, the runner owns it.

The engine never opens a file. It gives each image it keeps a path relative to the run folder
(the EKB refers to it by that path) and hands the EKB over at checkpoints; a :class:`Sink`
decides what that means. :class:`NullSink` keeps nothing (a run in memory, a test);
:class:`exploreai.runfolder.FolderSink` writes the run folder on background threads.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from ..ekb import KnowledgeBase

__all__ = ["Sink", "NullSink", "Image"]

#: an image to keep: its path relative to the run folder, and the RGB frame (or crop)
Image = tuple[str, np.ndarray]


@runtime_checkable
class Sink(Protocol):
    def image(self, path: str, rgb: np.ndarray) -> None:
        """Keep an image at ``path`` (relative to the run folder)."""
        ...

    def checkpoint(self, kb: KnowledgeBase) -> None:
        """The EKB so far: make it durable (every image handed over before it first)."""
        ...


class NullSink:
    """Keeps nothing: the run lives in memory (``explorer.kb``)."""

    def image(self, path: str, rgb: np.ndarray) -> None:
        pass

    def checkpoint(self, kb: KnowledgeBase) -> None:
        pass

    def __repr__(self) -> str:
        return "NullSink()"
