"""The black-box app boundary: protocol, records, registry, wrappers."""

from .protocol import App, AppBase
from .registry import make, namespaces, register, registered
from .types import Action, AppInfo, Control, Observation, Pose
from .wrappers import RecordFrames, StepLimit, StepLimitReached, StreamFrames, Timed, Wrapper

__all__ = [
    "Action", "App", "AppBase", "AppInfo", "Control", "Observation", "Pose",
    "RecordFrames", "StepLimit", "StepLimitReached", "StreamFrames", "Timed", "Wrapper",
    "make", "namespaces", "register", "registered",
]
