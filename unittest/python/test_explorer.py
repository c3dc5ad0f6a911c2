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
from meso_luciani import presets
from meso_luciani.timestep import safe_timestep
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
    # the numbers come from the preset's file (examples/drop-a-blob/presets/honey.in)
    ({"cmd": "preset", "name": "honey"},
     {"cmd": "preset", "name": "honey",
      "params": {"K": 30.0, "De": 1.0, "Z": 15.0, "Dv": 1.0, "ambient": 0.1}}),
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
    ({"cmd": "preset", "name": "../presets/honey"}, "unknown preset"),
    ({"cmd": "preset", "name": ["honey"]}, "the preset name must be a string"),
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


def test_a_preset_takes_its_numbers_from_its_file_never_from_the_page():
    """A page that sends numbers with a preset's name gets the file's: K 1e30 would pass no
    slider's range."""
    checked = protocol.check({"cmd": "preset", "name": "honey", "params": {"K": 1e30}})
    assert checked["params"]["K"] == presets.load("honey")["K"] == 30.0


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


def test_the_shared_budget_leaves_a_fair_share_to_the_quiet_pages():
    """One page that takes all it can (a flood, or a page reconnecting for fresh bursts) gets
    at most the first half of the shared pool and its own share of the rest; a quiet page is
    still served.  Before, a flood emptied the pool and every other page was 'busy'."""
    now = [0.0]
    budget = protocol.SharedBudget(rate=100.0, burst=200, clock=lambda: now[0])
    flood = sum(budget.allow("flood", pages=2) for _ in range(1000))
    assert 100 <= flood <= 101           # down to half the pool
    assert all(budget.allow("quiet", pages=2) for _ in range(10))
    for _ in range(20):                  # a second later and on: the flood shares the refill
        now[0] += 0.05
        budget.allow("flood", pages=2)
        assert budget.allow("quiet", pages=2)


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

def start_server(tmp_path, *options, descriptors=None):
    """A real explorer server; yields (its URL, port, process) once its worker runs (or, when
    it waits for a page, has started), and stops it afterwards whatever happened.  With
    `descriptors`, it runs under that soft limit of open files."""
    import resource

    def limit():
        if descriptors:
            resource.setrlimit(resource.RLIMIT_NOFILE,
                               (descriptors, resource.getrlimit(resource.RLIMIT_NOFILE)[1]))
    env = dict(os.environ, PYTHONPATH=str(ROOT / "python"), MESO_LUCIANI_BUILD=str(BUILD))
    process = subprocess.Popen(["/usr/bin/python3", "-m", "meso_luciani.explorer", "--port", "0",
                                "--workdir", str(tmp_path), *options],
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env,
                               preexec_fn=limit)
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
    finally:    # SIGTERM: SIGINT is ignored where the suite runs in a background job
        process.send_signal(signal.SIGTERM)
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


@debian_only
def test_sigterm_stops_the_server_and_its_worker_at_once(tmp_path):
    """`kill` (SIGTERM) stops the explorer as Ctrl-C does: it exits 0 within seconds and its
    worker goes with it.  Fails if SIGTERM kills the server outright (exit -15, the worker left
    running) or if the server ignores it (the wait times out)."""
    serving = start_server(tmp_path, "--run-unwatched")
    url, _, process = next(serving)
    worker_pid = state(url)["worker_pid"]
    process.send_signal(signal.SIGTERM)
    assert process.wait(timeout=5) == 0
    assert wait_for(lambda: not running(worker_pid), timeout=5)
    serving.close()


def running(pid):
    """Whether the process exists and is not a zombie (one whose new parent has not reaped it)."""
    try:
        return pathlib.Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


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


@pytest.mark.parametrize("options,message", [
    (["--page-rate", "0"], "--page-rate must be 0.5-1000 messages a second"),
    (["--page-rate", "nan"], "--page-rate must be 0.5-1000 messages a second"),
    (["--heartbeat", "0"], "--heartbeat and --header-timeout must be > 0"),
    (["--port", "70000"], "--port must be 0-65535"),
])
def test_bad_options_stop_before_anything_starts(capsys, options, message):
    from meso_luciani.explorer.__main__ import main
    with pytest.raises(SystemExit) as stopped:
        main(options)
    assert stopped.value.code == 2 and message in capsys.readouterr().err


