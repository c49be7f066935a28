"""``bridge:tcp://HOST:PORT``: an app in another process (any language) behind the :class:`App`
protocol, over the wire format of :mod:`exploreai.bridge.wire`.

The tester sees exactly what the app sends: frames, an optional depth image, a tracked pose. A
hang, a dropped connection or a message that does not fit the handshake raises a
:class:`~exploreai.errors.BridgeError`, and the connection is not used again.
"""

from __future__ import annotations

import socket
from dataclasses import replace
from urllib.parse import parse_qs, urlsplit

from ..app.protocol import AppBase
from ..app.types import Action, AppInfo, Observation
from ..errors import ActionError, AppError, BridgeError
from . import wire
from .channel import Channel

__all__ = ["BridgeApp", "parse_address", "DEFAULT_TIMEOUT_S"]

DEFAULT_TIMEOUT_S = 30.0  # per reply: generous for a real engine's first frame, short enough for CI


def parse_address(address: str) -> tuple[str, int, float]:
    """``tcp://HOST:PORT[?timeout=S]`` as ``(host, port, timeout_s)``."""
    parts = urlsplit(address)
    if parts.scheme != "tcp" or not parts.hostname or parts.path not in ("", "/"):
        raise AppError(f"bridge address must look like tcp://HOST:PORT[?timeout=S] (got {address!r})")
    try:
        port = parts.port
    except ValueError:
        port = None
    if not port:
        raise AppError(f"bridge address {address!r}: port must be a number within 1..65535")
    query = parse_qs(parts.query)
    unknown = sorted(set(query) - {"timeout"})
    if unknown:
        raise AppError(f"bridge address {address!r}: unknown option {unknown[0]!r} (only timeout=SECONDS)")
    try:
        timeout = float(query.get("timeout", [DEFAULT_TIMEOUT_S])[-1])
    except ValueError:
        timeout = -1.0
    if not 0 < timeout <= 3600:
        raise AppError(f"bridge address {address!r}: timeout must be seconds within 0..3600 "
                       f"(got {query['timeout'][-1]!r})")
    return parts.hostname, port, timeout


class BridgeApp(AppBase):
    """An app served over TCP. ``depth=False`` drops the depth image even where the app sends one.
    ``width`` and ``height`` are accepted for the runner's sake and ignored: the served app fixes
    its own frame size (``exploreai serve APP --width W --height H``)."""

    def __init__(self, address: str, *, depth: bool = True, timeout_s: float | None = None,
                 width: int | None = None, height: int | None = None) -> None:
        self.address = address
        host, port, timeout = parse_address(address)
        self.host, self.port = host, port
        self.timeout_s = timeout_s if timeout_s is not None else timeout
        self.depth = depth
        self._channel: Channel | None = None
        self._info: AppInfo | None = None
        self._broken: BridgeError | None = None
        self._reset = False

    @property
    def peer(self) -> str:
        return f"tcp://{self.host}:{self.port}"

    def open(self) -> "BridgeApp":
        """Connect and shake hands (done on first use; call it to fail early)."""
        if self._channel is not None:
            return self
        if self._broken is not None:
            raise BridgeError(self._broken.kind, f"{self.peer}: the connection failed earlier ({self._broken.detail})")
        try:
            sock = socket.create_connection((self.host, self.port), timeout=self.timeout_s)
        except socket.timeout:
            raise BridgeError("timeout", f"{self.peer}: no connection within {self.timeout_s:g} s") from None
        except OSError as exc:
            raise BridgeError("refused", f"{self.peer}: cannot connect ({exc.strerror or exc}); is "
                                         "`exploreai serve` (or the app's bridge) running there?") from None
        self._channel = Channel(sock, self.peer, self.timeout_s)
        header, _ = self._call(wire.hello(), "hello")
        if header.get("protocol") != wire.PROTOCOL or header.get("version") != wire.VERSION:
            self._fail(BridgeError("version", f"{self.peer}: the app speaks {header.get('protocol')!r} version "
                                              f"{header.get('version')!r}; this client speaks {wire.PROTOCOL!r} "
                                              f"version {wire.VERSION}"))
        try:
            info = wire.info_from(header.get("app"), f"{self.peer}: reply to hello")
        except BridgeError as exc:
            self._fail(exc)
        self._info = replace(info, has_depth=info.has_depth and self.depth, transport=self.peer)
        return self

    @property
    def info(self) -> AppInfo:
        self.open()
        assert self._info is not None
        return self._info

    def reset(self, *, seed: int | None = None) -> Observation:
        self.open()
        obs = self._observation({"type": "reset", "seed": seed}, f"reset(seed={seed})")
        self._reset = True
        return obs

    def act(self, action: Action) -> Observation:
        if not self._reset:
            raise AppError(f"bridge:{self.address}: call reset() before act()")
        if not isinstance(action, Action):
            raise ActionError(f"act() takes an Action (got {type(action).__name__})")
        return self._observation(wire.action_message(action), f"act({action.control.value}, {action.amount:g})")

    def close(self) -> None:
        channel, self._channel = self._channel, None
        if channel is None:
            return
        if self._broken is None:
            try:
                channel.send({"type": "close"})
                channel.receive("close")
            except BridgeError:
                pass  # the app went first; nothing is lost by not hearing its goodbye
        channel.close()

    def __repr__(self) -> str:
        return f"BridgeApp({self.address!r})"

    # ---------------------------------------------------------------- one exchange
    def _observation(self, request: dict, what: str) -> Observation:
        header, blobs = self._call(request, what)
        if header.get("type") != "observation":
            self._fail(BridgeError("malformed", f"{self.peer}: reply to {what}: expected an observation "
                                                f"(got type {header.get('type')!r})"))
        try:
            return wire.observation_from(header, blobs, self._info, f"{self.peer}: reply to {what}", self.depth)
        except BridgeError as exc:
            self._fail(exc)

    def _call(self, request: dict, what: str):
        if self._broken is not None:
            raise BridgeError(self._broken.kind, f"{self.peer}: not sending {what}: the connection failed "
                                                 f"earlier ({self._broken.detail})")
        if self._channel is None:
            raise AppError(f"{self.peer}: not open; call open() (or reset()) first")
        try:
            self._channel.send(request, request=what)
            header, blobs = self._channel.receive(what)
        except BridgeError as exc:
            self._fail(exc)
        if header.get("type") == "error":
            kind, message = header.get("kind"), str(header.get("message", ""))
            if kind == "action":
                raise ActionError(f"{self.peer}: {what}: {message}")
            if kind == "version":
                self._fail(BridgeError("version", f"{self.peer}: {message}"))
            raise BridgeError("remote", f"{self.peer}: {what}: the app reported {kind or 'an error'}: {message}")
        return header, blobs

    def _fail(self, exc: BridgeError):
        self._broken = exc
        channel, self._channel = self._channel, None
        if channel is not None:
            channel.close()
        raise exc
