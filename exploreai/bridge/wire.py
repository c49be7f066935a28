"""The bridge's wire format, pure: messages to bytes and back, observations to messages and back.

One message is ``u32 header length (big-endian) | header (UTF-8 JSON object) | blobs``. The
header's ``"blobs"`` lists the arrays that follow, in order, as ``{"name", "dtype", "shape"}``;
a blob's length is its shape's product times its dtype's size, so a reader needs no other
framing. Dtypes are ``uint8`` and ``float32`` (little-endian), arrays C-ordered. Frames travel as
raw bytes, not PNG: encoding costs more than the loopback does. ``docs/bridge.md`` is the
protocol's reference; this module is its executable form.
"""

from __future__ import annotations

import json
import math
import struct

import numpy as np

from ..app.types import Action, AppInfo, Control, Observation, Pose
from ..errors import BridgeError

__all__ = [
    "PROTOCOL", "VERSION", "MAX_HEADER_BYTES", "MAX_BLOB_BYTES", "DTYPES",
    "encode", "encode_parts", "header_length", "decode_header", "blob_sizes", "decode_blobs",
    "hello", "info_message", "info_from", "action_message", "action_from",
    "observation_message", "observation_from", "error_message",
]

PROTOCOL = "exploreai-bridge"
VERSION = 1
MAX_HEADER_BYTES = 1 << 16  # a header is a few hundred bytes; anything near this is not one
MAX_BLOB_BYTES = 1280 * 720 * 4 * 2  # the largest frame an app may send, with room to spare
MAX_BLOBS = 4  # rgb and depth_m today; room for two more arrays in a later version
DTYPES = {"uint8": np.dtype("uint8"), "float32": np.dtype("<f4")}
_LEN = struct.Struct(">I")


def encode(header: dict, blobs: dict[str, np.ndarray] | None = None) -> bytes:
    """One message: the header (with its ``blobs`` list filled in from ``blobs``) and the arrays."""
    return b"".join(encode_parts(header, blobs))


def encode_parts(header: dict, blobs: dict[str, np.ndarray] | None = None) -> list:
    """:func:`encode`'s message as buffers to send one after another (the arrays' own memory,
    not copied when C-ordered)."""
    arrays = []
    if blobs:
        listed = []
        for name, a in blobs.items():
            dtype = next((k for k, d in DTYPES.items() if a.dtype == d), None)
            if dtype is None:
                raise ValueError(f"blob {name!r}: dtype {a.dtype} is not one of {', '.join(DTYPES)}")
            listed.append({"name": name, "dtype": dtype, "shape": list(a.shape)})
            arrays.append(memoryview(np.ascontiguousarray(a, DTYPES[dtype])).cast("B"))
        header = {**header, "blobs": listed}
    head = json.dumps(header, separators=(",", ":"), allow_nan=False).encode()
    return [_LEN.pack(len(head)) + head, *arrays]


