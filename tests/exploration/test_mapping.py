"""The tester's own walkability map: learned from blocked moves and depth, planned over with A*."""

import math

import numpy as np
import pytest

from exploreai.app import Action, Pose, make
from exploreai.exploration.mapping import BLOCKED, FREE, WALKED, LocalMap


def test_planning_around_a_wall_learned_from_bumps():
    m = LocalMap((0.0, 0.0), size_m=20)
    # a wall along x = 2 from z = -3 to z = 3, learned by bumping into it heading east
    for z in [i * 0.2 for i in range(-15, 16)]:
        m.mark_blocked(Pose(1.5, 1.6, z, 90.0), (1.0, 0.0), 0.3)
    path = m.plan((0.0, 0.0), (4.0, 0.0))
    assert path is not None and math.dist(path[-1], (4.0, 0.0)) < 0.2
    # it goes round the end of the wall, never through it
    assert max(abs(z) for _, z in path) > 3.0
    crossings = [az + (bz - az) * (2 - ax) / (bx - ax) for (ax, az), (bx, bz) in zip([(0.0, 0.0)] + path, path)
                 if (ax - 2) * (bx - 2) < 0]  # where it crosses x = 2
    assert len(crossings) == 1 and abs(crossings[0]) > 3.0, crossings


def test_no_path_when_enclosed():
    m = LocalMap((0.0, 0.0), size_m=10)
    for a in range(0, 360, 5):
        h = (math.sin(math.radians(a)), math.cos(math.radians(a)))
        m.mark_blocked(Pose(0.0, 1.6, 0.0, a), h, 0.5)
    assert m.plan((0.0, 0.0), (3.0, 3.0)) is None


def test_walked_cells_stay_walkable_and_a_bump_outranks_depth():
    m = LocalMap((0.0, 0.0), size_m=10)
    m.mark_free((0.0, 0.0), (1.0, 0.0))
    assert m.state(0.5, 0.0) == WALKED
    m.mark_blocked(Pose(0.0, 1.6, 0.0, 90.0), (1.0, 0.0), 0.3)
    assert m.state(0.45, 0.0) == WALKED  # it walked there: a later bump does not undo that
    m.grid[m.cell(1.45, 0.0)] = FREE  # depth thought it free
    m.mark_blocked(Pose(1.0, 1.6, 0.0, 90.0), (1.0, 0.0), 0.3)
    assert m.state(1.45, 0.0) == BLOCKED


def test_depth_marks_walls_and_floor():
    with make("world:living-room", depth=True, width=160, height=90) as app:
        obs = app.reset()
        obs = app.act(Action.turn(180))  # the south wall is 0.8 m behind the spawn (3.5, 0.8)
        m = LocalMap(obs.pose.xz, size_m=20)
        m.integrate_depth(obs)
    # the wall's inner face is at z 0.075: the 0.1 m cell holding it (z 0.0-0.1) is blocked, the
    # floor from the next cell on is free
    assert m.state(3.5, 0.05) == BLOCKED
    assert m.state(3.5, 0.15) == FREE and m.state(3.5, 0.5) == FREE


def test_depth_tells_a_wall_from_a_table_the_eye_looks_over():
    with make("world:living-room", depth=True, width=320, height=180) as app:
        app.reset()  # spawn (3.5, 0.8) facing north, the sofa ahead: round it by the east
        for action in [Action.turn(90)] + [Action.forward(0.5)] * 4 + [Action.turn(-90)] + \
                [Action.forward(0.5)] * 4 + [Action.turn(-90)]:
            obs = app.act(action)
        m = LocalMap(obs.pose.xz, size_m=20)
        m.integrate_depth(obs)  # facing west along z 2.8: the coffee table (3.5, 3.8) and the west wall
    table = [m.cell(3.5 + dx, 3.8 + dz) for dx in np.arange(-0.5, 0.51, 0.1) for dz in np.arange(-0.5, 0.51, 0.1)]
    assert any(m.grid[rc] == BLOCKED for rc in table)  # the body cannot pass it...
    assert not any(m.tall[rc] for rc in table)  # ...but it stands below the see-over height
    wall = [m.cell(x, obs.pose.z_m) for x in (0.0, 0.05, 0.1, 0.15)]
    assert any(m.grid[rc] == BLOCKED and m.tall[rc] for rc in wall)


