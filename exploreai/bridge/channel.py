"""One framed connection: send a message, receive one, with a deadline; socket errors become
:class:`~exploreai.errors.BridgeError` kinds (``timeout``, ``disconnected``, ``malformed``)."""

from __future__ import annotations

import socket
import time

import numpy as np

from ..errors import BridgeError
from . import wire

__all__ = ["Channel"]


class Channel:
    """A connected socket speaking the wire format. ``peer`` names the other side in errors."""

    def __init__(self, sock: socket.socket, peer: str, timeout_s: float | None) -> None:
        self.sock, self.peer, self.timeout_s = sock, peer, timeout_s
        sock.settimeout(timeout_s)
        sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        for option in (socket.SO_SNDBUF, socket.SO_RCVBUF):  # a frame and its depth in one go
            sock.setsockopt(socket.SOL_SOCKET, option, 1 << 22)

    def send(self, header: dict, blobs: dict[str, np.ndarray] | None = None, request: str = "") -> None:
        try:
            for part in wire.encode_parts(header, blobs):
                self.sock.sendall(part)
        except socket.timeout:
            raise BridgeError("timeout", f"{self.peer}: could not send {request or header['type']} within "
                                         f"{self.timeout_s:g} s") from None
        except OSError as exc:
            raise BridgeError("disconnected", f"{self.peer}: sending {request or header['type']} failed "
                                              f"({exc.strerror or exc})") from None

    def receive(self, request: str) -> tuple[dict, dict[str, np.ndarray]]:
        """The next message (header, arrays), whole within the timeout; ``request`` says what it
        answers, for errors."""
        where = f"{self.peer}: reply to {request}"
        deadline = None if self.timeout_s is None else time.monotonic() + self.timeout_s
        try:
            head = self._exactly(wire.header_length(self._exactly(4, where, deadline, first=True), where), where,
                                 deadline)
            header = wire.decode_header(bytes(head), where)
            sizes = wire.blob_sizes(header, where)
            payload = self._exactly(sum(s for *_, s in sizes), where, deadline) if sizes else b""
        finally:
            self.sock.settimeout(self.timeout_s)
        return header, wire.decode_blobs(sizes, payload)

    def _exactly(self, n: int, where: str, deadline: float | None, first: bool = False) -> bytearray:
        buf = bytearray(n)
        view, got = memoryview(buf), 0
        while got < n:
            try:
                if deadline is not None:  # the whole reply within the timeout, not each piece of it
                    self.sock.settimeout(max(1e-3, deadline - time.monotonic()))
                k = self.sock.recv_into(view[got:])
            except socket.timeout:
                raise BridgeError("timeout", f"{where}: nothing within {self.timeout_s:g} s "
                                             "(the app hangs, or is too slow for --timeout)") from None
            except OSError as exc:
                raise BridgeError("disconnected", f"{where}: the connection failed ({exc.strerror or exc})") from None
            if k == 0:
                if first and got == 0:
                    raise BridgeError("disconnected", f"{where}: the app closed the connection")
                raise BridgeError("disconnected", f"{where}: the connection closed {got} bytes into a {n}-byte read")
            got += k
        return buf

    def close(self) -> None:
        try:
            self.sock.close()
        except OSError:
            pass
