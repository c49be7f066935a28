"""Scene specs: parsing, derived versions, and one-line errors naming file and field."""

import textwrap

import pytest

from exploreai.errors import SceneSpecError
from exploreai.world.app import load_world
from exploreai.world.loader import load_spec, parse_spec

ROOM = """\
name: test-room
bounds: [0, 0, 6, 5]
walls:
  - {path: [[0, 0], [6, 0], [6, 5], [0, 5], [0, 0]]}
spawn: {position: [3, 1], yaw: 0}
objects:
  - {id: table, category: table, variant: square, position: [3, 3]}
  - {id: chair, category: chair, variant: ladder, position: [2.2, 3], yaw: 90}
  - {id: bottle, category: bottle, variant: wine, on: {object: table, offset: [0.1, 0]}}
"""


def write(tmp_path, text, name="scene.yaml"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


def expect_error(tmp_path, text, field, *words):
    path = write(tmp_path, text)
    with pytest.raises(SceneSpecError) as err:
        load_world(str(path))
    message = str(err.value)
    assert "\n" not in message
    assert message.startswith(str(path)), message
    assert err.value.field == field, message
    for word in words:
        assert word in message, message
    return message


def test_valid_room_loads_and_resolves_support(tmp_path):
    world = load_world(str(write(tmp_path, ROOM)))
    assert [o.id for o in world.spec.objects] == ["table", "chair", "bottle"]
    from exploreai.world.layout import placements

    bottle = placements(world.spec)["bottle"]
    assert bottle.y_m == pytest.approx(0.76)
    assert (bottle.x_m, bottle.z_m) == pytest.approx((3.1, 3.0))


def test_unknown_category(tmp_path):
    expect_error(tmp_path, ROOM.replace("category: chair", "category: throne"), "objects[1].category", "throne")


def test_unknown_variant(tmp_path):
    expect_error(tmp_path, ROOM.replace("variant: ladder", "variant: gothic"), "objects[1].variant", "gothic",
                 "ladder")


def test_overlapping_objects(tmp_path):
    expect_error(tmp_path, ROOM.replace("position: [2.2, 3]", "position: [2.8, 3]"), "objects[1].position",
                 "chair overlaps table")


def test_object_outside_the_walls(tmp_path):
    expect_error(tmp_path, ROOM.replace("position: [3, 3]", "position: [7, 3]"), "objects[0].position",
                 "outside")


def test_object_inside_a_wall(tmp_path):
    expect_error(tmp_path, ROOM.replace("position: [3, 3]", "position: [3, 4.5]"), "objects[0].position",
                 "intersects the wall")


def test_unreachable_spawn(tmp_path):
    expect_error(tmp_path, ROOM.replace("position: [3, 1]", "position: [3, 3]"), "spawn.position",
                 "cannot stand")


def test_bad_yaml_names_the_line(tmp_path):
    msg = expect_error(tmp_path, ROOM.replace("bounds: [0, 0, 6, 5]", "bounds: [0, 0, 6, 5"), "yaml (line 3, column 6)")
    assert "invalid YAML" in msg


def test_unknown_field_and_wrong_types(tmp_path):
    expect_error(tmp_path, ROOM.replace("yaw: 90", "yaw: ninety"), "objects[1].yaw", "number")
    expect_error(tmp_path, ROOM.replace("spawn:", "colour: red\nspawn:"), "colour", "unknown field")


def test_support_must_exist_and_hold_the_object(tmp_path):
    expect_error(tmp_path, ROOM.replace("object: table,", "object: shelf,"), "objects[2].on.object", "shelf")
    expect_error(tmp_path, ROOM.replace("offset: [0.1, 0]", "offset: [2, 0]"), "objects[2].on.offset", "falls off")


def test_duplicate_ids(tmp_path):
    expect_error(tmp_path, ROOM.replace("id: chair", "id: table"), "objects[1].id", "duplicate")


def test_door_must_fit(tmp_path):
    text = ROOM.replace("[0, 0]]}", "[0, 0]], doors: [{at: 30, width: 1}]}")
    expect_error(tmp_path, text, "walls[0].doors[0].at", "does not fit")


def test_derived_version_applies_every_change(tmp_path):
    write(tmp_path, ROOM, "base.yaml")
    derived = write(tmp_path, """\
        base: base.yaml
        version: v2
        changes:
          - swap: {object: chair, variant: armchair}
          - move: {object: table, by: [0.5, 0]}
          - rotate: {object: chair, by: 180}
          - add: {id: lamp, category: lamp, variant: floor, position: [1, 4]}
          - block: {at: [5, 2], variant: fence, yaw: 90}
          - push_to_wall: {object: lamp, side: north}
        """, "v2.yaml")
    world = load_world(str(derived))
    spec = world.spec
    assert spec.version == "v2" and spec.base == "test-room" and spec.ref == "test-room@v2"
    assert spec.object("chair").variant == "armchair"
    assert spec.object("chair").yaw_deg == pytest.approx(270)
    assert spec.object("table").position == pytest.approx((3.5, 3))
    assert spec.object("block_1").category == "barrier"
    lamp = spec.object("lamp")
    # north wall inner face at 5 - 0.075; the lamp base is 0.22 m in radius; 2 cm gap
    assert lamp.position[1] == pytest.approx(5 - 0.075 - 0.22 - 0.02, abs=0.01)
    assert lamp.yaw_deg == pytest.approx(180)
    # the bottle stands on the table and moves with it
    from exploreai.world.layout import placements

    assert placements(spec)["bottle"].x_m == pytest.approx(3.6)


def test_removing_a_support_removes_what_stands_on_it(tmp_path):
    write(tmp_path, ROOM, "base.yaml")
    derived = write(tmp_path, "base: base.yaml\nversion: v3\nchanges:\n  - remove: table\n", "v3.yaml")
    assert [o.id for o in load_spec(derived).objects] == ["chair"]


def test_derived_errors_name_the_change(tmp_path):
    write(tmp_path, ROOM, "base.yaml")
    path = write(tmp_path, "base: base.yaml\nchanges:\n  - remove: sofa\n", "bad.yaml")
    with pytest.raises(SceneSpecError) as err:
        load_spec(path)
    assert err.value.field == "changes[0].remove" and "sofa" in str(err.value)
    path = write(tmp_path, "base: base.yaml\nchanges:\n  - explode: table\n", "bad2.yaml")
    with pytest.raises(SceneSpecError, match="changes\\[0\\]: must be one of"):
        load_spec(path)


def test_derived_cycle_is_refused(tmp_path):
    write(tmp_path, "base: b.yaml\n", "a.yaml")
    write(tmp_path, "base: a.yaml\n", "b.yaml")
    with pytest.raises(SceneSpecError, match="cycle"):
        load_spec(tmp_path / "a.yaml")


def test_missing_file_and_builtin():
    with pytest.raises(SceneSpecError, match="does not exist"):
        load_spec("/nonexistent/scene.yaml")
    with pytest.raises(SceneSpecError, match="no built-in scene 'atlantis'"):
        load_spec("atlantis")
    with pytest.raises(SceneSpecError, match="no built-in version"):
        load_spec("bar@nope")


def test_parse_spec_from_text():
    spec = parse_spec(ROOM)
    assert spec.source == "<memory>" and len(spec.objects) == 3


TWO_ROOMS = """\
name: two-rooms
bounds: [0, 0, 6, 6]
walls:
  - {path: [[0, 0], [6, 0], [6, 6], [0, 6], [0, 0]]}
  - {path: [[0, 3], [6, 3]], doors: [{at: 3.0, width: 1.2}]}
spawn: {position: [1, 1]}
objects:
  - {id: sofa, category: sofa, variant: classic, position: [3, 4.5]}
  - {id: table, category: table, variant: square, position: [1.5, 5]}
  - {id: bottle, category: bottle, on: {object: table}}
"""


def test_push_to_wall_stops_at_the_first_wall_even_across_a_door(tmp_path):
    write(tmp_path, TWO_ROOMS, "base.yaml")
    spec = load_spec(write(tmp_path, "base: base.yaml\nchanges:\n  - push_to_wall: {object: sofa, side: south}\n",
                           "v.yaml"))
    # the inner wall's north face is at z = 3.075; the sofa (yaw 0 -> turned to face north) keeps 2 cm
    z = spec.object("sofa").position[1]
    assert 3.3 < z < 3.8


def test_change_errors_point_at_the_change(tmp_path):
    write(tmp_path, TWO_ROOMS, "base.yaml")
    cases = [
        ("  - move: {object: sofa, to: [1.5, 5]}\n", "changes[0].move.position", "overlaps"),
        ("  - push_to_wall: {object: bottle, side: north}\n", "changes[0].push_to_wall.object", "support"),
        ("  - swap: {object: sofa}\n", "changes[0].swap", "variant"),
    ]
    for i, (change, field, word) in enumerate(cases):
        path = write(tmp_path, "base: base.yaml\nchanges:\n" + change, f"c{i}.yaml")
        with pytest.raises(SceneSpecError) as err:
            load_world(str(path))
        assert err.value.field == field and word in str(err.value) and err.value.file == str(path)


def test_swap_to_another_category_takes_its_first_variant(tmp_path):
    write(tmp_path, TWO_ROOMS, "base.yaml")
    spec = load_spec(write(tmp_path, "base: base.yaml\nchanges:\n  - swap: {object: sofa, category: bench}\n", "s.yaml"))
    assert (spec.object("sofa").category, spec.object("sofa").variant) == ("bench", "park")


def test_block_ids_do_not_collide(tmp_path):
    write(tmp_path, TWO_ROOMS, "base.yaml")
    text = ("base: base.yaml\nchanges:\n  - block: {at: [4.5, 1]}\n  - block: {at: [1.5, 2]}\n  - remove: block_1\n"
            "  - block: {at: [4.5, 1]}\n")
    ids = [o.id for o in load_spec(write(tmp_path, text, "b.yaml")).objects if o.category == "barrier"]
    assert sorted(ids) == ["block_1", "block_2"]


def test_unknown_base_names_the_file_and_base(tmp_path):
    path = write(tmp_path, "base: nosuchscene\n", "d.yaml")
    with pytest.raises(SceneSpecError) as err:
        load_spec(path)
    assert err.value.file == str(path) and err.value.field == "base"


def test_base_version_alias():
    assert load_spec("bar@base").ref == "bar"
