import os
import subprocess
import sys
from pathlib import Path


def test_import_sets_offline_environment_and_font():
    import exploreai  # noqa: F401

    assert os.environ["YOLO_OFFLINE"] == "true"
    assert os.environ["LITELLM_LOCAL_MODEL_COST_MAP"] == "True"
    font = Path(os.environ["YOLO_CONFIG_DIR"]) / "Arial.ttf"
    assert font.exists() and font.stat().st_size > 10_000


def test_import_is_light():
    code = "import sys, exploreai; print(sorted(m for m in ('open3d', 'torch', 'ultralytics', 'cv2') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_open3d_loads_without_system_libusb():
    from exploreai._env import load_open3d

    o3d = load_open3d()
    assert hasattr(o3d.t.geometry, "RaycastingScene")
