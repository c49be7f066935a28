"""Far-view navigation: walk to a stand near the target, or to the next frontier to sweep from.

Both plan on the tester's learned map (:mod:`~exploreai.exploration.mapping`) and walk with the
:class:`~exploreai.exploration.motion.Driver`; neither looks at the target (that is
:mod:`~exploreai.exploration.centre`'s near view).
"""

from __future__ import annotations

import math

from ..perception.tracking import HEIGHT_PRIOR_M
from ..sides import angle_diff, heading_to
from .centre import Target
from .goals import approach_goals, frontiers, unswept
from .motion import Driver

__all__ = ["approach", "approach_radius", "move_to_frontier", "MAX_FIT_RADIUS_M"]

#: the farthest a tester steps back to fit a tall object's typical height into the frame
MAX_FIT_RADIUS_M = 5.0


def approach_radius(driver: Driver, target: Target, margin_m: float) -> float:
    """``margin_m`` beyond the target's half width, or far enough back for its typical height to
    fit the frame (a tester steps back from a street sign to see all of it). (Fitting the height
    the scans measured instead, where it is more, was tried in session 10 and not kept: the
    generalisation places scored no better, docs/exploration.md.)"""
    obs = driver.obs
    w, h = obs.size
    vfov = 2 * math.atan(math.tan(math.radians(obs.hfov_deg) / 2) * h / w)
    fit = HEIGHT_PRIOR_M.get(target.label, 0.8) / 2 / math.tan(vfov / 2)
    radius = max(target.width_m / 2 + margin_m, min(fit, MAX_FIT_RADIUS_M))
    if not driver.can_look:
        # a view that cannot tilt (Doom): stand far enough back for the object's foot to stay in
        # frame, with a margin (a fifth of the half-height); its foot lies half its typical height
        # below the aim point
        foot = target.height_m - HEIGHT_PRIOR_M.get(target.label, 0.8) / 2
        radius = max(radius, min(abs(driver.pose.y_m - foot) / math.tan(0.8 * vfov / 2), MAX_FIT_RADIUS_M))
    return radius


def approach(driver: Driver, target: Target, radius: float, towards=None, tries: int = 3,
             within_deg: float = 180.0, look_over: bool = False) -> tuple[str, tuple[float, float]]:
    """Walk to a free point at ``radius`` from the target (the one nearest the side ``towards``, by
    default where we stand, and within ``within_deg`` of it); if that way fails, the next point.
    Returns the outcome (``reached``, ``blocked``, ``failed``) and the goal it was for."""
    towards = towards or driver.pose.xz
    goals = approach_goals(driver.map, target.xz, radius, towards, body_m=target.width_m / 2, look_over=look_over)
    aim = heading_to(target.x_m, target.z_m, *towards)
    goals = [g for g in goals if abs(angle_diff(aim, heading_to(target.x_m, target.z_m, *g))) <= within_deg]
    if not goals:
        return "blocked", target.xz
    outcome = "blocked"
    for goal in goals[:tries]:
        outcome = driver.go_to(*goal, within_m=0.4, phase="far")
        if outcome == "reached":
            return outcome, goal
    return outcome, goals[0]


def move_to_frontier(driver: Driver, scan_states: list, tried: list, tries: int = 12) -> bool:
    """Walk to the nearest frontier (or, when depth has already seen past every frontier, the
    nearest free place far from every sweep) not tried before; False when none is left.

    A frontier may lie beyond what the walker can pass (open ground seen past a scene's
    invisible bounds, a yard through a fence): a walk there gives up after a few replans, and
    more frontiers are tried, so a run does not end while reachable ones remain. ``tried`` grows
    by every goal tried."""
    for _ in range(tries):
        visited = scan_states + tried
        goals = frontiers(driver.map, driver.pose.xz, visited) or unswept(driver.map, driver.pose.xz, visited)
        if not goals:
            return False
        goal = goals[0]
        tried.append(goal)
        if driver.go_to(*goal, within_m=0.5, phase="far", max_replans=4) == "reached":
            return True
    return False
