"""The black-box app boundary: protocol, records, registry, wrappers."""

from .facade import Opaque, opaque
from .protocol import App, AppBase
from .registry import make, namespaces, register, registered
from .types import Action, AppInfo, Control, Observation, Pose
from .wrappers import RecordFrames, StepLimit, StepLimitReached, StreamFrames, Timed, WallClockLimit, Wrapper

__all__ = [
    "Action", "App", "AppBase", "AppInfo", "Control", "Observation", "Opaque", "Pose",
    "RecordFrames", "StepLimit", "StepLimitReached", "StreamFrames", "Timed", "WallClockLimit", "Wrapper",
    "make", "namespaces", "opaque", "register", "registered",
]
