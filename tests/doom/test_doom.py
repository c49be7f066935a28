"""``doom:`` apps: ViZDoom's Freedoom maps behind the App protocol, run for real (headless,
~300 tics a second here). The adapter's controls, pose, depth and field of view are checked against
the game's own object list and label buffer, which only the evaluation side reads."""

import math

import numpy as np
import pytest

from exploreai.app import Action, App, Control, make
from exploreai.errors import ActionError, AppError

vizdoom = pytest.importorskip("vizdoom")

from exploreai.doom.app import (CONTROLS, DEPTH_UNITS_PER_LEVEL, STEP_M, UNITS_PER_M, DoomApp,  # noqa: E402
                                doom_yaw, hfov_for, parse_ref, yaw_to_doom)
from exploreai.oracle.doom import TARGET_CATEGORIES, DoomOracle, label_ids  # noqa: E402

MAP01 = "freedoom2/MAP01"


@pytest.fixture(scope="module")
def app():
    a = DoomApp(MAP01)
    yield a
    a.close()


def _yaw(obs) -> float:
    """The pose's heading in (-180, 180]: 359.99999 is 0."""
    return (obs.pose.yaw_deg + 180.0) % 360.0 - 180.0


def _planar(obs, x_m, z_m):
    """Distance along the view axis, and to the right of it, of a ground point."""
    fx, fz = obs.pose.forward
    rx, rz = obs.pose.right
    dx, dz = x_m - obs.pose.x_m, z_m - obs.pose.z_m
    return dx * fx + dz * fz, dx * rx + dz * rz


def test_a_doom_map_is_an_app_with_a_screen_depth_and_tracked_pose(app):
    assert isinstance(app, App) and app.app_id == "doom:freedoom2/MAP01"
    info = app.info
    assert (info.width, info.height, info.has_depth, info.name, info.version) == (640, 360, True, MAP01, "base")
    # cut from a 640x480 render (90°), its rows resampled to square pixels
    assert app.rendered == (640, 480) and info.hfov_deg == pytest.approx(hfov_for(640, 480)) == 90.0
    assert Control.LOOK not in info.controls and info.controls == CONTROLS
    assert info.step_m == pytest.approx(24 / 32) and len(info.build) == 64
    obs = app.reset(seed=0)
    assert obs.rgb.shape == (360, 640, 3) and obs.rgb.dtype == np.uint8 and obs.step == 0
    assert obs.depth_m.shape == (360, 640) and obs.depth_m.dtype == np.float32
    assert np.isfinite(obs.depth_m).any() and float(np.nanmin(obs.depth_m)) >= 0
    # MAP01's player start: (-192, -192) facing east; eyes 41 units above the floor
    assert (obs.pose.x_m, obs.pose.z_m, obs.pose.yaw_deg) == pytest.approx((-6.0, -6.0, 90.0))
    assert obs.pose.y_m == pytest.approx(41 / UNITS_PER_M)
    assert not any(hasattr(obs, a) for a in ("labels", "labels_buffer", "objects", "state"))  # ground truth stays out


def test_moves_cover_the_distance_asked_and_stop_there(app):
    obs = app.reset(seed=0)
    obs = app.act(Action.turn(-90))  # face north: the corridor
    assert _yaw(obs) == pytest.approx(0.0, abs=0.01)
    for action, (ax, az) in ((Action.forward(1.0), (0.0, 1.0)), (Action.strafe_right(0.5), (0.5, 0.0)),
                             (Action.strafe_left(0.5), (-0.5, 0.0)), (Action.back(0.3), (0.0, -0.3)),
                             (Action.forward(0.07), (0.0, 0.07))):
        before = obs.pose
        obs = app.act(action)
        assert not obs.blocked
        # facing north (+z), right is east (+x)
        assert (obs.pose.x_m - before.x_m, obs.pose.z_m - before.z_m) == pytest.approx((ax, az), abs=0.03), action
        assert _yaw(obs) == pytest.approx(0.0, abs=0.01)
        still = app.act(Action.wait())  # it stopped: no drift afterwards
        assert math.hypot(still.pose.x_m - obs.pose.x_m, still.pose.z_m - obs.pose.z_m) < 0.01
    obs = app.act(Action.turn(30))
    assert obs.pose.yaw_deg == pytest.approx(30.0, abs=0.01)  # + turns right, clockwise from above
    obs = app.act(Action.turn(-200))
    assert _yaw(obs) == pytest.approx(-170.0, abs=0.01)


