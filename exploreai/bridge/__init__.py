"""The app bridge: explore an app in another process, written in any language, over TCP.

``bridge:tcp://HOST:PORT`` is a :class:`~exploreai.app.App` like any other (:class:`BridgeApp`);
:class:`BridgeServer` serves any App (``exploreai serve world:bar --port P``). The protocol is in
``docs/bridge.md`` and, executable, in :mod:`exploreai.bridge.wire`.
"""

from .client import BridgeApp, parse_address
from .server import BridgeServer
from .wire import PROTOCOL, VERSION

__all__ = ["BridgeApp", "BridgeServer", "PROTOCOL", "VERSION", "parse_address"]
