# SPDX-License-Identifier: GPL-2.0-only
# MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
"""The simulation process of the explorer.

Debian's LAMMPS ends the whole process on any error, so LAMMPS lives here, in a process of its
own, and talks to the server through a multiprocessing Pipe:
  server -> worker: dicts, already validated (see protocol.py);
  worker -> server: ("frame", bytes) and ("status", dict) messages, and a last
                    ("blowup", dict) before it exits when the simulation blew up.
If LAMMPS itself stops the process, the pipe closes; the server reads the ERROR line from the
worker's log file.
"""

import math
import os
import re
import struct
import time

import numpy as np

from .. import presets
from ..timestep import safe_timestep
from . import picture
from .scenes import (PARAMETERS, SCENES, ambient_fix, gravity_fix, ground_fix, make_scenes,
                     pair_coeff)

FRAME_MAGIC = b"MESO"
# a frame: magic, count N, then N float32 x, N float32 y, N float32 colour values,
# then Lx, Ly as float32
COLOURS = ("type", "speed", "contacts")


def critical_timestep(K, Z, mu):
    """Two-body velocity-Verlet limit (meso_luciani.timestep.critical_timestep)."""
    from ..timestep import critical_timestep as limit
    if K <= 0 and Z <= 0:
        return math.inf
    return float(limit(K, Z, mu))


def pack_frame(x, y, colour, box):
    n = len(x)
    return b"".join([FRAME_MAGIC, struct.pack("<I", n), np.asarray(x, "<f4").tobytes(),
                     np.asarray(y, "<f4").tobytes(), np.asarray(colour, "<f4").tobytes(),
                     struct.pack("<ff", *box)])


def unpack_frame(data):
    """(x, y, colour, (Lx, Ly)) of a packed frame (for tests and tools)."""
    if data[:4] != FRAME_MAGIC:
        raise ValueError("not an explorer frame")
    n = struct.unpack("<I", data[4:8])[0]
    body = np.frombuffer(data[8:8 + 12 * n], "<f4")
    box = struct.unpack("<ff", data[8 + 12 * n:16 + 12 * n])
    return body[:n], body[n:2 * n], body[2 * n:], box


class Simulation:
    def __init__(self, scene_name, params, log_path, particles=None):
        from lammps import lammps
        import meso_luciani
        scenes = make_scenes(particles) if particles else SCENES
        self.scene = scenes[scene_name]
        self.params = dict(self.scene.params, **(params or {}))
        # (K, De, Z, Dv) of the ground, None without one; a preset lays its own floor
        self.ground = None if self.scene.periodic_y else self.scene.ground_law(self.params)
        self.log_path = str(log_path)
        self.runs = 0
        self.lmp = lammps(cmdargs=["-log", self.log_path, "-screen", "none", "-nocite"])
        meso_luciani.load(self.lmp)
        self.lmp.commands_string(self.scene.setup(self.params))
        self.natoms = self.lmp.get_natoms()
        self.peak_atoms = self.natoms
        self.dirty = False
        self.colour = "type"
        self.steps = 0

    # -- the sliders -------------------------------------------------------------------
    def set(self, name, value):
        self.params[name] = value
        if name in ("K", "Z", "De", "Dv"):
            self.lmp.command(pair_coeff(self.params))
            self.dirty = True          # thresholds change the cutoff: the next run re-inits
        elif name == "gravity":
            self.lmp.command(gravity_fix(value))
        elif name == "ambient":
            self.lmp.command(ambient_fix(value))
        elif name == "dt":
            self.lmp.command(f"timestep {value!r}")

    def load_preset(self, law):
        """A named material's law and ambient damping (protocol.check read them from its
        file), the preset floor under it where the scene has a ground, and the time step
        they take together (within what "set" allows)."""
        for name, value in law.items():
            self.set(name, value)
        if self.ground:
            self.ground = presets.floor_law(self.params)
            self.lmp.command(ground_fix(*self.ground))
        low, high = PARAMETERS["dt"]
        self.set("dt", min(high, max(low, self.advice()["suggested"])))
        self.dirty = True

    def advice(self):
        """The two-body critical step for the current K and Z (unit masses: mu = 1/2), and the
        step advised: a fifth of it, or of a grain's on the ground, or half of what its viscous
        links allow together (meso_luciani.timestep.safe_timestep), whichever is smallest."""
        dt_c = critical_timestep(self.params["K"], self.params["Z"], 0.5)
        p = self.params
        ground = (self.ground[0], self.ground[2]) if self.ground else None
        suggested = safe_timestep(p["K"], p["Z"], p["De"], p["Dv"], ground=ground)
        return {"dt_c": dt_c, "dt": p["dt"], "fraction": p["dt"] / dt_c
                if math.isfinite(dt_c) else 0.0, "suggested": suggested}

    # -- stepping ------------------------------------------------------------------------
    def run(self, steps):
        pre = "yes" if self.dirty else "no"
        self.runs += 1
        if self.runs % 500 == 0:
            # every run writes a few log lines; reopening the log truncates it, and an ERROR
            # line, which the server reads when LAMMPS stops the worker, is always the newest
            self.lmp.command(f"log {self.log_path}")
        self.lmp.command(f"run {int(steps)} pre {pre} post no")
        self.dirty = False
        self.steps += steps

    def positions(self):
        n = self.lmp.get_natoms()
        x = self.lmp.numpy.extract_atom("x", nelem=n, dim=3)
        return n, x

    def frame(self):
        n, x = self.positions()
        if self.colour == "speed":
            v = self.lmp.numpy.extract_atom("v", nelem=n, dim=3)
            colour = np.hypot(v[:, 0], v[:, 1])
        elif self.colour == "contacts":
            colour = np.array(self.lmp.numpy.extract_compute("links", 1, 2))[:n, 0]
        else:
            colour = self.lmp.numpy.extract_atom("type", nelem=n).astype(float)
        box = (float(self.scene.box[0]), float(self.scene.box[1]))
        return pack_frame(x[:, 0], x[:, 1], colour, box), x, colour

    def picture(self, x, colour):
        """The frame as the page draws it, at 720 rows (picture.draw)."""
        return picture.draw(x[:, 0], x[:, 1], colour, self.colour, self.scene.box,
                            self.params["De"], bool(self.ground))

    def health(self, x):
        """None, or what went wrong in words."""
        n = len(x)
        if n < self.peak_atoms:
            return f"{self.peak_atoms - n} particles were lost (they left the box at once)"
        if not np.all(np.isfinite(x[:, :2])):
            return "positions became NaN"
        self.peak_atoms = max(self.peak_atoms, n)
        return None

    def heap(self, x):
        from ..granular import heap_shape
        if len(x) < 3:
            return None
        return heap_shape(x[:, 0], x[:, 1])