def test_a_wall_blocks_and_a_look_is_refused(app):
    obs = app.reset(seed=0)
    obs = app.act(Action.turn(90))  # face south: the spawn room's wall, about 1 m away
    blocked = [app.act(Action.forward(1.0)) for _ in range(4)]
    assert blocked[-1].blocked
    assert math.hypot(blocked[-1].pose.x_m - blocked[-2].pose.x_m, blocked[-1].pose.z_m - blocked[-2].pose.z_m) < 0.1
    look = app.act(Action.look(10))
    assert look.blocked and look.pose.pitch_deg == 0.0  # the view stays level (ZDoom's freelook shears)
    with pytest.raises(ActionError, match="within 0..2.0"):
        app.act(Action.forward(2.5))
    with pytest.raises(ActionError, match="finite"):
        app.act(Action.turn(float("nan")))


def test_depth_is_in_metres_and_pixels_are_square(app):
    """Sprites of known position land where a pinhole camera of the reported field of view puts
    them, across and down the frame (Doom's 1.2-tall pixels resampled away), at the depth reported."""
    obs = app.reset(seed=0)
    f = 320 / math.tan(math.radians(obs.hfov_deg / 2))  # the focal length, in pixels, both ways
    across, down, ratios = [], [], []
    for _ in range(24):
        obs = app.act(Action.turn(15))
        ids = label_ids(app.last_state, 360, 640)
        eye = obs.pose.y_m
        for label in app.last_state.labels:
            x, z = label.object_position_x / UNITS_PER_M, label.object_position_y / UNITS_PER_M
            along, right = _planar(obs, x, z)
            mask = ids == label.object_id + 1
            if along < 1.5 or mask.sum() < 20:
                continue
            vs, us = np.nonzero(mask)
            if us.min() <= 0 or us.max() >= 639 or vs.max() >= 359:
                continue
            across.append((us.min() + us.max() + 1) / 2 - (320 + f * right / along))
            floor = label.object_position_z / UNITS_PER_M
            down.append(vs.max() + 1 - (180 + f * (eye - floor) / along))  # the sprite's foot on the floor
            d = obs.depth_m[mask]
            ratios.append(float(np.median(d[np.isfinite(d)])) / along)
    assert len(ratios) >= 8
    assert np.median(ratios) == pytest.approx(1.0, abs=0.08), (np.median(ratios), DEPTH_UNITS_PER_LEVEL)
    assert np.median(np.abs(across)) < 3.0, across  # pixels
    assert np.median(np.abs(down)) < 3.0, down  # pixels: square, not 1.2 tall


def test_the_floor_seen_in_depth_lies_where_the_feet_are(app):
    from exploreai.rays import pixel_ray

    obs = app.reset(seed=0)
    obs = app.act(Action.turn(-90))  # the corridor north of the spawn: a flat floor at height 0
    heights = []
    for v in range(250, 360, 10):  # the floor ahead (the corridor's left wall is left of column 256)
        for u in range(280, 640, 40):
            ray = pixel_ray(obs.pose, u, v, 640, 360, obs.hfov_deg)
            heights.append(obs.pose.y_m + ray[1] * obs.depth_m[v, u])
    # the depth buffer's 0.24 m levels put a floor 2-4 m away within a few centimetres of its height
    assert np.median(heights) == pytest.approx(0.0, abs=0.1) and np.max(np.abs(heights)) < 0.25, heights


def test_the_oracle_lists_the_maps_things_and_renders_labels_at_any_pose(app):
    oracle = DoomOracle(MAP01, 640, 360)
    try:
        objects = oracle.objects()
        assert len(objects) == 101  # MAP01's things without monsters, less the player
        stim = [o for o in objects if o.variant == "Stimpack"]
        assert {(o.position[0], o.position[2]) for o in stim} >= {(-3.0, 0.0), (-5.0, 0.0)}
        assert all(o.category == "health" and o.size_m[0] > 0.3 for o in stim)
        assert {o.category for o in objects} <= set(TARGET_CATEGORIES) | {"remains", "gore", "other"}
        assert oracle.spawn().xz == pytest.approx((-6.0, -6.0))
        # the app's own frame at a pose, and the oracle's second game warped to the same pose, agree
        app.reset(seed=0)
        obs = app.act(Action.turn(-60))
        mine = label_ids(app.last_state, 360, 640, oracle._instances)
        assert (mine > 0).sum() > 200
        theirs = oracle.instance_ids(obs.pose)
        both = (mine > 0) & (mine == theirs)
        assert both.sum() / max((mine > 0).sum(), 1) > 0.9
        # and through the app: the current pose is answered from the app's own labels
        assert np.array_equal(DoomOracle.for_app(app).instance_ids(obs.pose), mine)
    finally:
        oracle.close()


