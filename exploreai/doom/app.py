"""``doom:freedoom2/MAP01``: a Doom map in ViZDoom behind the :class:`App` protocol.

The tester gets what a player sees, and a headset's tracking: the screen buffer, the depth buffer
(the app's optional depth, in metres), and the player's position and heading as a pose. It drives
the game with fine controls: a move of so many metres is thrust, tic by tic, until the player has
covered the distance and stopped (Doom's players have momentum); a turn or a look of so many degrees
is ViZDoom's delta button. God mode, no monsters: the tester explores, it does not fight.

The label buffer and the level's object list are ground truth: :mod:`exploreai.oracle.doom` reads
them through :attr:`DoomApp.last_state`; no :class:`Observation` carries them, and this package is
behind the same import ban as the world and the oracle.

Units: ``UNITS_PER_M`` map units to the metre (the player is 56 units tall, 1.75 m; eyes at 41
units, 1.28 m). Doom's x, y (east, north) and height map to the tester's x, z and y, its angle
(counter-clockwise from east) to a compass yaw (clockwise from north).
"""

from __future__ import annotations

import math
import os
import re
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np

from ..app.protocol import AppBase
from ..app.types import Action, AppInfo, Control, Observation, Pose
from ..errors import ActionError, AppError
from .wad import iwad

__all__ = ["DoomApp", "DoomRef", "parse_ref", "UNITS_PER_M", "DEPTH_UNITS_PER_LEVEL", "STEP_M", "MAX_MOVE_M", "hfov_for",
           "RESOLUTIONS", "PIXEL_ASPECT", "render_size", "square_rows", "CONTROLS", "doom_yaw", "yaw_to_doom"]

UNITS_PER_M = 32.0
#: one step of ViZDoom's 8-bit depth buffer, in map units along the view axis. Measured here:
#: the median depth level over the pixels of 210 sprites of known position against their planar
#: distance (least squares, 50..800 units), 7.58 units a level; ``tests/doom`` re-measures it.
DEPTH_UNITS_PER_LEVEL = 7.58
STEP_M = 24 / UNITS_PER_M  # Doom's players climb steps up to 24 units
MAX_MOVE_M = 2.0  # as the embedded world: one input moves at most this far
MAX_TICS_PER_MOVE = 60  # a move that has not settled by then ends where it is
_SETTLE_TICS = 8  # measured: a new episode ignores movement for its first 7 tics
_BUTTON_PER_UNIT = 32.0  # a delta move button's value per map unit of thrust a tic (50: a run's 1.5625)
_RUN_THRUST = 50 / _BUTTON_PER_UNIT
_STRAFE_THRUST = 40 / _BUTTON_PER_UNIT
_GAME_VARS = ("POSITION_X", "POSITION_Y", "POSITION_Z", "ANGLE", "PITCH", "VIEW_HEIGHT", "VELOCITY_X", "VELOCITY_Y")
#: ViZDoom renders at fixed resolutions only
RESOLUTIONS = ((160, 120), (200, 125), (200, 150), (256, 144), (256, 160), (256, 192), (320, 180), (320, 200),
               (320, 240), (320, 256), (400, 225), (400, 250), (400, 300), (512, 288), (512, 320), (512, 384),
               (640, 360), (640, 400), (640, 480), (800, 450), (800, 500), (800, 600), (1024, 576), (1024, 640),
               (1024, 768), (1280, 720), (1280, 800), (1280, 960), (1280, 1024), (1400, 787), (1400, 875),
               (1400, 1050), (1600, 900), (1600, 1000), (1600, 1200), (1920, 1080))
_IWADS = ("freedoom1", "freedoom2")
#: what the tester can do in Doom: walk, strafe, turn, wait; not look up or down (see ``act``)
CONTROLS = tuple(c for c in Control if c is not Control.LOOK)


