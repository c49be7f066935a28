"""Injected changes: each kind changes the spec exactly as its ground truth says (checked against
the written file, an independent flood fill and ``draft_manifest``), reproducibly, on the built-in
scenes, their versions and a spec of our own; bad requests are one-line errors."""

import json
import math
import os
import re
import subprocess
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest

from exploreai.errors import InjectionError, SceneSpecError
from exploreai.evaluation.inject import (CATEGORIES, INJECTION_FORMAT, KINDS, Injection, inject, truth_path,
                                         write_injection)
from exploreai.evaluation.manifest import draft_manifest
from exploreai.sides import nearest_side, side_bearing
from exploreai.world.layout import footprint, occupancy, placements
from exploreai.world.loader import load_spec

# a room and a closet behind a 1 m door: small enough for quick drafts, with a passage to block
DEN = """name: den
title: Den with a closet
bounds: [0, 0, 8, 6]
ceiling: 2.6
walls:
  - {path: [[0, 0], [8, 0], [8, 6], [0, 6], [0, 0]], height: 2.6}
  - {path: [[6, 0], [6, 6]], height: 2.6, doors: [{at: 3.0, width: 1.0}]}
spawn: {position: [1.0, 1.0], yaw: 0}
objects:
  - {id: table, category: table, variant: square, position: [3.0, 3.0]}
  - {id: bottle, category: bottle, variant: wine, on: {object: table}}
  - {id: chair, category: chair, variant: ladder, position: [3.0, 2.2], yaw: 0}
  - {id: shelf, category: shelf, variant: bookcase, position: [3.0, 5.75], yaw: 180}
  - {id: lamp, category: lamp, variant: floor, position: [0.5, 5.4]}
  - {id: plant, category: plant, variant: tall, position: [7.2, 5.2]}
  - {id: stool, category: stool, variant: round, position: [7.0, 1.0]}
"""


