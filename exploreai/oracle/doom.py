"""The oracle of a Doom map: its things, and which thing each pixel shows at any pose.

Ground truth for evaluation, manifest drafting and the oracle detector only. ``objects()`` lists
the map's things as a new episode spawns them (no monsters): ViZDoom's object list, each with
the category a tester would name (:data:`CATEGORY`) and the size of its sprite (one sprite pixel
is one map unit). ``instance_ids(pose)`` renders the label buffer at a pose in a second game of
its own, its player warped there (``warp``, the ``noclip`` cheat: warping touches no item).
Doom's things are sprites that always face the viewer: they have no silhouette apart from their
label pixels and no mesh; those two raise ``NotImplementedError``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..app.types import Pose
from ..doom.app import _SETTLE_TICS, UNITS_PER_M, DoomApp, render_size, square_rows, DoomRef, _game, doom_yaw, parse_ref, yaw_to_doom
from .protocol import GroundTruthObject

__all__ = ["CATEGORY", "SPRITE", "TARGET_CATEGORIES", "DoomOracle", "label_ids", "thing_key", "category_of", "sprite_size_m"]

#: the tester's names for Doom's things (ZDoom class names, as ViZDoom reports them)
CATEGORY: dict[str, str] = {
    **dict.fromkeys(("HealthBonus", "Stimpack", "Medikit"), "health"),
    **dict.fromkeys(("ArmorBonus", "GreenArmor", "BlueArmor"), "armour"),
    **dict.fromkeys(("Clip", "ClipBox", "Shell", "ShellBox", "RocketAmmo", "RocketBox", "Cell", "CellPack",
                     "Backpack"), "ammunition"),
    **dict.fromkeys(("Shotgun", "SuperShotgun", "Chaingun", "RocketLauncher", "PlasmaRifle", "BFG9000", "Chainsaw",
                     "Pistol"), "weapon"),
    **dict.fromkeys(("Soulsphere", "Megasphere", "Berserk", "RadSuit", "Allmap", "BlurSphere",
                     "InvulnerabilitySphere", "Infrared"), "powerup"),
    **dict.fromkeys(("BlueCard", "RedCard", "YellowCard", "BlueSkull", "RedSkull", "YellowSkull"), "key"),
    **dict.fromkeys(("ExplosiveBarrel", "BurningBarrel"), "barrel"),
    **dict.fromkeys(("TechLamp", "TechLamp2", "Candlestick", "Candelabra", "RedTorch", "GreenTorch", "BlueTorch",
                     "ShortRedTorch", "ShortGreenTorch", "ShortBlueTorch", "HeadCandles"), "light"),
    **dict.fromkeys(("Column", "TechPillar", "TallGreenColumn", "ShortGreenColumn", "TallRedColumn",
                     "ShortRedColumn", "SkullColumn", "HeartColumn", "EvilEye", "FloatingSkull"), "column"),
    **dict.fromkeys(("BigTree", "TorchTree", "Stalagtite"), "tree"),
    **dict.fromkeys(("DeadStick", "LiveStick", "HeadOnAStick", "HeadsOnAStick", "HangNoGuts", "HangBNoBrain",
                     "HangTLookingUp", "HangTLookingDown", "HangTSkull", "HangTNoBrain", "BloodyTwitch",
                     "NonsolidTwitch", "Meat2", "Meat3", "Meat4", "Meat5", "NonsolidMeat2", "NonsolidMeat3",
                     "NonsolidMeat4", "NonsolidMeat5"), "gore"),
    **dict.fromkeys(("DeadMarine", "GibbedMarine", "GibbedMarineExtra", "DeadZombieMan", "DeadShotgunGuy",
                     "DeadDoomImp", "DeadDemon", "DeadCacodemon", "DeadLostSoul", "Gibs", "ColonGibs",
                     "SmallBloodPool", "BrainStem"), "remains"),
}
#: what a tester documents: items (pickups) and the standing scenery. ``remains`` (corpses, gibs,
#: blood pools: flat on the floor, under 0.4 m from an eye at 1.28 m) and ``gore`` (hanging and
#: impaled bodies) are left out; docs/doom.md says why.
TARGET_CATEGORIES: tuple[str, ...] = ("health", "armour", "ammunition", "weapon", "powerup", "key", "barrel",
                                      "light", "column", "tree")
#: a thing's sprite (first four letters of its lumps): its size, one sprite pixel a map unit
SPRITE: dict[str, str] = {
    "HealthBonus": "BON1", "Stimpack": "STIM", "Medikit": "MEDI", "ArmorBonus": "BON2", "GreenArmor": "ARM1",
    "BlueArmor": "ARM2", "Clip": "CLIP", "ClipBox": "AMMO", "Shell": "SHEL", "ShellBox": "SBOX", "RocketAmmo": "ROCK",
    "RocketBox": "BROK", "Cell": "CELL", "CellPack": "CELP", "Backpack": "BPAK", "Shotgun": "SHOT",
    "SuperShotgun": "SGN2", "Chaingun": "MGUN", "RocketLauncher": "LAUN", "PlasmaRifle": "PLAS", "BFG9000": "BFUG",
    "Chainsaw": "CSAW", "Pistol": "PIST", "Soulsphere": "SOUL", "Megasphere": "MEGA", "Berserk": "PSTR",
    "RadSuit": "SUIT", "Allmap": "PMAP", "BlurSphere": "PINS", "InvulnerabilitySphere": "PINV", "Infrared": "PVIS",
    "BlueCard": "BKEY", "RedCard": "RKEY", "YellowCard": "YKEY", "BlueSkull": "BSKU", "RedSkull": "RSKU",
    "YellowSkull": "YSKU", "ExplosiveBarrel": "BAR1", "BurningBarrel": "FCAN", "TechLamp": "TLMP",
    "TechLamp2": "TLP2", "Candlestick": "CAND", "Candelabra": "CBRA", "RedTorch": "TRED", "GreenTorch": "TGRN",
    "BlueTorch": "TBLU", "ShortRedTorch": "SMRT", "ShortGreenTorch": "SMGT", "ShortBlueTorch": "SMBT",
    "HeadCandles": "POL3", "Column": "COLU", "TechPillar": "ELEC", "TallGreenColumn": "COL1",
    "ShortGreenColumn": "COL2", "TallRedColumn": "COL3", "ShortRedColumn": "COL4", "HeartColumn": "COL5",
    "SkullColumn": "COL6", "EvilEye": "CEYE", "FloatingSkull": "FSKU", "TorchTree": "TRE1", "BigTree": "TRE2",
    "Stalagtite": "SMIT",
}
_NOT_THINGS = frozenset({"DoomPlayer"})


def category_of(class_name: str) -> str:
    return CATEGORY.get(class_name, "other")


_SIZES: dict[tuple[str, str], tuple[float, float, float]] = {}


def sprite_size_m(wad: Path, class_name: str) -> tuple[float, float, float]:
    """A thing's extent from its first sprite frame: (width, height, width) in metres (0s when the
    WAD has no such sprite)."""
    key = (str(wad), class_name)
    if key not in _SIZES:
        sprites = _sprites(str(wad))
        prefix = SPRITE.get(class_name)
        lump = next((sprites[n] for n in (f"{prefix}A0", f"{prefix}A1") if prefix and n in sprites), None)
        _SIZES[key] = (0.0, 0.0, 0.0) if lump is None else (
            lump.width / UNITS_PER_M, lump.height / UNITS_PER_M, lump.width / UNITS_PER_M)
    return _SIZES[key]


_SPRITES: dict[str, dict] = {}


def _sprites(wad: str) -> dict:
    if wad not in _SPRITES:
        import omg

        _SPRITES[wad] = dict(omg.WAD(wad).sprites.items())
    return _SPRITES[wad]


def thing_key(name: str, x: float, y: float) -> tuple[str, float, float]:
    """A thing's identity across games: its class and where it stands (ViZDoom's object ids are not
    stable between games of the same map: one in eleven differs at another resolution)."""
    return (name, round(float(x), 1), round(float(y), 1))


def label_ids(state, height: int, width: int, instances: dict | None = None) -> np.ndarray:
    """(H, W) int32: each pixel's thing (0: none) from a state's label buffer, resampled to the
    tester's square pixels as the app resamples its frames. ``instances`` maps :func:`thing_key`
    to the oracle's instance ids (without it, ViZDoom's own ``object_id + 1``)."""
    buf = getattr(state, "labels_buffer", None)
    if buf is None:
        return np.zeros((height, width), np.int32)
    lut = np.zeros(256, np.int32)
    for label in state.labels:
        if instances is None:
            lut[int(label.value)] = int(label.object_id) + 1
        else:
            lut[int(label.value)] = instances.get(thing_key(label.object_name, label.object_position_x,
                                                            label.object_position_y), 0)
    return lut[buf[square_rows(width, height)]]


class DoomOracle:
    """Ground truth of a Doom map at ``width``×``height``. ``app``: a running :class:`DoomApp`
    whose current frame's labels answer a pose it stands at (no second game needed)."""

    def __init__(self, ref: str | DoomRef, width: int = 640, height: int = 360, app: DoomApp | None = None) -> None:
        self.ref = parse_ref(ref) if isinstance(ref, str) else ref
        self.width, self.height, self.app = width, height, app
        self._game = None
        self._objects: list[GroundTruthObject] | None = None
        self._instances: dict = {}

    @classmethod
    def for_app(cls, app: DoomApp) -> "DoomOracle":
        return cls(app.ref, app.width, app.height, app)

    def _open(self):
        if self._game is None:
            self._game = _game(self.ref, *render_size(self.width, self.height), False, True)
            self._game.new_episode()
            self._game.send_game_command("noclip")
            self._game.send_game_command("god")
            self._game.advance_action(_SETTLE_TICS)  # a new level ignores input for its first tics
            self._spawn_state = self._game.get_state()
        return self._game

    def objects(self) -> list[GroundTruthObject]:
        """The map's things as a new episode spawns them (monsters off); ids ``<class>_<n>``, numbered
        per class in the order of their positions (stable across games and resolutions)."""
        if self._objects is None:
            app = self.app
            if app is not None and app.last_state is not None and app.last_state.objects is not None:
                state = app.last_state  # the running app's own list: no second game for it
            else:
                self._open()
                state = self._spawn_state
            things = sorted((o for o in state.objects if o.name not in _NOT_THINGS),
                            key=lambda o: (o.name, o.position_x, o.position_y, o.position_z))
            out, per_class = [], {}
            for i, o in enumerate(things):
                per_class[o.name] = per_class.get(o.name, 0) + 1
                out.append(GroundTruthObject(f"{o.name.lower()}_{per_class[o.name]}", i + 1, category_of(o.name),
                                             o.name, (o.position_x / UNITS_PER_M, o.position_z / UNITS_PER_M,
                                                      o.position_y / UNITS_PER_M), doom_yaw(o.angle),
                                             sprite_size_m(self._sprite_wad(), o.name)))
            self._objects = out
            self._instances = {thing_key(o.name, o.position_x, o.position_y): i + 1 for i, o in enumerate(things)}
        return list(self._objects)

    def _sprite_wad(self) -> Path:
        """Where the sprites are: the map's WAD, or for an edited version (a PWAD) its IWAD."""
        if self.ref.version == "base":
            return self.ref.wad
        from ..doom.versions import base_iwad

        return base_iwad(self.ref.wad)

    def spawn(self) -> Pose:
        """Where a new episode puts the player (the manifest's reachability starts there)."""
        self._open()
        v = self._spawn_state.game_variables
        return Pose(v[0] / UNITS_PER_M, (v[2] + v[5]) / UNITS_PER_M, v[1] / UNITS_PER_M, doom_yaw(v[3]), -v[4])

    def instance_ids(self, pose: Pose) -> np.ndarray:
        """(H, W) int32 instance id per pixel at ``pose`` (0: none): the running app's own labels when it
        stands there, else this oracle's game warped to the pose."""
        self.objects()  # the instance ids
        app = self.app
        if app is not None and app.last_state is not None and app._step >= 0:
            here = app._observe_pose(app.last_state)
            if _same_pose(here, pose):
                return label_ids(app.last_state, self.height, self.width, self._instances)
        return label_ids(self._state_at(pose), self.height, self.width, self._instances)

    def _state_at(self, pose: Pose):
        game = self._open()
        game.send_game_command(f"warp {pose.x_m * UNITS_PER_M:.3f} {pose.z_m * UNITS_PER_M:.3f}")
        game.advance_action(1)
        import vizdoom as vzd

        angle = game.get_game_variable(vzd.GameVariable.ANGLE)
        pitch = -game.get_game_variable(vzd.GameVariable.PITCH)
        turn = -((yaw_to_doom(pose.yaw_deg) - angle + 180.0) % 360.0 - 180.0)  # + turns right: angle falls
        game.make_action([0.0, 0.0, turn, pose.pitch_deg - pitch], 1)
        return game.get_state()

    def silhouette(self, object_id: str, pose: Pose):
        raise NotImplementedError("DoomOracle.silhouette: a sprite's pixels are its label pixels (instance_ids); "
                                  "ViZDoom renders no object alone")

    def mesh(self, object_id: str):
        raise NotImplementedError("DoomOracle.mesh: Doom's things are sprites, without a mesh")

    def close(self) -> None:
        game, self._game = self._game, None
        if game is not None:
            game.close()


def _same_pose(a: Pose, b: Pose) -> bool:
    return (math.hypot(a.x_m - b.x_m, a.z_m - b.z_m) < 1e-3 and abs((a.yaw_deg - b.yaw_deg + 180) % 360 - 180) < 0.05
            and abs(a.pitch_deg - b.pitch_deg) < 0.05)
