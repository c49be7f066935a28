"""A wheel install works, not only the editable checkout: weights, manifests, scenes and the
ontology come from package resources. The wheel goes into a fresh venv on top of the shared
dependencies, and ``exploreai demo`` runs from outside the repository."""

import json
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy

ROOT = Path(__file__).resolve().parents[1]


def test_the_wheel_installs_and_runs_the_demo_outside_the_repository(tmp_path):
    wheels = tmp_path / "wheels"
    subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "--no-build-isolation", "-w", str(wheels),
                    str(ROOT)], check=True, capture_output=True, cwd=tmp_path)
    wheel = next(wheels.glob("exploreai-*.whl"))
    names = zipfile.ZipFile(wheel).namelist()
    for needed in ("exploreai/data/detector/exploreai-yolo11n.pt", "exploreai/data/detector/doom-yolo11n.pt",
                   "exploreai/data/detector/DOOM_MODEL_CARD.md", "exploreai/manifests/living-room.yaml",
                   "exploreai/manifests/freedoom2/MAP01.yaml",
                   "exploreai/ekb/ontology.ttl", "exploreai/world/scenes/living-room/living-room.yaml"):
        assert needed in names, needed
    packages = sorted(str(p.parent.relative_to(ROOT)) for p in (ROOT / "exploreai").rglob("__init__.py"))
    missing = [p for p in packages if f"{p}/__init__.py" not in names]
    assert not missing, f"packages left out of the wheel (pyproject's [tool.setuptools] packages): {missing}"

    venv = tmp_path / "venv"
    subprocess.run([str(Path(sys.base_prefix) / "bin" / "python3"), "-m", "venv", "--without-pip", str(venv)],
                   check=True)
    site = next((venv / "lib").glob("python3.*/site-packages"))
    (site / "_deps.pth").write_text(str(Path(numpy.__file__).resolve().parents[1]) + "\n")  # the shared dependencies
    python = venv / "bin" / "python"
    subprocess.run([str(python), "-m", "pip", "install", "-q", "--no-deps", str(wheel)], check=True,
                   capture_output=True)

    away = tmp_path / "elsewhere"
    away.mkdir()
    env = {"PATH": "/usr/bin:/bin", "HOME": str(Path.home())}
    where = subprocess.run([str(python), "-c", "import exploreai, sys; print(exploreai.__file__)"], cwd=away, env=env,
                           check=True, capture_output=True, text=True).stdout
    assert str(site) in where, where  # the installed copy, not the checkout
    run = subprocess.run([str(venv / "bin" / "exploreai"), "demo", "--out", "run", "--cycles", "1",
                          "--width", "160", "--height", "90"], cwd=away, env=env, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr[-2000:]
    assert "completeness vs the frozen manifest (10 targets" in run.stdout, run.stdout  # the installed manifest
    assert json.loads((away / "run" / "run.json").read_text())["scene"] == "living-room"
    assert (away / "run" / "run.mp4").exists()
