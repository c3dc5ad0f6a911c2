# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The explorer's web server: one page, one websocket, one simulation worker.

It binds to 127.0.0.1 only.  The simulation runs in a worker process (worker.py); when the
worker blows up or dies, the server tells the page why, in words, and starts the scene again.
"""

import asyncio
import csv
import json
import multiprocessing
import os
import pathlib
import pickle
import re
import time

from aiohttp import WSMsgType, web

from . import protocol, worker
from .scenes import SCENES

STATIC = pathlib.Path(__file__).resolve().parent / "static"
ROOT = pathlib.Path(__file__).resolve().parents[3]
MAP_CSV = ROOT / "examples" / "behaviour-map" / "behaviour-map.csv"
MAP_PNG = ROOT / "examples" / "behaviour-map" / "behaviour-map.png"
HOST = "127.0.0.1"


class Explorer:
    def __init__(self, scene="granular-column", particles=None, workdir=None, frame_rate=30.0,
                 time_scale=10.0):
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
        self.expected_exit = False
        self.worker_count = 0
        self.log_path = None
        self.loop = None

    # -- the worker ------------------------------------------------------------------
    def start_worker(self, scene=None, params=None):
        self.stop_worker()
        self.scene = scene or self.scene
        self.worker_count += 1
        self.log_path = self.workdir / f"worker-{self.worker_count}.log"
        context = multiprocessing.get_context("spawn")
        parent, child = context.Pipe()
        self.process = context.Process(target=worker.main, daemon=True,
                                       args=(child, self.scene, params, str(self.log_path),
                                             self.particles, self.frame_rate,
                                             self.time_scale))
        self.process.start()
        child.close()
        self.conn = parent
        self.expected_exit = False
        self.status = {"scene": self.scene}
        self.loop.add_reader(parent.fileno(), self.on_worker_data)

    def stop_worker(self):
        if self.conn is not None:
            self.loop.remove_reader(self.conn.fileno())
            try:
                self.conn.send({"cmd": "stop"})
            except (OSError, EOFError, BrokenPipeError):
                pass
            self.conn.close()
            self.conn = None
        if self.process is not None:
            self.process.join(timeout=2.0)
            if self.process.is_alive():
                self.process.kill()
                self.process.join(timeout=2.0)
            self.process = None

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
        self.start_worker(self.scene)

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
            self.clients.pop(ws, None)

    def broadcast_frame(self, data):
        for ws, state in list(self.clients.items()):
            if state["busy"]:
                continue                   # a slow page skips frames instead of piling them up
            state["busy"] = True
            asyncio.ensure_future(self.send_frame(ws, state, data))

    async def send_frame(self, ws, state, data):
        try:
            await ws.send_bytes(data)
            self.frames_sent += 1
        except (ConnectionResetError, RuntimeError):
            self.clients.pop(ws, None)
        finally:
            state["busy"] = False

    async def handle_ws(self, request):
        ws = web.WebSocketResponse(max_msg_size=protocol.MAX_MESSAGE_BYTES, heartbeat=20)
        await ws.prepare(request)
        self.clients[ws] = {"busy": False}
        limit = protocol.RateLimit()
        await ws.send_str(json.dumps({"type": "hello", "scenes": scene_list(),
                                      "parameters": protocol.PARAMETERS,
                                      "scene": self.scene, "message": self.message}))
        try:
            async for msg in ws:
                if msg.type == WSMsgType.TEXT:
                    reply = self.handle_text(msg.data, limit)
                    if reply:
                        await ws.send_str(json.dumps(reply))
                elif msg.type == WSMsgType.BINARY:
                    await ws.send_str(json.dumps({"type": "rejected",
                                                  "message": "binary messages are not accepted"}))
                elif msg.type == WSMsgType.ERROR:
                    break
        finally:
            self.clients.pop(ws, None)
        return ws

    def handle_text(self, text, limit):
        if not limit.allow():
            return {"type": "rejected", "message": "too many messages: slow down"}
        try:
            command = protocol.check(json.loads(text))
        except json.JSONDecodeError:
            return {"type": "rejected", "message": "a message must be JSON"}
        except protocol.Rejected as error:
            return {"type": "rejected", "message": str(error)}
        kind = command["cmd"]
        if kind == "scene":
            self.message = None
            self.start_worker(command["name"])
            return {"type": "ok", "cmd": "scene", "scene": command["name"]}
        if kind == "reset":
            self.message = None
            self.start_worker(self.scene)
            return {"type": "ok", "cmd": "reset"}
        if kind == "report":
            self.client_fps = command["fps"]
            return None
        if kind == "record":
            folder = self.workdir / "recordings" / command["folder"]
            command = dict(command, folder=str(folder))
            self.send(command)
            return {"type": "ok", "cmd": "record",
                    "message": f"recording {command['frames']} frames as PNG files in {folder}"}
        self.send(command)
        return {"type": "ok", "cmd": kind}

    # -- HTTP ------------------------------------------------------------------------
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
        application = web.Application()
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


def scene_list():
    return [{"name": s.name, "title": s.title, "example": s.example, "params": s.params}
            for s in SCENES.values()]


def read_map(path=MAP_CSV):
    """The behaviour map's cells: K and Rs of each, and its zone."""
    if not pathlib.Path(path).is_file():
        return {"cells": []}
    with open(path) as handle:
        cells = [{"K": float(row["K"]), "Rs": float(row["Rs"]), "zone": row["zone"]}
                 for row in csv.DictReader(handle)]
    return {"cells": cells}


def last_error(log_path):
    """The last ERROR line of a LAMMPS log, or None."""
    try:
        lines = pathlib.Path(log_path).read_text(errors="replace").splitlines()
    except OSError:
        return None
    errors = [line for line in lines if line.startswith("ERROR")]
    return errors[-1] if errors else None


async def serve(port=0, scene="granular-column", particles=None, workdir=None, ready=None,
                time_scale=10.0):
    """Run the explorer until cancelled; `ready(url)` is called once it listens."""
    explorer = Explorer(scene, particles, workdir, time_scale=time_scale)
    explorer.loop = asyncio.get_running_loop()
    runner = web.AppRunner(explorer.app())
    await runner.setup()
    site = web.TCPSite(runner, HOST, port)
    await site.start()
    bound = runner.addresses[0]
    url = f"http://{bound[0]}:{bound[1]}/"
    explorer.start_worker(scene)
    if ready:
        ready(url)
    try:
        while True:
            await asyncio.sleep(3600)
    finally:
        await runner.cleanup()
