"""Serve any :class:`App` over the bridge (``exploreai serve world:bar --port P``): the reference
server of the protocol in ``docs/bridge.md``, and what the bridge's own tests explore.

One client at a time: a connection is a session (hello, reset, act..., close). The app stays
open between sessions, and each session's ``reset`` starts it afresh. An error of the app's is
sent back as an ``error`` message and the session goes on; a message that breaks the protocol
ends the session (the client has lost its place), not the server.
"""

from __future__ import annotations

import logging
import math
import socket
from typing import Callable

from ..app.protocol import App
from ..errors import ActionError, AppError, BridgeError
from . import wire
from .channel import Channel

__all__ = ["BridgeServer"]

_log = logging.getLogger(__name__)


class BridgeServer:
    """Serves ``app`` on ``host:port`` (port 0: any free port; :attr:`address` says which).
    ``idle_timeout_s``: how long a connected client may stay silent before it is dropped."""

    def __init__(self, app: App, host: str = "127.0.0.1", port: int = 0,
                 idle_timeout_s: float | None = 600.0) -> None:
        self.app, self.host, self.port, self.idle_timeout_s = app, host, port, idle_timeout_s
        self._sock: socket.socket | None = None
        self.sessions = 0

    @property
    def address(self) -> str:
        if self._sock is None:
            raise AppError("the bridge server is not open; call open() first")
        host, port = self._sock.getsockname()[:2]
        return f"tcp://{host}:{port}"

    def open(self) -> "BridgeServer":
        """Bind and listen (the port is taken from here on)."""
        if self._sock is None:
            sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            try:
                sock.bind((self.host, self.port))
            except OSError as exc:
                sock.close()
                raise AppError(f"serve: cannot listen on {self.host}:{self.port} ({exc.strerror or exc})") from None
            sock.listen(1)
            self._sock = sock
        return self

    def serve(self, sessions: int | None = None, on_session: Callable[[str], None] | None = None) -> None:
        """Accept clients one after another; return after ``sessions`` of them (None: until closed)."""
        self.open()
        while sessions is None or self.sessions < sessions:
            sock = self._sock
            if sock is None:  # closed from another thread
                return
            try:
                conn, peer = sock.accept()
            except OSError:  # closed from another thread while waiting
                return
            self.sessions += 1
            name = f"tcp://{peer[0]}:{peer[1]}"
            if on_session is not None:
                on_session(name)
            self.session(Channel(conn, name, self.idle_timeout_s))

    def session(self, channel: Channel) -> None:
        """Answer one client until it says close, goes away, or breaks the protocol."""
        greeted = False
        try:
            while True:
                try:
                    header, _ = channel.receive("the client's next request")
                except BridgeError as exc:
                    if exc.kind != "disconnected":
                        _log.warning("bridge session %s ended: %s", channel.peer, exc)
                        _try_send(channel, wire.error_message("protocol", str(exc)))
                    return
                kind = header["type"]
                if kind == "close":
                    _try_send(channel, {"type": "bye"})
                    return
                if not greeted and kind != "hello":
                    channel.send(wire.error_message("protocol", f"expected hello first (got {kind!r})"))
                    return
                reply, blobs = self.reply(header)
                channel.send(reply, blobs)
                if reply["type"] == "error" and reply["kind"] in ("protocol", "version"):
                    return
                greeted = True
        except BridgeError as exc:  # the client went away while we answered
            _log.info("bridge session %s ended: %s", channel.peer, exc)
        finally:
            channel.close()

    def reply(self, header: dict) -> tuple[dict, dict | None]:
        """The answer to one request (pure but for the app's own work)."""
        kind = header["type"]
        try:
            if kind == "hello":
                if header.get("protocol") != wire.PROTOCOL or header.get("version") != wire.VERSION:
                    return wire.error_message("version", f"this server speaks {wire.PROTOCOL!r} version "
                                                         f"{wire.VERSION} (got {header.get('protocol')!r} version "
                                                         f"{header.get('version')!r})"), None
                return wire.hello(app=wire.info_message(self.app.info)), None
            if kind == "reset":
                seed = header.get("seed")
                if seed is not None and (not isinstance(seed, int) or isinstance(seed, bool)):
                    return wire.error_message("protocol", f"reset: 'seed' must be an integer or null "
                                                          f"(got {seed!r})"), None
                return _sendable(wire.observation_message(self.app.reset(seed=seed)))
            if kind == "act":
                action = wire.action_from(header, "act")
                return _sendable(wire.observation_message(self.app.act(action)))
            return wire.error_message("protocol", f"unknown request type {kind!r} "
                                                  "(hello, reset, act, close)"), None
        except BridgeError as exc:
            return wire.error_message("protocol", exc.detail), None
        except ActionError as exc:
            return wire.error_message("action", str(exc)), None
        except Exception as exc:  # the app's own failure (an AppError, or a bug of its): the session goes on
            return wire.error_message("app", f"{type(exc).__name__}: {exc}" if not isinstance(exc, AppError)
                                      else str(exc)), None

    def close(self) -> None:
        sock, self._sock = self._sock, None
        if sock is not None:
            try:
                sock.shutdown(socket.SHUT_RDWR)
            except OSError:
                pass
            sock.close()

    def __enter__(self) -> "BridgeServer":
        return self.open()

    def __exit__(self, *exc: object) -> None:
        self.close()


def _sendable(message: tuple[dict, dict]) -> tuple[dict, dict]:
    """An observation the protocol can carry; a non-finite pose is the app's error, not a crash."""
    header, blobs = message
    bad = [k for k, v in header["pose"].items() if not math.isfinite(v)]
    if bad or not math.isfinite(header["hfov_deg"]):
        raise AppError(f"the app's observation has a non-finite {('pose.' + bad[0]) if bad else 'hfov_deg'}")
    return header, blobs


def _try_send(channel: Channel, header: dict) -> None:
    try:
        channel.send(header)
    except BridgeError:
        pass
