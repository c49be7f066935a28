"""The app as exploration code sees it: ``info``, ``reset``, ``act``, ``close`` and nothing else.

A wrapper keeps the app it wraps in ``.app`` and offers ``.unwrapped``; from the world's app
those lead on to its scene graph. :func:`opaque` hands exploration code a facade whose only
attributes are the four calls of the :class:`~exploreai.app.App` protocol: the app behind it
is held in the calls' closures, so no attribute path leads from the facade to it. (Python has
no private memory: the facade closes every door an honest reader would use, and the import
contract in ``pyproject.toml`` forbids importing the world or the oracle at all.)
"""

from __future__ import annotations

from typing import Callable

from .protocol import App
from .types import Action, AppInfo, Observation

__all__ = ["Opaque", "opaque"]


class Opaque:
    """An app reduced to the :class:`~exploreai.app.App` protocol (see :func:`opaque`)."""

    __slots__ = ("_info", "_reset", "_act", "_close")

    def __init__(self, info: Callable[[], AppInfo], reset: Callable[..., Observation],
                 act: Callable[[Action], Observation], close: Callable[[], None]) -> None:
        self._info, self._reset, self._act, self._close = info, reset, act, close

    @property
    def info(self) -> AppInfo:
        return self._info()

    def reset(self, *, seed: int | None = None) -> Observation:
        return self._reset(seed=seed)

    def act(self, action: Action) -> Observation:
        return self._act(action)

    def close(self) -> None:
        self._close()

    def __enter__(self) -> "Opaque":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __repr__(self) -> str:
        return f"Opaque({self._info().app_id!r})"


def opaque(app: App) -> Opaque:
    """``app`` behind a facade of the four protocol calls (an :class:`Opaque` is returned as it is)."""
    if isinstance(app, Opaque):
        return app

    def info() -> AppInfo:
        return app.info

    def reset(*, seed: int | None = None) -> Observation:
        return app.reset(seed=seed)

    def act(action: Action) -> Observation:
        return app.act(action)

    def close() -> None:
        app.close()

    return Opaque(info, reset, act, close)
