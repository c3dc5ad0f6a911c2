# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The explorer's web server: one page, one websocket, one simulation worker.

It binds to 127.0.0.1 only, and trusts nothing a client sends: every request must name this
server as its Host (no DNS rebinding), a browser's Origin must be this server's own page (no
other web page can drive it), and every route but the page's scripts needs the random token
of the URL it prints.  The simulation runs in a worker process (worker.py); when the worker
blows up or dies, the server tells the page why, in words, and starts the scene again, at most
once a second whoever asks, without ever waiting on the event loop.

It keeps serving others while one client misbehaves (doc/explorer.md lists the limits):
- every connection must finish its first request within HEADER_TIMEOUT and may then idle for
  KEEPALIVE_TIMEOUT; at most a bounded number of connections are open per address and in all,
  sized from the descriptors the process may open, and a new connection evicts the oldest one
  that holds no request rather than being refused;
- a page that takes no frame, or answers no ping, for a heartbeat is dropped;
- every websocket message, ping and rejected one included, is paid from a per-connection
  budget, and a connection that overdraws it is closed (1008);
- recordings are bounded in bytes and in folders, and counted off the event loop.
"""

import asyncio
import csv
import errno
import json
import multiprocessing
import os
import pathlib
import pickle
import re
import resource
import secrets
import socket
import subprocess
import sys
import time

import aiohttp
from aiohttp import WSCloseCode, WSMsgType, web
from aiohttp.http_websocket import WebSocketError

from .. import examples_dir, presets, scene_defaults
from ..movie import make_movie
from ..granular import ZONE_MEANINGS
from ..timestep import critical_timestep
from . import protocol, worker
from .scenes import SCENES

STATIC = pathlib.Path(__file__).resolve().parent / "static"
MAP_CSV = pathlib.Path(examples_dir()) / "behaviour-map" / "behaviour-map.csv"
MAP_PNG = pathlib.Path(examples_dir()) / "behaviour-map" / "behaviour-map.png"
MAP_INPUT = pathlib.Path(examples_dir()) / "behaviour-map" / "in.behaviour-map"
# the materials each zone of the map looks like, in everyday words, beside the classifier's
EVERYDAY = {"A1": "a slurry", "A2": "water, runny honey", "A3": "dry sand",
            "B1": "mousse, foam", "B2": "dough, toothpaste"}
HOST = "127.0.0.1"
MAX_CLIENTS = 8                     # websockets at once
GLOBAL_RATE = (120.0, 240)          # messages per second and burst, all clients together
PAGE_RATE = 40.0                     # messages per second one page may send (bursts of twice)
RESTART_INTERVAL = 1.0              # seconds between two worker restarts, at least
KEPT_LOGS = 5                       # worker logs kept (older ones are removed)
RECORDING_QUOTA = 200 * 1024 * 1024 # bytes under workdir/recordings, all recordings together
MAX_RECORDINGS = 100                # folders under workdir/recordings
RECORDING_FPS = 30                  # the page's frame rate: a movie plays at the page's pace
PUBLIC = re.compile(r"/static/[a-z]+\.(js|css)")   # the page's own scripts need no token
HEADER_TIMEOUT = 10.0               # seconds a new connection has to finish its first request
KEEPALIVE_TIMEOUT = 15.0            # seconds an HTTP connection may idle between requests
HEARTBEAT = 20.0                    # seconds: a page that answers no ping, or takes no frame,
                                    # for this long is dropped
RESTART_RETRY = 2.0                 # seconds before a failed worker start is tried again
# A page's socket send buffer.  Linux grows it to 4 MiB by itself, 20 s of a small scene's
# frames: a page that stopped reading would look busy only that much later.  On loopback a
# quarter of a MiB still carries far more than any scene sends.
PAGE_SEND_BUFFER = 256 * 1024
# What one websocket may send, everything counted (pings and rejected messages too): twice
# what protocol.RateLimit accepts.  Past it the connection is closed, so a flood costs the
# server a bounded amount of work whatever it sends.
HARD_RATE = (80.0, 160)
# aiohttp's internals MaskedOnlyWebSocket relies on, as in the series it was tested with.
TESTED_AIOHTTP = ("3.8.",)


def check_aiohttp(version=None, handler_slots=None, websocket=web.WebSocketResponse):
    """None if this aiohttp has what MaskedOnlyWebSocket overrides, in a tested series; else
    why not.  The explorer refuses to start on any other: a change in how bytes reach the
    parser would let unmasked frames through without a word."""
    version = aiohttp.__version__ if version is None else version
    if handler_slots is None:
        handler_slots = getattr(web.RequestHandler, "__slots__", ())
    if not version.startswith(TESTED_AIOHTTP):
        return (f"aiohttp {version} is not a tested version (the explorer's websocket guard "
                f"was tested with aiohttp {', '.join(v + 'x' for v in TESTED_AIOHTTP)})")
    missing = [name for name in ("_message_tail", "_payload_parser") if name not in handler_slots]
    if not callable(getattr(websocket, "_post_start", None)):
        missing.append("WebSocketResponse._post_start")
    if missing:
        return f"aiohttp {version} lacks {', '.join(missing)}, which the explorer overrides"
    return None


def descriptor_budget():
    """(connections per address, connections in all): half the descriptors this process may
    open, less a reserve for the worker's pipe, logs, recordings and files served.  The two are
    equal: the server listens on loopback, where every client has the same address, so the
    per-address bound is the total one (eviction, not refusal, is what keeps a page served)."""
    soft, _ = resource.getrlimit(resource.RLIMIT_NOFILE)
    soft = soft if soft != resource.RLIM_INFINITY else 4096
    total = max(16, min(512, (soft - 96) // 2))
    return total, total


class GuardedConnection(asyncio.Protocol):
    """Stands in front of aiohttp's RequestHandler for one connection, so that the
    ConnectionGuard sees it come and go; everything else passes through."""

    def __init__(self, guard, handler):
        self.guard, self.handler = guard, handler
        self.transport, self.peer = None, None
        self.opened = time.monotonic()
        self.requests = 0          # requests seen by the middleware
        self.in_request = False
        self.websocket = False
        self.closing = False       # aborted; connection_lost has not come yet

    def connection_made(self, transport):
        self.transport = transport
        peer = transport.get_extra_info("peername")
        self.peer = peer[0] if peer else None
        self.handler.connection_made(transport)
        self.guard.admit(self)

    def data_received(self, data):
        self.handler.data_received(data)

    def eof_received(self):
        return self.handler.eof_received()

    def connection_lost(self, exc):
        self.guard.forget(self)
        self.handler.connection_lost(exc)

    def pause_writing(self):
        self.handler.pause_writing()

    def resume_writing(self):
        self.handler.resume_writing()

    def evictable(self):
        return not self.websocket and not self.in_request and not self.closing

    def abort(self):
        self.closing = True
        self.transport.abort()


class ConnectionGuard:
    """Every open connection: a first request within HEADER_TIMEOUT, and bounds per address and
    in all.  At a bound the oldest connection that holds no request makes room, so a client
    that hoards half-open connections cannot lock out a real page."""

    def __init__(self, per_address, total, header_timeout=HEADER_TIMEOUT):
        self.per_address, self.total = per_address, total
        self.header_timeout = header_timeout
        self.connections = {}     # transport -> GuardedConnection
        self.evicted = 0
        self.timed_out = 0

    def admit(self, connection):
        self.connections[connection.transport] = connection
        for limit, same in ((self.per_address, lambda c: c.peer == connection.peer),
                            (self.total, lambda c: True)):
            others = [c for c in self.connections.values()
                      if c is not connection and not c.closing and same(c)]
            if len(others) < limit:
                continue
            candidates = [c for c in others if c.evictable()]
            if candidates:
                victim = min(candidates, key=lambda c: (c.requests > 0, c.opened))
                self.evicted += 1
                victim.abort()
            else:                   # every slot holds a page or a request: refuse the new one
                connection.abort()
                return

    def forget(self, connection):
        self.connections.pop(connection.transport, None)

    def find(self, transport):
        return self.connections.get(transport)

    def sweep(self, now):
        """Close the connections that have not finished a first request in time."""
        for connection in list(self.connections.values()):
            if connection.requests == 0 and not connection.closing and \
                    now - connection.opened > self.header_timeout:
                self.timed_out += 1
                connection.abort()


class MaskedFramesOnly:
    """Stands in front of aiohttp's websocket parser and closes the connection with 1002
    (protocol error) at the first unmasked client frame."""

    def __init__(self, parser):
        self._parser = parser
        self._scanner = protocol.ClientFrameScanner()
        self._refused = False

    def feed_data(self, data):
        if self._refused:
            return True, data
        if not self._scanner.feed(data):
            self._refused = True
            self._parser.queue.set_exception(WebSocketError(
                WSCloseCode.PROTOCOL_ERROR, "a client's websocket frames must be masked"))
            return True, b""
        return self._parser.feed_data(data)

    def feed_eof(self):
        self._parser.feed_eof()


class MaskedOnlyWebSocket(web.WebSocketResponse):
    """aiohttp's websocket, with its parser behind MaskedFramesOnly.  aiohttp 3.8 installs its
    parser in _post_start, feeding it at once the bytes that came with the handshake; those
    are held back here and fed through the wrapper, so that the scanner sees every frame from
    the first byte.  test_explorer.py sends unmasked frames both ways."""

    def _post_start(self, request, ws_protocol, writer):
        handler = request.protocol
        early_bytes, handler._message_tail = handler._message_tail, b""
        super()._post_start(request, ws_protocol, writer)
        handler._payload_parser = MaskedFramesOnly(handler._payload_parser)
        if early_bytes:
            handler._payload_parser.feed_data(early_bytes)


class Explorer:
    def __init__(self, scene="granular-column", particles=None, workdir=None, frame_rate=30.0,
                 time_scale=10.0, run_unwatched=False, heartbeat=HEARTBEAT,
                 header_timeout=HEADER_TIMEOUT, page_rate=PAGE_RATE):
        self.run_unwatched = run_unwatched   # keep simulating with no page (benchmarks)
        self.page_rate = page_rate
        self.heartbeat = heartbeat
        self.connections = ConnectionGuard(*descriptor_budget(), header_timeout)
        self.recording_check = None          # the recording quota being counted, if any
        self.movie_lock = asyncio.Lock()     # one recording's movies made at a time
        self.dropped_pages = 0               # pages cut off for taking no frame or no ping
        self.closed_abusers = 0              # websockets closed for overdrawing their budget
        self.scene = scene
        self.time_scale = time_scale
        self.particles = particles
        self.frame_rate = frame_rate
        self.workdir = pathlib.Path(workdir or os.path.join(os.getcwd(), "explorer-output"))
        self.workdir.mkdir(parents=True, exist_ok=True)
        self.clients = {}                  # websocket -> {"busy": bool}
        self.process = None
        self.conn = None
        self.status = {}
        self.message = None               # the last thing the user must be told
        self.restarts = 0
        self.frames_from_worker = 0
        self.frames_sent = 0
        self.client_fps = 0.0
        # what the frames are coloured by outlives a worker: a new scene keeps the page's choice
        self.colour = "type"
        self.expected_exit = False
        self.worker_count = 0
        self.log_path = None
        self.loop = None
        self.token = secrets.token_urlsafe(18)
        self.port = None
        self.budget = protocol.SharedBudget(*GLOBAL_RATE)
        self.pending_scene = None          # a restart asked for and not made yet
        self.restart_task = None
        self.last_restart = -1e9

    # -- the worker ------------------------------------------------------------------
    def request_restart(self, scene=None):
        """Restart the worker on `scene` soon: requests coalesce (the last scene wins), and
        restarts are at least RESTART_INTERVAL apart, however many clients ask how often."""
        self.pending_scene = scene or self.pending_scene or self.scene
        if self.restart_task is None or self.restart_task.done():
            self.restart_task = asyncio.ensure_future(self._restart_when_due())

    async def _restart_when_due(self):
        wait = self.last_restart + RESTART_INTERVAL - time.monotonic()
        if wait > 0:
            await asyncio.sleep(wait)
        scene, self.pending_scene = self.pending_scene, None
        self.last_restart = time.monotonic()
        old = self.detach_worker()
        if old is not None:   # waited for in a thread: the event loop never blocks on it
            await self.loop.run_in_executor(None, end_process, old)
        try:
            self.start_worker(scene)
        except OSError as error:
            # out of descriptors or processes, say: the pages are told, and it is tried again
            self.detach_worker()
            self.tell(f"The simulation could not be started ({error.strerror or error}); "
                      f"trying again in {RESTART_RETRY:g} s.")
            self.pending_scene = self.pending_scene or scene
            self.restart_task = asyncio.ensure_future(self._retry_restart())

    async def _retry_restart(self):
        await asyncio.sleep(RESTART_RETRY)
        self.restart_task = None
        self.request_restart()

    def start_worker(self, scene=None, params=None):
        end_process(self.detach_worker())
        self.scene = scene or self.scene
        self.worker_count += 1
        self.log_path = self.workdir / f"worker-{self.worker_count}.log"
        remove_stale_log(self.workdir, self.worker_count)
        context = multiprocessing.get_context("spawn")
        parent, child = context.Pipe()
        try:
            self.process = context.Process(target=worker.main, daemon=True,
                                           args=(child, self.scene, params, str(self.log_path),
                                                 self.particles, self.frame_rate,
                                                 self.time_scale))
            self.process.start()
        except OSError:
            parent.close()
            self.process = None
            raise
        finally:
            child.close()
        self.conn = parent
        self.tell_worker_if_watched()
        self.send({"cmd": "colour", "value": self.colour})
        self.expected_exit = False
        self.status = {"scene": self.scene}
        self.loop.add_reader(parent.fileno(), self.on_worker_data)

    def detach_worker(self):
        """Tell the worker to stop and forget it; returns its process, for end_process()."""
        if self.conn is not None:
            self.loop.remove_reader(self.conn.fileno())
            try:
                self.conn.send({"cmd": "stop"})
            except (OSError, EOFError, BrokenPipeError):
                pass
            self.conn.close()
            self.conn = None
        process, self.process = self.process, None
        return process

    def stop_worker(self):
        end_process(self.detach_worker())

    def on_worker_data(self):
        try:
            data = self.conn.recv_bytes()
        except (EOFError, OSError):
            self.worker_ended()
            return
        if data[:4] == worker.FRAME_MAGIC:
            self.frames_from_worker += 1
            self.broadcast_frame(data)
            return
        kind, payload = pickle.loads(data)
        if kind == "status":
            self.status.update(payload)
            self.broadcast({"type": "status", **payload, "message": self.message,
                            "restarts": self.restarts})
            if payload.get("recorded"):
                self.loop.create_task(self.make_movies(payload["recorded"]))
        elif kind == "blowup":
            self.expected_exit = True
            self.tell(payload["message"])

    def worker_ended(self):
        self.loop.remove_reader(self.conn.fileno())
        self.conn.close()
        self.conn = None
        if self.process is not None:
            self.process.join(timeout=2.0)
            code = self.process.exitcode
            self.process = None
        else:
            code = None
        if not self.expected_exit:
            error = last_error(self.log_path)
            self.tell(f"The simulation stopped ({'LAMMPS: ' + error if error else f'exit code {code}'})."
                      "  The scene restarts with its own parameters.")
        self.restarts += 1
        self.request_restart(self.scene)

    def tell(self, text):
        self.message = {"text": text, "time": time.time()}
        self.broadcast({"type": "message", "text": text})

    def send(self, command):
        if self.conn is not None:
            try:
                self.conn.send(command)
            except (OSError, BrokenPipeError):
                pass

    # -- clients ---------------------------------------------------------------------
    def broadcast(self, payload):
        text = json.dumps(payload, default=float)
        for ws in list(self.clients):
            asyncio.ensure_future(self.send_text(ws, text))

    async def send_text(self, ws, text):
        try:
            await ws.send_str(text)
        except (ConnectionResetError, RuntimeError):
            self.drop_page(ws)

    def broadcast_frame(self, data):
        for ws, state in list(self.clients.items()):
            if state["busy"]:
                continue                   # a slow page skips frames instead of piling them up
            state["busy"] = True
            state["busy_since"] = time.monotonic()
            asyncio.ensure_future(self.send_frame(ws, state, data))

    def drop_page(self, ws):
        """Cut a page off at once: aborted, not closed, since a close waits for the bytes it
        never reads to drain; and the worker is told, so that with no page left it waits.
        Every way a page goes ends here or in handle_ws's own exit."""
        state = self.clients.pop(ws, None)
        if state is not None:
            self.dropped_pages += 1
            state["transport"].abort()
            self.tell_worker_if_watched()

    async def janitor(self):
        """Once a second: connections that never finished a request, and pages that closed
        without their connection ending (aiohttp's heartbeat closes politely, which waits on
        a page that does not read) or that have not taken a frame for a heartbeat."""
        while True:
            await asyncio.sleep(min(1.0, self.heartbeat / 4))
            now = time.monotonic()
            self.connections.sweep(now)
            for ws, state in list(self.clients.items()):
                stuck = state["busy"] and now - state["busy_since"] > self.heartbeat
                if ws.closed or stuck:
                    self.drop_page(ws)

    async def send_frame(self, ws, state, data):
        try:
            await ws.send_bytes(data)
            self.frames_sent += 1
        except (ConnectionResetError, RuntimeError):
            # closed under us (by the heartbeat, say) while the handler still waits on it
            self.drop_page(ws)
        finally:
            state["busy"] = False

    async def handle_ws(self, request):
        if len(self.clients) >= MAX_CLIENTS:
            raise web.HTTPServiceUnavailable(text=f"at most {MAX_CLIENTS} pages at once")
        ws = MaskedOnlyWebSocket(max_msg_size=protocol.MAX_MESSAGE_BYTES,
                                 heartbeat=self.heartbeat, autoping=False)
        await ws.prepare(request)
        sock = request.transport.get_extra_info("socket")
        if sock is not None:
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_SNDBUF, PAGE_SEND_BUFFER)
        connection = self.connections.find(request.transport)
        if connection is not None:
            connection.websocket = True
        self.clients[ws] = {"busy": False, "busy_since": 0.0, "transport": request.transport}
        self.tell_worker_if_watched()
        limit = protocol.RateLimit(self.page_rate, max(1, int(2 * self.page_rate)))
        hard = protocol.RateLimit(*HARD_RATE)
        await ws.send_str(json.dumps({"type": "hello", "scenes": scene_list(),
                                      "presets": preset_list(),
                                      "parameters": protocol.PARAMETERS,
                                      "scene": self.scene, "message": self.message}))
        try:
            async for msg in ws:
                if msg.type in (WSMsgType.TEXT, WSMsgType.BINARY, WSMsgType.PING) and \
                        not hard.allow():
                    self.closed_abusers += 1
                    await ws.close(code=WSCloseCode.POLICY_VIOLATION,
                                   message=b"too many messages")
                    break
                if msg.type == WSMsgType.PING:
                    await ws.pong(msg.data)
                elif msg.type == WSMsgType.TEXT:
                    if len(msg.data.encode("utf-8", "surrogatepass")) > protocol.MAX_MESSAGE_BYTES:
                        # fragments that add up past the limit, however they arrived
                        await ws.close(code=WSCloseCode.MESSAGE_TOO_BIG,
                                       message=b"a message is at most 4096 bytes")
                        break
                    reply = await self.handle_text(msg.data, limit, who=id(ws))
                    if reply:
                        await ws.send_str(json.dumps(reply))
                elif msg.type == WSMsgType.BINARY:
                    await ws.send_str(json.dumps({"type": "rejected",
                                                  "message": "binary messages are not accepted"}))
                elif msg.type == WSMsgType.ERROR:
                    break
        finally:
            self.clients.pop(ws, None)
            self.tell_worker_if_watched()
        return ws

    def tell_worker_if_watched(self):
        """The worker runs only while a page is connected (or always, with run_unwatched)."""
        self.send({"cmd": "watched", "value": self.run_unwatched or bool(self.clients)})

    async def handle_text(self, text, limit, who=None):
        """The reply to one text message: every malformed one gets "rejected" and why, but a
        page over its rate is told once per burst, not once per message.  Only a valid
        command is paid from the budget all pages share."""
        if not limit.allow():
            if limit.told:
                return None
            limit.told = True
            return {"type": "rejected", "message": "too many messages: slow down"}
        limit.told = False
        if len(text) > protocol.MAX_MESSAGE_BYTES:    # fragments add up past the frame limit
            return {"type": "rejected", "message": f"a message is at most "
                                                   f"{protocol.MAX_MESSAGE_BYTES} bytes"}
        try:
            command = protocol.check(json.loads(text))
        except json.JSONDecodeError:
            return {"type": "rejected", "message": "a message must be JSON"}
        except RecursionError:
            return {"type": "rejected", "message": "a message must not be nested so deeply"}
        except protocol.Rejected as error:
            return {"type": "rejected", "message": str(error)}
        if not self.budget.allow(who, len(self.clients)):
            return {"type": "rejected", "message": "the server is busy: too many messages from "
                                                   "all pages together"}
        kind = command["cmd"]
        if kind == "scene":
            self.message = None
            self.request_restart(command["name"])
            return {"type": "ok", "cmd": "scene", "scene": command["name"]}
        if kind == "reset":
            self.message = None
            self.request_restart(self.scene)
            return {"type": "ok", "cmd": "reset"}
        if kind == "report":
            self.client_fps = command["fps"]
            return None
        if kind == "record":
            return await self.start_recording(command)
        if kind == "colour":
            self.colour = command["value"]
        self.send(command)
        return {"type": "ok", "cmd": kind}

    async def start_recording(self, command):
        """A new folder under workdir/recordings, never an existing one or a link, and a quota
        on the bytes and the folders all recordings there may take, counted in a thread (a
        walk of many folders would stall every page on the event loop); one count at a time."""
        recordings = self.workdir / "recordings"
        name = command["folder"]
        if recordings.is_symlink():
            return {"type": "rejected", "message": "recordings/ is a symbolic link: refused"}
        if recordings.exists() and not recordings.is_dir():
            return {"type": "rejected", "message": "recordings in the working folder is a file, "
                                                   "not a folder: move it away to record"}
        if self.recording_check is not None:
            return {"type": "rejected", "message": "another recording is being set up: try "
                                                   "again in a moment"}
        self.recording_check = self.loop.run_in_executor(None, recordings_usage, recordings)
        try:
            used, folders = await self.recording_check
        finally:
            self.recording_check = None
        if used >= RECORDING_QUOTA:
            return {"type": "rejected", "message": f"the recordings take {used / 2**20:.0f} MiB "
                                                   f"of their {RECORDING_QUOTA / 2**20:.0f} MiB "
                                                   f"quota: remove some first"}
        if folders >= MAX_RECORDINGS:
            return {"type": "rejected", "message": f"there are {folders} recordings, the most "
                                                   f"the explorer keeps: remove some first"}
        folder = recordings / name
        try:
            recordings.mkdir(exist_ok=True)
            folder.mkdir()           # fails on anything already there, a link included
        except FileExistsError:
            return {"type": "rejected", "message": f"recordings/{name} exists: choose another "
                                                   f"name"}
        except OSError as error:
            return {"type": "rejected", "message": f"recordings/{name} cannot be made: "
                                                   f"{error.strerror}"}
        # a name relative to the working folder, where the worker runs (worker.lammps_file_name)
        self.send(dict(command, folder=f"recordings/{name}", quota=RECORDING_QUOTA - used))
        return {"type": "ok", "cmd": "record",
                "message": f"recording {command['frames']} frames as PNG files in "
                           f"recordings/{name}; a GIF and an MP4 follow when they are done"}

    async def make_movies(self, folder):
        """movie.gif and movie.mp4 of a finished recording, by ffmpeg in a thread (the pages
        go on being served meanwhile), one recording at a time; the pages are told."""
        path = self.workdir / folder
        if not re.fullmatch(r"recordings/[A-Za-z0-9_-]{1,40}", folder) or path.is_symlink() \
                or not path.is_dir():
            return
        async with self.movie_lock:
            made = []
            for name in ("movie.gif", "movie.mp4"):
                try:
                    await self.loop.run_in_executor(None, make_movie, str(path / "frame.*.png"),
                                                    str(path / name), RECORDING_FPS)
                except (OSError, RuntimeError, ValueError,
                        subprocess.SubprocessError) as error:
                    self.tell(f"recordings/{path.name}/{name} was not made: {error}")
                    return
                made.append(f"{name} ({(path / name).stat().st_size / 1e6:.2f} MB)")
            self.tell(f"{folder}: {' and '.join(made)} written")

    # -- HTTP ------------------------------------------------------------------------
    @web.middleware
    async def guard(self, request, handler):
        """Host names this server; a browser's Origin is this server's page; a token for all
        but the page's scripts.  Anything else gets 403 and the reason."""
        allowed = {f"{HOST}:{self.port}", f"localhost:{self.port}"}
        if request.host not in allowed:
            raise web.HTTPForbidden(text=f"Host {request.host!r} is not this explorer")
        origin = request.headers.get("Origin")
        if origin is not None and origin not in {f"http://{h}" for h in allowed}:
            raise web.HTTPForbidden(text=f"Origin {origin!r} is not this explorer's page")
        # compared as bytes: compare_digest refuses a str with characters outside ASCII
        given = request.query.get("token", "").encode("utf-8", "surrogateescape")
        if not PUBLIC.fullmatch(request.path) and \
                not secrets.compare_digest(given, self.token.encode("ascii")):
            raise web.HTTPForbidden(text="open the URL the explorer printed: it holds the "
                                         "access token")
        connection = self.connections.find(request.transport)
        if connection is None:
            return await handler(request)
        connection.requests += 1
        connection.in_request = True
        try:
            return await handler(request)
        finally:
            connection.in_request = False

    async def index(self, request):
        return web.FileResponse(STATIC / "index.html")

    async def static(self, request):
        name = request.match_info["name"]
        if not re.fullmatch(r"[a-z]+\.(js|css)", name) or not (STATIC / name).is_file():
            raise web.HTTPNotFound()
        return web.FileResponse(STATIC / name)

    async def state(self, request):
        return web.json_response({
            "scene": self.scene, "status": self.status, "message": self.message,
            "restarts": self.restarts, "worker_pid": self.process.pid if self.process else None,
            "frames_from_worker": self.frames_from_worker, "frames_sent": self.frames_sent,
            "client_fps": self.client_fps, "clients": len(self.clients),
            "connections": {"open": len(self.connections.connections),
                            "evicted": self.connections.evicted,
                            "timed_out": self.connections.timed_out,
                            "limit": self.connections.total},
            "dropped_pages": self.dropped_pages, "closed_abusers": self.closed_abusers,
            "host": HOST}, dumps=lambda o: json.dumps(o, default=float))

    async def scenes(self, request):
        return web.json_response(scene_list())

    async def behaviour_map(self, request):
        return web.json_response(read_map())

    async def map_png(self, request):
        if not MAP_PNG.is_file():
            raise web.HTTPNotFound()
        return web.FileResponse(MAP_PNG)

    def app(self):
        application = web.Application(middlewares=[self.guard])
        application.router.add_get("/", self.index)
        application.router.add_get("/static/{name}", self.static)
        application.router.add_get("/ws", self.handle_ws)
        application.router.add_get("/api/state", self.state)
        application.router.add_get("/api/scenes", self.scenes)
        application.router.add_get("/api/map", self.behaviour_map)
        application.router.add_get("/map.png", self.map_png)
        application.on_shutdown.append(self.on_shutdown)
        return application

    async def on_shutdown(self, application):
        for ws in list(self.clients):
            await ws.close()
        self.stop_worker()


