"""An object's four sides, compass bearings, and what completes a trace: one table for everyone.

A side is named relative to the object's front: ``front`` is where the tester stood when it
squared up to the object, ``right`` a quarter turn clockwise around it seen from above (the
front's compass bearing + 90°, measured from the object), then ``back`` and ``left``. A view
"shows" a side when the camera stands on it, looking back at the object.

Bearings are compass headings in degrees: 0 faces ``+z``, 90 faces ``+x``.

>>> nearest_side(100.0)
'right'
>>> side_seen(camera_yaw_deg=180.0, front_deg=0.0)  # looking south at an object facing north
'front'
>>> completes({"front", "back"}, ("front", "back"), 2)
True
"""

from __future__ import annotations

import math
from typing import Iterable

__all__ = ["SIDE_OFFSET_DEG", "DIAGONAL_OFFSET_DEG", "CLOCKWISE", "ANGLES", "heading_to", "angle_diff", "side_bearing", "nearest_side",
           "nearest_quarter", "side_seen", "completes", "front_of", "turned_labels", "stands_named_from"]

#: a side's compass offset from the front's bearing, clockwise from the front (the orbit's order)
SIDE_OFFSET_DEG: dict[str, float] = {"front": 0.0, "right": 90.0, "back": 180.0, "left": 270.0}
CLOCKWISE: tuple[str, ...] = tuple(SIDE_OFFSET_DEG)
#: the paper's order (front, left, back, right): how capture policies list and report sides
ANGLES: tuple[str, ...] = ("front", "left", "back", "right")
#: the bearings half-way between two sides, as the extra views of a target that shows no face name
#: them (views.diagonal_views): not sides, so nothing expects or completes them (they turn with the
#: sides when an estimate is renamed: turned_labels)
DIAGONAL_OFFSET_DEG: dict[str, float] = {"front-right": 45.0, "back-right": 135.0, "back-left": 225.0,
                                         "front-left": 315.0}


def heading_to(x0: float, z0: float, x1: float, z1: float) -> float:
    """Compass heading (degrees) from one ground point to another."""
    return math.degrees(math.atan2(x1 - x0, z1 - z0)) % 360


def angle_diff(a: float, b: float) -> float:
    """Signed smallest rotation from heading ``a`` to heading ``b`` (degrees, + turns right)."""
    return (b - a + 180.0) % 360.0 - 180.0


def side_bearing(front_deg: float, side: str) -> float:
    """The compass bearing, from the object, of the place to stand to see ``side``."""
    return (front_deg + SIDE_OFFSET_DEG[side]) % 360


def nearest_side(rel_deg: float) -> str:
    """The side nearest a bearing given relative to the front's (ties go clockwise from the front)."""
    return min(CLOCKWISE, key=lambda s: abs(angle_diff(SIDE_OFFSET_DEG[s], rel_deg)))


def nearest_quarter(axis_deg: float, towards_deg: float) -> float:
    """Of ``axis_deg`` and its quarter turns, the bearing nearest ``towards_deg`` (which of a box's
    four face normals looks that way)."""
    return min(((axis_deg + 90.0 * k) % 360 for k in range(4)), key=lambda a: abs(angle_diff(a, towards_deg)))


def side_seen(camera_yaw_deg: float, front_deg: float) -> str:
    """The side a camera looking along ``camera_yaw_deg`` at an object whose front faces
    ``front_deg`` sees: the camera stands at the opposite bearing from the object."""
    return nearest_side((camera_yaw_deg + 180.0 - front_deg) % 360.0)


def completes(have: Iterable[str], expected: Iterable[str], required: int) -> bool:
    """What completes a trace: at least ``required`` of the ``expected`` sides have a confirmed
    view. A policy that requires nothing (no side reachable) completes nothing."""
    return required > 0 and len(set(have) & set(expected)) >= required


def front_of(xz: tuple[float, float], views: Iterable[tuple[str, float, float]]) -> float:
    """The front's bearing from an object at ``xz`` that its views' stands ``(side, x, z)`` imply
    (the circular mean over them): each stand stood on its side, so its bearing less the side's
    offset is one estimate of the front (a view half-way between two sides gives none)."""
    sx = sy = 0.0
    for side, x, z in views:
        if side not in SIDE_OFFSET_DEG:
            continue
        b = math.radians(heading_to(xz[0], xz[1], x, z) - SIDE_OFFSET_DEG[side])
        sx, sy = sx + math.sin(b), sy + math.cos(b)
    return math.degrees(math.atan2(sx, sy)) % 360


def turned_labels(front_deg: float, to_front_deg: float) -> dict[str, str]:
    """Each side's name, for an object whose front was taken at ``front_deg``, in the names of
    an estimate that takes it at ``to_front_deg`` (turned by the nearest quarter turn between the
    two): two runs name a table's sides from their own estimates of its front.

    >>> turned_labels(90.0, 0.0)["front"], turned_labels(90.0, 0.0)["front-left"]
    ('right', 'front-right')
    """
    quarter = round(angle_diff(to_front_deg, front_deg) / 90.0) * 90.0
    halves = {d: min(DIAGONAL_OFFSET_DEG, key=lambda h: abs(angle_diff(DIAGONAL_OFFSET_DEG[h], o + quarter)))
              for d, o in DIAGONAL_OFFSET_DEG.items()}  # a half-way view turns with the sides
    return {s: nearest_side((SIDE_OFFSET_DEG[s] + quarter) % 360.0) for s in CLOCKWISE} | halves


def stands_named_from(views: tuple[tuple[str, float, float], ...], xz: tuple[float, float],
                      front_deg: float | None) -> dict[str, str]:
    """How the sides of views ``(side, x, z)`` about an object at ``xz`` are named from a front
    at ``front_deg`` (:func:`turned_labels` from the front they imply); no renaming without
    views or a front."""
    if not views or front_deg is None:
        return {s: s for s in (*CLOCKWISE, *DIAGONAL_OFFSET_DEG)}
    return turned_labels(front_of(xz, views), front_deg)
