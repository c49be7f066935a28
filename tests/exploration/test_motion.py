"""Walking through the black box: reaching a point behind furniture by learning from bumps."""

import math

import numpy as np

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


class _Slot(_Sliding):
    """A plane with blocks no camera sees (no depth image): a move that would take the body's
    centre into one is refused, as the world refuses it; the blocks leave a slot 0.24 m wide
    running from z = 0 to z = 3 at x = 0, open to the north."""

    BLOCKS = ((-3.0, 0.0, -0.12, 3.0), (0.12, 0.0, 3.0, 3.0), (-3.0, -1.0, 3.0, 0.0))

    def __init__(self, start=(0.0, 3.6)):
        from exploreai.app import Pose

        self.pose, self.step = Pose(start[0], 1.6, start[1], 180.0), 0

    def _free(self, x, z):
        return not any(x0 < x < x1 and z0 < z < z1 for x0, z0, x1, z1 in self.BLOCKS)

    def act(self, action):
        from exploreai.app import Control, Pose

        p, self.step = self.pose, self.step + 1
        if action.control is Control.TURN:
            self.pose = Pose(p.x_m, p.y_m, p.z_m, (p.yaw_deg + action.amount) % 360)
            return self._obs()
        if action.control is not Control.MOVE_FORWARD:
            return self._obs()
        fx, fz = p.forward
        n = max(1, int(action.amount / 0.01))
        points = [(p.x_m + fx * action.amount * i / n, p.z_m + fz * action.amount * i / n) for i in range(n + 1)]
        if not all(self._free(*q) for q in points):
            return self._obs(blocked=True)
        self.pose = Pose(points[-1][0], p.y_m, points[-1][1], p.yaw_deg)
        return self._obs()


class _Dogleg(_Slot):
    """Open ground south of z = 0, and from (0, 0) a way 6 cm wide for the body's centre (a gap
    between two parked cars) north-east to (1, 1), then north to a dead end at (1, 2): the body
    only gets in by walking exactly along it, and the walker's planned way back, cell by cell
    over the cells it walked, grazes the sides."""

    LEGS = (((0.0, 0.0), (1.0, 1.0)), ((1.0, 1.0), (1.0, 2.0)))

    def __init__(self):
        from exploreai.app import Pose

        self.pose, self.step = Pose(0.0, 1.6, -0.5, 0.0), 0

    def _free(self, x, z):
        def off(a, b):
            t = max(0.0, min(1.0, ((x - a[0]) * (b[0] - a[0]) + (z - a[1]) * (b[1] - a[1])) / math.dist(a, b) ** 2))
            return math.dist((x, z), (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])))

        return z < 0 or any(off(a, b) < 0.03 for a, b in self.LEGS)


@pytest.mark.parametrize("backs_out", [True, False])
def test_a_walker_wedged_in_a_slot_backs_out_the_way_it_came(backs_out):
    """Down a slot and bumping at its end (every way the map shows out of it is refused), the
    walker walks back the way it came, leg by leg, and plans again from open ground: it reaches
    a point beyond the slot's mouth. Without backing out it bumps about at the slot's end
    until its replans run out (a garage's orbit squeezed between two cars: every later walk
    failed from there, docs/exploration.md)."""
    app = StepLimit(_Slot(), 1000)
    driver = Driver.start(app)
    driver.backs_out = backs_out
    assert driver.go_to(0.0, 0.6, within_m=0.1, phase="far") == "reached"
    driver.go_to(3.0, 1.0, within_m=0.3, phase="far")  # through a block: never reached
    outcome = driver.go_to(3.0, 4.0, within_m=0.3, phase="far")
    assert (outcome == "reached") is backs_out, (outcome, driver.pose)
    assert driver.steps < 1000


def test_backing_out_walks_the_trail_back_exactly_and_stops_on_open_ground():
    from exploreai.exploration.mapping import BLOCKED

    app = _Slot(start=(0.0, 5.0))
    driver = Driver.start(app)
    for z in (4.5, 4.0, 3.5, 2.0, 1.0):  # down into the slot
        assert driver.go_to(0.0, z, within_m=0.1, phase="far") == "reached"
    trail = list(driver.trail)
    assert trail[0] == (0.0, 5.0) and trail[-1] == driver.pose.xz
    # the map knows the slot's sides (as depth would have shown them) up to z = 3.2
    for z in np.arange(0.0, 3.2, 0.1):
        for x in (-0.2, 0.2):
            driver.map.grid[driver.map.cell(x, z)] = BLOCKED
    assert driver._tight()
    assert driver.back_out("return")
    # it stands on a point of the trail, the first one with no obstacle within twice its radius
    at = min(range(len(trail)), key=lambda i: math.dist(trail[i], driver.pose.xz))
    assert math.dist(trail[at], driver.pose.xz) < 1e-9 and at < len(trail) - 1
    assert driver.pose.z_m > 3.2 + 2 * driver.map.body_radius_m - 0.1  # clear of the slot's known sides
    assert trail[at + 1][1] < 3.2 + 2 * driver.map.body_radius_m  # and the first such point back
    assert driver.trail[:-1] == trail[:at] and driver.trail[-1] == driver.pose.xz
    assert not driver._tight()
    assert {w.phase for w in driver.waypoints[-3:]} == {"return"}


@pytest.mark.parametrize("backs_out", [True, False])
def test_a_walker_down_a_narrow_dogleg_gets_out_the_way_it_came(backs_out):
    from exploreai.app import Action

    driver = Driver.start(StepLimit(_Dogleg(), 1000))
    driver.backs_out = backs_out
    driver.act(Action.forward(0.5), "far")  # in, exactly along the way
    driver.act(Action.turn(45), "far")
    driver.act(Action.forward(math.sqrt(2)), "far")
    driver.act(Action.turn(-45), "far")
    driver.act(Action.forward(1.0), "far")
    assert math.dist(driver.pose.xz, (1.0, 2.0)) < 1e-9
    outcome = driver.go_to(-1.0, -1.0, within_m=0.3, phase="far")
    assert (outcome == "reached") is backs_out, (outcome, driver.pose)
