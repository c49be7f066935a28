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


def test_the_default_path_never_imports_open3d():
    """open3d is an extra (the reference renderer's): a run on the embedded world does without it."""
    code = ("import sys, tempfile, exploreai; "
            "exploreai.explore('living-room', out=tempfile.mkdtemp() + '/r', detector='oracle', max_scan_cycles=1, "
            "width=96, height=54, video=False); print('open3d' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.stdout.strip().splitlines()[-1] == "False"


def test_without_open3d_the_reference_backend_says_which_extra_to_install(monkeypatch):
    import importlib.util

    import pytest

    from exploreai._env import load_open3d
    from exploreai.errors import EnvironmentSetupError

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name == "open3d" else real(name, *a))
    with pytest.raises(EnvironmentSetupError, match=r"exploreai\[reference\]"):
        load_open3d()