#: Doom's pixels are 1.2 times taller than wide (320x200 shown at 4:3); ZDoom keeps that look, so a
#: frame's vertical focal length is 1.2 times its horizontal one. Measured here from the bottoms of
#: 710 floor sprites of known position: 1.24 at 640x360, 1.25 at 640x480 (a sprite's offsets lift
#: its bottom a little); ``tests/doom`` checks what the tester gets after resampling is square.
PIXEL_ASPECT = 1.2


def render_size(width: int, height: int) -> tuple[int, int] | None:
    """The resolution to render a ``width``x``height`` frame of square pixels from: the same width,
    the least height at least ``PIXEL_ASPECT`` times taller (its rows are resampled, its middle kept)."""
    taller = [h for w, h in RESOLUTIONS if w == width and h >= PIXEL_ASPECT * height - 1e-9
              and 3 * w == 4 * h]  # 4:3 renders: where the field of view and the pixel aspect were measured
    return (width, min(taller)) if taller else None


def square_rows(width: int, height: int) -> np.ndarray:
    """For each row of the square-pixel frame, the row of the rendered one it is taken from."""
    _, rendered = render_size(width, height)
    v = np.arange(height, dtype=np.float64)
    src = (rendered - 1) / 2 + (v - (height - 1) / 2) * PIXEL_ASPECT
    return np.clip(np.rint(src), 0, rendered - 1).astype(np.intp)


def hfov_for(width: int, height: int) -> float:
    """The horizontal field of view of a rendered ``width``x``height`` screen: 90° across 4:3, wider
    on a wider one (Hor+): 106.3° at 16:9 (measured here from sprites of known position: 106.5°,
    median of 177). The tester's 640x360 frame is cut from a 640x480 render: 90°."""
    aspect = max(width / height, 4 / 3)
    return math.degrees(2 * math.atan(aspect / (4 / 3)))


def doom_yaw(angle_deg: float) -> float:
    """Doom's angle (counter-clockwise from east) as a compass yaw (clockwise from north)."""
    return (90.0 - angle_deg) % 360.0


def yaw_to_doom(yaw_deg: float) -> float:
    return (90.0 - yaw_deg) % 360.0


@dataclass(frozen=True)
class DoomRef:
    """``freedoom2/MAP01``, ``PATH.wad/MAP01``, either with ``@VERSION`` (an edited copy of the map)."""

    wad: Path
    map: str
    version: str = "base"
    name: str = ""  # as written: freedoom2/MAP01

    @property
    def app_id(self) -> str:
        return f"doom:{self.name}" + ("" if self.version == "base" else f"@{self.version}")


def parse_ref(ref: str) -> DoomRef:
    """Parse a ``doom:`` name; errors name the part that is wrong."""
    text = ref.strip()
    base, _, version = text.partition("@")
    wad_part, sep, map_name = base.rpartition("/")
    if not sep or not wad_part or not re.fullmatch(r"(MAP\d\d|E\dM\d)", map_name.upper()):
        raise AppError(f"doom:{ref}: name must be WAD/MAPxx (freedoom2/MAP01, PATH.wad/MAP03, freedoom1/E1M1)")
    if version and not re.fullmatch(r"[A-Za-z0-9_.-]+", version):
        raise AppError(f"doom:{ref}: version must be letters, digits, '-', '_' or '.' (got {version!r})")
    if wad_part.lower() in _IWADS:
        wad_part = wad_part.lower()
        wad = iwad(wad_part)
    else:
        wad = Path(wad_part).expanduser().resolve()
        if wad.suffix.lower() != ".wad" or not wad.is_file():
            raise AppError(f"doom:{ref}: {wad} is not a WAD file (or name freedoom1 / freedoom2)")
    if version:
        from .versions import version_wad  # an edited copy of the map: <versions>/<wad>/<MAP>@<version>.wad

        wad = version_wad(wad_part, map_name.upper(), version)
    return DoomRef(wad, map_name.upper(), version or "base", base)