def end_process(process):
    """Wait a little for a worker told to stop, then kill it (blocking: run it in a thread)."""
    if process is None:
        return
    process.join(timeout=2.0)
    if process.is_alive():
        process.kill()
        process.join(timeout=2.0)


def remove_stale_log(workdir, count):
    """Before worker number `count` starts: remove the log of worker count - KEPT_LOGS."""
    stale = pathlib.Path(workdir) / f"worker-{count - KEPT_LOGS}.log"
    if stale.is_file() and not stale.is_symlink():
        stale.unlink()


def recordings_usage(folder):
    """(bytes of the regular files under `folder`, folders directly in it); blocking: run it in
    a thread."""
    total, folders = 0, 0
    if not pathlib.Path(folder).is_dir():
        return 0, 0
    for path in pathlib.Path(folder).rglob("*"):
        if path.is_symlink():
            continue
        if path.is_file():
            total += path.stat().st_size
        elif path.is_dir() and path.parent == pathlib.Path(folder):
            folders += 1
    return total, folders


class QuietAboutDescriptors:
    """The event loop's exception handler: 'socket.accept() out of system resource' (no
    descriptor left) is said once, with what to do, and counted after that; asyncio would log
    it with a traceback at every try."""

    def __init__(self):
        self.count = 0

    def __call__(self, loop, context):
        exception = context.get("exception")
        if isinstance(exception, OSError) and exception.errno in (errno.EMFILE, errno.ENFILE):
            self.count += 1
            if self.count == 1:
                print("meso_luciani explorer: out of file descriptors; new connections wait "
                      "until some close (raise the limit with ulimit -n).  Said once.",
                      file=sys.stderr, flush=True)
            return
        loop.default_exception_handler(context)