@pytest.fixture(scope="module")
def den(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("den") / "den.yaml"
    path.write_text(DEN)
    return path


@pytest.fixture(scope="module")
def den_manifest(den):
    return {t.id: t for t in draft_manifest(str(den)).targets}


def written(injection: Injection, out: Path):
    """Write, then read back what a user gets: the loaded spec and the ground truth."""
    spec_path, truth = write_injection(injection, out)
    assert truth == truth_path(spec_path) == out.with_name(out.stem + ".truth.json")
    return load_spec(spec_path), json.loads(truth.read_text())


def can_reach(spec, object_id: str, margin_m: float = 0.9) -> bool:
    """An independent flood fill: can a walker from the spawn come within ``margin_m`` of the footprint?"""
    grid = occupancy(spec)
    _, labels = cv2.connectedComponents((~grid.blocked).astype(np.uint8), connectivity=4)
    r, c = grid.cell(*spec.spawn[:2])
    rows, cols = np.nonzero(labels == labels[r, c])
    quad = footprint(placements(spec)[object_id]).astype(np.float32).reshape(-1, 1, 2)
    points = zip(grid.origin[0] + (cols + 0.5) * grid.res_m, grid.origin[1] + (rows + 0.5) * grid.res_m)
    return any(cv2.pointPolygonTest(quad, (float(x), float(z)), True) >= -margin_m for x, z in points)


def base_sides(views, yaw_now: float, yaw_base: float) -> set[str]:
    return {nearest_side((side_bearing(yaw_now, s) - yaw_base) % 360) for s in views}


def test_remove_takes_what_stands_on_it(den, tmp_path):
    injection = inject(den, seed=5, count=1, kinds=["remove"])
    spec, truth = written(injection, tmp_path / "v.yaml")
    change = truth["changes"][0]
    assert (change["kind"], change["benign"], change["detail"]) == (
        "remove", False, {"object": "table", "category": "table", "with": ["bottle"]})
    assert change["expected"] == [
        {"category": "missing", "object": "bottle", "target_category": "bottle", "position": [3.0, 0.76, 3.0]},
        {"category": "missing", "object": "table", "target_category": "table", "position": [3.0, 0.0, 3.0]}]
    base = load_spec(den)
    assert [o.id for o in spec.objects] == [o.id for o in base.objects if o.id not in ("table", "bottle")]
    assert change["changes"] == [{"remove": "table"}]


def test_add_lands_on_free_floor_away_from_its_kind(den, tmp_path):
    spec, truth = written(inject(den, seed=0, count=1, kinds=["add"]), tmp_path / "v.yaml")
    detail = truth["changes"][0]["detail"]
    new = spec.object(detail["object"])
    assert (new.category, new.variant, list(new.position), new.yaw_deg) == (
        detail["category"], detail["variant"], detail["position"], detail["yaw"])
    assert truth["changes"][0]["expected"] == [{"category": "added", "object": new.id, "target_category": new.category,
                                                "position": [new.position[0], 0.0, new.position[1]]}]
    same = [math.dist(o.position, new.position) for o in spec.objects if o.category == new.category and o is not new]
    assert all(d >= 2.0 for d in same)
    assert can_reach(spec, new.id)


def test_swap_changes_the_category_then_the_variant(tmp_path):
    spec, truth = written(inject("living-room", seed=1, count=2, kinds=["swap"]), tmp_path / "v.yaml")
    base = placements(load_spec("living-room"))
    now = placements(spec)
    kinds = []
    for change in truth["changes"]:
        d = change["detail"]
        oid = d["object"]
        kinds.append(d["swap_kind"])
        assert d["from"] == {"category": base[oid].category, "variant": base[oid].variant}
        assert d["to"] == {"category": now[oid].category, "variant": now[oid].variant}
        assert (now[oid].x_m, now[oid].z_m, now[oid].yaw_deg) == (base[oid].x_m, base[oid].z_m, base[oid].yaw_deg)
        assert change["expected"] == [{"category": "wrong_object", "object": oid, "target_category": base[oid].category,
                                       "position": [base[oid].x_m, base[oid].y_m, base[oid].z_m],
                                       "swap_kind": d["swap_kind"]}]
    assert kinds == ["category", "variant"]
    first, second = (c["detail"] for c in truth["changes"])
    assert first["to"]["category"] != first["from"]["category"]
    assert (second["to"]["category"], second["to"]["variant"] != second["from"]["variant"]) == (
        second["from"]["category"], True)


def test_move_goes_beyond_twice_the_tolerance_to_walkable_floor(den, tmp_path):
    spec, truth = written(inject(den, seed=0, count=1, kinds=["move"]), tmp_path / "v.yaml")
    change = truth["changes"][0]
    (e,) = change["expected"]
    oid = e["object"]
    pl = placements(spec)[oid]
    assert e["category"] == "moved" and e["position"] == list(change["detail"]["from"])
    assert e["to"] == change["detail"]["to"] == [pl.x_m, pl.y_m, pl.z_m]
    assert math.dist(e["position"], e["to"]) >= 2 * truth["tolerance_m"] == 1.5
    assert can_reach(spec, oid)


def test_block_cuts_the_closet_off(den, tmp_path):
    spec, truth = written(inject(den, seed=0, count=1, kinds=["block"]), tmp_path / "v.yaml")
    change = truth["changes"][0]
    assert [(e["category"], e["object"]) for e in change["expected"]] == [("unreachable", "plant"),
                                                                          ("unreachable", "stool")]
    assert change["detail"]["unreachable"] == ["plant", "stool"]
    for barrier in change["detail"]["barriers"]:
        obj = spec.object(barrier["id"])
        assert (obj.category, obj.variant, list(obj.position), obj.yaw_deg) == (
            "barrier", barrier["variant"], barrier["at"], barrier["yaw"])
    base = load_spec(den)
    assert [can_reach(base, i) for i in ("plant", "stool")] == [True, True]
    assert [can_reach(spec, i) for i in ("plant", "stool", "table", "lamp")] == [False, False, True, True]


def test_lose_view_hides_the_sides_it_says(den, den_manifest, tmp_path):
    spec, truth = written(inject(den, seed=0, count=1, kinds=["lose-view"]), tmp_path / "v.yaml")
    change = truth["changes"][0]
    lost = {e["object"]: e["sides"] for e in change["expected"]}
    assert {e["category"] for e in change["expected"]} == {"lost_view"}
    assert change["detail"]["sides"] == lost[change["detail"]["object"]]
    after = {t.id: t for t in draft_manifest(spec, only=set(lost)).targets}
    base_pl, now_pl = placements(load_spec(den)), placements(spec)
    for oid, sides in lost.items():
        seen = base_sides(after[oid].views, now_pl[oid].yaw_deg, base_pl[oid].yaw_deg)
        assert seen & set(sides) == set()
        assert seen == set(den_manifest[oid].views) - set(sides)
    for barrier in change["detail"]["barriers"]:
        assert spec.object(barrier["id"]).category == "barrier"


def test_benign_changes_flag_nothing(den, den_manifest, tmp_path):
    spec, truth = written(inject(den, seed=0, count=3, kinds=["benign"]), tmp_path / "v.yaml")
    assert [(c["detail"]["how"], c["benign"], c["expected"]) for c in truth["changes"]] == [
        ("shift", True, []), ("same-variant", True, []), ("non-target", True, [])]
    assert all(c["object"] == c["detail"]["object"] for c in truth["changes"])
    assert spec.object(truth["changes"][2]["object"]).category == "barrier"  # no den object is a non-target
    base, now = placements(load_spec(den)), placements(spec)
    after = {t.id: t for t in draft_manifest(spec).targets}
    assert set(after) == set(den_manifest)
    for oid, target in den_manifest.items():
        assert now[oid].category == base[oid].category
        assert math.dist((now[oid].x_m, now[oid].z_m), (base[oid].x_m, base[oid].z_m)) <= 0.15
        assert set(target.views) <= base_sides(after[oid].views, now[oid].yaw_deg, base[oid].yaw_deg)


@pytest.fixture(scope="module")
def bar12(tmp_path_factory):
    out = tmp_path_factory.mktemp("bar12") / "bar12.yaml"
    injection = inject("bar", seed=0, count=12, version="bar12")
    spec, truth = written(injection, out)
    return injection, spec, truth


def test_twelve_changes_on_the_bar_cover_every_kind(bar12):
    injection, spec, truth = bar12
    kinds = [c["kind"] for c in truth["changes"]]
    assert len(kinds) == 12 and set(kinds) == set(KINDS) and kinds.count("block") == 1
    assert [c["index"] for c in truth["changes"]] == list(range(12))
    assert kinds[:7] == list(KINDS)  # round-robin
    assert {e["category"] for c in truth["changes"] for e in c["expected"]} == set(CATEGORIES)
    assert (truth["format"], truth["base"], truth["scene"], truth["version"], truth["seed"], truth["tolerance_m"]) == (
        INJECTION_FORMAT, "bar", "bar", "bar12", 0, 0.75)
    assert spec.ref == "bar@bar12"


def test_the_bar_differs_from_its_base_exactly_as_the_truth_says(bar12):
    """A full draft of the written version against the base's: every target is either in the ground
    truth, as it says, or keeps its category, place (within a benign shift) and every side."""
    _, spec, truth = bar12
    base = load_spec("bar")
    before, after = ({t.id: t for t in draft_manifest(s).targets} for s in (base, spec))
    p0, p1 = placements(base), placements(spec)
    expected = {e["object"]: e for c in truth["changes"] for e in c["expected"]}
    assert len(expected) == sum(len(c["expected"]) for c in truth["changes"])  # no object in two changes
    for oid, target in before.items():
        e = expected.get(oid, {"category": None})
        if e["category"] == "missing":
            assert oid not in p1
            continue
        if e["category"] == "unreachable":
            assert (can_reach(base, oid), can_reach(spec, oid)) == (True, False)
            continue
        pos = [p1[oid].x_m, p1[oid].y_m, p1[oid].z_m]
        assert e["category"] != "moved" or (math.dist(pos, e["to"]) < 1e-3 and math.dist(e["position"], e["to"]) >= 1.5)
        assert e["category"] != "wrong_object" or (p1[oid].category, p1[oid].variant) != (
            p0[oid].category, p0[oid].variant), oid
        if e["category"] in ("moved", "wrong_object"):
            continue
        seen, lost = base_sides(after[oid].views, p1[oid].yaw_deg, p0[oid].yaw_deg), set(e.get("sides", ()))
        assert not seen & lost and set(target.views) - lost <= seen, oid  # (a side may be gained)
        assert p1[oid].category == p0[oid].category
        assert math.dist(pos, (p0[oid].x_m, p0[oid].y_m, p0[oid].z_m)) <= (0.75 if e["category"] else 0.15), oid
    for c in truth["changes"]:
        for e in c["expected"]:
            if e["category"] in ("added", "moved"):
                oid, at = e["object"], e.get("to", e["position"])
                assert math.dist([p1[oid].x_m, p1[oid].y_m, p1[oid].z_m], at) < 1e-3 and oid in after
                kin = [math.dist(at[::2], (pl.x_m, pl.z_m)) for j, pl in p1.items()
                       if pl.category == p1[oid].category and j != oid and j not in expected]
                assert min(kin, default=9.9) >= 2.0, oid  # no stool lands beside another stool


def test_changes_keep_two_metres_apart(bar12):
    _, _, truth = bar12
    base = placements(load_spec("bar"))

    def points(c):
        pts = [e["position"][::2] for e in c["expected"]] + [e["to"][::2] for e in c["expected"] if "to" in e]
        pts += [b["at"] for b in c["detail"].get("barriers", [])]
        if "added" in c["detail"]:  # a benign barrier
            pts.append(c["detail"]["added"]["at"])
        oid = c["detail"].get("object")
        return pts + ([[base[oid].x_m, base[oid].z_m]] if oid in base else [])

    changes = truth["changes"]
    for i, a in enumerate(changes):
        for b in changes[i + 1:]:
            gap = min(math.dist(p, q) for p in points(a) for q in points(b))
            assert gap >= 2.0, (a["index"], b["index"], gap)


def test_same_seed_same_bytes_and_a_spec_file_as_base(den, tmp_path):
    outs = [tmp_path / folder / "den-v2.yaml" for folder in ("a", "b")]
    for out in outs:
        write_injection(inject(den, seed=7, count=3, kinds=["move", "swap", "benign"], version="v2"), out)
    assert outs[0].read_bytes() == outs[1].read_bytes()
    assert truth_path(outs[0]).read_bytes() == truth_path(outs[1]).read_bytes()
    text = outs[0].read_text()
    relative = Path(os.path.relpath(den, outs[0].parent)).as_posix()
    assert relative.startswith("../") and f"\nbase: {relative}\n" in text
    assert json.loads(truth_path(outs[0]).read_text())["base"] == relative
    assert load_spec(outs[0]).ref == "den@v2"
    other = inject(den, seed=8, count=3, kinds=["move", "swap", "benign"], version="v2")
    assert other.spec_text(outs[0].parent) != text


def test_a_builtin_version_as_base(tmp_path):
    spec, truth = written(inject("bar@missing-stool", seed=0, count=1, kinds=["remove"]), tmp_path / "v.yaml")
    assert truth["base"] == "bar@missing-stool" and truth["scene"] == "bar@missing-stool"
    (e,) = truth["changes"][0]["expected"]
    ids = {o.id for o in spec.objects}
    assert "stool_3" not in ids and e["object"] not in ids
    assert ids | {e["object"]} == {o.id for o in load_spec("bar@missing-stool").objects}


@pytest.mark.parametrize("kwargs, message", [
    ({"spec": "atlantis"}, "atlantis: scene: no built-in scene 'atlantis'; built-in scenes: "),
    ({"kinds": ["remove", "teleport"]},
     "inject: kinds: unknown kind; known: block, lose-view, move, swap, add, remove, benign (got 'teleport')"),
    ({"count": 0}, "inject: count: must be a whole number of changes, at least 1 (got 0)"),
])
def test_bad_requests_are_one_line_errors(kwargs, message):
    args = {"spec": "living-room", "seed": 0, "count": 1, "kinds": KINDS, **kwargs}
    with pytest.raises((InjectionError, SceneSpecError)) as err:
        inject(**args)
    assert str(err.value).startswith(message) and "\n" not in str(err.value)


def test_a_scene_too_small_for_the_count_says_how_many_fit(den):
    with pytest.raises(InjectionError, match=r"^inject: count: den has room for \d such changes, kept apart by "
                                             r"2 m \(got 30\)$"):
        inject(den, seed=0, count=30, kinds=["remove"])


def test_the_output_never_overwrites_anything_else(tmp_path):
    injection = Injection("living-room", "living-room", "v", "t", 0, KINDS, 0.75, ())
    notes = tmp_path / "notes.yaml"
    notes.write_text("shopping: [milk]\n")
    (tmp_path / "v.truth.json").write_text("{}")
    (tmp_path / "v.yaml").write_text("base: living-room\nchanges: []\n")
    for out, message in [(notes, "exists and is not a derived spec (not overwriting it)"),
                         (tmp_path / "v.txt", "must be a .yaml spec file"),
                         (tmp_path / "v.yaml", "v.truth.json beside it exists and is not injection ground truth")]:
        with pytest.raises(InjectionError, match=f"^inject: out: {re.escape(message)}"):
            write_injection(injection, out)
    assert notes.read_text() == "shopping: [milk]\n"
    spec_path, truth = write_injection(injection, tmp_path / "again.yaml")
    assert load_spec(spec_path).objects == load_spec("living-room").objects
    write_injection(injection, spec_path)  # an earlier injection may be replaced


def run(*args):
    return subprocess.run([sys.executable, "-m", "exploreai", *args], capture_output=True, text=True)


def test_the_cli_writes_the_spec_and_its_truth(den, tmp_path):
    out = tmp_path / "v" / "den-b.yaml"
    done = run("inject", str(den), "--seed", "0", "--count", "2", "--kinds", "benign,remove", "--out", str(out))
    assert done.returncode == 0, done.stderr
    truth = json.loads(truth_path(out).read_text())
    assert [c["kind"] for c in truth["changes"]] == ["remove", "benign"]
    assert done.stdout.strip() == (f"2 changes to den (remove 1, benign 1), "
                                   f"{len(truth['changes'][0]['expected'])} expected regressions -> {out}, "
                                   f"{truth_path(out)}")
    assert load_spec(out).ref == "den@den-b"


@pytest.mark.parametrize("args, message", [
    (("--kinds", "remove,teleport"), "error: inject: kinds: unknown kind; known: "),
    (("--count", "0"), "error: inject: count: must be a whole number of changes, at least 1 (got 0)"),
])
def test_cli_errors_are_one_line(args, message, tmp_path):
    done = run("inject", "living-room", "--out", str(tmp_path / "v.yaml"), *args)
    assert done.returncode == 2
    assert done.stderr.startswith(message) and len(done.stderr.strip().splitlines()) == 1


def test_cli_refuses_to_overwrite_a_file_that_is_not_a_spec(tmp_path):
    out = tmp_path / "notes.yaml"
    out.write_text("- milk\n")
    done = run("inject", "living-room", "--out", str(out))
    assert (done.returncode, done.stderr.strip()) == (
        2, f"error: inject: out: exists and is not a derived spec (not overwriting it) (got {str(out)!r})")
    assert out.read_text() == "- milk\n"


def test_the_cli_help_lists_the_kinds():
    import typer.main

    from exploreai.cli import app

    command = typer.main.get_command(app).commands["inject"]
    (kinds,) = [p for p in command.params if p.name == "kinds"]
    assert ", ".join(KINDS) in kinds.help
