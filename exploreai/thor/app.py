"""``thor:FloorPlan203``: AI2-THOR behind the :class:`App` protocol.

The tester gets what a headset user gets: ``event.frame``, ``event.depth_frame`` (where asked),
and the tracked camera pose (the agent's position and heading, the camera's height and horizon).
``event.metadata["objects"]`` is ground truth: :mod:`exploreai.oracle.thor` reads it, exploration
code cannot (this package is behind the same import ban as the world and the oracle).

AI2-THOR starts a Unity build it downloads on first use; these machines cannot download it, so
this adapter has only been tested against ``ai2thor.server.Event`` objects built from metadata
shaped like the real API's (``tests/thor``). No figure in this repository comes from an AI2-THOR run.
"""

from __future__ import annotations

import math
from typing import Any, Callable

from ..app.protocol import AppBase
from ..app.types import Action, AppInfo, Control, Observation, Pose
from ..errors import ActionError, AppError

__all__ = ["ThorApp", "MAX_MOVE_M", "hfov_from_vfov"]

MAX_MOVE_M = 2.0  # as the embedded world: one input moves at most this far
#: the tester's controls as AI2-THOR actions: (action for a positive amount, for a negative one, argument)
_ACTIONS = {
    Control.MOVE_FORWARD: ("MoveAhead", "MoveBack", "moveMagnitude"),
    Control.MOVE_BACK: ("MoveBack", "MoveAhead", "moveMagnitude"),
    Control.STRAFE_LEFT: ("MoveLeft", "MoveRight", "moveMagnitude"),
    Control.STRAFE_RIGHT: ("MoveRight", "MoveLeft", "moveMagnitude"),
    Control.TURN: ("RotateRight", "RotateLeft", "degrees"),
    Control.LOOK: ("LookUp", "LookDown", "degrees"),
}


def hfov_from_vfov(vfov_deg: float, width: int, height: int) -> float:
    """AI2-THOR's ``fieldOfView`` is Unity's vertical one; the tester works with the horizontal."""
    return math.degrees(2 * math.atan(math.tan(math.radians(vfov_deg) / 2) * width / height))


def vfov_from_hfov(hfov_deg: float, width: int, height: int) -> float:
    return math.degrees(2 * math.atan(math.tan(math.radians(hfov_deg) / 2) * height / width))


def _controller(scene: str, width: int, height: int, hfov_deg: float, depth: bool):
    from ai2thor.controller import Controller  # a heavy import, and it starts Unity

    return Controller(scene=scene, width=width, height=height, renderDepthImage=depth, snapToGrid=False,
                      fieldOfView=vfov_from_hfov(hfov_deg, width, height), gridSize=0.05, visibilityDistance=10.0)


