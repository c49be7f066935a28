"""The procedural asset library: categories, each with at least two variants.

Every builder returns :class:`~exploreai.world.geometry.Part` lists in the local frame
(front = ``+z``, base at ``y = 0``). Variants differ in silhouette, not only in colour,
so a swapped asset is observable. ``shelf_levels_m`` lists surfaces that other objects
can stand ``on`` (see ``docs/scene-format.md``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from .geometry import Part, box, cylinder, extrude, lathe, sphere

__all__ = ["Asset", "ASSETS", "CATEGORIES", "asset", "category_variants"]


@dataclass(frozen=True)
class Asset:
    category: str
    variant: str
    build: Callable[[], list[Part]]
    shelf_levels_m: tuple[float, ...] = field(default=())
    blocks_walking: bool = True  # False for wall-hung items (frames, signs mounted high)


def _legs(w: float, d: float, h: float, t: float, mat: str, inset: float = 0.03) -> list[Part]:
    xs, zs = w / 2 - inset - t / 2, d / 2 - inset - t / 2
    return [box((t, h, t), mat, (sx * xs, 0, sz * zs)) for sx in (-1, 1) for sz in (-1, 1)]


# --- seating -------------------------------------------------------------------------------
def chair_ladder() -> list[Part]:
    parts = _legs(0.44, 0.44, 0.45, 0.04, "wood_mid")
    parts.append(box((0.46, 0.05, 0.46), "wood_mid", (0, 0.45, 0)))
    for sx in (-0.2, 0.2):
        parts.append(box((0.04, 0.5, 0.04), "wood_mid", (sx, 0.5, -0.21)))
    for y in (0.62, 0.78, 0.94):
        parts.append(box((0.44, 0.05, 0.03), "wood_mid", (0, y, -0.21)))
    return parts


def chair_arm() -> list[Part]:
    parts = _legs(0.6, 0.58, 0.22, 0.05, "wood_dark")
    parts.append(box((0.6, 0.2, 0.58), "fabric_blue", (0, 0.22, 0)))
    parts.append(box((0.6, 0.5, 0.12), "fabric_blue", (0, 0.42, -0.23)))
    for sx in (-1, 1):
        parts.append(box((0.1, 0.22, 0.5), "fabric_blue", (sx * 0.25, 0.42, 0.02)))
    return parts


def stool_round() -> list[Part]:
    return [
        cylinder(0.2, 0.03, "chrome", 16),
        cylinder(0.03, 0.68, "chrome", 8, (0, 0.03, 0)),
        lathe([(0.12, 0.3), (0.13, 0.31), (0.12, 0.32), (0.11, 0.33)], "chrome", 12),  # foot ring
        cylinder(0.19, 0.08, "fabric_red", 16, (0, 0.7, 0)),
    ]


def stool_square() -> list[Part]:
    parts = []
    for sx in (-1, 1):
        for sz in (-1, 1):
            parts.append(box((0.035, 0.72, 0.035), "wood_light", (sx * 0.15, 0, sz * 0.15)))
    parts.append(box((0.34, 0.03, 0.03), "wood_light", (0, 0.28, 0.15)))
    parts.append(box((0.34, 0.03, 0.03), "wood_light", (0, 0.28, -0.15)))
    parts.append(box((0.4, 0.05, 0.4), "wood_light", (0, 0.72, 0)))
    return parts


def sofa_classic() -> list[Part]:
    parts = _legs(2.0, 0.86, 0.1, 0.06, "wood_dark")
    parts.append(box((2.0, 0.32, 0.86), "fabric_grey", (0, 0.1, 0)))
    parts.append(box((2.0, 0.45, 0.2), "fabric_grey", (0, 0.42, -0.33)))
    for sx in (-1, 1):
        parts.append(box((0.2, 0.28, 0.86), "fabric_grey", (sx * 0.9, 0.42, 0)))
    for sx in (-0.45, 0.45):
        parts.append(box((0.78, 0.1, 0.62), "cushion", (sx, 0.42, 0.08)))
    return parts


def sofa_sectional() -> list[Part]:
    parts = [box((2.3, 0.4, 0.9), "fabric_green", (0, 0, 0)),
             box((2.3, 0.42, 0.18), "fabric_green", (0, 0.4, -0.36)),
             box((0.9, 0.4, 0.8), "fabric_green", (0.7, 0, 0.85)),
             box((0.16, 0.3, 1.7), "fabric_green", (1.07, 0.4, 0.4))]
    return parts


def bench_park() -> list[Part]:
    parts = []
    for sx in (-0.7, 0.7):
        parts.append(box((0.06, 0.45, 0.5), "metal_dark", (sx, 0, 0)))
        parts.append(box((0.06, 0.45, 0.06), "metal_dark", (sx, 0.45, -0.22)))
    for z in (-0.15, 0.0, 0.15):
        parts.append(box((1.6, 0.04, 0.12), "wood_mid", (0, 0.45, z)))
    for y in (0.6, 0.78):
        parts.append(box((1.6, 0.12, 0.04), "wood_mid", (0, y, -0.24)))
    return parts


def bench_stone() -> list[Part]:
    return [box((0.3, 0.4, 0.45), "concrete", (-0.6, 0, 0)), box((0.3, 0.4, 0.45), "concrete", (0.6, 0, 0)),
            box((1.8, 0.1, 0.55), "concrete", (0, 0.4, 0))]


# --- tables and storage ---------------------------------------------------------------------
def table_square() -> list[Part]:
    return _legs(0.9, 0.9, 0.72, 0.06, "wood_mid") + [box((0.96, 0.04, 0.96), "wood_light", (0, 0.72, 0))]


def table_round() -> list[Part]:
    return [cylinder(0.3, 0.03, "metal_dark", 16), cylinder(0.05, 0.7, "metal_dark", 10, (0, 0.03, 0)),
            cylinder(0.5, 0.04, "wood_light", 24, (0, 0.72, 0))]


def shelf_bottles() -> list[Part]:
    parts = [box((1.6, 2.0, 0.04), "wood_dark", (0, 0, -0.18))]
    for sx in (-1, 1):
        parts.append(box((0.05, 2.0, 0.4), "wood_dark", (sx * 0.78, 0, 0)))
    for y in (0.0, 0.6, 1.2, 1.8, 1.96):
        parts.append(box((1.6, 0.04, 0.4), "wood_dark", (0, y, 0)))
    return parts


def shelf_bookcase() -> list[Part]:
    parts = [box((1.0, 1.9, 0.04), "wood_light", (0, 0, -0.16))]
    for sx in (-1, 1):
        parts.append(box((0.04, 1.9, 0.36), "wood_light", (sx * 0.48, 0, 0)))
    for y in (0.0, 0.47, 0.94, 1.41, 1.86):
        parts.append(box((1.0, 0.04, 0.36), "wood_light", (0, y, 0)))
    for y in (0.04, 0.51, 0.98, 1.45):
        parts.append(box((0.86, 0.3, 0.24), "books", (0, y, -0.02)))
    return parts


def cabinet_tall() -> list[Part]:
    return [box((0.9, 1.8, 0.5), "wood_mid"), box((0.02, 1.6, 0.02), "metal", (0, 0.1, 0.26)),
            box((0.04, 0.3, 0.03), "chrome", (-0.08, 0.9, 0.27)), box((0.04, 0.3, 0.03), "chrome", (0.08, 0.9, 0.27))]


def cabinet_low() -> list[Part]:
    parts = [box((1.4, 0.8, 0.45), "white", (0, 0.05, 0)), box((1.36, 0.05, 0.41), "metal_dark")]
    for x in (-0.35, 0.35):
        parts.append(box((0.2, 0.04, 0.03), "chrome", (x, 0.6, 0.235)))
        parts.append(box((0.2, 0.04, 0.03), "chrome", (x, 0.3, 0.235)))
    return parts


def counter_straight() -> list[Part]:
    return [box((3.0, 1.0, 0.6), "wood_dark"), box((3.2, 0.06, 0.8), "counter_top", (0, 1.0, 0.05)),
            box((3.0, 0.04, 0.04), "chrome", (0, 0.22, 0.34))]


def counter_l() -> list[Part]:
    return [box((3.0, 1.0, 0.6), "wood_mid"), box((0.6, 1.0, 1.6), "wood_mid", (1.2, 0, 1.1)),
            box((3.1, 0.06, 0.7), "marble", (0, 1.0, 0)), box((0.7, 0.06, 1.6), "marble", (1.2, 1.0, 1.1))]


def bed_double() -> list[Part]:
    return [box((1.6, 0.35, 2.05), "wood_mid"), box((1.56, 0.2, 1.95), "linen", (0, 0.35, 0.03)),
            box((1.6, 1.0, 0.08), "wood_mid", (0, 0, -1.02)),
            box((0.6, 0.12, 0.35), "white", (-0.4, 0.55, -0.75)), box((0.6, 0.12, 0.35), "white", (0.4, 0.55, -0.75)),
            box((1.58, 0.05, 1.2), "blanket", (0, 0.55, 0.4))]


def bed_bunk() -> list[Part]:
    parts = []
    for sx in (-0.47, 0.47):
        for sz in (-0.97, 0.97):
            parts.append(box((0.06, 1.7, 0.06), "metal", (sx, 0, sz)))
    for y in (0.3, 1.2):
        parts.append(box((1.0, 0.08, 2.0), "metal", (0, y, 0)))
        parts.append(box((0.94, 0.12, 1.9), "blanket", (0, y + 0.08, 0)))
    parts.append(box((1.0, 0.05, 0.05), "metal", (0, 1.6, 0.97)))
    return parts


# --- lighting, decor, electronics -----------------------------------------------------------
def lamp_floor() -> list[Part]:
    return [cylinder(0.18, 0.03, "metal_dark", 16), cylinder(0.015, 1.4, "metal_dark", 8, (0, 0.03, 0)),
            cylinder(0.22, 0.3, "lamp_shade", 20, (0, 1.35, 0), top_radius=0.14)]


def lamp_desk() -> list[Part]:
    return [lathe([(0.1, 0.0), (0.14, 0.06), (0.16, 0.2), (0.1, 0.34), (0.03, 0.38)], "pot_white", 16),
            cylinder(0.2, 0.26, "lamp_shade", 20, (0, 0.38, 0), top_radius=0.12)]


def plant_pot() -> list[Part]:
    return [lathe([(0.14, 0.0), (0.2, 0.38), (0.21, 0.4)], "pot_terracotta", 16),
            sphere(0.3, "leaf", (0, 0.7, 0), 12, 1.1), sphere(0.2, "leaf_dark", (0.12, 0.98, 0.05), 10)]


def plant_tall() -> list[Part]:
    parts = [cylinder(0.16, 0.45, "pot_white", 16), cylinder(0.02, 0.7, "bark", 6, (0, 0.45, 0))]
    for i, ang in enumerate(np.linspace(0, 2 * np.pi, 6, endpoint=False)):
        dx, dz = 0.18 * math.cos(ang), 0.18 * math.sin(ang)
        parts.append(cylinder(0.09, 0.5, "leaf", 6, (dx, 0.75 + 0.05 * i, dz), top_radius=0.0))
    return parts


def tv_flat() -> list[Part]:
    return [box((0.3, 0.02, 0.22), "black"), box((0.05, 0.12, 0.05), "black", (0, 0.02, -0.02)),
            box((1.1, 0.64, 0.05), "black", (0, 0.12, 0)), box((1.02, 0.56, 0.01), "screen_on", (0, 0.16, 0.026))]


def tv_crt() -> list[Part]:
    return [box((0.6, 0.48, 0.5), "fabric_grey"), box((0.48, 0.38, 0.01), "screen", (0, 0.05, 0.25)),
            box((0.4, 0.3, 0.3), "fabric_grey", (0, 0.09, -0.35))]


def frame_landscape() -> list[Part]:
    return [box((0.9, 0.6, 0.04), "wood_dark"), box((0.8, 0.5, 0.01), "canvas_a", (0, 0.05, 0.02))]


def frame_portrait() -> list[Part]:
    return [box((0.5, 0.75, 0.04), "metal"), box((0.42, 0.67, 0.01), "canvas_b", (0, 0.04, 0.02)),
            box((0.2, 0.2, 0.01), "canvas_a", (0, 0.4, 0.03))]


def bottle_wine() -> list[Part]:
    return [lathe([(0.038, 0.0), (0.038, 0.2), (0.03, 0.24), (0.014, 0.27), (0.013, 0.32)], "glass_green", 12),
            cylinder(0.039, 0.08, "label", 12, (0, 0.07, 0))]


def bottle_beer() -> list[Part]:
    return [lathe([(0.03, 0.0), (0.032, 0.14), (0.02, 0.18), (0.012, 0.22), (0.012, 0.25)], "glass_brown", 12),
            cylinder(0.033, 0.05, "label", 12, (0, 0.05, 0))]


def glass_wine() -> list[Part]:
    return [lathe([(0.035, 0.0), (0.006, 0.01), (0.006, 0.09), (0.03, 0.12), (0.042, 0.17), (0.04, 0.21)],
                  "glass_clear", 12)]


def glass_tumbler() -> list[Part]:
    return [lathe([(0.035, 0.0), (0.04, 0.11), (0.042, 0.12)], "glass_clear", 12),
            cylinder(0.034, 0.06, "liquid", 12, (0, 0.005, 0))]


# --- street ---------------------------------------------------------------------------------
def _wheels(xs: float, zs: tuple[float, ...], r: float) -> list[Part]:
    return [cylinder(r, 0.22, "tyre", 14).rotated_z(90).moved(sx * xs + 0.11, r, z)
            for sx in (-1, 1) for z in zs]


def car_sedan() -> list[Part]:
    body = extrude([(-2.2, 0.3), (2.2, 0.3), (2.25, 0.75), (1.2, 0.85), (0.6, 1.35), (-0.9, 1.38),
                    (-1.7, 0.9), (-2.2, 0.85)], 1.76, "car_red")
    win = extrude([(0.55, 0.95), (1.05, 0.9), (0.55, 1.3), (-0.85, 1.33), (-1.45, 0.95)], 1.78, "window_glass")
    return [body, win] + _wheels(0.8, (-1.35, 1.4), 0.33)


def car_hatch() -> list[Part]:
    body = extrude([(-1.8, 0.3), (1.85, 0.3), (1.9, 0.8), (1.1, 0.9), (0.5, 1.45), (-1.7, 1.5),
                    (-1.85, 0.9)], 1.7, "car_blue")
    win = extrude([(0.45, 1.0), (0.95, 0.95), (0.45, 1.4), (-1.6, 1.44), (-1.7, 1.0)], 1.72, "window_glass")
    return [body, win] + _wheels(0.77, (-1.15, 1.2), 0.32)


def truck_box() -> list[Part]:
    cab = extrude([(1.6, 0.45), (3.2, 0.45), (3.25, 1.3), (3.0, 2.5), (1.6, 2.55)], 2.3, "truck_yellow")
    cargo = box((2.5, 2.7, 4.6), "white", (0, 0.55, -0.75))
    win = box((2.32, 0.7, 0.3), "window_glass", (0, 1.65, 2.95))
    return [cab, cargo, win, box((2.2, 0.25, 6.2), "metal_dark", (0, 0.35, 0))] + _wheels(1.0, (-2.2, -1.0, 2.3), 0.5)


def truck_pickup() -> list[Part]:
    body = extrude([(-2.7, 0.45), (2.7, 0.45), (2.75, 1.1), (1.5, 1.2), (1.0, 1.9), (-0.4, 1.9), (-0.5, 1.2),
                    (-2.7, 1.2)], 1.9, "car_green")
    win = extrude([(0.9, 1.25), (1.35, 1.22), (0.9, 1.82), (-0.35, 1.82), (-0.4, 1.25)], 1.92, "window_glass")
    return [body, win] + _wheels(0.85, (-1.8, 1.8), 0.42)


def bus_city() -> list[Part]:
    body = box((2.5, 2.7, 11.0), "bus_blue", (0, 0.4, 0))
    parts = [body, box((2.52, 0.9, 10.0), "window_glass", (0, 1.6, -0.3)),
             box((2.3, 1.2, 0.05), "window_glass", (0, 1.4, 5.5))]
    return parts + _wheels(1.1, (-3.6, 3.8), 0.5)


def bus_school() -> list[Part]:
    body = box((2.4, 2.5, 8.5), "truck_yellow", (0, 0.45, -0.6))
    hood = box((2.2, 1.1, 1.6), "truck_yellow", (0, 0.45, 4.4))
    parts = [body, hood, box((2.42, 0.7, 7.8), "window_glass", (0, 1.7, -0.6)),
             box((2.42, 0.08, 8.5), "black", (0, 1.3, -0.6))]
    return parts + _wheels(1.05, (-3.4, 3.9), 0.5)


def cone_tall() -> list[Part]:
    return [box((0.4, 0.04, 0.4), "black"), cylinder(0.15, 0.7, "cone_orange", 16, (0, 0.04, 0), top_radius=0.025)]


def cone_short() -> list[Part]:
    return [cylinder(0.22, 0.05, "cone_orange", 16), lathe([(0.17, 0.05), (0.1, 0.3), (0.05, 0.45)],
                                                            "cone_orange", 16),
            cylinder(0.11, 0.06, "white", 16, (0, 0.22, 0), top_radius=0.09)]


def traffic_light_pole() -> list[Part]:
    parts = [cylinder(0.08, 3.0, "metal_dark", 10), box((0.36, 0.95, 0.3), "black", (0, 3.0, 0))]
    for y, mat in ((3.7, "light_red"), (3.42, "light_amber"), (3.14, "light_green")):
        parts.append(sphere(0.1, mat, (0, y, 0.15), 10))
    return parts


def traffic_light_arm() -> list[Part]:
    parts = [cylinder(0.09, 4.6, "metal", 10), box((2.0, 0.1, 0.1), "metal", (1.0, 4.4, 0)),
             box((0.95, 0.34, 0.3), "black", (1.7, 4.0, 0))]
    for x, mat in ((1.42, "light_red"), (1.7, "light_amber"), (1.98, "light_green")):
        parts.append(sphere(0.1, mat, (x, 4.17, 0.15), 10))
    return parts


def hydrant_classic() -> list[Part]:
    return [lathe([(0.16, 0.0), (0.16, 0.05), (0.12, 0.08), (0.12, 0.55), (0.14, 0.58), (0.1, 0.7), (0.03, 0.78)],
                  "hydrant_red", 16), cylinder(0.05, 0.2, "hydrant_red", 10).rotated_z(90).moved(0.1, 0.4, 0),
            cylinder(0.05, 0.2, "hydrant_red", 10).rotated_z(90).moved(-0.1, 0.4, 0)]


def hydrant_pillar() -> list[Part]:
    return [cylinder(0.12, 0.9, "hydrant_yellow", 14), sphere(0.13, "hydrant_yellow", (0, 0.9, 0), 12, 0.6),
            cylinder(0.06, 0.15, "metal_dark", 10).rotated_x(90).moved(0, 0.55, 0.1)]


def sign_stop() -> list[Part]:
    octagon = [(0.38 * math.cos(a), 2.1 + 0.38 * math.sin(a)) for a in np.linspace(np.pi / 8, 2 * np.pi + np.pi / 8, 8,
                                                                                 endpoint=False)]
    return [cylinder(0.03, 2.1, "metal", 8), extrude(octagon, 0.03, "sign_red", "z", (0, 0, 0.04))]


def sign_info() -> list[Part]:
    return [cylinder(0.035, 1.8, "metal", 8), cylinder(0.035, 1.8, "metal", 8, (0.7, 0, 0)),
            box((1.0, 0.7, 0.04), "sign_blue", (0.35, 1.6, 0.05))]


def tree_round() -> list[Part]:
    return [cylinder(0.15, 2.2, "bark", 10, top_radius=0.1), sphere(1.2, "leaf", (0, 3.0, 0), 14),
            sphere(0.8, "leaf_dark", (0.5, 3.6, 0.3), 12)]


def tree_conifer() -> list[Part]:
    return [cylinder(0.14, 1.2, "bark", 10), cylinder(1.3, 1.6, "leaf_dark", 14, (0, 1.0, 0), top_radius=0.3),
            cylinder(1.0, 1.4, "leaf_dark", 14, (0, 2.2, 0), top_radius=0.1),
            cylinder(0.65, 1.3, "leaf_dark", 14, (0, 3.3, 0), top_radius=0.0)]


def building_block() -> list[Part]:
    return [box((8.0, 10.0, 8.0), "facade_a"), box((8.4, 0.4, 8.4), "roof", (0, 10.0, 0)),
            box((1.6, 2.4, 0.1), "wood_dark", (0, 0, 4.0))]


def building_tower() -> list[Part]:
    return [box((6.0, 16.0, 6.0), "facade_b"), box((4.0, 3.0, 4.0), "facade_b", (0, 16.0, 0)),
            box((1.6, 2.4, 0.1), "window_glass", (0, 0, 3.0))]


def building_house() -> list[Part]:
    roof = extrude([(-4.2, 4.5), (4.2, 4.5), (0.0, 7.0)], 7.4, "roof", "z")
    return [box((8.0, 4.5, 7.0), "facade_c"), roof, box((1.2, 2.2, 0.1), "wood_dark", (0, 0, 3.5))]


def barrier_crates() -> list[Part]:
    return [box((1.2, 1.0, 0.8), "wood_light"), box((1.2, 0.8, 0.8), "wood_mid", (0, 1.0, 0)),
            box((0.06, 1.0, 0.82), "wood_dark", (-0.5, 0, 0)), box((0.06, 1.0, 0.82), "wood_dark", (0.5, 0, 0))]


def barrier_fence() -> list[Part]:
    return [box((0.1, 1.0, 0.5), "metal_dark", (-0.9, 0, 0)), box((0.1, 1.0, 0.5), "metal_dark", (0.9, 0, 0)),
            box((2.0, 0.3, 0.06), "barrier", (0, 0.6, 0)), box((2.0, 0.3, 0.06), "barrier", (0, 0.15, 0))]


_DEFS: list[Asset] = [
    Asset("chair", "ladder", chair_ladder), Asset("chair", "armchair", chair_arm),
    Asset("stool", "round", stool_round), Asset("stool", "square", stool_square),
    Asset("sofa", "classic", sofa_classic), Asset("sofa", "sectional", sofa_sectional),
    Asset("bench", "park", bench_park), Asset("bench", "stone", bench_stone),
    Asset("table", "square", table_square, (0.76,)), Asset("table", "round", table_round, (0.76,)),
    Asset("shelf", "bottle_rack", shelf_bottles, (0.04, 0.64, 1.24, 1.84)),
    Asset("shelf", "bookcase", shelf_bookcase, (0.04, 0.51, 0.98, 1.45)),
    Asset("cabinet", "tall", cabinet_tall, (1.8,)), Asset("cabinet", "low", cabinet_low, (0.85,)),
    Asset("bar_counter", "straight", counter_straight, (1.06,)), Asset("bar_counter", "l_shape", counter_l, (1.06,)),
    Asset("bed", "double", bed_double), Asset("bed", "bunk", bed_bunk),
    Asset("lamp", "floor", lamp_floor), Asset("lamp", "desk", lamp_desk),
    Asset("plant", "potted", plant_pot), Asset("plant", "tall", plant_tall),
    Asset("tv", "flat", tv_flat), Asset("tv", "crt", tv_crt),
    Asset("picture_frame", "landscape", frame_landscape, blocks_walking=False),
    Asset("picture_frame", "portrait", frame_portrait, blocks_walking=False),
    Asset("bottle", "wine", bottle_wine), Asset("bottle", "beer", bottle_beer),
    Asset("glass", "wine", glass_wine), Asset("glass", "tumbler", glass_tumbler),
    Asset("car", "sedan", car_sedan), Asset("car", "hatchback", car_hatch),
    Asset("truck", "box", truck_box), Asset("truck", "pickup", truck_pickup),
    Asset("bus", "city", bus_city), Asset("bus", "school", bus_school),
    Asset("traffic_cone", "tall", cone_tall), Asset("traffic_cone", "short", cone_short),
    Asset("traffic_light", "pole", traffic_light_pole), Asset("traffic_light", "arm", traffic_light_arm),
    Asset("hydrant", "classic", hydrant_classic), Asset("hydrant", "pillar", hydrant_pillar),
    Asset("street_sign", "stop", sign_stop), Asset("street_sign", "info", sign_info),
    Asset("tree", "round", tree_round), Asset("tree", "conifer", tree_conifer),
    Asset("building", "block", building_block), Asset("building", "tower", building_tower),
    Asset("building", "house", building_house),
    Asset("barrier", "crates", barrier_crates), Asset("barrier", "fence", barrier_fence),
]

ASSETS: dict[str, dict[str, Asset]] = {}
for _a in _DEFS:
    ASSETS.setdefault(_a.category, {})[_a.variant] = _a

#: Categories in a fixed order (the detector's class list follows it).
CATEGORIES: tuple[str, ...] = tuple(ASSETS)


def category_variants(category: str) -> tuple[str, ...]:
    return tuple(ASSETS[category])


def asset(category: str, variant: str) -> Asset:
    """Look up an asset; raises :class:`KeyError` with the known alternatives."""
    if category not in ASSETS:
        raise KeyError(f"unknown category {category!r}; known: {', '.join(CATEGORIES)}")
    variants = ASSETS[category]
    if variant not in variants:
        raise KeyError(f"unknown variant {variant!r} of {category!r}; known: {', '.join(variants)}")
    return variants[variant]
