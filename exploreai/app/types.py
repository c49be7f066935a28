"""Records that cross the black-box boundary: poses, actions, observations.

Coordinates: metres, ``y`` up. Yaw is a compass heading in degrees: 0 faces ``+z``,
90 faces ``+x`` (Unity's and AI2-THOR's convention). Pitch is positive looking up.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field

import numpy as np

__all__ = ["Control", "Action", "Pose", "Observation", "AppInfo"]


class Control(enum.Enum):
    """The input controls a tester has. Amounts are metres for moves, degrees for turns."""

    MOVE_FORWARD = "move_forward"
    MOVE_BACK = "move_back"
    STRAFE_LEFT = "strafe_left"
    STRAFE_RIGHT = "strafe_right"
    TURN = "turn"  # + turns right (clockwise seen from above)
    LOOK = "look"  # + looks up
    WAIT = "wait"  # no motion; re-render


@dataclass(frozen=True)
class Action:
    """One input: a control and its amount (metres or degrees)."""

    control: Control
    amount: float = 0.0

    @classmethod
    def forward(cls, metres: float) -> "Action":
        return cls(Control.MOVE_FORWARD, metres)

    @classmethod
    def back(cls, metres: float) -> "Action":
        return cls(Control.MOVE_BACK, metres)

    @classmethod
    def strafe_left(cls, metres: float) -> "Action":
        return cls(Control.STRAFE_LEFT, metres)

    @classmethod
    def strafe_right(cls, metres: float) -> "Action":
        return cls(Control.STRAFE_RIGHT, metres)

    @classmethod
    def turn(cls, degrees: float) -> "Action":
        return cls(Control.TURN, degrees)

    @classmethod
    def look(cls, degrees: float) -> "Action":
        return cls(Control.LOOK, degrees)

    @classmethod
    def wait(cls) -> "Action":
        return cls(Control.WAIT, 0.0)


@dataclass(frozen=True)
class Pose:
    """A tracked camera pose, as a VR runtime reports the headset: position and heading."""

    x_m: float
    y_m: float
    z_m: float
    yaw_deg: float
    pitch_deg: float = 0.0

    @property
    def forward(self) -> tuple[float, float]:
        """Unit heading on the ground plane as ``(dx, dz)``."""
        a = math.radians(self.yaw_deg)
        return (math.sin(a), math.cos(a))

    @property
    def right(self) -> tuple[float, float]:
        a = math.radians(self.yaw_deg)
        return (math.cos(a), -math.sin(a))

    @property
    def xz(self) -> tuple[float, float]:
        return (self.x_m, self.z_m)


def _frozen_array(a: np.ndarray | None) -> np.ndarray | None:
    if a is not None and a.flags.writeable:
        a = a.view()
        a.flags.writeable = False
    return a


@dataclass(frozen=True)
class Observation:
    """What the tester sees after an input: the only data exploration code receives.

    ``rgb`` is H×W×3 uint8; ``depth_m`` is H×W float32 planar depth in metres (``inf`` where
    nothing was hit) and is ``None`` unless the app offers depth; ``blocked`` says the last
    motion was refused; ``step`` counts inputs since ``reset``. Arrays are read-only.
    """

    rgb: np.ndarray
    pose: Pose
    hfov_deg: float
    step: int = 0
    blocked: bool = False
    depth_m: np.ndarray | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "rgb", _frozen_array(self.rgb))
        object.__setattr__(self, "depth_m", _frozen_array(self.depth_m))

    @property
    def size(self) -> tuple[int, int]:
        """``(width, height)`` in pixels."""
        return (int(self.rgb.shape[1]), int(self.rgb.shape[0]))


@dataclass(frozen=True)
class AppInfo:
    """What an app says about itself, without revealing its content."""

    app_id: str
    width: int
    height: int
    hfov_deg: float
    has_depth: bool
    controls: tuple[Control, ...] = field(default=tuple(Control))
    name: str = ""  # the app's (or scene's) name, as it reports it
    version: str = ""  # its version ("base" for the first)
    build: str = ""  # a checksum of the build, where the app reports one
    transport: str = ""  # where the app runs when not in this process (a bridge's tcp://HOST:PORT)
    #: how high a step the app's walking climbs, in metres (a character controller's step offset;
    #: Doom's 24 units): ground this much above the feet is not an obstacle. 0: nothing is climbed
    step_m: float = 0.0
