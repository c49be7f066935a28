"""A run's configuration, and what the run records of itself (its :class:`RunInfo`)."""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, field

from ..app import AppInfo
from ..brain import Brain, ScoreWeights
from ..ekb import RunInfo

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
    orbit_steps: int = 36
    approach_margin_m: float = 0.9  # approach radius beyond the target's half width
    seed: int = 0
    weights: ScoreWeights = field(default_factory=ScoreWeights)
    ablate: str | None = None
    grouped: bool = True  # group members (chairs of a table, bottles of a shelf) into one group trace
    # complete exploration first sweeps from up to this many frontiers (doorways, unseen parts of
    # a hall), as a tester walks through every room before documenting: far rooms are not left
    # for cycles that never come
    explore_sweeps: int = 6
    run_id: str = "run"


def run_info(cfg: ExploreConfig, info: AppInfo, task, brain: Brain, detector, reproduced_from: str = "") -> RunInfo:
    """What the run records of itself: the app's id, its name and version as the app reports them
    (else read off the id: ``world:bar@blocked-door``), its build checksum and camera."""
    app_id = info.app_id
    scene = info.name or app_id.split(":", 1)[-1].split("@")[0]
    version = info.version or (app_id.split("@", 1)[1] if "@" in app_id else "base")
    settings = getattr(brain, "settings", None)
    return RunInfo(cfg.run_id, app_id, scene, version, task.mode, task.query, task.categories,
                   cfg.grouped and task.grouped, brain.name, model=getattr(brain, "model", ""),
                   config_json=json.dumps({"brain": settings}, sort_keys=True) if settings else "{}",
                   detector=detector.name,
                   score_weights=cfg.weights.as_tuple(), max_scan_cycles=cfg.max_scan_cycles or 0,
                   step_budget=cfg.step_budget, seed=cfg.seed, started_at=time.strftime("%Y-%m-%dT%H:%M:%S"),
                   risk_notes=task.risk_notes, build_sha256=info.build, width=info.width, height=info.height,
                   hfov_deg=info.hfov_deg, reproduced_from=reproduced_from, transport=info.transport)