def blowup_message(problem, params, advice):
    if advice["fraction"] > 0.5:
        cause = (f"The time step is too large for K = {params['K']:g}, Z = {params['Z']:g}: "
                 f"dt = {params['dt']:g}, but the stability limit is dt_c = "
                 f"{advice['dt_c']:.3g} (a safe dt is about {advice['suggested']:.3g}).")
    else:
        cause = (f"The time step is well inside the two-body limit (dt = {params['dt']:g}, "
                 f"dt_c = {advice['dt_c']:.3g}), so something else pushed too hard: a strong "
                 f"gravity or ambient force, or particles packed so densely that many contacts "
                 f"add up; try weaker forcing or a smaller dt.")
    return f"The simulation blew up: {problem}.  {cause}  The scene restarts with its own parameters."


# The only file names the worker puts into LAMMPS commands: relative to the working folder, in
# letters, digits, '.', '-' and '_'.  LAMMPS splits its commands at white space and substitutes
# '$' variables, so an absolute path with a space or a '$' in it ("Illegal log command", a
# recording that aborts the worker) is never written into one.
SAFE_RELATIVE = re.compile(r"[A-Za-z0-9_.-]+(/[A-Za-z0-9_.-]+)*")


def lammps_file_name(path):
    """`path` if it is safe to write into a LAMMPS command, else ValueError."""
    if not SAFE_RELATIVE.fullmatch(path) or ".." in path.split("/"):
        raise ValueError(f"explorer worker: {path!r} is not a plain relative file name")
    return path


def main(conn, scene_name, params, log_path, particles=None, frame_rate=30.0, time_scale=10.0):
    """The worker loop: apply commands, step, send frames at `frame_rate`, and run at most
    `time_scale` units of simulated time per second (0: as fast as it can), so that a small
    scene does not settle before the eye can follow it.  It ends when told to stop or when the
    server goes away.  It works in the folder of its log, so that every file it names to LAMMPS
    is a plain relative name, whatever characters the folder's own path holds."""
    os.chdir(os.path.dirname(os.path.abspath(log_path)))
    log_path = lammps_file_name(os.path.basename(log_path))
    try:
        loop(conn, scene_name, params, log_path, particles, frame_rate, time_scale)
    except (BrokenPipeError, EOFError, ConnectionResetError):
        pass