def test_names_resolutions_and_fields_of_view_are_checked():
    assert parse_ref("freedoom2/map01").map == "MAP01"
    assert parse_ref("freedoom1/E1M1").wad.name == "freedoom1.wad"
    for bad, msg in (("MAP01", "WAD/MAPxx"), ("freedoom2/LEVEL1", "WAD/MAPxx"), ("/nope/x.wad/MAP01", "not a WAD"),
                     ("freedoom2/MAP01@no such", "version must be"), ("freedoom2/MAP01@nosuch", "no such version")):
        with pytest.raises(AppError, match=msg):
            parse_ref(bad)
    with pytest.raises(AppError, match="fixed resolutions"):
        DoomApp(MAP01, width=641, height=360)
    with pytest.raises(AppError, match="fixed resolutions"):
        DoomApp(MAP01, width=640, height=480)  # no 640-wide render is 576 tall
    with pytest.raises(AppError, match="follows the resolution"):
        DoomApp(MAP01, hfov_deg=106.3)  # it is 90° at 640x360
    with pytest.raises(AppError, match="reset"):
        DoomApp(MAP01).act(Action.wait())
    assert doom_yaw(0) == 90 and doom_yaw(90) == 0 and yaw_to_doom(doom_yaw(33.0)) == pytest.approx(33.0)
    assert STEP_M == 0.75


def test_doom_is_registered_and_made_by_name():
    app = make("doom:freedoom2/MAP02", width=320, height=180, depth=False)
    try:
        assert app.info.app_id == "doom:freedoom2/MAP02" and not app.info.has_depth
        obs = app.reset(seed=1)
        assert obs.rgb.shape == (180, 320, 3) and obs.depth_m is None
    finally:
        app.close()
    from exploreai.app import registered

    assert "doom:freedoom2/MAP01" in registered()


def _manifest_with(tmp_path, views, required=1):
    import json

    from exploreai.evaluation.manifest import load_manifest

    target = {"id": "stimpack_0", "category": "health", "position": [-3.0, 0.0, 0.0], "views": views,
              "required": required}
    path = tmp_path / "m.yaml"
    path.write_text("format: exploreai-manifest/1\nscene: freedoom2/MAP01\nstatus: draft\ntargets:\n  - "
                    + json.dumps(target) + "\n")
    return load_manifest(path)


def test_a_target_without_sides_is_one_confirmed_view(tmp_path):
    from exploreai.errors import ManifestError
    from exploreai.evaluation.score import Observation as Seen, sides_captured

    m = _manifest_with(tmp_path, ["any"])
    t = m.targets[0]
    assert t.views == ("any",) and t.required == 1
    seen = Seen("t1", "health", -3.0, 0.0, "partial", frozenset({"front"}), True, True, (10.0,))
    assert sides_captured(seen, t) == {"any"}
    unseen = Seen("t2", "health", -3.0, 0.0, "failed", frozenset(), False, False, ())
    assert sides_captured(unseen, t) == frozenset()  # a trace without a confirmed view shows nothing
    for bad in (["any", "front"], ["all"]):
        with pytest.raises(ManifestError, match="views"):
            _manifest_with(tmp_path, bad)


def test_the_frozen_doom_manifests_load_and_describe_the_maps_things():
    from exploreai.evaluation import load_manifest, manifest_path

    for name, n in (("MAP01", 6), ("MAP02", 62), ("MAP03", 19)):
        m = load_manifest(manifest_path(f"freedoom2/{name}"))  # frozen: the checksum verifies
        assert m.status == "frozen" and len(m.targets) == n
        assert all(t.views == ("any",) and t.required == 1 and t.category in TARGET_CATEGORIES for t in m.targets)
        assert m.scene_sha256 == DoomApp(f"freedoom2/{name}").info.build
        oracle = DoomOracle(f"freedoom2/{name}", 160, 90)  # another resolution than the draft's: same ids
        try:
            things = {o.id: o for o in oracle.objects()}
        finally:
            oracle.close()
        for t in m.targets:  # every target is one of the map's things, where the game puts it
            assert t.id in things and things[t.id].position == pytest.approx(t.position, abs=1e-3), t.id


def test_an_exploration_of_a_doom_map_is_recorded_and_scored(tmp_path):
    """The engine on MAP01 with the oracle detector (an upper bound on perception; the Doom
    detector's runs are in docs/doom.md): the EKB loads, the run is scored against the frozen
    manifest, and it documents some of the spawn region's health items (4 of 6 here, the run ending
    after 960 of its 1,200 steps; the assertion leaves room for one fewer)."""
    import exploreai

    result = exploreai.explore("doom:freedoom2/MAP01", out=tmp_path / "run", detector="oracle", step_budget=1200,
                               video=False, width=320, height=180)
    assert result.ekb.run["appId"] == "doom:freedoom2/MAP01" and result.ekb.run["scene"] == "freedoom2/MAP01"
    assert result.score is not None and result.score.targets == 6
    assert result.score.completed >= 3, result.score