@pytest.fixture
def slow_page_server(tmp_path):
    """A server that takes 2 messages a second from a page (bursts of 4): a flood of 300 is over
    that rate however slowly a loaded machine lets the server read it, where against the
    default 40 a server starved of CPU could read them no faster than it refills."""
    yield from start_server(tmp_path, "--run-unwatched", "--page-rate", "2")


@debian_only
def test_a_flood_and_an_oversized_message_leave_the_server_serving(slow_page_server):
    """A flood over the page's rate is refused message by message, on a connection that stays
    open.  150 messages: within the hard limit's burst (HARD_RATE, 160), past which a page is
    closed as an abuser; 300 crossed it whenever the server read them in under 1.75 s, and
    the test then failed on an idle machine only."""
    url, _, _ = slow_page_server
    flood = [json.dumps({"cmd": "colour", "value": "type"})] * 150
    assert len(flood) < server_module.HARD_RATE[1]
    texts, _ = asyncio.run(talk(url, flood, read_for=1.0))
    rejected = [t for t in texts if t.get("message") == "too many messages: slow down"]
    accepted = [t for t in texts if t.get("type") == "ok"]
    assert rejected and accepted and len(accepted) < len(flood)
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
    # when it ends, the server makes its movies and says so
    wait_for(lambda: "movie.mp4" in ((state(url)["message"] or {}).get("text") or ""))
    from PIL import Image
    with Image.open(folder / "movie.gif") as gif:
        assert gif.n_frames == 3 and gif.size == (1728, 720)
    assert (folder / "movie.mp4").read_bytes()[4:8] == b"ftyp"


@debian_only
def test_a_recording_of_100_frames_at_720p_makes_a_small_gif(server, tmp_path):
    """The issue's bound: 100 frames of the granular column at 720p give a GIF under about
    2 MB (a palette of 64 made for the sequence, only changed rectangles stored; measured
    1.3 MB) and an MP4 of the same 100 frames.  Fails for Pillow's plain GIF of the same
    frames (2.4 MB); 256 dithered colours (1.8 MB) come near it."""
    url, _, _ = server
    asyncio.run(talk(url, [json.dumps({"cmd": "record", "frames": 100, "folder": "hundred"})],
                     read_for=1.0))
    folder = tmp_path / "recordings" / "hundred"
    wait_for(lambda: (folder / "movie.mp4").is_file() and "hundred: movie.gif" in
             ((state(url)["message"] or {}).get("text") or ""), timeout=60)
    from PIL import Image
    with Image.open(folder / "movie.gif") as gif:
        assert gif.n_frames == 100 and gif.size == (1728, 720)
    assert (folder / "movie.gif").stat().st_size < 2e6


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
    """A soft law has a dt_c far above the largest dt the slider allows: safe_dt stops there.
    In the periodic Kelvin-Helmholtz scene: no ground, whose contact would set the step."""
    url, _, _ = server
    asyncio.run(talk(url, [json.dumps({"cmd": "scene", "name": "kelvin-helmholtz"})],
                     read_for=0.5))
    wait_for(lambda: state(url)["status"].get("scene") == "kelvin-helmholtz")
    low_K = 2.0                    # Z = 0: dt_c = 2 sqrt(mu / K) = 1, and 0.2 dt_c > 0.1
    asyncio.run(talk(url, [json.dumps({"cmd": "set", "name": "K", "value": low_K}),
                           json.dumps({"cmd": "set", "name": "Z", "value": 0.0}),
                           json.dumps({"cmd": "safe_dt"})], read_for=1.5))
    # the layer may then blow up at that dt; its message names the dt too
    top = PARAMETERS["dt"][1]

    def capped():
        now = state(url)
        params, message = now["status"].get("params", {}), (now["message"] or {}).get("text", "")
        return (params.get("K") == low_K and params.get("dt") == top) or \
            f"(dt = {top:g}, dt_c = 1)" in message
    wait_for(capped)


