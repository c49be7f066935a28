"""Writing frames (opencv) and videos (the ffmpeg of imageio-ffmpeg), imported lazily. I/O lives here, not in the core."""

from __future__ import annotations

from pathlib import Path
from typing import Iterable

import numpy as np

from .errors import ExploreAIError

__all__ = ["ImageWriter", "VideoWriter", "write_png", "write_video"]


def write_png(path: str | Path, rgb: np.ndarray) -> Path:
    import cv2

    path = Path(path)
    if not _write_bgr(path, cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR)):
        raise ExploreAIError(f"{path}: could not write the image")
    return path


def _write_bgr(path: Path, bgr: np.ndarray) -> bool:
    """Write a BGR image (its folder made first); False when opencv could not."""
    import cv2

    path.parent.mkdir(parents=True, exist_ok=True)
    return bool(cv2.imwrite(str(path), bgr))


class ImageWriter:
    """PNG files written on a background thread (opencv's encoder releases the GIL), so a run's
    views and scan frames cost it little more than the copy. :meth:`flush` waits until every
    queued image is on disk and raises the first error, naming the file; a run flushes before
    each checkpoint, so the graph never refers to an image that is not written."""

    def __init__(self, queue_images: int = 64) -> None:
        import queue

        self._queue: "queue.Queue[tuple[Path, np.ndarray] | None]" = queue.Queue(maxsize=queue_images)
        self._thread = None
        self._error: str | None = None
        self.images = 0

    def _work(self) -> None:
        while True:
            item = self._queue.get()
            try:
                if item is None:
                    return
                path, bgr = item
                if self._error is None:
                    try:
                        if not _write_bgr(path, bgr):
                            self._error = f"{path}: could not write the image (nor any queued after it)"
                    except Exception as exc:  # surfaced by flush
                        self._error = (f"{path}: could not write the image ({type(exc).__name__}: {exc}; "
                                       "nor any queued after it)")
            finally:
                self._queue.task_done()

    def write(self, path: str | Path, rgb: np.ndarray) -> Path:
        import threading

        import cv2

        self._raise()
        if self._thread is None:
            self._thread = threading.Thread(target=self._work, name="exploreai-png", daemon=True)
            self._thread.start()
        self._queue.put((Path(path), cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR)))  # the conversion is a private copy
        self.images += 1
        return Path(path)

    def _raise(self) -> None:
        # the first failure stays: the images queued after it were not written either
        if self._error is not None:
            raise ExploreAIError(self._error)

    def flush(self) -> None:
        if self._thread is not None:
            self._queue.join()
        self._raise()

    def close(self) -> None:
        if self._thread is not None:
            self._queue.put(None)
            self._thread.join()
            self._thread = None
        self._raise()

    def __enter__(self) -> "ImageWriter":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class VideoWriter:
    """An H.264 MP4 written frame by frame, so a long run never holds its frames in memory.

    Encoded by the ffmpeg that ships inside the ``imageio-ffmpeg`` wheel (libx264, yuv420p, the
    index at the front): it plays in a browser, in Jupyter and on a code host, where opencv's
    ``mp4v`` plays in none of them. Frames go to the encoder on a background thread (ffmpeg runs
    as its own process), so a run renders its next frame while the last one is encoded; at most
    ``queue_frames`` wait. An encoder error is raised by the next ``write`` or by ``close``.
    """

    #: fast, small, one encoder thread: a run's video must not take the CPU from the run
    OUTPUT_PARAMS = ("-preset", "ultrafast", "-crf", "28", "-threads", "1", "-movflags", "+faststart")

    def __init__(self, path: str | Path, fps: float = 5.0, queue_frames: int = 32) -> None:
        import queue

        self.path, self.fps = Path(path), fps
        self.frames = 0
        self._encoder = None
        self._size: tuple[int, int] | None = None
        self._queue: "queue.Queue[np.ndarray | None]" = queue.Queue(maxsize=queue_frames)
        self._thread = None
        self._error: BaseException | None = None

    def _open(self, rgb: np.ndarray) -> None:
        import threading

        import imageio_ffmpeg

        self.path.parent.mkdir(parents=True, exist_ok=True)
        h, w = rgb.shape[:2]
        if h % 2 or w % 2:
            raise ExploreAIError(f"{self.path}: H.264 needs an even frame size (got {w}x{h})")
        self._size = (w, h)
        try:
            self._encoder = imageio_ffmpeg.write_frames(
                str(self.path), (w, h), fps=self.fps, codec="libx264", pix_fmt_in="rgb24", pix_fmt_out="yuv420p",
                macro_block_size=2, quality=None, output_params=list(self.OUTPUT_PARAMS))
            self._encoder.send(None)  # starts ffmpeg
        except Exception as exc:
            self._encoder = None
            raise ExploreAIError(f"{self.path}: could not start the video encoder ({type(exc).__name__}: {exc})") \
                from None
        self._thread = threading.Thread(target=self._encode, name="exploreai-video", daemon=True)
        self._thread.start()

    def _encode(self) -> None:
        while True:
            rgb = self._queue.get()
            if rgb is None:
                return
            if self._error is None:
                try:
                    self._encoder.send(np.ascontiguousarray(rgb))
                except BaseException as exc:  # surfaced by the next write or close
                    self._error = exc

    def _raise(self) -> None:
        # the first failure stays: a video cut short must not close as if it were whole
        if self._error is not None:
            exc = self._error
            raise ExploreAIError(f"{self.path}: video encoding failed ({type(exc).__name__}: {exc})")

    def write(self, rgb: np.ndarray) -> None:
        if self._encoder is None:
            self._open(rgb)
        elif rgb.shape[1::-1] != self._size:
            raise ExploreAIError(f"{self.path}: every frame must be {self._size[0]}x{self._size[1]} "
                                 f"(got {rgb.shape[1]}x{rgb.shape[0]})")
        self._raise()
        # an Observation's frame is read-only; a caller's own buffer may change after the call
        self._queue.put(rgb.copy() if rgb.flags.writeable else rgb)
        self.frames += 1

    def close(self) -> Path:
        if self._encoder is not None:
            self._queue.put(None)
            self._thread.join()
            try:
                self._encoder.close()  # waits for ffmpeg to finish the file
            except BaseException as exc:
                self._error = self._error or exc
            self._encoder = None
            self._raise()
        return self.path

    def __enter__(self) -> "VideoWriter":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def write_video(path: str | Path, frames: Iterable[np.ndarray], fps: float = 5.0) -> Path:
    """Encode RGB frames (all the same size) as an H.264 MP4."""
    with VideoWriter(path, fps) as video:
        for rgb in frames:
            video.write(rgb)
    if video.frames == 0:
        raise ExploreAIError(f"{path}: no frames to encode")
    return Path(path)