def test_a_changed_version_of_a_map_removes_moves_and_swaps_things(tmp_path, monkeypatch):
    from exploreai.doom.edit import write_version

    monkeypatch.setenv("EXPLOREAI_DOOM_VERSIONS", str(tmp_path))
    base = DoomOracle(MAP01, 160, 90)
    try:
        things = {o.id: (o.position[0], o.position[2]) for o in base.objects()}
        stims = sorted(t for t in things if t.startswith("stimpack_"))
    finally:
        base.close()
    path = write_version(MAP01, "changed", things=things, remove=[stims[0]], move={stims[1]: (0.5, -0.25)},
                         swap={stims[2]: "Medikit"})
    assert path == tmp_path / "freedoom2" / "MAP01@changed.wad"
    app = make("doom:freedoom2/MAP01@changed", width=160, height=90)
    try:
        assert app.info.version == "changed" and app.info.build != DoomApp(MAP01).info.build
        assert app.reset(seed=0).pose.xz == pytest.approx((-6.0, -6.0))  # the rest of the map as it was
    finally:
        app.close()
    changed = DoomOracle("freedoom2/MAP01@changed", 160, 90)
    try:
        now = [(o.variant, round(o.position[0], 2), round(o.position[2], 2)) for o in changed.objects()]
    finally:
        changed.close()
    assert len(now) == len(things) - 1
    x0, z0 = things[stims[0]]
    x1, z1 = things[stims[1]]
    x2, z2 = things[stims[2]]
    assert ("Stimpack", round(x0, 2), round(z0, 2)) not in now
    assert ("Stimpack", round(x1 + 0.5, 2), round(z1 - 0.25, 2)) in now
    assert ("Medikit", round(x2, 2), round(z2, 2)) in now
    with pytest.raises(AppError, match="no thing 'nosuch_1'"):
        write_version(MAP01, "bad", things=things, remove=["nosuch_1"])
    with pytest.raises(AppError, match="choose one of"):
        write_version(MAP01, "bad", things=things, swap={stims[0]: "Cyberdemon"})


def test_the_cli_writes_a_changed_version_and_names_a_bad_change(tmp_path, monkeypatch):
    from typer.testing import CliRunner

    from exploreai.cli import app as cli

    monkeypatch.setenv("EXPLOREAI_DOOM_VERSIONS", str(tmp_path))
    ok = CliRunner().invoke(cli, ["doom-version", MAP01, "v2", "--remove", "stimpack_1", "--move", "stimpack_2:0.5,0"])
    assert ok.exit_code == 0 and "1 removed, 1 moved, 0 swapped" in ok.output
    assert (tmp_path / "freedoom2" / "MAP01@v2.wad").is_file()
    bad = CliRunner().invoke(cli, ["doom-version", MAP01, "v3", "--move", "stimpack_2:east"])
    assert bad.exit_code != 0 and "DX,DZ must be two numbers" in bad.output


def test_the_orbit_sees_from_the_images_that_a_sprite_has_no_sides():
    """A Doom thing is a picture that turns to face every viewer: its box stays flat towards the
    camera all along the orbit (the depth image), so the orbit stops after 40° with the front's
    confirmed view, which completes it; the app hands over no flag saying so."""
    from exploreai.evaluation.oracle_detector import OracleDetector
    from exploreai.exploration.centre import Target, centre_on
    from exploreai.exploration.motion import Driver
    from exploreai.exploration.orbit import orbit_capture

    app = DoomApp(MAP01)
    try:
        app.reset(seed=0)
        oracle = DoomOracle.for_app(app)
        stim = next(o for o in oracle.objects() if o.id == "stimpack_3")  # in the spawn's room, (-3, 0)
        driver = Driver.start(app)
        assert driver.go_to(stim.position[0] - 2.5, stim.position[2], within_m=0.3, phase="far") == "reached"
        detector = OracleDetector(oracle, classes=TARGET_CATEGORIES)
        target = Target("health", stim.position[0], stim.position[2], width_m=0.6, height_m=0.3)
        assert centre_on(driver, detector, target) is not None
        result = orbit_capture(driver, detector, target)
    finally:
        app.close()
    assert "without sides" in result.unsided, result.decisions
    assert [s.side for s in result.shots if s.confirmed] == ["front"]
    # here the wall 20° clockwise sends the orbit back the other way, where 50° of flat frames end
    # it: 10 frames, where the paper's orbit takes 28 for four sides in the open
    assert len(result.frames) <= 12, len(result.frames)