def test_bumps_that_wall_the_body_in_are_forgotten_but_depth_walls_are_not():
    """A refused move marks a strip ahead; if bumps alone enclose the body, forgetting them reopens the way."""
    m = LocalMap((0.0, 0.0), size_m=10)
    for a in range(0, 360, 5):
        h = (math.sin(math.radians(a)), math.cos(math.radians(a)))
        m.mark_blocked(Pose(0.0, 1.6, 0.0, a), h, 0.5)
    assert m.plan((0.0, 0.0), (3.0, 3.0)) is None
    assert m.forget_bumps() and not m.forget_bumps()  # nothing left to forget the second time
    assert m.plan((0.0, 0.0), (3.0, 3.0)) is not None


def test_a_narrow_way_walked_before_stays_a_way_out_when_obstacles_seen_since_close_it():
    """Obstacles seen beside a way the body walked (a stair's side walls, from the ledge above)
    can leave it narrower than the planner's clearance: no way at all, until the walked cells are
    let through (the fallback ``Driver.go_to`` takes once forgetting bumps has not helped)."""
    m = LocalMap((0.0, 0.0), size_m=10)
    m.grid[m.cell(0.0, 1.0)[0], :] = BLOCKED  # a wall across z = 1 ...
    m.mark_free((0.0, 0.0), (0.0, 2.0))  # ... through a gap the body walked, up onto the ledge
    r, c = m.cell(0.0, 1.0)
    m.grid[r, c] = WALKED
    m.grid[r, c - 2:c] = BLOCKED  # the gap's jambs, seen in depth: 0.1 m either side of the trail
    m.grid[r, c + 1:c + 3] = BLOCKED
    assert m.plan((0.0, 2.0), (0.0, -2.0)) is None
    assert not m.forget_bumps()  # depth saw them: nothing to forget
    path = m.plan((0.0, 2.0), (0.0, -2.0), through_walked=True)
    assert path is not None and math.dist(path[-1], (0.0, -2.0)) < 0.2
    assert m.plan((0.0, 2.0), (0.0, -2.0)) is None  # the fallback leaves the cached cost as it was
    m.grid[r, c] = BLOCKED  # where nothing was walked there is no way, fallback or not
    assert m.plan((0.0, 2.0), (0.0, -2.0), through_walked=True) is None


def test_the_cached_clearance_cost_equals_a_fresh_one():
    """Only the window around changed cells is recomputed; the result is the same as from scratch."""
    import numpy as np

    from exploreai.exploration.mapping import UNKNOWN, _clearance

    rng = np.random.default_rng(0)
    for size_m in (30, 32):  # 300 cells (compared cell by cell), 320 (8 cells at a time)
        m = LocalMap((0.0, 0.0), size_m=size_m)
        k = max(1, math.ceil(m.body_radius_m / m.res_m))
        for _ in range(40):
            r, c = rng.integers(0, m.n, 2)
            h, w = rng.integers(1, 30, 2)
            m.grid[r:r + h, c:c + w] = rng.choice([BLOCKED, FREE, UNKNOWN])
            assert np.array_equal(m.clearance_cost(), _clearance(m.grid, k))


def test_approach_goals_with_a_view_of_the_target_come_before_those_behind_a_wall():
    from exploreai.exploration.goals import approach_goals

    m = LocalMap((0.0, 0.0), size_m=20)
    m.grid[:] = FREE
    for z in [i * 0.05 for i in range(-60, 61)]:  # a wall along x = 1.0, the target 0.6 m west of it
        m.grid[m.cell(1.0, z)] = BLOCKED
    target = (0.4, 0.0)
    assert m.sight_blocked((1.6, 0.0), target, 0.2) and not m.sight_blocked((-0.8, 0.0), target, 0.2)
    # standing east of the wall, the nearest point (east, through the wall) no longer comes first
    goals = approach_goals(m, target, 1.2, (3.0, 0.0), body_m=0.2)
    assert goals[0][0] < 1.0 and not m.sight_blocked(goals[0], target, 0.2)
    assert approach_goals(m, target, 1.2, (3.0, 0.0))[0][0] > 1.0  # without body_m: the old order


