# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The explorer's server: parameter validation, loopback-only binding, restarting a killed
worker, message framing, and what a flood or an oversized message does.  The browser side is
unittest/browser/explorer_e2e.mjs."""

import asyncio
import json
import os
import pathlib
import re
import signal
import socket
import subprocess
import time
import urllib.error
import urllib.request

import numpy as np
import pytest

from conftest import BUILD, ROOT, TARGET
from meso_luciani.explorer import protocol
from meso_luciani.explorer import server as server_module
from meso_luciani.explorer.scenes import PARAMETERS, SCENES
from meso_luciani.explorer.worker import pack_frame, unpack_frame

aiohttp = pytest.importorskip("aiohttp")
# The server's worker is LAMMPS through Debian's python3-lammps and meso_luciani.load(); the
# plugin target's LAMMPS is not what it runs.
debian_only = pytest.mark.skipif(TARGET != "debian",
                                 reason="the explorer's worker runs Debian's python3-lammps")


# -- the protocol, without a server ---------------------------------------------------

GOOD = [
    ({"cmd": "set", "name": "K", "value": 300}, {"cmd": "set", "name": "K", "value": 300.0}),
    ({"cmd": "set", "name": "dt", "value": 0.001}, {"cmd": "set", "name": "dt", "value": 0.001}),
    ({"cmd": "scene", "name": "pour"}, {"cmd": "scene", "name": "pour"}),
    ({"cmd": "pause", "value": True}, {"cmd": "pause", "value": True}),
    ({"cmd": "step", "steps": 5}, {"cmd": "step", "steps": 5}),
    ({"cmd": "colour", "value": "speed"}, {"cmd": "colour", "value": "speed"}),
    ({"cmd": "record", "frames": 10, "folder": "run-1"},
     {"cmd": "record", "frames": 10, "folder": "run-1"}),
]

BAD = [
    ([1, 2], "must be a JSON object"),
    ({"cmd": "set", "name": "K", "value": "300"}, "K must be a number"),
    ({"cmd": "set", "name": "K", "value": True}, "K must be a number"),
    ({"cmd": "set", "name": "K", "value": float("nan")}, "K must be finite"),
    ({"cmd": "set", "name": "K", "value": 1e9}, "out of range"),
    ({"cmd": "set", "name": "Z", "value": -1}, "out of range"),
    ({"cmd": "set", "name": "dt", "value": 0.5}, "out of range"),
    ({"cmd": "set", "name": "mass", "value": 1}, "unknown parameter 'mass'"),
    ({"cmd": "set", "name": "K; run 1000", "value": 1}, "unknown parameter"),
    ({"cmd": "scene", "name": "../../etc/passwd"}, "unknown scene"),
    ({"cmd": "pause", "value": "yes"}, "pause takes true or false"),
    ({"cmd": "step", "steps": 10 ** 9}, "whole number of steps"),
    ({"cmd": "step", "steps": 2.5}, "whole number of steps"),
    ({"cmd": "colour", "value": "red"}, "colour by one of"),
    ({"cmd": "record", "frames": 10, "folder": "../x"}, "recording folder name"),
    ({"cmd": "record", "frames": 10 ** 6}, "record takes"),
    ({"cmd": "shell", "line": "rm -rf /"}, "unknown command 'shell'"),
    ({}, "unknown command None"),
]


@pytest.mark.parametrize("message,expected", GOOD)
def test_good_messages_pass_in_normal_form(message, expected):
    assert protocol.check(message) == expected


@pytest.mark.parametrize("message,words", BAD)
def test_bad_messages_are_rejected_with_a_reason(message, words):
    with pytest.raises(protocol.Rejected) as error:
        protocol.check(message)
    assert words in str(error.value)


def test_every_range_is_enforced_at_both_ends():
    for name, (low, high) in PARAMETERS.items():
        assert protocol.check({"cmd": "set", "name": name, "value": low})["value"] == low
        assert protocol.check({"cmd": "set", "name": name, "value": high})["value"] == high
        for outside in (low - 1e-3 * max(1.0, abs(low)) - 1e-12, high * 1.001 + 1e-12):
            with pytest.raises(protocol.Rejected):
                protocol.check({"cmd": "set", "name": name, "value": outside})


def test_rate_limit_allows_bursts_then_a_steady_rate():
    now = [0.0]
    limit = protocol.RateLimit(rate=10.0, burst=5, clock=lambda: now[0])
    assert [limit.allow() for _ in range(7)] == [True] * 5 + [False] * 2
    now[0] += 0.35                       # 3.5 tokens back
    assert [limit.allow() for _ in range(4)] == [True] * 3 + [False]


def test_frames_round_trip():
    rng = np.random.default_rng(1)
    x, y, c = rng.random(77), rng.random(77), rng.integers(0, 6, 77)
    x2, y2, c2, box = unpack_frame(pack_frame(x, y, c, (12.5, 7.0)))
    np.testing.assert_allclose(x2, x, rtol=1e-6)
    np.testing.assert_allclose(y2, y, rtol=1e-6)
    np.testing.assert_array_equal(c2, c)
    assert box == (12.5, 7.0)
    with pytest.raises(ValueError):
        unpack_frame(b"JUNK" + bytes(20))


def test_every_scene_builds_and_runs_in_lammps():
    """Each scene's commands in a real LAMMPS: it makes or feeds matter and takes steps."""
    from conftest import open_lammps
    for scene in SCENES.values():
        lmp = open_lammps()
        lmp.commands_string(scene.setup({}))
        lmp.command("run 200 pre yes post no")
        x = lmp.numpy.extract_atom("x", nelem=lmp.get_natoms(), dim=3)
        assert lmp.get_natoms() > 0 and np.all(np.isfinite(x)), scene.name
        lmp.close()


