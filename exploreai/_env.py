"""Offline set-up that must happen before heavy libraries are imported.

``import exploreai`` calls :func:`configure_offline` so that ultralytics and litellm never
try the network (no model hub, no price map, no font download), and :func:`load_open3d`
makes open3d importable where ``libusb-1.0.so.0`` is not installed system-wide.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
import shutil
from pathlib import Path
from types import ModuleType

from .errors import EnvironmentSetupError

__all__ = ["configure_offline", "load_open3d", "ultralytics_config_dir"]

_LIBUSB_LOADED = False


def ultralytics_config_dir() -> Path:
    """A per-user Ultralytics config dir that holds ``Arial.ttf`` (DejaVuSans from matplotlib)."""
    root = Path(os.environ.get("EXPLOREAI_CACHE", Path.home() / ".cache" / "exploreai")) / "ultralytics"
    font = root / "Arial.ttf"
    if not font.exists():
        root.mkdir(parents=True, exist_ok=True)
        source = _find_dejavu()
        if source is not None:
            tmp = font.with_suffix(".tmp")
            shutil.copyfile(source, tmp)
            tmp.replace(font)
    return root


def _find_dejavu() -> Path | None:
    try:
        import matplotlib  # light enough; only on first set-up
    except ImportError:
        return None
    path = Path(matplotlib.get_data_path()) / "fonts" / "ttf" / "DejaVuSans.ttf"
    return path if path.exists() else None


def configure_offline() -> None:
    """Set the offline environment variables unless the user already chose values."""
    os.environ.setdefault("YOLO_OFFLINE", "true")
    os.environ.setdefault("LITELLM_LOCAL_MODEL_COST_MAP", "True")
    os.environ.setdefault("HF_HUB_OFFLINE", "1")
    # ultralytics logs to stdout (its settings file, every load): a run's --json output must stay JSON
    os.environ.setdefault("YOLO_VERBOSE", "false")
    # open3d bundles an older TBB than numba accepts; the portable work queue avoids a warning
    os.environ.setdefault("NUMBA_THREADING_LAYER", "workqueue")
    if "YOLO_CONFIG_DIR" not in os.environ:
        os.environ["YOLO_CONFIG_DIR"] = str(ultralytics_config_dir())


def _load_libusb() -> None:
    global _LIBUSB_LOADED
    if _LIBUSB_LOADED:
        return
    candidates: list[str] = []
    system = ctypes.util.find_library("usb-1.0")
    if system:
        candidates.append(system)
    try:
        import libusb_package

        path = libusb_package.get_library_path()
        if path is not None:
            candidates.append(str(path))
    except ImportError:
        pass
    errors = []
    for cand in candidates:
        try:
            ctypes.CDLL(cand, mode=ctypes.RTLD_GLOBAL)
            _LIBUSB_LOADED = True
            return
        except OSError as exc:
            errors.append(f"{cand}: {exc}")
    raise EnvironmentSetupError(
        "open3d needs libusb-1.0.so.0: install the PyPI package 'libusb-package' or Debian's 'libusb-1.0-0'"
        + (f" ({'; '.join(errors)})" if errors else "")
    )


def load_open3d() -> ModuleType:
    """Import and return open3d, loading libusb first (lazily, on first use). open3d is the
    optional reference renderer's (``pip install 'exploreai[reference]'``)."""
    import importlib.util

    if importlib.util.find_spec("open3d") is None:
        raise EnvironmentSetupError("open3d is not installed: the embree reference backend needs it "
                                    "(pip install 'exploreai[reference]'); the default raster backend does not")
    _load_libusb()
    import open3d

    return open3d