def test_looking_over_a_table_is_allowed_only_when_asked_for():
    from exploreai.exploration.goals import approach_goals

    m = LocalMap((0.0, 0.0), size_m=20)
    m.grid[:] = FREE
    _block(m, 0.2, 1.2, -0.5, 0.5, tall=False)  # a table between the far side and a chair at (-0.3, 0)
    target, far = (-0.3, 0.0), (1.8, 0.0)
    assert m.sight_blocked(far, target, 0.25)  # the body's way, and the eye's by default
    assert not m.sight_blocked(far, target, 0.25, look_over=True)
    m.tall[m.cell(0.7, 0.0)] = True  # something tall on the table
    assert m.sight_blocked(far, target, 0.25, look_over=True)
    m.tall[:] = False
    goals = approach_goals(m, target, 2.1, (4.0, 0.0), body_m=0.25, look_over=True)
    assert goals[0][0] > 1.5  # across the table, straight ahead, comes first
    assert approach_goals(m, target, 2.1, (4.0, 0.0), body_m=0.25)[0][0] < 1.5


def test_a_plan_from_off_the_map_finds_no_way_and_leaves_the_cost_alone():
    import numpy as np

    m = LocalMap((0.0, 0.0), size_m=20)
    before = m.clearance_cost().copy()
    assert m.plan((15.0, 0.0), (1.0, 1.0)) is None and m.plan((0.0, -10.5), (1.0, 1.0)) is None
    assert np.array_equal(m.clearance_cost(), before)
    assert m.plan((0.0, 0.0), (1.0, 1.0)) is not None


def _block(grid, x0, x1, z0, z1, tall=True):
    """Obstacle cells as depth marks them: ``tall`` above the see-over height (a wall, a chair's
    back, a shelf), or low (a table)."""
    for x in np.arange(x0, x1 + 1e-9, grid.res_m / 2):
        for z in np.arange(z0, z1 + 1e-9, grid.res_m / 2):
            r, c = grid.cell(x, z)
            grid.grid[r, c] = BLOCKED
            grid.tall[r, c] = tall


def test_a_wall_beside_a_side_walls_it_off_but_a_chair_hemming_it_in_does_not():
    grid = LocalMap((5.0, 5.0), size_m=20.0)
    # a shelf 1 m wide at (5, 5.2) against a wall running east-west at z 5.45..5.55 (its north side)
    _block(grid, 2.0, 8.0, 5.45, 5.55)
    _block(grid, 4.5, 5.5, 5.05, 5.35)
    assert grid.wall_beside((5.0, 5.2), 0.5, 0.0)  # north: the wall runs on past both its ends
    assert not grid.wall_beside((5.0, 5.2), 0.5, 180.0)  # south: the open room
    # a table 0.96 m wide at (2, 2) with a chair 0.5 m wide north of it: hemmed in, not walled off
    _block(grid, 1.52, 2.48, 1.52, 2.48)
    _block(grid, 1.75, 2.25, 2.55, 3.05)
    assert not grid.wall_beside((2.0, 2.0), 0.48, 0.0)
    # one flank closed (a table's corner against the wall) is not yet a wall: both must be
    _block(grid, 2.5, 3.2, 2.55, 3.05)
    assert not grid.wall_beside((2.0, 2.0), 0.48, 0.0)
    _block(grid, 0.8, 1.5, 2.55, 3.05)
    assert grid.wall_beside((2.0, 2.0), 0.48, 0.0)
    # a chair at (7, 2) with a long low table along its north side (a banquet): not walled off,
    # the eye looks over it
    _block(grid, 6.0, 8.0, 2.3, 3.3, tall=False)
    assert not grid.wall_beside((7.0, 2.0), 0.23, 0.0)


def test_sides_not_reached_stay_expected_unless_walled_off():
    from types import SimpleNamespace

    from exploreai.exploration.document import unwalled as _unwalled

    grid = LocalMap((5.0, 5.0), size_m=20.0)
    _block(grid, 2.0, 8.0, 5.45, 5.55)  # a wall north of a shelf at (5, 5.2)
    _block(grid, 4.5, 5.5, 5.05, 5.35)
    # the orbit (front to the south, bearing 180) reached only the front and right
    reachable, open_sides = _unwalled(SimpleNamespace(map=grid), {"front": True, "right": True},
                                      (5.0, 5.2), 0.5, 180.0)
    assert open_sides == ["left"]  # east of the shelf (its left) is open room; its back (north) is the wall
    assert reachable == {"front": True, "right": True, "back": False, "left": True}


