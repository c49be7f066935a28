"""A registry of app namespaces with lazy ``"module:callable"`` entry points.

``make("world:bar")`` imports the factory of the ``world`` namespace only when first used
and calls it with the name after the colon (``"bar"``, ``"bar@no-stool"``, or a spec path).
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import Any, Callable

from ..errors import UnknownAppError
from .protocol import App

__all__ = ["register", "make", "registered", "namespaces"]


@dataclass(frozen=True)
class _Entry:
    factory: str  # "module:callable", called as factory(name, **kwargs) -> App
    lister: str | None  # "module:callable", returning the names the namespace offers


_REGISTRY: dict[str, _Entry] = {}


def _load(ref: str) -> Callable[..., Any]:
    module, _, attr = ref.partition(":")
    return getattr(importlib.import_module(module), attr)


def register(namespace: str, factory: str, lister: str | None = None) -> None:
    """Register ``namespace`` so that ``make(f"{namespace}:{name}")`` calls ``factory``."""
    if ":" in namespace or not namespace:
        raise ValueError(f"namespace must be a non-empty word without ':' (got {namespace!r})")
    _REGISTRY[namespace] = _Entry(factory, lister)


def namespaces() -> tuple[str, ...]:
    return tuple(_REGISTRY)


def make(app_id: str, **kwargs: Any) -> App:
    """Create the app registered as ``app_id`` (``"namespace:name"``)."""
    namespace, sep, name = app_id.partition(":")
    if not sep or not name:
        raise UnknownAppError(f"app id must look like 'namespace:name' (got {app_id!r})")
    if namespace not in _REGISTRY:
        raise UnknownAppError(f"no app namespace {namespace!r}; registered: {', '.join(_REGISTRY) or 'none'}")
    return _load(_REGISTRY[namespace].factory)(name, **kwargs)


def registered() -> list[str]:
    """Every app id the registered namespaces can list (importing their listers)."""
    ids = []
    for namespace, entry in _REGISTRY.items():
        if entry.lister:
            ids.extend(f"{namespace}:{name}" for name in _load(entry.lister)())
    return ids


register("world", "exploreai.world.app:make_world_app", "exploreai.world.app:list_world_apps")
