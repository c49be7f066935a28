"""The walker has a body: moves into walls or furniture are refused and reported."""

import pytest

from exploreai.app import Action
from exploreai.errors import ActionError, AppError
from exploreai.world.app import WorldApp


def test_free_move_is_exact(living_room):
    obs = living_room.reset()
    x, z = obs.pose.xz
    obs = living_room.act(Action.forward(0.5))
    assert not obs.blocked
    assert obs.pose.xz == pytest.approx((x, z + 0.5))
    assert obs.step == 1


def test_wall_blocks_and_pose_is_kept(living_room):
    obs = living_room.reset()
    obs = living_room.act(Action.turn(180))  # face the south wall, 0.8 m behind the spawn
    before = obs.pose
    obs = living_room.act(Action.forward(1.0))
    assert obs.blocked
    assert obs.pose == before
    obs = living_room.act(Action.forward(0.2))  # 0.8 - 0.2 leaves room for the body
    assert not obs.blocked


def test_furniture_blocks(living_room):
    living_room.reset()  # spawn (3.5, 0.8) facing north; the sofa's back is at z ~ 1.77
    obs = living_room.act(Action.forward(1.5))
    assert obs.blocked
    assert obs.pose.z_m == pytest.approx(0.8)


def test_strafe_turn_and_look(living_room):
    living_room.reset()
    obs = living_room.act(Action.strafe_right(0.5))
    assert obs.pose.x_m == pytest.approx(4.0)
    obs = living_room.act(Action.turn(-90))
    assert obs.pose.yaw_deg == pytest.approx(270)
    obs = living_room.act(Action.look(100))
    assert obs.pose.pitch_deg == pytest.approx(60)  # clamped


def test_bad_actions_are_refused(living_room):
    living_room.reset()
    with pytest.raises(ActionError, match="0..2.0"):
        living_room.act(Action.forward(-1))
    with pytest.raises(ActionError):
        living_room.act(Action.turn(float("nan")))
    with pytest.raises(ActionError):
        living_room.act("forward")


def test_act_before_reset():
    with pytest.raises(AppError, match="reset"):
        WorldApp("living-room").act(Action.turn(10))


def test_seeded_spawn_jitter_is_reproducible():
    a = WorldApp("bar", width=32, height=18, spawn_jitter_m=0.5)
    b = WorldApp("bar", width=32, height=18, spawn_jitter_m=0.5)
    assert a.reset(seed=3).pose == b.reset(seed=3).pose
    assert a.reset(seed=3).pose != a.reset(seed=4).pose