def test_injected_changes_to_a_map_come_with_their_ground_truth(tmp_path, monkeypatch):
    """``exploreai inject doom:...``: changes drawn among the manifest's targets, written as a version
    and checked through its oracle, with ground truth in the world's format; bad asks are named."""
    import json

    from typer.testing import CliRunner

    from exploreai.cli import app as cli
    from exploreai.evaluation import load_manifest, manifest_path
    from exploreai.evaluation.doom_inject import SEPARATION_M, inject_doom

    monkeypatch.setenv("EXPLOREAI_DOOM_VERSIONS", str(tmp_path))
    res = CliRunner().invoke(cli, ["inject", "doom:freedoom2/MAP03", "--out", str(tmp_path / "v.truth.json"),
                                   "--count", "6"])
    assert res.exit_code == 0, res.output
    truth = json.loads((tmp_path / "v.truth.json").read_text())
    assert truth["format"] == "exploreai-injection/1" and truth["base"] == "doom:freedoom2/MAP03"
    assert [c["kind"] for c in truth["changes"]] == ["move", "swap", "remove"] * 2
    targets = {t.id: t for t in load_manifest(manifest_path("freedoom2/MAP03")).targets}
    places = []
    for c in truth["changes"]:
        (e,) = c["expected"]
        t = targets[c["detail"]["object"]]  # every change is to a target the tester can reach
        assert e["category"] == {"move": "moved", "swap": "wrong_object", "remove": "missing"}[c["kind"]]
        assert e["target_category"] == t.category and e["position"] == list(t.position)
        here = [(t.position[0], t.position[2])]
        if c["kind"] == "move":
            assert 1.5 <= math.dist(e["to"][::2], e["position"][::2]) <= 3.0 + 1e-6
            here.append(tuple(e["to"][::2]))
        places.append(here)
    # changes kept apart, where the things stood and where they stand
    assert all(math.dist(a, b) >= SEPARATION_M for i, one in enumerate(places) for other in places[i + 1:]
               for a in one for b in other)
    # the version is there to explore: one thing fewer than the base (a removal each two of six)
    version = DoomOracle("freedoom2/MAP03@v", 160, 90)
    base = DoomOracle("freedoom2/MAP03", 160, 90)
    try:
        assert len(version.objects()) == len(base.objects()) - 2
    finally:
        version.close()
        base.close()
    again = inject_doom("freedoom2/MAP03", seed=0, count=6, version="v")
    assert again.truth() == truth  # same seed, same draw
    for args, field in ((["--kinds", "add"], "kinds"), (["--count", "0"], "count")):
        bad = CliRunner().invoke(cli, ["inject", "doom:freedoom2/MAP03", "--out", str(tmp_path / "w.truth.json"), *args])
        assert bad.exit_code != 0 and f"inject: {field}:" in str(bad.exception or bad.output)
    bad = CliRunner().invoke(cli, ["inject", "doom:freedoom2/MAP03", "--out", str(tmp_path / "w.yaml")])
    assert bad.exit_code != 0 and ".truth.json" in str(bad.exception or bad.output)


def test_a_jittered_spawn_is_walked_to_and_differs_by_seed():
    """``spawn_jitter_m`` with a seed moves the start as the world's does (up to 0.5 m along x and
    z, turned up to 30°), by walking in the game, and the step count starts after it."""
    from exploreai.evaluation.jitter import SPAWN_JITTER

    app = DoomApp(MAP01, **SPAWN_JITTER)
    try:
        spawn = app.reset(seed=None).pose  # no seed: the map's own start
        starts = []
        for seed in (0, 1, 2):
            obs = app.reset(seed=seed)
            starts.append(obs.pose)
            assert math.hypot(obs.pose.x_m - spawn.x_m, obs.pose.z_m - spawn.z_m) <= 0.5 * math.sqrt(2) + 0.05
            assert abs((obs.pose.yaw_deg - spawn.yaw_deg + 180) % 360 - 180) <= 30.5
            assert app.act(Action.wait()).pose is not None and app._step == 1  # the walk was not the tester's
        assert app.reset(seed=1).pose.xz == pytest.approx(starts[1].xz, abs=1e-6)  # a seed repeats its start
        assert len({(round(p.x_m, 2), round(p.z_m, 2)) for p in starts}) == 3
    finally:
        app.close()
