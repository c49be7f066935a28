"""A registry of app namespaces: ``make("world:bar")`` calls the ``world`` namespace's factory
with the name after the colon (``"bar"``, ``"bar@no-stool"``, or a spec path).

A factory is a callable that imports its engine on first use (the built-in ones are in
:mod:`exploreai.apps`, where the import contract sees what they import), or, for a plug-in
outside this package, a lazy ``"module:callable"`` entry point.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import Any, Callable

from ..errors import UnknownAppError
from .protocol import App

__all__ = ["register", "make", "registered", "namespaces", "factory"]


Factory = Callable[..., App] | str  # called as factory(name, **kwargs) -> App
Lister = Callable[[], list[str]] | str  # the names the namespace offers


@dataclass(frozen=True)
class _Entry:
    factory: Factory
    lister: Lister | None


_REGISTRY: dict[str, _Entry] = {}


def _load(ref: Factory | Lister) -> Callable[..., Any]:
    if callable(ref):
        return ref
    module, _, attr = ref.partition(":")
    return getattr(importlib.import_module(module), attr)


def register(namespace: str, factory: Factory, lister: Lister | None = None) -> None:
    """Register ``namespace`` so that ``make(f"{namespace}:{name}")`` calls ``factory``.

    A string entry point must name a module outside ``exploreai`` (inside it, an import the
    import contract cannot see would walk round the black-box rule): register a callable."""
    if ":" in namespace or not namespace:
        raise ValueError(f"namespace must be a non-empty word without ':' (got {namespace!r})")
    for ref in (factory, lister):
        if isinstance(ref, str) and ref.split(".", 1)[0].split(":", 1)[0] == "exploreai":
            raise ValueError(f"register {namespace!r}: {ref!r} is an exploreai module named by a string; "
                             "register the callable instead")
    _REGISTRY[namespace] = _Entry(factory, lister)


def namespaces() -> tuple[str, ...]:
    return tuple(_REGISTRY)


def factory(namespace: str) -> Factory:
    """The factory registered for ``namespace`` (a callable, or a plug-in's entry point string)."""
    if namespace not in _REGISTRY:
        raise UnknownAppError(f"no app namespace {namespace!r}; registered: {', '.join(_REGISTRY) or 'none'}")
    return _REGISTRY[namespace].factory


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
