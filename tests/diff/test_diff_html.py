"""The HTML diff report, opened in a real headless browser (Debian's chromium)."""

from __future__ import annotations

import os
import shutil
import subprocess

import cv2
import numpy as np
import pytest

from exploreai.diff import diff
from exploreai.diff.html import write_html

from .builder import write
from .test_diff import BASE, _moved

COLOURS = {"front": (0, 0, 255), "right": (0, 255, 0), "back": (255, 0, 0), "left": (0, 255, 255)}  # BGR


def _browser() -> str:
    found = shutil.which("chromium") or shutil.which("chromium-browser")
    if found is None:
        if os.environ.get("CI"):
            pytest.fail("chromium is not installed: .ci/run installs it (apt-get install chromium)")
        pytest.skip("no chromium here (CI installs it): apt-get install chromium")
    return found


def _paint(folder, objs):
    """Each saved view a flat colour by side, so the screenshot shows which images loaded."""
    for o in objs:
        for side in o.get("sides", ()):
            img = np.zeros((90, 160, 3), np.uint8)
            img[:] = COLOURS[side]
            path = folder / "views" / f"{o['id']}_{side}_frame.png"
            path.parent.mkdir(parents=True, exist_ok=True)
            cv2.imwrite(str(path), img)


@pytest.fixture(scope="module")
def report_dir(tmp_path_factory):
    root = tmp_path_factory.mktemp("html")
    cand = _moved(BASE, sofa=None, ladder={"x": 6.0, "z": -2.5},
                  lamp={"sides": ("front",), "expected": ("front",), "reason": "wall-adjacent: left not reachable"})
    _paint(write(root / "v1", BASE, "v1"), BASE)
    _paint(write(root / "v2", cand, "v2", version="v2", faced=((0.0, 0.0),)), cand)
    index = write_html(diff(root / "v1", root / "v2"), root / "report")
    shutil.rmtree(root / "v1")  # the report keeps its own copies of the images
    shutil.rmtree(root / "v2")
    return index.parent


def test_the_report_holds_its_cards_and_images(report_dir):
    html = (report_dir / "index.html").read_text()
    assert html.count('<div class="card"') == 3
    assert [c for c in ("missing", "moved", "lost_view") if f'data-category="{c}"' in html] == ["missing", "moved",
                                                                                               "lost_view"]
    # the sofa: 4 baseline views, none in the candidate; the moved chair: 4 and 4; the lamp: 2 and 1
    assert len(list((report_dir / "img").glob("*.png"))) == 4 + 8 + 3
    assert '<svg id="map"' in html and (report_dir / "report.json").exists()


def test_a_headless_browser_renders_the_cards(report_dir, tmp_path):
    browser = _browser()
    shot = tmp_path / "report.png"
    args = [browser, "--headless=new", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
            f"--user-data-dir={tmp_path / 'profile'}", "--window-size=1200,2200"]
    url = (report_dir / "index.html").as_uri()
    subprocess.run(args + [f"--screenshot={shot}", url], capture_output=True, timeout=120, check=True)
    dom = subprocess.run(args + ["--dump-dom", url], capture_output=True, text=True, timeout=120, check=True).stdout
    assert dom.count('class="card"') == 3 and "3 regressions" in dom
    img = cv2.imread(str(shot))
    assert img.shape[:2] == (2200, 1200)
    # every side's colour is on screen: the copied images loaded from disk
    for side, bgr in COLOURS.items():
        hits = np.all(np.abs(img.astype(int) - bgr) < 8, axis=2).sum()
        assert hits > 2000, f"{side} view not rendered ({hits} pixels)"