def _game(ref: DoomRef, width: int, height: int, depth: bool, labels: bool, sectors: bool = False):
    """A headless ViZDoom game on ``ref``'s map: no monsters, god mode, no HUD, no weapon sprite.
    ``sectors``: the map's sectors and lines on every state (dataset rendering samples poses in them)."""
    import vizdoom as vzd

    g = vzd.DoomGame()
    # ViZDoom writes its settings file where it is told (by default, the working directory's _vizdoom.ini)
    g.set_doom_config_path(os.path.join(tempfile.gettempdir(), f"exploreai-vizdoom-{os.getuid()}.ini"))
    if ref.version == "base":
        g.set_doom_game_path(str(ref.wad))
    else:  # an edited map: a PWAD over its IWAD
        from .versions import base_iwad

        g.set_doom_game_path(str(base_iwad(ref.wad)))
        g.set_doom_scenario_path(str(ref.wad))
    g.set_doom_map(ref.map)
    g.set_screen_resolution(getattr(vzd.ScreenResolution, f"RES_{width}X{height}"))
    g.set_screen_format(vzd.ScreenFormat.RGB24)
    g.set_depth_buffer_enabled(depth)
    g.set_labels_buffer_enabled(labels)
    g.set_objects_info_enabled(labels)
    g.set_sectors_info_enabled(sectors)
    g.set_window_visible(False)
    g.set_sound_enabled(False)
    for setter in ("set_render_hud", "set_render_crosshair", "set_render_weapon", "set_render_decals",
                   "set_render_particles", "set_render_messages", "set_render_corpses", "set_render_screen_flashes"):
        getattr(g, setter)(False)
    g.set_render_effects_sprites(True)
    g.set_available_buttons([vzd.Button.MOVE_FORWARD_BACKWARD_DELTA, vzd.Button.MOVE_LEFT_RIGHT_DELTA,
                             vzd.Button.TURN_LEFT_RIGHT_DELTA, vzd.Button.LOOK_UP_DOWN_DELTA])
    g.set_available_game_variables([getattr(vzd.GameVariable, v) for v in _GAME_VARS])
    g.add_game_args("-nomonsters +sv_cheats 1 +freelook 0")
    g.set_mode(vzd.Mode.PLAYER)
    g.set_episode_timeout(0)
    g.set_console_enabled(False)
    g.init()
    return g


