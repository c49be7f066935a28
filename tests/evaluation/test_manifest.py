"""Manifests: the frozen six, checksums, clear errors, and drafts that track their scenes."""

import pytest

from exploreai.errors import ManifestError
from exploreai.evaluation import draft_manifest, freeze, load_manifest, save_manifest
from exploreai.evaluation.manifest import manifest_path, scene_sha256
from exploreai.world.loader import load_spec

PAPER = {"bar": 63, "cabin": 31, "living-room": 10, "road": 7, "city": 9, "parking": 5}


@pytest.mark.parametrize("scene", sorted(PAPER))
def test_frozen_manifests_match_paper_counts_and_their_scene(scene):
    m = load_manifest(manifest_path(scene))
    assert m.status == "frozen" and m.checksum.startswith("sha256:")
    assert len(m.targets) == PAPER[scene]
    assert m.scene_sha256 == scene_sha256(load_spec(scene)), "scene changed: redraft and re-review the manifest"
    for t in m.targets:
        assert 1 <= t.required <= len(t.views) <= 4
        assert t.required == 4 or len(t.views) < 4


@pytest.mark.parametrize("scene", ["living-room", "parking"])
def test_a_fresh_draft_agrees_with_the_frozen_manifest(scene):
    draft = draft_manifest(scene)
    frozen = load_manifest(manifest_path(scene))
    assert [(t.id, t.views, t.required) for t in draft.targets] == [(t.id, t.views, t.required) for t in frozen.targets]


def test_editing_a_frozen_manifest_breaks_its_checksum(tmp_path):
    path = tmp_path / "m.yaml"
    text = manifest_path("parking").read_text().replace('"required": 4', '"required": 2', 1)
    path.write_text(text)
    with pytest.raises(ManifestError) as err:
        load_manifest(path)
    assert str(path) in str(err.value) and "checksum" in str(err.value) and "\n" not in str(err.value)


def test_freeze_round_trip(tmp_path):
    draft = draft_manifest("parking")
    assert draft.status == "draft" and not draft.checksum
    frozen = freeze(draft, "reviewed in a test")
    path = save_manifest(frozen, tmp_path / "parking.yaml")
    again = load_manifest(path)
    assert again.checksum == frozen.checksum and again.targets == frozen.targets


@pytest.mark.parametrize("content, field", [
    ("format: nope\n", "format"),
    ("format: [unclosed\n", "yaml (line 2)"),
    ("format: exploreai-manifest/1\ntargets:\n  - {id: a}\n", "targets[0].category"),
])
def test_malformed_manifests_name_file_and_field(tmp_path, content, field):
    path = tmp_path / "bad.yaml"
    path.write_text(content)
    with pytest.raises(ManifestError) as err:
        load_manifest(path)
    assert err.value.field == field and str(path) in str(err.value)


def test_missing_manifest(tmp_path):
    with pytest.raises(ManifestError, match="does not exist"):
        load_manifest(tmp_path / "none.yaml")


@pytest.mark.parametrize("edit, field", [
    (lambda t: t.update(position=[3.5, 2.2]), "targets[0].position"),
    (lambda t: t.update(views="front,right"), "targets[0].views"),
    (lambda t: t.update(views=["front", "up"]), "targets[0].views"),
    (lambda t: t.update(required=5), "targets[0].required"),
])
def test_targets_are_checked_field_by_field(tmp_path, edit, field):
    import yaml

    data = yaml.safe_load(manifest_path("parking").read_text())
    edit(data["targets"][0])
    data["status"] = "draft"
    path = tmp_path / "m.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ManifestError) as err:
        load_manifest(path)
    assert err.value.field == field
