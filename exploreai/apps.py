"""The built-in app namespaces: the registry's entries, outside the black-box packages.

Each factory imports its engine on first use, by an import statement the import contract
(``pyproject.toml``) sees: ``exploreai.app`` itself never imports an engine.
"""

from __future__ import annotations

from .app.registry import register

__all__ = ["make_world_app", "list_world_apps", "make_bridge_app", "make_thor_app", "make_doom_app", "list_doom_apps"]


def make_world_app(name: str, **kwargs):
    """``world:<scene>``: the embedded world (a built-in name, ``name@version`` or a spec path)."""
    from .world.app import WorldApp

    return WorldApp(name, **kwargs)


def list_world_apps() -> list[str]:
    from .world.app import list_world_apps as names

    return names()


register("world", make_world_app, list_world_apps)


def make_bridge_app(name: str, **kwargs):
    """``bridge:tcp://HOST:PORT[?timeout=S]``: an app served over the bridge (``exploreai serve``)."""
    from .bridge.client import BridgeApp

    return BridgeApp(name, **kwargs)


register("bridge", make_bridge_app)


def make_thor_app(name: str, **kwargs):
    """``thor:<scene>`` (``thor:FloorPlan203``): AI2-THOR; it needs its Unity build (not on these machines)."""
    from .thor.app import ThorApp

    return ThorApp(name, **kwargs)


register("thor", make_thor_app)


def make_doom_app(name: str, **kwargs):
    """``doom:freedoom2/MAP01`` (``doom:PATH.wad/MAP03``, ``@VERSION`` for an edited map): ViZDoom, headless."""
    from .doom.app import DoomApp

    return DoomApp(name, **kwargs)


def list_doom_apps() -> list[str]:
    return [f"freedoom2/MAP{i:02d}" for i in range(1, 33)]


register("doom", make_doom_app, list_doom_apps)