# -- a real server ----------------------------------------------------------------------

def start_server(tmp_path, *options):
    """A real explorer server; yields (its URL, port, process) once its worker runs (or, when
    it waits for a page, has started), and stops it afterwards whatever happened."""
    env = dict(os.environ, PYTHONPATH=str(ROOT / "python"), MESO_LUCIANI_BUILD=str(BUILD))
    process = subprocess.Popen(["/usr/bin/python3", "-m", "meso_luciani.explorer", "--port", "0",
                                "--workdir", str(tmp_path), *options],
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    try:    # the server goes whatever happens, a failed start included
        line = process.stdout.readline()
        match = re.search(r"(http://127\.0\.0\.1:(\d+)/)\?token=([\w-]+)", line)
        assert match, line
        url = match.group(1)
        TOKENS[url] = match.group(3)
        if "--run-unwatched" in options:
            wait_for(lambda: state(url)["status"].get("steps", 0) > 0)
        else:
            wait_for(lambda: state(url)["worker_pid"] is not None)
        yield url, int(match.group(2)), process
    finally:
        process.send_signal(signal.SIGINT)
        try:
            process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            process.kill()


@pytest.fixture
def server(tmp_path):
    """Most tests look at the server with no page open: its worker keeps running."""
    yield from start_server(tmp_path, "--run-unwatched")


@pytest.fixture
def idle_server(tmp_path):
    """The explorer as a user starts it: the worker waits until a page connects."""
    yield from start_server(tmp_path)


TOKENS = {}    # the access token each server printed, by its base URL


def endpoint(url, path, token=None):
    return f"{url}{path}?token={TOKENS[url] if token is None else token}"


def state(url):
    with urllib.request.urlopen(endpoint(url, "api/state"), timeout=5) as response:
        return json.loads(response.read())


def wait_for(condition, timeout=30.0):
    end = time.time() + timeout
    while time.time() < end:
        try:
            if condition():
                return True
        except OSError:
            pass
        time.sleep(0.2)
    raise AssertionError("condition not met in time")


def listening_addresses(port):
    """Local addresses of the listening TCP sockets on `port`, from /proc/net/tcp{,6}."""
    found = []
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        for line in pathlib.Path(table).read_text().splitlines()[1:]:
            local, _, status = line.split()[1:4]
            address, hexport = local.split(":")
            if int(hexport, 16) == port and status == "0A":          # 0A: LISTEN
                found.append(address)
    return found


@debian_only
def test_server_listens_on_loopback_only(server):
    url, port, _ = server
    assert listening_addresses(port) == ["0100007F"]              # 127.0.0.1, nothing else
    assert state(url)["host"] == "127.0.0.1"
    # the machine's other addresses (hostname -I), where it has any: nothing listens there
    try:
        others = subprocess.run(["hostname", "-I"], capture_output=True, text=True,
                                timeout=5).stdout.split()
    except (OSError, subprocess.SubprocessError):
        others = []
    others = [a for a in others if "." in a and not a.startswith("127.")]
    for address in others:
        with pytest.raises(OSError):
            socket.create_connection((address, port), timeout=2).close()


@debian_only
def test_a_killed_worker_is_restarted_and_the_user_told(server):
    url, _, _ = server
    before = state(url)
    os.kill(before["worker_pid"], signal.SIGKILL)
    wait_for(lambda: state(url)["restarts"] == before["restarts"] + 1)
    wait_for(lambda: state(url)["status"].get("steps", 0) > 0)
    after = state(url)
    assert after["worker_pid"] != before["worker_pid"]
    assert "The simulation stopped" in after["message"]["text"]
    assert "restarts" in after["message"]["text"]


async def talk(url, messages, read_for=2.0):
    """Send `messages` (text) over the websocket; return (texts, frames) received."""
    texts, frames = [], []
    async with aiohttp.ClientSession() as session:
        async with session.ws_connect(endpoint(url, "ws")) as ws:
            for message in messages:
                if isinstance(message, bytes):
                    await ws.send_bytes(message)
                else:
                    await ws.send_str(message)
            end = time.time() + read_for
            while time.time() < end:
                try:
                    msg = await ws.receive(timeout=max(0.05, end - time.time()))
                except asyncio.TimeoutError:
                    break
                if msg.type == aiohttp.WSMsgType.TEXT:
                    texts.append(json.loads(msg.data))
                elif msg.type == aiohttp.WSMsgType.BINARY:
                    frames.append(unpack_frame(msg.data))
                else:
                    break
    return texts, frames


@debian_only
def test_websocket_framing_hello_replies_and_frames(server):
    url, _, _ = server
    texts, frames = asyncio.run(talk(url, [
        json.dumps({"cmd": "set", "name": "gravity", "value": 2.0}),
        json.dumps({"cmd": "set", "name": "K", "value": "lots"}),
        "this is not json",
        b"\x00\x01binary",
    ]))
    assert texts[0]["type"] == "hello" and {s["name"] for s in texts[0]["scenes"]} == set(SCENES)
    replies = [t for t in texts if t["type"] in ("ok", "rejected")]
    assert replies[0] == {"type": "ok", "cmd": "set"}
    assert replies[1]["type"] == "rejected" and "K must be a number" in replies[1]["message"]
    assert replies[2] == {"type": "rejected", "message": "a message must be JSON"}
    assert replies[3]["message"] == "binary messages are not accepted"
    assert len(frames) >= 10                                      # about 30 per second
    x, y, colour, box = frames[-1]
    statuses = [t for t in texts if t["type"] == "status"]
    assert statuses and len(x) == statuses[-1]["atoms"] and box == SCENES["granular-column"].box
    assert statuses[-1]["params"]["gravity"] == 2.0               # the running scene took it


@debian_only
def test_a_flood_and_an_oversized_message_leave_the_server_serving(server):
    url, _, _ = server
    flood = [json.dumps({"cmd": "colour", "value": "type"})] * 300
    texts, _ = asyncio.run(talk(url, flood, read_for=1.0))
    rejected = [t for t in texts if t.get("message") == "too many messages: slow down"]
    accepted = [t for t in texts if t.get("type") == "ok"]
    assert rejected and accepted and len(accepted) < 300
    # a message over the size limit closes that connection, and only that one
    texts, _ = asyncio.run(talk(url, ["x" * (protocol.MAX_MESSAGE_BYTES * 4)], read_for=1.0))
    steps = state(url)["status"]["steps"]
    wait_for(lambda: state(url)["status"]["steps"] > steps)
    texts, frames = asyncio.run(talk(url, [], read_for=1.0))
    assert texts[0]["type"] == "hello" and frames


@debian_only
def test_colouring_and_recording_do_what_the_page_asks(server, tmp_path):
    url, _, _ = server
    texts, frames = asyncio.run(talk(url, [json.dumps({"cmd": "colour", "value": "contacts"})],
                                     read_for=1.5))
    contacts = frames[-1][2]
    assert np.all(contacts == np.round(contacts)) and contacts.max() >= 2      # counts
    texts, frames = asyncio.run(talk(url, [json.dumps({"cmd": "colour", "value": "speed"})],
                                     read_for=1.5))
    assert frames[-1][2].min() >= 0 and not np.all(frames[-1][2] == np.round(frames[-1][2]))
    texts, _ = asyncio.run(talk(url, [json.dumps({"cmd": "record", "frames": 3,
                                                  "folder": "three"})], read_for=3.0))
    reply = [t for t in texts if t.get("cmd") == "record"][0]
    folder = tmp_path / "recordings" / "three"
    assert "recordings/three" in reply["message"] and str(tmp_path) not in reply["message"]
    wait_for(lambda: len(list(folder.glob("frame.*.png"))) == 3)
    assert all(p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for p in folder.glob("*.png"))


def test_the_error_line_of_a_dead_worker_is_read_from_its_log(tmp_path):
    from meso_luciani.explorer.server import last_error, read_map
    log = tmp_path / "worker.log"
    log.write_text("Step Atoms KinEng\n0 544 0\nERROR: Neighbor list overflow, boost "
                   "neigh_modify one (src/npair_half_bin_atomonly_newton.cpp:150)\n"
                   "Last command: run 25 pre no post no\n")
    assert last_error(log).startswith("ERROR: Neighbor list overflow")
    assert last_error(tmp_path / "missing.log") is None
    cells = read_map()["cells"]
    assert len(cells) == 36 and {c["zone"] for c in cells} <= {"A1", "A2", "A3", "B1", "B2", "B3"}


# -- what a hostile page or client tries ------------------------------------------------------

def http_status(url, headers=None):
    request = urllib.request.Request(url, headers=headers or {})
    try:
        with urllib.request.urlopen(request, timeout=5) as response:
            return response.status, response.read().decode(errors="replace")
    except urllib.error.HTTPError as error:
        return error.code, error.read().decode(errors="replace")


@debian_only
def test_only_this_explorers_page_with_its_token_gets_in(server):
    url, port, _ = server
    # the printed URL works; the page's scripts need no token (they hold no data)
    assert http_status(endpoint(url, ""))[0] == 200
    assert http_status(url + "static/explorer.js")[0] == 200
    # no token, a wrong one, a foreign Host (DNS rebinding), a foreign Origin: refused, said why
    for path in ("", "api/state", "api/map", "map.png", "ws"):
        code, text = http_status(url + path)
        assert code == 403 and "access token" in text, (path, code)
        assert http_status(endpoint(url, path, token="guess"))[0] == 403
    code, text = http_status(endpoint(url, "api/state"), {"Host": f"evil.example:{port}"})
    assert code == 403 and "is not this explorer" in text
    code, text = http_status(endpoint(url, "api/state"), {"Origin": "http://evil.example"})
    assert code == 403 and "Origin" in text
    assert http_status(endpoint(url, "api/state"), {"Origin": f"http://127.0.0.1:{port}"})[0] == 200


async def handshake(url, headers):
    async with aiohttp.ClientSession() as session:
        try:
            async with session.ws_connect(endpoint(url, "ws"), headers=headers):
                return "open"
        except aiohttp.WSServerHandshakeError as error:
            return error.status


@debian_only
def test_a_websocket_from_another_origin_is_refused(server):
    url, port, _ = server
    assert asyncio.run(handshake(url, {"Origin": "http://evil.example"})) == 403
    assert asyncio.run(handshake(url, {"Host": f"evil.example:{port}"})) == 403
    assert asyncio.run(handshake(url, {"Origin": f"http://127.0.0.1:{port}"})) == "open"


@debian_only
def test_malformed_messages_are_answered_with_why(server):
    url, _, _ = server
    bad = [json.dumps({"cmd": "set", "name": ["K"], "value": 1}),
           json.dumps({"cmd": "set", "name": "K", "value": 10 ** 400}),
           "[" * 2000 + "]" * 2000,
           json.dumps({"cmd": ["scene"]}),
           json.dumps({"cmd": "colour", "value": {"a": 1}})]
    texts, _ = asyncio.run(talk(url, bad, read_for=1.5))
    rejected = [t for t in texts if t.get("type") == "rejected"]
    assert len(rejected) == len(bad), texts
    assert any("must be a string" in t["message"] for t in rejected)
    assert any("400 digits" in t["message"] or "digits" in t["message"] for t in rejected)
    assert any("nested so deeply" in t["message"] for t in rejected)
    # and the server goes on serving
    steps = state(url)["status"]["steps"]
    wait_for(lambda: state(url)["status"]["steps"] > steps)


@debian_only
def test_a_burst_of_restarts_neither_blocks_nor_piles_up(server):
    """20 resets at once: every page keeps its answers flowing (the event loop never waits on
    a worker), and the worker restarts a few times, not 20."""
    url, _, _ = server
    before = state(url)["restarts"]
    started = time.time()
    texts, _ = asyncio.run(talk(url, [json.dumps({"cmd": "reset"})] * 20, read_for=1.0))
    assert sum(t.get("cmd") == "reset" for t in texts) == 20
    assert time.time() - started < 5.0
    answered = time.time()
    state(url)
    assert time.time() - answered < 1.0        # /api/state answers at once meanwhile
    wait_for(lambda: state(url)["status"].get("steps", 0) > 0)
    pids = set()
    for _ in range(5):
        pids.add(state(url)["worker_pid"])
        time.sleep(0.5)
    assert len(pids - {None}) <= 2             # settled on one worker (two while switching)


@debian_only
def test_recordings_refuse_existing_folders_and_links(server, tmp_path):
    url, _, _ = server
    record = lambda name: json.dumps({"cmd": "record", "frames": 2, "folder": name})
    (tmp_path / "recordings").mkdir(exist_ok=True)
    (tmp_path / "recordings" / "taken").mkdir()
    outside = tmp_path / "outside"
    outside.mkdir()
    (tmp_path / "recordings" / "link").symlink_to(outside)
    texts, _ = asyncio.run(talk(url, [record("taken"), record("link"), record("fresh")],
                                read_for=2.0))
    replies = [t for t in texts if t.get("cmd") == "record" or t.get("type") == "rejected"]
    assert "recordings/taken exists" in replies[0]["message"]
    assert "recordings/link exists" in replies[1]["message"]
    assert replies[2]["type"] == "ok" and str(tmp_path) not in replies[2]["message"]
    assert not any(outside.iterdir())
    wait_for(lambda: len(list((tmp_path / "recordings" / "fresh").glob("*.png"))) == 2)


@debian_only
def test_too_many_pages_at_once_are_refused(server):
    url, _, _ = server

    async def crowd():
        async with aiohttp.ClientSession() as session:
            sockets, refused = [], 0
            for _ in range(server_module.MAX_CLIENTS + 2):
                try:
                    sockets.append(await session.ws_connect(endpoint(url, "ws")))
                except aiohttp.WSServerHandshakeError as error:
                    refused += error.status == 503
            for ws in sockets:
                await ws.close()
            return len(sockets), refused
    opened, refused = asyncio.run(crowd())
    assert opened == server_module.MAX_CLIENTS and refused == 2


def test_old_worker_logs_are_removed(tmp_path):
    """Logs of the last KEPT_LOGS workers stay; older ones go."""
    for n in range(1, 9):
        (tmp_path / f"worker-{n}.log").write_text("x")
    server_module.remove_stale_log(tmp_path, 9)
    kept = sorted(int(p.stem.split("-")[1]) for p in tmp_path.glob("worker-*.log"))
    assert kept == [n for n in range(1, 9) if n != 9 - server_module.KEPT_LOGS]
    for n in range(10, 14):
        server_module.remove_stale_log(tmp_path, n)
    kept = sorted(int(p.stem.split("-")[1]) for p in tmp_path.glob("worker-*.log"))
    assert kept == [1, 2, 3]


def test_blowups_name_their_cause():
    from meso_luciani.explorer.worker import blowup_message
    params = {"K": 5.0, "Z": 0.05, "dt": 0.01}
    inside = blowup_message("3 particles were lost", params, {"dt_c": 2.39, "fraction": 0.004,
                                                             "suggested": 0.478})
    assert "too large" not in inside and "something else" in inside
    outside = blowup_message("3 particles were lost", dict(params, dt=0.05),
                             {"dt_c": 0.03, "fraction": 1.7, "suggested": 0.006})
    assert "too large" in outside


@debian_only
def test_safe_dt_stays_within_what_set_allows(server):
    """A soft law has a dt_c far above the largest dt the slider allows: safe_dt stops there."""
    url, _, _ = server
    low_K = 2.0                    # Z = 0: dt_c = 2 sqrt(mu / K) = 1, and 0.2 dt_c > 0.1
    asyncio.run(talk(url, [json.dumps({"cmd": "set", "name": "K", "value": low_K}),
                           json.dumps({"cmd": "set", "name": "Z", "value": 0.0}),
                           json.dumps({"cmd": "safe_dt"})], read_for=1.5))
    # the column may then blow up under gravity at that dt; its message names the dt too
    top = PARAMETERS["dt"][1]

    def capped():
        now = state(url)
        params, message = now["status"].get("params", {}), (now["message"] or {}).get("text", "")
        return (params.get("K") == low_K and params.get("dt") == top) or \
            f"(dt = {top:g}, dt_c = 1)" in message
    wait_for(capped)


def client_frame(opcode, payload, fin=True, masked=True):
    """One client frame (RFC 6455), masked as a browser masks it unless `masked` is False."""
    head = bytes([(0x80 if fin else 0) | opcode])
    n, mask_bit = len(payload), 0x80 if masked else 0
    if n < 126:
        head += bytes([mask_bit | n])
    elif n < 65536:
        head += bytes([mask_bit | 126]) + n.to_bytes(2, "big")
    else:
        head += bytes([mask_bit | 127]) + n.to_bytes(8, "big")
    if not masked:
        return head + payload
    mask = os.urandom(4)
    return head + mask + bytes(b ^ mask[k % 4] for k, b in enumerate(payload))


def raw_websocket_close_code(server, frames, with_handshake=False):
    """Open the websocket by hand, send `frames` (bytes) and return the close code of the
    server's close frame (None when it sent none).  With `with_handshake` the frames go out in
    the same packet as the upgrade request, before the server has answered it."""
    url, port, _ = server
    upgrade = (f"GET /ws?token={TOKENS[url]} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n"
               "Upgrade: websocket\r\nConnection: Upgrade\r\n"
               "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
               "Sec-WebSocket-Version: 13\r\n\r\n").encode()
    with socket.create_connection(("127.0.0.1", port), timeout=10) as sock:
        sock.sendall(upgrade + (b"".join(frames) if with_handshake else b""))
        received = b""
        while b"\r\n\r\n" not in received:
            received += sock.recv(4096)
        assert received.startswith(b"HTTP/1.1 101"), received[:200]
        received = received.split(b"\r\n\r\n", 1)[1]

        def read(wait, longest=None):
            # also between sends: once the server closes, a reset from it would discard what
            # is still unread here, its close frame included.  Reads until `wait` passes with
            # nothing new, or `longest` has passed in all (the server streams frames).
            nonlocal received
            sock.settimeout(wait)
            end = None if longest is None else time.monotonic() + longest
            try:
                while end is None or time.monotonic() < end:
                    data = sock.recv(65536)
                    if not data:
                        break
                    received += data
            except (BlockingIOError, ConnectionResetError, socket.timeout):
                pass
            finally:
                sock.settimeout(10)   # sends block again: a frame goes out whole
        try:
            if not with_handshake:
                for frame in frames:
                    sock.sendall(frame)
                    # a moment for the server's answer, and no more sends once it came: a frame
                    # sent after the server closed draws a reset that would discard the close
                    # frame not read yet (seen under load with no wait)
                    read(0.05, longest=0.05)
                    if close_code(received) is not None:
                        break
        except (BrokenPipeError, ConnectionResetError):
            pass                            # closed already, mid-message
        read(10)
    return close_code(received)


def close_code(received):
    """The code of the first close frame (opcode 8) in the server's (unmasked) frames, or None."""
    at = 0
    while at + 2 <= len(received):
        opcode, length = received[at] & 0x0F, received[at + 1] & 0x7F
        at += 2
        if length == 126:
            length, at = int.from_bytes(received[at:at + 2], "big"), at + 2
        elif length == 127:
            length, at = int.from_bytes(received[at:at + 8], "big"), at + 8
        if opcode == 8:
            return int.from_bytes(received[at:at + 2], "big")
        at += length
    return None


@debian_only
def test_fragments_cannot_add_up_past_the_message_limit(server):
    """A 64 kB text message in 2 kB fragments, each under the 4 kB limit: the server closes
    the socket with 1009 (message too big) instead of assembling it."""
    chunk = b"x" * 2048
    frames = [client_frame(1 if k == 0 else 0, chunk, fin=k == 31) for k in range(32)]
    assert raw_websocket_close_code(server, frames) == 1009


@debian_only
@pytest.mark.parametrize("with_handshake", [False, True], ids=["after-upgrade", "with-upgrade"])
def test_unmasked_client_frames_close_the_connection(server, with_handshake):
    """RFC 6455 5.1: a server must close the connection on an unmasked client frame.  The
    masked frame before it is a valid message; the unmasked one ends the connection (1002)."""
    hello = json.dumps({"cmd": "pause", "value": True}).encode()
    frames = [client_frame(1, hello), client_frame(1, hello, masked=False)]
    assert raw_websocket_close_code(server, frames, with_handshake) == 1002


@debian_only
def test_masked_frames_of_every_length_class_pass(server):
    """The scanner must follow frame boundaries through the 7-bit, 16-bit and 64-bit length
    forms: masked binary frames of each form are answered ("binary messages are not
    accepted") and the connection stays up; then a close frame gets the normal 1000."""
    frames = [client_frame(2, b"b" * n) for n in (0, 125, 126, 3000)]
    frames.append(client_frame(8, (1000).to_bytes(2, "big")))
    assert raw_websocket_close_code(server, frames) == 1000


@pytest.mark.parametrize("chunk", [1, 3, 7, 1 << 20], ids=lambda n: f"chunks-of-{n}")
def test_the_frame_scanner_follows_boundaries_in_any_chunking(chunk):
    from meso_luciani.explorer.protocol import ClientFrameScanner
    masked = b"".join(client_frame(op, b"p" * n, fin=fin)
                      for op, n, fin in [(1, 0, True), (1, 125, False), (0, 126, False),
                                         (0, 70000, True), (9, 4, True)])
    for tail, expected in [(b"", True), (client_frame(1, b"x", masked=False), False)]:
        stream, scanner = masked + tail, ClientFrameScanner()
        starts = range(0, len(stream), chunk)
        first_refusal = next((at for at in starts if not scanner.feed(stream[at:at + chunk])),
                             None)
        if expected:
            assert first_refusal is None
        else:   # refused in the chunk that holds the unmasked frame's second byte, not before
            assert first_refusal is not None
            assert first_refusal <= len(masked) + 1 < first_refusal + chunk


def cpu_seconds(pid):
    """User + system CPU time of a process so far, from /proc/PID/stat."""
    fields = pathlib.Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


@debian_only
def test_the_worker_waits_without_cpu_while_no_page_is_connected(idle_server):
    """With no page the worker takes no steps and next to no CPU (< 5% of a core over 2 s);
    a page that connects wakes it, and its steps advance."""
    url, _, _ = idle_server
    pid = state(url)["worker_pid"]
    # the worker has started and been told: its start-up CPU (imports, the scene) has stopped
    # rising.  A fixed wait is too short on a loaded machine; a busy worker never settles and
    # fails below
    cpu, deadline = cpu_seconds(pid), time.time() + 20
    while time.time() < deadline:
        time.sleep(0.5)
        now = cpu_seconds(pid)
        if now - cpu < 0.01:
            break
        cpu = now
    steps, cpu = state(url)["status"].get("steps"), cpu_seconds(pid)
    time.sleep(2.0)
    assert cpu_seconds(pid) - cpu < 0.1, "the worker used CPU with no page connected"
    assert state(url)["status"].get("steps") == steps

    async def watch():
        async with aiohttp.ClientSession() as session:
            async with session.ws_connect(endpoint(url, "ws")) as ws:
                await asyncio.sleep(2.0)
                await ws.close()
    asyncio.run(watch())
    assert state(url)["status"]["steps"] > (steps or 0)
