"""Writing frames and videos (opencv, imported lazily). I/O lives here, not in the core."""

from __future__ import annotations

from pathlib import Path
from typing import Iterable

import numpy as np

from .errors import ExploreAIError

__all__ = ["write_png", "write_video"]


def write_png(path: str | Path, rgb: np.ndarray) -> Path:
    import cv2

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(path), np.ascontiguousarray(rgb[..., ::-1])):
        raise ExploreAIError(f"{path}: could not write the image")
    return path


def write_video(path: str | Path, frames: Iterable[np.ndarray], fps: float = 5.0) -> Path:
    """Encode RGB frames (all the same size) as an MP4 (``mp4v``)."""
    import cv2

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    writer = None
    count = 0
    try:
        for rgb in frames:
            if writer is None:
                h, w = rgb.shape[:2]
                writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), fps, (w, h))
                if not writer.isOpened():
                    raise ExploreAIError(f"{path}: opencv could not open a video writer")
            writer.write(np.ascontiguousarray(rgb[..., ::-1]))
            count += 1
    finally:
        if writer is not None:
            writer.release()
    if count == 0:
        raise ExploreAIError(f"{path}: no frames to encode")
    return path