@debian_only
def test_a_preset_loads_into_a_running_scene_with_its_floor_and_time_step(server):
    """Toothpaste loaded into the granular column: the law from its file, a floor of the same
    matter (presets.floor_law) and the step its 58 viscous links a grain need, which is below
    the two-body one (safe_timestep; computed here from the file, not by the worker).  Fails
    when a preset leaves the column's dt (0.002, above toothpaste's 0.0017) or its law."""
    url, _, _ = server
    paste = presets.load("toothpaste")
    K_floor, _, Z_floor, _ = presets.floor_law(paste)
    expected_dt = safe_timestep(paste["K"], paste["Z"], paste["De"], paste["Dv"],
                                ground=(K_floor, Z_floor))
    asyncio.run(talk(url, [json.dumps({"cmd": "preset", "name": "toothpaste"})], read_for=1.0))

    def loaded():
        params = state(url)["status"].get("params", {})
        return all(params.get(k) == paste[k] for k in presets.LAW) and \
            params.get("dt") == pytest.approx(expected_dt, rel=1e-9)
    wait_for(loaded)
    assert expected_dt < SCENES["granular-column"].params["dt"]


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
                    if close_code(received) is not None:
                        break       # what the caller asks for has come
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


def settle(pid):
    """Wait until the worker's CPU has stopped rising (its start-up, or the chunk it was running
    when told that no page watches).  A fixed wait is too short on a loaded machine; a worker
    that stays busy never settles, and the caller's measurement then fails."""
    cpu, deadline = cpu_seconds(pid), time.time() + 20
    while time.time() < deadline:
        time.sleep(0.5)
        now = cpu_seconds(pid)
        if now - cpu < 0.01:
            return
        cpu = now


@debian_only
def test_the_worker_waits_without_cpu_while_no_page_is_connected(idle_server):
    """With no page the worker takes no steps and next to no CPU (< 5% of a core over 2 s);
    a page that connects wakes it, and its steps advance."""
    url, _, _ = idle_server
    pid = state(url)["worker_pid"]
    settle(pid)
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


# -- round 3: availability under attack --------------------------------------------------
# Each attack is bounded in count and time and stops by itself; it targets only this
# machine's loopback server.  While it runs, a second client measures its worst latency over
# HTTP (GET /api/state) and over its websocket (a command and its "ok"), which must stay
# under LATENCY_BOUND.

LATENCY_BOUND = 0.5      # seconds
ATTACK_SECONDS = 4.0


def start_guarded_server(tmp_path, *options):
    """A server under the usual soft limit of 1024 descriptors, with short timeouts (2 s
    heartbeat and header timeout) so that the attacks' effects show within seconds."""
    yield from start_server(tmp_path, "--heartbeat", "2", "--header-timeout", "2", *options,
                            descriptors=1024)


@pytest.fixture
def guarded_server(tmp_path):
    yield from start_guarded_server(tmp_path, "--run-unwatched")


async def second_client(url, attack_done):
    """(worst HTTP latency, worst websocket latency) of a well-behaved client, every 0.1 s
    until `attack_done` is set; a request that fails or times out counts as 10 s."""
    worst_http, worst_ws = 0.0, 0.0
    timeout = aiohttp.ClientTimeout(total=10)
    async with aiohttp.ClientSession(timeout=timeout) as session:
        async with session.ws_connect(endpoint(url, "ws"), timeout=10) as ws:
            while not attack_done.is_set():
                started = time.monotonic()
                try:
                    async with session.get(endpoint(url, "api/state")) as response:
                        await response.read()
                        took = time.monotonic() - started if response.status == 200 else 10.0
                except (aiohttp.ClientError, asyncio.TimeoutError):
                    took = 10.0
                worst_http = max(worst_http, took)
                started = time.monotonic()
                await ws.send_str(json.dumps({"cmd": "colour", "value": "type"}))
                took = 10.0
                try:
                    while time.monotonic() - started < 10.0:
                        msg = await ws.receive(timeout=10.0)
                        if msg.type == aiohttp.WSMsgType.TEXT and \
                                json.loads(msg.data).get("cmd") == "colour":
                            took = time.monotonic() - started
                            break
                        if msg.type in (aiohttp.WSMsgType.CLOSED, aiohttp.WSMsgType.ERROR):
                            break
                except asyncio.TimeoutError:
                    pass
                worst_ws = max(worst_ws, took)
                await asyncio.sleep(0.1)
    return worst_http, worst_ws


def upgrade_request(url, port):
    return (f"GET /ws?token={TOKENS[url]} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n"
            "Upgrade: websocket\r\nConnection: Upgrade\r\n"
            "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
            "Sec-WebSocket-Version: 13\r\n\r\n").encode()


