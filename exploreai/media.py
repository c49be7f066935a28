"""Writing frames and videos (opencv, imported lazily). I/O lives here, not in the core."""

from __future__ import annotations

from pathlib import Path
from typing import Iterable

import numpy as np

from .errors import ExploreAIError

__all__ = ["VideoWriter", "write_png", "write_video"]


def write_png(path: str | Path, rgb: np.ndarray) -> Path:
    import cv2

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(path), np.ascontiguousarray(rgb[..., ::-1])):
        raise ExploreAIError(f"{path}: could not write the image")
    return path


class VideoWriter:
    """An MP4 (``mp4v``) written frame by frame, so a long run never holds its frames in memory."""

    def __init__(self, path: str | Path, fps: float = 5.0) -> None:
        self.path, self.fps = Path(path), fps
        self.frames = 0
        self._writer = None

    def write(self, rgb: np.ndarray) -> None:
        import cv2

        if self._writer is None:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            h, w = rgb.shape[:2]
            self._writer = cv2.VideoWriter(str(self.path), cv2.VideoWriter_fourcc(*"mp4v"), self.fps, (w, h))
            if not self._writer.isOpened():
                raise ExploreAIError(f"{self.path}: opencv could not open a video writer")
        self._writer.write(np.ascontiguousarray(rgb[..., ::-1]))
        self.frames += 1

    def close(self) -> Path:
        if self._writer is not None:
            self._writer.release()
            self._writer = None
        return self.path

    def __enter__(self) -> "VideoWriter":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def write_video(path: str | Path, frames: Iterable[np.ndarray], fps: float = 5.0) -> Path:
    """Encode RGB frames (all the same size) as an MP4 (``mp4v``)."""
    with VideoWriter(path, fps) as video:
        for rgb in frames:
            video.write(rgb)
    if video.frames == 0:
        raise ExploreAIError(f"{path}: no frames to encode")
    return Path(path)