def scene_list():
    return [{"name": s.name, "title": s.title, "example": s.example, "params": s.params,
             "ground": not s.periodic_y} for s in SCENES.values()]


def preset_list():
    """The named materials, each with its file's words for what it does."""
    return [{"name": name, "what": presets.load(name)["what"]} for name in presets.NAMES]


def read_map(path=MAP_CSV, script=MAP_INPUT):
    """The behaviour map's cells (K and Rs of each, and its zone), what its zones mean (the
    classifier's words, then everyday ones), and the parameters every cell was measured with,
    read from the map's own input: a click on a cell sets them all."""
    zones = {zone: f"{meaning} (like {EVERYDAY[zone]})" if zone in EVERYDAY else meaning
             for zone, meaning in ZONE_MEANINGS.items()}
    defaults = scene_defaults(script)
    number = {name: float(defaults[name]) for name in
              ("K_first", "K_last", "Z_first", "Z_last", "De", "ambient", "gravity", "dt_fraction")}
    # every lane ran at one time step: dt_fraction of the stiffest, most damped lane's critical
    # step (examples/lanes/in.lanes), far below the soft lanes' own
    dt = number["dt_fraction"] * critical_timestep(max(number["K_first"], number["K_last"]),
                                                   max(number["Z_first"], number["Z_last"]), 0.5)
    measured_with = {"Z": number["Z_first"], "De": number["De"], "ambient": number["ambient"],
                     "gravity": number["gravity"], "dt": float(dt)}
    if not pathlib.Path(path).is_file():
        return {"cells": [], "zones": zones, "measured_with": measured_with}
    with open(path) as handle:
        cells = [{"K": float(row["K"]), "Rs": float(row["Rs"]), "zone": row["zone"]}
                 for row in csv.DictReader(handle)]
    return {"cells": cells, "zones": zones, "measured_with": measured_with}


