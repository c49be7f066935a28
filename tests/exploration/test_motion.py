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
