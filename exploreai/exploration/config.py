"""A run's configuration, and what the run records of itself (its :class:`RunInfo`)."""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, field

from ..app import AppInfo
from ..brain import Brain, ScoreWeights
from ..ekb import RunInfo
from ..errors import ConfigError

__all__ = ["ExploreConfig", "run_info"]


@dataclass(frozen=True)
class ExploreConfig:
    query: str = ""  # "" = complete exploration; otherwise the target query ("inspect cars")
    # None: no cap on scan cycles (the run ends when nothing is left to document or sweep from).
    # The default stays the paper's 30 cycles and 6,000 steps: lifted, the six scenes scored less
    # (bar's 218 traces and their recoveries ran into 12,000 steps) though the places of the
    # generalisation benchmark scored more (docs/exploration.md, session 10)
    max_scan_cycles: int | None = 30
    step_budget: int = 6000
    max_wall_s: float | None = None  # optional wall-clock budget (a run using it is not reproducible)
    sweep_steps: int = 12
    orbit_steps: int = 36  # the orbit circle's positions (every 10°: the paper's 36 steps)
    # the longest arc the orbit walks between two frames: 10 (the default) walks every position,
    # as the paper's orbit does; None derives it per orbit from the circle's radius (30° where one
    # sidestep covers it, exploration.orbit.orbit_stride) and refuses points the map has seen
    # blocked without an input; a number caps the derived one (rounded down to a multiple of the
    # circle's 10° that divides the 90° between sides: 20 or 25 walk every 10°, 45 strides 30°).
    # Striding is not the default: over the six scenes it cut 12.5 % of the frames with
    # completeness within the seeds' spread, but lower on the scenes' own spawn (docs/baselines.md)
    orbit_stride_deg: float | None = 10.0
    approach_margin_m: float = 0.9  # approach radius beyond the target's half width
    seed: int = 0
    weights: ScoreWeights = field(default_factory=ScoreWeights)
    ablate: str | None = None
    grouped: bool = True  # group members (chairs of a table, bottles of a shelf) into one group trace
    # complete exploration first sweeps from up to this many frontiers (doorways, unseen parts of
    # a hall), as a tester walks through every room before documenting: far rooms are not left
    # for cycles that never come
    explore_sweeps: int = 6
    # Algorithm 1 walks the orbit's path back to the scan state after each trace and sweeps there
    # again; off, the run goes on from where the orbit began (its path walked back: an orbit may
    # squeeze into a corner the planner sees no way out of) and sweeps only where no sweep was
    # made within state.SWEEP_SPACING_M, as a reproduction does (each trace still counts as a scan
    # cycle, so max_scan_cycles then caps traces). Measured once on the six scenes (seed 0): 12 %
    # fewer frames, 0.856 / 0.932 against 0.912 / 0.950 (docs/baselines.md): not the default
    return_to_scan: bool = True
    run_id: str = "run"

    def __post_init__(self) -> None:
        if self.orbit_stride_deg is not None and not self.orbit_stride_deg > 0:
            raise ConfigError(f"orbit_stride_deg must be a positive number of degrees, not {self.orbit_stride_deg!r}")
        if self.orbit_steps < 4 or self.orbit_steps % 4:
            raise ConfigError(f"orbit_steps must be a positive multiple of 4 (each side's bearing is one of the "
                              f"circle's positions), not {self.orbit_steps!r}")


def _config_json(cfg: ExploreConfig, settings) -> str:
    """What the run's behaviour depends on beyond the record's own fields: the brain's settings,
    the orbit's stride (``"derived"``: :func:`~exploreai.exploration.orbit.orbit_stride`'s; runs
    recorded before it was a setting have none, and walked every 10°) and whether the run returned
    to the scan state after each trace."""
    config = ({"brain": settings} if settings else {}) | {
        "orbit_stride_deg": "derived" if cfg.orbit_stride_deg is None else cfg.orbit_stride_deg,
        "return_to_scan": cfg.return_to_scan}
    return json.dumps(config, sort_keys=True)


def run_info(cfg: ExploreConfig, info: AppInfo, task, brain: Brain, detector, reproduced_from: str = "") -> RunInfo:
    """What the run records of itself: the app's id, its name and version as the app reports them
    (else read off the id: ``world:bar@blocked-door``), its build checksum and camera."""
    app_id = info.app_id
    scene = info.name or app_id.split(":", 1)[-1].split("@")[0]
    version = info.version or (app_id.split("@", 1)[1] if "@" in app_id else "base")
    settings = getattr(brain, "settings", None)
    return RunInfo(cfg.run_id, app_id, scene, version, task.mode, task.query, task.categories,
                   cfg.grouped and task.grouped, brain.name, model=getattr(brain, "model", ""),
                   config_json=_config_json(cfg, settings),
                   detector=detector.name,
                   score_weights=cfg.weights.as_tuple(), max_scan_cycles=cfg.max_scan_cycles or 0,
                   step_budget=cfg.step_budget, seed=cfg.seed, started_at=time.strftime("%Y-%m-%dT%H:%M:%S"),
                   risk_notes=task.risk_notes, build_sha256=info.build, width=info.width, height=info.height,
                   hfov_deg=info.hfov_deg, reproduced_from=reproduced_from, transport=info.transport)
