"""Walking through the black box: reaching a point behind furniture by learning from bumps."""

import math

import pytest

from exploreai.app import StepLimit, WallClockLimit, make
from exploreai.errors import BudgetExhausted
from exploreai.exploration.motion import Driver
from exploreai.sides import angle_diff, heading_to


def test_angles():
    assert heading_to(0, 0, 1, 0) == pytest.approx(90)
    assert angle_diff(350, 10) == pytest.approx(20) and angle_diff(10, 350) == pytest.approx(-20)


@pytest.mark.parametrize("depth", [False, True])
@pytest.mark.parametrize("goal", [(2.2, 4.9), (3.5, 4.9), (6.3, 3.0)])
def test_go_round_the_furniture(depth, goal):
    # living-room: spawn (3.5, 0.8) facing the back of the sofa (2.5..4.5 x 1.77..2.63); every goal is behind it
    with make("world:living-room", width=96, height=54, depth=depth) as app:
        driver = Driver.start(app)
        outcome = driver.go_to(*goal, within_m=0.3, phase="far")
        assert outcome == "reached", driver.pose
        assert math.dist(driver.pose.xz, goal) <= 0.3
        assert {w.phase for w in driver.waypoints} == {"far"}
        assert driver.steps < 150


def test_budget_is_enforced_by_the_apps_wrappers():
    with make("world:living-room", width=32, height=18) as app:
        limited = StepLimit(app, 3)
        driver = Driver.start(limited)
        with pytest.raises(BudgetExhausted):
            driver.go_to(3.5, 3.05, within_m=0.3, phase="far")
        assert driver.steps == 3 and limited.steps_left == 0
        driver = Driver.start(WallClockLimit(app, 0.0))  # no time at all: the first input is refused
        with pytest.raises(BudgetExhausted, match="wall-clock"):
            driver.go_to(3.5, 3.05, within_m=0.3, phase="far")
        assert driver.steps == 0


class _Sliding:
    """A flat plane with a wall along x = 1 that the body (0.25 m) slides along, as Doom's
    collision does: a move into it is not refused, it goes sideways along the wall instead."""

    def __init__(self):
        from exploreai.app import Pose

        self.pose, self.step = Pose(0.0, 1.6, 0.0, 90.0), 0

    def _obs(self, blocked=False):
        import numpy as np

        from exploreai.app import Observation

        return Observation(np.zeros((18, 32, 3), np.uint8), self.pose, 90.0, self.step, blocked, None)

    def reset(self, *, seed=None):
        return self._obs()

    def act(self, action):
        from exploreai.app import Control, Pose

        p, self.step = self.pose, self.step + 1
        if action.control is Control.TURN:
            self.pose = Pose(p.x_m, p.y_m, p.z_m, (p.yaw_deg + action.amount) % 360)
        elif action.control is Control.MOVE_FORWARD:
            fx, fz = p.forward
            x, z = p.x_m + fx * action.amount, p.z_m + fz * action.amount
            if x > 0.75:  # into the wall: along it instead, the way the move leans (+z if square)
                x, z = 0.75, p.z_m + (1.0 if fz >= 0 else -1.0) * action.amount
            self.pose = Pose(x, p.y_m, z, p.yaw_deg)
        return self._obs()

    def close(self):
        pass


def test_a_body_that_slides_along_a_wall_does_not_walk_back_and_forth_for_ever():
    """Each move into the wall is allowed and slides the body along it, never nearer the point
    beyond: the walker takes it as a bump and replans (it walked to and fro until the budget ran out
    on a Doom map), so the walk ends, unreached, within a bounded number of inputs."""
    app = StepLimit(_Sliding(), 400)
    driver = Driver.start(app)
    assert driver.go_to(2.0, 0.0, within_m=0.3, phase="far") in ("failed", "blocked")
    assert driver.steps < 400 and driver.pose.x_m <= 0.75
