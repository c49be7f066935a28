import numpy as np
import pytest

from exploreai.app import Action, App, Control, Observation, Pose, RecordFrames, StepLimit, StepLimitReached, make
from exploreai.errors import ExploreAIError, UnknownAppError


def test_observation_is_frozen_and_read_only():
    rgb = np.zeros((4, 6, 3), np.uint8)
    obs = Observation(rgb=rgb, pose=Pose(0, 1.6, 0, 0), hfov_deg=90.0)
    assert obs.size == (6, 4)
    with pytest.raises(AttributeError):
        obs.step = 3
    with pytest.raises(ValueError):
        obs.rgb[0, 0, 0] = 1
    assert obs.depth_m is None


def test_pose_heading_convention():
    north = Pose(0, 0, 0, 0)
    east = Pose(0, 0, 0, 90)
    assert north.forward == pytest.approx((0, 1))
    assert east.forward == pytest.approx((1, 0))
    assert north.right == pytest.approx((1, 0))


def test_registry_makes_world_apps_lazily():
    app = make("world:living-room", width=64, height=36)
    assert isinstance(app, App)
    with app:
        obs = app.reset()
        assert obs.rgb.shape == (36, 64, 3)
        assert app.info.app_id == "world:living-room"


@pytest.mark.parametrize("bad, message", [
    ("nothing", "app id must look like 'namespace:name' (got 'nothing')"),
    ("nosuch:bar", "no app namespace 'nosuch'; registered: world, bridge, thor, doom"),
    ("world:", "app id must look like 'namespace:name' (got 'world:')"),
])
def test_unknown_app_ids_are_clear(bad, message):
    with pytest.raises(UnknownAppError) as err:
        make(bad)
    assert isinstance(err.value, ExploreAIError)
    assert str(err.value) == message


def test_registered_lists_builtin_scenes_and_versions():
    from exploreai.app import registered

    ids = registered()
    for name in ("bar", "cabin", "living-room", "road", "city", "parking"):
        assert f"world:{name}" in ids
    assert "world:bar@missing-stool" in ids


def test_wrappers_record_frames_and_limit_steps(living_room):
    app = StepLimit(RecordFrames(living_room), max_steps=2)
    app.reset()
    app.act(Action.turn(90))
    app.act(Action(Control.WAIT))
    with pytest.raises(StepLimitReached):
        app.act(Action.turn(90))
    assert len(app.app.frames) == 3
    assert "StepLimit(RecordFrames(" in repr(app)
    assert app.unwrapped is living_room
