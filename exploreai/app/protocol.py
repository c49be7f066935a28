"""The black-box boundary: an application the tester can only see and drive.

Shaped like ``gymnasium.Env``: ``reset(*, seed=None)``, ``act(action)``, ``close()``; usable
as a context manager. Nothing here exposes a scene graph; ground truth lives behind
:mod:`exploreai.oracle`, which exploration code may not import.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

from .types import Action, AppInfo, Observation

__all__ = ["App", "AppBase"]


@runtime_checkable
class App(Protocol):
    """A running 3D application under test."""

    @property
    def info(self) -> AppInfo: ...

    def reset(self, *, seed: int | None = None) -> Observation: ...

    def act(self, action: Action) -> Observation: ...

    def close(self) -> None: ...

    def __enter__(self) -> "App": ...

    def __exit__(self, *exc: object) -> None: ...


class AppBase:
    """Mixin with the context-manager half of :class:`App`."""

    def close(self) -> None:  # pragma: no cover - overridden
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
