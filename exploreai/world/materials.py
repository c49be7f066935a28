"""Materials: an albedo colour and an optional procedural texture.

Texture codes are evaluated per hit point in :mod:`exploreai.world.render`:
``plain`` (flat), ``tiles`` (floor tiles with grout), ``wood`` (grain stripes),
``stripes`` (dashed lane lines along x), ``noise`` (grass/bark variation), ``windows``
(a facade grid of dark panes).
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Material", "MATERIALS", "TEXTURES", "material"]

TEXTURES = ("plain", "tiles", "wood", "stripes", "noise", "windows")


@dataclass(frozen=True)
class Material:
    name: str
    rgb: tuple[int, int, int]
    texture: str = "plain"
    scale_m: float = 1.0  # texture period in metres


def _m(name: str, rgb: tuple[int, int, int], texture: str = "plain", scale_m: float = 1.0) -> Material:
    return Material(name, rgb, texture, scale_m)


MATERIALS: dict[str, Material] = {m.name: m for m in [
    # structure
    _m("floor_tiles", (196, 190, 178), "tiles", 0.6),
    _m("floor_wood", (150, 105, 66), "wood", 0.18),
    _m("floor_dark", (92, 72, 58), "wood", 0.22),
    _m("carpet", (120, 60, 58), "noise", 0.3),
    _m("plaster", (222, 214, 196)),
    _m("plaster_blue", (160, 182, 204)),
    _m("plaster_green", (176, 196, 164)),
    _m("brick", (156, 82, 62), "tiles", 0.3),
    _m("ceiling", (236, 234, 228)),
    _m("asphalt", (78, 80, 84), "noise", 0.5),
    _m("road", (70, 72, 76), "stripes", 3.0),
    _m("sidewalk", (176, 172, 164), "tiles", 1.0),
    _m("grass", (92, 140, 66), "noise", 0.4),
    _m("parking_lot", (96, 98, 102), "stripes", 2.6),
    _m("barrier", (220, 120, 30)),
    # furniture
    _m("wood_light", (186, 142, 92), "wood", 0.08),
    _m("wood_mid", (140, 94, 56), "wood", 0.08),
    _m("wood_dark", (86, 54, 34), "wood", 0.08),
    _m("metal", (150, 154, 160)),
    _m("metal_dark", (52, 54, 58)),
    _m("chrome", (200, 204, 210)),
    _m("fabric_red", (170, 46, 44)),
    _m("fabric_blue", (52, 82, 150)),
    _m("fabric_grey", (120, 122, 126)),
    _m("fabric_green", (70, 120, 80)),
    _m("leather", (110, 62, 36)),
    _m("cushion", (210, 196, 170)),
    _m("linen", (232, 232, 240)),
    _m("blanket", (80, 100, 160)),
    _m("marble", (226, 226, 222), "noise", 0.2),
    _m("counter_top", (60, 44, 36), "wood", 0.1),
    _m("white", (240, 240, 238)),
    _m("black", (24, 24, 26)),
    _m("screen", (18, 26, 40)),
    _m("screen_on", (60, 110, 170)),
    _m("canvas_a", (214, 150, 60)),
    _m("canvas_b", (70, 130, 170)),
    _m("lamp_shade", (244, 222, 170)),
    _m("lamp_glow", (255, 240, 190)),
    _m("pot_terracotta", (176, 92, 60)),
    _m("pot_white", (226, 224, 218)),
    _m("leaf", (54, 128, 58), "noise", 0.1),
    _m("leaf_dark", (34, 92, 44), "noise", 0.1),
    _m("books", (150, 60, 50), "noise", 0.06),
    # bar ware
    _m("glass_green", (40, 120, 60)),
    _m("glass_brown", (120, 70, 30)),
    _m("glass_clear", (190, 215, 220)),
    _m("label", (236, 226, 200)),
    _m("cork", (180, 140, 90)),
    _m("liquid", (200, 150, 40)),
    # street
    _m("car_red", (180, 30, 34)),
    _m("car_blue", (40, 70, 150)),
    _m("car_white", (230, 230, 232)),
    _m("car_silver", (170, 172, 178)),
    _m("car_green", (40, 110, 80)),
    _m("window_glass", (60, 80, 100)),
    _m("tyre", (28, 28, 30)),
    _m("truck_yellow", (220, 170, 30)),
    _m("bus_orange", (214, 110, 30)),
    _m("bus_blue", (40, 100, 170)),
    _m("cone_orange", (240, 110, 20)),
    _m("hydrant_red", (200, 30, 30)),
    _m("hydrant_yellow", (230, 190, 30)),
    _m("sign_red", (200, 30, 40)),
    _m("sign_blue", (30, 80, 170)),
    _m("light_red", (230, 40, 30)),
    _m("light_amber", (240, 170, 20)),
    _m("light_green", (40, 200, 80)),
    _m("bark", (96, 70, 48), "noise", 0.1),
    _m("facade_a", (196, 170, 140), "windows", 3.0),
    _m("facade_b", (150, 160, 176), "windows", 3.0),
    _m("facade_c", (210, 120, 100), "windows", 3.0),
    _m("roof", (90, 70, 66)),
    _m("concrete", (160, 160, 156)),
]}


def material(name: str) -> Material:
    """The material called ``name``; a :class:`KeyError` lists the known names."""
    try:
        return MATERIALS[name]
    except KeyError:
        raise KeyError(f"unknown material {name!r}; known: {', '.join(sorted(MATERIALS))}") from None
