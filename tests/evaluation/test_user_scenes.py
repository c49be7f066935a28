"""Scenes and manifests of the user's own: a spec-file run records the spec's name, version and
checksum, so a manifest drafted from that file scores it, and one of another scene, version or
content is refused with a clear error."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from exploreai.errors import ManifestError
from exploreai.evaluation import draft_manifest, freeze, load_manifest, save_manifest, score
from exploreai.evaluation.manifest import manifest_path
from exploreai.runner import explore
from exploreai.world.loader import scene_ref_path


def _write_scenes(folder: Path) -> tuple[Path, Path]:
    """``my-room.yaml`` (the living room under another name) and ``my-room-moved.yaml`` derived from it."""
    text = scene_ref_path("living-room").read_text().replace("name: living-room", "name: my-room")
    base = folder / "my-room.yaml"
    base.write_text(text)
    moved = folder / "my-room-moved.yaml"
    moved.write_text("base: my-room.yaml\nversion: moved\nchanges:\n  - move: {object: coffee_table, by: [0.6, 0.0]}\n")
    return base, moved


def _frozen(spec: Path, out: Path):
    m = freeze(draft_manifest(str(spec)), "test")
    save_manifest(m, out)
    return load_manifest(out)


@pytest.fixture(scope="module")
def user_run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("user")
    base, moved = _write_scenes(folder)
    m_base, m_moved = _frozen(base, folder / "m.yaml"), _frozen(moved, folder / "m-moved.yaml")
    result = explore(str(moved), out=folder / "run", step_budget=300, video=False, manifest=folder / "m-moved.yaml")
    return folder, result, m_base, m_moved


def test_a_spec_file_run_records_its_name_version_and_checksum(user_run):
    folder, result, m_base, m_moved = user_run
    run = result.ekb.run
    assert (run["scene"], run["sceneVersion"]) == ("my-room", "moved")
    assert run["buildSha256"] == m_moved.scene_sha256 != m_base.scene_sha256
    assert run["appId"] == f"world:{(folder / 'my-room-moved.yaml').resolve()}"
    assert (run["frameWidth"], run["frameHeight"], run["hfovDeg"]) == (640, 360, 90.0)


def test_explore_with_its_manifest_scores_the_run_audited(user_run):
    _, result, _, m_moved = user_run
    s = result.summary()
    assert s["scorer"] == "audited" and s["targets"] == len(m_moved.targets) == 10
    assert result.audit is not None and result.audit.heading_only == score(result.ekb, m_moved)
    # the same figures again from the run folder
    again = subprocess.run([sys.executable, "-m", "exploreai", "score", str(result.folder), "--manifest",
                            str(user_run[0] / "m-moved.yaml"), "--json"], capture_output=True, text=True)
    assert again.returncode == 0, again.stderr
    payload = json.loads(again.stdout)
    assert (payload["object"], payload["view"]) == (round(result.score.object, 4), round(result.score.view, 4))


def test_a_manifest_of_another_version_or_scene_is_refused(user_run):
    _, result, m_base, _ = user_run
    with pytest.raises(ManifestError, match="describes 'my-room' but the run explored 'my-room@moved'"):
        score(result.ekb, m_base)
    with pytest.raises(ManifestError, match="describes 'living-room' but the run explored 'my-room@moved'"):
        score(result.ekb, load_manifest(manifest_path("living-room")))
    out = subprocess.run([sys.executable, "-m", "exploreai", "score", str(result.folder)], capture_output=True,
                         text=True)
    assert out.returncode != 0 and "no built-in manifest for 'my-room@moved'" in out.stderr


def test_a_manifest_of_other_content_under_the_same_name_is_refused(user_run, tmp_path):
    """The user edited the scene after drafting: same name and version, other objects."""
    folder, result, _, _ = user_run
    edited = tmp_path / "my-room-moved.yaml"
    (tmp_path / "my-room.yaml").write_text((folder / "my-room.yaml").read_text())
    edited.write_text("base: my-room.yaml\nversion: moved\nchanges:\n  - move: {object: coffee_table, by: [0.2, 0.0]}\n")
    other = _frozen(edited, tmp_path / "m.yaml")
    assert (other.scene, other.version) == ("my-room", "moved")
    with pytest.raises(ManifestError, match="scene_sha256: .* other content"):
        score(result.ekb, other)


def test_score_audit_and_a_contact_sheet_of_a_targets_views(user_run, tmp_path):
    import cv2

    from exploreai.evaluation.sheet import ROW_H

    folder, result, _, _ = user_run
    credited = [c for c in result.audit.checks if c.credited]
    assert credited, "the 300-step run documents at least one target"
    target = credited[0].target
    n = sum(1 for c in credited if c.target == target)
    manifest = str(folder / "m-moved.yaml")
    out = subprocess.run([sys.executable, "-m", "exploreai", "score", str(result.folder), "--manifest", manifest,
                          "--audit"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert f"{target} (" in out.stdout and "credited" in out.stdout
    sheet = tmp_path / "sheet.png"
    out = subprocess.run([sys.executable, "-m", "exploreai", "views", str(result.folder), "--target", target,
                          "--manifest", manifest, "--out", str(sheet)], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == f"{n} views of {target} -> {sheet}"
    img = cv2.imread(str(sheet))
    assert img.shape[0] == 40 + n * (ROW_H + 4)
    bad = subprocess.run([sys.executable, "-m", "exploreai", "views", str(result.folder), "--target", "nope",
                          "--manifest", manifest, "--out", str(sheet)], capture_output=True, text=True)
    assert bad.returncode != 0 and "'nope' is not a target of" in bad.stderr
