"""The embedded world as a black-box :class:`~exploreai.app.App`.

``WorldApp`` renders first-person frames on the CPU and moves a walker with a body: a
move that would pass through a wall, furniture or the scene bounds is refused and the
observation says ``blocked``. Its scene graph stays private; ground truth is reached only
through :mod:`exploreai.oracle`.
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass
from pathlib import Path

from ..app.protocol import AppBase
from ..app.types import Action, AppInfo, Control, Observation, Pose
from ..errors import ActionError, AppError
from .compile import SceneGeometry, compile_scene
from .layout import OccupancyGrid, validate_layout
from .render import Renderer
from .loader import builtin_scenes, builtin_versions, load_spec
from .spec import SceneSpec, scene_sha256

__all__ = ["World", "WorldApp", "load_world", "list_world_apps"]

MAX_MOVE_M = 2.0
PITCH_LIMIT_DEG = 60.0


@dataclass(frozen=True)
class World:
    """A validated scene: spec, walkable grid and renderable geometry."""

    spec: SceneSpec
    grid: OccupancyGrid
    geometry: SceneGeometry


_CACHE: dict[str, World] = {}


def load_world(ref: str | Path | SceneSpec) -> World:
    """Load, validate and compile a scene (built-in refs are cached per process)."""
    if isinstance(ref, SceneSpec):
        return World(ref, validate_layout(ref), compile_scene(ref))
    key = str(ref)
    builtin = not key.endswith((".yaml", ".yml")) and "/" not in key
    if builtin and key in _CACHE:
        return _CACHE[key]
    spec = load_spec(key)
    world = World(spec, validate_layout(spec), compile_scene(spec))
    if builtin:
        _CACHE[key] = world
    return world


class WorldApp(AppBase):
    """A first-person app over a built-in or spec-file scene.

    ``width``×``height`` up to 1280×720, horizontal FOV ``hfov_deg``; ``depth=True`` adds a
    depth image to each observation; ``spawn_jitter_m`` with a ``seed`` varies the start: the
    spawn moves up to that far along x and z (to a free cell) and turns by up to
    ``spawn_turn_deg`` either way.
    """

    def __init__(self, scene: str | Path | SceneSpec = "bar", *, width: int = 640, height: int = 360,
                 hfov_deg: float = 90.0, depth: bool = False, spawn_jitter_m: float = 0.0,
                 spawn_turn_deg: float = 180.0) -> None:
        if not (16 <= width <= 1280 and 16 <= height <= 720):
            raise AppError(f"resolution must be within 16x16..1280x720 (got {width}x{height})")
        self.scene = scene
        self.width, self.height, self.hfov_deg = width, height, hfov_deg
        self.depth = depth
        self.spawn_jitter_m, self.spawn_turn_deg = spawn_jitter_m, spawn_turn_deg
        self._world: World | None = None
        self._renderer: Renderer | None = None
        self._build: str | None = None
        self._pose: Pose | None = None
        self._step = 0

    def __repr__(self) -> str:
        return f"WorldApp({self.app_id!r}, {self.width}x{self.height})"

    @property
    def app_id(self) -> str:
        ref = self.scene.ref if isinstance(self.scene, SceneSpec) else str(self.scene)
        return f"world:{ref}"

    @property
    def info(self) -> AppInfo:
        spec = self._open().spec
        if self._build is None:
            self._build = scene_sha256(spec)
        return AppInfo(self.app_id, self.width, self.height, self.hfov_deg, self.depth, name=spec.name,
                       version=spec.version, build=self._build)

    def _open(self) -> World:
        if self._world is None:
            self._world = load_world(self.scene)
            self._renderer = Renderer(self._world.geometry, self.width, self.height, self.hfov_deg)
        return self._world

    def reset(self, *, seed: int | None = None) -> Observation:
        world = self._open()
        x, z, yaw = world.spec.spawn
        if self.spawn_jitter_m > 0 and seed is not None:
            rng = random.Random(seed)
            for _ in range(50):
                cx = x + rng.uniform(-self.spawn_jitter_m, self.spawn_jitter_m)
                cz = z + rng.uniform(-self.spawn_jitter_m, self.spawn_jitter_m)
                if world.grid.is_free(cx, cz):
                    x, z = cx, cz
                    break
            yaw = (yaw + rng.uniform(-self.spawn_turn_deg, self.spawn_turn_deg)) % 360
        self._pose = Pose(x, world.spec.eye_height_m, z, yaw % 360, 0.0)
        self._step = 0
        return self._observe(False)

    def act(self, action: Action) -> Observation:
        if self._pose is None:
            raise AppError(f"{self.app_id}: call reset() before act()")
        if not isinstance(action, Action):
            raise ActionError(f"act() takes an Action (got {type(action).__name__})")
        amount = float(action.amount)
        if not math.isfinite(amount):
            raise ActionError(f"{action.control.value}: amount must be finite (got {amount})")
        pose, blocked = self._pose, False
        c = action.control
        if c in (Control.MOVE_FORWARD, Control.MOVE_BACK, Control.STRAFE_LEFT, Control.STRAFE_RIGHT):
            if not 0 <= amount <= MAX_MOVE_M:
                raise ActionError(f"{c.value}: metres must be within 0..{MAX_MOVE_M} (got {amount})")
            fx, fz = pose.forward
            rx, rz = pose.right
            dx, dz = {Control.MOVE_FORWARD: (fx, fz), Control.MOVE_BACK: (-fx, -fz),
                      Control.STRAFE_RIGHT: (rx, rz), Control.STRAFE_LEFT: (-rx, -rz)}[c]
            target = (pose.x_m + dx * amount, pose.z_m + dz * amount)
            if self._world.grid.segment_free(pose.xz, target):
                pose = Pose(target[0], pose.y_m, target[1], pose.yaw_deg, pose.pitch_deg)
            else:
                blocked = True
        elif c is Control.TURN:
            pose = Pose(pose.x_m, pose.y_m, pose.z_m, (pose.yaw_deg + amount) % 360, pose.pitch_deg)
        elif c is Control.LOOK:
            pitch = max(-PITCH_LIMIT_DEG, min(PITCH_LIMIT_DEG, pose.pitch_deg + amount))
            pose = Pose(pose.x_m, pose.y_m, pose.z_m, pose.yaw_deg, pitch)
        elif c is not Control.WAIT:
            raise ActionError(f"unsupported control {c!r}")
        self._pose = pose
        self._step += 1
        return self._observe(blocked)

    def place(self, pose: Pose) -> Observation:
        """Stand the camera at ``pose`` and look (set-up for tests, tools and dataset rendering:
        not part of the :class:`~exploreai.app.App` protocol, so exploration code never has it).
        Resets the app first if it was not."""
        if self._pose is None:
            self.reset()
        self._pose = pose
        return self._observe(False)

    def _observe(self, blocked: bool) -> Observation:
        res = self._renderer.render(self._pose, depth=self.depth)
        return Observation(rgb=res.rgb, pose=self._pose, hfov_deg=self.hfov_deg, step=self._step,
                           blocked=blocked, depth_m=res.depth_m)

    def close(self) -> None:
        self._renderer = None
        self._pose = None


def list_world_apps() -> list[str]:
    out = []
    for name in builtin_scenes():
        out.extend(name if v == "base" else f"{name}@{v}" for v in builtin_versions(name))
    return out