def loop(conn, scene_name, params, log_path, particles, frame_rate, time_scale):
    sim = Simulation(scene_name, params, log_path, particles)
    paused = False
    watched = True              # a page is connected (the server says when none is)
    pending_steps = 0
    steps_per_chunk = 10
    frame_interval = 1.0 / frame_rate
    next_frame = 0.0
    window_steps, window_start = 0, time.perf_counter()
    steps_per_second = 0.0
    record = None               # (folder, frames left, index)
    recorded_bytes, quota = 0, 0
    # the status (with the heap's shape, which costs a pass over the particles) goes out a
    # few times a second, not with every frame
    status_interval, last_status = 0.2, 0.0
    clock_start, simulated = time.perf_counter(), 0.0
    while True:
        while conn.poll():
            message = conn.recv()
            kind = message["cmd"]
            if kind == "stop":
                return
            if kind == "set":
                sim.set(message["name"], message["value"])
            elif kind == "pause":
                paused = bool(message["value"])
            elif kind == "watched":
                watched = bool(message["value"])
            elif kind == "step":
                pending_steps += int(message.get("steps", 10))
            elif kind == "colour":
                sim.colour = message["value"]
            elif kind == "preset":
                sim.load_preset(message["params"])
            elif kind == "safe_dt":
                low, high = PARAMETERS["dt"]    # within what "set" allows
                sim.set("dt", min(high, max(low, sim.advice()["suggested"])))
            elif kind == "record":
                # the server made the folder (new, not a link); frames stop at the quota
                record = [lammps_file_name(message["folder"]), int(message["frames"]), 0]
                recorded_bytes, quota = 0, int(message.get("quota", 0))
        if not watched and not record:
            # nobody looks: no steps, no frames, and no CPU (woken by the next command)
            conn.poll(1.0)
            clock_start, simulated, next_frame = time.perf_counter(), 0.0, 0.0
            continue
        now = time.perf_counter()
        if not paused or pending_steps > 0:
            chunk = steps_per_chunk if not paused else min(pending_steps, steps_per_chunk)
            started = time.perf_counter()
            sim.run(chunk)
            took = time.perf_counter() - started
            simulated += chunk * sim.params["dt"]
            if time_scale > 0:
                ahead = simulated / time_scale - (time.perf_counter() - clock_start)
                if ahead > 0:
                    time.sleep(min(ahead, 0.005))   # short: the next frame stays on time
                elif ahead < -1.0:           # far behind (a slow scene): do not catch up later
                    clock_start, simulated = time.perf_counter(), 0.0
            pending_steps = max(0, pending_steps - chunk) if paused else 0
            window_steps += chunk
            # aim for chunks of about half a frame: commands are taken up promptly, and the
            # cost of starting a run stays small
            if took > 0:
                steps_per_chunk = int(min(5000, max(1, 0.5 * frame_interval * chunk / took)))
        else:
            time.sleep(0.01)
        if now >= next_frame:
            # frames on a fixed schedule, so that the loop's granularity does not lower the rate
            next_frame = max(next_frame + frame_interval, now - frame_interval)
            frame, x, colour = sim.frame()
            problem = sim.health(x)
            if problem:
                conn.send(("blowup", {"message": blowup_message(problem, sim.params,
                                                                sim.advice()),
                                      "params": sim.params}))
                return
            conn.send_bytes(frame)
            elapsed = now - window_start
            if elapsed >= 0.5:
                steps_per_second = window_steps / elapsed
                window_steps, window_start = 0, now
            if record:
                folder, left, index = record
                path = os.path.join(folder, f"frame.{index:05d}.png")
                # the fastest compression: the page's frame rate holds while it records
                sim.picture(x, colour).save(path, compress_level=1)
                recorded_bytes += os.path.getsize(path) if os.path.exists(path) else 0
                record = [folder, left - 1, index + 1] if left > 1 else None
                if quota and recorded_bytes >= quota and record:
                    record = None
                    conn.send(("status", {"recorded": folder, "frames": index + 1,
                                          "stopped": "the recordings reached their disk quota"}))
                elif not record:
                    conn.send(("status", {"recorded": folder, "frames": index + 1}))
            if now - last_status < status_interval:
                continue
            last_status = now
            heap = sim.heap(x)
            conn.send(("status", {"scene": sim.scene.name, "params": sim.params,
                                  "advice": sim.advice(), "steps": sim.steps,
                                  "steps_per_second": steps_per_second, "atoms": len(x),
                                  "paused": paused, "colour": sim.colour,
                                  "recording": bool(record),
                                  "heap": heap}))