def decode_header(head: bytes, where: str) -> dict:
    """The header of a message from its header bytes (``where``: the address and request, for the error)."""
    try:
        header = json.loads(head.decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise BridgeError("malformed", f"{where}: the header is not UTF-8 JSON ({exc})") from None
    if not isinstance(header, dict) or not isinstance(header.get("type"), str):
        raise BridgeError("malformed", f"{where}: the header is not an object with a 'type' "
                                       f"(got {str(header)[:80]!r})")
    return header


def header_length(length: bytes, where: str) -> int:
    """The header's length from a message's first 4 bytes, checked."""
    (n,) = _LEN.unpack(length)
    if not 2 <= n <= MAX_HEADER_BYTES:
        raise BridgeError("malformed", f"{where}: header length {n} is outside 2..{MAX_HEADER_BYTES} bytes "
                                       "(not an exploreai-bridge message?)")
    return n


def blob_sizes(header: dict, where: str) -> list[tuple[str, np.dtype, tuple[int, ...], int]]:
    """``(name, dtype, shape, bytes)`` of each blob the header lists, checked."""
    listed = header.get("blobs", [])
    if not isinstance(listed, list) or len(listed) > MAX_BLOBS:
        raise BridgeError("malformed", f"{where}: 'blobs' must be a list of at most {MAX_BLOBS} arrays "
                                       f"(got {str(listed)[:80]})")
    out = []
    for i, b in enumerate(listed):
        if not isinstance(b, dict):
            raise BridgeError("malformed", f"{where}: blobs[{i}] must be an object (got {b!r})")
        name, dtype, shape = b.get("name"), b.get("dtype"), b.get("shape")
        if not isinstance(name, str) or not isinstance(dtype, str) or dtype not in DTYPES:
            raise BridgeError("malformed", f"{where}: blobs[{i}]: needs a name and a dtype in "
                                           f"{', '.join(DTYPES)} (got {b!r})")
        if not isinstance(shape, list) or not all(isinstance(d, int) and d >= 0 for d in shape):
            raise BridgeError("malformed", f"{where}: blobs[{i}].shape must be a list of sizes (got {shape!r})")
        size = math.prod(shape) * DTYPES[dtype].itemsize
        if size > MAX_BLOB_BYTES:
            raise BridgeError("malformed", f"{where}: blobs[{i}] ({name}) is {size} bytes, over {MAX_BLOB_BYTES}")
        out.append((name, DTYPES[dtype], tuple(shape), size))
    return out


def decode_blobs(sizes, payload: bytes | bytearray | memoryview) -> dict[str, np.ndarray]:
    """The arrays of a message from the bytes after its header (read-only views, no copy)."""
    out, at = {}, 0
    for name, dtype, shape, size in sizes:
        out[name] = np.frombuffer(payload, dtype, math.prod(shape), at).reshape(shape)
        at += size
    return out


# ---------------------------------------------------------------- messages
def hello(**extra) -> dict:
    return {"type": "hello", "protocol": PROTOCOL, "version": VERSION, **extra}


def info_message(info: AppInfo) -> dict:
    return {"app_id": info.app_id, "width": info.width, "height": info.height, "hfov_deg": info.hfov_deg,
            "has_depth": info.has_depth, "controls": [c.value for c in info.controls], "name": info.name,
            "version": info.version, "build": info.build, "step_m": info.step_m}


def _field(d: dict, key: str, kind, where: str, default=None):
    value = d.get(key, default)
    ok = isinstance(value, kind) and not (kind in (int, (int, float)) and isinstance(value, bool))
    if not ok:
        raise BridgeError("malformed", f"{where}: {key!r} must be {getattr(kind, '__name__', 'a number')} "
                                       f"(got {value!r})")
    return value


def info_from(d: object, where: str) -> AppInfo:
    """The served app's :class:`AppInfo` from a hello reply's ``app`` object, checked."""
    if not isinstance(d, dict):
        raise BridgeError("malformed", f"{where}: the hello reply's 'app' must be an object (got {d!r})")
    width, height = _field(d, "width", int, where), _field(d, "height", int, where)
    if not (16 <= width <= 1280 and 16 <= height <= 720):
        raise BridgeError("malformed", f"{where}: frame size must be within 16x16..1280x720 (got {width}x{height})")
    hfov = float(_field(d, "hfov_deg", (int, float), where))
    if not 1.0 <= hfov <= 179.0:  # NaN fails this too
        raise BridgeError("malformed", f"{where}: hfov_deg must be within 1..179 (got {hfov})")
    names = _field(d, "controls", list, where, [c.value for c in Control])
    known = {c.value: c for c in Control}
    controls = tuple(known[n] for n in names if isinstance(n, str) and n in known)
    step = float(_field(d, "step_m", (int, float), where, 0.0))
    if not 0.0 <= step <= 2.0:
        raise BridgeError("malformed", f"{where}: step_m must be within 0..2 metres (got {step})")
    return AppInfo(_field(d, "app_id", str, where), width, height, hfov, bool(_field(d, "has_depth", bool, where)),
                   controls, name=_field(d, "name", str, where, ""), version=_field(d, "version", str, where, ""),
                   build=_field(d, "build", str, where, ""), step_m=step)


def action_message(action: Action) -> dict:
    return {"type": "act", "control": action.control.value, "amount": float(action.amount)}


def action_from(d: dict, where: str) -> Action:
    known = {c.value: c for c in Control}
    control = d.get("control")
    if not isinstance(control, str) or control not in known:
        raise BridgeError("malformed", f"{where}: 'control' must be one of {', '.join(known)} (got {control!r})")
    amount = float(_field(d, "amount", (int, float), where, 0.0))
    if not math.isfinite(amount):
        raise BridgeError("malformed", f"{where}: 'amount' must be finite (got {amount})")
    return Action(known[control], amount)


def observation_message(obs: Observation) -> tuple[dict, dict[str, np.ndarray]]:
    p = obs.pose
    header = {"type": "observation", "step": int(obs.step), "blocked": bool(obs.blocked), "hfov_deg": obs.hfov_deg,
              "pose": {"x_m": p.x_m, "y_m": p.y_m, "z_m": p.z_m, "yaw_deg": p.yaw_deg, "pitch_deg": p.pitch_deg}}
    blobs = {"rgb": obs.rgb}
    if obs.depth_m is not None:
        blobs["depth_m"] = obs.depth_m
    return header, blobs


def observation_from(header: dict, blobs: dict[str, np.ndarray], info: AppInfo, where: str,
                     depth: bool = True) -> Observation:
    """An :class:`Observation` from an ``observation`` message, checked against the handshake's
    frame size; the depth image is dropped unless ``depth``."""
    pose = header.get("pose")
    if not isinstance(pose, dict):
        raise BridgeError("malformed", f"{where}: 'pose' must be an object (got {pose!r})")
    values = {k: float(_field(pose, k, (int, float), where, 0.0 if k == "pitch_deg" else None))
              for k in ("x_m", "y_m", "z_m", "yaw_deg", "pitch_deg")}
    bad = [k for k, v in values.items() if not math.isfinite(v)]
    if bad:
        raise BridgeError("malformed", f"{where}: pose.{bad[0]} must be finite (got {values[bad[0]]})")
    h, w = info.height, info.width
    rgb = blobs.get("rgb")
    if rgb is None or rgb.dtype != np.uint8 or rgb.shape != (h, w, 3):
        got = "none" if rgb is None else f"{rgb.dtype} {tuple(rgb.shape)}"
        raise BridgeError("malformed", f"{where}: 'rgb' must be uint8 of shape ({h}, {w}, 3), as the hello said "
                                       f"(got {got})")
    depth_m = blobs.get("depth_m") if depth else None
    if depth_m is not None and (depth_m.dtype != DTYPES["float32"] or depth_m.shape != (h, w)):
        raise BridgeError("malformed", f"{where}: 'depth_m' must be float32 of shape ({h}, {w}) "
                                       f"(got {depth_m.dtype} {tuple(depth_m.shape)})")
    hfov = float(_field(header, "hfov_deg", (int, float), where, info.hfov_deg))
    if not 1.0 <= hfov <= 179.0:  # NaN fails this too
        raise BridgeError("malformed", f"{where}: hfov_deg must be within 1..179 (got {hfov})")
    return Observation(rgb, Pose(**values), hfov,
                       int(_field(header, "step", int, where)), bool(_field(header, "blocked", bool, where, False)),
                       depth_m)


def error_message(kind: str, message: str) -> dict:
    return {"type": "error", "kind": kind, "message": message}
