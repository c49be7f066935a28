"""The AI2-THOR adapter against ai2thor's real ``Event`` class over metadata shaped as AI2-THOR 5's
(``tests/thor/controller.py``). No Unity build runs here: these tests check the adapter's mapping of
controls, poses, refusals and failures, not AI2-THOR."""

import pytest

from exploreai.app import Action, App, make
from exploreai.errors import ActionError, AppError

from .controller import EYE_M, RecordedController


def _app(**kw):
    made = []

    def factory(*args):
        made.append(RecordedController(*args))
        return made[-1]

    return make("thor:FloorPlan203", controller=factory, **kw), made


def test_a_thor_scene_is_an_app_with_the_tested_headset_view():
    app, made = _app(width=160, height=90)
    assert isinstance(app, App)
    assert not made  # the controller (Unity) starts on first use, not in the constructor
    info = app.info
    assert (info.app_id, info.name, info.width, info.height, info.has_depth) == \
        ("thor:FloorPlan203", "FloorPlan203", 160, 90, True)
    assert info.build.startswith("ai2thor ")
    with app:
        obs = app.reset(seed=0)
        assert made[0].calls[0] == ("reset", {"scene": "FloorPlan203"})
        assert obs.rgb.shape == (90, 160, 3) and obs.depth_m.shape == (90, 160) and obs.step == 0
        # the camera, not the agent's body: its height, and the horizontal field of view from the vertical
        assert obs.pose.y_m == pytest.approx(EYE_M) and obs.hfov_deg == pytest.approx(90.0)
        assert not hasattr(obs, "metadata")
    assert made[0].stopped


@pytest.mark.parametrize("action, call", [
    (Action.forward(0.5), ("MoveAhead", {"moveMagnitude": 0.5})),
    (Action.back(0.3), ("MoveBack", {"moveMagnitude": 0.3})),
    (Action.strafe_left(0.2), ("MoveLeft", {"moveMagnitude": 0.2})),
    (Action.strafe_right(0.2), ("MoveRight", {"moveMagnitude": 0.2})),
    (Action.turn(30), ("RotateRight", {"degrees": 30.0})),
    (Action.turn(-45), ("RotateLeft", {"degrees": 45.0})),
    (Action.look(10), ("LookUp", {"degrees": 10.0})),
    (Action.look(-10), ("LookDown", {"degrees": 10.0})),
    (Action.wait(), ("Pass", {})),
])
def test_each_control_is_the_matching_thor_action(action, call):
    app, made = _app()
    with app:
        app.reset()
        app.act(action)
        assert made[0].calls[-1] == call


def test_the_pose_follows_the_tester_conventions():
    app, _ = _app()
    with app:
        start = app.reset().pose
        east = app.act(Action.turn(90)).pose
        assert east.yaw_deg == pytest.approx(90.0)
        moved = app.act(Action.forward(0.5)).pose  # facing +x: x grows, as Pose.forward says
        assert (moved.x_m - start.x_m, moved.z_m - start.z_m) == pytest.approx((0.5, 0.0))
        up = app.act(Action.look(10)).pose
        assert up.pitch_deg == pytest.approx(10.0)  # AI2-THOR's horizon is -10: it counts looking down
        west = app.act(Action.turn(-180)).pose
        assert west.yaw_deg == pytest.approx(270.0)


def test_a_refused_move_is_blocked_and_leaves_the_pose():
    app, _ = _app()
    with app:
        obs = app.reset()
        for _ in range(10):
            before, obs = obs, app.act(Action.forward(0.5))
            if obs.blocked:
                break
        assert obs.blocked and obs.pose == before.pose and obs.step > 0
        assert not app.act(Action.turn(180)).blocked
        assert app.act(Action.look(-70)).blocked  # past AI2-THOR's 60° look-down limit


def test_bad_inputs_and_a_thor_that_cannot_start_give_clear_errors():
    app, _ = _app()
    with pytest.raises(AppError, match="call reset"):
        app.act(Action.turn(10))
    app.reset()
    with pytest.raises(ActionError, match=r"move_forward: metres must be within 0..2.0 \(got 5.0\)"):
        app.act(Action.forward(5.0))
    with pytest.raises(AppError, match="scene must be an AI2-THOR scene name"):
        make("thor:some/path")

    def no_build(*args):
        raise RuntimeError("Unable to download build from https://s3-us-west-2.amazonaws.com/ai2-thor-public/")

    broken = make("thor:FloorPlan203", controller=no_build)
    with pytest.raises(AppError, match=r"AI2-THOR could not start \(RuntimeError: Unable to download build"):
        broken.reset()


def test_the_oracle_reads_objects_from_the_metadata_the_tester_never_gets():
    from exploreai.oracle import ThorOracle

    app, _ = _app()
    with app:
        app.reset()
        objects = {o.category: o for o in ThorOracle(app).objects()}
    assert set(objects) == {"Sofa", "Television", "TVStand"}
    tv = objects["Television"]
    assert tv.position == pytest.approx((1.8, 0.75, 0.0)) and tv.size_m == pytest.approx((0.1, 0.7, 1.2))
    assert tv.support == "TVStand|+01.85|+00.00|+00.00" and tv.yaw_deg == 270.0
    with pytest.raises(NotImplementedError, match="second controller"):
        ThorOracle(app).instance_ids(None)


def test_the_explorer_runs_on_a_thor_app(tmp_path):
    from exploreai.runner import explore

    app, made = _app(width=160, height=90)
    result = explore(app, out=tmp_path / "run", detector="yolo", max_scan_cycles=1, step_budget=120, video=False)
    assert result.ekb.run["appId"] == "thor:FloorPlan203" and result.score is None
    assert result.ekb.run["endReason"] in ("finished", "budget_exhausted")
    assert any(name == "RotateRight" for name, _ in made[0].calls)  # it swept