def test_a_chair_between_its_table_and_a_wall_can_still_be_stood_at_from_its_open_end():
    from types import SimpleNamespace

    from exploreai.exploration.document import unwalled as _unwalled
    from exploreai.exploration.mapping import FREE

    grid = LocalMap((5.0, 5.0), size_m=20.0)
    grid.grid[:, :] = FREE  # a room seen in depth
    # a chair at (5, 1.15) between a table to its north and the south wall, which runs east-west
    _block(grid, 4.5, 5.5, 1.55, 2.5, tall=False)  # the table
    _block(grid, 0.0, 10.0, 0.35, 0.72)  # the wall, a hand behind the chair
    _block(grid, 4.8, 5.2, 0.95, 1.35)  # the chair itself
    east = 90.0
    assert not grid.wall_beside((5.0, 1.15), 0.25, east)  # the eye looks over the table on one flank
    _block(grid, 4.5, 5.5, 1.55, 2.5)  # a sideboard there instead
    assert grid.wall_beside((5.0, 1.15), 0.25, east)  # sideboard on one flank, wall on the other
    assert grid.clear_stand((5.0, 1.15), 0.25, east)  # yet the floor east of it is open
    _block(grid, 5.4, 5.5, 0.72, 1.55)  # a partition closing its east end
    assert not grid.clear_stand((5.0, 1.15), 0.25, east)
    # the sides not reached: east is now closed; west stays open
    reachable, open_sides = _unwalled(SimpleNamespace(map=grid), {"front": True, "back": True},
                                      (5.0, 1.15), 0.25, 0.0)
    assert open_sides == ["left"] and not reachable["right"]


def test_a_point_is_seen_blocked_only_for_an_obstacle_depth_showed_within_the_bodys_reach():
    m = LocalMap((0.0, 0.0), size_m=10)
    m.grid[m.cell(1.0, 0.0)] = BLOCKED  # an obstacle seen in depth at (1.0, 0.0)
    assert m.seen_blocked((1.0, 0.0)) and m.seen_blocked((1.15, 0.0))  # within the body's 0.25 m less half a cell
    assert not m.seen_blocked((1.35, 0.0))  # the body fits beside it
    assert not m.seen_blocked((0.0, 0.0))  # nothing seen there
    m.mark_blocked(Pose(2.5, 1.6, 2.0, 90.0), (1.0, 0.0), 1.0)  # a refused 1 m move marks a strip ahead of it
    assert not m.seen_blocked((3.0, 2.0))  # a bump's strip is wider than what stopped the body: not proof
    m.mark_free((1.0, -1.0), (1.0, 1.0))  # the body walked through where depth saw the obstacle
    assert not m.seen_blocked((1.0, 0.0))
    assert m.seen_blocked((100.0, 0.0))  # off the map


def test_a_gap_the_body_fits_through_closes_on_the_map_and_opens_squeezed():
    """A wall across the whole map with a 0.6 m gap (the 0.5 m body fits): the planner's usual
    margin (the radius rounded up to whole cells) closes it; squeezed (the radius from obstacle
    cells' centres) it plans through the gap, and only there."""
    m = LocalMap((0.0, 0.0), size_m=20.0)
    r, _ = m.cell(0.0, 2.0)
    for c in range(m.n):
        x, _ = m.centre(r, c)
        if abs(x) > 0.3:
            m.grid[r, c] = BLOCKED
    assert m.plan((0.0, 0.0), (0.0, 4.0), 0.2) is None
    assert m.plan((0.0, 0.0), (0.0, 4.0), 0.2, through_walked=True) is None
    path = m.plan((0.0, 0.0), (0.0, 4.0), 0.2, squeeze=True)
    assert path is not None and math.dist(path[-1], (0.0, 4.0)) <= 0.2
    crossing = [p for p in path if abs(p[1] - 2.0) < 0.15]
    assert all(abs(x) < 0.3 for x, _ in crossing)
    # a gap narrower than the body stays shut, squeezed or not
    for c in range(m.n):
        x, _ = m.centre(r, c)
        m.grid[r, c] = BLOCKED if abs(x) > 0.2 else m.grid[r, c]
    assert m.plan((0.0, 0.0), (0.0, 4.0), 0.2, squeeze=True) is None