async def half_open_connections(url, port, report):
    """1050 connections that never finish their headers, held for the attack's time; reports
    how many the server has closed by then."""
    partial = f"GET /api/state?token={TOKENS[url]} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n"
    writers = []
    for _ in range(1050):
        try:
            reader, writer = await asyncio.wait_for(asyncio.open_connection("127.0.0.1", port), 2)
        except (OSError, asyncio.TimeoutError):
            continue
        writer.write(partial.encode())
        writers.append((reader, writer))
    await asyncio.sleep(ATTACK_SECONDS)
    closed = 0
    for reader, writer in writers:
        try:
            closed += await asyncio.wait_for(reader.read(1), 0.01) == b""
        except asyncio.TimeoutError:
            pass
        except OSError:
            closed += 1
        writer.transport.abort()
    report["opened"], report["closed_seen"] = len(writers), closed


async def flood(url, port, report, make_message, ping=False):
    """One websocket sending as fast as it can for the attack's time, reconnecting when
    closed (at most 20 times); reports the close codes the server gave.  A connection whose
    sends or close block (a loaded machine, a server that stopped reading it) is given up 10 s
    after the attack's end ("stalled"): the attacker's own wait is not the server's, and the
    second client's latencies say whether the server stalled for others."""
    codes, end = [], time.monotonic() + ATTACK_SECONDS
    sent = [0]
    async with aiohttp.ClientSession() as session:
        async def one_connection():
            async with session.ws_connect(endpoint(url, "ws"), autoping=False) as ws:
                async def read_until_closed():
                    async for _ in ws:      # frames and replies; ends at the server's close
                        pass
                reader = asyncio.ensure_future(read_until_closed())
                try:
                    while time.monotonic() < end and not reader.done():
                        if ping:
                            await ws.ping()
                        else:
                            await ws.send_str(make_message(sent[0]))
                        sent[0] += 1
                        if sent[0] % 20 == 0:
                            await asyncio.sleep(0)
                except (ConnectionResetError, RuntimeError):
                    pass                    # closed under us: the close frame tells why
                try:
                    await asyncio.wait_for(reader, 3.0)
                except asyncio.TimeoutError:
                    reader.cancel()
                codes.append(ws.close_code)

        for _ in range(20):
            if time.monotonic() >= end:
                break
            try:
                await asyncio.wait_for(one_connection(), end - time.monotonic() + 10.0)
            except asyncio.TimeoutError:
                codes.append("stalled")
            except (aiohttp.ClientError, ConnectionResetError):
                codes.append(None)
    report["codes"], report["sent"] = codes, sent[0]


async def pages_that_never_read(url, port, report):
    """Eight pages that finish the handshake, never read, and send a message every 1 s; after
    a heartbeat and more, a ninth page must get in."""
    sockets = []
    for _ in range(8):
        sock = socket.socket()
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)    # fills within a second
        sock.connect(("127.0.0.1", port))
        sock.sendall(upgrade_request(url, port))
        sockets.append(sock)
    hello = client_frame(1, json.dumps({"cmd": "colour", "value": "type"}).encode())
    for _ in range(int(ATTACK_SECONDS) + 4):
        await asyncio.sleep(1.0)
        for sock in sockets:
            try:
                sock.send(hello, socket.MSG_DONTWAIT)
            except OSError:
                pass
    async with aiohttp.ClientSession() as session:
        try:
            async with session.ws_connect(endpoint(url, "ws")) as ws:
                report["ninth_admitted"] = (await ws.receive(timeout=5)).type == \
                    aiohttp.WSMsgType.TEXT
        except aiohttp.WSServerHandshakeError as error:
            report["ninth_admitted"] = error.status
    for sock in sockets:
        sock.close()


def recording_names(count):
    return lambda n: json.dumps({"cmd": "record", "frames": 1, "folder": f"flood-{n}"})


def closed_by_the_server(report, work, after):
    return after["closed_abusers"] >= 1


ATTACKS = [
    # (name, attack, check of what the server did about it: its /api/state afterwards)
    ("half-open connections under 1024 descriptors", half_open_connections,
     lambda r, work, after: r["opened"] > 1000 and after["connections"]["open"] < 20 and
     after["connections"]["evicted"] + after["connections"]["timed_out"] >= r["opened"] - 10),
    ("a flood of rejected messages", lambda u, p, r: flood(u, p, r, lambda n: "not json"),
     closed_by_the_server),
    ("a flood of pings", lambda u, p, r: flood(u, p, r, None, ping=True), closed_by_the_server),
    ("a flood of record requests", lambda u, p, r: flood(u, p, r, recording_names(0)),
     lambda r, work, after: closed_by_the_server(r, work, after) and
     len(list((work / "recordings").iterdir())) <= server_module.MAX_RECORDINGS),
    ("eight pages that never read", pages_that_never_read,
     lambda r, work, after: r["ninth_admitted"] is True and after["dropped_pages"] >= 7),
]