class DoomApp(AppBase):
    """A Doom map. ``game``: a factory ``(ref, width, height, depth, labels) -> DoomGame``-like object
    (the default starts ViZDoom headless). ``labels``: keep the label buffer and the object list on
    :attr:`last_state` for the evaluation side (the oracle detector, dataset rendering).
    ``spawn_jitter_m`` with a ``seed`` varies the start as the world's does (up to that far along x
    and z, turned up to ``spawn_turn_deg``): the player walks there in the game, so a wall stops it."""

    def __init__(self, ref: str, *, width: int = 640, height: int = 360, hfov_deg: float | None = None,
                 depth: bool = True, labels: bool = True, game: Callable[..., Any] | None = None,
                 spawn_jitter_m: float = 0.0, spawn_turn_deg: float = 0.0) -> None:
        self.ref = parse_ref(ref)
        rendered = render_size(width, height)
        if rendered is None:
            raise AppError(f"{self.ref.app_id}: ViZDoom renders at fixed resolutions; no {width}-wide one is "
                           f"{PIXEL_ASPECT}x as tall as {height} (e.g. 640x360, 320x180, 256x144, 1280x720)")
        self.rendered = rendered
        self._rows = square_rows(width, height)
        natural = hfov_for(*rendered)
        if hfov_deg is not None and abs(hfov_deg - natural) > 0.5:
            raise AppError(f"{self.ref.app_id}: the field of view follows the resolution in Doom "
                           f"({natural:.1f}° at {width}x{height}; got hfov_deg={hfov_deg})")
        self.width, self.height, self.hfov_deg, self.depth, self.labels = width, height, natural, depth, labels
        self._factory = game or _game
        self.spawn_jitter_m, self.spawn_turn_deg = spawn_jitter_m, spawn_turn_deg
        self._game = None
        self._var_ids = None  # ViZDoom's GameVariable members for _GAME_VARS, looked up once
        self.last_state = None  # the evaluation side's (exploreai.oracle.doom); never in an Observation
        self._step = -1

    @property
    def app_id(self) -> str:
        return self.ref.app_id

    @property
    def info(self) -> AppInfo:
        return AppInfo(self.app_id, self.width, self.height, self.hfov_deg, self.depth, controls=CONTROLS,
                       name=self.ref.name, version=self.ref.version, build=self._build(), step_m=STEP_M)

    def _build(self) -> str:
        """The map's WAD checksum (and the IWAD's, for an edited map): which content was explored."""
        from .wad import wad_sha256

        return wad_sha256(self.ref.wad)

    def _open(self):
        if self._game is None:
            try:
                self._game = self._factory(self.ref, *self.rendered, self.depth, self.labels)
            except AppError:
                raise
            except Exception as exc:  # ViZDoom raises its own exceptions for a bad WAD or map
                raise AppError(f"{self.app_id}: ViZDoom could not start ({type(exc).__name__}: {exc})") from exc
        return self._game

    def reset(self, *, seed: int | None = None) -> Observation:
        self._step = -1  # until the new episode stands: no act on a half-reset game
        game = self._open()
        try:
            if seed is not None:
                game.set_seed(int(seed) % (2**31))
            game.new_episode()
            game.send_game_command("god")
            game.advance_action(_SETTLE_TICS)  # the player cannot move in a new level's first tics
        except Exception as exc:
            raise AppError(f"{self.app_id}: new episode failed ({type(exc).__name__}: {exc})") from exc
        self._step = 0
        if self.spawn_jitter_m > 0 and seed is not None:
            self._jitter(seed)
        return self._observe(False)

    def _jitter(self, seed: int) -> None:
        """Walk from the spawn to a point up to ``spawn_jitter_m`` along x and z (the game's own
        collision stops the walk at a wall) and turn up to ``spawn_turn_deg`` from the spawn's
        heading: set-up, not the tester's inputs (the step count starts after it)."""
        import random

        from ..sides import angle_diff

        rng = random.Random(seed)
        dx, dz = (rng.uniform(-self.spawn_jitter_m, self.spawn_jitter_m) for _ in range(2))
        obs = self._observe(False)
        spawn_yaw = obs.pose.yaw_deg
        if math.hypot(dx, dz) > 0.01:
            self.act(Action.turn(angle_diff(spawn_yaw, math.degrees(math.atan2(dx, dz)))))
            obs = self.act(Action.forward(min(math.hypot(dx, dz), MAX_MOVE_M)))
        yaw = spawn_yaw + rng.uniform(-self.spawn_turn_deg, self.spawn_turn_deg)
        self.act(Action.turn(angle_diff(obs.pose.yaw_deg, yaw)))
        self._step = 0

    def act(self, action: Action) -> Observation:
        if self._step < 0:
            raise AppError(f"{self.app_id}: call reset() before act()")
        if not isinstance(action, Action):
            raise ActionError(f"act() takes an Action (got {type(action).__name__})")
        c, amount = action.control, float(action.amount)
        if not math.isfinite(amount):
            raise ActionError(f"{c.value}: amount must be finite (got {amount})")
        blocked = False
        if c in (Control.MOVE_FORWARD, Control.MOVE_BACK, Control.STRAFE_LEFT, Control.STRAFE_RIGHT):
            if not 0 <= amount <= MAX_MOVE_M:
                raise ActionError(f"{c.value}: metres must be within 0..{MAX_MOVE_M} (got {amount})")
            blocked = self._move(c, amount * UNITS_PER_M)
        elif c is Control.TURN:
            self._tic([0, 0, amount % 360.0 if amount % 360.0 <= 180 else amount % 360.0 - 360.0, 0])
        elif c is Control.LOOK:
            # the view stays level: ZDoom's freelook shears the picture (it shifts the horizon)
            # instead of turning the camera, which no pinhole model of a pose describes
            self._tic([0, 0, 0, 0])
            blocked = amount != 0
        elif c is Control.WAIT:
            self._tic([0, 0, 0, 0])
        else:
            raise ActionError(f"unsupported control {c!r}")
        self._step += 1
        return self._observe(blocked)

    def _move(self, c: Control, units: float) -> bool:
        """Thrust, tic by tic, so that the player covers ``units`` along the control's direction and
        stops there, with no drift across it: each tic's displacement is the momentum plus the
        thrust (Doom: ``x += v + T``, then ``v = (v + T) * friction``); the thrust asks for half the
        distance left on each axis, within what a running player can add or take off in a tic
        (forward and sideways buttons, turned into the player's frame). Blocked: it covered less
        than half of the distance (a wall, a step too high, a ledge)."""
        v = self._vars()
        x0, y0, a = v["POSITION_X"], v["POSITION_Y"], math.radians(v["ANGLE"])
        turn = {Control.MOVE_FORWARD: 0.0, Control.MOVE_BACK: math.pi, Control.STRAFE_LEFT: math.pi / 2,
                Control.STRAFE_RIGHT: -math.pi / 2}[c]
        ux, uy = math.cos(a + turn), math.sin(a + turn)  # the move's direction
        fx, fy = math.cos(a), math.sin(a)  # the player's forward, and right (clockwise from above)
        rx, ry = fy, -fx
        stalled = 0
        for _ in range(MAX_TICS_PER_MOVE):
            dx, dy = v["POSITION_X"] - x0, v["POSITION_Y"] - y0
            along = dx * ux + dy * uy
            left_u, left_w = units - along, -(dx * -uy + dy * ux)  # still to go; drift across, to undo
            vx, vy = v["VELOCITY_X"], v["VELOCITY_Y"]
            if abs(left_u) < 0.5 and abs(left_w) < 0.5 and abs(vx) + abs(vy) < 0.1:
                break
            # the displacement wanted this tic, in the world frame, less the momentum already there
            want_x = 0.5 * (left_u * ux - left_w * uy) - vx
            want_y = 0.5 * (left_u * uy + left_w * ux) - vy
            fwd = max(-_RUN_THRUST, min(_RUN_THRUST, want_x * fx + want_y * fy))
            side = max(-_STRAFE_THRUST, min(_STRAFE_THRUST, want_x * rx + want_y * ry))
            self._tic([fwd * _BUTTON_PER_UNIT, side * _BUTTON_PER_UNIT, 0, 0])
            before = (v["POSITION_X"], v["POSITION_Y"])
            v = self._vars()
            moved = math.hypot(v["POSITION_X"] - before[0], v["POSITION_Y"] - before[1])
            stalled = stalled + 1 if moved < 0.05 and abs(left_u) >= 0.5 else 0
            if stalled >= 3:  # thrust that moves nothing: against a wall
                break
        self._settle()
        v = self._vars()
        done = (v["POSITION_X"] - x0) * ux + (v["POSITION_Y"] - y0) * uy
        return done < 0.5 * units

    def _settle(self) -> None:
        """Brake until the player stands still (after a move cut short, a slide along a wall)."""
        for _ in range(MAX_TICS_PER_MOVE):
            v = self._vars()
            vx, vy = v["VELOCITY_X"], v["VELOCITY_Y"]
            if abs(vx) + abs(vy) < 0.1:
                return
            a = math.radians(v["ANGLE"])
            fx, fy = math.cos(a), math.sin(a)
            fwd = max(-_RUN_THRUST, min(_RUN_THRUST, -(vx * fx + vy * fy)))
            side = max(-_STRAFE_THRUST, min(_STRAFE_THRUST, -(vx * fy - vy * fx)))
            self._tic([fwd * _BUTTON_PER_UNIT, side * _BUTTON_PER_UNIT, 0, 0])

    def _tic(self, buttons: list[float]) -> None:
        try:
            self._game.make_action([float(b) for b in buttons], 1)  # one tic; the state (and frame) updates
        except Exception as exc:
            raise AppError(f"{self.app_id}: the game stopped ({type(exc).__name__}: {exc})") from exc
        if self._game.is_episode_finished():
            raise AppError(f"{self.app_id}: the episode ended (the player left the map, or it timed out)")

    def _vars(self) -> dict[str, float]:
        """The player's position, heading and momentum now (read every tic of a move)."""
        if self._var_ids is None:
            import vizdoom as vzd

            self._var_ids = tuple(getattr(vzd.GameVariable, name) for name in _GAME_VARS)
        try:
            return {name: float(self._game.get_game_variable(v)) for name, v in zip(_GAME_VARS, self._var_ids)}
        except Exception as exc:
            raise AppError(f"{self.app_id}: the game stopped ({type(exc).__name__}: {exc})") from exc

    def _observe(self, blocked: bool) -> Observation:
        state = self._game.get_state()
        if state is None:
            raise AppError(f"{self.app_id}: no game state (the episode is over)")
        self.last_state = state if self.labels else None
        rgb = state.screen_buffer
        w, h = self.rendered
        if rgb is None or rgb.shape != (h, w, 3):
            raise AppError(f"{self.app_id}: the screen buffer must be ({h}, {w}, 3) "
                           f"(got {None if rgb is None else rgb.shape})")
        rgb = rgb[self._rows]  # square pixels: every PIXEL_ASPECT-th row of the middle
        depth = None
        if self.depth:
            raw = state.depth_buffer[self._rows]
            # a level stands for a span of distances: its middle (level 0 is nearer than 0.24 m, not 0)
            depth = (raw.astype(np.float32) + np.float32(0.5)) * np.float32(DEPTH_UNITS_PER_LEVEL / UNITS_PER_M)
            depth[raw >= 255] = np.inf  # the buffer saturates: farther than it can say
        return Observation(rgb, self._observe_pose(state), self.hfov_deg, self._step, blocked,
                           depth)

    @staticmethod
    def _observe_pose(state) -> Pose:
        """The tracked pose of a state: the eyes' position (feet + view height) and heading."""
        v = dict(zip(_GAME_VARS, (float(x) for x in state.game_variables)))
        return Pose(v["POSITION_X"] / UNITS_PER_M, (v["POSITION_Z"] + v["VIEW_HEIGHT"]) / UNITS_PER_M,
                    v["POSITION_Y"] / UNITS_PER_M, doom_yaw(v["ANGLE"]), -v["PITCH"])

    def place(self, pose: Pose) -> Observation:
        """Stand the player at ``pose`` (x, z and heading; the floor there sets the height) and
        look: set-up for tests, manifest drafting and dataset rendering, through the ``warp``
        cheat. Not part of the :class:`~exploreai.app.App` protocol, so exploration code never has it."""
        if self._step < 0:
            self.reset()
        self._game.send_game_command(f"warp {pose.x_m * UNITS_PER_M:.3f} {pose.z_m * UNITS_PER_M:.3f}")
        self._tic([0, 0, 0, 0])
        angle = self._vars()["ANGLE"]
        turn = -((yaw_to_doom(pose.yaw_deg) - angle + 180.0) % 360.0 - 180.0)  # + turns right: the angle falls
        self._tic([0, 0, turn, 0])
        self._settle()
        return self._observe(False)

    def close(self) -> None:
        game, self._game = self._game, None
        self._step, self.last_state = -1, None
        if game is not None:
            game.close()

    def __repr__(self) -> str:
        return f"DoomApp({self.app_id!r}, {self.width}x{self.height})"