def last_error(log_path):
    """The last ERROR line of a LAMMPS log, or None."""
    try:
        lines = pathlib.Path(log_path).read_text(errors="replace").splitlines()
    except OSError:
        return None
    errors = [line for line in lines if line.startswith("ERROR")]
    return errors[-1] if errors else None


async def serve(port=0, scene="granular-column", particles=None, workdir=None, ready=None,
                time_scale=10.0, run_unwatched=False, heartbeat=HEARTBEAT,
                header_timeout=HEADER_TIMEOUT, page_rate=PAGE_RATE):
    """Run the explorer until cancelled; `ready(url)` is called once it listens."""
    unusable = check_aiohttp()
    if unusable:
        raise SystemExit(f"meso_luciani explorer: {unusable}; refusing to start")
    explorer = Explorer(scene, particles, workdir, time_scale=time_scale,
                        run_unwatched=run_unwatched, heartbeat=heartbeat,
                        header_timeout=header_timeout, page_rate=page_rate)
    explorer.loop = asyncio.get_running_loop()
    explorer.loop.set_exception_handler(QuietAboutDescriptors())
    runner = web.AppRunner(explorer.app(), keepalive_timeout=KEEPALIVE_TIMEOUT)
    await runner.setup()
    # aiohttp's TCPSite would hand aiohttp's handler the connections directly; each goes through
    # the guard first (ConnectionGuard).
    listener = await explorer.loop.create_server(
        lambda: GuardedConnection(explorer.connections, runner.server()), HOST, port)
    bound = listener.sockets[0].getsockname()
    explorer.port = bound[1]
    url = f"http://{bound[0]}:{bound[1]}/?token={explorer.token}"
    explorer.start_worker(scene)
    janitor = asyncio.ensure_future(explorer.janitor())
    if ready:
        ready(url)
    try:
        while True:
            await asyncio.sleep(3600)
    finally:
        janitor.cancel()
        listener.close()
        await runner.cleanup()