@debian_only
@pytest.mark.parametrize("name,attack,check", ATTACKS, ids=[a[0] for a in ATTACKS])
def test_a_second_client_is_served_during_an_attack(guarded_server, tmp_path, name, attack,
                                                    check):
    """Round 3's availability findings: during each attack a second client's worst HTTP and
    websocket latencies stay under 0.5 s, and the attack is ended by the server's limits.
    Before: half-open connections stayed open for 100 s and more and ran the server out of
    descriptors (a page timed out); record, rejected-message and ping floods stalled every
    page for 1.3-9 s; eight pages that never read held every slot (503 for a ninth).  Fails if
    any limit is missing: the latency bound or the check on what the attack achieved."""
    url, port, _ = guarded_server
    report = {}

    async def scene():
        done = asyncio.Event()
        probe = asyncio.ensure_future(second_client(url, done))
        await asyncio.sleep(0.3)
        try:
            await asyncio.wait_for(attack(url, port, report), ATTACK_SECONDS + 30)
        finally:
            await asyncio.sleep(0.3)
            done.set()
        return await probe
    worst_http, worst_ws = asyncio.run(scene())
    assert worst_http < LATENCY_BOUND and worst_ws < LATENCY_BOUND, (worst_http, worst_ws, report)
    after = state(url)
    assert check(report, tmp_path, after), (report, after)
    assert after["worker_pid"] is not None


@debian_only
def test_a_page_dropped_by_the_heartbeat_stops_the_worker(tmp_path):
    """A page that completes the handshake and then neither reads nor answers pings: after
    the heartbeat (2 s here) it is dropped, and with no page left the worker waits without
    CPU.  Before, the polite close waited for the page to read, and the worker went on (244
    CPU ticks in 5 s)."""
    for url, port, _ in start_guarded_server(tmp_path):
        sock = socket.socket()
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
        sock.connect(("127.0.0.1", port))
        sock.sendall(upgrade_request(url, port))
        wait_for(lambda: state(url)["clients"] == 1, timeout=10)
        wait_for(lambda: state(url)["clients"] == 0, timeout=15)
        pid = state(url)["worker_pid"]
        settle(pid)
        cpu = cpu_seconds(pid)
        time.sleep(2.0)
        assert cpu_seconds(pid) - cpu < 0.1, "the worker ran on with no page"
        sock.close()


@debian_only
@pytest.mark.parametrize("size", [16 * 1024, 64 * 1024], ids=["16kB", "64kB"])
def test_fragments_in_one_write_cannot_add_up_past_the_message_limit(server, size):
    """The same fragments as above, 2 kB each, in a single write: closed with 1009 too.
    Before, they were assembled and answered 'rejected'."""
    chunk = b"x" * 2048
    count = size // len(chunk)
    frames = b"".join(client_frame(1 if k == 0 else 0, chunk, fin=k == count - 1)
                      for k in range(count))
    assert raw_websocket_close_code(server, [frames]) == 1009


@debian_only
def test_odd_requests_get_a_reason_not_a_traceback(server, tmp_path):
    """A token that is not ASCII is refused (403), not a 500 with a traceback; a regular file
    named 'recordings' and a full quota are said in words, the quota in MiB as it is set."""
    url, _, _ = server
    assert http_status(endpoint(url, "api/state", token="%C3%A9"))[0] == 403

    async def record(name):
        texts, _ = await talk(url, [json.dumps({"cmd": "record", "frames": 1, "folder": name})],
                              read_for=1.5)
        return [t for t in texts if t.get("type") in ("ok", "rejected") and
                t.get("cmd", "record") == "record"]
    (tmp_path / "recordings").write_text("not a folder")
    replies = asyncio.run(record("one"))
    assert any("is a file, not a folder" in r.get("message", "") for r in replies), replies
    (tmp_path / "recordings").unlink()
    (tmp_path / "recordings").mkdir()
    with open(tmp_path / "recordings" / "big.bin", "wb") as big:     # sparse: no real disk used
        big.truncate(201 * 2**20)
    replies = asyncio.run(record("two"))
    assert any("201 MiB of their 200 MiB quota" in r.get("message", "") for r in replies), replies
    (tmp_path / "recordings" / "big.bin").unlink()
    for n in range(server_module.MAX_RECORDINGS):
        (tmp_path / "recordings" / f"old-{n}").mkdir()
    replies = asyncio.run(record("three"))
    assert any(f"there are {server_module.MAX_RECORDINGS} recordings" in r.get("message", "")
               for r in replies), replies


