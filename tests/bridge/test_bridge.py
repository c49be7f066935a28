"""The app bridge: the embedded world explored from another process over TCP, end to end, and
apps that hang, disconnect, send malformed frames or speak another version."""

import re
import socket
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

from exploreai.app import Action, AppInfo, Observation, Pose, Wrapper, make
from exploreai.bridge import BridgeApp, BridgeServer, parse_address, wire
from exploreai.bridge.channel import Channel
from exploreai.errors import ActionError, AppError, BridgeError

SMALL = dict(detector="oracle", width=192, height=108, max_scan_cycles=2, video=False, seed=0)


def _summary(result) -> dict:
    s = result.summary()
    return {k: s[k] for k in ("traces", "steps", "object", "view", "path", "log", "completed", "end")}


def test_explore_over_the_bridge_matches_in_process(tmp_path):
    from exploreai.runner import explore

    server = subprocess.Popen([sys.executable, "-m", "exploreai", "serve", "living-room", "--width", "192",
                               "--height", "108", "--once"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        line = server.stdout.readline()
        address = re.search(r"tcp://[0-9.]+:\d+", line)
        assert address, (line, server.stderr.read() if server.poll() is not None else "")
        bridged = explore(f"bridge:{address.group(0)}", out=tmp_path / "bridged", **SMALL)
        assert server.wait(timeout=60) == 0  # --once: the session ended with the client's close
    finally:
        if server.poll() is None:
            server.kill()
    local = explore("living-room", out=tmp_path / "local", **SMALL)
    assert _summary(bridged) == _summary(local)
    assert bridged.summary()["end"] == "finished" and bridged.score is not None
    run = bridged.ekb.run
    assert run["appId"] == "world:living-room" and run["appTransport"] == address.group(0)
    assert "appTransport" not in local.ekb.run
    b, loc = bridged.ekb.traces(), local.ekb.traces()
    assert list(b["category"]) == list(loc["category"]) and list(b["status"]) == list(loc["status"])


# ---------------------------------------------------------------- the wire, pure
def test_an_observation_survives_the_wire_bit_for_bit():
    rgb = np.random.default_rng(0).integers(0, 255, (36, 64, 3), np.uint8)
    depth = np.full((36, 64), np.inf, np.float32)
    depth[3, 4] = 1.25
    obs = Observation(rgb, Pose(1.0 / 3, 1.6, -2.5e-7, 359.99, -4.0), 90.0, 17, True, depth)
    header, blobs = wire.observation_message(obs)
    data = wire.encode(header, blobs)
    n = wire.header_length(data[:4], "test")
    back_header = wire.decode_header(data[4:4 + n], "test")
    back = wire.observation_from(back_header, wire.decode_blobs(wire.blob_sizes(back_header, "test"), data[4 + n:]),
                                 AppInfo("x:y", 64, 36, 90.0, True), "test")
    assert back.pose == obs.pose and back.step == 17 and back.blocked
    assert np.array_equal(back.rgb, rgb) and np.array_equal(back.depth_m, depth)


def test_what_an_app_says_of_itself_crosses_the_wire_with_its_step_height_and_controls():
    from exploreai.app import Control

    info = AppInfo("doom:freedoom2/MAP01", 640, 360, 90.0, True, tuple(c for c in Control if c is not Control.LOOK),
                   name="freedoom2/MAP01", version="base", build="ab" * 32, step_m=0.75)
    back = wire.info_from(wire.info_message(info), "test")
    assert back == info
    assert wire.info_from({k: v for k, v in wire.info_message(info).items() if k != "step_m"}, "t").step_m == 0.0
    with pytest.raises(BridgeError, match="'step_m' must be a number"):
        wire.info_from({**wire.info_message(info), "step_m": True}, "test")
    with pytest.raises(BridgeError, match="step_m must be within 0..2"):
        wire.info_from({**wire.info_message(info), "step_m": 5}, "test")


@pytest.mark.parametrize("header, message", [
    ({"type": "observation", "step": 1, "hfov_deg": 90, "pose": {"x_m": 0, "y_m": 1, "z_m": 0, "yaw_deg": "north"}},
     "'yaw_deg' must be a number (got 'north')"),
    ({"type": "observation", "step": 1, "hfov_deg": 90, "pose": {"x_m": 0, "y_m": 1, "z_m": 1e999, "yaw_deg": 0}},
     "pose.z_m must be finite"),
    ({"type": "observation", "step": 1.5, "hfov_deg": 90, "pose": {"x_m": 0, "y_m": 1, "z_m": 0, "yaw_deg": 0}},
     "'step' must be int (got 1.5)"),
])
def test_a_malformed_observation_names_its_field(header, message):
    info = AppInfo("x:y", 64, 36, 90.0, False)
    with pytest.raises(BridgeError, match=re.escape(message)) as err:
        wire.observation_from(header, {"rgb": np.zeros((36, 64, 3), np.uint8)}, info, "tcp://h:1: reply to act")
    assert err.value.kind == "malformed" and str(err.value).startswith("bridge malformed: tcp://h:1: reply to act")


def test_a_frame_that_does_not_fit_the_handshake_is_malformed():
    header = {"type": "observation", "step": 1, "hfov_deg": 90, "pose": {"x_m": 0, "y_m": 1, "z_m": 0, "yaw_deg": 0}}
    with pytest.raises(BridgeError, match=r"'rgb' must be uint8 of shape \(36, 64, 3\).*got uint8 \(18, 64, 3\)"):
        wire.observation_from(header, {"rgb": np.zeros((18, 64, 3), np.uint8)}, AppInfo("x:y", 64, 36, 90.0, False),
                              "test")


@pytest.mark.parametrize("address, message", [
    ("127.0.0.1:5000", "must look like tcp://HOST:PORT"),
    ("tcp://127.0.0.1", "port must be a number"),
    ("tcp://127.0.0.1:5000?timeout=fast", "timeout must be seconds"),
    ("tcp://127.0.0.1:5000?retries=3", "unknown option 'retries'"),
])
def test_a_bad_address_is_refused_before_connecting(address, message):
    with pytest.raises(AppError, match=re.escape(message)):
        parse_address(address)
    assert parse_address("tcp://localhost:5000?timeout=2.5") == ("localhost", 5000, 2.5)


# ---------------------------------------------------------------- apps that misbehave
class Fault(Wrapper):
    """The world, failing at its ``after``-th act: it hangs, crashes (raises), reports a NaN pose,
    sends a half frame, or (``drop``) its bridge drops the connection."""

    def __init__(self, app, mode: str, after: int) -> None:
        super().__init__(app)
        self.mode, self.after, self.acts = mode, after, 0
        self.release = threading.Event()

    def act(self, action: Action) -> Observation:
        obs = self.app.act(action)
        self.acts += 1
        if self.acts >= self.after:
            if self.mode == "hang":
                self.release.wait(30)
            elif self.mode == "crash":
                raise RuntimeError("the app crashed")
            elif self.mode == "nan-pose":
                return Observation(obs.rgb, Pose(float("nan"), 1.6, 0.0, 0.0), obs.hfov_deg, obs.step)
            elif self.mode == "half-frame":
                return Observation(obs.rgb[: obs.rgb.shape[0] // 2], obs.pose, obs.hfov_deg, obs.step)
        return obs


class Dropping(BridgeServer):
    """Drops the connection instead of answering the app's ``after``-th act."""

    def session(self, channel):
        self.channel = channel
        super().session(channel)

    def reply(self, header):
        app = self.app
        if header["type"] == "act" and app.mode == "drop" and app.acts + 1 >= app.after:
            self.channel.sock.shutdown(socket.SHUT_RDWR)
        return super().reply(header)


@pytest.fixture(scope="module", autouse=True)
def _renderer_compiled():
    """The renderer's kernels compiled (numba, cached beside the package) in the main thread before
    a server thread renders: a fresh clone compiles them on first use, and compiling inside a
    server thread on a loaded machine outlasted these tests' timeouts and then aborted the
    interpreter (a fresh-clone CI run beside two benchmarks, session 27)."""
    with make("world:living-room", width=64, height=36, depth=True) as app:
        app.reset()
        app.act(Action.turn(10.0))


def _serve(app, server_cls=BridgeServer):
    server = server_cls(app).open()
    threading.Thread(target=server.serve, daemon=True).start()
    return server


@pytest.mark.parametrize("mode, kind", [("hang", "timeout"), ("drop", "disconnected"),
                                        ("half-frame", "malformed"), ("crash", "remote"), ("nan-pose", "remote")])
def test_an_app_that_fails_mid_run_ends_it_with_its_failure_recorded(tmp_path, mode, kind):
    from exploreai.ekb import load
    from exploreai.runner import explore

    fault = Fault(make("world:living-room", width=192, height=108, depth=True), mode, after=260)
    server = _serve(fault, Dropping)
    address, t0 = server.address, time.perf_counter()
    try:
        with pytest.raises(BridgeError) as err:
            explore(f"bridge:{address}?timeout=1", out=tmp_path / "run", **SMALL)
    finally:
        fault.release.set()
        server.close()
    assert err.value.kind == kind and str(err.value).startswith(f"bridge {kind}: {address}"), str(err.value)
    assert time.perf_counter() - t0 < 30
    assert any(str(tmp_path / "run") in note for note in err.value.__notes__)
    ekb = load(tmp_path / "run")  # the run folder loads, with what was recorded up to the failure
    assert ekb.run["endReason"] == "app_failed"
    failures = ekb.query("""PREFIX ekb: <urn:exploreai:ekb:>
        SELECT ?kind ?step ?detail WHERE { ?run a ekb:Run ; ekb:hasFailure ?f . ?f ekb:kind ?kind ;
        ekb:step ?step ; ekb:detail ?detail }""")
    # the 260th input is the one that failed: 259 were answered
    assert list(failures["kind"]) == [f"app_{kind}"] and int(failures["step"][0]) == 259
    assert len(ekb.traces()) >= 1  # the trace documented before step 260 is kept
    if mode in ("crash", "nan-pose"):  # the app's own error, reported by its server, which goes on serving
        assert "RuntimeError: the app crashed" in str(err.value) or "non-finite pose.x_m" in str(err.value)
    scans = ekb.query("PREFIX ekb: <urn:exploreai:ekb:> SELECT ?s WHERE { ?s a ekb:Scan }")
    assert len(scans) >= 1


def test_an_app_that_fails_at_reset_leaves_a_loadable_run(tmp_path):
    from exploreai.ekb import load
    from exploreai.runner import explore

    class NoReset(Wrapper):
        def reset(self, *, seed=None):
            raise AppError("the scene failed to load")

    server = _serve(NoReset(make("world:living-room", width=192, height=108)))
    try:
        with pytest.raises(BridgeError, match="the app reported app: the scene failed to load") as err:
            explore(f"bridge:{server.address}", out=tmp_path / "run", **SMALL)
    finally:
        server.close()
    assert err.value.kind == "remote"
    ekb = load(tmp_path / "run")
    assert ekb.run["endReason"] == "app_failed" and len(ekb.traces()) == 0


def test_an_action_the_app_refuses_is_an_action_error_and_the_session_goes_on():
    server = _serve(make("world:living-room", width=64, height=36))
    try:
        with BridgeApp(server.address) as app:
            app.reset(seed=0)
            with pytest.raises(ActionError, match="metres must be within"):
                app.act(Action.forward(100.0))
            assert app.act(Action.turn(30)).pose.yaw_deg == pytest.approx(30)
    finally:
        server.close()


def test_a_server_of_another_version_is_refused_clearly():
    class Future(BridgeServer):
        def reply(self, header):
            if header["type"] == "hello":
                return {**wire.hello(app=wire.info_message(self.app.info)), "version": 2}, None
            return super().reply(header)

    server = _serve(make("world:living-room", width=64, height=36), Future)
    try:
        with pytest.raises(BridgeError, match="speaks 'exploreai-bridge' version 2; this client speaks "
                                              "'exploreai-bridge' version 1") as err:
            BridgeApp(server.address).reset()
        assert err.value.kind == "version"
    finally:
        server.close()


def test_something_that_is_not_a_bridge_gives_a_malformed_error():
    listener = socket.create_server(("127.0.0.1", 0))

    def answer():
        conn, _ = listener.accept()
        conn.recv(1024)
        conn.sendall(b"HTTP/1.1 400 Bad Request\r\n\r\n")
        conn.close()

    threading.Thread(target=answer, daemon=True).start()
    port = listener.getsockname()[1]
    try:
        with pytest.raises(BridgeError, match=r"header length .* \(not an exploreai-bridge message\?\)") as err:
            BridgeApp(f"tcp://127.0.0.1:{port}?timeout=5").open()
        assert err.value.kind == "malformed"
    finally:
        listener.close()


def test_nothing_listening_is_refused_and_the_cli_says_so(tmp_path):
    from typer.testing import CliRunner

    from exploreai.cli import app

    probe = socket.create_server(("127.0.0.1", 0))
    port = probe.getsockname()[1]
    probe.close()
    with pytest.raises(BridgeError, match="cannot connect") as err:
        BridgeApp(f"tcp://127.0.0.1:{port}").open()
    assert err.value.kind == "refused"
    result = CliRunner().invoke(app, ["explore", f"bridge:tcp://127.0.0.1:{port}", "--out", str(tmp_path / "r"),
                                      "--detector", "oracle", "--no-video"])
    assert result.exit_code != 0 and isinstance(result.exception, BridgeError)


@pytest.mark.parametrize("request_header, message", [
    ({"type": "act", "control": [], "amount": 1}, "'control' must be one of"),
    ({"type": "act", "control": "turn", "amount": float("nan")}, "'amount' must be finite"),
    ({"type": "act", "control": "turn", "amount": 1, "blobs": [{"name": "x", "dtype": [], "shape": [1]}]},
     "needs a name and a dtype"),
    ({"type": "act", "control": "turn", "amount": 1, "blobs": [{"name": "x", "dtype": "uint8", "shape": [1]}] * 9},
     "at most 4 arrays"),
])
def test_a_malformed_request_is_answered_and_the_server_goes_on(request_header, message):
    import json

    server = _serve(make("world:living-room", width=64, height=36))
    try:
        host, port, _ = parse_address(server.address)
        for _ in range(2):  # the second connection is served as the first was
            bad = Channel(socket.create_connection((host, port)), server.address, 5)
            bad.send(wire.hello())
            bad.receive("hello")
            head = json.dumps(request_header).encode()  # NaN as JSON allows it, bypassing encode()
            bad.sock.sendall(len(head).to_bytes(4, "big") + head)
            header, _ = bad.receive("act")
            assert header["type"] == "error" and header["kind"] == "protocol" and message in header["message"]
            bad.close()
    finally:
        server.close()


def test_a_reply_trickled_byte_by_byte_still_times_out():
    listener = socket.create_server(("127.0.0.1", 0))
    stop = threading.Event()

    def trickle():
        conn, _ = listener.accept()
        conn.recv(1024)
        conn.sendall((100).to_bytes(4, "big"))  # a 100-byte header follows...
        while not stop.is_set():  # ...a byte every 0.2 s: no single read waits the 1 s timeout
            try:
                conn.sendall(b" ")
            except OSError:
                return
            time.sleep(0.2)

    threading.Thread(target=trickle, daemon=True).start()
    t0 = time.perf_counter()
    try:
        with pytest.raises(BridgeError) as err:
            BridgeApp(f"tcp://127.0.0.1:{listener.getsockname()[1]}?timeout=1").open()
    finally:
        stop.set()
        listener.close()
    assert err.value.kind == "timeout" and time.perf_counter() - t0 < 5


def test_the_server_survives_a_client_that_breaks_the_protocol():
    server = _serve(make("world:living-room", width=64, height=36))
    try:
        host, port, _ = parse_address(server.address)
        bad = Channel(socket.create_connection((host, port)), server.address, 5)
        bad.send({"type": "act", "control": "turn", "amount": 10})  # no hello first
        header, _ = bad.receive("act")
        assert header["type"] == "error" and header["kind"] == "protocol" and "hello first" in header["message"]
        bad.close()
        with BridgeApp(server.address) as app:  # the next client is served as usual
            assert app.reset(seed=0).rgb.shape == (36, 64, 3)
        assert server.sessions == 2
    finally:
        server.close()
