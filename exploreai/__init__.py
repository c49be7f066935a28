"""exploreai: agentic exploration knowledge bases for black-box VR and 3D applications.

``import exploreai`` is cheap: it sets the offline environment and exposes the public API;
heavy libraries (open3d, ultralytics, torch) load on first use.
"""

from __future__ import annotations

from ._env import configure_offline

configure_offline()

from .app import Action, App, Observation, Pose, make, register, registered  # noqa: E402
from . import apps as _apps  # noqa: E402,F401  (registers the built-in app namespaces)
from .errors import ExploreAIError  # noqa: E402


def load(run_dir):
    """Load a run folder as an :class:`~exploreai.ekb.EKB` (graph, presets, networkx view, metrics)."""
    from .ekb import load as _load

    return _load(run_dir)


def explore(app="living-room", **kwargs):
    """Run a whole exploration; returns a :class:`~exploreai.runner.RunResult` (folder, EKB, score).

    ``exploreai.explore("bar", out="runs/bar", task="target:check the shelf bottles")``; see
    :func:`exploreai.runner.explore` for every option.
    """
    from .runner import explore as _explore

    return _explore(app, **kwargs)


def reproduce(base_run, scene=None, **kwargs):
    """Reproduce a baseline run on the same or a changed version, planned from its EKB; returns a
    :class:`~exploreai.reproduction.ReproduceResult` (the run, and what became of each known object).

    ``exploreai.reproduce("runs/lr", "living-room@rearranged", out="runs/lr-v2", budget=700)``; see
    :func:`exploreai.reproduction.reproduce` for every option.
    """
    from .reproduction import reproduce as _reproduce

    return _reproduce(base_run, scene, **kwargs)


def __getattr__(name: str):
    if name in ("Explorer", "ExploreConfig"):  # the step API, imported on first use
        from .exploration import engine

        return getattr(engine, name)
    raise AttributeError(f"module 'exploreai' has no attribute {name!r}")


__version__ = "0.1.0"

__all__ = [
    "Action",
    "App",
    "ExploreAIError",
    "ExploreConfig",
    "Explorer",
    "Observation",
    "Pose",
    "explore",
    "load",
    "make",
    "register",
    "registered",
    "reproduce",
    "__version__",
]