@debian_only
def test_a_working_folder_with_a_space_and_a_dollar_works(tmp_path):
    """The worker names only relative files to LAMMPS, so a working folder such as 'my runs $x'
    neither breaks the log command nor aborts a recording.  Before: 'Illegal log command'
    about every 500 runs, a recording aborted the worker (exit -6), and '$' was substituted."""
    work = tmp_path / "my runs $x"
    for url, _, _ in start_server(work, "--run-unwatched"):
        texts, _ = asyncio.run(talk(url, [json.dumps({"cmd": "record", "frames": 3,
                                                      "folder": "spaced"})], read_for=1.0))
        assert any(t.get("cmd") == "record" and t.get("type") == "ok" for t in texts), texts
        wait_for(lambda: len(list((work / "recordings" / "spaced").glob("frame.*.png"))) == 3)
        before = state(url)
        assert before["restarts"] == 0 and (work / "worker-1.log").stat().st_size > 0
    from meso_luciani.explorer.worker import lammps_file_name
    for unsafe in ("a b.log", "/abs/x.log", "../x.log", "x$y.log", "x'y"):
        with pytest.raises(ValueError):
            lammps_file_name(unsafe)


def test_the_explorer_refuses_an_aiohttp_it_was_not_tested_with():
    """MaskedOnlyWebSocket overrides aiohttp 3.8's internals: on another series, or where they
    are missing, the explorer says why and does not start (an untested aiohttp could let
    unmasked frames through without a word)."""
    assert server_module.check_aiohttp() is None          # the one installed here
    assert "not a tested version" in server_module.check_aiohttp(version="3.9.5")
    assert "_message_tail" in server_module.check_aiohttp(version="3.8.6", handler_slots=())

    class NoPostStart:
        pass
    assert "_post_start" in server_module.check_aiohttp(
        version="3.8.6", handler_slots=("_message_tail", "_payload_parser"), websocket=NoPostStart)


def test_a_failed_worker_start_is_told_and_tried_again(tmp_path, monkeypatch):
    """A restart that fails (context.Pipe() out of descriptors, errno 24) is told to the pages
    and tried again after RESTART_RETRY; before, it was lost inside the restart task and no
    worker ran until the next Reset."""
    monkeypatch.setattr(server_module, "RESTART_RETRY", 0.1)
    monkeypatch.setattr(server_module, "RESTART_INTERVAL", 0.0)
    explorer = server_module.Explorer(workdir=tmp_path)
    started = []

    def start_worker(scene=None, params=None):
        if not started:
            started.append("failed")
            raise OSError(24, "Too many open files")
        started.append(scene)
    explorer.start_worker = start_worker

    async def scene():
        explorer.loop = asyncio.get_running_loop()
        explorer.request_restart("granular-column")
        await asyncio.sleep(0.05)
        told = explorer.message["text"]
        for _ in range(50):
            if len(started) == 2:
                break
            await asyncio.sleep(0.05)
        return told
    told = asyncio.run(scene())
    assert "could not be started (Too many open files); trying again" in told
    assert started == ["failed", "granular-column"]


def test_running_out_of_descriptors_is_said_once(capsys):
    """asyncio logs 'socket.accept() out of system resource' with a traceback at every try
    (about 316,000 lines, 113 MB, in two minutes of an attack); the explorer says it once."""
    import errno

    class Loop:
        others = []

        def default_exception_handler(self, context):
            self.others.append(context)
    handler, loop = server_module.QuietAboutDescriptors(), Loop()
    for _ in range(1000):
        handler(loop, {"message": "socket.accept() out of system resource",
                       "exception": OSError(errno.EMFILE, "Too many open files")})
    handler(loop, {"message": "something else", "exception": ValueError("x")})
    assert capsys.readouterr().err.count("out of file descriptors") == 1
    assert handler.count == 1000 and len(loop.others) == 1
