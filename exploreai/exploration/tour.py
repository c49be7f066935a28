"""A scripted tour: a stationary 360° sweep, then a walk that turns away from obstacles.

It drives any :class:`~exploreai.app.App` through its controls only, so it doubles as a
smoke test of an app integration. ``run_tour`` writes frames and a video.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

from ..app import Action, App, Observation
from ..media import write_png, write_video

__all__ = ["TourConfig", "TourResult", "scripted_tour", "run_tour"]


@dataclass(frozen=True)
class TourConfig:
    sweep_steps: int = 12  # the 360° sweep, in equal turns
    walk_steps: int = 48
    step_m: float = 0.3
    avoid_turn_deg: float = 50.0  # turn taken when a step is blocked
    seed: int | None = 0


@dataclass(frozen=True)
class TourResult:
    frames: int
    blocked: int
    frames_dir: Path | None
    video: Path | None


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


def run_tour(app: App, out_dir: str | Path | None = None, video: str | Path | None = None,
             config: TourConfig = TourConfig(), fps: float = 5.0, frame_every: int = 6) -> TourResult:
    """Run the tour; write every ``frame_every``-th frame as PNG under ``out_dir`` and a video."""
    frames, blocked, count = [], 0, 0
    out = Path(out_dir) if out_dir is not None else None
    for obs in scripted_tour(app, config):
        frames.append(obs.rgb)
        blocked += obs.blocked
        if out is not None and count % frame_every == 0:
            write_png(out / f"frame_{count:04d}.png", obs.rgb)
        count += 1
    video_path = write_video(video, frames, fps) if video is not None else None
    return TourResult(count, blocked, out, video_path)
