"""Detectors as exploration code holds them: timed for benchmarks, and reduced to ``detect``.

:func:`opaque_detector` gives the explorer a detector it cannot see behind: the oracle
detector of an upper-bound ablation holds the world's ground truth, and nothing the explorer
holds may lead there (see :mod:`exploreai.app.facade`).
"""

from __future__ import annotations

from typing import Callable

from ..app.types import Observation
from .detector import Detector
from .types import Detection

__all__ = ["TimedDetector", "OpaqueDetector", "opaque_detector"]


class TimedDetector:
    """Wraps a detector and adds up the wall time of its ``detect`` calls."""

    def __init__(self, detector: Detector) -> None:
        self.detector = detector
        self.seconds = 0.0
        self.calls = 0

    def __getattr__(self, name: str):  # name, classes, ... of the wrapped detector
        if name == "detector":  # not set yet (a copy, an unpickling): no recursion
            raise AttributeError(name)
        import time

        t0 = time.perf_counter()  # ``classes`` loads the model on first use: that is detector time too
        try:
            return getattr(self.detector, name)
        finally:
            self.seconds += time.perf_counter() - t0

    def detect(self, obs: Observation) -> list[Detection]:
        import time

        t0 = time.perf_counter()
        try:
            return self.detector.detect(obs)
        finally:
            self.seconds += time.perf_counter() - t0
            self.calls += 1


class OpaqueDetector:
    """A detector reduced to ``name``, ``classes`` and ``detect`` (see :func:`opaque_detector`)."""

    __slots__ = ("name", "_classes", "_detect")

    def __init__(self, name: str, classes: Callable[[], tuple[str, ...]],
                 detect: Callable[[Observation], list[Detection]]) -> None:
        self.name, self._classes, self._detect = name, classes, detect

    @property
    def classes(self) -> tuple[str, ...]:
        """The labels it can give (asked of the detector on use: a model loads on first use)."""
        return self._classes()

    def detect(self, obs: Observation) -> list[Detection]:
        return self._detect(obs)

    def __repr__(self) -> str:
        return f"OpaqueDetector({self.name!r})"


def opaque_detector(detector: Detector) -> OpaqueDetector:
    """``detector`` behind a facade of its name, classes and ``detect``."""
    if isinstance(detector, OpaqueDetector):
        return detector

    def classes() -> tuple[str, ...]:
        return tuple(getattr(detector, "classes", ()))

    def detect(obs: Observation) -> list[Detection]:  # a closure: a bound method's __self__ would lead back
        return detector.detect(obs)

    return OpaqueDetector(getattr(detector, "name", ""), classes, detect)
