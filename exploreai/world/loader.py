"""Scene spec files: the YAML format of ``docs/scene-format.md``, parsed into frozen records.

A spec is either a full scene or a *derived version*: ``base:`` names another scene (a
built-in name or a path relative to the file) and ``changes:`` lists element changes
(remove, add, swap, move, rotate, block, push_to_wall). Structural problems raise
:class:`~exploreai.errors.SceneSpecError` naming the file, field and value; geometric checks
(overlaps, walls, spawn) live in :mod:`exploreai.world.layout`.
"""

from __future__ import annotations

import dataclasses
import math
import re
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from ..errors import SceneSpecError
from .assets import ASSETS, CATEGORIES
from .layout import push_to_wall
from .materials import MATERIALS
from .spec import CHANGE_KINDS, COMPASS, AreaSpec, Door, ObjectSpec, OnSupport, SceneSpec, WallSpec

__all__ = ["load_spec", "parse_spec", "builtin_scenes", "builtin_versions", "scene_ref_path"]


class _Loader(yaml.SafeLoader):
    """YAML 1.2 booleans: only true/false, so a key named ``on`` stays a string."""


_Loader.yaml_implicit_resolvers = {
    k: [(tag, rx) for tag, rx in v if tag != "tag:yaml.org,2002:bool"]
    for k, v in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
for _first in "tTfF":
    _Loader.add_implicit_resolver("tag:yaml.org,2002:bool", re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"), [_first])


# --- loading ------------------------------------------------------------------------------
def _scenes_root() -> Path:
    return Path(str(resources.files("exploreai.world") / "scenes"))


def builtin_scenes() -> list[str]:
    """Names of the built-in scenes."""
    return sorted(p.name for p in _scenes_root().iterdir() if (p / f"{p.name}.yaml").exists())


def builtin_versions(name: str) -> list[str]:
    """Derived versions shipped with built-in scene ``name`` (``"base"`` first)."""
    folder = _scenes_root() / name
    return ["base"] + sorted(p.stem for p in folder.glob("*.yaml") if p.stem != name)


def scene_ref_path(ref: str) -> Path:
    """The YAML file behind a scene reference: ``bar``, ``bar@version`` or a file path."""
    if ref.endswith((".yaml", ".yml")) or "/" in ref:
        return Path(ref)
    name, _, version = ref.partition("@")
    folder = _scenes_root() / name
    path = folder / f"{name if version in ('', 'base') else version}.yaml"
    if not folder.is_dir() or not path.exists():
        known = ", ".join(builtin_scenes())
        what = f"scene {name!r}" if not folder.is_dir() else f"version {version!r} of scene {name!r}"
        raise SceneSpecError(ref, "scene", f"no built-in {what}; built-in scenes: {known}")
    return path


def load_spec(ref: str | Path) -> SceneSpec:
    """Load a scene by built-in name (``bar``, ``bar@version``) or YAML path, applying ``base``."""
    path = scene_ref_path(str(ref))
    if not path.exists():
        raise SceneSpecError(str(path), "file", "does not exist")
    try:
        text = path.read_text()
    except OSError as exc:
        raise SceneSpecError(str(path), "file", f"cannot be read: {exc.strerror}") from None
    return parse_spec(text, source=str(path), _seen=())


def parse_spec(text: str, source: str = "<memory>", _seen: tuple[str, ...] = ()) -> SceneSpec:
    """Parse YAML text into a :class:`SceneSpec` (derived specs resolve their base)."""
    try:
        data = yaml.load(text, Loader=_Loader)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark else "document"
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise SceneSpecError(source, f"yaml ({where})", f"invalid YAML: {problem}") from None
    if not isinstance(data, dict):
        raise SceneSpecError(source, "<document>", "must be a mapping of fields", type(data).__name__)
    p = _Parser(source)
    if "base" in data:
        return p.derived(data, _seen)
    return p.scene(data)


class _Parser:
    """Field-by-field parsing that names ``source`` and the field path in every error."""

    def __init__(self, source: str) -> None:
        self.source = source

    def fail(self, field_path: str, problem: str, value: object = None) -> SceneSpecError:
        return SceneSpecError(self.source, field_path, problem, value)

    # scalar helpers
    def num(self, value: Any, path: str, positive: bool = False) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise self.fail(path, "must be a number", value)
        if positive and value <= 0:
            raise self.fail(path, "must be positive", value)
        return float(value)

    def vec(self, value: Any, n: int, path: str) -> tuple[float, ...]:
        if not isinstance(value, (list, tuple)) or len(value) != n:
            raise self.fail(path, f"must be a list of {n} numbers", value)
        return tuple(self.num(v, f"{path}[{i}]") for i, v in enumerate(value))

    def word(self, value: Any, path: str) -> str:
        if not isinstance(value, str) or not value.strip():
            raise self.fail(path, "must be a non-empty string", value)
        return value

    def mapping(self, value: Any, path: str) -> dict:
        if not isinstance(value, dict):
            raise self.fail(path, "must be a mapping", value)
        return value

    def seq(self, value: Any, path: str) -> list:
        if value is None:
            return []
        if not isinstance(value, list):
            raise self.fail(path, "must be a list", value)
        return value

    def known(self, data: dict, allowed: set[str], path: str) -> None:
        for key in data:
            if key not in allowed:
                raise self.fail(f"{path}.{key}" if path else str(key), f"unknown field; allowed: {', '.join(sorted(allowed))}")

    def material(self, value: Any, path: str) -> str:
        name = self.word(value, path)
        if name not in MATERIALS:
            raise self.fail(path, "unknown material", name)
        return name

    # records
    def obj(self, data: Any, path: str) -> ObjectSpec:
        data = self.mapping(data, path)
        self.known(data, {"id", "category", "variant", "position", "yaw", "elevation", "on", "group"}, path)
        oid = self.word(data.get("id"), f"{path}.id")
        category = self.word(data.get("category"), f"{path}.category")
        if category not in ASSETS:
            raise self.fail(f"{path}.category", f"unknown category; known: {', '.join(CATEGORIES)}", category)
        variants = ASSETS[category]
        variant = data.get("variant", next(iter(variants)))
        if variant not in variants:
            raise self.fail(f"{path}.variant", f"unknown variant of {category}; known: {', '.join(variants)}", variant)
        on = None
        if "on" in data:
            od = self.mapping(data["on"], f"{path}.on")
            self.known(od, {"object", "level", "offset"}, f"{path}.on")
            level = od.get("level", 0)
            if isinstance(level, bool) or not isinstance(level, int) or level < 0:
                raise self.fail(f"{path}.on.level", "must be a non-negative integer", level)
            on = OnSupport(self.word(od.get("object"), f"{path}.on.object"), level,
                           self.vec(od.get("offset", [0, 0]), 2, f"{path}.on.offset"))
        elif "position" not in data:
            raise self.fail(f"{path}.position", "is required (or give 'on')")
        position = self.vec(data.get("position", [0, 0]), 2, f"{path}.position")
        group = data.get("group")
        return ObjectSpec(
            id=oid, category=category, variant=variant, position=position,
            yaw_deg=self.num(data.get("yaw", 0), f"{path}.yaw"),
            elevation_m=self.num(data.get("elevation", 0), f"{path}.elevation"),
            on=on, group=None if group is None else self.word(group, f"{path}.group"), field_path=path,
        )

    def wall(self, data: Any, path: str) -> WallSpec:
        data = self.mapping(data, path)
        self.known(data, {"path", "material", "height", "thickness", "doors"}, path)
        pts = self.seq(data.get("path"), f"{path}.path")
        if len(pts) < 2:
            raise self.fail(f"{path}.path", "needs at least two [x, z] points", data.get("path"))
        points = tuple(self.vec(pt, 2, f"{path}.path[{i}]") for i, pt in enumerate(pts))
        length = sum(math.dist(a, b) for a, b in zip(points, points[1:]))
        doors = []
        for i, d in enumerate(self.seq(data.get("doors"), f"{path}.doors")):
            dpath = f"{path}.doors[{i}]"
            d = self.mapping(d, dpath)
            self.known(d, {"at", "width", "height"}, dpath)
            door = Door(self.num(d.get("at"), f"{dpath}.at"), self.num(d.get("width", 1.0), f"{dpath}.width", True),
                        self.num(d.get("height", 2.1), f"{dpath}.height", True))
            if not door.width_m / 2 <= door.at_m <= length - door.width_m / 2:
                raise self.fail(f"{dpath}.at", f"door does not fit on a wall of length {length:.2f} m", door.at_m)
            doors.append(door)
        return WallSpec(points, self.material(data.get("material", "plaster"), f"{path}.material"),
                        self.num(data.get("height", 3.0), f"{path}.height", True),
                        self.num(data.get("thickness", 0.15), f"{path}.thickness", True), tuple(doors))

    def area(self, data: Any, path: str) -> AreaSpec:
        data = self.mapping(data, path)
        self.known(data, {"name", "rect", "floor"}, path)
        rect = self.vec(data.get("rect"), 4, f"{path}.rect")
        if rect[2] <= rect[0] or rect[3] <= rect[1]:
            raise self.fail(f"{path}.rect", "must be [x0, z0, x1, z1] with x1 > x0 and z1 > z0", list(rect))
        return AreaSpec(self.word(data.get("name", f"area{path}"), f"{path}.name"), rect,
                        self.material(data.get("floor", "floor_tiles"), f"{path}.floor"))

    def scene(self, data: dict) -> SceneSpec:
        self.known(data, {"name", "version", "title", "environment", "bounds", "spawn", "objects", "areas", "walls",
                          "ground", "eye_height", "ceiling", "sun", "ambient"}, "")
        env = data.get("environment", "indoor")
        if env not in ("indoor", "outdoor"):
            raise self.fail("environment", "must be 'indoor' or 'outdoor'", env)
        bounds = self.vec(data.get("bounds"), 4, "bounds")
        if bounds[2] <= bounds[0] or bounds[3] <= bounds[1]:
            raise self.fail("bounds", "must be [x0, z0, x1, z1] with x1 > x0 and z1 > z0", list(bounds))
        sp = self.mapping(data.get("spawn"), "spawn")
        self.known(sp, {"position", "yaw"}, "spawn")
        spawn = (*self.vec(sp.get("position"), 2, "spawn.position"), self.num(sp.get("yaw", 0), "spawn.yaw"))
        objects = tuple(self.obj(o, f"objects[{i}]") for i, o in enumerate(self.seq(data.get("objects"), "objects")))
        spec = SceneSpec(
            name=self.word(data.get("name"), "name"), version=self.word(data.get("version", "base"), "version"),
            title=str(data.get("title", "")), environment=env, bounds=bounds, spawn=spawn, objects=objects,
            areas=tuple(self.area(a, f"areas[{i}]") for i, a in enumerate(self.seq(data.get("areas"), "areas"))),
            walls=tuple(self.wall(w, f"walls[{i}]") for i, w in enumerate(self.seq(data.get("walls"), "walls"))),
            ground=self.material(data.get("ground", "grass"), "ground"),
            eye_height_m=self.num(data.get("eye_height", 1.6), "eye_height", True),
            ceiling_m=self.num(data.get("ceiling", 3.0), "ceiling", True),
            sun=self.vec(data.get("sun", [0.4, 0.8, 0.3]), 3, "sun"),
            ambient=self.num(data.get("ambient", 0.35), "ambient"), source=self.source,
        )
        self.references(spec)
        return spec

    def references(self, spec: SceneSpec) -> None:
        ids: dict[str, str] = {}
        for obj in spec.objects:
            if obj.id in ids:
                raise self.fail(f"{obj.field_path}.id", f"duplicate object id (first at {ids[obj.id]})", obj.id)
            ids[obj.id] = obj.field_path
        by_id = {o.id: o for o in spec.objects}
        for obj in spec.objects:
            if obj.on is None:
                continue
            support = by_id.get(obj.on.object)
            if support is None:
                raise self.fail(f"{obj.field_path}.on.object", "no object with this id", obj.on.object)
            levels = ASSETS[support.category][support.variant].shelf_levels_m
            if obj.on.level >= len(levels):
                raise self.fail(f"{obj.field_path}.on.level",
                                f"{support.id} ({support.category}/{support.variant}) has {len(levels)} levels",
                                obj.on.level)
            seen, cur = {obj.id}, support
            while cur.on is not None:
                if cur.id in seen:
                    raise self.fail(f"{obj.field_path}.on.object", "support chain loops", obj.on.object)
                seen.add(cur.id)
                cur = by_id[cur.on.object]

    # derived versions
    def derived(self, data: dict, seen: tuple[str, ...]) -> SceneSpec:
        self.known(data, {"base", "version", "title", "changes"}, "")
        base_ref = self.word(data["base"], "base")
        base_path = base_ref
        if base_ref.endswith((".yaml", ".yml")) and not Path(base_ref).is_absolute():
            base_path = str(Path(self.source).parent / base_ref)
        try:
            key = str(Path(scene_ref_path(base_path)).resolve())
            if key in seen or key == str(Path(self.source).resolve()):
                raise self.fail("base", "derived specs form a cycle", base_ref)
            base = load_spec_seen(base_path, seen + (str(Path(self.source).resolve()),))
        except SceneSpecError as exc:
            if exc.file in (base_path, base_ref, str(Path(base_path))):
                raise self.fail("base", exc.problem, base_ref) from None
            raise
        version = self.word(data.get("version"), "version") if "version" in data else Path(self.source).stem
        objects = list(base.objects)
        for i, change in enumerate(self.seq(data.get("changes"), "changes")):
            objects = self.apply(objects, change, f"changes[{i}]", base)
        spec = dataclasses.replace(base, version=version, title=str(data.get("title", base.title)),
                                   objects=tuple(objects), source=self.source, base=base.ref)
        self.references(spec)
        return spec

    def apply(self, objects: list[ObjectSpec], change: Any, path: str, base: SceneSpec) -> list[ObjectSpec]:
        change = self.mapping(change, path)
        if len(change) != 1 or next(iter(change)) not in CHANGE_KINDS:
            raise self.fail(path, f"must be one of: {', '.join(CHANGE_KINDS)}", change)
        kind, arg = next(iter(change.items()))
        cpath = f"{path}.{kind}"
        by_id = {o.id: i for i, o in enumerate(objects)}

        def target(oid: Any, fpath: str) -> int:
            oid = self.word(oid, fpath)
            if oid not in by_id:
                raise self.fail(fpath, "no object with this id in the base scene", oid)
            return by_id[oid]

        if kind == "remove":
            idx = target(arg, cpath)
            gone = {objects[idx].id}
            changed = True
            while changed:  # what stands on a removed object goes with it
                changed = False
                for o in objects:
                    if o.on is not None and o.on.object in gone and o.id not in gone:
                        gone.add(o.id)
                        changed = True
            return [o for o in objects if o.id not in gone]
        if kind == "add":
            obj = self.obj(arg, cpath)  # field_path = the change, so layout errors point at it
            if obj.id in by_id:
                raise self.fail(f"{cpath}.id", "an object with this id already exists", obj.id)
            return objects + [obj]
        if kind == "block":
            arg = self.mapping(arg, cpath)
            self.known(arg, {"id", "at", "yaw", "variant"}, cpath)
            n = 1
            while f"block_{n}" in by_id:
                n += 1
            oid = arg.get("id", f"block_{n}")
            obj = self.obj({"id": oid, "category": "barrier", "variant": arg.get("variant", "crates"),
                            "position": arg.get("at"), "yaw": arg.get("yaw", 0)}, cpath)
            return objects + [obj]
        arg = self.mapping(arg, cpath)
        idx = target(arg.get("object"), f"{cpath}.object")
        obj = objects[idx]
        if kind == "swap":
            self.known(arg, {"object", "variant", "category"}, cpath)
            category = arg.get("category", obj.category)
            if "variant" not in arg and "category" not in arg:
                raise self.fail(cpath, "give a 'variant' (and optionally a 'category')", arg)
            fields = {"id": obj.id, "category": category, "position": list(obj.position), "yaw": obj.yaw_deg}
            if "variant" in arg:
                fields["variant"] = arg["variant"]
            new = self.obj(fields, cpath)
            obj = dataclasses.replace(obj, category=new.category, variant=new.variant)
        elif kind == "move":
            self.known(arg, {"object", "to", "by"}, cpath)
            if ("to" in arg) == ("by" in arg):
                raise self.fail(cpath, "give exactly one of 'to' or 'by'", arg)
            if obj.on is not None:
                raise self.fail(f"{cpath}.object", "stands on another object; move its support instead", obj.id)
            if "to" in arg:
                pos = self.vec(arg["to"], 2, f"{cpath}.to")
            else:
                dx, dz = self.vec(arg["by"], 2, f"{cpath}.by")
                pos = (obj.position[0] + dx, obj.position[1] + dz)
            obj = dataclasses.replace(obj, position=pos)
        elif kind == "rotate":
            self.known(arg, {"object", "yaw", "by"}, cpath)
            if ("yaw" in arg) == ("by" in arg):
                raise self.fail(cpath, "give exactly one of 'yaw' or 'by'", arg)
            yaw = self.num(arg["yaw"], f"{cpath}.yaw") if "yaw" in arg else obj.yaw_deg + self.num(arg["by"], f"{cpath}.by")
            obj = dataclasses.replace(obj, yaw_deg=yaw % 360)
        elif kind == "push_to_wall":
            self.known(arg, {"object", "side"}, cpath)
            side = arg.get("side")
            if side not in COMPASS:
                raise self.fail(f"{cpath}.side", f"must be one of: {', '.join(COMPASS)}", side)
            if obj.on is not None:
                raise self.fail(f"{cpath}.object", "stands on another object; push its support instead", obj.id)
            obj = push_to_wall(base, objects, obj, side, self.source, cpath)
        out = list(objects)
        out[idx] = dataclasses.replace(obj, field_path=cpath)
        return out


def load_spec_seen(ref: str, seen: tuple[str, ...]) -> SceneSpec:
    path = scene_ref_path(ref)
    if not path.exists():
        raise SceneSpecError(str(ref), "file", "does not exist")
    return parse_spec(path.read_text(), source=str(path), _seen=seen)
