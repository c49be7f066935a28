"""ONNX export of YOLO weights, for fast CPU inference with onnxruntime.

The same network runs 2-3× faster under onnxruntime than under torch on a small CPU
(``benchmarks/detector.py`` measures both). :func:`onnx_weights` exports a ``.pt`` once
and caches the file by the weights' checksum, so a changed ``.pt`` gets a fresh export and
nothing derived is committed next to the trained weights. The export keeps a dynamic input
shape, so frames are letterboxed exactly as for the ``.pt`` and the detections agree.
"""

from __future__ import annotations

import hashlib
import importlib.util
import logging
import os
import shutil
import tempfile
from contextlib import contextmanager
from pathlib import Path

__all__ = ["onnx_available", "onnx_weights", "export_onnx", "quiet_ultralytics"]

_log = logging.getLogger(__name__)


def onnx_available() -> bool:
    """True when both the exporter (``onnx``) and the runtime (``onnxruntime``) are importable."""
    return all(importlib.util.find_spec(m) is not None for m in ("onnx", "onnxruntime"))


def _cache_dir() -> Path:
    return Path(os.environ.get("EXPLOREAI_CACHE", Path.home() / ".cache" / "exploreai")) / "detector"


def onnx_weights(weights: str | Path, cache: Path | None = None) -> Path:
    """The ONNX export of ``weights`` (a ``.pt``), exported on first use and cached by checksum."""
    weights = Path(weights)
    digest = hashlib.sha256(weights.read_bytes()).hexdigest()[:16]
    target = (cache or _cache_dir()) / f"{weights.stem}-{digest}.onnx"
    if not target.exists():
        _log.info("exporting %s to ONNX (first use; cached as %s)", weights, target)
        export_onnx(weights, target)
    return target


@contextmanager
def quiet_ultralytics():
    """Ultralytics logs every load and export at INFO; keep that out of a run's output."""
    from ultralytics.utils import LOGGER

    level = LOGGER.level
    LOGGER.setLevel(logging.WARNING)
    try:
        yield
    finally:
        LOGGER.setLevel(level)


def export_onnx(weights: str | Path, out: str | Path) -> Path:
    """Export ``weights`` to ``out`` (opset 17, dynamic input shape, graph simplified)."""
    from ultralytics import YOLO

    from ..errors import DetectorError

    weights, out = Path(weights), Path(out)
    if not weights.exists():
        raise DetectorError(f"{weights}: detector weights not found")
    if not onnx_available():
        raise DetectorError(f"{weights}: ONNX export needs the packages onnx and onnxruntime")

    out.parent.mkdir(parents=True, exist_ok=True)
    # ultralytics writes the export next to its input: work on a private copy, then move the
    # result into place in one step (two processes exporting at once both end with a whole file)
    with tempfile.TemporaryDirectory(dir=out.parent) as tmp:
        src = Path(tmp) / weights.name
        shutil.copyfile(weights, src)
        try:
            with quiet_ultralytics():
                made = YOLO(str(src), task="detect").export(format="onnx", dynamic=True, simplify=True, opset=17,
                                                            imgsz=384, device="cpu")
        except Exception as exc:  # ultralytics raises many types
            raise DetectorError(f"{weights}: ONNX export failed ({type(exc).__name__}: {exc})") from None
        Path(made).replace(out)
    return out
