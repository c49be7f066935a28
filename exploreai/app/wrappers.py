"""Cross-cutting behaviour as wrappers around an :class:`App`, one concern each."""

from __future__ import annotations

import time

from .protocol import App, AppBase
from .types import Action, AppInfo, Observation
from ..errors import AppError, BudgetExhausted

__all__ = ["Wrapper", "RecordFrames", "StreamFrames", "StepLimit", "StepLimitReached", "WallClockLimit", "Timed"]


class Wrapper(AppBase):
    """Forwards everything to the wrapped app; subclasses override one method."""

    def __init__(self, app: App) -> None:
        self.app = app

    @property
    def info(self) -> AppInfo:
        return self.app.info

    @property
    def unwrapped(self) -> App:
        inner = self.app
        return inner.unwrapped if isinstance(inner, Wrapper) else inner

    def reset(self, *, seed: int | None = None) -> Observation:
        return self.app.reset(seed=seed)

    def act(self, action: Action) -> Observation:
        return self.app.act(action)

    def close(self) -> None:
        self.app.close()

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.app!r})"


class RecordFrames(Wrapper):
    """Keeps every observation's RGB frame in ``frames`` (for videos of a run)."""

    def __init__(self, app: App) -> None:
        super().__init__(app)
        self.frames: list = []

    def reset(self, *, seed: int | None = None) -> Observation:
        obs = self.app.reset(seed=seed)
        self.frames = [obs.rgb]
        return obs

    def act(self, action: Action) -> Observation:
        obs = self.app.act(action)
        self.frames.append(obs.rgb)
        return obs


class StreamFrames(Wrapper):
    """Hands every observation's RGB frame to ``sink`` as it arrives (e.g. a video writer)."""

    def __init__(self, app: App, sink) -> None:
        super().__init__(app)
        self.sink = sink

    def reset(self, *, seed: int | None = None) -> Observation:
        obs = self.app.reset(seed=seed)
        self.sink(obs.rgb)
        return obs

    def act(self, action: Action) -> Observation:
        obs = self.app.act(action)
        self.sink(obs.rgb)
        return obs


class StepLimitReached(BudgetExhausted, AppError):
    """The wrapped app's step budget is spent."""


class StepLimit(Wrapper):
    """Refuses inputs past ``max_steps`` with :class:`StepLimitReached`."""

    def __init__(self, app: App, max_steps: int) -> None:
        super().__init__(app)
        self.max_steps = max_steps
        self.steps_ = 0

    def reset(self, *, seed: int | None = None) -> Observation:
        self.steps_ = 0
        return self.app.reset(seed=seed)

    def act(self, action: Action) -> Observation:
        if self.steps_ >= self.max_steps:
            raise StepLimitReached(f"step budget of {self.max_steps} inputs is spent")
        self.steps_ += 1
        return self.app.act(action)

    @property
    def steps_left(self) -> int:
        return self.max_steps - self.steps_


class WallClockLimit(Wrapper):
    """Refuses inputs once ``seconds`` have passed since ``reset`` with :class:`BudgetExhausted`
    (a run that uses it is not reproducible: how far it gets depends on the machine)."""

    def __init__(self, app: App, seconds: float) -> None:
        super().__init__(app)
        self.seconds = seconds
        self.deadline_ = time.perf_counter() + seconds

    def reset(self, *, seed: int | None = None) -> Observation:
        self.deadline_ = time.perf_counter() + self.seconds
        return self.app.reset(seed=seed)

    def act(self, action: Action) -> Observation:
        if time.perf_counter() > self.deadline_:
            raise BudgetExhausted(f"wall-clock budget of {self.seconds:g} s is spent")
        return self.app.act(action)


class Timed(Wrapper):
    """Adds up the wall time the app spends answering (rendering, for the embedded world)."""

    def __init__(self, app: App) -> None:
        super().__init__(app)
        self.seconds = 0.0
        self.calls = 0

    def reset(self, *, seed: int | None = None) -> Observation:
        t0 = time.perf_counter()
        try:
            return self.app.reset(seed=seed)
        finally:
            self.seconds += time.perf_counter() - t0
            self.calls += 1

    def act(self, action: Action) -> Observation:
        t0 = time.perf_counter()
        try:
            return self.app.act(action)
        finally:
            self.seconds += time.perf_counter() - t0
            self.calls += 1