class ThorApp(AppBase):
    """An AI2-THOR scene. ``controller``: a factory ``(scene, width, height, hfov_deg, depth) ->
    Controller``-like object with ``step(action=..., **args)``, ``reset(scene)`` and ``stop()``
    (the default starts ``ai2thor.controller.Controller``; the tests pass one over recorded events)."""

    def __init__(self, scene: str, *, width: int = 640, height: int = 360, hfov_deg: float = 90.0,
                 depth: bool = True, controller: Callable[..., Any] | None = None) -> None:
        if not scene or "/" in scene:
            raise AppError(f"thor: scene must be an AI2-THOR scene name such as FloorPlan203 (got {scene!r})")
        if not (16 <= width <= 1280 and 16 <= height <= 720):
            raise AppError(f"thor:{scene}: resolution must be within 16x16..1280x720 (got {width}x{height})")
        self.scene, self.width, self.height, self.hfov_deg, self.depth = scene, width, height, hfov_deg, depth
        self._factory = controller or _controller
        self._controller = None
        self.last_event = None  # the evaluation side's (exploreai.oracle.thor); never in an Observation
        self._step = -1

    @property
    def info(self) -> AppInfo:
        return AppInfo(f"thor:{self.scene}", self.width, self.height, self.hfov_deg, self.depth,
                       controls=tuple(Control), name=self.scene, version="base", build=self._build())

    def _build(self) -> str:
        try:
            import ai2thor.build

            return f"ai2thor {ai2thor.build.COMMIT_ID}"
        except Exception:  # an ai2thor without its build module: no checksum to report
            return ""

    def _open(self):
        if self._controller is None:
            try:
                self._controller = self._factory(self.scene, self.width, self.height, self.hfov_deg, self.depth)
            except AppError:
                raise
            except Exception as exc:  # ai2thor raises plain exceptions for a missing build, a dead Unity
                raise AppError(f"thor:{self.scene}: AI2-THOR could not start ({type(exc).__name__}: {exc}); it "
                               "downloads a Unity build on first use and needs a display or a GPU "
                               "for it") from exc
        return self._controller

    def reset(self, *, seed: int | None = None) -> Observation:
        controller = self._open()
        event = self._call(lambda: controller.reset(self.scene), "reset")
        self._step = 0
        return self._observation(event, blocked=False)

    def act(self, action: Action) -> Observation:
        if self._step < 0:
            raise AppError(f"thor:{self.scene}: call reset() before act()")
        if not isinstance(action, Action):
            raise ActionError(f"act() takes an Action (got {type(action).__name__})")
        c, amount = action.control, float(action.amount)
        if not math.isfinite(amount):
            raise ActionError(f"{c.value}: amount must be finite (got {amount})")
        controller = self._controller
        if c is Control.WAIT or amount == 0:
            event = self._call(lambda: controller.step(action="Pass"), "Pass")
        elif c in _ACTIONS:
            if c in (Control.MOVE_FORWARD, Control.MOVE_BACK, Control.STRAFE_LEFT, Control.STRAFE_RIGHT) and \
                    not 0 <= amount <= MAX_MOVE_M:
                raise ActionError(f"{c.value}: metres must be within 0..{MAX_MOVE_M} (got {amount})")
            positive, negative, arg = _ACTIONS[c]
            name = positive if amount > 0 else negative
            event = self._call(lambda: controller.step(action=name, **{arg: abs(amount)}), name)
        else:
            raise ActionError(f"unsupported control {c!r}")
        self._step += 1
        # a refused move (a wall, furniture) or a look past the camera's limits: the app said no
        return self._observation(event, blocked=not event.metadata["lastActionSuccess"])

    def _call(self, fn, what: str):
        try:
            event = fn()
        except Exception as exc:
            raise AppError(f"thor:{self.scene}: {what} failed in AI2-THOR ({type(exc).__name__}: {exc})") from exc
        self.last_event = event
        return event

    def _observation(self, event, blocked: bool) -> Observation:
        m = event.metadata
        agent = m["agent"]
        frame = event.frame
        if frame is None or frame.shape != (self.height, self.width, 3):
            got = None if frame is None else frame.shape
            raise AppError(f"thor:{self.scene}: event.frame must be ({self.height}, {self.width}, 3) (got {got})")
        depth = event.depth_frame if self.depth else None
        if self.depth and depth is None:
            raise AppError(f"thor:{self.scene}: no event.depth_frame (start the controller with renderDepthImage)")
        camera_y = m.get("cameraPosition", {}).get("y", agent["position"]["y"])
        pose = Pose(float(agent["position"]["x"]), float(camera_y), float(agent["position"]["z"]),
                    float(agent["rotation"]["y"]) % 360.0, -float(agent["cameraHorizon"]))  # horizon + looks down
        hfov = hfov_from_vfov(float(m["fov"]), self.width, self.height) if "fov" in m else self.hfov_deg
        return Observation(frame, pose, hfov, self._step, blocked,
                           None if depth is None else depth.astype("float32", copy=False))

    def close(self) -> None:
        controller, self._controller = self._controller, None
        if controller is not None:
            controller.stop()

    def __repr__(self) -> str:
        return f"ThorApp({self.scene!r}, {self.width}x{self.height})"
