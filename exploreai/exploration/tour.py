"""A scripted tour: a stationary 360° sweep, then a walk that turns away from obstacles.

It drives any :class:`~exploreai.app.App` through its controls only, so it doubles as a
smoke test of an app integration. :func:`exploreai.runner.run_tour` writes its frames and video.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterator

from ..app import Action, App, Observation

__all__ = ["TourConfig", "scripted_tour"]


@dataclass(frozen=True)
class TourConfig:
    sweep_steps: int = 12  # the 360° sweep, in equal turns
    walk_steps: int = 48
    step_m: float = 0.3
    avoid_turn_deg: float = 50.0  # turn taken when a step is blocked
    seed: int | None = 0


def scripted_tour(app: App, config: TourConfig = TourConfig()) -> Iterator[Observation]:
    """Yield every observation of the tour, starting with the one from ``reset``."""
    obs = app.reset(seed=config.seed)
    yield obs
    for _ in range(config.sweep_steps):
        obs = app.act(Action.turn(360.0 / config.sweep_steps))
        yield obs
    turn_sign = 1.0
    for _ in range(config.walk_steps):
        obs = app.act(Action.forward(config.step_m))
        yield obs
        if obs.blocked:
            obs = app.act(Action.turn(turn_sign * config.avoid_turn_deg))
            yield obs
            turn_sign = -turn_sign if obs.step % 3 == 0 else turn_sign
